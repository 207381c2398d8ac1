//! Jacobi elliptic functions `sn, cn, dn, am` of real argument.
//!
//! Hand-written: no maintained Rust crate offers them (`special`, `puruspe`,
//! `statrs` and `russell_lab` have none, and `scirs2-special`'s `jacobi_sn` is
//! wrong for `|u| ≥ 1`).
//!
//! # Method
//! For `m ≤ 1/2`, the arithmetic–geometric mean (descending Landen
//! transformation, DLMF §22.20(ii)); for `m > 1/2`, the theta-function
//! quotients (DLMF 22.2.4–6) after Jacobi's imaginary transformation
//! (DLMF 20.7.30–33), i.e. rapidly convergent series in the complementary nome
//! `q′ = exp(−πK/K′) < e^{−π}` of hyperbolic functions of `y = πu/(2K′)`, which
//! tend to `tanh`, `sech`, `sech` as `m → 1` and keep `cn`, `dn` accurate where
//! the AGM's `cos(am)` would cancel. Both follow an argument reduction in
//! double-double arithmetic:
//! `u = r + 2kK` with `|r| ≤ K` (`K` known to about 32 digits), then, for
//! `|r| > K/2`, the quarter-period reflection `t = K − |r|`,
//! `sn r = cn t / dn t`, `cn r = k′ sn t / dn t`, `dn r = k′ / dn t`
//! (DLMF 22.4.3), so the AGM or the series only ever sees `|t| ≤ K/2`, where
//! `cn` and `dn` are bounded away from zero. This keeps `cn` accurate to a few
//! ulps near its zeros, and the reduction, with `K` to about 32 digits, keeps
//! `sn, cn, dn` accurate for `|u|` up to about `10¹⁵ K` by construction
//! (measured up to `2²⁰ K`: see [`JacobiElliptic`]'s accuracy).
//!
//! # Domain
//! `0 ≤ m < 1`, `u` finite.
//!
//! # References
//! DLMF §22.20 (Reinhardt & Walker); Abramowitz & Stegun 16.4.

use super::double_double::DoubleDouble;
use super::jacobi_complementary::ComplementarySeries;
use super::EllipticError;

/// Maximum number of AGM steps. The AGM converges quadratically; even for
/// `1 − m = 10⁻³⁰⁰` it needs fewer than 15 steps.
const AGM_MAX_STEPS: usize = 24;

/// `sn, cn, dn` and the amplitude `am` at one argument.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JacobiValues {
    /// `sn(u | m)`.
    pub sn: f64,
    /// `cn(u | m)`.
    pub cn: f64,
    /// `dn(u | m)`.
    pub dn: f64,
    /// `am(u | m)`, continuous in `u`, `am(u + 2K) = am(u) + π`.
    pub am: f64,
}

/// The Jacobi elliptic functions of one parameter `m`, with everything that
/// does not depend on the argument precomputed (AGM coefficients or the
/// complementary series' constants, `K` in double-double), so that each
/// evaluation costs one AGM descent or one short series.
///
/// # Accuracy
/// Against `tests/data/jacobi_reference.csv` (mpmath at 50 digits; 330 rows:
/// 11 parameters `m` from 0 to `1 − 2⁻⁴⁰`, `|u|` up to `2²⁰ K`, including the
/// doubles nearest `cK` where `sn` or `cn` vanishes), in units of ε relative to
/// the value, `am` relative to `max(1, |am|)`, rounded up (measured; the test
/// allows 8 ε):
///
/// | | `sn` | `cn` | `dn` | `am` |
/// |---|---|---|---|---|
/// | `m ≤ 1/2` (AGM descent) | 1.3 | 2.4 | 1.4 | 1.0 |
/// | `m > 1/2` (complementary series) | 3.7 | 6.0 | 5.3 | 0.95 |
///
/// [`JacobiElliptic::quarter_period`] is the correctly rounded `K` at all 11
/// parameters. No table reaches `1 − m < 2⁻⁴⁰` (the range of
/// [`JacobiElliptic::with_complement`] next to the homoclinic orbit).
///
/// # Examples
/// ```
/// use swinging_spring::elliptic::JacobiElliptic;
/// let f = JacobiElliptic::new(0.5).unwrap();
/// let v = f.eval(0.3);
/// assert!((v.sn * v.sn + v.cn * v.cn - 1.0).abs() < 1e-15);
/// assert!((v.dn * v.dn + 0.5 * v.sn * v.sn - 1.0).abs() < 1e-15);
/// // Period 4K:
/// let w = f.eval(0.3 + 4.0 * f.quarter_period());
/// assert!((w.sn - v.sn).abs() < 1e-15);
/// ```
#[derive(Debug, Clone)]
pub struct JacobiElliptic {
    m: f64,
    k_prime: f64,
    quarter: DoubleDouble,
    steps: usize,
    a: [f64; AGM_MAX_STEPS + 1],
    c: [f64; AGM_MAX_STEPS + 1],
    /// The complementary-nome series, for `m > 1/2`.
    complementary: Option<ComplementarySeries>,
}

