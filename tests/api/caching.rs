//! Cacheable GETs: a 200 GET answer has a strong `ETag` (the hash of its
//! bytes, one per content coding) and `Cache-Control: public, max-age`; the
//! same URL gives the same tag; `If-None-Match` with it is a 304 without a
//! body; errors, POSTs and the probes are never cached; a cache sees one
//! `Vary` line and no request id in what it may store.

use crate::helpers::{get, send, send_with, Reply};
use axum::body::Body;
use axum::http::{Request, StatusCode};
use std::time::Duration;
use swinging_spring::http::Settings;

fn request(uri: &str, headers: &[(&str, &str)]) -> Request<Body> {
    let mut builder = Request::get(uri);
    for (name, value) in headers {
        builder = builder.header(*name, *value);
    }
    builder.body(Body::empty()).expect("request")
}

fn header<'a>(reply: &'a Reply, name: &str) -> Option<&'a str> {
    reply.headers.get(name).and_then(|v| v.to_str().ok())
}

/// A strong tag: 32 hex digits in quotes, then `-gzip` when compressed.
fn is_strong_tag(tag: &str, coding: Option<&str>) -> bool {
    let Some(inner) = tag.strip_prefix('"').and_then(|t| t.strip_suffix('"')) else {
        return false;
    };
    let hex = match coding {
        Some(c) => inner.strip_suffix(&format!("-{c}")).unwrap_or(""),
        None => inner,
    };
    hex.len() == 32 && hex.bytes().all(|b| b.is_ascii_hexdigit())
}

#[tokio::test]
async fn a_get_answer_is_tagged_and_revalidated_with_a_304() {
    for uri in [
        "/envelope?n=1&j=0.3&h=0.05",
        "/precession?n=0.01&j=0.003&h=0&g=9.81&length=1",
        "/inverse?n=1&p=0.9&precession_deg=30",
        "/trajectory?n=1&j=0.3&h=0.05&t_start=3&t_end=4&samples=3",
        "/map?nj=3&nh=2",
        "/plot/bloom.svg?j=0.3&h=0.05",
    ] {
        let first = get(uri).await;
        assert_eq!(first.status, StatusCode::OK, "{uri}: {}", first.text);
        let tag = header(&first, "etag").unwrap_or_else(|| panic!("{uri}: no ETag"));
        assert!(is_strong_tag(tag, None), "{uri}: {tag}");
        assert_eq!(
            header(&first, "cache-control"),
            Some("public, max-age=86400"),
            "{uri}"
        );
        let again = get(uri).await;
        assert_eq!(
            header(&again, "etag"),
            Some(tag),
            "{uri}: the same URL, the same tag"
        );

        let revalidated = send(request(uri, &[("if-none-match", tag)])).await;
        assert_eq!(revalidated.status, StatusCode::NOT_MODIFIED, "{uri}");
        assert!(revalidated.text.is_empty(), "{uri}: a 304 has no body");
        assert_eq!(header(&revalidated, "etag"), Some(tag), "{uri}");
        assert_eq!(
            header(&revalidated, "cache-control"),
            Some("public, max-age=86400")
        );
        let listed = format!("\"0123\", W/{tag}");
        let weakly = send(request(uri, &[("if-none-match", &listed)])).await;
        assert_eq!(
            weakly.status,
            StatusCode::NOT_MODIFIED,
            "{uri}: weak comparison"
        );

        let other = send(request(
            uri,
            &[("if-none-match", "\"0123456789abcdef0123456789abcdef\"")],
        ))
        .await;
        assert_eq!(other.status, StatusCode::OK, "{uri}");
        assert_eq!(other.text, first.text, "{uri}");
    }
}

#[tokio::test]
async fn different_answers_have_different_tags() {
    let a = get("/trajectory?n=1&j=0.3&h=0.05&t_start=3&t_end=4&samples=3").await;
    let b = get("/trajectory?n=1&j=0.3&h=0.05&t_start=3&t_end=5&samples=3").await;
    assert_ne!(a.text, b.text);
    assert_ne!(header(&a, "etag"), header(&b, "etag"));
}

#[tokio::test]
async fn a_compressed_answer_has_its_own_tag() {
    let uri = "/trajectory?n=1&j=0.3&h=0.05&periods=1&samples=2000";
    let plain = get(uri).await;
    let gzip = send(request(uri, &[("accept-encoding", "gzip")])).await;
    assert_eq!(header(&gzip, "content-encoding"), Some("gzip"));
    let tag = header(&gzip, "etag").expect("ETag");
    assert!(is_strong_tag(tag, Some("gzip")), "{tag}");
    let plain_tag = header(&plain, "etag").expect("ETag");
    assert_eq!(
        tag.replace("-gzip", ""),
        plain_tag,
        "one hash, one tag per coding"
    );
    let revalidated = send(request(
        uri,
        &[("accept-encoding", "gzip"), ("if-none-match", tag)],
    ))
    .await;
    assert_eq!(revalidated.status, StatusCode::NOT_MODIFIED);
    let other_coding = send(request(uri, &[("if-none-match", tag)])).await;
    assert_eq!(
        other_coding.status,
        StatusCode::OK,
        "the gzip tag does not validate the identity body"
    );
}

