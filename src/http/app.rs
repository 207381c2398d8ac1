//! The application: the route table under the tower-http layer stack,
//! CORS, Swagger UI and the panic response.

use crate::http::state::AppState;
use axum::http::{header, HeaderName, HeaderValue, Method, Request};
use axum::response::{IntoResponse, Response};
use axum::Router;
use tower::ServiceBuilder;
use tower_http::catch_panic::CatchPanicLayer;
use tower_http::compression::CompressionLayer;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::limit::RequestBodyLimitLayer;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::trace::{DefaultOnResponse, TraceLayer};
use utoipa_swagger_ui::SwaggerUi;

/// The application: routes, Swagger UI at `/docs/`, `/openapi.json`, and the
/// tower-http layers (request id, trace, the headers shared caches see,
/// `Connection: close` while draining, panic → 500, JSON error bodies, CORS,
/// conditional GET, gzip, ETag and caching headers, the time limit (408 or
/// 503), request content-codings refused, body limit).
pub fn app(state: AppState) -> Router {
    let (router, batch_router, api) = crate::http::router::routes_and_document();
    let api = crate::http::openapi::with_settings(api, &state.settings);
    // Both renderings state the running limits.
    let router = router
        .route("/openapi-3.0.json", crate::http::openapi::v3_0::route(&api))
        .route(
            "/openapi.json",
            crate::http::openapi::served(api.to_json().expect("the document serialises")),
        );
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
        .layer(axum::middleware::map_response(crate::http::middleware::caching::for_shared_caches))
        .layer(PropagateRequestIdLayer::new(request_id))
        .layer(axum::middleware::from_fn_with_state(
            state.readiness.clone(),
            crate::http::middleware::draining::close_while_draining,
        ))
        .layer(CatchPanicLayer::custom(panic_response))
        .layer(axum::middleware::map_response(crate::http::error::json_error_bodies))
        .layer(cors(&state))
        .layer(axum::middleware::from_fn(crate::http::middleware::caching::conditional))
        // Fastest gzip: large bodies (maps, trajectories) would otherwise spend
        // far longer in compression than in the solver.
        .layer(CompressionLayer::new().quality(tower_http::CompressionLevel::Fastest))
        .layer(axum::middleware::from_fn_with_state(
            state.settings.cache_max_age,
            crate::http::middleware::caching::validators,
        ))
        .layer(axum::middleware::from_fn_with_state(
            state.settings.request_timeout,
            crate::http::middleware::deadline::request_deadline,
        ))
        .layer(axum::middleware::from_fn(
            crate::http::middleware::content_encoding::refuse_encoded_bodies,
        ));
    crate::http::middleware::metrics::init();
    let batch_router = batch_router
        .route_layer(axum::middleware::from_fn(
            crate::http::middleware::metrics::track,
        ))
        .layer(RequestBodyLimitLayer::new(state.settings.batch_body_limit));
    let router = router
        .route(
            "/metrics",
            axum::routing::get(crate::http::middleware::metrics::render),
        )
        .route_layer(axum::middleware::from_fn(
            crate::http::middleware::metrics::track,
        ));
    let router = if state.settings.fault_routes {
        router.merge(crate::http::routes::fault::routes())
    } else {
        router
    };
    router
        .merge(crate::http::routes::page::routes())
        .merge(
            SwaggerUi::new("/docs")
                // Fetched relative to `/docs/`, so that it is found under a
                // path prefix too (`/spring/docs/` → `/spring/openapi.json`).
                .config(utoipa_swagger_ui::Config::new(["../openapi.json"])),
        )
        .fallback(crate::http::error::not_found)
        .layer(RequestBodyLimitLayer::new(state.settings.body_limit))
        .merge(batch_router)
        .with_state(state)
        .layer(layers)
}

fn cors(state: &AppState) -> CorsLayer {
    let mut methods = vec![Method::GET, Method::HEAD];
    if state.settings.cors_allow_post {
        methods.push(Method::POST);
    }
    let origins = if state.settings.cors_origins.trim() == "*" {
        AllowOrigin::any()
    } else {
        AllowOrigin::list(
            state
                .settings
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
    crate::http::error::ApiError::internal(format!("handler panicked: {detail}")).into_response()
}