impl JacobiElliptic {
    /// Prepare the functions of parameter `m ∈ [0, 1)`.
    pub fn new(m: f64) -> Result<Self, EllipticError> {
        Self::build(m, 1.0 - m, DoubleDouble::diff(1.0, m))
    }

    /// Prepare the functions given both `m` and `mc = 1 − m`, when the caller
    /// knows `mc` more accurately than `1 − m` would give it.
    ///
    /// # Domain
    /// `0 ≤ m ≤ 1`, `0 < mc ≤ 1`, `m + mc = 1` to rounding: `m = 1` is the
    /// rounding of `1 − mc` for `mc < ε/2`, and the functions are those of
    /// `mc` (next to the homoclinic orbit, where the roots give `mc` to full
    /// relative precision).
    pub fn with_complement(m: f64, mc: f64) -> Result<Self, EllipticError> {
        Self::build(m, mc, DoubleDouble::from_f64(mc))
    }

    fn build(m: f64, mc: f64, mc_dd: DoubleDouble) -> Result<Self, EllipticError> {
        if !((0.0..=1.0).contains(&m) && mc > 0.0 && mc <= 1.0) {
            return Err(EllipticError("jacobi: need 0 ≤ m ≤ 1 and 0 < 1 − m ≤ 1"));
        }
        let k_prime = mc.sqrt();
        let mut a = [0.0; AGM_MAX_STEPS + 1];
        let mut c = [0.0; AGM_MAX_STEPS + 1];
        a[0] = 1.0;
        c[0] = m.sqrt();
        let mut b = k_prime;
        let mut steps = 0;
        while steps < AGM_MAX_STEPS && c[steps] > f64::EPSILON * a[steps] {
            let (an, bn) = (a[steps], b);
            a[steps + 1] = 0.5 * (an + bn);
            c[steps + 1] = 0.5 * (an - bn);
            b = (an * bn).sqrt();
            steps += 1;
        }
        let quarter = quarter_period_dd(mc_dd);
        let complementary = if m > 0.5 {
            let k_complementary = super::complete_k(m)?;
            Some(ComplementarySeries::new(quarter.hi, k_complementary))
        } else {
            None
        };
        Ok(JacobiElliptic {
            m,
            k_prime,
            quarter,
            steps,
            a,
            c,
            complementary,
        })
    }

    /// The parameter `m`.
    pub fn m(&self) -> f64 {
        self.m
    }

    /// The quarter period `K(m)`.
    pub fn quarter_period(&self) -> f64 {
        self.quarter.hi
    }

    /// Split `u = 2kK + r` with `|r| ≤ K`, the reduction done in
    /// double-double arithmetic (exact to about 10⁻³² relative in `K`).
    ///
    /// # Examples
    /// ```
    /// use swinging_spring::elliptic::JacobiElliptic;
    /// let f = JacobiElliptic::new(0.5).unwrap();
    /// let (k, r) = f.reduce(7.0 * f.quarter_period() + 0.25);
    /// assert_eq!(k, 4.0);
    /// assert!((r - (0.25 - f.quarter_period())).abs() < 1e-14);
    /// ```
    pub fn reduce(&self, u: f64) -> (f64, f64) {
        let half_period = self.quarter.mul_f64(2.0);
        let k = (u / half_period.hi).round();
        let r = DoubleDouble::from_f64(u) - half_period.mul_f64(k);
        (k, r.to_f64())
    }

