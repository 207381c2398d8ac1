//! The served OpenAPI document equals the committed `openapi/openapi.json`.
//! Regenerate with: `cargo run --release -- openapi > openapi/openapi.json`.

use crate::helpers::get;
use axum::http::StatusCode;
use serde_json::Value;

fn committed() -> Value {
    serde_json::from_str(include_str!("../../openapi/openapi.json")).expect("committed JSON")
}

#[tokio::test]
async fn served_document_equals_committed_copy() {
    let reply = get("/openapi.json").await;
    assert_eq!(reply.status, StatusCode::OK);
    assert_eq!(
        reply.json,
        committed(),
        "openapi/openapi.json is stale: run `cargo run --release -- openapi > openapi/openapi.json`"
    );
    assert_eq!(reply.json["openapi"], "3.1.0");
}

#[test]
fn committed_copy_is_byte_identical_to_the_generator() {
    let generated = swinging_spring::http::openapi_json();
    assert_eq!(
        generated.trim_end(),
        include_str!("../../openapi/openapi.json").trim_end(),
        "openapi/openapi.json is stale: run `cargo run --release -- openapi > openapi/openapi.json`"
    );
}

#[tokio::test]
async fn document_lists_every_operation_and_error_schema() {
    let doc = committed();
    for (path, method) in [
        ("/envelope", "get"),
        ("/envelope", "post"),
        ("/precession", "get"),
        ("/precession", "post"),
        ("/trajectory", "post"),
        ("/inverse", "post"),
        ("/map", "get"),
        ("/plot/bloom.svg", "get"),
        ("/plot/map.svg", "get"),
        ("/plot/trajectory.svg", "get"),
        ("/healthz", "get"),
        ("/readyz", "get"),
    ] {
        assert!(
            doc["paths"][path][method].is_object(),
            "{method} {path} missing"
        );
    }
    assert!(doc["components"]["schemas"]["ErrorBody"].is_object());
    assert!(
        doc["paths"]["/envelope"]["post"]["requestBody"]["content"]["application/json"]["examples"]
            .is_object()
    );
}

#[tokio::test]
async fn swagger_ui_is_served_offline() {
    let reply = crate::helpers::send(
        axum::http::Request::get("/docs/")
            .body(axum::body::Body::empty())
            .expect("request"),
    )
    .await;
    assert_eq!(reply.status, StatusCode::OK);
    assert!(
        reply.content_type.starts_with("text/html"),
        "{}",
        reply.content_type
    );
    let js = get("/docs/swagger-ui-bundle.js").await;
    assert_eq!(js.status, StatusCode::OK);
    // The document and the operations are found relative to the page and
    // the document: under a path prefix they stay under it.
    let initializer = get("/docs/swagger-initializer.js").await;
    assert!(
        initializer.text.contains("\"../openapi.json\""),
        "{}",
        initializer.text
    );
    let document = get("/openapi.json").await;
    assert_eq!(document.json["servers"][0]["url"], ".");
}

/// Every `$ref` of the document points at a schema it defines (an
/// unresolvable reference hides that part of the API from clients and fuzzers).
#[test]
fn every_reference_resolves() {
    let text = swinging_spring::http::openapi_json();
    let document: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let defined = document["components"]["schemas"]
        .as_object()
        .expect("schemas")
        .keys()
        .cloned()
        .collect::<std::collections::BTreeSet<_>>();
    let mut missing = Vec::new();
    for (i, _) in text.match_indices("#/components/schemas/") {
        let name: String = text[i + 21..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if !defined.contains(&name) {
            missing.push(name);
        }
    }
    assert!(missing.is_empty(), "unresolvable references: {missing:?}");
}

/// Every operation has a one-line summary and a description (where the rules
/// the schema cannot state are named), and every response a description.
#[test]
fn every_operation_and_response_is_described() {
    let doc = committed();
    let paths = doc["paths"].as_object().expect("paths");
    for (path, item) in paths {
        for (method, operation) in item.as_object().expect("path item") {
            let text = |key: &str| operation[key].as_str().unwrap_or("").trim().to_string();
            assert!(!text("summary").is_empty(), "{method} {path}: no summary");
            assert!(
                !text("summary").contains('\n'),
                "{method} {path}: summary of several lines"
            );
            assert!(
                !text("description").is_empty(),
                "{method} {path}: no description"
            );
            for (status, response) in operation["responses"].as_object().expect("responses") {
                let described = response["description"]
                    .as_str()
                    .is_some_and(|d| !d.trim().is_empty());
                assert!(described, "{method} {path} {status}: no description");
            }
        }
    }
}

/// The OpenAPI 3.0.3 rendering (for 3.0-only generators such as progenitor)
/// equals the committed `openapi/openapi-3.0.json`.
/// Regenerate with: `cargo run --release -- openapi --v3-0 > openapi/openapi-3.0.json`.
#[test]
fn committed_3_0_rendering_is_byte_identical_to_the_generator() {
    let generated = swinging_spring::http::openapi_3_0_json();
    assert_eq!(
        generated.trim_end(),
        include_str!("../../openapi/openapi-3.0.json").trim_end(),
        "openapi/openapi-3.0.json is stale: run `cargo run --release -- openapi --v3-0 > openapi/openapi-3.0.json`"
    );
}

#[tokio::test]
async fn served_3_0_rendering_is_json_of_version_3_0_3() {
    let reply = get("/openapi-3.0.json").await;
    assert_eq!(reply.status, StatusCode::OK);
    assert!(
        reply.content_type.starts_with("application/json"),
        "{}",
        reply.content_type
    );
    assert_eq!(reply.json["openapi"], "3.0.3");
    let committed_3_0: Value = serde_json::from_str(include_str!("../../openapi/openapi-3.0.json"))
        .expect("committed JSON");
    assert_eq!(
        reply.json, committed_3_0,
        "openapi/openapi-3.0.json is stale: run `cargo run --release -- openapi --v3-0 > openapi/openapi-3.0.json`"
    );
    // The same operations as the 3.1 document, and not itself one of them.
    let paths = |doc: &Value| {
        doc["paths"]
            .as_object()
            .expect("paths")
            .keys()
            .cloned()
            .collect::<Vec<_>>()
    };
    assert_eq!(paths(&reply.json), paths(&committed()));
    assert!(reply.json["paths"].get("/openapi-3.0.json").is_none());
}
