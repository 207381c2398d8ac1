//! The contract as generated clients read it: what the document declares is
//! what the service accepts and answers (`null` where the schema allows it,
//! the GET forms' bounds those of their POST bodies, the served document's
//! limits the running ones, one negotiation by `Accept`), and no error names
//! an empty field.

use crate::helpers::{assert_error, get, post_json, send, send_with};
use axum::body::Body;
use axum::http::{Request, StatusCode};
use serde_json::{json, Value};
use swinging_spring::http::Settings;

/// `spring` and `alpha` are `oneOf [X, null]` in the schemas of
/// `POST /envelope` and `POST /precession`: `null` is accepted as absent.
#[tokio::test]
async fn a_null_spring_is_an_absent_spring() {
    for path in ["/envelope", "/precession"] {
        let with_null = post_json(
            path,
            r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}, "spring": null, "alpha": null}"#,
        )
        .await;
        let without = post_json(path, r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}}"#).await;
        assert_eq!(
            with_null.status,
            StatusCode::OK,
            "{path}: {}",
            with_null.json
        );
        assert_eq!(with_null.text, without.text, "{path}");
    }
    // A form's key is not nullable: `null` there is still refused.
    let refused = post_json("/envelope", r#"{"invariants": null}"#).await;
    assert_eq!(refused.status, StatusCode::UNPROCESSABLE_ENTITY);
}

/// `GET /inverse` has no body: neither or both angles name a parameter.
#[tokio::test]
async fn get_inverse_names_its_angle_parameters() {
    let neither = get("/inverse?n=1&p=0.9").await;
    assert_error(
        &neither,
        StatusCode::BAD_REQUEST,
        "invalid_query",
        Some("precession_deg"),
    );
    let both = get("/inverse?n=1&p=0.9&precession_deg=30&precession_rad=0.5").await;
    assert_error(
        &both,
        StatusCode::BAD_REQUEST,
        "invalid_query",
        Some("precession_rad"),
    );
}

