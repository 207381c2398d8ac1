//! Jacobi theta functions `θ1`, `θ4` of complex argument and real nome, and the
//! logarithmic derivatives built from them.
//!
//! Hand-written (no maintained Rust crate offers theta functions of complex
//! argument).
//!
//! # Parameters
//! The lattice ratio `τ = i t` with `t = K′/K > 0`, i.e. the nome
//! `q = exp(iπτ) = exp(−πK′/K)`, real in `(0, 1)`.
//!
//! # Method
//! The q-series (DLMF 20.2.1, 20.2.4) converge like `q^{n²}`. When `t < 1`
//! (`q > e^{−π} ≈ 0.043`, i.e. `m > 1/2`) the functions are evaluated through
//! Jacobi's imaginary transformation (DLMF 20.7.30, 20.7.33) with
//! `τ′ = −1/τ = i/t`, so the series in use always has `q ≤ e^{−π}` and needs
//! at most a handful of terms, also as `m → 1` (`q → 1`), where the direct
//! series would need hundreds of terms and lose digits to cancellation.
//! Each term is formed as `exp(ln q · (n+½)² ± (2n+1) Im z)` times a phase, so
//! nothing overflows for large `|Im z|`.
//!
//! # Domain
//! `t > 0`; `z` anywhere away from the zeros of the function whose logarithmic
//! derivative is taken.
//!
//! # References
//! DLMF §20.2, §20.7 (Walker); Whittaker & Watson ch. 21.

use num_complex::Complex64;
use std::f64::consts::PI;

/// Below this `t = K′/K` the imaginary transformation is used.
const TRANSFORM_BELOW: f64 = 1.0;

/// Relative size of the last series term kept.
const SERIES_EPS: f64 = 1e-18;

/// Maximum number of series terms (never needed: with `q ≤ e^{−π}`, seven
/// terms reach 10⁻⁶⁰).
const SERIES_MAX_TERMS: usize = 64;

/// `θ1(z|τ)` and its first three `z`-derivatives, by the direct q-series with
/// `ln q = −π t`.
fn theta1_series(z: Complex64, t: f64) -> [Complex64; 4] {
    let ln_q = -PI * t;
    let mut acc = [Complex64::new(0.0, 0.0); 4];
    for n in 0..SERIES_MAX_TERMS {
        let p = (2 * n + 1) as f64;
        let half = n as f64 + 0.5;
        let w = ln_q * half * half;
        let (s, c) = scaled_sin_cos(p, z, w);
        let sign = if n % 2 == 0 { 2.0 } else { -2.0 };
        // d^k/dz^k sin(pz) = p^k sin(pz + kπ/2).
        acc[0] += sign * s;
        acc[1] += sign * p * c;
        acc[2] -= sign * p * p * s;
        acc[3] -= sign * p * p * p * c;
        if term_is_negligible(w, p, z.im, n, ln_q, acc[0].norm().max(acc[1].norm())) {
            break;
        }
    }
    acc
}

/// `θ2(z|τ)` and its first `z`-derivative, direct q-series.
fn theta2_series(z: Complex64, t: f64) -> [Complex64; 2] {
    let ln_q = -PI * t;
    let mut acc = [Complex64::new(0.0, 0.0); 2];
    for n in 0..SERIES_MAX_TERMS {
        let p = (2 * n + 1) as f64;
        let half = n as f64 + 0.5;
        let w = ln_q * half * half;
        let (s, c) = scaled_sin_cos(p, z, w);
        acc[0] += 2.0 * c;
        acc[1] -= 2.0 * p * s;
        if term_is_negligible(w, p, z.im, n, ln_q, acc[0].norm()) {
            break;
        }
    }
    acc
}

