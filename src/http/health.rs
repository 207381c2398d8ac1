//! `/healthz` (liveness) and `/readyz` (readiness).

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
#[utoipa::path(get, path = "/healthz", tag = "health", responses((status = 200, body = Health)))]
pub async fn healthz() -> Json<Health> {
    Json(Health { status: "ok" })
}

/// Readiness: ready to take traffic (the service has no dependencies to wait for).
#[utoipa::path(get, path = "/readyz", tag = "health", responses((status = 200, body = Health)))]
pub async fn readyz() -> Json<Health> {
    Json(Health { status: "ok" })
}
