//! `√(x² + y²)` for the hot paths.
//!
//! glibc's `hypot` guards every call against overflow and underflow and costs
//! about as much as an elliptic integral here (a sixth of an envelope). The
//! solver's states are rescaled to `N ≈ 1`, so the guard is needed only when
//! the larger magnitude is far from 1; elsewhere the plain formula is within
//! one ulp more of the exact value. Hand-written: no crate offers a
//! range-checked `hypot`.

/// Magnitudes in `[LOW, HIGH]` square without overflow and without losing
/// the larger square to underflow.
const LOW: f64 = 1e-150;
const HIGH: f64 = 1e150;

/// `√(x² + y²)`, at most 2 ulps from the exact value, never overflowing or
/// underflowing spuriously.
///
/// # Examples
/// ```
/// use swinging_spring::solver::hypot::hypot;
/// assert_eq!(hypot(3.0, 4.0), 5.0);
/// assert_eq!(hypot(3e-200, 4e-200), 3e-200f64.hypot(4e-200));
/// ```
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    let larger = x.abs().max(y.abs());
    if (LOW..=HIGH).contains(&larger) {
        (x * x + y * y).sqrt()
    } else {
        x.hypot(y)
    }
}

#[cfg(test)]
mod tests {
    use super::hypot;

    #[test]
    fn agrees_with_libm_within_two_ulps() {
        let mut worst = 0.0f64;
        for i in 0..2000 {
            let x = (i as f64 * 0.37).sin() * 10f64.powi(i % 7 - 3);
            let y = (i as f64 * 0.11).cos() * 10f64.powi(i % 5 - 2);
            let reference = x.hypot(y);
            worst = worst.max((hypot(x, y) - reference).abs() / (reference * f64::EPSILON));
        }
        assert!(worst <= 2.0, "{worst} ulps");
    }

    #[test]
    fn extreme_magnitudes_fall_back() {
        assert_eq!(hypot(1e-300, 1e-301), 1e-300f64.hypot(1e-301));
        assert_eq!(hypot(1e300, 1e300), 1e300f64.hypot(1e300));
        assert_eq!(hypot(0.0, 0.0), 0.0);
    }
}
