//! The teaching page at `/` and the embeddable `<swinging-spring>` element:
//! ES modules by concern (API client, state, drawing, controls, the element),
//! compiled into the binary (no CDN, no build step, no third-party script),
//! calling only the public API. The page is built from the same element and
//! modules. Sources: `src/http/web/`.
//!
//! A page on another origin embeds the element with one module script,
//! `GET /embed/swinging-spring.js`, whose imports are its siblings under
//! `/embed/`; module scripts are fetched with CORS, which the service's CORS
//! layer answers (any origin by default, `--cors-origins` to restrict).

use axum::http::header;
use axum::response::IntoResponse;
use axum::routing::get;
use axum::Router;

/// Everything the page loads comes from this service; nothing inline.
const CONTENT_SECURITY_POLICY: &str = "default-src 'self'; img-src 'self' data:; \
     object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'";

/// Browsers may keep the page and the modules for a minute, then revalidate
/// them with their `ETag`: a new release shows up soon after.
const CACHE_CONTROL: &str = "public, max-age=60";

const HTML: &str = "text/html; charset=utf-8";
const JAVASCRIPT: &str = "text/javascript; charset=utf-8";
const CSS: &str = "text/css; charset=utf-8";

/// The page's files: path, content type, text.
const PAGE: [(&str, &str, &str); 3] = [
    ("/", HTML, include_str!("web/index.html")),
    ("/page/app.js", JAVASCRIPT, include_str!("web/page.js")),
    ("/page/style.css", CSS, include_str!("web/style.css")),
];

/// The element's modules, for any page: path, text.
pub const EMBED_MODULES: [(&str, &str); 5] = [
    (
        "/embed/swinging-spring.js",
        include_str!("web/swinging-spring.js"),
    ),
    ("/embed/api.js", include_str!("web/api.js")),
    ("/embed/state.js", include_str!("web/state.js")),
    ("/embed/draw.js", include_str!("web/draw.js")),
    ("/embed/controls.js", include_str!("web/controls.js")),
];

fn page_file(content_type: &'static str, body: &'static str) -> impl IntoResponse + Clone {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CACHE_CONTROL, CACHE_CONTROL),
            (header::CONTENT_SECURITY_POLICY, CONTENT_SECURITY_POLICY),
            (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        ],
        body,
    )
}

fn module(body: &'static str) -> impl IntoResponse + Clone {
    (
        [
            (header::CONTENT_TYPE, JAVASCRIPT),
            (header::CACHE_CONTROL, CACHE_CONTROL),
            (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        ],
        body,
    )
}

/// `GET /`, `/page/*` and `/embed/*` (not part of the API document).
pub fn routes<S: Clone + Send + Sync + 'static>() -> Router<S> {
    let mut router = Router::new();
    for (path, content_type, body) in PAGE {
        let response = page_file(content_type, body);
        router = router.route(path, get(move || std::future::ready(response.clone())));
    }
    for (path, body) in EMBED_MODULES {
        let response = module(body);
        router = router.route(path, get(move || std::future::ready(response.clone())));
    }
    router
}
