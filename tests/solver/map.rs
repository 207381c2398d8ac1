//! The map over the accessible domain reproduces the paper's numbers
//! (Sec. Numerics, Fig. DgcAna): these are properties of the exact solution,
//! which the reference tables pin down independently.

use swinging_spring::solver::map::{check_grid, map, BestAlpha, WorstErrors};
use swinging_spring::solver::{Alpha, Scale};

#[test]
fn the_papers_numbers() {
    let m = map(Scale::ONE, 200, 200, Alpha::default()).expect("map");
    let WorstErrors {
        dgc,
        alternative,
        optimal,
        elliptic_parabolic: ep,
        appendix_c,
        p_approx,
    } = m.summary.expect("summary").worst;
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
        m.summary.expect("summary").best_alpha.alpha,
        m.summary.expect("summary").best_alpha.max_abs_error_deg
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
        (m.summary.expect("summary").best_alpha.alpha - 0.458).abs() < 0.01,
        "best α {}",
        m.summary.expect("summary").best_alpha.alpha
    );
    assert!(m.summary.expect("summary").best_alpha.max_abs_error_deg <= optimal.error.abs() + 1e-9);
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
    let BestAlpha {
        alpha: best,
        max_abs_error_deg: best_error_deg,
    } = m.summary.expect("summary").best_alpha;
    let worst_optimal_at = |alpha: f64| {
        let at = map(Scale::ONE, 120, 90, Alpha::new(alpha).expect("alpha")).expect("map");
        at.summary.expect("summary").worst.optimal.error.abs()
    };
    let at_best = worst_optimal_at(best);
    assert!(
        (at_best - best_error_deg).abs() <= 1e-12,
        "search {best_error_deg} vs full map {at_best}"
    );
    // The search's resolution is 1e-5 in α: twice that away is worse already.
    for delta in [2e-5, 1e-4, 1e-3, 1e-2, 0.1] {
        assert!(worst_optimal_at(best - delta) > at_best, "α − {delta}");
        assert!(worst_optimal_at(best + delta) > at_best, "α + {delta}");
    }
}

/// The map is the envelope at its grid points, `j_i = N(i+1)/(nj+1)`,
/// `h = u_k h_max(N, j_i)` with `u_k = k/(nh−1)`; its errors are
/// approximation − exact in degrees, and its worst errors are the largest
/// over the grid, where they are (at a scale and `α` away from the defaults).
#[test]
fn the_map_is_the_envelope_at_its_grid_points() {
    use swinging_spring::solver::{h_max, Envelope, Invariants};
    let (n, nj, nh) = (37.0, 7usize, 5usize);
    let alpha = Alpha::new(0.3).expect("alpha");
    let m = map(Scale::new(n).expect("n"), nj as u64, nh as u64, alpha).expect("map");
    assert_eq!((m.n, m.alpha), (n, 0.3));
    assert_eq!((m.j.len(), m.u.len(), m.points.len()), (nj, nh, nj));
    for (i, &j) in m.j.iter().enumerate() {
        let want = n * (i + 1) as f64 / (nj + 1) as f64;
        assert!((j - want).abs() <= f64::EPSILON * want, "j[{i}] = {j}");
        assert_eq!(m.h_max[i], h_max(n, j));
    }
    for (k, &u) in m.u.iter().enumerate() {
        assert!(
            (u - k as f64 / (nh - 1) as f64).abs() <= f64::EPSILON,
            "u[{k}] = {u}"
        );
    }
    assert_eq!((m.u[0], m.u[nh - 1]), (0.0, 1.0));
    let mut worst = [0.0f64; 6];
    for (i, row) in m.points.iter().enumerate() {
        assert_eq!(row.len(), nh);
        for (k, pt) in row.iter().enumerate() {
            let h = m.u[k] * m.h_max[i];
            let env = Envelope::new(&Invariants::new(n, m.j[i], h).expect("state"), alpha)
                .expect("envelope");
            let a = env.approximations;
            let deg = |v: f64| (v - env.precession_rad).to_degrees();
            assert_eq!(pt.precession_rad, env.precession_rad);
            assert_eq!(
                (pt.p, pt.p_approx, pt.period),
                (env.p, env.p_approx, env.period)
            );
            assert_eq!(pt.error_deg_dgc, deg(a.dgc));
            assert_eq!(pt.error_deg_alternative, deg(a.alternative));
            assert_eq!(pt.error_deg_optimal, deg(a.optimal));
            assert_eq!(
                pt.error_deg_elliptic_parabolic,
                a.elliptic_parabolic.map(deg)
            );
            assert_eq!(pt.error_deg_appendix_c, deg(a.appendix_c));
            assert_eq!(pt.error_p_approx, env.p_approx - env.p);
            let errors = [
                pt.error_deg_dgc,
                pt.error_deg_alternative,
                pt.error_deg_optimal,
                pt.error_deg_elliptic_parabolic.unwrap_or(0.0),
                pt.error_deg_appendix_c,
                pt.error_p_approx,
            ];
            for (w, e) in worst.iter_mut().zip(errors) {
                *w = w.max(e.abs());
            }
        }
    }
    for ((_, found), largest) in m
        .summary
        .expect("summary")
        .worst
        .named()
        .into_iter()
        .zip(worst)
    {
        assert_eq!(found.error.abs(), largest);
        // It is where the map says.
        let i = m.j.iter().position(|&j| j == found.j).expect("a grid j");
        assert!(m.u.iter().any(|&u| u * m.h_max[i] == found.h), "a grid h");
    }
}
