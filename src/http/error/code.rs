//! Every error code the service sends: one enum carrying each code's string,
//! its HTTP status and its meaning. The OpenAPI document's `enum` of
//! `ErrorDetail.code`, and its description, are generated from it.

use axum::http::StatusCode;
use serde::Serialize;
use utoipa::openapi::schema::{Object, ObjectBuilder, Schema, SchemaType, Type};
use utoipa::openapi::RefOr;

/// A stable, machine-readable error code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorCode {
    /// 400: the body is not valid JSON.
    MalformedJson,
    /// 400: the body is not an Arrow IPC stream of the expected columns.
    MalformedArrow,
    /// 400: the request could not be read (e.g. a broken body stream).
    BadRequest,
    /// 400: a query parameter is missing, unknown or not a number.
    InvalidQuery,
    /// 422: the JSON body does not match the schema (unknown, missing or
    /// mistyped field).
    InvalidBody,
    /// 422: a number is NaN or infinite where a finite one is needed.
    NotFinite,
    /// 422: a value is outside its documented range, or a request exceeds a
    /// limit of work (samples, time span, predicted cost, grid size).
    OutOfRange,
    /// 422: `|h| > h_max(n, j)`: the invariants describe no real motion.
    OutsideAccessibleDomain,
    /// 422: the state is not given as exactly one of its forms, or a form
    /// does not fit the model.
    InvalidState,
    /// 422: the sample times are not given as exactly one of their forms.
    InvalidTimes,
    /// 422: the numerical integration of the request did not complete.
    IntegrationFailed,
    /// 422: the exact inverse did not converge to the target.
    NotConverged,
    /// 422: no motion has the target pulsation and precession.
    UnreachableTarget,
    /// 404: no such resource.
    NotFound,
    /// 405: the method is not allowed on this resource (see `Allow`).
    MethodNotAllowed,
    /// 413: the request body is larger than the configured limit.
    PayloadTooLarge,
    /// 415: the body is not `application/json` (or, where an operation takes
    /// it, `application/vnd.apache.arrow.stream`), or it is sent with a
    /// `Content-Encoding` (gzip, …): bodies are taken uncompressed only.
    UnsupportedMediaType,
    /// 406: the operation cannot answer in any media type `Accept` allows.
    NotAcceptable,
    /// 500: a fault of the service (logged with the request id).
    Internal,
    /// 503: the request did not complete within the time limit (408, the
    /// connection's last answer, when its head was not received in time).
    Timeout,
    /// 503: the service is at its limit of computations, queued requests,
    /// response memory or connections; retry after `Retry-After`.
    Overloaded,
    /// 503: the service is shutting down (`/readyz` only).
    Draining,
}

impl ErrorCode {
    /// Every code, in the order of the documentation.
    pub const ALL: [ErrorCode; 22] = [
        ErrorCode::MalformedJson,
        ErrorCode::MalformedArrow,
        ErrorCode::BadRequest,
        ErrorCode::InvalidQuery,
        ErrorCode::InvalidBody,
        ErrorCode::NotFinite,
        ErrorCode::OutOfRange,
        ErrorCode::OutsideAccessibleDomain,
        ErrorCode::InvalidState,
        ErrorCode::InvalidTimes,
        ErrorCode::IntegrationFailed,
        ErrorCode::NotConverged,
        ErrorCode::UnreachableTarget,
        ErrorCode::NotFound,
        ErrorCode::MethodNotAllowed,
        ErrorCode::PayloadTooLarge,
        ErrorCode::UnsupportedMediaType,
        ErrorCode::NotAcceptable,
        ErrorCode::Internal,
        ErrorCode::Timeout,
        ErrorCode::Overloaded,
        ErrorCode::Draining,
    ];