/// `POST /trajectory` and `GET /trajectory` choose JSON or CSV by `Accept`
/// with its `q` values, as `/map` does; `format` overrides `Accept`.
#[tokio::test]
async fn trajectory_answers_by_accept_with_q_values() {
    let body =
        r#"{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 1, "samples": 3}"#;
    let uri = "/trajectory?n=1&j=0.3&h=0.05&periods=1&samples=3";
    for (accept, csv) in [
        ("text/csv;q=0.1, application/json", false),
        ("text/csv", true),
        ("application/json;q=0.5, text/csv", true),
        ("*/*", false),
    ] {
        let posted = send(
            Request::post("/trajectory")
                .header("content-type", "application/json")
                .header("accept", accept)
                .body(Body::from(body))
                .expect("request"),
        )
        .await;
        let got = send(
            Request::get(uri)
                .header("accept", accept)
                .body(Body::empty())
                .expect("request"),
        )
        .await;
        for (form, reply) in [("POST", &posted), ("GET", &got)] {
            assert_eq!(reply.status, StatusCode::OK, "{form} {accept}");
            assert_eq!(
                reply.content_type.starts_with("text/csv"),
                csv,
                "{form} {accept}: {}",
                reply.content_type
            );
            let vary = reply
                .headers
                .get("vary")
                .and_then(|v| v.to_str().ok())
                .unwrap_or("");
            assert!(vary.contains("accept"), "{form} {accept}: Vary {vary}");
        }
        assert_eq!(posted.text, got.text, "{accept}");
    }
    let refused = send(
        Request::get(uri)
            .header("accept", "text/html")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_error(&refused, StatusCode::NOT_ACCEPTABLE, "not_acceptable", None);
    let by_format = send(
        Request::get(format!("{uri}&format=json"))
            .header("accept", "text/csv")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert!(by_format.content_type.starts_with("application/json"));
}

/// The served document states the running sample limit.
#[tokio::test]
async fn the_served_document_states_the_running_limits() {
    let settings = Settings {
        max_samples: 5,
        ..Settings::default()
    };
    let served = send_with(
        settings,
        Request::get("/openapi.json")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_eq!(served.status, StatusCode::OK);
    let schemas = &served.json["components"]["schemas"];
    assert_eq!(
        schemas["TrajectoryUntilTime"]["properties"]["samples"]["maximum"],
        json!(5)
    );
    assert_eq!(
        schemas["TrajectoryAtTimes"]["properties"]["times"]["maxItems"],
        json!(5)
    );
    let default = get("/openapi.json").await;
    assert_eq!(
        default.json["components"]["schemas"]["TrajectoryUntilTime"]["properties"]["samples"]
            ["maximum"],
        json!(Settings::default().max_samples)
    );
}

const BOUNDS: [&str; 6] = [
    "minimum",
    "maximum",
    "exclusiveMinimum",
    "exclusiveMaximum",
    "minItems",
    "maxItems",
];

/// Every property schema named `name` in `schema` (through `$ref`s and
/// alternatives), with the path it was found at.
fn properties_named<'a>(
    document: &'a Value,
    schema: &'a Value,
    name: &str,
    path: String,
    depth: usize,
    found: &mut Vec<(String, &'a Value)>,
) {
    if depth > 12 {
        return;
    }
    if let Some(reference) = schema.get("$ref").and_then(Value::as_str) {
        let target = reference.trim_start_matches('#');
        if let Some(resolved) = document.pointer(target) {
            properties_named(document, resolved, name, path, depth + 1, found);
        }
        return;
    }
    if let Some(properties) = schema.get("properties").and_then(Value::as_object) {
        for (key, property) in properties {
            if key == name {
                found.push((format!("{path}.{key}"), property));
            }
            properties_named(
                document,
                property,
                name,
                format!("{path}.{key}"),
                depth + 1,
                found,
            );
        }
    }
    for alternatives in ["oneOf", "anyOf", "allOf"] {
        for alternative in schema
            .get(alternatives)
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            properties_named(document, alternative, name, path.clone(), depth + 1, found);
        }
    }
}

/// The bounds of a schema, through a nullable wrapper (`oneOf [X, null]`).
fn bounds_of(document: &Value, schema: &Value) -> Vec<(String, Value)> {
    let mut schema = schema;
    if let Some(reference) = schema.get("$ref").and_then(Value::as_str) {
        schema = document
            .pointer(reference.trim_start_matches('#'))
            .unwrap_or(schema);
    }
    let own: Vec<(String, Value)> = BOUNDS
        .iter()
        .filter_map(|k| schema.get(*k).map(|v| ((*k).to_owned(), v.clone())))
        .collect();
    if !own.is_empty() {
        return own;
    }
    for alternatives in ["oneOf", "anyOf"] {
        for alternative in schema
            .get(alternatives)
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let inner = bounds_of(document, alternative);
            if !inner.is_empty() {
                return inner;
            }
        }
    }
    Vec::new()
}

/// The GET and POST forms of one operation bound each input alike: every
/// query parameter's bounds are those of each same-named key of the POST
/// body's schema.
#[tokio::test]
async fn get_and_post_forms_have_the_same_bounds() {
    let document: Value =
        serde_json::from_str(&swinging_spring::http::openapi_json()).expect("document");
    let mut compared = 0;
    for path in ["/envelope", "/precession", "/inverse", "/trajectory"] {
        let get = &document["paths"][path]["get"];
        let body = &document["paths"][path]["post"]["requestBody"]["content"]["application/json"]
            ["schema"];
        assert!(body.is_object(), "{path}: no POST body schema");
        for parameter in get["parameters"].as_array().expect("parameters") {
            let name = parameter["name"].as_str().expect("name");
            let mut found = Vec::new();
            properties_named(&document, body, name, String::new(), 0, &mut found);
            let query = bounds_of(&document, &parameter["schema"]);
            for (at, property) in found {
                let posted = bounds_of(&document, property);
                assert_eq!(query, posted, "{path}: query `{name}` vs body `{at}`");
                compared += 1;
            }
        }
    }
    assert!(compared >= 40, "only {compared} pairs compared");
}

/// One bad input per field form — a key at the top of a body, a nested key,
/// a key in `state`, a query parameter of each GET — never names an empty
/// field.
#[tokio::test]
async fn no_error_names_an_empty_field() {
    let bodies = [
        ("/envelope", r#"{"invariants": {"n": 1, "j": 2, "h": 0}}"#),
        (
            "/envelope",
            r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}, "spring": {"g": -1, "length": 1}}"#,
        ),
        (
            "/envelope",
            r#"{"pendulum": {"g": 9.81, "length": 1, "x": 0, "y": 0, "z": 0, "vx": 0, "vy": 0, "vz": 0}}"#,
        ),
        (
            "/envelope",
            r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}, "alpha": 2}"#,
        ),
        (
            "/precession",
            r#"{"amplitudes": {"a": {"re": 0, "im": 0}, "b": {"re": 0, "im": 0}, "c": {"re": 0, "im": 0}}}"#,
        ),
        ("/inverse", r#"{"n": 1, "p": 2, "precession_deg": 30}"#),
        (
            "/inverse",
            r#"{"n": 1, "p": 0.9, "precession_deg": 30, "pendulum": {"g": 0, "length": 1}}"#,
        ),
        (
            "/trajectory",
            r#"{"state": {"invariants": {"n": 1, "j": 2, "h": 0}}, "t_end": 1, "samples": 2}"#,
        ),
        (
            "/trajectory",
            r#"{"state": {"pendulum": {"g": 9.81, "length": -1, "x": 0, "y": 0, "z": 0, "vx": 0, "vy": 0, "vz": 0}}, "t_end": 1, "samples": 2}"#,
        ),
        (
            "/trajectory",
            r#"{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "t_end": -1, "samples": 2}"#,
        ),
    ];
    let queries = [
        "/envelope?n=1&j=2&h=0",
        "/envelope?n=1&j=0.3&h=0.05&g=9.81&length=1&omega_z=7",
        "/envelope?g=9.81&length=1&x=0&y=0&z=0&vx=0&vy=0&vz=0",
        "/precession?n=1&j=0.3&h=0.05&alpha=2",
        "/inverse?n=1&p=2&precession_deg=30",
        "/trajectory?n=1&j=2&h=0&t_end=1&samples=2",
        "/trajectory?g=9.81&length=-1&x=0&y=0&z=0&vx=0&vy=0&vz=0&t_end=1&samples=2",
        "/map?nj=1",
        "/plot/map.svg?quantity=precession&nj=1",
        "/plot/bloom.svg?j=2&h=0",
    ];
    let mut replies = Vec::new();
    for (path, body) in bodies {
        replies.push((format!("POST {path} {body}"), post_json(path, body).await));
    }
    for uri in queries {
        replies.push((format!("GET {uri}"), get(uri).await));
    }
    for (what, reply) in replies {
        assert!(reply.status.is_client_error(), "{what}: {}", reply.status);
        let field = &reply.json["error"]["field"];
        assert!(
            field.is_null() || field.as_str().is_some_and(|f| !f.is_empty()),
            "{what}: field {field}"
        );
    }
}

