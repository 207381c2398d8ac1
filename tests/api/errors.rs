//! Every error status, with the JSON error envelope naming the field.

use crate::helpers::{assert_error, get, post_json, send, send_with};
use axum::body::Body;
use axum::http::{Request, StatusCode};
use swinging_spring::http::Settings;

#[tokio::test]
async fn h_above_h_max_is_422_naming_the_field_and_bound() {
    let reply = post_json(
        "/envelope",
        r#"{"invariants": {"n": 1, "j": 0.5, "h": 0.2}}"#,
    )
    .await;
    assert_error(
        &reply,
        StatusCode::UNPROCESSABLE_ENTITY,
        "outside_accessible_domain",
        Some("invariants.h"),
    );
    let message = reply.json["error"]["message"].as_str().expect("message");
    assert!(
        message.contains("h = 0.2 exceeds h_max(n=1, j=0.5) = 0.0993"),
        "{message}"
    );
}

#[tokio::test]
async fn invalid_invariants_name_their_field() {
    for (body, code, field) in [
        (
            r#"{"invariants": {"n": 0, "j": 0, "h": 0}}"#,
            "out_of_range",
            "invariants.n",
        ),
        (
            r#"{"invariants": {"n": -1, "j": 0, "h": 0}}"#,
            "out_of_range",
            "invariants.n",
        ),
        (
            r#"{"invariants": {"n": 1e-320, "j": 0, "h": 0}}"#,
            "out_of_range",
            "invariants.n",
        ),
        (
            r#"{"invariants": {"n": 1, "j": 1.5, "h": 0}}"#,
            "out_of_range",
            "invariants.j",
        ),
        (
            r#"{"invariants": {"n": 1, "j": -1.0000001, "h": 0}}"#,
            "out_of_range",
            "invariants.j",
        ),
        (
            r#"{"invariants": {"n": 1, "j": 0.3, "h": -0.2}}"#,
            "outside_accessible_domain",
            "invariants.h",
        ),
        (
            r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}, "alpha": 2}"#,
            "out_of_range",
            "alpha",
        ),
    ] {
        let reply = post_json("/envelope", body).await;
        assert_error(&reply, StatusCode::UNPROCESSABLE_ENTITY, code, Some(field));
    }
}

#[tokio::test]
async fn zero_amplitudes_are_refused() {
    let reply = post_json(
        "/precession",
        r#"{"amplitudes": {"a": {"re": 0, "im": 0}, "b": {"re": 0, "im": 0}, "c": {"re": 0, "im": 0}}}"#,
    )
    .await;
    assert_error(
        &reply,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("amplitudes"),
    );
}

#[tokio::test]
async fn both_or_neither_state_form_is_422() {
    let both = post_json(
        "/envelope",
        r#"{"invariants": {"n": 1, "j": 0, "h": 0}, "amplitudes": {"a": {"re": 1, "im": 0}, "b": {"re": 0, "im": 0}, "c": {"re": 0, "im": 0}}}"#,
    )
    .await;
    assert_error(
        &both,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_state",
        None,
    );
    let neither = post_json("/envelope", "{}").await;
    assert_error(
        &neither,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_state",
        None,
    );
}

#[tokio::test]
async fn unknown_missing_and_mistyped_fields_are_rejected() {
    for (body, field) in [
        (
            r#"{"invariants": {"n": 1, "j": 0, "h": 0, "k": 1}}"#,
            "invariants.k",
        ),
        (r#"{"invariants": {"n": 1, "j": 0}}"#, "invariants.h"),
        (
            r#"{"invariants": {"n": 1, "j": 0, "h": "0"}}"#,
            "invariants.h",
        ),
        (r#"{"state": {}}"#, "."),
    ] {
        let reply = post_json("/envelope", body).await;
        assert_error(
            &reply,
            StatusCode::UNPROCESSABLE_ENTITY,
            "invalid_body",
            None,
        );
        if field != "." {
            assert_eq!(
                reply.json["error"]["field"], field,
                "{body}: {}",
                reply.json
            );
        }
    }
}

#[tokio::test]
async fn malformed_json_is_400() {
    for body in [
        r#"{"invariants": "#,
        "not json",
        r#"{"invariants": {"n": 1, "j": 0, "h": 0}} trailing"#,
    ] {
        let reply = post_json("/envelope", body).await;
        assert_error(&reply, StatusCode::BAD_REQUEST, "malformed_json", None);
    }
}

/// A JSON body is `application/json` or `application/*+json`; any other
/// type, however JSON-like its subtype or its top-level type, is a 415.
#[tokio::test]
async fn wrong_content_type_is_415() {
    let body = r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}}"#;
    let post = |content_type: &'static str| {
        send(
            Request::post("/envelope")
                .header("content-type", content_type)
                .body(Body::from(body))
                .expect("request"),
        )
    };
    for refused in ["text/plain", "text/json", "application/xml", "text/x+json"] {
        assert_error(
            &post(refused).await,
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported_media_type",
            None,
        );
    }
    for accepted in [
        "application/json",
        "application/json; charset=utf-8",
        "application/problem+json",
    ] {
        let reply = post(accepted).await;
        assert_eq!(reply.status, StatusCode::OK, "{accepted}: {}", reply.json);
    }
}

