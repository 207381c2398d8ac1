//! The paper's elementary approximations of the precession angle (Sec. 3, 5,
//! Appendix C) and of the pulsation amplitude (Papprox).
//!
//! Each is evaluated at `(|J|, |H|)` and carries the sign of the convention in
//! [`super`]; `None` marks a formula that is undefined at the state.

use super::sign_factor;
use crate::solver::alpha::Alpha;
use std::f64::consts::{FRAC_PI_2, PI, SQRT_2};

/// The approximate precession angles (radians) of one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approximations {
    /// EP small-amplitude estimate `Ω T_P`, eq. (delphiEP); `None` at `h = 0`,
    /// where it diverges (the pulsation there is anything but small).
    pub elliptic_parabolic: Option<f64>,
    /// Dullin–Giacobbe–Cushman, eq. (DulCush).
    pub dgc: f64,
    /// The alternative quadratic fit, eq. (Altform).
    pub alternative: f64,
    /// The optimal formula with parameter α, eq. (Optform).
    pub optimal: f64,
    /// Appendix C's best fit at `Z = N+`.
    pub appendix_c: f64,
}

impl Approximations {
    /// Evaluate every approximation for invariants `(n, j, h)` (in the
    /// accessible domain) and `α`.
    pub fn new(n: f64, j: f64, h: f64, alpha: Alpha) -> Approximations {
        let sign = sign_factor(j, h);
        let (ja, ha) = (j.abs(), h.abs());
        if ja == 0.0 {
            return Approximations {
                elliptic_parabolic: (ha > 0.0).then_some(0.0),
                dgc: 0.0,
                alternative: 0.0,
                optimal: 0.0,
                appendix_c: 0.0,
            };
        }
        let sqrt8_h = 2.0 * SQRT_2 * ha;
        Approximations {
            elliptic_parabolic: elliptic_parabolic(n, ja, ha).map(|v| sign * v),
            dgc: sign * (n.sqrt() * ja).atan2(sqrt8_h),
            alternative: sign * (ja * (n + ja).sqrt()).atan2(sqrt8_h),
            optimal: sign * (ja * (n + alpha.value() * ja).sqrt()).atan2(sqrt8_h),
            appendix_c: sign * appendix_c(n, ja, ha),
        }
    }
}

/// Eq. (delphiEP): `(π/3)(J/(√8 H)) (2N − √(N²+3J²)) / (N²+3J²)^{1/4}`, for
/// `J > 0`, `H ≥ 0`, with `2N − s = 3(N−J)(N+J)/(2N+s)` to avoid cancellation
/// near `J = N`.
fn elliptic_parabolic(n: f64, j: f64, h: f64) -> Option<f64> {
    if h == 0.0 {
        return None;
    }
    let s = (n * n + 3.0 * j * j).sqrt();
    let two_n_minus_s = 3.0 * (n - j) * (n + j) / (2.0 * n + s);
    let value = PI / 3.0 * (j / (2.0 * SQRT_2 * h)) * two_n_minus_s / s.sqrt();
    value.is_finite().then_some(value)
}

/// Appendix C, for `J > 0`, `H ≥ 0`:
///
/// `Δφ = ¼(2 atan(J(N+J)/(2√2 √(N+3J) H)) + π)
///       − H/(4√(J³−H²)) (2 atanh(J(5J+N)/(2√2 √(J³−H²) √(N+3J))) + iπ)`.
///
/// # Evaluation
/// With `c = J(5J+N)/(2√2 √(N+3J))` and `u = J³ − H²`, one finds
/// `c² − J³ = J²(J+N)²/(8(N+3J)) > 0`, so `|√u / c| < 1` wherever `u > 0`. Using
/// `atanh(z) = atanh(1/z) ± iπ/2`, the branch that makes the paper's expression
/// real turns the second term into `(H/(2c)) S(u/c²)` with
/// `S(w) = atanh(√w)/√w` for `w > 0`, `atan(√−w)/√−w` for `w < 0`, `S(0) = 1`:
/// an even, real-analytic function, so the formula is real and finite, with
/// no special case at `J³ = H²`. (Checked against a quadrature of Appendix C's
/// integral in the reference table.)
fn appendix_c(n: f64, j: f64, h: f64) -> f64 {
    let root_n3j = (n + 3.0 * j).sqrt();
    let first = 0.25 * (2.0 * (j * (n + j)).atan2(2.0 * SQRT_2 * root_n3j * h) + PI);
    if h == 0.0 {
        return first; // = π/2
    }
    let c = j * (5.0 * j + n) / (2.0 * SQRT_2 * root_n3j);
    // g = H/c and w = u/c² = J³/c² − g², with J³/c² = 8J(N+3J)/(5J+N)²: no
    // cube or square of a small J or H is formed, so nothing underflows.
    let g = h / c;
    let g_sq = g * g;
    let second = if !g_sq.is_finite() {
        // J next to 0, w ≈ −g²: (g/2) atan(g)/g, which is π/4 also where c
        // underflows and g is infinite.
        0.5 * g.atan()
    } else {
        let w = 8.0 * j * (n + 3.0 * j) / ((5.0 * j + n) * (5.0 * j + n)) - g_sq;
        let s = if w > 0.0 {
            let r = w.sqrt();
            r.atanh() / r
        } else if w < 0.0 {
            let r = (-w).sqrt();
            r.atan() / r
        } else {
            1.0
        };
        0.5 * g * s
    };
    let value = first - second;
    debug_assert!(value.is_finite() && value.abs() <= FRAC_PI_2 + 1e-12);
    value
}

/// Approximate pulsation amplitude, eq. (Papprox):
/// `P ≈ 1 − √(J²/N² + 4H²/(N² Z0))`, `Z0 = (N + α|J|)/2`. Not clamped: it turns
/// negative where the quadratic fit fails (large `H`), which is information.
pub fn pulsation_approx(n: f64, j: f64, h: f64, alpha: Alpha) -> f64 {
    let z0 = 0.5 * (n + alpha.value() * j.abs());
    1.0 - crate::solver::hypot::hypot(j.abs() / n, 2.0 * h.abs() / (n * z0.sqrt()))
}
