//! The teaching page at `/`: served from the binary, self-contained, and
//! calling only endpoints the API document describes.

use crate::helpers::get_text;

async fn fetch(uri: &str) -> (String, axum::http::HeaderMap, String) {
    let (headers, text) = get_text(uri).await;
    let content_type = headers["content-type"].to_str().expect("ascii").to_string();
    (content_type, headers, text)
}

#[tokio::test]
async fn the_page_and_its_assets_are_served_with_a_strict_policy() {
    let (html_type, headers, html) = fetch("/").await;
    assert!(html_type.starts_with("text/html"), "{html_type}");
    let policy = headers["content-security-policy"].to_str().expect("ascii");
    assert!(policy.contains("default-src 'self'"), "{policy}");
    for needle in [
        r#"id="precession-deg""#,
        r#"href="/docs/""#,
        r#"href="/openapi.json""#,
        r#"src="/page/app.js""#,
        r#"href="/page/style.css""#,
        r#"name="viewport""#,
    ] {
        assert!(html.contains(needle), "page lacks {needle}");
    }
    // Nothing from elsewhere: no absolute URLs in src/href attributes.
    assert!(!html.contains("src=\"http"), "external script");
    assert!(
        !html.contains("href=\"http"),
        "external link or style sheet"
    );
    let (js_type, _, js) = fetch("/page/app.js").await;
    assert!(js_type.starts_with("text/javascript"), "{js_type}");
    let (css_type, _, css) = fetch("/page/style.css").await;
    assert!(css_type.starts_with("text/css"), "{css_type}");
    assert!(css.contains("@media"), "no small-screen layout");
    assert!(
        !js.contains("http://") && !js.contains("https://"),
        "external call in the script"
    );
}

/// Every endpoint the script calls is in the API document.
#[tokio::test]
async fn the_script_calls_only_documented_endpoints() {
    let (_, _, js) = fetch("/page/app.js").await;
    let api = swinging_spring::http::openapi();
    let paths: Vec<&String> = api.paths.paths.keys().collect();
    let mut called = 0;
    for (start, _) in js.match_indices("api(\"") {
        let rest = &js[start + 5..];
        let method_end = rest.find('"').expect("method");
        let after = &rest[method_end + 1..];
        let quote = after.find(['"', '`']).expect("path quote");
        let path: String = after[quote + 1..]
            .chars()
            .take_while(|c| *c != '"' && *c != '`' && *c != '?' && *c != '$')
            .collect();
        assert!(
            paths.iter().any(|p| **p == path),
            "the page calls {path}, which the API document lacks"
        );
        called += 1;
    }
    assert!(called >= 4, "found only {called} API calls in the script");
}
