//! `K(m)` and several `λ Π(n, m)` of one modulus from one Gauss
//! transformation (Bulirsch's `cel`, carried for several characteristics).
//!
//! Bulirsch's algorithm for `cel(kc, p, a, b)` runs two sequences: the
//! arithmetic–geometric mean of `1` and `kc` (which depends on the modulus
//! alone, and takes one square root a step) and, for each characteristic,
//! three numbers updated with one division a step. Eq. (dphi) needs two
//! complete integrals of the third kind of the same modulus, and the period
//! needs `K` of that modulus, which is `π/(2·AGM(1, kc))`: one run of the mean
//! gives all three. `ellip::cel` computes one characteristic a call and
//! `ellip` has no `K` by the AGM, so this loop is written here; its update of
//! each characteristic is `ellip::cel`'s (the same operations in the same
//! order), so each `λ Π` is bit for bit the value of
//! `ellip::cel(√mc, nc, λ, λ)` for `nc ≠ 1`.

use super::EllipticError;
use std::f64::consts::FRAC_PI_2;

/// The relative difference of the two means below which the iteration stops:
/// `ellip::cel`'s `ca` for `f64` (Bulirsch's choice: the error after the last
/// step is of order `ca²`, below `ε`).
pub(crate) const CA: f64 = 1e-8;

/// Steps of the mean before the iteration gives up. Ten suffice for
/// `mc ≥ 1e-106`; the cap only stops a runaway on bad input (`mc` must be
/// positive and finite, which the callers guarantee).
pub(crate) const MAX_STEPS: usize = 40;

/// `K(m)` and `λᵢ Π(nᵢ, m)` for each characteristic `i`, from `mc = 1 − m`.
///
/// # Parameters
/// - `mc`: the complementary parameter `1 − m`.
/// - `lambda`: the coefficients `λᵢ`.
/// - `nc`: the complements `1 − nᵢ` of the characteristics.
///
/// # Domain
/// `0 < mc ≤ 1`, every `nc > 0` (the circular case of the swinging spring has
/// `m < n < 1`). Outside it: an error.
///
/// # Formula
/// With `kc = √mc`: `K = cel(kc, 1, 1, 1) = π/(2 M(1, kc))`, and
/// `λ Π(n, m) = cel(kc, 1 − n, λ, λ)` (DLMF 19.2.11), each by the Gauss
/// transformation of Bulirsch (1969).
///
/// # Accuracy
/// `K`: within 0.97 ε relative of `tests/data/jacobi_reference.csv` (11
/// parameters, `m` from 0 to `1 − 2⁻⁴⁰`; measured worst at `m = 0.999999`, as
/// [`super::complete_k`]'s; `tests/elliptic/jacobi_table.rs` allows 4 ε), and
/// within 4 ε of `R_F`'s from `mc = 1` to `10⁻⁶⁰` (a unit test). Each
/// `λ Π` equals `ellip::cel`'s (a unit test checks the bits), whose accuracy
/// in eq. (dphi) [`super::lambda_pi`] states.
///
/// # Examples
/// ```
/// use swinging_spring::elliptic::complete_k_and_lambda_pi;
/// // m = 0: K = π/2, Π(n, 0) = π / (2 √(1 − n)).
/// let (k, [pi]) = complete_k_and_lambda_pi(1.0, [1.0], [0.25]).unwrap();
/// assert!((k - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// assert!((pi - std::f64::consts::PI).abs() < 1e-14);
/// ```
///
/// # References
/// R. Bulirsch, *Numerical calculation of elliptic integrals and elliptic
/// functions III*, Numer. Math. 13 (1969) 305–315; DLMF 19.8.1 (the AGM).
pub fn complete_k_and_lambda_pi<const C: usize>(
    mc: f64,
    lambda: [f64; C],
    nc: [f64; C],
) -> Result<(f64, [f64; C]), EllipticError> {
    if !(mc > 0.0 && mc <= 1.0) || nc.iter().any(|&x| !(x > 0.0 && x.is_finite())) {
        return Err(EllipticError(
            "complete_k_and_lambda_pi: mc must lie in (0, 1], nc be positive",
        ));
    }
    let mut kc = mc.sqrt();
    let mut e = kc;
    let mut m = 1.0;
    let mut scale = 1.0; // 2^steps: m and kc are 2^steps times the two means
    let mut pp = nc.map(f64::sqrt);
    let mut aa = lambda;
    let mut bb: [f64; C] = std::array::from_fn(|i| lambda[i] / pp[i]);
    for _ in 0..MAX_STEPS {
        for i in 0..C {
            let f = aa[i];
            let inv_pp = 1.0 / pp[i];
            aa[i] += bb[i] * inv_pp;
            let g = e * inv_pp;
            bb[i] = 2.0 * (f * g + bb[i]);
            pp[i] += g;
        }
        let g = m;
        m += kc;
        scale *= 2.0;
        if (g - kc).abs() <= g * CA {
            let k = FRAC_PI_2 * scale / m;
            let values =
                std::array::from_fn(|i| FRAC_PI_2 * (aa[i] * m + bb[i]) / (m * (m + pp[i])));
            return Ok((k, values));
        }
        kc = 2.0 * e.sqrt();
        e = kc * m;
    }
    Err(EllipticError(
        "complete_k_and_lambda_pi: the Gauss transformation did not converge",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each characteristic's value is `ellip::cel`'s, bit for bit, and `K`
    /// is `R_F`'s within a few ulps.
    #[test]
    fn agrees_with_cel_and_with_carlson() {
        for mc in [1.0, 0.75, 0.5, 0.1, 1e-3, 1e-8, 1e-20, 1e-60] {
            for (l1, n1, l2, n2) in [
                (0.3, 0.9, 0.7, 0.2),
                (1.0, 1e-3, 2.0, 0.5),
                (1e-5, 0.999, 3.0, 1e-10),
            ] {
                let (k, [p1, p2]) = complete_k_and_lambda_pi(mc, [l1, l2], [n1, n2]).expect("ok");
                assert_eq!(
                    p1,
                    ellip::cel(mc.sqrt(), n1, l1, l1).expect("cel"),
                    "mc = {mc}"
                );
                assert_eq!(
                    p2,
                    ellip::cel(mc.sqrt(), n2, l2, l2).expect("cel"),
                    "mc = {mc}"
                );
                let reference = ellip::elliprf(0.0, mc, 1.0).expect("rf");
                assert!(
                    (k - reference).abs() <= 4.0 * f64::EPSILON * reference,
                    "mc = {mc}: {k} vs {reference}"
                );
            }
        }
    }

    /// `K` alone (no characteristic) is the same number as with them.
    #[test]
    fn k_does_not_depend_on_the_characteristics() {
        for mc in [1.0, 0.3, 1e-12, 1e-300] {
            let (k0, []) = complete_k_and_lambda_pi(mc, [], []).expect("ok");
            let (k2, _) = complete_k_and_lambda_pi(mc, [0.5, 0.25], [0.5, 0.75]).expect("ok");
            assert_eq!(k0, k2);
        }
    }

    #[test]
    fn refuses_its_singular_points() {
        assert!(complete_k_and_lambda_pi(0.0, [], []).is_err());
        assert!(complete_k_and_lambda_pi(1.5, [], []).is_err());
        assert!(complete_k_and_lambda_pi(f64::NAN, [], []).is_err());
        assert!(complete_k_and_lambda_pi(0.5, [1.0], [0.0]).is_err());
    }
}
