//! A request body read under the batch body limit and held in the memory
//! budget while it is read and parsed (`POST /envelopes`).

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use crate::http::runtime::budget::Reservation;
use crate::http::state::AppState;
use axum::extract::{FromRequest, Request};
use axum::http::{header, StatusCode};
use bytes::Bytes;
use http_body_util::BodyExt;

/// The body's bytes and the reservation that covers them, grown as the bytes
/// arrive (never from the declared `Content-Length`, which only refuses a
/// body over the limit before it is read): each frame as it comes, plus
/// [`READ_BUFFER_BYTES`] for the connection's read buffer that the frames
/// share; then, for a body of several frames, twice its length while the
/// frames are joined into one buffer. Over the limit, declared or read: 413.
/// Budget exhausted: 503 naming `body`. The body cut short: 400 `bad_request`.
#[derive(Debug)]
pub struct BudgetedBody {
    /// The bytes received.
    pub bytes: Bytes,
    /// Their share of the memory budget, until the caller drops it.
    pub reservation: Reservation,
}

/// The most a body's frames pin besides their own bytes: the rest of the
/// connection's read buffer they were cut from (hyper's is at most
/// 8 KiB + 400 KiB).
pub const READ_BUFFER_BYTES: u64 = 512 * 1024;

impl FromRequest<AppState> for BudgetedBody {
    type Rejection = ApiError;

    async fn from_request(request: Request, state: &AppState) -> Result<Self, Self::Rejection> {
        let limit = state.settings.batch_body_limit;
        let declared = request
            .headers()
            .get(header::CONTENT_LENGTH)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.parse::<u64>().ok());
        if declared.is_some_and(|length| length > limit as u64) {
            return Err(ApiError::from_status(StatusCode::PAYLOAD_TOO_LARGE));
        }
        let mut reservation = state.responses.reserve(READ_BUFFER_BYTES, "body")?;
        let mut body = request.into_body();
        let mut frames: Vec<Bytes> = Vec::new();
        let mut received = 0usize;
        while let Some(frame) = body.frame().await {
            let Ok(data) = frame.map_err(read_failed)?.into_data() else {
                continue; // trailers carry no body bytes
            };
            received += data.len();
            if received > limit {
                return Err(ApiError::from_status(StatusCode::PAYLOAD_TOO_LARGE));
            }
            reservation.resize_to(received as u64 + READ_BUFFER_BYTES, "body")?;
            frames.push(data);
        }
        // One frame is the body as it is; none or several are joined (none
        // into an empty body).
        let bytes = match frames.len() {
            1 => frames.swap_remove(0),
            _ => {
                reservation.resize_to(2 * received as u64 + READ_BUFFER_BYTES, "body")?;
                let mut joined = Vec::with_capacity(received);
                for frame in frames.drain(..) {
                    joined.extend_from_slice(&frame);
                }
                Bytes::from(joined)
            }
        };
        drop(frames);
        reservation.resize_to(received as u64, "body")?;
        Ok(BudgetedBody { bytes, reservation })
    }
}

/// A body that could not be read: past a length limit (the route's
/// body-limit layer), 413; cut short or malformed, 400.
fn read_failed(e: axum::Error) -> ApiError {
    if over_the_limit(&e) {
        ApiError::from_status(StatusCode::PAYLOAD_TOO_LARGE)
    } else {
        ApiError::new(
            ErrorCode::BadRequest,
            format!("the body could not be read: {e}"),
        )
    }
}

/// Whether reading a body failed at a length limit (this extractor's, or the
/// route's body-limit layer's), somewhere in the error's chain.
fn over_the_limit(error: &(dyn std::error::Error + 'static)) -> bool {
    let mut cause = Some(error);
    while let Some(e) = cause {
        if e.is::<http_body_util::LengthLimitError>() {
            return true;
        }
        cause = e.source();
    }
    false
}