/// `θ4(z|τ)` and its first `z`-derivative, direct q-series.
fn theta4_series(z: Complex64, t: f64) -> [Complex64; 2] {
    let ln_q = -PI * t;
    let mut acc = [Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.0)];
    for n in 1..SERIES_MAX_TERMS {
        let p = (2 * n) as f64;
        let w = ln_q * (n * n) as f64;
        let (s, c) = scaled_sin_cos(p, z, w);
        let sign = if n % 2 == 0 { 2.0 } else { -2.0 };
        acc[0] += sign * c;
        acc[1] -= sign * p * s;
        if term_is_negligible(w, p, z.im, n, ln_q, acc[0].norm()) {
            break;
        }
    }
    acc
}

/// `e^w sin(p z)` and `e^w cos(p z)` without overflow.
fn scaled_sin_cos(p: f64, z: Complex64, w: f64) -> (Complex64, Complex64) {
    let (sa, ca) = (p * z.re).sin_cos();
    let up = (w + p * z.im).exp();
    let down = (w - p * z.im).exp();
    let cosh = 0.5 * (up + down);
    let sinh = 0.5 * (up - down);
    (
        Complex64::new(sa * cosh, ca * sinh),
        Complex64::new(ca * cosh, -sa * sinh),
    )
}

/// The series has passed its largest term and the current one is negligible.
fn term_is_negligible(w: f64, p: f64, im: f64, n: usize, ln_q: f64, scale: f64) -> bool {
    let past_peak = ln_q * (2 * n + 2) as f64 + 2.0 * im.abs() < 0.0;
    past_peak && (w + p * im.abs()).exp() * p * p * p <= SERIES_EPS * scale
}

/// Theta functions of one lattice ratio `τ = i t`, choosing the direct or the
/// transformed series.
///
/// # Examples
/// ```
/// use num_complex::Complex64;
/// use swinging_spring::elliptic::Theta;
/// // θ1'/θ1 is odd and π-antiperiodic in the log: L1(z + π) = L1(z).
/// let theta = Theta::new(0.8);
/// let z = Complex64::new(0.3, 0.2);
/// let d = theta.log_deriv1(z)[0] - theta.log_deriv1(z + std::f64::consts::PI)[0];
/// assert!(d.norm() < 1e-13);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Theta {
    t: f64,
}

impl Theta {
    /// `t = K′/K > 0`.
    pub fn new(t: f64) -> Theta {
        Theta { t }
    }

    /// `t = Im τ`.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// `[L, L′, L″]` with `L = θ1′/θ1 (z|τ)`.
    ///
    /// # Formula
    /// Direct: from `θ1, θ1′, θ1″, θ1‴`. Transformed (DLMF 20.7.30):
    /// `θ1(z|τ) ∝ exp(iτ′z²/π) θ1(τ′z|τ′)`, so
    /// `L(z|τ) = 2iτ′z/π + τ′ L(τ′z|τ′)`, `L′ = 2iτ′/π + τ′² L′(τ′z|τ′)`,
    /// `L″ = τ′³ L″(τ′z|τ′)`.
    pub fn log_deriv1(&self, z: Complex64) -> [Complex64; 3] {
        if self.t >= TRANSFORM_BELOW {
            log_derivs(theta1_series(z, self.t))
        } else {
            let tau_p = Complex64::new(0.0, 1.0 / self.t);
            let [l, l1, l2] = log_derivs(theta1_series(tau_p * z, 1.0 / self.t));
            let a = 2.0 * Complex64::i() * tau_p / PI;
            [
                a * z + tau_p * l,
                a + tau_p * tau_p * l1,
                tau_p * tau_p * tau_p * l2,
            ]
        }
    }

    /// `θ4′/θ4 (z|τ)`.
    ///
    /// # Formula
    /// Transformed (DLMF 20.7.33): `θ4(z|τ) ∝ exp(iτ′z²/π) θ2(τ′z|τ′)`, so
    /// `θ4′/θ4 = 2iτ′z/π + τ′ θ2′/θ2 (τ′z|τ′)`.
    pub fn log_deriv4(&self, z: Complex64) -> Complex64 {
        if self.t >= TRANSFORM_BELOW {
            let [v, d] = theta4_series(z, self.t);
            d / v
        } else {
            let tau_p = Complex64::new(0.0, 1.0 / self.t);
            let [v, d] = theta2_series(tau_p * z, 1.0 / self.t);
            2.0 * Complex64::i() * tau_p * z / PI + tau_p * d / v
        }
    }

