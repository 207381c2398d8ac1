//! `/healthz` (liveness) and `/readyz` (readiness).

use crate::http::error::code::ErrorCode;
use crate::http::error::{ApiError, ErrorBody};
use crate::http::state::AppState;
use axum::extract::State;
use axum::response::IntoResponse;
use axum::Json;
use serde::Serialize;
use utoipa::ToSchema;

/// Health status.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Health {
    /// Always `ok` when the service answers.
    #[schema(example = "ok")]
    pub status: &'static str,
}

/// Liveness: the process is up and serving.
///
/// Always 200 while the process answers; for a liveness probe.
#[utoipa::path(get, path = "/healthz", operation_id = "get_healthz", tag = "health", responses((status = 200, description = "The process is up and serving", body = Health)))]
pub async fn healthz() -> impl IntoResponse {
    (NO_STORE, Json(Health { status: "ok" }))
}

/// `Retry-After` of the `draining` 503, in seconds: short, because a retry
/// through the load balancer reaches another instance (or this one's
/// replacement), not this one.
pub const DRAINING_RETRY_AFTER_S: u32 = 1;

/// Readiness: ready to take traffic.
///
/// 200 while serving (the service has no dependencies to wait for); 503
/// `draining`, with `Retry-After`, from the start of shutdown, while the last
/// requests are still served.
#[utoipa::path(
    get,
    path = "/readyz", operation_id = "get_readyz",
    tag = "health",
    responses(
        (status = 200, description = "Ready to take traffic", body = Health),
        (status = 503, description = "Shutting down (`draining`, with `Retry-After`): send new traffic elsewhere", body = ErrorBody,
         example = json!({"error": {"code": "draining", "field": null, "message": "shutting down: send new requests elsewhere"}})),
    )
)]
pub async fn readyz(State(state): State<AppState>) -> Result<impl IntoResponse, ApiError> {
    if state.readiness.is_draining() {
        return Err(ApiError::new(
            ErrorCode::Draining,
            "shutting down: send new requests elsewhere",
        )
        .with_retry_after(DRAINING_RETRY_AFTER_S));
    }
    Ok((NO_STORE, Json(Health { status: "ok" })))
}

/// Probes answer for now: never cached.
const NO_STORE: [(axum::http::HeaderName, &str); 1] =
    [(axum::http::header::CACHE_CONTROL, "no-store")];
