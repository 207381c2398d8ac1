//! Request bodies are read as sent: a `Content-Encoding` other than
//! `identity` is refused, not misread.
//!
//! The service decodes no request content-coding. Without this check a gzip
//! body would reach the JSON or Arrow decoder as if it were plain and fail
//! with a misleading syntax error (or, for a coding that happened to look
//! like the format, be misread). Decoding gzip would also mean bounding the
//! *decompressed* size against the body limit (a zip bomb); refusing keeps
//! one rule: the body limit is the size of the bytes decoded. RFC 9110
//! §15.5.16 and RFC 7694: a server that does not support a request's
//! content-coding answers 415, with `Accept-Encoding` listing what it takes.

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use axum::extract::Request;
use axum::http::{header, HeaderValue};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

/// Middleware: a request whose `Content-Encoding` names any coding but
/// `identity` is answered 415 `unsupported_media_type`, naming the coding,
/// with `Accept-Encoding: identity`.
pub async fn refuse_encoded_bodies(request: Request, next: Next) -> Response {
    let codings: Vec<String> = request
        .headers()
        .get_all(header::CONTENT_ENCODING)
        .iter()
        .flat_map(|value| {
            String::from_utf8_lossy(value.as_bytes())
                .split(',')
                .map(|c| c.trim().to_ascii_lowercase())
                .filter(|c| !c.is_empty() && c != "identity")
                .collect::<Vec<_>>()
        })
        .collect();
    if codings.is_empty() {
        return next.run(request).await;
    }
    let mut response = ApiError::new(
        ErrorCode::UnsupportedMediaType,
        format!(
            "Content-Encoding: {} is not accepted: send the body uncompressed (the service decodes no request encoding)",
            codings.join(", ")
        ),
    )
    .into_response();
    response.headers_mut().insert(
        header::ACCEPT_ENCODING,
        HeaderValue::from_static("identity"),
    );
    response
}
