//! A request body read under the batch body limit and held in the response
//! budget while it is read and parsed (`POST /envelopes`).

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use crate::http::runtime::budget::Reservation;
use crate::http::state::AppState;
use axum::extract::{FromRequest, Request};
use axum::http::{header, StatusCode};
use bytes::Bytes;

/// The body's bytes and the reservation that covers them: its declared
/// `Content-Length` (or, without one, the whole limit) is reserved before a
/// byte is read. Over the limit, declared or read: 413. Budget exhausted:
/// 503 naming `body`. The body cut short: 400 `bad_request`.
#[derive(Debug)]
pub struct BudgetedBody {
    /// The bytes received.
    pub bytes: Bytes,
    /// Their share of the response budget, until the caller drops it.
    pub reservation: Reservation,
}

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
        let reservation = state
            .responses
            .reserve(declared.unwrap_or(limit as u64), "body")?;
        let bytes = axum::body::to_bytes(request.into_body(), limit)
            .await
            .map_err(|e| {
                if over_the_limit(&e) {
                    ApiError::from_status(StatusCode::PAYLOAD_TOO_LARGE)
                } else {
                    ApiError::new(
                        ErrorCode::BadRequest,
                        format!("the body could not be read: {e}"),
                    )
                }
            })?;
        Ok(BudgetedBody { bytes, reservation })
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
