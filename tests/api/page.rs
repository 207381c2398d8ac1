//! The teaching page at `/`: served from the binary, self-contained, and
//! calling only endpoints the API document describes.

use crate::helpers::get_text;

async fn fetch(uri: &str) -> (String, axum::http::HeaderMap, String) {
    let (headers, text) = get_text(uri).await;
    let content_type = headers["content-type"].to_str().expect("ascii").to_string();
    (content_type, headers, text)
}

/// The versioned path of a web file (`/embed/v/{version}/{name}`).
fn versioned(name: &str) -> String {
    swinging_spring::http::internals::versioned_path(name)
}

#[tokio::test]
async fn the_page_and_its_assets_are_served_with_a_strict_policy() {
    let (html_type, headers, html) = fetch("/").await;
    assert!(html_type.starts_with("text/html"), "{html_type}");
    let policy = headers["content-security-policy"].to_str().expect("ascii");
    assert!(policy.contains("default-src 'self'"), "{policy}");
    // Relative URLs: behind a path prefix they resolve under it.
    let script = format!(
        r#"<script type="module" src="{}">"#,
        &versioned("page.js")[1..]
    );
    let style = format!(r#"href="{}""#, &versioned("page.css")[1..]);
    for needle in [
        r#"id="precession-deg""#,
        r#"href="docs/""#,
        r#"href="openapi.json""#,
        script.as_str(),
        r#"<swinging-spring id="spring""#,
        style.as_str(),
        r#"name="viewport""#,
    ] {
        assert!(html.contains(needle), "page lacks {needle}");
    }
    // Nothing from elsewhere, nothing from the service's root: no absolute
    // URLs and no root-relative paths in src/href attributes.
    for attribute in ["src=\"", "href=\""] {
        for (at, _) in html.match_indices(attribute) {
            let value = &html[at + attribute.len()..];
            assert!(
                !value.starts_with("http") && !value.starts_with('/'),
                "{}",
                &value[..value.find('"').unwrap_or(value.len())]
            );
        }
    }
    let (js_type, _, js) = fetch(&versioned("page.js")).await;
    assert!(js_type.starts_with("text/javascript"), "{js_type}");
    let (css_type, _, css) = fetch(&versioned("page.css")).await;
    assert!(css_type.starts_with("text/css"), "{css_type}");
    assert!(css.contains("@media"), "no small-screen layout");
    assert!(
        !js.contains("http://") && !js.contains("https://"),
        "external call in the script"
    );
}

/// The scripts of the page and of the element: every module the page's
/// script imports, transitively (imports are absolute or relative paths on
/// this service), with its path, from the page's script.
async fn modules() -> Vec<(String, String)> {
    let mut seen: Vec<(String, String)> = Vec::new();
    let mut queue = vec![versioned("page.js")];
    while let Some(path) = queue.pop() {
        if seen.iter().any(|(p, _)| *p == path) {
            continue;
        }
        let (content_type, _, js) = fetch(&path).await;
        assert!(
            content_type.starts_with("text/javascript"),
            "{path}: {content_type}"
        );
        // `import … from "./x.js";` (over one line or several), `import "/x.js";`.
        for (end, _) in js.match_indices(".js\"") {
            let open = js[..end].rfind('"').expect("opening quote");
            let before = js[..open].trim_end();
            if !(before.ends_with("from") || before.ends_with("import")) {
                continue;
            }
            let target = &js[open + 1..end + 3];
            let resolved = match target.strip_prefix("./") {
                Some(sibling) => format!("{}/{sibling}", &path[..path.rfind('/').expect("dir")]),
                None => target.to_string(),
            };
            assert!(
                resolved.starts_with('/'),
                "{path} imports {target} from elsewhere"
            );
            queue.push(resolved);
        }
        seen.push((path, js));
    }
    seen
}

#[tokio::test]
async fn the_page_is_built_from_the_element_s_modules() {
    let modules = modules().await;
    let paths: Vec<&str> = modules.iter().map(|(p, _)| p.as_str()).collect();
    for (name, _) in swinging_spring::http::internals::EMBED_MODULES {
        let path = versioned(name);
        assert!(
            paths.contains(&path.as_str()),
            "the page does not load {path}: {paths:?}"
        );
    }
    // No other host: no absolute URL outside comments.
    for (path, js) in &modules {
        for line in js.lines().filter(|l| !l.trim_start().starts_with("//")) {
            assert!(
                !line.contains("http://") && !line.contains("https://"),
                "{path}: an absolute URL in {line}"
            );
        }
    }
}

/// Every endpoint the scripts call is in the API document (calls are
/// `api.get("name", …)` and `api.post("name", …)` on the API client).
#[tokio::test]
async fn the_scripts_call_only_documented_endpoints() {
    let api = swinging_spring::http::openapi();
    let paths: Vec<&String> = api.paths.paths.keys().collect();
    let mut called = Vec::new();
    for (module, js) in modules().await {
        for pattern in ["api.get(\"", "api.post(\""] {
            for (start, _) in js.match_indices(pattern) {
                let rest = &js[start + pattern.len()..];
                let name = &rest[..rest.find('"').expect("closing quote")];
                let path = format!("/{name}");
                assert!(
                    paths.iter().any(|p| **p == path),
                    "{module} calls {path}, which the API document lacks"
                );
                called.push(path);
            }
        }
    }
    for path in ["/precession", "/trajectory", "/inverse"] {
        assert!(
            called.iter().any(|c| c == path),
            "no call of {path}: {called:?}"
        );
    }
}

/// A page on another origin loads the element's modules with CORS.
#[tokio::test]
async fn the_element_s_modules_answer_cross_origin_requests() {
    use axum::body::Body;
    use axum::http::Request;
    let paths = swinging_spring::http::internals::EMBED_MODULES
        .iter()
        .flat_map(|(name, _)| [format!("/embed/{name}"), versioned(name)]);
    for path in paths {
        let reply = crate::helpers::send(
            Request::get(&path)
                .header("origin", "https://teacher.example")
                .body(Body::empty())
                .expect("request"),
        )
        .await;
        assert_eq!(reply.status, axum::http::StatusCode::OK, "{path}");
        assert_eq!(
            reply
                .headers
                .get("access-control-allow-origin")
                .and_then(|v| v.to_str().ok()),
            Some("*"),
            "{path}"
        );
        assert!(reply.content_type.starts_with("text/javascript"), "{path}");
        assert_eq!(
            reply
                .headers
                .get("x-content-type-options")
                .map(|v| v.as_bytes()),
            Some(&b"nosniff"[..])
        );
    }
}

/// Versioned files are immutable; the unversioned module URLs and the
/// page are short-lived loaders of the current version; another version is
/// a `404` that no cache keeps.
#[tokio::test]
async fn versioned_files_are_immutable_and_loaders_short_lived() {
    use crate::helpers::get;
    for (name, text) in swinging_spring::http::internals::EMBED_MODULES {
        let file = get(&versioned(name)).await;
        assert_eq!(file.status, 200, "{name}");
        assert_eq!(
            file.headers["cache-control"], "public, max-age=31536000, immutable",
            "{name}"
        );
        assert_eq!(file.text, text, "{name}");
        let (headers, loader) = get_text(&format!("/embed/{name}")).await;
        assert_eq!(headers["cache-control"], "public, max-age=60", "{name}");
        let version = swinging_spring::http::internals::web_version();
        assert!(
            loader.contains(&format!("export * from \"./v/{version}/{name}\";")),
            "{name}: {loader}"
        );
    }
    let (headers, _) = get_text("/").await;
    assert_eq!(headers["cache-control"], "public, max-age=60");
    let stale = get("/embed/v/0000000000000000/swinging-spring.js").await;
    assert_eq!(stale.status, 404);
    assert_eq!(stale.headers["cache-control"], "no-store");
    // A page cached before versioned URLs still finds its script and style.
    let (_, app) = get_text("/page/app.js").await;
    assert!(
        app.contains(&format!("\"..{}\"", versioned("page.js"))),
        "{app}"
    );
    let (_, style) = get_text("/page/style.css").await;
    assert!(style.contains(&versioned("page.css")), "{style}");
}
