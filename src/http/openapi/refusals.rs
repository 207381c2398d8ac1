//! The error responses several operations share, described once for the
//! OpenAPI document (each operation lists its own 200 and 422). They only
//! describe: no handler constructs them (the errors are `ApiError`s).
#![allow(dead_code)]

use crate::http::error::ErrorBody;
use utoipa::IntoResponses;

/// How a JSON body can be refused before it is read.
#[derive(IntoResponses)]
pub enum JsonBodyRejections {
    /// Malformed JSON (`malformed_json`), or a malformed query parameter where
    /// the operation has one (`invalid_query`).
    #[response(status = 400)]
    Malformed(ErrorBody),
    /// Body larger than the configured limit (`payload_too_large`).
    #[response(status = 413)]
    TooLarge(ErrorBody),
    /// Body not sent as `application/json` (`unsupported_media_type`).
    #[response(status = 415)]
    NotJson(ErrorBody),
    /// Body not received in full within the request time limit (`timeout`);
    /// the connection is closed.
    #[response(status = 408)]
    BodyTimeout(ErrorBody),
}

/// How query parameters can be refused before they are read.
#[derive(IntoResponses)]
pub enum QueryRejections {
    /// A missing, unknown or non-numeric parameter (`invalid_query`, naming it).
    #[response(status = 400)]
    Invalid(ErrorBody),
}

/// Refusals of a computation the service cannot take now.
#[derive(IntoResponses)]
pub enum Unavailable {
    /// Overloaded (`overloaded`, with `Retry-After`) or over the request time
    /// limit (`timeout`).
    #[response(status = 503)]
    Busy(ErrorBody),
}
