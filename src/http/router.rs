//! The one route table: every operation of the OpenAPI document, in two
//! groups by body limit (every route with `--body-limit`; `POST /envelopes`
//! with `--batch-body-limit`), and the document they make together.

use crate::http::openapi::conventions::ResponseConventions;
use crate::http::openapi::{v3_0, ApiDoc};
use crate::http::routes::{
    envelope, envelopes, health, inverse, map, plot, precession, trajectory,
};
use crate::http::state::AppState;
use utoipa::OpenApi;
use utoipa_axum::{router::OpenApiRouter, routes};

/// The operations with the service's body limit.
fn operations() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .routes(routes!(envelope::envelope_post, envelope::envelope_get))
        .routes(routes!(
            precession::precession_post,
            precession::precession_get
        ))
        .routes(routes!(
            trajectory::trajectory_post,
            trajectory::query::trajectory_get
        ))
        .routes(routes!(trajectory::trajectory_csv_post))
        .routes(routes!(inverse::inverse_post, inverse::inverse_get))
        .routes(routes!(map::map_get))
        .routes(routes!(plot::bloom_get))
        .routes(routes!(plot::map_get))
        .routes(routes!(plot::trajectory_get))
        .routes(routes!(health::healthz))
        .routes(routes!(health::readyz))
}

/// The operations whose bodies may be large (`POST /envelopes`): their own
/// body limit.
fn batch_operations() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(envelopes::envelopes_post))
}

/// The routers (with the body limit, and with the batch body limit) and
/// their document, the document's conventions applied once all operations
/// are in it.
pub(crate) fn routes_and_document() -> (
    axum::Router<AppState>,
    axum::Router<AppState>,
    utoipa::openapi::OpenApi,
) {
    let (router, mut api) = operations().split_for_parts();
    let (batch_router, batch_api) = batch_operations().split_for_parts();
    api.merge(batch_api);
    utoipa::Modify::modify(&ResponseConventions, &mut api);
    let router = router.route("/openapi-3.0.json", v3_0::route(&api));
    (router, batch_router, api)
}
