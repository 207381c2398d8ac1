//! Jacobi's `sn, cn, dn` for `m > 1/2` at a reduced argument `0 ≤ x ≤ K/2`,
//! by the theta-function quotients (DLMF 22.2.4–6) after Jacobi's imaginary
//! transformation (DLMF 20.7.30–33): series in the complementary nome
//! `q′ = exp(−πK/K′) < e^{−π}` of hyperbolic functions of `y = πx/(2K′)`, which
//! tend to `tanh`, `sech`, `sech` as `m → 1` and keep `cn`, `dn` accurate
//! where the AGM's `cos(am)` would cancel. Used by [`super::JacobiElliptic`].
//!
//! # References
//! DLMF §20.7, §22.2 (Reinhardt & Walker).

/// The complementary-nome series of one parameter `m > 1/2`.
#[derive(Debug, Clone, Copy)]
pub(super) struct ComplementarySeries {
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

impl ComplementarySeries {
    /// The series for `K = K(m)` (`k_complete`) and `K′ = K(1 − m)`
    /// (`k_complementary`).
    pub(super) fn new(k_complete: f64, k_complementary: f64) -> ComplementarySeries {
        let ln_q = -std::f64::consts::PI * k_complete / k_complementary;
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
        ComplementarySeries {
            ln_q,
            y_per_u: std::f64::consts::PI / (2.0 * k_complementary),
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
    pub(super) fn eval(&self, x: f64) -> (f64, f64, f64) {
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