/// `fields` in a query is an array of the enum the body's `fields` uses,
/// sent comma-separated (`style: form, explode: false`), on `/map` and
/// `POST /envelopes`.
#[tokio::test]
async fn query_fields_are_a_comma_separated_enum_list() {
    let document: Value =
        serde_json::from_str(&swinging_spring::http::openapi_json()).expect("document");
    for (path, method) in [("/map", "get"), ("/envelopes", "post")] {
        let fields = document["paths"][path][method]["parameters"]
            .as_array()
            .expect("parameters")
            .iter()
            .find(|p| p["name"] == "fields")
            .unwrap_or_else(|| panic!("{path}: no `fields`"));
        assert_eq!(fields["style"], "form", "{path}");
        assert_eq!(fields["explode"], false, "{path}");
        assert_eq!(fields["schema"]["type"], "array", "{path}");
        let items = &fields["schema"]["items"];
        let items = match items.get("$ref").and_then(Value::as_str) {
            Some(reference) => document
                .pointer(reference.trim_start_matches('#'))
                .expect("resolves"),
            None => items,
        };
        let names = items["enum"].as_array().expect("an enum");
        assert!(names.len() >= 3, "{path}: {names:?}");
    }
    // What the document says is what the service reads.
    let map = get("/map?n=1&nj=3&nh=3&fields=p,period").await;
    assert_eq!(map.status, StatusCode::OK, "{}", map.json);
}

/// Answers are open to new keys: no schema an answer uses says
/// `additionalProperties: false` (requests stay strict).
#[tokio::test]
async fn answer_schemas_are_open_to_new_keys() {
    let document: Value =
        serde_json::from_str(&swinging_spring::http::openapi_json()).expect("document");
    let mut names = Vec::new();
    fn refs(value: &Value, out: &mut Vec<String>) {
        match value {
            Value::Object(map) => {
                for (key, inner) in map {
                    match (key.as_str(), inner.as_str()) {
                        ("$ref", Some(r)) => out.push(r.rsplit('/').next().unwrap_or("").into()),
                        _ => refs(inner, out),
                    }
                }
            }
            Value::Array(items) => items.iter().for_each(|v| refs(v, out)),
            _ => {}
        }
    }
    for item in document["paths"].as_object().expect("paths").values() {
        for operation in item.as_object().expect("item").values() {
            refs(&operation["responses"], &mut names);
        }
    }
    let schemas = &document["components"]["schemas"];
    let mut seen = std::collections::BTreeSet::new();
    while let Some(name) = names.pop() {
        if !seen.insert(name.clone()) {
            continue;
        }
        let schema = &schemas[&name];
        assert_ne!(
            schema.get("additionalProperties"),
            Some(&Value::Bool(false)),
            "{name} is used by an answer and closed to new keys"
        );
        refs(schema, &mut names);
    }
    assert!(seen.len() >= 15, "only {} answer schemas", seen.len());
}
