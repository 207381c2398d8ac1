//! The sequence of every answer too large to build on an async worker,
//! written once: its predicted size reserved in the response budget before
//! the work (a `503` naming the parameter that sizes it when the budget
//! cannot take it), the bytes made on the solver pool, tagged from those
//! bytes when the answer is a cacheable GET's (so that the held body is never
//! collected again to hash it), and held in the budget until written.
//!
//! An answer whose text is much larger than what it is computed from (a
//! `/map` in JSON: 26 bytes of text for each 8-byte value) is instead
//! [`stream`]ed: its text is written chunk by chunk from the computed values
//! as the client takes it, so the memory it holds is the values and a
//! window of text, not the text. Its `ETag` is the same hash of the same
//! bytes, taken in a first pass over the chunks on the solver pool.

use crate::http::error::ApiError;
use crate::http::runtime::budget::Reservation;
use crate::http::state::AppState;
use axum::body::Body;
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use http_body::Frame;
use std::pin::Pin;
use std::task::{Context, Poll};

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

/// The text a streamed answer writes at a time.
pub const CHUNK_BYTES: usize = 64 * 1024;

/// Bytes of a streamed answer's text that may wait to be written: hyper's
/// write buffer (at most about 400 KiB) and the chunk being made. Reserved
/// with the answer, and held by its last chunk, which hyper writes after
/// every other.
pub const STREAM_WINDOW_BYTES: u64 = 512 * 1024;

/// What a streamed answer's text is made from, and where it has got to. A
/// clone starts from the same place (the tag's pass writes the text once
/// through a clone, the body again).
pub trait ChunkSource: Clone + Send + Unpin + 'static {
    /// Append the next part of the text to `out`, about [`CHUNK_BYTES`] (a
    /// single value past it at most); `true` once the text is complete.
    fn write_next(&mut self, out: &mut Vec<u8>) -> bool;
}

/// The strong `ETag` of the text `source` writes, in one pass that keeps
/// no more than a chunk (the same hash as [`respond`]'s of the whole bytes).
pub fn tag_of<S: ChunkSource>(source: &S) -> HeaderValue {
    let mut source = source.clone();
    let mut hasher = xxhash_rust::xxh3::Xxh3::new();
    let mut chunk = Vec::with_capacity(CHUNK_BYTES + 1024);
    loop {
        chunk.clear();
        let done = source.write_next(&mut chunk);
        hasher.update(&chunk);
        if done {
            break;
        }
    }
    crate::http::middleware::caching::etag_from_digest(hasher.digest128())
}

/// Reserve `predicted` bytes (refused naming `parameter`), make the answer's
/// source with `work` on the solver pool (and its tag there, when cached),
/// and answer its text as it is written, the reservation held until the
/// last chunk has been written.
pub async fn stream<S, F>(
    state: &AppState,
    predicted: u64,
    parameter: &'static str,
    caching: Caching,
    work: F,
) -> Result<Response, ApiError>
where
    S: ChunkSource,
    F: FnOnce() -> Result<(S, HeaderValue), ApiError> + Send + 'static,
{
    let reservation = state
        .responses
        .reserve(predicted + STREAM_WINDOW_BYTES, parameter)?;
    let (source, content_type, tag) = state
        .solver
        .run(move || {
            let (source, content_type) = work()?;
            let tag = (caching == Caching::Tagged).then(|| tag_of(&source));
            Ok((source, content_type, tag))
        })
        .await?;
    let body = Body::new(Streamed {
        source: Some(source),
        reservation: Some(reservation),
    });
    let mut response = ([(header::CONTENT_TYPE, content_type)], body).into_response();
    if let Some(tag) = tag {
        response.headers_mut().insert(header::ETAG, tag);
    }
    Ok(response)
}

/// A streamed answer's body: the source, until its text is complete, and
/// the reservation, until the last chunk (which takes the window's share of
/// it) has been written.
struct Streamed<S> {
    source: Option<S>,
    reservation: Option<Reservation>,
}

impl<S: ChunkSource> http_body::Body for Streamed<S> {
    type Data = Bytes;
    type Error = std::convert::Infallible;

    fn poll_frame(
        self: Pin<&mut Self>,
        _cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, Self::Error>>> {
        let this = self.get_mut();
        let Some(source) = this.source.as_mut() else {
            return Poll::Ready(None);
        };
        let mut chunk = Vec::with_capacity(CHUNK_BYTES + 1024);
        if !source.write_next(&mut chunk) {
            return Poll::Ready(Some(Ok(Frame::data(Bytes::from(chunk)))));
        }
        // The text is complete: the values go, and the last chunk holds the
        // window's share of the reservation until hyper has written it.
        this.source = None;
        let last = match this.reservation.take() {
            Some(mut reservation) => {
                reservation.shrink_to(STREAM_WINDOW_BYTES as usize);
                Bytes::from_owner(HeldChunk {
                    bytes: chunk,
                    _reservation: reservation,
                })
            }
            None => Bytes::from(chunk),
        };
        Poll::Ready(Some(Ok(Frame::data(last))))
    }

    fn is_end_stream(&self) -> bool {
        self.source.is_none()
    }
}

/// The last chunk of a streamed answer and the reservation it holds.
struct HeldChunk {
    bytes: Vec<u8>,
    _reservation: Reservation,
}

impl AsRef<[u8]> for HeldChunk {
    fn as_ref(&self) -> &[u8] {
        &self.bytes
    }
}
