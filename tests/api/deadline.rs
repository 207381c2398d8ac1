//! The request time limit: a body still arriving when it passes is the
//! client's delay (408 `timeout`, closing the connection); a complete request
//! the service does not answer in time is its own (503 `timeout`).

use crate::helpers::{assert_error, send_with};
use axum::body::Body;
use axum::http::{Request, StatusCode};
use bytes::Bytes;
use http_body::Frame;
use std::pin::Pin;
use std::task::{Context, Poll};
use std::time::Duration;
use swinging_spring::http::Settings;

/// A body that sends `first`, then one byte every `every` (never ending), or
/// nothing more at all when `every` is `None`.
struct Slow {
    first: Option<Bytes>,
    every: Option<tokio::time::Interval>,
}

impl http_body::Body for Slow {
    type Data = Bytes;
    type Error = std::io::Error;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, std::io::Error>>> {
        if let Some(first) = self.first.take() {
            return Poll::Ready(Some(Ok(Frame::data(first))));
        }
        match self.every.as_mut() {
            Some(interval) => match interval.poll_tick(cx) {
                Poll::Ready(_) => Poll::Ready(Some(Ok(Frame::data(Bytes::from_static(b" "))))),
                Poll::Pending => Poll::Pending,
            },
            None => Poll::Pending,
        }
    }
}

fn settings() -> Settings {
    Settings {
        request_timeout: Duration::from_millis(300),
        fault_routes: true,
        ..Settings::default()
    }
}

fn slow_post(
    uri: &str,
    content_type: &str,
    first: &'static [u8],
    every: Option<Duration>,
) -> Request<Body> {
    let every = every.map(tokio::time::interval);
    Request::post(uri)
        .header("content-type", content_type)
        .body(Body::new(Slow {
            first: Some(Bytes::from_static(first)),
            every,
        }))
        .expect("request")
}

#[tokio::test]
async fn a_stalled_or_trickling_body_is_a_408_that_closes_the_connection() {
    let cases = [
        (
            "/envelope",
            "application/json",
            &b"{\"invariants\": {\"n\": 1,"[..],
            None,
        ),
        (
            "/envelopes",
            "application/json",
            &b"{\"n\": [1, 1], \"j\": [0,"[..],
            None,
        ),
        (
            "/envelopes",
            "application/vnd.apache.arrow.stream",
            &b"\xff\xff\xff\xff"[..],
            Some(Duration::from_millis(20)),
        ),
        (
            "/trajectory",
            "application/json",
            &b"{"[..],
            Some(Duration::from_millis(50)),
        ),
    ];
    for (uri, content_type, first, every) in cases {
        let reply = send_with(settings(), slow_post(uri, content_type, first, every)).await;
        assert_error(&reply, StatusCode::REQUEST_TIMEOUT, "timeout", None);
        assert_eq!(
            reply
                .headers
                .get("connection")
                .and_then(|v| v.to_str().ok()),
            Some("close"),
            "{uri} {content_type}"
        );
        assert!(
            reply.json["error"]["message"]
                .as_str()
                .is_some_and(|m| m.contains("body")),
            "{}",
            reply.json
        );
    }
}

#[tokio::test]
async fn a_complete_request_answered_too_late_is_a_503_that_keeps_the_connection() {
    let request = Request::get("/_fault/sleep?ms=2000")
        .body(Body::empty())
        .expect("request");
    let reply = send_with(settings(), request).await;
    assert_error(&reply, StatusCode::SERVICE_UNAVAILABLE, "timeout", None);
    assert_eq!(reply.headers.get("connection"), None);
}