    /// `θ1(z|τ) / θ1′(0|τ)`.
    pub fn ratio1(&self, z: Complex64) -> Complex64 {
        if self.t >= TRANSFORM_BELOW {
            theta1_series(z, self.t)[0] / theta1_series(Complex64::new(0.0, 0.0), self.t)[1]
        } else {
            let tau_p = Complex64::new(0.0, 1.0 / self.t);
            let tp = 1.0 / self.t;
            let num = theta1_series(tau_p * z, tp)[0];
            let den = tau_p * theta1_series(Complex64::new(0.0, 0.0), tp)[1];
            (Complex64::i() * tau_p * z * z / PI).exp() * num / den
        }
    }

    /// `θ1‴(0|τ) / θ1′(0|τ)` (real).
    ///
    /// # Formula
    /// Transformed: `g(z) = exp(az²) θ1(τ′z|τ′)`, `a = iτ′/π`, has
    /// `g‴(0)/g′(0) = τ′² θ1‴(0|τ′)/θ1′(0|τ′) + 6a`.
    pub fn third_over_first_at_zero(&self) -> f64 {
        let zero = Complex64::new(0.0, 0.0);
        if self.t >= TRANSFORM_BELOW {
            let th = theta1_series(zero, self.t);
            (th[3] / th[1]).re
        } else {
            let tau_p = Complex64::new(0.0, 1.0 / self.t);
            let th = theta1_series(zero, 1.0 / self.t);
            (tau_p * tau_p * th[3] / th[1] + 6.0 * Complex64::i() * tau_p / PI).re
        }
    }
}

/// `[θ′/θ, (θ′/θ)′, (θ′/θ)″]` from `[θ, θ′, θ″, θ‴]`.
fn log_derivs(th: [Complex64; 4]) -> [Complex64; 3] {
    let l = th[1] / th[0];
    let r2 = th[2] / th[0];
    let r3 = th[3] / th[0];
    [l, r2 - l * l, r3 - 3.0 * r2 * l + 2.0 * l * l * l]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both branches describe the same function: at the switch they agree.
    #[test]
    fn direct_and_transformed_series_agree() {
        for &t in &[0.6, 0.9, 1.0, 1.3] {
            let z = Complex64::new(0.37, 0.41 * t);
            let direct = log_derivs(theta1_series(z, t));
            let tau_p = Complex64::new(0.0, 1.0 / t);
            let [l, l1, l2] = log_derivs(theta1_series(tau_p * z, 1.0 / t));
            let a = 2.0 * Complex64::i() * tau_p / PI;
            let transformed = [
                a * z + tau_p * l,
                a + tau_p * tau_p * l1,
                tau_p * tau_p * tau_p * l2,
            ];
            for k in 0..3 {
                assert!(
                    (direct[k] - transformed[k]).norm() < 1e-12 * direct[k].norm().max(1.0),
                    "t={t} k={k}"
                );
            }
            let d4 = {
                let [v, d] = theta4_series(z, t);
                d / v
            };
            let [v2, d2] = theta2_series(tau_p * z, 1.0 / t);
            let t4 = 2.0 * Complex64::i() * tau_p * z / PI + tau_p * d2 / v2;
            assert!((d4 - t4).norm() < 1e-12 * d4.norm().max(1.0), "θ4 t={t}");
            let th0 = theta1_series(Complex64::new(0.0, 0.0), t);
            let direct3 = (th0[3] / th0[1]).re;
            let th0p = theta1_series(Complex64::new(0.0, 0.0), 1.0 / t);
            let trans3 = (tau_p * tau_p * th0p[3] / th0p[1] + 6.0 * Complex64::i() * tau_p / PI).re;
            assert!(
                (direct3 - trans3).abs() < 1e-12 * direct3.abs().max(1.0),
                "θ1‴ t={t}"
            );
        }
    }
}
