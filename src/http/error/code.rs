//! Every error code the service sends: one table of each code's string, its
//! HTTP status and its meaning. The OpenAPI document's `enum` of
//! `ErrorDetail.code`, and its description, are generated from it.

use axum::http::StatusCode;
use serde::Serialize;
use utoipa::openapi::schema::{Object, ObjectBuilder, Schema, SchemaType, Type};
use utoipa::openapi::RefOr;

/// The table of codes: one row a code, with its doc comment, its string,
/// its status and its meaning; the enum, `ALL` and the three lookups are
/// generated from it, so that none can miss a code.
macro_rules! error_codes {
    ($( $(#[doc = $doc:literal])* $variant:ident = $code:literal, $status:ident, $meaning:expr; )*) => {
        /// A stable, machine-readable error code.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum ErrorCode {
            $( $(#[doc = $doc])* $variant, )*
        }

        impl ErrorCode {
            /// Every code, in the order of the documentation.
            pub const ALL: [ErrorCode; [$(ErrorCode::$variant),*].len()] = [$(ErrorCode::$variant),*];

            /// The code as sent in `error.code`.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(ErrorCode::$variant => $code,)*
                }
            }

            /// The HTTP status this code is sent with.
            pub fn status(self) -> StatusCode {
                match self {
                    $(ErrorCode::$variant => StatusCode::$status,)*
                }
            }

            /// What the code means, one line.
            pub fn meaning(self) -> &'static str {
                match self {
                    $(ErrorCode::$variant => $meaning,)*
                }
            }
        }
    };
}

error_codes! {
    /// 400: the body is not valid JSON.
    MalformedJson = "malformed_json", BAD_REQUEST,
        "the body is not valid JSON";
    /// 400: the body is not an Arrow IPC stream of the expected columns.
    MalformedArrow = "malformed_arrow", BAD_REQUEST,
        "the body is not an Arrow IPC stream of the expected float64 columns";
    /// 400: the request could not be read (e.g. a broken body stream).
    BadRequest = "bad_request", BAD_REQUEST,
        "the request could not be read";
    /// 400: a query parameter is missing, unknown or not a number.
    InvalidQuery = "invalid_query", BAD_REQUEST,
        "a query parameter is missing, unknown or not a number";
    /// 422: the JSON body does not match the schema (unknown, missing or
    /// mistyped field).
    InvalidBody = "invalid_body", UNPROCESSABLE_ENTITY,
        "the JSON body does not match the schema (unknown, missing or mistyped field)";
    /// 422: a number is NaN or infinite where a finite one is needed.
    NotFinite = "not_finite", UNPROCESSABLE_ENTITY,
        "a number is NaN or infinite";
    /// 422: a value is outside its documented range, a nonzero number is
    /// written too small to read at full precision (below 2.2250738585072014e-308:
    /// `1e-400` is not read as 0), or a request exceeds a limit of work
    /// (samples, time span, predicted cost, grid size).
    OutOfRange = "out_of_range", UNPROCESSABLE_ENTITY,
        "a value is outside its range, a nonzero number is too small to read at full precision (below 2.2250738585072014e-308), or the request exceeds a limit of work";
    /// 422: `|h| > h_max(n, j)`: the invariants describe no real motion.
    OutsideAccessibleDomain = "outside_accessible_domain", UNPROCESSABLE_ENTITY,
        "|h| > h_max(n, j): no real motion";
    /// 422: the state is not given as exactly one of its forms, or a form
    /// does not fit the model.
    InvalidState = "invalid_state", UNPROCESSABLE_ENTITY,
        "the state is not exactly one of its forms, or does not fit the model";
    /// 422: the sample times are not given as exactly one of their forms.
    InvalidTimes = "invalid_times", UNPROCESSABLE_ENTITY,
        "the sample times are not exactly one of their forms";
    /// 422: the numerical integration of the request did not complete.
    IntegrationFailed = "integration_failed", UNPROCESSABLE_ENTITY,
        "the numerical integration did not complete";
    /// 422: the exact inverse did not converge to the target.
    NotConverged = "not_converged", UNPROCESSABLE_ENTITY,
        "the exact inverse did not converge";
    /// 422: no motion has the target pulsation and precession.
    UnreachableTarget = "unreachable_target", UNPROCESSABLE_ENTITY,
        "no motion has the target P and precession";
    /// 404: no such resource.
    NotFound = "not_found", NOT_FOUND,
        "no such resource";
    /// 405: the method is not allowed on this resource (see `Allow`).
    MethodNotAllowed = "method_not_allowed", METHOD_NOT_ALLOWED,
        "method not allowed here (see Allow)";
    /// 413: the request body is larger than the configured limit.
    PayloadTooLarge = "payload_too_large", PAYLOAD_TOO_LARGE,
        "the request body exceeds the configured limit";
    /// 415: the body is not `application/json` (or, where an operation takes
    /// it, `application/vnd.apache.arrow.stream`), or it is sent with a
    /// `Content-Encoding` (gzip, …): bodies are taken uncompressed only.
    UnsupportedMediaType = "unsupported_media_type", UNSUPPORTED_MEDIA_TYPE,
        "the body is not application/json (or Arrow, where an operation takes it), or has a Content-Encoding";
    /// 414: the request target is longer than the server reads.
    UriTooLong = "uri_too_long", URI_TOO_LONG,
        "the request target is longer than the server reads (65 534 bytes)";
    /// 431: the request head has more headers, or more bytes, than the
    /// server reads.
    HeadTooLarge = "head_too_large", REQUEST_HEADER_FIELDS_TOO_LARGE,
        "the request head has more than 100 headers or about 400 KiB";
    /// 406: the operation cannot answer in any media type `Accept` allows.
    NotAcceptable = "not_acceptable", NOT_ACCEPTABLE,
        "no media type that Accept allows can be sent";
    /// 500: a fault of the service (logged with the request id).
    Internal = "internal", INTERNAL_SERVER_ERROR,
        "a fault of the service, logged with the request id";
    /// 503: the request did not complete within the time limit (408, the
    /// connection's last answer, when its head or body was not received in
    /// time).
    Timeout = "timeout", SERVICE_UNAVAILABLE,
        "the request did not complete within the time limit (408, closing the connection, when its head or body was not received in time)";
    /// 503: the service is at its limit of computations, queued requests,
    /// response memory or connections; retry after `Retry-After`.
    Overloaded = "overloaded", SERVICE_UNAVAILABLE,
        "at a limit of work, memory or connections; see Retry-After";
    /// 503: the service is shutting down (`/readyz` only).
    Draining = "draining", SERVICE_UNAVAILABLE,
        "shutting down (/readyz)";
}

impl Serialize for ErrorCode {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

impl ErrorCode {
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
