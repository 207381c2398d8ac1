//! The media types of the column answers (`POST /envelopes`, `GET /map`): JSON
//! or an Apache Arrow IPC stream, read from `Content-Type` and chosen by
//! `Accept`.

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use axum::http::{header, HeaderMap, HeaderValue};

/// The Arrow IPC stream format's registered media type.
pub const ARROW_STREAM: &str = "application/vnd.apache.arrow.stream";

/// An encoding of a table of columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// `application/json`.
    Json,
    /// `application/vnd.apache.arrow.stream`.
    Arrow,
}

impl Encoding {
    /// The `Content-Type` of an answer in this encoding.
    pub fn content_type(self) -> HeaderValue {
        match self {
            Encoding::Json => HeaderValue::from_static("application/json"),
            Encoding::Arrow => HeaderValue::from_static(ARROW_STREAM),
        }
    }

    /// The encoding of a request body: JSON or Arrow by `Content-Type`
    /// (parameters ignored); anything else, or none, is a 415.
    pub fn of_body(headers: &HeaderMap) -> Result<Encoding, ApiError> {
        let essence = headers
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.parse::<mime::Mime>().ok())
            .map(|m| m.essence_str().to_ascii_lowercase());
        match essence.as_deref() {
            Some("application/json") => Ok(Encoding::Json),
            Some(ARROW_STREAM) => Ok(Encoding::Arrow),
            _ => Err(ApiError::new(
                ErrorCode::UnsupportedMediaType,
                format!("expected Content-Type: application/json or {ARROW_STREAM}"),
            )),
        }
    }

    /// The encoding `Accept` prefers: the listed type of higher quality
    /// (`q`), a named type before a wildcard, JSON on a tie and when `Accept`
    /// is absent. A header that allows neither is a 406.
    pub fn accepted(headers: &HeaderMap) -> Result<Encoding, ApiError> {
        let ranges: Vec<&str> = headers
            .get_all(header::ACCEPT)
            .iter()
            .filter_map(|v| v.to_str().ok())
            .flat_map(|v| v.split(','))
            .filter(|range| !range.trim().is_empty())
            .collect();
        if ranges.is_empty() {
            return Ok(Encoding::Json); // no preference (an empty header too)
        }
        // (quality, specificity) of each encoding: 2 named, 1 `type/*`, 0 `*/*`.
        let mut json = (0.0f32, -1);
        let mut arrow = (0.0f32, -1);
        for range in ranges {
            let mut parts = range.split(';');
            let name = parts.next().unwrap_or("").trim().to_ascii_lowercase();
            let quality = parts
                .filter_map(|p| p.trim().strip_prefix("q="))
                .find_map(|q| q.trim().parse::<f32>().ok())
                .unwrap_or(1.0);
            let (for_json, for_arrow) = match name.as_str() {
                "application/json" => (2, -1),
                ARROW_STREAM => (-1, 2),
                "application/*" => (1, 1),
                "*/*" => (0, 0),
                _ => (-1, -1),
            };
            for (best, specificity) in [(&mut json, for_json), (&mut arrow, for_arrow)] {
                // The most specific range that names an encoding sets its quality.
                if specificity > best.1 {
                    *best = (quality, specificity);
                }
            }
        }
        let allowed = |(quality, specificity): (f32, i32)| specificity >= 0 && quality > 0.0;
        match (allowed(json), allowed(arrow)) {
            (false, false) => Err(ApiError::new(
                ErrorCode::NotAcceptable,
                format!("this operation answers application/json or {ARROW_STREAM}"),
            )),
            (true, false) => Ok(Encoding::Json),
            (false, true) => Ok(Encoding::Arrow),
            (true, true) if arrow > json => Ok(Encoding::Arrow),
            (true, true) => Ok(Encoding::Json),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn accept(value: &str) -> Result<Encoding, ApiError> {
        let mut headers = HeaderMap::new();
        headers.insert(
            header::ACCEPT,
            HeaderValue::from_str(value).expect("header"),
        );
        Encoding::accepted(&headers)
    }

    #[test]
    fn accept_chooses_by_quality_then_by_name() {
        assert_eq!(
            Encoding::accepted(&HeaderMap::new()).ok(),
            Some(Encoding::Json)
        );
        assert_eq!(accept("*/*").ok(), Some(Encoding::Json));
        assert_eq!(accept("").ok(), Some(Encoding::Json));
        assert_eq!(accept(ARROW_STREAM).ok(), Some(Encoding::Arrow));
        assert_eq!(
            accept(&format!("{ARROW_STREAM}, */*;q=0.1")).ok(),
            Some(Encoding::Arrow)
        );
        assert_eq!(
            accept(&format!("application/json;q=0.5, {ARROW_STREAM}")).ok(),
            Some(Encoding::Arrow)
        );
        assert_eq!(
            accept(&format!("application/json, {ARROW_STREAM};q=0.9")).ok(),
            Some(Encoding::Json)
        );
        assert_eq!(accept("text/html, */*;q=0.8").ok(), Some(Encoding::Json));
        assert_eq!(
            accept(&format!("*/*, {ARROW_STREAM}")).ok(),
            Some(Encoding::Arrow)
        );
        assert_eq!(
            accept("application/json;q=0, */*").ok(),
            Some(Encoding::Arrow)
        );
        let refused = accept("text/csv").expect_err("406");
        assert_eq!(refused.code, ErrorCode::NotAcceptable);
    }

    #[test]
    fn the_body_type_is_json_or_arrow() {
        let with = |value: &str| {
            let mut headers = HeaderMap::new();
            headers.insert(
                header::CONTENT_TYPE,
                HeaderValue::from_str(value).expect("header"),
            );
            Encoding::of_body(&headers).map_err(|e| e.code)
        };
        assert_eq!(with("application/json; charset=utf-8"), Ok(Encoding::Json));
        assert_eq!(with(ARROW_STREAM), Ok(Encoding::Arrow));
        assert_eq!(with("text/csv"), Err(ErrorCode::UnsupportedMediaType));
        assert_eq!(
            Encoding::of_body(&HeaderMap::new()).map_err(|e| e.code),
            Err(ErrorCode::UnsupportedMediaType)
        );
    }
}

/// The encoding of the request's body, from `Content-Type` (415 otherwise).
#[derive(Debug, Clone, Copy)]
pub struct BodyEncoding(pub Encoding);

/// The encoding of the answer, chosen by `Accept` (406 when neither).
#[derive(Debug, Clone, Copy)]
pub struct AnswerEncoding(pub Encoding);

impl<S: Send + Sync> axum::extract::FromRequestParts<S> for BodyEncoding {
    type Rejection = ApiError;

    async fn from_request_parts(
        parts: &mut axum::http::request::Parts,
        _: &S,
    ) -> Result<Self, Self::Rejection> {
        Encoding::of_body(&parts.headers).map(BodyEncoding)
    }
}

impl<S: Send + Sync> axum::extract::FromRequestParts<S> for AnswerEncoding {
    type Rejection = ApiError;

    async fn from_request_parts(
        parts: &mut axum::http::request::Parts,
        _: &S,
    ) -> Result<Self, Self::Rejection> {
        Encoding::accepted(&parts.headers).map(AnswerEncoding)
    }
}
