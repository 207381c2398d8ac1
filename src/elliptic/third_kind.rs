//! `λ · Π(n, m)`: a complete elliptic integral of the third kind times the
//! coefficient that multiplies it in the precession angle, eq. (dphi).
//!
//! Three representations of the same quantity, for the *circular case*
//! `m < n < 1` (the only one the swinging spring meets):
//!
//! * [`lambda_pi_bulirsch`]: Bulirsch's general complete integral
//!   `λ Π(n, m) = cel(kc, p, λ, λ)` with `kc = √mc`, `p = 1 − n` (DLMF 19.2.11),
//!   `ellip::cel`: its inputs are exactly the accurate complements, and its
//!   Gauss transformation needs about half the time of `R_J`. The production
//!   form wherever `mc ≥ BULIRSCH_MIN_MC`.
//! * [`lambda_pi_carlson`]: `Π(n, m) = K + (n/3) R_J(0, mc, 1, 1 − n)`
//!   (DLMF 19.25.2), the form `ellip::ellippi` uses, but fed with accurate
//!   complements `mc = 1 − m` and `nc = 1 − n`. The production form below
//!   `BULIRSCH_MIN_MC`, where `cel` would not converge ([`lambda_pi`]
//!   chooses), and an independent check of Bulirsch's above it.
//! * [`lambda_pi_heuman`]: Heuman's form (A&S 17.7.14, Byrd & Friedman 410)
//!   `Π(n, m) = K + (π/2) δ (1 − Λ0(ε, m))`, with
//!   `δ = √(n / ((1 − n)(n − m)))`, `sin²ε = (1 − n)/mc`. In the swinging spring
//!   `λ δ = 1` *exactly* (because `Φ(N±) = −H²`), so
//!   `λ Π = λ K + π/2 − E F(ε | mc) + K (mc/3) sin³ε R_D(cos²ε, n, 1)`.
//!   This form has no singularity as `n → 1` (`h → 0`), where `λ → 0` and
//!   `Π → ∞`: it is used there and gives the limit `π/2` without a special case.

use super::EllipticError;
use ellip::{cel, elliprd, elliprf, elliprj};
use std::f64::consts::FRAC_PI_2;

/// Below this `mc = 1 − m` (`kc = √mc < 1e-30`) [`lambda_pi`] uses Carlson's
/// form. `ellip::cel` (at most ten Gauss steps) stops converging from
/// `kc ≈ 1e-53`, i.e. `mc ≈ 1e-106` (measured with ellip 1.2.4 for `p` from
/// 1e-300 to 1), so the switch sits well inside the range where it converges.
pub const BULIRSCH_MIN_MC: f64 = 1e-60;

/// `λ · Π(n, m)` for `nc > 0`: Bulirsch's form, or Carlson's where `m` is
/// within [`BULIRSCH_MIN_MC`] of 1 (states next to the homoclinic orbit).
///
/// # Accuracy
/// No reference table holds `Π` alone; the tables hold the difference
/// `Δφ = λ−Π(γ−², m) − λ+Π(γ+², m)` of eq. (dphi), which the solver forms with
/// this function (Bulirsch's form at every tabulated state) and, for one side
/// at `h = 0`, with [`lambda_pi_heuman`]. Measured: within 8.9·10⁻¹⁶ rad
/// (4 ε absolute) of `tests/data/envelope_reference.csv` (88 states, `m` from
/// 0 to `1 − 2.1·10⁻¹²`, `h/h_max` down to 10⁻³⁰) and within 6.7·10⁻¹⁶ rad of
/// `tests/data/weierstrass_reference.csv` (37 states); the tests allow
/// 10⁻¹⁴ rad. [`lambda_pi_bulirsch`], [`lambda_pi_carlson`] and
/// [`lambda_pi_heuman`] agree within 1.7·10⁻¹⁵ (absolute) on both sides of 45
/// states, `1 − γ²` down to 2.5·10⁻³⁰¹ (measured; the test in
/// `solver::precession::jacobi` allows 10⁻¹⁴). Carlson's form, used below
/// [`BULIRSCH_MIN_MC`], is checked only through that agreement, at larger
/// `mc`: no table reaches `mc < 2.1·10⁻¹²`.
///
/// # Examples
/// ```
/// use swinging_spring::elliptic::{complete_k, lambda_pi};
/// let k = complete_k(1.0).unwrap();
/// let v = lambda_pi(1.0, 0.75, 0.25, 1.0, k).unwrap();
/// assert!((v - std::f64::consts::PI).abs() < 1e-14);
/// ```
pub fn lambda_pi(
    lambda: f64,
    n: f64,
    nc: f64,
    mc: f64,
    k_complete: f64,
) -> Result<f64, EllipticError> {
    if mc >= BULIRSCH_MIN_MC {
        lambda_pi_bulirsch(lambda, nc, mc)
    } else {
        lambda_pi_carlson(lambda, n, nc, mc, k_complete)
    }
}

