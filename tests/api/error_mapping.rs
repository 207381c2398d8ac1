//! The mapping of framework statuses to error codes, exactly: each status the
//! framework and the tower-http layers answer with gets its own code and keeps
//! its status; a non-JSON error response is given the JSON body, keeping its
//! headers; anything else passes untouched.

use axum::body::Body;
use axum::http::{header, Response, StatusCode};
use http_body_util::BodyExt;
use serde_json::Value;
use swinging_spring::http::internals::{json_error_bodies, ApiError};
use swinging_spring::http::ErrorCode;

/// Every framework status, the code it is answered with, and the status sent.
const FRAMEWORK_STATUSES: [(StatusCode, ErrorCode); 14] = [
    (StatusCode::NOT_FOUND, ErrorCode::NotFound),
    (StatusCode::METHOD_NOT_ALLOWED, ErrorCode::MethodNotAllowed),
    (StatusCode::PAYLOAD_TOO_LARGE, ErrorCode::PayloadTooLarge),
    (
        StatusCode::UNSUPPORTED_MEDIA_TYPE,
        ErrorCode::UnsupportedMediaType,
    ),
    (StatusCode::REQUEST_TIMEOUT, ErrorCode::Timeout),
    (StatusCode::SERVICE_UNAVAILABLE, ErrorCode::Timeout),
    (StatusCode::INTERNAL_SERVER_ERROR, ErrorCode::Internal),
    (StatusCode::BAD_GATEWAY, ErrorCode::Internal),
    (StatusCode::GATEWAY_TIMEOUT, ErrorCode::Internal),
    (StatusCode::NOT_IMPLEMENTED, ErrorCode::Internal),
    (StatusCode::BAD_REQUEST, ErrorCode::BadRequest),
    (StatusCode::CONFLICT, ErrorCode::BadRequest),
    (StatusCode::IM_A_TEAPOT, ErrorCode::BadRequest),
    (
        StatusCode::REQUEST_HEADER_FIELDS_TOO_LARGE,
        ErrorCode::BadRequest,
    ),
];

#[test]
fn each_framework_status_maps_to_its_code_and_keeps_its_status() {
    for (status, code) in FRAMEWORK_STATUSES {
        let e = ApiError::from_status(status);
        assert_eq!(e.code, code, "{status}");
        assert_eq!(e.status, status, "{status} answered as {}", e.status);
        assert!(!e.message.is_empty(), "{status}");
        assert_eq!(e.field, None, "{status}");
        assert_eq!(e.retry_after_s, None, "{status}");
    }
}

/// A plain-text response, as the framework or a tower-http layer sends it.
fn plain(status: StatusCode, text: &'static str) -> Response<Body> {
    Response::builder()
        .status(status)
        .header(header::CONTENT_TYPE, "text/plain; charset=utf-8")
        .header(header::CONTENT_LENGTH, text.len())
        .header(header::ALLOW, "GET,HEAD")
        .header("x-request-id", "r-1")
        .body(Body::from(text))
        .expect("response")
}

async fn parts(response: axum::response::Response) -> (StatusCode, header::HeaderMap, Vec<u8>) {
    let (parts, body) = response.into_parts();
    let bytes = body.collect().await.expect("body").to_bytes();
    (parts.status, parts.headers, bytes.to_vec())
}

#[tokio::test]
async fn a_plain_error_gets_the_json_body_of_its_status_and_keeps_its_headers() {
    for (status, code) in FRAMEWORK_STATUSES {
        let (sent, headers, body) =
            parts(json_error_bodies(plain(status, "plain words")).await).await;
        assert_eq!(sent, status);
        assert_eq!(
            headers[header::CONTENT_TYPE],
            "application/json",
            "{status}"
        );
        assert_eq!(headers[header::ALLOW], "GET,HEAD", "{status}");
        assert_eq!(headers["x-request-id"], "r-1", "{status}");
        assert!(
            headers
                .get(header::CONTENT_LENGTH)
                .is_none_or(|v| v.to_str().ok() == Some(&body.len().to_string())),
            "{status}: a stale Content-Length {:?}",
            headers.get(header::CONTENT_LENGTH)
        );
        let json: Value = serde_json::from_slice(&body).expect("a JSON body");
        assert_eq!(
            json["error"]["code"],
            serde_json::to_value(code).expect("code"),
            "{status}: {json}"
        );
        assert!(json["error"]["field"].is_null(), "{json}");
        assert!(json["error"]["message"]
            .as_str()
            .is_some_and(|m| !m.is_empty()));
    }
}

#[tokio::test]
async fn other_responses_pass_untouched() {
    let json_error = || {
        Response::builder()
            .status(StatusCode::UNPROCESSABLE_ENTITY)
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from(r#"{"error": {"code": "out_of_range"}}"#))
            .expect("response")
    };
    let svg = || {
        Response::builder()
            .status(StatusCode::OK)
            .header(header::CONTENT_TYPE, "image/svg+xml")
            .body(Body::from("<svg/>"))
            .expect("response")
    };
    let json_ok = || {
        Response::builder()
            .status(StatusCode::OK)
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from("{}"))
            .expect("response")
    };
    let redirect = || {
        Response::builder()
            .status(StatusCode::PERMANENT_REDIRECT)
            .header(header::LOCATION, "/docs/")
            .body(Body::empty())
            .expect("response")
    };
    for (make, status, body) in [
        (
            &json_error as &dyn Fn() -> Response<Body>,
            StatusCode::UNPROCESSABLE_ENTITY,
            r#"{"error": {"code": "out_of_range"}}"#,
        ),
        (&svg, StatusCode::OK, "<svg/>"),
        (&json_ok, StatusCode::OK, "{}"),
        (&redirect, StatusCode::PERMANENT_REDIRECT, ""),
    ] {
        let original = make();
        let content_type = original.headers().get(header::CONTENT_TYPE).cloned();
        let (sent, headers, bytes) = parts(json_error_bodies(original).await).await;
        assert_eq!(sent, status);
        assert_eq!(headers.get(header::CONTENT_TYPE), content_type.as_ref());
        assert_eq!(String::from_utf8(bytes).expect("utf-8"), body, "{status}");
    }
}
