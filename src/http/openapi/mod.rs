//! The OpenAPI 3.1 document: its base (info, server, tags) here, what every
//! operation shares in [`conventions`], the refusals several operations
//! share in [`refusals`]; the operations come from the route table.

pub(crate) mod conventions;
pub(crate) mod refusals;
pub(crate) mod v3_0;

use utoipa::OpenApi;

#[derive(OpenApi)]
#[openapi(
    servers((url = ".", description = "The service that serves this document (relative to the document's URL, so that a service under a path prefix is called under it)")),
    info(
        title = "swinging-spring",
        description = "Pulsation and precession of the resonant swinging spring (elastic pendulum at 2:1 resonance), computed exactly from the invariants of the three-wave equations after Lynch & Houghton, *Pulsation and precession of the resonant swinging spring*. Equation labels such as (dphi) refer to that paper.",
        license(name = "MIT", identifier = "MIT")
    ),
    tags(
        (name = "envelope", description = "Envelope of a state: roots, pulsation, period, precession, regime"),
        (name = "precession", description = "Exact precession angle and the paper's approximations"),
        (name = "inverse", description = "Initial conditions for a prescribed pulsation and precession"),
        (name = "map", description = "Grids over the accessible domain: the data of the paper's contour figures"),
        (name = "plot", description = "The paper's pictures as SVG"),
        (name = "trajectory", description = "Time series of the amplitudes and of the bob: analytic, numerical, cubic and full models"),
        (name = "health", description = "Liveness and readiness probes"),
    )
)]
pub(crate) struct ApiDoc;

/// The OpenAPI 3.1 document of the service.
pub fn openapi() -> utoipa::openapi::OpenApi {
    crate::http::router::routes_and_document().2
}

/// The OpenAPI document as pretty JSON (the committed `openapi/openapi.json`).
pub fn openapi_json() -> String {
    openapi()
        .to_pretty_json()
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}