/// `λ · Π(n, m)` by Bulirsch's `cel`.
///
/// # Parameters
/// - `lambda`: the coefficient λ± of eq. (dphi).
/// - `nc`: the complement `1 − n` of the characteristic `n = γ²`.
/// - `mc`: complementary parameter `1 − m`.
///
/// # Domain
/// `nc > 0`, `0 < mc ≤ 1`.
///
/// # Formula
/// `cel(kc, p, a, b) = ∫₀^{π/2} (a cos²θ + b sin²θ) / ((cos²θ + p sin²θ) √(cos²θ + kc² sin²θ)) dθ`,
/// so `cel(√mc, 1 − n, λ, λ) = λ Π(n, m)`.
///
/// # Accuracy
/// See [`lambda_pi`].
///
/// # Examples
/// ```
/// use swinging_spring::elliptic::lambda_pi_bulirsch;
/// // Π(n, 0) = π / (2 √(1 − n))
/// let v = lambda_pi_bulirsch(1.0, 0.25, 1.0).unwrap();
/// assert!((v - std::f64::consts::PI).abs() < 1e-14);
/// ```
///
/// # References
/// R. Bulirsch, *Numerical calculation of elliptic integrals and elliptic
/// functions III*, Numer. Math. 13 (1969) 305–315; DLMF 19.2.11.
pub fn lambda_pi_bulirsch(lambda: f64, nc: f64, mc: f64) -> Result<f64, EllipticError> {
    if !(nc > 0.0 && mc > 0.0) {
        return Err(EllipticError(
            "lambda_pi_bulirsch: nc and mc must be positive",
        ));
    }
    Ok(cel(mc.sqrt(), nc, lambda, lambda)?)
}

/// `λ · Π(n, m)` by Carlson's `R_J` (the form of `ellip::ellippi`): what
/// [`lambda_pi`] uses below [`BULIRSCH_MIN_MC`], and an independent check of
/// [`lambda_pi_bulirsch`] above it.
///
/// # Parameters
/// - `lambda`: the coefficient λ± of eq. (dphi).
/// - `n`, `nc`: characteristic `n = γ²` and its complement `nc = 1 − n`.
/// - `mc`: complementary parameter `1 − m`.
/// - `k_complete`: `K(m)`, already computed by the caller (it is shared by
///   both terms).
///
/// # Domain
/// `0 ≤ n < 1`, `nc > 0`, `0 < mc ≤ 1`.
///
/// # Accuracy
/// See [`lambda_pi`].
///
/// # Examples
/// ```
/// use swinging_spring::elliptic::{complete_k, lambda_pi_carlson};
/// // Π(n, 0) = π / (2 √(1 − n))
/// let k = complete_k(1.0).unwrap();
/// let v = lambda_pi_carlson(1.0, 0.75, 0.25, 1.0, k).unwrap();
/// assert!((v - std::f64::consts::PI).abs() < 1e-14);
/// ```
pub fn lambda_pi_carlson(
    lambda: f64,
    n: f64,
    nc: f64,
    mc: f64,
    k_complete: f64,
) -> Result<f64, EllipticError> {
    if !(nc > 0.0 && mc > 0.0) {
        return Err(EllipticError(
            "lambda_pi_carlson: nc and mc must be positive",
        ));
    }
    Ok(lambda * (k_complete + n / 3.0 * elliprj(0.0, mc, 1.0, nc)?))
}

/// `λ · Π(n, m)` by Heuman's Lambda function, using `λ δ = 1`.
///
/// # Parameters
/// - `lambda`: the coefficient λ±; the caller guarantees `λ δ = 1`.
/// - `n`: characteristic `γ²`, with `m ≤ n ≤ 1`.
/// - `sin_eps`: `sin ε = √((1 − n)/mc)` in `[0, 1]`, computed by the caller
///   without squaring small numbers.
/// - `cos2_eps`: `cos²ε = (n − m)/mc` in `[0, 1]`.
/// - `mc`: `1 − m`; `k_complete`, `e_complete`: `K(m)` and `E(m)`.
///
/// # Special cases
/// `sin ε = 0` (`h = 0`): the value is exactly `π/2`, the limit of eq. (dphi).
///
/// # Formula
/// `λ Π = λ K + π/2 − E F(ε | mc) + K (mc/3) sin³ε R_D(cos²ε, n, 1)` with
/// `F(ε | mc) = sin ε R_F(cos²ε, n, 1)` (DLMF 19.25.5, `1 − mc sin²ε = n`).
///
/// # Accuracy
/// See [`lambda_pi`].
///
/// # Examples
/// ```
/// use swinging_spring::elliptic::{complete_e, complete_k, lambda_pi_heuman};
/// let (mc, k, e) = (0.5, complete_k(0.5).unwrap(), complete_e(0.5).unwrap());
/// // sin ε = 0: the h → 0 limit.
/// let v = lambda_pi_heuman(0.0, 1.0, 0.0, 1.0, mc, k, e).unwrap();
/// assert_eq!(v, std::f64::consts::FRAC_PI_2);
/// ```
pub fn lambda_pi_heuman(
    lambda: f64,
    n: f64,
    sin_eps: f64,
    cos2_eps: f64,
    mc: f64,
    k_complete: f64,
    e_complete: f64,
) -> Result<f64, EllipticError> {
    let rf = elliprf(cos2_eps, n, 1.0)?;
    let rd = elliprd(cos2_eps, n, 1.0)?;
    let f_inc = sin_eps * rf;
    let (k, e) = (k_complete, e_complete);
    Ok(lambda * k + FRAC_PI_2 - e * f_inc + k * (mc / 3.0) * sin_eps.powi(3) * rd)
}
