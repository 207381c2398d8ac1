//! Complete elliptic integrals of the first and second kind, parameterised by
//! the complementary parameter `mc = 1 − m = k′²`.

use super::EllipticError;
use ellip::{elliprd, elliprf};

/// Complete elliptic integral of the first kind `K(m)` from `mc = 1 − m`.
///
/// # Parameters
/// - `mc`: complementary parameter `k′² = 1 − k²`.
///
/// # Domain
/// `0 < mc ≤ 1` (`mc = 0` is the logarithmic singularity `K = ∞`, returned as
/// an error so that no infinity leaks out).
///
/// # Formula
/// `K = R_F(0, mc, 1)` (DLMF 19.25.1).
///
/// # Accuracy
/// Within 1 ulp of the correctly rounded `K` at the 11 parameters of
/// `tests/data/jacobi_reference.csv`, `m` from 0 to `1 − 2⁻⁴⁰` (measured worst
/// 0.97 ε relative, at `m = 0.999999`; the test allows 2 ε). Through the
/// envelope, with `mc` from the roots of the cubic, within 1.6 ε relative
/// (3.4·10⁻¹⁶) of `tests/data/envelope_reference.csv`, `m` from 0 to
/// `1 − 2.1·10⁻¹²` (measured; the test allows 10⁻¹⁴).
///
/// # Examples
/// ```
/// let k = swinging_spring::elliptic::complete_k(1.0).unwrap();
/// assert!((k - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// ```
///
/// # References
/// DLMF §19.25 (Carlson), `ellip::elliprf`.
pub fn complete_k(mc: f64) -> Result<f64, EllipticError> {
    if !(mc > 0.0 && mc <= 1.0) {
        return Err(EllipticError("complete_k: mc must lie in (0, 1]"));
    }
    Ok(elliprf(0.0, mc, 1.0)?)
}

/// Complete elliptic integral of the second kind `E(m)` from `mc = 1 − m`.
///
/// # Domain
/// `0 ≤ mc ≤ 1` (`E(1) = 1`).
///
/// # Formula
/// `E = R_F(0, mc, 1) − (m/3) R_D(0, mc, 1)` (DLMF 19.25.1), with `m = 1 − mc`.
///
/// # Accuracy
/// No reference table holds `E`. Legendre's relation
/// `E K′ + E′ K − K K′ = π/2` (DLMF 19.7.1), with [`complete_k`] checked as
/// stated there, holds to 2.4 ε of its largest term for `m` from 10⁻²⁰ to
/// `1 − 10⁻¹⁵` (measured; the test allows 8 ε).
///
/// # Examples
/// ```
/// let e = swinging_spring::elliptic::complete_e(1.0).unwrap();
/// assert!((e - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// ```
pub fn complete_e(mc: f64) -> Result<f64, EllipticError> {
    if !(0.0..=1.0).contains(&mc) {
        return Err(EllipticError("complete_e: mc must lie in [0, 1]"));
    }
    if mc == 0.0 {
        return Ok(1.0);
    }
    let m = 1.0 - mc;
    Ok(elliprf(0.0, mc, 1.0)? - m / 3.0 * elliprd(0.0, mc, 1.0)?)
}