#[tokio::test]
async fn errors_posts_and_probes_are_not_cached() {
    let error = get("/envelope?n=1&j=2&h=0").await;
    assert_eq!(error.status, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(header(&error, "etag").is_none());
    assert_eq!(header(&error, "cache-control"), Some("no-store"));
    let missing = get("/nowhere").await;
    assert!(header(&missing, "etag").is_none());
    assert_eq!(header(&missing, "cache-control"), Some("no-store"));
    let post = crate::helpers::post_json(
        "/envelope",
        r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}}"#,
    )
    .await;
    assert_eq!(post.status, StatusCode::OK);
    assert!(header(&post, "etag").is_none());
    assert!(header(&post, "cache-control").is_none());
    for uri in ["/healthz", "/readyz", "/metrics"] {
        let probe = get(uri).await;
        assert_eq!(probe.status, StatusCode::OK, "{uri}");
        assert_eq!(header(&probe, "cache-control"), Some("no-store"), "{uri}");
        assert!(header(&probe, "etag").is_none(), "{uri}");
    }
}

#[tokio::test]
async fn the_page_keeps_its_own_max_age_and_is_tagged() {
    let page = get("/").await;
    assert_eq!(header(&page, "cache-control"), Some("public, max-age=60"));
    let tag = header(&page, "etag").expect("ETag");
    let revalidated = send(request("/", &[("if-none-match", tag)])).await;
    assert_eq!(revalidated.status, StatusCode::NOT_MODIFIED);
}

#[tokio::test]
async fn the_max_age_is_the_setting() {
    let settings = Settings {
        cache_max_age: Duration::from_secs(60),
        ..Settings::default()
    };
    let reply = send_with(settings, request("/envelope?n=1&j=0.3&h=0.05", &[])).await;
    assert_eq!(header(&reply, "cache-control"), Some("public, max-age=60"));
}

/// Every dimension in one `Vary` line (nginx keeps only the last of
/// several): the negotiated media type, the compression and, with a list of
/// CORS origins, the origin.
#[tokio::test]
async fn one_vary_line_names_every_dimension() {
    let settings = Settings {
        cors_origins: "https://a.example, https://b.example".to_string(),
        ..Settings::default()
    };
    let reply = send_with(
        settings,
        request(
            "/map?nj=3&nh=3&n=1",
            &[
                ("accept", "application/vnd.apache.arrow.stream"),
                ("accept-encoding", "gzip"),
                ("origin", "https://a.example"),
            ],
        ),
    )
    .await;
    assert_eq!(reply.status, StatusCode::OK);
    let lines: Vec<&str> = reply
        .headers
        .get_all("vary")
        .iter()
        .map(|v| v.to_str().expect("ascii"))
        .collect();
    assert_eq!(lines.len(), 1, "{lines:?}");
    let mut names: Vec<&str> = lines[0].split(", ").collect();
    names.sort_unstable();
    assert!(
        names.contains(&"accept")
            && names.contains(&"accept-encoding")
            && names.contains(&"origin"),
        "{lines:?}"
    );
    let revalidated = send(request(
        "/envelope?n=1&j=0.3&h=0.05",
        &[("if-none-match", "*"), ("accept-encoding", "gzip")],
    ))
    .await;
    assert_eq!(revalidated.status, StatusCode::NOT_MODIFIED);
    assert!(revalidated.headers.get_all("vary").iter().count() <= 1);
}

/// A cache would replay one request's id to every visitor: answers that
/// shared caches may store carry none; errors and POST answers keep it.
#[tokio::test]
async fn cacheable_answers_carry_no_request_id() {
    let id = [("x-request-id", "visitor-1")];
    for uri in ["/envelope?n=1&j=0.3&h=0.05", "/"] {
        let reply = send(request(uri, &id)).await;
        assert_eq!(reply.status, StatusCode::OK, "{uri}");
        assert!(header(&reply, "x-request-id").is_none(), "{uri}");
        let tag = header(&reply, "etag").expect("ETag").to_string();
        let revalidated = send(request(uri, &[id[0], ("if-none-match", &tag)])).await;
        assert_eq!(revalidated.status, StatusCode::NOT_MODIFIED, "{uri}");
        assert!(header(&revalidated, "x-request-id").is_none(), "{uri}");
    }
    let error = send(request("/envelope?n=1&j=2&h=0", &id)).await;
    assert_eq!(header(&error, "x-request-id"), Some("visitor-1"));
    let probe = send(request("/healthz", &id)).await;
    assert_eq!(header(&probe, "x-request-id"), Some("visitor-1"));
}

