//! Identities of the Weierstrass and Jacobi functions that the paper uses:
//! Legendre's relation (ozoz), quasi-periodicity (zetaper, sigmaper),
//! `℘(ωi) = ei` (pompom), the Weierstrass–Jacobi link, and `Z(u + iK′)`; and
//! Legendre's relation of the complete integrals, the check of `E`.

use crate::table::{report, Worst};
use crate::tolerances::{ABS_IDENTITY, ULPS_LEGENDRE};
use num_complex::Complex64;
use swinging_spring::elliptic::{complete_e, complete_k, jacobi_zeta, JacobiElliptic, Weierstrass};

/// Lattices with `e1 − e3 = 1`, `e1 + e2 + e3 = 0`, for parameters `m`
/// from near the edge (`m → 0`) to near the homoclinic corner (`m → 1`).
fn lattices() -> Vec<(f64, [f64; 3], Weierstrass)> {
    [1e-6, 0.05, 0.3, 0.5, 0.7, 0.95, 1.0 - 1e-9]
        .iter()
        .map(|&m| {
            let (k, kp) = (complete_k(1.0 - m).expect("K"), complete_k(m).expect("K'"));
            let e3 = -(1.0 + m) / 3.0;
            let e = [e3 + 1.0, e3 + m, e3];
            (m, e, Weierstrass::new(1.0, k, kp))
        })
        .collect()
}

fn close(a: Complex64, b: Complex64, scale: f64) -> bool {
    (a - b).norm() <= ABS_IDENTITY * scale.max(1.0)
}

#[test]
fn legendre_relation_in_the_papers_convention() {
    for (m, _, w) in lattices() {
        let (o1, o2) = (Complex64::new(w.omega1(), 0.0), w.omega2());
        assert!(w.omega3().im > 0.0 && (o1 + o2 + w.omega3()).norm() == 0.0);
        let lhs = o1 * w.zeta(o2) - o2 * w.zeta(o1);
        let scale = (o1.norm() * w.zeta(o2).norm()).max(1.0);
        assert!(
            close(lhs, Complex64::new(0.0, std::f64::consts::FRAC_PI_2), scale),
            "m={m}: {lhs}"
        );
    }
}

#[test]
fn wp_at_the_half_periods_is_the_roots() {
    for (m, e, w) in lattices() {
        let halves = [Complex64::new(w.omega1(), 0.0), w.omega2(), w.omega3()];
        for (omega, e_i) in halves.iter().zip(e) {
            let wp = w.wp(*omega);
            assert!(
                close(wp, Complex64::new(e_i, 0.0), 1.0),
                "m={m}: ℘({omega}) = {wp}, e = {e_i}"
            );
        }
    }
}

#[test]
fn zeta_and_sigma_are_quasi_periodic() {
    for (m, _, w) in lattices() {
        let z = Complex64::new(0.31 * w.omega1(), 0.23 * w.omega3().im);
        let two_o1 = Complex64::new(2.0 * w.omega1(), 0.0);
        let eta1 = w.eta1();
        // ζ(z + 2ω1) = ζ(z) + 2η1
        let lhs = w.zeta(z + two_o1);
        let rhs = w.zeta(z) + 2.0 * eta1;
        assert!(close(lhs, rhs, lhs.norm()), "zetaper m={m}: {lhs} vs {rhs}");
        // σ(z + 2ω1) = −exp(2η1 (z + ω1)) σ(z)
        let lhs = w.sigma(z + two_o1);
        let rhs = -(2.0 * eta1 * (z + Complex64::new(w.omega1(), 0.0))).exp() * w.sigma(z);
        assert!(
            (lhs - rhs).norm() <= 1e-12 * rhs.norm(),
            "sigmaper m={m}: {lhs} vs {rhs}"
        );
        // ζ = σ′/σ and ℘ = −ζ′, by central differences.
        let dz = Complex64::new(1e-5 * w.omega1(), 0.0);
        let dlog_sigma = ((w.sigma(z + dz) / w.sigma(z - dz)).ln()) / (2.0 * dz);
        assert!(
            (dlog_sigma - w.zeta(z)).norm() < 1e-7 * w.zeta(z).norm().max(1.0),
            "σ′/σ m={m}"
        );
        let dzeta = (w.zeta(z + dz) - w.zeta(z - dz)) / (2.0 * dz);
        assert!(
            (dzeta + w.wp(z)).norm() < 1e-6 * w.wp(z).norm().max(1.0),
            "ζ′ m={m}"
        );
    }
}

#[test]
fn weierstrass_and_jacobi_are_linked() {
    // ℘(z) = e3 + (e1 − e3)/sn²(√(e1−e3) z), here e1 − e3 = 1, for real z.
    for (m, e, w) in lattices() {
        let jac = JacobiElliptic::new(m).expect("m");
        for x in [0.1, 0.4, 0.77, 1.3] {
            let z = x * w.omega1();
            let sn = jac.eval(z).sn;
            let want = e[2] + 1.0 / (sn * sn);
            let got = w.wp(Complex64::new(z, 0.0)).re;
            assert!(
                (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                "m={m} x={x}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn jacobi_zeta_shifted_by_i_k_prime() {
    // Z(u + iK′) = Z(u) − iπ/(2K) + cn u dn u / sn u (the relation of Appendix B).
    for (m, _, _) in lattices() {
        let (k, kp) = (complete_k(1.0 - m).expect("K"), complete_k(m).expect("K'"));
        let jac = JacobiElliptic::new(m).expect("m");
        for x in [0.2, 0.5, 1.0] {
            let u = x * k;
            let v = jac.eval(u);
            let lhs = jacobi_zeta(Complex64::new(u, kp), k, kp);
            let rhs = jacobi_zeta(Complex64::new(u, 0.0), k, kp)
                + Complex64::new(v.cn * v.dn / v.sn, -std::f64::consts::PI / (2.0 * k));
            assert!(close(lhs, rhs, rhs.norm()), "m={m} x={x}: {lhs} vs {rhs}");
        }
    }
}

/// `E K′ + E′ K − K K′ = π/2` (DLMF 19.7.1) ties `complete_e` to
/// `complete_k` (itself checked against mpmath): the residual relative to the
/// largest of the three terms, over `m` from 1e-20 to `1 − 1e-15`.
#[test]
fn legendre_relation_of_the_complete_integrals() {
    let mut check = Worst::new("Legendre (ulps of largest term)", ULPS_LEGENDRE);
    for i in 1..=2000 {
        let x = f64::from(i) / 2001.0;
        for m in [x, 10f64.powf(-20.0 * x), 1.0 - 10f64.powf(-15.0 * x)] {
            let mc = 1.0 - m;
            let (k, e) = (complete_k(mc).expect("K"), complete_e(mc).expect("E"));
            let (kp, ep) = (complete_k(m).expect("K′"), complete_e(m).expect("E′"));
            let terms = [e * kp, ep * k, k * kp];
            let largest = terms.iter().fold(0.0_f64, |a, t| a.max(t.abs()));
            let residual = terms[0] + terms[1] - terms[2] - std::f64::consts::FRAC_PI_2;
            let err = residual.abs() / (f64::EPSILON * largest);
            check.record(&format!("m={m:e}"), err, residual, 0.0);
        }
    }
    report(&[check]);
}
