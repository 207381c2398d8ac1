//! Weierstrass `℘, ℘′, ζ, σ` of complex argument for a lattice with three real
//! roots `e1 > e2 > e3` (the case of the swinging spring), through theta
//! functions.
//!
//! # Parameters
//! `e1 − e3 > 0` and the complete integrals `K = K(m)`, `K′ = K(1 − m)` of
//! `m = (e2 − e3)/(e1 − e3)`. The half-periods are `ω1 = K/√(e1−e3)` (real) and
//! `ω3 = iK′/√(e1−e3)` (Gradshteyn & Ryzhik p. 919), `ω2 = −ω1 − ω3`, so
//! `Im(ω3/ω1) > 0`: the convention of the paper (footnote to eq. delphi1).
//!
//! # Formula
//! With `v = πz/(2ω1)`, `τ = ω3/ω1`, `L = θ1′/θ1` (DLMF 23.6.13–16 rearranged):
//! `η1 = ζ(ω1) = −(π²/(12ω1)) θ1‴(0)/θ1′(0)`,
//! `ζ(z) = η1 z/ω1 + (π/(2ω1)) L(v)`,
//! `℘(z) = −η1/ω1 − (π/(2ω1))² L′(v)`, `℘′(z) = −(π/(2ω1))³ L″(v)`,
//! `σ(z) = (2ω1/π) exp(η1 z²/(2ω1)) θ1(v)/θ1′(0)`.
//!
//! # Special cases
//! `℘(ωi) = ei` (pompom); `ζ(z + 2ω1) = ζ(z) + 2η1` (zetaper);
//! `ω1 ζ(ω2) − ω2 ζ(ω1) = iπ/2` (ozoz). All are tested.
//!
//! # References
//! DLMF §23.6 (Walker); Whittaker & Watson ch. 20; Lawden ch. 6.

use super::Theta;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The Weierstrass functions of one lattice.
///
/// # Accuracy
/// Against `tests/data/weierstrass_reference.csv` (mpmath at 80 digits; 37
/// lattices of the swinging spring, `m` from 7.1·10⁻¹⁰ to `1 − 2.1·10⁻¹²`,
/// `K′/K` from 0.106 to 7.59), at the points the precession uses (`κ±` on the
/// segment from `ω1` to `ω1 + ω3`), in units of ε relative to
/// `max(1, |value|)`, rounded up (measured; the test allows 10⁻¹³, about
/// 450 ε):
///
/// | `ω1` | `ω3` | `η1` | `ζ(κ±)` | `℘(κ±) = e±` | `℘′(κ±) = 2iH/N^{3/2}` |
/// |------|------|------|---------|--------------|------------------------|
/// | 1.0  | 0.93 | 0.87 | 2.1     | 3.3          | 7.5                    |
///
/// `σ` is in no table: `σ(z + 2ω1) = −e^{2η1(z + ω1)} σ(z)` holds to 54 ε
/// relative at seven lattices, `m` from 10⁻⁶ to `1 − 10⁻⁹` (measured; the test
/// allows 10⁻¹²). `℘′` inherits the loss of `(θ1′/θ1)″` described in
/// [`Theta`]'s accuracy as `K′/K → 0`.
///
/// # Examples
/// ```
/// use num_complex::Complex64;
/// use swinging_spring::elliptic::{complete_k, Weierstrass};
/// // e1 − e3 = 1, m = 1/2: ℘(ω1) = e1.
/// let k = complete_k(0.5).unwrap();
/// let w = Weierstrass::new(1.0, k, k);
/// let e1 = (2.0 - 0.5) / 3.0; // e1 − e3 = 1, e2 − e3 = 1/2, e1 + e2 + e3 = 0
/// assert!((w.wp(Complex64::new(w.omega1(), 0.0)).re - e1).abs() < 1e-14);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Weierstrass {
    omega1: f64,
    omega3_im: f64,
    eta1: f64,
    theta: Theta,
}

impl Weierstrass {
    /// The lattice with `e1 − e3`, `K = K(m)` (`k_complete`) and
    /// `K′ = K(1 − m)` (`k_complementary`).
    pub fn new(e1_minus_e3: f64, k_complete: f64, k_complementary: f64) -> Weierstrass {
        let root = e1_minus_e3.sqrt();
        let omega1 = k_complete / root;
        let theta = Theta::new(k_complementary / k_complete);
        let eta1 = -(PI * PI / (12.0 * omega1)) * theta.third_over_first_at_zero();
        Weierstrass {
            omega1,
            omega3_im: k_complementary / root,
            eta1,
            theta,
        }
    }

    /// `ω1` (real).
    pub fn omega1(&self) -> f64 {
        self.omega1
    }

    /// `ω3` (purely imaginary).
    pub fn omega3(&self) -> Complex64 {
        Complex64::new(0.0, self.omega3_im)
    }

    /// `ω2 = −ω1 − ω3`.
    pub fn omega2(&self) -> Complex64 {
        Complex64::new(-self.omega1, -self.omega3_im)
    }

    /// `η1 = ζ(ω1)` (real).
    pub fn eta1(&self) -> f64 {
        self.eta1
    }

    fn v(&self, z: Complex64) -> Complex64 {
        z * (PI / (2.0 * self.omega1))
    }

    /// `ζ(z)`.
    pub fn zeta(&self, z: Complex64) -> Complex64 {
        let [l, _, _] = self.theta.log_deriv1(self.v(z));
        z * (self.eta1 / self.omega1) + l * (PI / (2.0 * self.omega1))
    }

    /// `℘(z)`.
    pub fn wp(&self, z: Complex64) -> Complex64 {
        let [_, l1, _] = self.theta.log_deriv1(self.v(z));
        let s = PI / (2.0 * self.omega1);
        Complex64::new(-self.eta1 / self.omega1, 0.0) - l1 * (s * s)
    }

    /// `℘′(z)`.
    pub fn wp_prime(&self, z: Complex64) -> Complex64 {
        let [_, _, l2] = self.theta.log_deriv1(self.v(z));
        let s = PI / (2.0 * self.omega1);
        -l2 * (s * s * s)
    }

    /// `σ(z)`.
    pub fn sigma(&self, z: Complex64) -> Complex64 {
        let gauss = (z * z * (self.eta1 / (2.0 * self.omega1))).exp();
        gauss * self.theta.ratio1(self.v(z)) * (2.0 * self.omega1 / PI)
    }
}
