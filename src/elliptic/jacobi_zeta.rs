//! Jacobi's zeta function `Z(u | m)` of complex argument.
//!
//! # Parameters
//! `u` complex; `K = K(m)`, `K′ = K(1 − m)`.
//!
//! # Formula
//! `Z(u) = E(u) − (E/K) u = (π/(2K)) θ4′(v)/θ4(v)`, `v = πu/(2K)`, nome
//! `q = exp(−πK′/K)` (DLMF 22.16.32 with 22.2), evaluated by [`Theta`].
//!
//! # Special cases
//! `Z(0) = Z(K) = 0`; `Z` is odd with period `2K`;
//! `Z(u + iK′) = Z(u) − iπ/(2K) + cn u dn u / sn u` (tested).
//!
//! # Examples
//! ```
//! use num_complex::Complex64;
//! use swinging_spring::elliptic::{complete_k, jacobi_zeta};
//! let (k, kp) = (complete_k(0.5).unwrap(), complete_k(0.5).unwrap());
//! assert!(jacobi_zeta(Complex64::new(k, 0.0), k, kp).norm() < 1e-15);
//! ```
//!
//! # References
//! DLMF §22.16(iii); Byrd & Friedman 140–143.

use super::Theta;
use num_complex::Complex64;
use std::f64::consts::PI;

/// `Z(u | m)` for complex `u`, given `K = K(m)` (`k_complete`) and
/// `K′ = K(1 − m)` (`k_complementary`).
///
/// # Accuracy
/// At the points `d± = K + i s±` of eq. (delphi3), within 3.6 ε of
/// `max(1, |Z|)` of `tests/data/weierstrass_reference.csv` (mpmath at 80
/// digits; 37 lattices, `m` from 7.1·10⁻¹⁰ to `1 − 2.1·10⁻¹²`, `K′/K` from
/// 0.106 to 7.59, both branches of [`Theta`]; measured: 1.7 ε at `d+`,
/// 3.6 ε at `d−`, rounded up; the test allows 10⁻¹³).
pub fn jacobi_zeta(u: Complex64, k_complete: f64, k_complementary: f64) -> Complex64 {
    let theta = Theta::new(k_complementary / k_complete);
    let s = PI / (2.0 * k_complete);
    theta.log_deriv4(u * s) * s
}
