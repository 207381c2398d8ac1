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
    complementary: Option<Complementary>,
}

/// The complementary-nome series used for `m > 1/2`.
#[derive(Debug, Clone, Copy)]
struct Complementary {
    /// `ln q′ = −πK/K′`.
    ln_q: f64,
    /// `π/(2K′)`.
    y_per_u: f64,
    /// `q′^{(n+½)²}` and `q′^{(n+1)²}`, `n = 0, 1, …`.
    q_half: [f64; COMPLEMENTARY_TERMS],
    q_int: [f64; COMPLEMENTARY_TERMS],
    /// `θ3(0|τ′)/θ4(0|τ′)`, `θ2(0|τ′)/θ4(0|τ′)`, `θ2(0|τ′)/θ3(0|τ′)`.
    c_sn: f64,
    c_cn: f64,
    c_dn: f64,
}

/// Terms of the complementary series. With `q′ ≤ e^{−π}` and `|u| ≤ K/2`
/// after reduction, term `n` is below `q′^{n² + n/2}` of the first: the
/// fourth is under 10⁻¹⁴, the fifth under 10⁻²⁴.
const COMPLEMENTARY_TERMS: usize = 5;

/// Above this `y`, powers of `e^y` could overflow before their tiny factors
/// `q′^{n²}` bring them down; each term is then formed as one exponential.
const COMPLEMENTARY_FAST_Y_MAX: f64 = 30.0;

impl Complementary {
    fn new(k: f64, k_big_prime: f64) -> Complementary {
        let ln_q = -std::f64::consts::PI * k / k_big_prime;
        let mut q_half = [0.0; COMPLEMENTARY_TERMS];
        let mut q_int = [0.0; COMPLEMENTARY_TERMS];
        let (mut t2, mut t3, mut t4) = (0.0, 1.0, 1.0);
        for n in 0..COMPLEMENTARY_TERMS {
            let half = n as f64 + 0.5;
            let n1 = (n + 1) as f64;
            q_half[n] = (ln_q * half * half).exp();
            q_int[n] = (ln_q * n1 * n1).exp();
            t2 += 2.0 * q_half[n];
            t3 += 2.0 * q_int[n];
            t4 += if n % 2 == 0 { -2.0 } else { 2.0 } * q_int[n];
        }
        Complementary {
            ln_q,
            y_per_u: std::f64::consts::PI / (2.0 * k_big_prime),
            q_half,
            q_int,
            c_sn: t3 / t4,
            c_cn: t2 / t4,
            c_dn: t2 / t3,
        }
    }

    /// `(sn, cn, dn)` at `0 ≤ x ≤ K/2`:
    /// `sn = c_sn S1/C2`, `cn = c_cn T4/(2 C2)`, `dn = c_dn T3/(2 C2)` with
    /// `S1 = Σ (−1)ⁿ q′^{(n+½)²} sinh((2n+1)y)`, `C2 = Σ q′^{(n+½)²} cosh((2n+1)y)`,
    /// `T3,4 = 1 + 2Σ (±1)ⁿ q′^{n²} cosh(2ny)`, `y = πx/(2K′)`.
    fn eval(&self, x: f64) -> (f64, f64, f64) {
        let y = self.y_per_u * x;
        let (s1, c2, t3, t4) = if y <= COMPLEMENTARY_FAST_Y_MAX {
            self.sums_by_powers(y)
        } else {
            self.sums_by_exponentials(y)
        };
        (
            self.c_sn * s1 / c2,
            self.c_cn * t4 / (2.0 * c2),
            self.c_dn * t3 / (2.0 * c2),
        )
    }

    /// The four sums by the recurrences `f((k+2)y) = 2 cosh(2y) f(ky) − f((k−2)y)`
    /// for `f = sinh, cosh`, started from `sinh y` and `cosh y`: relative
    /// accuracy of every term is kept for small `y`, with one `exp_m1`.
    fn sums_by_powers(&self, y: f64) -> (f64, f64, f64, f64) {
        let em1 = y.exp_m1();
        let e = em1 + 1.0;
        let sinh1 = 0.5 * (em1 + em1 / e);
        let cosh1 = 0.5 * (e + 1.0 / e);
        let two_cosh2 = 2.0 * (1.0 + 2.0 * sinh1 * sinh1);
        let mut s1 = self.q_half[0] * sinh1;
        let mut c2 = self.q_half[0] * cosh1;
        // odd multiples: (sinh, cosh) of (2n−1)y and (2n+1)y
        let (mut sinh_prev, mut sinh_cur) = (-sinh1, sinh1);
        let (mut cosh_prev, mut cosh_cur) = (cosh1, cosh1);
        // even multiples: cosh(2(n−1)y), cosh(2ny)
        let (mut even_prev, mut even_cur) = (1.0, 1.0);
        let (mut t3, mut t4) = (1.0, 1.0);
        for n in 0..COMPLEMENTARY_TERMS {
            let even_next = if n == 0 {
                0.5 * two_cosh2
            } else {
                two_cosh2 * even_cur - even_prev
            };
            even_prev = even_cur;
            even_cur = even_next;
            t3 += 2.0 * self.q_int[n] * even_cur;
            t4 += if n % 2 == 0 { -2.0 } else { 2.0 } * self.q_int[n] * even_cur;
            if n + 1 < COMPLEMENTARY_TERMS {
                let sinh_next = two_cosh2 * sinh_cur - sinh_prev;
                let cosh_next = two_cosh2 * cosh_cur - cosh_prev;
                sinh_prev = sinh_cur;
                sinh_cur = sinh_next;
                cosh_prev = cosh_cur;
                cosh_cur = cosh_next;
                let sign = if n % 2 == 0 { -1.0 } else { 1.0 };
                s1 += sign * self.q_half[n + 1] * sinh_cur;
                c2 += self.q_half[n + 1] * cosh_cur;
            }
        }
        (s1, c2, t3, t4)
    }

    /// The four sums with each term one exponential (large `y`, no overflow).
    fn sums_by_exponentials(&self, y: f64) -> (f64, f64, f64, f64) {
        let (mut s1, mut c2, mut t3, mut t4) = (0.0, 0.0, 1.0, 1.0);
        for n in 0..COMPLEMENTARY_TERMS {
            let half = n as f64 + 0.5;
            let p = (2 * n + 1) as f64;
            let w = self.ln_q * half * half;
            let up = (w + p * y).exp();
            let down = (w - p * y).exp();
            let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
            s1 += sign * 0.5 * (up - down);
            c2 += 0.5 * (up + down);
            let n1 = (n + 1) as f64;
            let w = self.ln_q * n1 * n1;
            let cosh = (w + 2.0 * n1 * y).exp() + (w - 2.0 * n1 * y).exp();
            t3 += cosh;
            t4 += if n % 2 == 0 { -cosh } else { cosh };
        }
        (s1, c2, t3, t4)
    }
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
            let k_big_prime = super::complete_k(m)?;
            Some(Complementary::new(quarter.hi, k_big_prime))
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
