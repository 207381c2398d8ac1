//! While the service drains (from SIGTERM on, `startup`), every answer says
//! `Connection: close`, so that a client opens its next request on a new
//! connection, which the load balancer sends elsewhere, instead of sending it
//! on a kept-alive one the service is about to close (the race that loses a
//! request at the end of the drain delay).

use crate::http::runtime::readiness::Readiness;
use axum::extract::{Request, State};
use axum::http::{header, HeaderValue};
use axum::middleware::Next;
use axum::response::Response;

/// Middleware: `Connection: close` on every answer once draining has begun.
pub async fn close_while_draining(
    State(readiness): State<Readiness>,
    request: Request,
    next: Next,
) -> Response {
    let mut response = next.run(request).await;
    if readiness.is_draining() {
        response
            .headers_mut()
            .insert(header::CONNECTION, HeaderValue::from_static("close"));
    }
    response
}
