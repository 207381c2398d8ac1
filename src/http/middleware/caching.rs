//! Caching of GET answers. Every GET answer of the API is a pure function of
//! its URL (and of the release), so each `200` gets a strong `ETag`, a hash of
//! its bytes, and `Cache-Control: public, max-age=…`; a request whose
//! `If-None-Match` names the current tag gets `304 Not Modified` without a
//! body. Errors, other methods and answers that set their own
//! `Cache-Control: no-store` (health, metrics) get neither.
//!
//! What a shared cache (a CDN, a caching proxy) stores is settled by
//! [`for_shared_caches`], outside every layer that adds a `Vary` dimension:
//! one `Vary` line with all of them, `Cache-Control: no-store` on every
//! error, and no `x-request-id` on an answer a cache may store and replay.
//!
//! Two layers, around the compression layer: [`validators`] (inside it) tags
//! the uncompressed bytes; [`conditional`] (outside it) gives a compressed
//! body its own tag (`"…-gzip"`: a strong tag names one representation) and
//! answers `If-None-Match`.

use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, HeaderValue, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::time::Duration;

/// The request-id header, which each request's log line carries.
const REQUEST_ID: header::HeaderName = header::HeaderName::from_static("x-request-id");

/// The last layer before the trace: the headers as a shared cache must see
/// them.
/// - Every `Vary` dimension in one line (`Vary: accept, accept-encoding,
///   origin`): caches that keep only one of several `Vary` lines (nginx keeps
///   the last) would otherwise serve one representation for another.
/// - Errors are `no-store`: a cache configured to keep answers for a default
///   time must not replay an overload, a timeout or a refusal.
/// - An answer a shared cache may store (`public`) carries no `x-request-id`:
///   a cache would replay one request's id to every visitor. The request's
///   log line still has it, the client's own or the generated one.
pub async fn for_shared_caches<B>(mut response: axum::http::Response<B>) -> Response
where
    B: http_body::Body<Data = bytes::Bytes> + Send + 'static,
    B::Error: Into<axum::BoxError>,
{
    one_vary_line(response.headers_mut());
    let status = response.status();
    if status.is_client_error() || status.is_server_error() {
        response
            .headers_mut()
            .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    } else if shared_caches_may_store(response.headers()) {
        response.headers_mut().remove(REQUEST_ID);
    }
    response.map(Body::new)
}

/// Whether `Cache-Control` lets a shared cache store the answer.
fn shared_caches_may_store(headers: &HeaderMap) -> bool {
    let directives: Vec<String> = headers
        .get_all(header::CACHE_CONTROL)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .map(|d| d.trim().to_ascii_lowercase())
        .collect();
    let has = |name: &str| {
        directives
            .iter()
            .any(|d| d == name || d.starts_with(&format!("{name}=")))
    };
    (has("public") || has("s-maxage")) && !has("no-store") && !has("private") && !has("no-cache")
}

/// Merge every `Vary` line into one, each name once (case-insensitively,
/// in lower case, in the order first seen); `*` alone if any line says `*`.
fn one_vary_line(headers: &mut HeaderMap) {
    let lines = headers.get_all(header::VARY).iter().count();
    if lines == 0 {
        return;
    }
    let mut names: Vec<String> = Vec::new();
    for value in headers.get_all(header::VARY) {
        let Ok(value) = value.to_str() else { continue };
        for name in value.split(',').map(|n| n.trim().to_ascii_lowercase()) {
            if !name.is_empty() && !names.contains(&name) {
                names.push(name);
            }
        }
    }
    let merged = if names.iter().any(|n| n == "*") {
        "*".to_string()
    } else {
        names.join(", ")
    };
    if let Ok(value) = HeaderValue::from_str(&merged) {
        headers.insert(header::VARY, value);
    }
}

/// The strong `ETag` of a body: 128 bits of XXH3 of its bytes, in quotes.
pub fn etag_of(bytes: &[u8]) -> HeaderValue {
    etag_from_digest(xxhash_rust::xxh3::xxh3_128(bytes))
}

/// The strong `ETag` of bytes whose XXH3-128 digest is `hash` (hashed in
/// parts, as a streamed answer's are: `large_response::tag_of`).
pub fn etag_from_digest(hash: u128) -> HeaderValue {
    // 32 hex digits and two quotes: always a valid header value.
    HeaderValue::from_str(&format!("\"{hash:032x}\"")).unwrap_or(HeaderValue::from_static("\"\""))
}

/// Whether the request and its answer are a GET answer that may be cached.
fn cacheable(method: &Method, response: &Response) -> bool {
    (method == Method::GET || method == Method::HEAD)
        && response.status() == StatusCode::OK
        && !response
            .headers()
            .get(header::CACHE_CONTROL)
            .is_some_and(|v| v.as_bytes().windows(8).any(|w| w == b"no-store"))
}

/// Inside the compression layer: a cacheable answer without an `ETag` (the
/// bodies held by the response budget set theirs where they are made) gets
/// the hash of its bytes, and `Cache-Control` unless it has its own.
pub async fn validators(State(max_age): State<Duration>, request: Request, next: Next) -> Response {
    let method = request.method().clone();
    let response = next.run(request).await;
    if !cacheable(&method, &response) {
        return response;
    }
    let (mut parts, body) = response.into_parts();
    let body = if parts.headers.contains_key(header::ETAG) {
        body
    } else {
        // The answers collected here are small (envelopes, pictures, pages).
        match axum::body::to_bytes(body, usize::MAX).await {
            Ok(bytes) => {
                parts.headers.insert(header::ETAG, etag_of(&bytes));
                Body::from(bytes)
            }
            Err(e) => return crate::http::error::ApiError::internal(e).into_response(),
        }
    };
    if !parts.headers.contains_key(header::CACHE_CONTROL) {
        let value = format!("public, max-age={}", max_age.as_secs());
        if let Ok(value) = HeaderValue::from_str(&value) {
            parts.headers.insert(header::CACHE_CONTROL, value);
        }
    }
    Response::from_parts(parts, body)
}

