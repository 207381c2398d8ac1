//! The incomplete elliptic integral of the first kind with the amplitude and
//! the parameter both given through complements.

use super::EllipticError;
use ellip::elliprf;

/// `F(φ | 1 − mc)` where `sin²φ = a/(a+b)`, `cos²φ = b/(a+b)` and `mc` is the
/// complement of the parameter.
///
/// # Parameters
/// - `a`, `b ≥ 0`, not both zero: the amplitude as `tan²φ = a/b`.
/// - `mc ∈ [0, 1]`: `1 − m` for the parameter `m` of `F`.
///
/// # Formula
/// `F = sin φ · R_F(cos²φ, cos²φ + mc sin²φ, 1)` (DLMF 19.25.5), since
/// `1 − m sin²φ = cos²φ + mc sin²φ`: no `1 − (…)` is formed, so `F` stays
/// accurate for `m → 1` and `φ → π/2` together, where `ellip::ellipf(φ, m)`
/// would lose the digits of `1 − m sin²φ`.
///
/// # Special cases
/// `a = 0`: 0. `b = 0`: the complete `K(m) = R_F(0, mc, 1)`.
///
/// # Accuracy
/// `F(am u | m) = u` to 1.5 ε relative on the 85 rows of
/// `tests/data/jacobi_reference.csv` with `0 < u ≤ K`, `m` from 0 to
/// `1 − 2⁻⁴⁰`, with `a = sn²`, `b = cn²` formed from the table's rounded values
/// (measured; the test allows 4 ε).
///
/// # Examples
/// ```
/// use swinging_spring::elliptic::incomplete_f;
/// // φ = π/4, m = 0: F = π/4.
/// let f = incomplete_f(1.0, 1.0, 1.0).unwrap();
/// assert!((f - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
/// ```
pub fn incomplete_f(a: f64, b: f64, mc: f64) -> Result<f64, EllipticError> {
    if !(a >= 0.0 && b >= 0.0 && a + b > 0.0 && (0.0..=1.0).contains(&mc)) {
        return Err(EllipticError(
            "incomplete_f: need a, b ≥ 0, a + b > 0, mc ∈ [0, 1]",
        ));
    }
    if a == 0.0 {
        return Ok(0.0);
    }
    let total = a + b;
    let sin2 = a / total;
    let cos2 = b / total;
    Ok(sin2.sqrt() * elliprf(cos2, cos2 + mc * sin2, 1.0)?)
}