    /// The code as sent in `error.code`.
    pub fn as_str(self) -> &'static str {
        match self {
            ErrorCode::MalformedJson => "malformed_json",
            ErrorCode::MalformedArrow => "malformed_arrow",
            ErrorCode::BadRequest => "bad_request",
            ErrorCode::InvalidQuery => "invalid_query",
            ErrorCode::InvalidBody => "invalid_body",
            ErrorCode::NotFinite => "not_finite",
            ErrorCode::OutOfRange => "out_of_range",
            ErrorCode::OutsideAccessibleDomain => "outside_accessible_domain",
            ErrorCode::InvalidState => "invalid_state",
            ErrorCode::InvalidTimes => "invalid_times",
            ErrorCode::IntegrationFailed => "integration_failed",
            ErrorCode::NotConverged => "not_converged",
            ErrorCode::UnreachableTarget => "unreachable_target",
            ErrorCode::NotFound => "not_found",
            ErrorCode::MethodNotAllowed => "method_not_allowed",
            ErrorCode::PayloadTooLarge => "payload_too_large",
            ErrorCode::UnsupportedMediaType => "unsupported_media_type",
            ErrorCode::NotAcceptable => "not_acceptable",
            ErrorCode::Internal => "internal",
            ErrorCode::Timeout => "timeout",
            ErrorCode::Overloaded => "overloaded",
            ErrorCode::Draining => "draining",
        }
    }

    /// The HTTP status this code is sent with.
    pub fn status(self) -> StatusCode {
        match self {
            ErrorCode::MalformedJson
            | ErrorCode::MalformedArrow
            | ErrorCode::BadRequest
            | ErrorCode::InvalidQuery => StatusCode::BAD_REQUEST,
            ErrorCode::InvalidBody
            | ErrorCode::NotFinite
            | ErrorCode::OutOfRange
            | ErrorCode::OutsideAccessibleDomain
            | ErrorCode::InvalidState
            | ErrorCode::InvalidTimes
            | ErrorCode::IntegrationFailed
            | ErrorCode::NotConverged
            | ErrorCode::UnreachableTarget => StatusCode::UNPROCESSABLE_ENTITY,
            ErrorCode::NotFound => StatusCode::NOT_FOUND,
            ErrorCode::MethodNotAllowed => StatusCode::METHOD_NOT_ALLOWED,
            ErrorCode::PayloadTooLarge => StatusCode::PAYLOAD_TOO_LARGE,
            ErrorCode::UnsupportedMediaType => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            ErrorCode::NotAcceptable => StatusCode::NOT_ACCEPTABLE,
            ErrorCode::Internal => StatusCode::INTERNAL_SERVER_ERROR,
            ErrorCode::Timeout | ErrorCode::Overloaded | ErrorCode::Draining => {
                StatusCode::SERVICE_UNAVAILABLE
            }
        }
    }

    /// What the code means, one line.
    pub fn meaning(self) -> &'static str {
        match self {
            ErrorCode::MalformedJson => "the body is not valid JSON",
            ErrorCode::MalformedArrow => {
                "the body is not an Arrow IPC stream of the expected float64 columns"
            }
            ErrorCode::BadRequest => "the request could not be read",
            ErrorCode::InvalidQuery => "a query parameter is missing, unknown or not a number",
            ErrorCode::InvalidBody => {
                "the JSON body does not match the schema (unknown, missing or mistyped field)"
            }
            ErrorCode::NotFinite => "a number is NaN or infinite",
            ErrorCode::OutOfRange => {
                "a value is outside its range, or the request exceeds a limit of work"
            }
            ErrorCode::OutsideAccessibleDomain => "|h| > h_max(n, j): no real motion",
            ErrorCode::InvalidState => {
                "the state is not exactly one of its forms, or does not fit the model"
            }
            ErrorCode::InvalidTimes => "the sample times are not exactly one of their forms",
            ErrorCode::IntegrationFailed => "the numerical integration did not complete",
            ErrorCode::NotConverged => "the exact inverse did not converge",
            ErrorCode::UnreachableTarget => "no motion has the target P and precession",
            ErrorCode::NotFound => "no such resource",
            ErrorCode::MethodNotAllowed => "method not allowed here (see Allow)",
            ErrorCode::PayloadTooLarge => "the request body exceeds the configured limit",
            ErrorCode::UnsupportedMediaType => {
                "the body is not application/json (or Arrow, where an operation takes it), or has a Content-Encoding"
            }
            ErrorCode::NotAcceptable => "no media type that Accept allows can be sent",
            ErrorCode::Internal => "a fault of the service, logged with the request id",
            ErrorCode::Timeout => {
                "the request did not complete within the time limit (408, closing the connection, when its head was not received in time)"
            }
            ErrorCode::Overloaded => "at a limit of work, memory or connections; see Retry-After",
            ErrorCode::Draining => "shutting down (/readyz)",
        }
    }

    /// The code's schema: a string `enum` of every code, and a description
    /// with one line per code (its status and meaning).
    fn schema() -> Object {
        let lines: Vec<String> = ErrorCode::ALL
            .iter()
            .map(|c| {
                format!(
                    "- `{}` ({}): {}",
                    c.as_str(),
                    c.status().as_u16(),
                    c.meaning()
                )
            })
            .collect();
        ObjectBuilder::new()
            .schema_type(SchemaType::Type(Type::String))
            .enum_values(Some(ErrorCode::ALL.iter().map(|c| c.as_str())))
            .description(Some(format!(
                "Stable machine-readable code, one of:\n\n{}",
                lines.join("\n")
            )))
            .build()
    }
}

impl std::fmt::Display for ErrorCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl utoipa::PartialSchema for ErrorCode {
    fn schema() -> RefOr<Schema> {
        RefOr::T(Schema::Object(ErrorCode::schema()))
    }
}

impl utoipa::ToSchema for ErrorCode {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_code_serialises_as_its_string_and_is_listed_once() {
        let mut seen = std::collections::HashSet::new();
        for code in ErrorCode::ALL {
            let json = serde_json::to_value(code).expect("serialises");
            assert_eq!(json, code.as_str());
            assert_eq!(code.to_string(), code.as_str());
            assert!(!code.as_str().is_empty());
            assert!(seen.insert(code.as_str()), "{code} listed twice");
            assert!(code.status().is_client_error() || code.status().is_server_error());
        }
    }
}