/// Outside the compression layer: a compressed answer's tag names its coding,
/// and a request whose `If-None-Match` holds the answer's tag gets a `304`
/// with the answer's validators and caching headers, without its body.
pub async fn conditional(request: Request, next: Next) -> Response {
    let method = request.method().clone();
    let if_none_match = request.headers().get(header::IF_NONE_MATCH).cloned();
    let mut response = next.run(request).await;
    if !cacheable(&method, &response) {
        return response;
    }
    let Some(tag) = coded_tag(response.headers()) else {
        return response;
    };
    response.headers_mut().insert(header::ETAG, tag.clone());
    if if_none_match.is_some_and(|list| matches(&list, &tag)) {
        let mut not_modified = StatusCode::NOT_MODIFIED.into_response();
        for name in [
            header::ETAG,
            header::CACHE_CONTROL,
            header::VARY,
            header::CONTENT_LOCATION,
        ] {
            for value in response.headers().get_all(&name) {
                not_modified
                    .headers_mut()
                    .append(name.clone(), value.clone());
            }
        }
        return not_modified;
    }
    response
}

/// The answer's `ETag`, with `-{coding}` inside the quotes when its body is
/// compressed.
fn coded_tag(headers: &HeaderMap) -> Option<HeaderValue> {
    let tag = headers.get(header::ETAG)?.to_str().ok()?;
    let coding = headers
        .get(header::CONTENT_ENCODING)
        .and_then(|v| v.to_str().ok());
    match coding {
        None | Some("identity") => HeaderValue::from_str(tag).ok(),
        Some(coding) => {
            let opaque = tag.strip_suffix('"')?;
            HeaderValue::from_str(&format!("{opaque}-{coding}\"")).ok()
        }
    }
}

/// Whether an `If-None-Match` list names `tag` (weak comparison, as the
/// header is compared: `W/` prefixes are ignored), or is `*`.
fn matches(list: &HeaderValue, tag: &HeaderValue) -> bool {
    let Ok(list) = list.to_str() else {
        return false;
    };
    let opaque = |t: &str| t.trim().trim_start_matches("W/").to_string();
    let tag = tag.to_str().map(opaque).unwrap_or_default();
    list.trim() == "*" || list.split(',').any(|candidate| opaque(candidate) == tag)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tag_is_matched_in_a_list_weakly_and_by_star() {
        let tag = HeaderValue::from_static("\"abc\"");
        for list in ["\"abc\"", "\"x\", \"abc\"", "W/\"abc\"", "*", " \"abc\" "] {
            assert!(matches(&HeaderValue::from_static(list), &tag), "{list}");
        }
        for list in ["\"abcd\"", "\"ab\"", "abc", "\"x\""] {
            assert!(!matches(&HeaderValue::from_static(list), &tag), "{list}");
        }
    }

    #[test]
    fn a_compressed_body_has_a_tag_of_its_own() {
        let mut headers = HeaderMap::new();
        headers.insert(header::ETAG, HeaderValue::from_static("\"abc\""));
        assert_eq!(
            coded_tag(&headers).as_ref().map(|v| v.as_bytes()),
            Some(&b"\"abc\""[..])
        );
        headers.insert(header::CONTENT_ENCODING, HeaderValue::from_static("gzip"));
        assert_eq!(
            coded_tag(&headers).as_ref().map(|v| v.as_bytes()),
            Some(&b"\"abc-gzip\""[..])
        );
    }

    #[test]
    fn vary_lines_become_one() {
        let mut headers = HeaderMap::new();
        for line in ["accept", "Accept-Encoding", "origin, accept"] {
            headers.append(header::VARY, HeaderValue::from_str(line).unwrap());
        }
        one_vary_line(&mut headers);
        let lines: Vec<&[u8]> = headers
            .get_all(header::VARY)
            .iter()
            .map(|v| v.as_bytes())
            .collect();
        assert_eq!(lines, [&b"accept, accept-encoding, origin"[..]]);
        headers.append(header::VARY, HeaderValue::from_static("*"));
        one_vary_line(&mut headers);
        assert_eq!(headers.get_all(header::VARY).iter().count(), 1);
        assert_eq!(headers[header::VARY], "*");
    }

    #[test]
    fn only_public_answers_are_stored_by_shared_caches() {
        for (value, stored) in [
            ("public, max-age=60", true),
            ("public, max-age=31536000, immutable", true),
            ("s-maxage=10", true),
            ("max-age=60", false),
            ("no-store", false),
            ("public, no-cache", false),
            ("private, max-age=60", false),
            ("publicity", false),
        ] {
            let mut headers = HeaderMap::new();
            headers.insert(header::CACHE_CONTROL, HeaderValue::from_static(value));
            assert_eq!(shared_caches_may_store(&headers), stored, "{value}");
        }
        assert!(!shared_caches_may_store(&HeaderMap::new()));
    }

    #[test]
    fn the_tag_is_the_hash_of_the_bytes() {
        assert_eq!(etag_of(b"abc"), etag_of(b"abc"));
        assert_ne!(etag_of(b"abc"), etag_of(b"abd"));
        assert_eq!(etag_of(b"").len(), 34);
    }
}
