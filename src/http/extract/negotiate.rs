//! Content negotiation, once for every operation: the encoding of a request
//! body from `Content-Type`, and the encoding of the answer chosen by
//! `Accept` (with its `q` values) among those the operation offers
//! ([`Encoding`] for `/map` and `POST /envelopes`, [`SeriesEncoding`] for
//! `/trajectory`).

#[cfg(doc)]
use crate::http::encode::media::SeriesEncoding;
use crate::http::encode::media::{list, Encoding, Media};
use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use axum::http::{header, HeaderMap, HeaderValue};
use axum::response::Response;

/// The encoding of a request body among `accepted`, by `Content-Type`
/// (parameters ignored); anything else, or none, is a 415.
pub fn body_encoding<M: Media>(headers: &HeaderMap, accepted: &[M]) -> Result<M, ApiError> {
    let essence = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<mime::Mime>().ok())
        .map(|m| m.essence_str().to_ascii_lowercase());
    accepted
        .iter()
        .copied()
        .find(|e| essence.as_deref() == Some(e.essence()))
        .ok_or_else(|| {
            ApiError::new(
                ErrorCode::UnsupportedMediaType,
                format!("expected Content-Type: {}", list(accepted)),
            )
        })
}

/// How specifically a media range names `encoding`: 2 by its name, 1 by
/// `type/*`, 0 by `*/*`, `None` not at all.
fn specificity<M: Media>(range: &str, encoding: M) -> Option<i32> {
    let essence = encoding.essence();
    if range == essence {
        return Some(2);
    }
    if range == "*/*" {
        return Some(0);
    }
    let family = essence.split('/').next().unwrap_or("");
    (range.strip_suffix("/*") == Some(family)).then_some(1)
}

/// The encoding `Accept` prefers among `offered`: the one of higher quality
/// (`q`), named before matched by a wildcard, the first offered (the
/// default) on a tie and when `Accept` is absent or empty. A header that
/// allows none of them is a 406.
pub fn answer_encoding<M: Media>(headers: &HeaderMap, offered: &[M]) -> Result<M, ApiError> {
    let ranges: Vec<&str> = headers
        .get_all(header::ACCEPT)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .filter(|range| !range.trim().is_empty())
        .collect();
    if ranges.is_empty() {
        // No preference (an empty header too): the default.
        if let Some(default) = offered.first() {
            return Ok(*default);
        }
    }
    // (quality, specificity) of each offered encoding: the most specific
    // range that names it sets its quality.
    let mut best: Vec<(f32, i32)> = vec![(0.0, -1); offered.len()];
    for range in ranges {
        let mut parts = range.split(';');
        let name = parts.next().unwrap_or("").trim().to_ascii_lowercase();
        let quality = parts
            .filter_map(|p| p.trim().strip_prefix("q="))
            .find_map(|q| q.trim().parse::<f32>().ok())
            .unwrap_or(1.0);
        for (slot, encoding) in best.iter_mut().zip(offered) {
            if let Some(s) = specificity(&name, *encoding) {
                if s > slot.1 {
                    *slot = (quality, s);
                }
            }
        }
    }
    let mut chosen: Option<(M, (f32, i32))> = None;
    for (encoding, rank) in offered.iter().zip(best) {
        let allowed = rank.1 >= 0 && rank.0 > 0.0;
        if allowed && chosen.is_none_or(|(_, r)| rank > r) {
            chosen = Some((*encoding, rank));
        }
    }
    chosen.map(|(e, _)| e).ok_or_else(|| {
        ApiError::new(
            ErrorCode::NotAcceptable,
            format!("this operation answers {}", list(offered)),
        )
    })
}

/// Mark an answer chosen by `Accept` as varying with it (`Vary: accept`),
/// so that caches keep each representation apart.
pub fn varies_by_accept(mut response: Response) -> Response {
    response
        .headers_mut()
        .append(header::VARY, HeaderValue::from_static("accept"));
    response
}

impl Encoding {
    /// The encoding of a column table in a request body (JSON or Arrow).
    pub fn of_body(headers: &HeaderMap) -> Result<Encoding, ApiError> {
        body_encoding(headers, Encoding::ALL)
    }

    /// The encoding of a column table answer `Accept` prefers (JSON or Arrow).
    pub fn accepted(headers: &HeaderMap) -> Result<Encoding, ApiError> {
        answer_encoding(headers, Encoding::ALL)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::http::encode::media::{SeriesEncoding, ARROW_STREAM};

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
    fn a_series_is_json_or_csv_by_quality() {
        let series = |value: &str| {
            let mut headers = HeaderMap::new();
            headers.insert(
                header::ACCEPT,
                HeaderValue::from_str(value).expect("header"),
            );
            answer_encoding(&headers, SeriesEncoding::ALL).map_err(|e| e.code)
        };
        use SeriesEncoding::{Csv, Json};
        assert_eq!(series("text/csv;q=0.1, application/json"), Ok(Json));
        assert_eq!(series("text/csv"), Ok(Csv));
        assert_eq!(series("text/*"), Ok(Csv));
        assert_eq!(series("*/*"), Ok(Json));
        assert_eq!(series("application/json;q=0.5, text/csv"), Ok(Csv));
        assert_eq!(series("*/*;q=0.2, text/csv;q=0.1"), Ok(Json));
        assert_eq!(series("text/html"), Err(ErrorCode::NotAcceptable));
        assert_eq!(
            answer_encoding(&HeaderMap::new(), SeriesEncoding::ALL).ok(),
            Some(Json)
        );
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
