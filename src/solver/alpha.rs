//! The parameter `α` of the optimal formula (Optform) and of `Z0 = (N+αJ)/2`
//! in the approximate pulsation amplitude (Papprox).

use super::error::{InvalidInput, InvalidKind};
use super::tol::ALPHA_DEFAULT;

/// A validated `α ∈ [0, 1]`: `α = 0` is the DGC formula (DulCush), `α = 1` the
/// alternative formula (Altform); the optimal one interpolates between them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alpha(f64);

impl Alpha {
    /// Validate `α`.
    ///
    /// # Examples
    /// ```
    /// use swinging_spring::solver::Alpha;
    /// assert_eq!(Alpha::new(0.458).unwrap().value(), 0.458);
    /// assert!(Alpha::new(1.5).is_err());
    /// ```
    pub fn new(alpha: f64) -> Result<Alpha, InvalidInput> {
        let alpha = InvalidInput::finite("alpha", alpha)?;
        if !(0.0..=1.0).contains(&alpha) {
            return Err(InvalidInput::new(
                "alpha",
                InvalidKind::OutOfRange,
                format!(
                    "alpha = {alpha} is outside [0, 1] (0: DGC formula, 1: alternative formula)"
                ),
            ));
        }
        Ok(Alpha(alpha))
    }

    /// The value.
    pub fn value(self) -> f64 {
        self.0
    }
}

impl Default for Alpha {
    /// The paper's `α = 0.458`.
    fn default() -> Self {
        Alpha(ALPHA_DEFAULT)
    }
}