/// A URL of each GET operation of the document, by operation id.
const GET_OPERATIONS: &[(&str, &str)] = &[
    ("get_envelope", "/envelope?n=1&j=0.3&h=0.05"),
    ("get_precession", "/precession?n=1&j=0.3&h=0.05"),
    ("get_inverse", "/inverse?n=1&p=0.9&precession_deg=30"),
    (
        "get_trajectory",
        "/trajectory?n=1&j=0.3&h=0.05&periods=1&samples=3",
    ),
    ("get_map", "/map?n=1&nj=3&nh=2"),
    ("plot_bloom_svg", "/plot/bloom.svg?j=0.3&h=0.05"),
    (
        "plot_map_svg",
        "/plot/map.svg?quantity=error_dgc&nj=10&nh=10",
    ),
    (
        "plot_trajectory_svg",
        "/plot/trajectory.svg?j=0.3&h=0.05&periods=3",
    ),
    ("get_healthz", "/healthz"),
    ("get_readyz", "/readyz"),
];

/// The document says what the service answers to each GET: an operation
/// whose 200 is tagged and `public` declares the 304, the 200's `ETag`,
/// `Cache-Control` and `Vary` (naming `accept` exactly where the answer
/// sends it) and the `If-None-Match` parameter, and really answers 304 to
/// its own tag; the probes (`no-store`) declare none of it.
#[tokio::test]
async fn the_document_declares_what_each_get_answers() {
    let document = swinging_spring::http::openapi();
    let document = serde_json::to_value(&document).expect("JSON");
    let mut gets = std::collections::BTreeMap::new();
    for (path, item) in document["paths"].as_object().expect("paths") {
        if let Some(get) = item.get("get") {
            let id = get["operationId"].as_str().expect("operationId");
            gets.insert(id.to_string(), (path.clone(), get.clone()));
        }
    }
    let listed: std::collections::BTreeSet<String> = GET_OPERATIONS
        .iter()
        .map(|(id, _)| id.to_string())
        .collect();
    let documented: std::collections::BTreeSet<String> = gets.keys().cloned().collect();
    assert_eq!(
        listed, documented,
        "GET_OPERATIONS lists every GET operation"
    );

    for (id, uri) in GET_OPERATIONS {
        let (path, operation) = &gets[*id];
        assert!(uri.starts_with(path.as_str()), "{id}: {uri} is not {path}");
        let first = get(uri).await;
        assert_eq!(first.status, StatusCode::OK, "{uri}: {}", first.text);
        let ok = &operation["responses"]["200"]["headers"];
        let not_modified = &operation["responses"]["304"];
        let if_none_match = operation["parameters"]
            .as_array()
            .into_iter()
            .flatten()
            .find(|p| p["name"] == "If-None-Match");
        let Some(tag) = header(&first, "etag") else {
            assert_eq!(header(&first, "cache-control"), Some("no-store"), "{uri}");
            assert!(not_modified.is_null(), "{id}: no-store, yet a 304");
            assert!(ok["ETag"].is_null() && if_none_match.is_none(), "{id}");
            continue;
        };
        for name in ["ETag", "Cache-Control"] {
            assert_eq!(ok[name]["required"], true, "{id}: the 200's {name}");
            assert_eq!(
                not_modified["headers"][name]["required"], true,
                "{id}: {name}"
            );
        }
        assert!(not_modified["content"].is_null(), "{id}: a 304 has no body");
        let parameter = if_none_match.unwrap_or_else(|| panic!("{id}: no If-None-Match"));
        assert_eq!(
            (&parameter["in"], &parameter["required"]),
            (&"header".into(), &false.into())
        );
        // The document's patterns, and the values they stand for.
        assert_eq!(
            ok["ETag"]["schema"]["pattern"], "^\"[0-9a-f]{32}(-[a-z]+)?\"$",
            "{id}"
        );
        assert!(is_strong_tag(tag, None), "{id}: {tag}");
        assert_eq!(
            ok["Cache-Control"]["schema"]["pattern"], "^public, max-age=[0-9]+$",
            "{id}"
        );
        let cache_control = header(&first, "cache-control").expect("Cache-Control");
        assert_eq!(cache_control, "public, max-age=86400", "{id}");
        let vary = header(&first, "vary").unwrap_or("");
        let says_accept = ok["Vary"]["description"]
            .as_str()
            .expect("Vary")
            .contains("`accept` (");
        assert_eq!(
            vary.split(", ").any(|n| n == "accept"),
            says_accept,
            "{id}: Vary {vary:?} and the document"
        );

        let revalidated = send(request(uri, &[("if-none-match", tag)])).await;
        assert_eq!(revalidated.status, StatusCode::NOT_MODIFIED, "{uri}");
        assert!(revalidated.text.is_empty(), "{uri}");
        assert_eq!(header(&revalidated, "etag"), Some(tag), "{uri}");
        assert_eq!(header(&revalidated, "cache-control"), Some(cache_control));
    }
}
