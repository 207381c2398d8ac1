//! The solver's typed errors.

use crate::elliptic::EllipticError;

/// A rejected input: which field, and why.
///
/// `field` is the input's name relative to the state (`"n"`, `"h"`, `"a.re"`,
/// `"alpha"`); the HTTP layer prefixes it with the form (`invariants.h`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct InvalidInput {
    /// Name of the offending field; empty when no single input is to blame
    /// (the message then names the inputs).
    pub field: &'static str,
    /// Which rule was broken.
    pub kind: InvalidKind,
    /// Human-readable explanation naming the value and the bound.
    pub message: String,
}

/// The kinds of invalid input (the HTTP layer maps each to an error code).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InvalidKind {
    /// NaN or ±∞.
    NotFinite,
    /// A value outside its documented range.
    OutOfRange,
    /// `|h| > h_max(n, j)`: the invariants describe no real motion.
    OutsideAccessibleDomain,
}

impl InvalidInput {
    pub(crate) fn new(field: &'static str, kind: InvalidKind, message: String) -> Self {
        InvalidInput {
            field,
            kind,
            message,
        }
    }

    /// Check that `value` is finite; name it `field` otherwise.
    pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, InvalidInput> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(InvalidInput::new(
                field,
                InvalidKind::NotFinite,
                format!("{field} must be a finite number, got {value}"),
            ))
        }
    }
}

/// Any failure of a solver computation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// The caller's input was rejected.
    #[error(transparent)]
    Invalid(#[from] InvalidInput),
    /// A special function was evaluated outside its domain: a bug, not bad input.
    #[error(transparent)]
    Elliptic(#[from] EllipticError),
    /// DOP853 could not integrate the request (too many steps for its span).
    #[error(transparent)]
    Numerical(#[from] crate::solver::trajectory::numerical::NumericalError),
}
