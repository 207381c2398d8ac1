//! The map over the accessible domain reproduces the paper's numbers
//! (Sec. Numerics, Fig. DgcAna): these are properties of the exact solution,
//! which the reference tables pin down independently.

use swinging_spring::solver::map::{check_grid, map};
use swinging_spring::solver::{Alpha, Scale};

#[test]
fn the_papers_numbers() {
    let m = map(Scale::ONE, 200, 200, Alpha::default()).expect("map");
    let [dgc, alternative, optimal, ep, appendix_c, p_approx] = m.worst;
    println!(
        "max errors: DGC {:.3}° at (j={:.3}, h/h_max={:.3}); alternative {:.3}° at j={:.3}; optimal {:.3}°; EP {:.1}°; Appendix C {:.3}°; p_approx {:.3}; best α {:.4} ({:.3}°)",
        dgc.error,
        dgc.j,
        dgc.h / swinging_spring::solver::h_max(1.0, dgc.j),
        alternative.error,
        alternative.j,
        optimal.error,
        ep.error,
        appendix_c.error,
        p_approx.error,
        m.best_alpha.0,
        m.best_alpha.1
    );
    // DGC: about 2.2°, near J = ½, on the edge h = h_max.
    assert!((dgc.error.abs() - 2.2).abs() < 0.15, "DGC {}", dgc.error);
    assert!((dgc.j - 0.5).abs() < 0.15);
    assert!((dgc.h - swinging_spring::solver::h_max(1.0, dgc.j)).abs() < 1e-12);
    // Alternative: about 2.5°, of the opposite sign.
    assert!(
        (alternative.error.abs() - 2.5).abs() < 0.2,
        "alternative {}",
        alternative.error
    );
    assert!(alternative.error.signum() == -dgc.error.signum());
    // Optimal: below 0.4°.
    assert!(optimal.error.abs() < 0.4, "optimal {}", optimal.error);
    // Appendix C: about 1.2°.
    assert!(
        (appendix_c.error.abs() - 1.2).abs() < 0.1,
        "appendix C {}",
        appendix_c.error
    );
    // The best α is the paper's 0.458.
    assert!(
        (m.best_alpha.0 - 0.458).abs() < 0.01,
        "best α {}",
        m.best_alpha.0
    );
    assert!(m.best_alpha.1 <= optimal.error.abs() + 1e-9);
    assert_eq!(m.points.len(), 200);
    assert!(m.points.iter().all(|row| row.len() == 200));
}

#[test]
fn grid_limits() {
    assert!(check_grid(500, 500).is_ok());
    assert!(check_grid(501, 500).is_err());
    assert!(check_grid(1, 10).is_err());
    assert!(check_grid(u64::MAX, u64::MAX).is_err());
}

/// The pruned golden-section search is exact: the maximum error it reports at
/// its α is the one the full map finds with that α, and moving α either way
/// only makes the worst point worse.
#[test]
fn best_alpha_is_a_true_minimax() {
    let m = map(Scale::ONE, 120, 90, Alpha::default()).expect("map");
    let (best, best_error_deg) = m.best_alpha;
    let worst_optimal_at = |alpha: f64| {
        let at = map(Scale::ONE, 120, 90, Alpha::new(alpha).expect("alpha")).expect("map");
        at.worst[2].error.abs()
    };
    let at_best = worst_optimal_at(best);
    assert!(
        (at_best - best_error_deg).abs() <= 1e-12,
        "search {best_error_deg} vs full map {at_best}"
    );
    for delta in [1e-3, 1e-2, 0.1] {
        assert!(worst_optimal_at(best - delta) > at_best, "α − {delta}");
        assert!(worst_optimal_at(best + delta) > at_best, "α + {delta}");
    }
}
