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
/// # Accuracy
/// Residuals of exact identities against Jacobi's `sn, cn, dn`
/// ([`JacobiElliptic`](super::JacobiElliptic)) and `ellip`'s Carlson
/// integrals (the unit tests of this module: `t` from 0.10 to 5.3, i.e. `m`
/// from 2⁻²⁰ to `1 − 2⁻⁴⁰`, on the real axis and across the period strip), in
/// units of ε relative to `max(1, |value|)` (`θ4′/θ4` on the real axis
/// relative to `(2K/π) max(1, u)`, the size of the reference's terms): the
/// largest over the checks each function enters, rounded up. They include the
/// error of the other side (measured; the tests allow 128 ε, and 8192 ε for
/// `L″`):
///
/// | | direct (`t ≥ 1`) | transformed (`t < 1`) |
/// |---|---|---|
/// | `L = θ1′/θ1` ([`Theta::log_deriv1`]) | 6.2 | 11.4 |
/// | `L′` | 7.0 | 32.7 |
/// | `L″` | 13.1 | 3700 |
/// | `θ4′/θ4` ([`Theta::log_deriv4`]) | 2.6 | 3.1 |
/// | `θ1/θ1′(0)` ([`Theta::ratio1`]) | 4.3 | 3.4 |
/// | `θ1‴(0)/θ1′(0)` ([`Theta::third_over_first_at_zero`]) | 1.0 | 2.5 |
///
/// `L″` loses digits in the transformed branch as `t → 0`: it is formed as
/// `θ‴/θ − 3 (θ″/θ) L + 2 L³` at `τ′z`, far off the real axis, where it is
/// exponentially small beside its terms (2060 ε on the real axis at
/// `t ≈ 0.10`, 3700 ε between `z` and `z + πτ`). Against mpmath, through
/// [`Weierstrass`](super::Weierstrass) and [`jacobi_zeta`](super::jacobi_zeta),
/// see their accuracy.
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
    //! The public functions of both branches (direct for `t ≥ 1`, transformed
    //! for `t < 1`) against values computed without theta functions, through
    //! identities that hold exactly: Jacobi's `sn, cn, dn` ([`JacobiElliptic`],
    //! itself checked against mpmath in `tests/elliptic/jacobi_table.rs`) and
    //! `ellip`'s Carlson integrals.

    use super::*;
    use crate::elliptic::{complete_e, complete_k, JacobiElliptic, JacobiValues};
    use std::f64::consts::FRAC_PI_2;

    /// Parameters `m` with exact complements `1 − m`, from `t = K′/K ≈ 5.3`
    /// (direct series) through `t = 1` (the switch) to `t ≈ 0.10` (transformed).
    const PARAMETERS: [f64; 9] = [
        1.0 / 1048576.0, // 2⁻²⁰
        0.125,
        0.25,
        0.375,
        0.5,
        0.625,
        0.875,
        0.99609375,                  // 1 − 2⁻⁸
        1.0 - 1.0 / 1099511627776.0, // 1 − 2⁻⁴⁰
    ];

    /// Largest residual accepted, in units of ε relative to the scale of each
    /// check (measured: at most 33 ε, `L′` at `z + πτ` for `t ≈ 0.10`).
    const TOL_EPS: f64 = 128.0;

    /// The same for `L″ = (θ1′/θ1)″`: the transformed branch forms it as
    /// `θ‴/θ − 3 (θ″/θ) L + 2 L³` at `τ′z`, far off the real axis, where it is
    /// exponentially small beside its terms (measured at `t ≈ 0.10`: 2060 ε on
    /// the real axis, 3700 ε between `z` and `z + πτ`, relative to
    /// `max(1, |L″|)`; `Weierstrass::wp_prime` inherits it).
    const TOL_L2_EPS: f64 = 8192.0;

    /// `K`, `E` and the functions of one parameter `m`.
    struct OneParameter {
        m: f64,
        k_complete: f64,
        e_complete: f64,
        theta: Theta,
        jacobi: JacobiElliptic,
    }

    fn parameters() -> impl Iterator<Item = OneParameter> {
        PARAMETERS.iter().map(|&m| {
            let (k, k_prime) = (complete_k(1.0 - m).unwrap(), complete_k(m).unwrap());
            OneParameter {
                m,
                k_complete: k,
                e_complete: complete_e(1.0 - m).unwrap(),
                theta: Theta::new(k_prime / k),
                jacobi: JacobiElliptic::new(m).unwrap(),
            }
        })
    }

    /// Assert `|got − want| ≤ tol_eps · ε · scale` for the functions `theta`.
    fn check_within(
        what: &str,
        theta: &Theta,
        (got, want): (Complex64, Complex64),
        scale: f64,
        tol_eps: f64,
    ) {
        let err = (got - want).norm() / (f64::EPSILON * scale);
        let branch = if theta.t() >= TRANSFORM_BELOW {
            "direct"
        } else {
            "transformed"
        };
        assert!(
            err <= tol_eps,
            "{what}, t = {} ({branch}): {got} vs {want}, {err:.1} ε",
            theta.t()
        );
    }

    /// [`check_within`] relative to `max(1, |want|)`, within [`TOL_EPS`].
    fn check(what: &str, theta: &Theta, got: Complex64, want: Complex64) {
        check_within(what, theta, (got, want), want.norm().max(1.0), TOL_EPS);
    }

    fn real(x: f64) -> Complex64 {
        Complex64::new(x, 0.0)
    }

    /// `E(am u | m)` for `0 < am u < π` from `sn, cn, dn` by Carlson's
    /// `R_F`, `R_D` (DLMF 19.25.9), reflected through `E(π − φ) = 2E − E(φ)`.
    fn incomplete_e(f: &JacobiValues, m: f64, e: f64) -> f64 {
        let (c, d) = (f.cn * f.cn, f.dn * f.dn);
        let rf = ellip::elliprf(c, d, 1.0).unwrap();
        let rd = ellip::elliprd(c, d, 1.0).unwrap();
        let part = f.sn * rf - m / 3.0 * f.sn * f.sn * f.sn * rd;
        if f.cn >= 0.0 {
            part
        } else {
            2.0 * e - part
        }
    }

    /// On the real axis, with `v = πu/(2K)` and `s = 2K/π`:
    /// `L − θ4′/θ4 = s cn dn/sn` (from `sn = (θ3/θ2) θ1/θ4`, DLMF 22.2.4);
    /// `θ4′/θ4 = s Z(u)` with `Z(u) = E(am u | m) − (E/K) u` (DLMF 22.16.32),
    /// a difference of terms as large as `u`, so its residual is measured
    /// relative to `s max(1, u)`; `L′ = −s² (1/sn² + E/K − 1)` and
    /// `L″ = 2 s³ cn dn/sn³` (`℘ = e3 + (e1 − e3)/sn²` with `e1 − e3 = 1`,
    /// DLMF 23.6.16, and `℘`, `℘′` by `L′`, `L″` as in `Weierstrass`).
    #[test]
    fn real_axis_matches_jacobi_functions() {
        for p in parameters() {
            let s = 2.0 * p.k_complete / PI;
            for x in [0.03, 0.2, 0.5, 0.77, 1.0, 1.6] {
                let u = x * p.k_complete;
                let v = real(u / s);
                let f = p.jacobi.eval(u);
                let [l, l1, l2] = p.theta.log_deriv1(v);
                let l4 = p.theta.log_deriv4(v);
                let z = incomplete_e(&f, p.m, p.e_complete) - p.e_complete / p.k_complete * u;
                let scale = s * u.max(1.0);
                check_within("θ4′/θ4", &p.theta, (l4, real(s * z)), scale, TOL_EPS);
                check("L − θ4′/θ4", &p.theta, l - l4, real(s * f.cn * f.dn / f.sn));
                let want = -s * s * (1.0 / (f.sn * f.sn) + p.e_complete / p.k_complete - 1.0);
                check("L′", &p.theta, l1, real(want));
                let want = real(2.0 * s * s * s * f.cn * f.dn / (f.sn * f.sn * f.sn));
                check_within("L″", &p.theta, (l2, want), want.norm().max(1.0), TOL_L2_EPS);
            }
        }
    }

    /// `θ1‴(0)/θ1′(0) = −12 K (E − e1 K)/π²` with `e1 = (2 − m)/3`, i.e.
    /// `η1 = E − e1 ω1` for `e1 − e3 = 1` (DLMF 23.6.13, 23.6.19 with 19.2);
    /// `θ1(π/2)/θ1′(0) = 1/(θ3 θ4) = (π/(2K)) (1 − m)^{−1/4}` (DLMF 20.4.6,
    /// 22.2.2).
    #[test]
    fn values_at_zero_and_half_period() {
        for p in parameters() {
            let e1 = (2.0 - p.m) / 3.0;
            let want = -12.0 * p.k_complete * (p.e_complete - e1 * p.k_complete) / (PI * PI);
            let got = p.theta.third_over_first_at_zero();
            check("θ1‴/θ1′", &p.theta, real(got), real(want));
            let want = PI / (2.0 * p.k_complete) * (1.0 - p.m).powf(-0.25);
            let got = p.theta.ratio1(real(FRAC_PI_2));
            check("θ1(π/2)/θ1′(0)", &p.theta, got, real(want));
        }
    }

    /// Off the real axis, across the period strip `|Im z| ≲ πt/2`, Jacobi's
    /// quasi-periodicity (DLMF 20.2.9, 20.2.12, with `πτ = iπt`, `q = e^{−πt}`):
    /// `θ1(z + πτ) = −q⁻¹ e^{−2iz} θ1(z)`, likewise `θ4`, so `L` and `θ4′/θ4`
    /// gain `−2i` and `L′`, `L″` are periodic; and
    /// `θ4(z + πτ/2) = i q^{−1/4} e^{−iz} θ1(z)` links `θ4′/θ4` to `L`.
    #[test]
    fn quasi_periods_off_the_real_axis() {
        let i = Complex64::i();
        for p in parameters() {
            let th = &p.theta;
            let t = th.t();
            let shift = Complex64::new(0.0, PI * t);
            for (x, y) in [(0.37, 0.13), (1.1, -0.2), (-0.6, 0.31)] {
                let z = Complex64::new(x, (y - FRAC_PI_2) * t);
                let [l, l1, l2] = th.log_deriv1(z);
                let [ls, l1s, l2s] = th.log_deriv1(z + shift);
                check("L(z + πτ)", th, ls, l - 2.0 * i);
                check("L′(z + πτ)", th, l1s, l1);
                check_within("L″(z + πτ)", th, (l2s, l2), l2.norm().max(1.0), TOL_L2_EPS);
                let l4 = th.log_deriv4(z);
                check("θ4′/θ4(z + πτ)", th, th.log_deriv4(z + shift), l4 - 2.0 * i);
                let w = z + 0.5 * shift;
                check(
                    "θ4′/θ4(w + πτ/2)",
                    th,
                    th.log_deriv4(w + 0.5 * shift),
                    th.log_deriv1(w)[0] - i,
                );
                let want = -(PI * t - 2.0 * i * z).exp() * th.ratio1(z);
                let pair = (th.ratio1(z + shift), want);
                check_within("θ1(z + πτ)/θ1′(0)", th, pair, want.norm(), TOL_EPS);
            }
        }
    }

    /// At the switch `t = 1` the two branches give the same values.
    #[test]
    fn branches_agree_at_the_switch() {
        let d = Theta::new(TRANSFORM_BELOW);
        let t = Theta::new(TRANSFORM_BELOW * (1.0 - f64::EPSILON));
        for z in [Complex64::new(0.37, 0.41), Complex64::new(1.2, -0.2)] {
            let (a, b) = (d.log_deriv1(z), t.log_deriv1(z));
            for k in 0..3 {
                check("log_deriv1 at the switch", &t, b[k], a[k]);
            }
            check(
                "log_deriv4 at the switch",
                &t,
                t.log_deriv4(z),
                d.log_deriv4(z),
            );
            check("ratio1 at the switch", &t, t.ratio1(z), d.ratio1(z));
        }
        let (a, b) = (d.third_over_first_at_zero(), t.third_over_first_at_zero());
        check("θ1‴/θ1′ at the switch", &t, real(b), real(a));
    }
}
