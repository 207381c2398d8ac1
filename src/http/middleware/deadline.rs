//! The request time limit (`--request-timeout-ms`), whose answer says whose
//! side was slow: a request still sending its body when the limit passes is
//! a `408` `timeout` that closes the connection (the client's delay, as for a
//! head that does not arrive, `startup::accept`); any other request over the
//! limit is a `503` `timeout` (the service's).
//!
//! In place of tower-http's `TimeoutLayer`, which answers one status for both.

use crate::http::error::{ApiError, ErrorCode};
use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use http_body::{Body as _, Frame, SizeHint};
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::Duration;

/// Middleware: run the request under `limit`.
pub async fn request_deadline(
    State(limit): State<Duration>,
    request: Request,
    next: Next,
) -> Response {
    let received = Arc::new(AtomicBool::new(request.body().is_end_stream()));
    let request = request.map(|body| {
        Body::new(Watched {
            body,
            received: Arc::clone(&received),
        })
    });
    match tokio::time::timeout(limit, next.run(request)).await {
        Ok(response) => response,
        Err(_) if !received.load(Ordering::Acquire) => {
            let mut response = ApiError {
                status: StatusCode::REQUEST_TIMEOUT,
                ..ApiError::new(
                    ErrorCode::Timeout,
                    "the request body was not received in full within the request time limit",
                )
            }
            .into_response();
            // The rest of the body is not read: the connection cannot be reused.
            response
                .headers_mut()
                .insert(header::CONNECTION, HeaderValue::from_static("close"));
            response
        }
        Err(_) => ApiError::from_status(StatusCode::SERVICE_UNAVAILABLE).into_response(),
    }
}

/// A request body that records when its last byte has been read.
struct Watched {
    body: Body,
    received: Arc<AtomicBool>,
}

impl http_body::Body for Watched {
    type Data = bytes::Bytes;
    type Error = axum::Error;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Self::Data>, Self::Error>>> {
        let polled = Pin::new(&mut self.body).poll_frame(cx);
        if matches!(polled, Poll::Ready(None)) || self.body.is_end_stream() {
            self.received.store(true, Ordering::Release);
        }
        polled
    }

    fn is_end_stream(&self) -> bool {
        self.body.is_end_stream()
    }

    fn size_hint(&self) -> SizeHint {
        self.body.size_hint()
    }
}
