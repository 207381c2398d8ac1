//! Every solver error as the API's error, once: the solver says what is wrong
//! in the paper's terms, this says which code, status and field a client sees.
//! An input the solver finds invalid is a 422 naming it, an elliptic-function
//! failure a 500 (a fault of the service), a numerical integration that did
//! not complete a 422 `integration_failed`, and the inverse's own failures
//! their codes.

use crate::http::error::code::ErrorCode;
use crate::http::error::{ApiError, Field};
use crate::solver::inverse::InverseError;
use crate::solver::{InvalidInput, InvalidKind, SolverError};

impl ApiError {
    /// 422 for an invalid input whose field path is `prefix.field`: `prefix`
    /// alone when the solver names no single input, no field at all when
    /// neither does. An input named by its own field (a query parameter, a
    /// key at the top of a body) is `ApiError::from(e)`.
    pub fn invalid(prefix: &str, e: InvalidInput) -> Self {
        let field = if prefix.is_empty() {
            Field::new(e.field)
        } else if e.field.is_empty() {
            Field::new(prefix)
        } else {
            Field::new(format!("{prefix}.{}", e.field))
        };
        let code = match e.kind {
            InvalidKind::NotFinite => ErrorCode::NotFinite,
            InvalidKind::OutOfRange => ErrorCode::OutOfRange,
            InvalidKind::OutsideAccessibleDomain => ErrorCode::OutsideAccessibleDomain,
        };
        ApiError {
            field,
            ..ApiError::new(code, e.message)
        }
    }
}

/// An invalid input named by its own field (a query parameter, or a key at
/// the top of a body).
impl From<InvalidInput> for ApiError {
    fn from(e: InvalidInput) -> Self {
        ApiError::invalid("", e)
    }
}

impl From<SolverError> for ApiError {
    fn from(e: SolverError) -> Self {
        match e {
            SolverError::Invalid(invalid) => ApiError::from(invalid),
            SolverError::Elliptic(e) => ApiError::internal(e),
            SolverError::Numerical(e) => ApiError::new(ErrorCode::IntegrationFailed, e.to_string()),
        }
    }
}

impl From<InverseError> for ApiError {
    fn from(e: InverseError) -> Self {
        match e {
        InverseError::OutsideDomain { j, h, h_max } => ApiError::new(
            ErrorCode::OutsideAccessibleDomain,
            format!(
                "{} (method \"exact\")",
                InverseError::OutsideDomain { j, h, h_max }
            ),
        )
        .with_field("p")
        .with_details(serde_json::json!({"j": j, "h": h, "h_max": h_max, "hint": "method \"exact\" reaches this target"})),
        InverseError::Unreachable(m) => {
            ApiError::new(ErrorCode::UnreachableTarget, m).with_field("p")
        }
        InverseError::NotConverged(it) => ApiError::new(
            ErrorCode::NotConverged,
            InverseError::NotConverged(it).to_string(),
        ),
        InverseError::Solver(e) => e.into(),
    }
    }
}
