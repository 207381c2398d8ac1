//! The teaching page at `/` and the embeddable `<swinging-spring>` element:
//! ES modules by concern (API client, state, drawing, controls, the element),
//! compiled into the binary (no CDN, no build step, no third-party script),
//! calling only the public API. The page is built from the same element and
//! modules. Sources: `src/http/web/`.
//!
//! # Versioned URLs
//! Every module and the page's style sheet are served under one versioned
//! folder, `/embed/v/{version}/`, where `{version}` is a hash of all their
//! texts ([`web_version`]): an answer there never changes, so it is
//! `immutable` with a max-age of a year, and a new release has new URLs.
//! The modules import each other by relative paths, so one version's
//! modules always load together. The unversioned URLs a page embeds,
//! `/embed/swinging-spring.js` and its siblings, are one-line loaders
//! (`export * from "./v/{version}/….js"`) kept for a minute, as is the page
//! at `/`, which names the versioned files by relative URLs: behind a path
//! prefix (`/spring/` → the service's `/`) everything resolves under it.
//! A version other than the current one is a `404`: it is never answered
//! with other bytes.
//!
//! A page on another origin embeds the element with one module script; module
//! scripts are fetched with CORS, which the service's CORS layer answers (any
//! origin by default, `--cors-origins` to restrict).

use axum::body::Bytes;
use axum::http::{header, HeaderMap, HeaderValue};
use axum::routing::get;
use axum::Router;
use std::sync::LazyLock;

/// Everything the page loads comes from this service; nothing inline.
const CONTENT_SECURITY_POLICY: &str = "default-src 'self'; img-src 'self' data:; \
     object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'";

/// The page and the loaders: browsers and caches may keep them for a
/// minute, then revalidate them with their `ETag`, so that a new release
/// (new versioned URLs) shows up soon after.
const SHORT_LIVED: &str = "public, max-age=60";

/// A versioned file never changes: a year, and no revalidation.
const IMMUTABLE: &str = "public, max-age=31536000, immutable";

const HTML: &str = "text/html; charset=utf-8";
const JAVASCRIPT: &str = "text/javascript; charset=utf-8";
const CSS: &str = "text/css; charset=utf-8";

/// The page's HTML; its `embed/v/VERSION/` URLs are given the version.
const INDEX_HTML: &str = include_str!("../web/index.html");

/// Where the page's HTML names the versioned folder.
const VERSION_PLACEHOLDER: &str = "embed/v/VERSION/";

/// The element's modules, for any page: file name, text. Each also has an
/// unversioned loader at `/embed/{name}`.
pub const EMBED_MODULES: [(&str, &str); 5] = [
    (
        "swinging-spring.js",
        include_str!("../web/swinging-spring.js"),
    ),
    ("api.js", include_str!("../web/api.js")),
    ("state.js", include_str!("../web/state.js")),
    ("draw.js", include_str!("../web/draw.js")),
    ("controls.js", include_str!("../web/controls.js")),
];

/// The page's own files, in the same versioned folder: name, content type, text.
const PAGE_FILES: [(&str, &str, &str); 2] = [
    ("page.js", JAVASCRIPT, include_str!("../web/page.js")),
    ("page.css", CSS, include_str!("../web/style.css")),
];

/// The version of the web files: the first 64 bits of the XXH3-128 hash of
/// every versioned file's name and text, in hex.
pub fn web_version() -> &'static str {
    static VERSION: LazyLock<String> = LazyLock::new(|| {
        let mut all = Vec::new();
        let files = EMBED_MODULES
            .iter()
            .map(|(name, text)| (*name, *text))
            .chain(PAGE_FILES.iter().map(|(name, _, text)| (*name, *text)));
        for (name, text) in files {
            for part in [name, "\0", text, "\0"] {
                all.extend_from_slice(part.as_bytes());
            }
        }
        let hash = xxhash_rust::xxh3::xxh3_128(&all);
        format!("{:016x}", (hash >> 64) as u64)
    });
    &VERSION
}

/// The path of a versioned file, e.g. `/embed/v/0123456789abcdef/api.js`.
pub fn versioned_path(name: &str) -> String {
    format!("/embed/v/{}/{name}", web_version())
}

/// One file's answer: its bytes and headers (the page's files also carry the
/// content security policy).
fn file(
    content_type: &'static str,
    cache_control: &'static str,
    body: impl Into<Bytes>,
    policy: bool,
) -> (HeaderMap, Bytes) {
    let mut headers = HeaderMap::new();
    headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(content_type));
    headers.insert(
        header::CACHE_CONTROL,
        HeaderValue::from_static(cache_control),
    );
    headers.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    if policy {
        headers.insert(
            header::CONTENT_SECURITY_POLICY,
            HeaderValue::from_static(CONTENT_SECURITY_POLICY),
        );
    }
    (headers, body.into())
}

fn serve<S: Clone + Send + Sync + 'static>(
    router: Router<S>,
    path: &str,
    response: (HeaderMap, Bytes),
) -> Router<S> {
    router.route(path, get(move || std::future::ready(response.clone())))
}

/// `GET /`, `/embed/v/{version}/*`, the loaders `/embed/*.js` and, for a
/// page cached before versioned URLs, `/page/app.js` and `/page/style.css`
/// (not part of the API document).
pub fn routes<S: Clone + Send + Sync + 'static>() -> Router<S> {
    let version = web_version();
    let versioned = format!("embed/v/{version}/");
    let mut router = Router::new();
    let index = INDEX_HTML.replace(VERSION_PLACEHOLDER, &versioned);
    router = serve(router, "/", file(HTML, SHORT_LIVED, index, true));
    for (name, text) in EMBED_MODULES {
        router = serve(
            router,
            &versioned_path(name),
            file(JAVASCRIPT, IMMUTABLE, text, false),
        );
        let loader = format!(
            "// The current release of {name}: its versioned URL never changes.\n\
             export * from \"./v/{version}/{name}\";\n"
        );
        router = serve(
            router,
            &format!("/embed/{name}"),
            file(JAVASCRIPT, SHORT_LIVED, loader, false),
        );
    }
    for (name, content_type, text) in PAGE_FILES {
        router = serve(
            router,
            &versioned_path(name),
            file(content_type, IMMUTABLE, text, true),
        );
    }
    let app_loader = format!("import \"../{versioned}page.js\";\n");
    router = serve(
        router,
        "/page/app.js",
        file(JAVASCRIPT, SHORT_LIVED, app_loader, true),
    );
    let style_loader = format!("@import url(\"../{versioned}page.css\");\n");
    serve(
        router,
        "/page/style.css",
        file(CSS, SHORT_LIVED, style_loader, true),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_names_the_versioned_folder() {
        assert!(INDEX_HTML.contains(&format!("{VERSION_PLACEHOLDER}page.js")));
        assert!(INDEX_HTML.contains(&format!("{VERSION_PLACEHOLDER}page.css")));
    }

    #[test]
    fn the_version_is_16_hex_digits() {
        let version = web_version();
        assert_eq!(version.len(), 16);
        assert!(version.bytes().all(|b| b.is_ascii_hexdigit()));
    }
}