    /// `sn, cn, dn, am` at `u` (NaN for non-finite `u`).
    ///
    /// # Special cases
    /// `m = 0`: `sin u, cos u, 1, u`.
    pub fn eval(&self, u: f64) -> JacobiValues {
        if !u.is_finite() {
            return JacobiValues {
                sn: f64::NAN,
                cn: f64::NAN,
                dn: f64::NAN,
                am: f64::NAN,
            };
        }
        if self.m == 0.0 {
            let (sn, cn) = u.sin_cos();
            return JacobiValues {
                sn,
                cn,
                dn: 1.0,
                am: u,
            };
        }
        // u = r + 2kK, |r| ≤ K, in double-double.
        let half_period = self.quarter.mul_f64(2.0);
        let k = (u / half_period.hi).round();
        let r = DoubleDouble::from_f64(u) - half_period.mul_f64(k);
        let negative = r.hi < 0.0;
        let r_abs = if negative { -r } else { r };
        let (mut sn, cn, dn) = if r_abs.hi <= 0.5 * self.quarter.hi {
            self.sn_cn_dn_reduced(r_abs.to_f64())
        } else {
            let t = (self.quarter - r_abs).to_f64();
            let (sn_t, cn_t, dn_t) = self.sn_cn_dn_reduced(t);
            (cn_t / dn_t, self.k_prime * sn_t / dn_t, self.k_prime / dn_t)
        };
        let mut cn = cn;
        let mut am = sn.atan2(cn);
        if negative {
            sn = -sn;
            am = -am;
        }
        if k % 2.0 != 0.0 {
            sn = -sn;
            cn = -cn;
        }
        am += k * std::f64::consts::PI;
        JacobiValues { sn, cn, dn, am }
    }

    /// `(sn, cn, dn)` at a reduced argument `0 ≤ x ≤ K/2`: by the
    /// complementary-nome theta series for `m > 1/2`, by the AGM descent
    /// otherwise.
    fn sn_cn_dn_reduced(&self, x: f64) -> (f64, f64, f64) {
        match &self.complementary {
            Some(series) => series.eval(x),
            None => self.agm_descent(x),
        }
    }

    /// The AGM descent for `0 ≤ x ≤ K/2` (DLMF 22.20.4–6).
    fn agm_descent(&self, x: f64) -> (f64, f64, f64) {
        let n = self.steps;
        let mut phi = (2f64).powi(n as i32) * self.a[n] * x;
        let mut phi_prev = phi;
        for i in (1..=n).rev() {
            phi_prev = phi;
            phi = 0.5 * (phi + (self.c[i] / self.a[i] * phi.sin()).asin());
        }
        let (sn, cn) = phi.sin_cos();
        let dn = if n == 0 {
            1.0
        } else {
            cn / (phi_prev - phi).cos()
        };
        (sn, cn, dn)
    }
}

/// `K = π / (2 AGM(1, k′))` in double-double arithmetic, from `mc = k′²`.
fn quarter_period_dd(mc: DoubleDouble) -> DoubleDouble {
    let mut a = DoubleDouble::from_f64(1.0);
    let mut b = mc.sqrt();
    for _ in 0..AGM_MAX_STEPS * 2 {
        let next = (a + b).mul_f64(0.5);
        let diff = (a - b).hi.abs();
        b = (a * b).sqrt();
        a = next;
        if diff <= 1e-32 * a.hi {
            break;
        }
    }
    DoubleDouble::FRAC_PI_2 / a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_period_matches_ellip() {
        for m in [0.0, 0.1, 0.5, 0.9, 0.999999] {
            let f = JacobiElliptic::new(m).expect("m");
            let k = ellip::ellipk(m).expect("K");
            assert!(
                (f.quarter_period() - k).abs() <= 4.0 * f64::EPSILON * k,
                "m={m}"
            );
        }
    }

    #[test]
    fn special_values() {
        let f = JacobiElliptic::new(0.7).expect("m");
        let k = f.quarter_period();
        let at_k = f.eval(k);
        assert!((at_k.sn - 1.0).abs() < 1e-15);
        assert!(at_k.cn.abs() < 1e-15);
        assert!((at_k.dn - 0.3f64.sqrt()).abs() < 1e-15);
        assert!((at_k.am - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(f.eval(0.0).sn, 0.0);
        assert_eq!(f.eval(0.0).dn, 1.0);
    }
}
