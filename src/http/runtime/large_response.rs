//! The sequence of every answer too large to build on an async worker,
//! written once: its predicted size reserved in the response budget before
//! the work (a `503` naming the parameter that sizes it when the budget
//! cannot take it), the bytes made on the solver pool, tagged from those
//! bytes when the answer is a cacheable GET's (so that the held body is never
//! collected again to hash it), and held in the budget until written.

use crate::http::error::ApiError;
use crate::http::runtime::budget::Reservation;
use crate::http::state::AppState;
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};

/// Whether an answer is cached by its `ETag` (a GET's) or not (a POST's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Caching {
    /// A GET answer: it carries the strong `ETag` of its bytes.
    Tagged,
    /// A POST answer: no validators.
    Untagged,
}

impl Caching {
    /// `Tagged` for a GET's answer.
    pub fn of_get(get: bool) -> Self {
        if get {
            Caching::Tagged
        } else {
            Caching::Untagged
        }
    }
}

/// The bytes of an answer and their media type.
#[derive(Debug)]
pub struct Rendered {
    /// The body.
    pub bytes: Vec<u8>,
    /// Its `Content-Type`.
    pub content_type: HeaderValue,
}

/// Reserve `predicted` bytes (refused naming `parameter`), make the answer's
/// bytes with `work` on the solver pool, and answer them held in the budget.
pub async fn render<F>(
    state: &AppState,
    predicted: u64,
    parameter: &'static str,
    caching: Caching,
    work: F,
) -> Result<Response, ApiError>
where
    F: FnOnce() -> Result<Rendered, ApiError> + Send + 'static,
{
    let reservation = state.responses.reserve(predicted, parameter)?;
    let rendered = state.solver.run(work).await?;
    Ok(respond(rendered, reservation, caching))
}

/// The answer of bytes made under `reservation`: tagged when cached, then
/// held (the reservation shrunk to the bytes' allocation) until written.
pub fn respond(rendered: Rendered, reservation: Reservation, caching: Caching) -> Response {
    let tag = (caching == Caching::Tagged)
        .then(|| crate::http::middleware::caching::etag_of(&rendered.bytes));
    let mut response = (
        [(header::CONTENT_TYPE, rendered.content_type)],
        reservation.hold(rendered.bytes),
    )
        .into_response();
    if let Some(tag) = tag {
        response.headers_mut().insert(header::ETAG, tag);
    }
    response
}
