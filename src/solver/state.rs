//! Validated states of the three-wave system: invariants `{n, j, h}` or complex
//! amplitudes `{a, b, c}` ("parse, don't validate": the constructors return
//! `Result`, and an [`Invariants`] value always lies in the accessible domain).

use super::error::{InvalidInput, InvalidKind};
use super::tol::{H_MAX_ACCEPT_REL, J_MIN_REL, N_MAX, N_MIN};
use num_complex::Complex64;

/// The invariants of the three-wave equations (TWEa)–(TWEc):
/// `N = |A|²+|B|²+2|C|²` (Nconstant), `J = |A|²−|B|²` (Jconstant),
/// `H = Re(A B C*)` (Hconstant).
///
/// # Domain
/// `n ∈ [N_MIN, N_MAX]`, `|j| ≤ n`, `|h| ≤ h_max(n, j)` (all finite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Invariants {
    n: f64,
    j: f64,
    h: f64,
    /// `h_max(n, j)`, computed once by the validation that needs it.
    h_max: f64,
}

impl Invariants {
    /// Validate `(n, j, h)`. Nothing is clamped: a value out of range is an
    /// error naming the field and the bound.
    ///
    /// # Examples
    /// ```
    /// use swinging_spring::solver::Invariants;
    /// assert!(Invariants::new(1.0, 0.3, 0.05).is_ok());
    /// let err = Invariants::new(1.0, 0.5, 0.2).unwrap_err();
    /// assert_eq!(err.field, "h");
    /// assert!(err.message.contains("exceeds h_max(n=1, j=0.5) = 0.0993"));
    /// ```
    pub fn new(n: f64, j: f64, h: f64) -> Result<Self, InvalidInput> {
        let n = InvalidInput::finite("n", n)?;
        let j = InvalidInput::finite("j", j)?;
        let h = InvalidInput::finite("h", h)?;
        check_n_range("n", n)?;
        if j.abs() > n {
            return Err(InvalidInput::new(
                "j",
                InvalidKind::OutOfRange,
                format!("|j| = {} exceeds n = {n}: |j| ≤ n is required", j.abs()),
            ));
        }
        if j != 0.0 && j.abs() < J_MIN_REL * n {
            return Err(InvalidInput::new(
                "j",
                InvalidKind::OutOfRange,
                format!(
                    "|j|/n = {:e} is below {J_MIN_REL:e}, where doubles no longer resolve the \
                     envelope: give j = 0 (the planar limit) or |j| ≥ {J_MIN_REL:e}·n",
                    j.abs() / n
                ),
            ));
        }
        let h_max = h_max(n, j);
        if h.abs() > h_max * (1.0 + H_MAX_ACCEPT_REL) {
            return Err(InvalidInput::new(
                "h",
                InvalidKind::OutsideAccessibleDomain,
                format!(
                    "h = {h} exceeds h_max(n={n}, j={j}) = {}: |h| ≤ h_max is required",
                    format_bound(h_max)
                ),
            ));
        }
        Ok(Invariants { n, j, h, h_max })
    }

    /// `N`.
    pub fn n(&self) -> f64 {
        self.n
    }
    /// `J`.
    pub fn j(&self) -> f64 {
        self.j
    }
    /// `H`.
    pub fn h(&self) -> f64 {
        self.h
    }
    /// Manley–Rowe `N+ = (N+J)/2 = |A|² + |C|²`.
    pub fn n_plus(&self) -> f64 {
        0.5 * (self.n + self.j)
    }
    /// Manley–Rowe `N− = (N−J)/2 = |B|² + |C|²`.
    pub fn n_minus(&self) -> f64 {
        0.5 * (self.n - self.j)
    }
    /// `h_max(n, j)` of this state.
    pub fn h_max(&self) -> f64 {
        self.h_max
    }
}

/// The scale `N` of a state on its own, validated: what the inverse and the
/// map start from before `J` and `H` are known.
///
/// # Domain
/// `n ∈ [N_MIN, N_MAX] = [1e-100, 1e100]`, finite. Errors name `n`.
///
/// # Examples
/// ```
/// use swinging_spring::solver::Scale;
/// assert_eq!(Scale::new(2.0).unwrap().n(), 2.0);
/// assert_eq!(Scale::new(0.0).unwrap_err().field, "n");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale(f64);

impl Scale {
    /// `N = 1`, the paper's normalisation.
    pub const ONE: Scale = Scale(1.0);

    /// Validate `n`.
    pub fn new(n: f64) -> Result<Scale, InvalidInput> {
        let n = InvalidInput::finite("n", n)?;
        check_n_range("n", n)?;
        Ok(Scale(n))
    }

    /// `N`.
    pub fn n(self) -> f64 {
        self.0
    }
}

fn check_n_range(field: &'static str, n: f64) -> Result<(), InvalidInput> {
    if !(N_MIN..=N_MAX).contains(&n) {
        return Err(InvalidInput::new(
            field,
            InvalidKind::OutOfRange,
            format!("n = {n} is outside [{N_MIN:e}, {N_MAX:e}]: n > 0 is required, and the service works in this range (rescale amplitudes by s and time by 1/s to reach it)"),
        ));
    }
    Ok(())
}