#[tokio::test]
async fn oversized_body_is_413() {
    let config = Settings {
        body_limit: 1024,
        ..Settings::default()
    };
    let padding = " ".repeat(4096);
    let reply = send_with(
        config,
        Request::post("/envelope")
            .header("content-type", "application/json")
            .body(Body::from(format!(
                r#"{{"invariants": {{"n": 1, "j": 0, "h": 0}}}}{padding}"#
            )))
            .expect("request"),
    )
    .await;
    assert_error(
        &reply,
        StatusCode::PAYLOAD_TOO_LARGE,
        "payload_too_large",
        None,
    );
}

#[tokio::test]
async fn wrong_method_is_405_with_allow() {
    let reply = send(
        Request::delete("/envelope")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_error(
        &reply,
        StatusCode::METHOD_NOT_ALLOWED,
        "method_not_allowed",
        None,
    );
    let allow = reply
        .headers
        .get("allow")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("");
    assert!(allow.contains("GET") && allow.contains("POST"), "{allow}");
}

#[tokio::test]
async fn unknown_path_is_404() {
    assert_error(
        &get("/nowhere").await,
        StatusCode::NOT_FOUND,
        "not_found",
        None,
    );
}

#[tokio::test]
async fn bad_queries_are_400_or_422() {
    assert_error(
        &get("/envelope?n=1&j=0").await,
        StatusCode::BAD_REQUEST,
        "invalid_query",
        None,
    );
    assert_error(
        &get("/envelope?n=1&j=0&h=x").await,
        StatusCode::BAD_REQUEST,
        "invalid_query",
        Some("h"),
    );
    assert_error(
        &get("/precession?n=1&j=0&h=0&zeta=1").await,
        StatusCode::BAD_REQUEST,
        "invalid_query",
        Some("zeta"),
    );
    assert_error(
        &get("/envelope?n=NaN&j=0&h=0").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "not_finite",
        Some("n"),
    );
    assert_error(
        &get("/envelope?n=1&j=inf&h=0").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "not_finite",
        Some("j"),
    );
    assert_error(
        &get("/precession?n=1&j=0.5&h=0.2").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "outside_accessible_domain",
        Some("h"),
    );
    assert_error(
        &get("/precession?n=1&j=0&h=0&alpha=-1").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("alpha"),
    );
}

/// Every query endpoint names the missing, malformed or unknown parameter in
/// `error.field` (a missing one used to give `field: null`).
#[tokio::test]
async fn every_query_endpoint_names_the_bad_parameter() {
    let cases = [
        ("/envelope?n=1&j=0.3", "h"),
        ("/envelope?j=0.3&h=0.05", "n"),
        ("/envelope?n=1&h=0.05", "j"),
        ("/envelope?n=1&j=0.3&h=x", "h"),
        ("/envelope?n=1&j=0.3&h=0.05&hh=1", "hh"),
        ("/precession?n=1&j=0.3", "h"),
        ("/precession?n=1&j=0.3&h=0.05&alpha=a", "alpha"),
        ("/map?nj=10", "nh"),
        ("/map?nh=10", "nj"),
        ("/map?nj=10&nh=ten", "nh"),
        ("/plot/bloom.svg?j=0.3&h=0.05&periods=many", "periods"),
        ("/plot/trajectory.svg?j=0.3&h=0.05&colour=red", "colour"),
        ("/plot/map.svg?nj=10", "quantity"),
        ("/plot/map.svg?quantity=nonsense", "quantity"),
    ];
    for (uri, field) in cases {
        let reply = get(uri).await;
        assert_error(
            &reply,
            StatusCode::BAD_REQUEST,
            "invalid_query",
            Some(field),
        );
    }
}

/// The key of a form in an "exactly one of" body may be left out but not
/// sent as `null`: the schema's alternatives have no `null` for it, so a
/// schema-valid client never sends one, and the service refuses it naming the
/// key (it used to read `null` as absent).
#[tokio::test]
async fn a_form_key_sent_as_null_is_refused_naming_it() {
    let inv = r#"{"n": 1.0, "j": 0.3, "h": 0.05}"#;
    let cases = [
        (
            "/envelope",
            format!(r#"{{"invariants": {inv}, "amplitudes": null}}"#),
            "amplitudes",
        ),
        (
            "/precession",
            r#"{"invariants": null, "amplitudes": null, "alpha": 0.5}"#.to_string(),
            "invariants",
        ),
        (
            "/trajectory",
            format!(
                r#"{{"state": {{"invariants": {inv}, "pendulum": null}}, "periods": 1, "samples": 2}}"#
            ),
            "state.pendulum",
        ),
        (
            "/trajectory",
            format!(
                r#"{{"state": {{"invariants": {inv}}}, "periods": 1, "samples": 2, "times": null}}"#
            ),
            "times",
        ),
        (
            "/trajectory",
            format!(
                r#"{{"state": {{"invariants": {inv}}}, "t_end": 1, "samples": 2, "t_start": null}}"#
            ),
            "t_start",
        ),
        (
            "/inverse",
            r#"{"n": 1.0, "p": 0.9, "precession_deg": 30.0, "precession_rad": null}"#.to_string(),
            "precession_rad",
        ),
    ];
    for (uri, body, field) in cases {
        assert_error(
            &post_json(uri, &body).await,
            StatusCode::UNPROCESSABLE_ENTITY,
            "invalid_body",
            Some(field),
        );
    }
    // Optional keys that are not forms keep reading `null` as "default".
    let reply = post_json(
        "/envelope",
        &format!(r#"{{"invariants": {inv}, "alpha": null}}"#),
    )
    .await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
}

/// A bob whose numbers give amplitudes out of range (`x = 1e200`: `n`
/// overflows; all zero: `n = 0`) has no single field to blame: the 422 has
/// `field: null` (it used to be `""`) and its message names the inputs. In a
/// body the bob's object is named where the schema has one (`pendulum` of
/// `POST /envelope`).
#[tokio::test]
async fn a_bob_out_of_range_names_no_field_and_its_message_names_the_inputs() {
    let far = "x=1e200&y=0&z=0&vx=0&vy=0&vz=0&g=9.81&length=1";
    let rest = "x=0&y=0&z=0&vx=0&vy=0&vz=0&g=9.81&length=1";
    let cases = [
        format!("/envelope?{far}"),
        format!("/envelope?{rest}"),
        format!("/precession?{far}"),
        format!("/trajectory?{far}&t_end=1&samples=10"),
        format!("/trajectory?{rest}&t_end=1&samples=10"),
    ];
    for uri in &cases {
        let reply = get(uri).await;
        assert_error(
            &reply,
            StatusCode::UNPROCESSABLE_ENTITY,
            "out_of_range",
            None,
        );
        assert!(
            reply.json["error"]["field"].is_null(),
            "{uri}: {}",
            reply.json
        );
        let message = reply.json["error"]["message"].as_str().unwrap_or("");
        assert!(
            message.contains("x, y, z, vx, vy, vz") && message.contains("g and length"),
            "{uri}: {message}"
        );
    }
    let bob = r#"{"g": 9.81, "length": 1, "x": 1e200, "y": 0, "z": 0, "vx": 0, "vy": 0, "vz": 0}"#;
    let reply = post_json(
        "/trajectory",
        &format!(r#"{{"state": {{"pendulum": {bob}}}, "t_end": 1, "samples": 10}}"#),
    )
    .await;
    assert_error(
        &reply,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        None,
    );
    assert!(reply.json["error"]["field"].is_null(), "{}", reply.json);
    let reply = post_json("/envelope", &format!(r#"{{"pendulum": {bob}}}"#)).await;
    assert_error(
        &reply,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("pendulum"),
    );
}

/// The field of an error is a name or nothing: an empty one becomes no
/// field, and a query form's parameter is the last part of the body's path.
#[test]
fn an_error_field_is_never_the_empty_name() {
    use swinging_spring::http::internals::{ApiError, Field};
    use swinging_spring::http::ErrorCode;
    assert_eq!(Field::new(""), None);
    assert_eq!(Field::new("h").as_deref(), Some("h"));
    let named = ApiError::new(ErrorCode::OutOfRange, "m")
        .with_field("state.invariants.n")
        .named_by_query_parameter();
    assert_eq!(named.field.as_deref(), Some("n"));
}
