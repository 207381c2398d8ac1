//! The HTTP layer: routes, DTOs, errors and the OpenAPI document. Handlers are
//! thin: extract → validated solver types → solver on the blocking pool → DTO.

pub mod arrow_framing;
pub mod arrow_ipc;
pub mod blocking;
pub mod budget;
pub mod caching;
pub mod columns;
pub mod content_encoding;
pub mod doc_conventions;
pub mod dto;
pub mod envelope;
pub mod envelopes;
pub mod error;
pub mod error_code;
pub mod extract;
pub mod fault;
pub mod health;
pub mod inverse;
pub mod map;
pub mod media;
pub mod metrics;
pub mod page;
pub mod physical;
pub mod plot;
pub mod precession;
pub mod responses;
pub mod settings;
pub mod trajectory;
pub mod trajectory_forms;
pub mod trajectory_query;

use axum::http::{header, HeaderName, HeaderValue, Method, Request, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Router;
use blocking::SolverPool;
use doc_conventions::ResponseConventions;
pub use settings::Settings;
use std::time::Duration;
use tower::ServiceBuilder;
use tower_http::catch_panic::CatchPanicLayer;
use tower_http::compression::CompressionLayer;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::limit::RequestBodyLimitLayer;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::{DefaultOnResponse, TraceLayer};
use utoipa::OpenApi;
use utoipa_axum::{router::OpenApiRouter, routes};
use utoipa_swagger_ui::SwaggerUi;

/// Shared state of the handlers, plus the settings the layers need.
#[derive(Debug, Clone)]
pub struct AppState {
    /// Bounded access to the blocking pool.
    pub solver: SolverPool,
    /// Limits on the work of a trajectory request.
    pub limits: crate::solver::trajectory::Limits,
    /// Readiness for `/readyz`; the process turns it off when it begins to
    /// shut down.
    pub readiness: health::Readiness,
    /// Bytes of large responses in flight.
    pub responses: budget::ResponseBudget,
    /// Most states of one `POST /envelopes`.
    pub max_batch_states: u64,
    /// Largest body of `POST /envelopes`, in bytes.
    pub batch_body_limit: usize,
    body_limit: usize,
    request_timeout: Duration,
    cache_max_age: Duration,
    cors_origins: String,
    cors_allow_post: bool,
    fault_routes: bool,
}

impl AppState {
    /// State for the given settings.
    pub fn new(settings: &Settings) -> Self {
        AppState {
            solver: SolverPool::new(settings.solver_slots, settings.solver_queue),
            limits: settings.trajectory_limits(),
            readiness: health::Readiness::new(),
            responses: budget::ResponseBudget::new(settings.response_budget_bytes),
            max_batch_states: settings.max_batch_states,
            batch_body_limit: settings.batch_body_limit,
            body_limit: settings.body_limit,
            request_timeout: settings.request_timeout,
            cache_max_age: settings.cache_max_age,
            cors_origins: settings.cors_origins.clone(),
            cors_allow_post: settings.cors_allow_post,
            fault_routes: settings.fault_routes,
        }
    }
}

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
struct ApiDoc;

fn routes() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .routes(routes!(envelope::envelope_post, envelope::envelope_get))
        .routes(routes!(
            precession::precession_post,
            precession::precession_get
        ))
        .routes(routes!(
            trajectory::trajectory_post,
            trajectory_query::trajectory_get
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
fn batch_routes() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(envelopes::envelopes_post))
}

/// The OpenAPI 3.1 document of the service.
pub fn openapi() -> utoipa::openapi::OpenApi {
    routes_and_document().2
}

/// The routers (with the body limit, and with the batch body limit) and
/// their document, the document's conventions applied once all operations
/// are in it.
fn routes_and_document() -> (
    axum::Router<AppState>,
    axum::Router<AppState>,
    utoipa::openapi::OpenApi,
) {
    let (router, mut api) = routes().split_for_parts();
    let (batch_router, batch_api) = batch_routes().split_for_parts();
    api.merge(batch_api);
    utoipa::Modify::modify(&ResponseConventions, &mut api);
    (router, batch_router, api)
}

/// The OpenAPI document as pretty JSON (the committed `openapi/openapi.json`).
pub fn openapi_json() -> String {
    openapi()
        .to_pretty_json()
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// The application: routes, Swagger UI at `/docs/`, `/openapi.json`, and the
/// tower-http layers (request id, trace, the headers shared caches see, panic →
/// 500, JSON error bodies, CORS,
/// conditional GET, gzip, ETag and caching headers, timeout, request
/// content-codings refused, body limit).
pub fn app(state: AppState) -> Router {
    let (router, batch_router, api) = routes_and_document();
    let request_id = HeaderName::from_static("x-request-id");
    let layers = ServiceBuilder::new()
        .layer(SetRequestIdLayer::new(request_id.clone(), MakeRequestUuid))
        .layer(
            TraceLayer::new_for_http().make_span_with(|request: &Request<_>| {
                let id = request
                    .headers()
                    .get("x-request-id")
                    .and_then(|v| v.to_str().ok())
                    .unwrap_or("-");
                tracing::info_span!("request", method = %request.method(), uri = %request.uri(), request_id = %id)
            })
            .on_response(DefaultOnResponse::new().level(tracing::Level::INFO)),
        )
        .layer(axum::middleware::map_response(caching::for_shared_caches))
        .layer(PropagateRequestIdLayer::new(request_id))
        .layer(CatchPanicLayer::custom(panic_response))
        .layer(axum::middleware::map_response(error::json_error_bodies))
        .layer(cors(&state))
        .layer(axum::middleware::from_fn(caching::conditional))
        // Fastest gzip: large bodies (maps, trajectories) would otherwise spend
        // far longer in compression than in the solver.
        .layer(CompressionLayer::new().quality(tower_http::CompressionLevel::Fastest))
        .layer(axum::middleware::from_fn_with_state(
            state.cache_max_age,
            caching::validators,
        ))
        .layer(TimeoutLayer::with_status_code(
            StatusCode::SERVICE_UNAVAILABLE,
            state.request_timeout,
        ))
        .layer(axum::middleware::from_fn(
            content_encoding::refuse_encoded_bodies,
        ));
    metrics::init();
    let batch_router = batch_router
        .route_layer(axum::middleware::from_fn(metrics::track))
        .layer(RequestBodyLimitLayer::new(state.batch_body_limit));
    let router = router
        .route("/metrics", axum::routing::get(metrics::render))
        .route_layer(axum::middleware::from_fn(metrics::track));
    let router = if state.fault_routes {
        router.merge(fault::routes())
    } else {
        router
    };
    router
        .merge(page::routes())
        .merge(
            SwaggerUi::new("/docs")
                .url("/openapi.json", api)
                // Fetched relative to `/docs/`, so that it is found under a
                // path prefix too (`/spring/docs/` → `/spring/openapi.json`).
                .config(utoipa_swagger_ui::Config::new(["../openapi.json"])),
        )
        .fallback(error::not_found)
        .layer(RequestBodyLimitLayer::new(state.body_limit))
        .merge(batch_router)
        .with_state(state)
        .layer(layers)
}

fn cors(state: &AppState) -> CorsLayer {
    let mut methods = vec![Method::GET, Method::HEAD];
    if state.cors_allow_post {
        methods.push(Method::POST);
    }
    let origins = if state.cors_origins.trim() == "*" {
        AllowOrigin::any()
    } else {
        AllowOrigin::list(
            state
                .cors_origins
                .split(',')
                .filter_map(|o| HeaderValue::from_str(o.trim()).ok()),
        )
    };
    CorsLayer::new()
        .allow_origin(origins)
        .allow_methods(methods)
        .allow_headers([header::CONTENT_TYPE])
        .expose_headers([HeaderName::from_static("x-request-id")])
}

fn panic_response(panic: Box<dyn std::any::Any + Send + 'static>) -> Response {
    let detail = panic
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| panic.downcast_ref::<&str>().copied())
        .unwrap_or("panic");
    error::ApiError::internal(format!("handler panicked: {detail}")).into_response()
}