/// Four significant digits, for bounds quoted in error messages.
fn format_bound(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{x:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Largest `|H|` of a real motion for given `N`, `J`: `h_max = √Φ0(Z_max)` with
/// `Z_max = (2N − √(N²+3J²))/6` (Sec. Numerics; `H_0` in the paper).
///
/// # Formula
/// Written without cancellation (`s = √(N²+3J²)`):
/// `Z_max = 2N+N−/(2N+s)`, `N± − Z_max = N±(N±J+s)/(2N+s)`, hence
/// `h_max = N+N− √(2(N+J+s)(N−J+s)/(2N+s)³)`, accurate to a few ulps for all
/// `|J| ≤ N`, including `|J| → N` where `h_max → 0`.
///
/// # Special cases
/// `h_max(N, 0) = N^{3/2}/√54` (cup/cap); `h_max(N, ±N) = 0` (conical).
///
/// # Examples
/// ```
/// let h = swinging_spring::solver::h_max(1.0, 0.0);
/// assert!((h - 1.0 / 54f64.sqrt()).abs() < 1e-16);
/// ```
pub fn h_max(n: f64, j: f64) -> f64 {
    let j = j.abs();
    let s = (n * n + 3.0 * j * j).sqrt();
    let n_plus_n_minus = 0.25 * (n - j) * (n + j);
    let two_n_s = 2.0 * n + s;
    n_plus_n_minus * (2.0 * (n + j + s) * (n - j + s) / (two_n_s * two_n_s * two_n_s)).sqrt()
}

/// Complex amplitudes `A, B, C` of the three-wave equations (TWEa)–(TWEc),
/// validated: finite, with `N` in range (only [`Amplitudes::new`] builds them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Amplitudes {
    a: Complex64,
    b: Complex64,
    c: Complex64,
}

impl Amplitudes {
    /// Validate the amplitudes: every component finite, and the resulting `N`
    /// inside `[N_MIN, N_MAX]` (all-zero amplitudes have `N = 0` and are refused).
    pub fn new(a: Complex64, b: Complex64, c: Complex64) -> Result<Self, InvalidInput> {
        InvalidInput::finite("a.re", a.re)?;
        InvalidInput::finite("a.im", a.im)?;
        InvalidInput::finite("b.re", b.re)?;
        InvalidInput::finite("b.im", b.im)?;
        InvalidInput::finite("c.re", c.re)?;
        InvalidInput::finite("c.im", c.im)?;
        let amplitudes = Amplitudes { a, b, c };
        let n = amplitudes.raw_n();
        if n == 0.0 {
            return Err(InvalidInput::new(
                "",
                InvalidKind::OutOfRange,
                "all amplitudes are zero (n = 0): there is no motion".to_string(),
            ));
        }
        if !n.is_finite() || !(N_MIN..=N_MAX).contains(&n) {
            return Err(InvalidInput::new(
                "",
                InvalidKind::OutOfRange,
                format!("the amplitudes give n = |a|²+|b|²+2|c|² = {n:e}, outside [{N_MIN:e}, {N_MAX:e}]"),
            ));
        }
        Ok(amplitudes)
    }

    /// `A`.
    pub fn a(&self) -> Complex64 {
        self.a
    }

    /// `B`.
    pub fn b(&self) -> Complex64 {
        self.b
    }

    /// `C`.
    pub fn c(&self) -> Complex64 {
        self.c
    }

    fn raw_n(&self) -> f64 {
        self.a.norm_sqr() + self.b.norm_sqr() + 2.0 * self.c.norm_sqr()
    }

    /// The invariants `N`, `J`, `H` of these amplitudes.
    ///
    /// Rounding can put `|H|` of an elliptic-parabolic mode a few ulps above
    /// `h_max`; [`Invariants::new`] accepts that (see `tol::H_MAX_ACCEPT_REL`).
    pub fn invariants(&self) -> Result<Invariants, InvalidInput> {
        let n = self.raw_n();
        let j = self.a.norm_sqr() - self.b.norm_sqr();
        let h = (self.a * self.b * self.c.conj()).re;
        Invariants::new(n, j, h).map_err(|mut e| {
            e.field = "";
            e.message = format!("the amplitudes give {}", e.message);
            e
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_in_messages_have_four_significant_digits() {
        for (x, text) in [
            (0.0, "0"),
            (0.136_082_763_487_954, "0.1361"),
            (2.5, "2.5"),
            (-0.012_345_6, "-0.01235"),
            (98_765.4, "98765"),
            (3e-7, "0.0000003"),
        ] {
            assert_eq!(format_bound(x), text, "{x}");
        }
    }

    #[test]
    fn a_scale_is_refused_outside_its_range_and_kept_inside() {
        for n in [N_MIN, 1.0, 37.0, N_MAX] {
            assert_eq!(Scale::new(n).map(Scale::n), Ok(n));
        }
        for n in [N_MIN.next_down(), N_MAX.next_up(), 0.0, -1.0, f64::NAN] {
            let error = Scale::new(n).expect_err("out of range");
            assert_eq!(error.field, "n", "{n}");
        }
    }
}
