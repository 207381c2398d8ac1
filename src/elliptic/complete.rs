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
