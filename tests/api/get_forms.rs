//! The GET forms of `/trajectory` and `/inverse` answer exactly what their
//! POST bodies do (byte for byte), name their parameters in errors, and
//! take a window that does not start at 0.

use crate::helpers::{assert_error, get, post_json};
use axum::http::StatusCode;
use serde_json::json;

#[tokio::test]
async fn get_trajectory_is_the_post_of_the_body_it_stands_for() {
    let cases = [
        (
            "/trajectory?n=1&j=0.3&h=0.05&periods=1&samples=5",
            json!({"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 1, "samples": 5}),
        ),
        // A window after 0, with the spring placing the bob.
        (
            "/trajectory?n=0.01&j=0.003&h=0&g=9.81&length=1&t_start=7.5&t_end=9&samples=7",
            json!({"state": {"invariants": {"n": 0.01, "j": 0.003, "h": 0}}, "spring": {"g": 9.81, "length": 1}, "t_start": 7.5, "t_end": 9, "samples": 7}),
        ),
        // The bob, the full model, numerical.
        (
            "/trajectory?g=9.81&length=1&x=0.02&y=0&z=0.03&vx=0&vy=0.01&vz=0&model=full&t_start=1&t_end=2&samples=3",
            json!({"state": {"pendulum": {"g": 9.81, "length": 1, "x": 0.02, "y": 0, "z": 0.03, "vx": 0, "vy": 0.01, "vz": 0}}, "model": "full", "t_start": 1, "t_end": 2, "samples": 3}),
        ),
        // One sample, at the bound.
        (
            "/trajectory?n=1&j=-0.3&h=-0.05&method=numerical&t_end=0&samples=1",
            json!({"state": {"invariants": {"n": 1, "j": -0.3, "h": -0.05}}, "method": "numerical", "t_end": 0, "samples": 1}),
        ),
    ];
    for (uri, body) in cases {
        let got = get(uri).await;
        let posted = post_json("/trajectory", &body.to_string()).await;
        assert_eq!(got.status, StatusCode::OK, "{uri}: {}", got.json);
        assert_eq!(posted.status, StatusCode::OK, "{body}: {}", posted.json);
        assert_eq!(got.text, posted.text, "{uri}");
    }
    let csv = get("/trajectory?n=1&j=0.3&h=0.05&periods=1&samples=5&format=csv").await;
    let posted = post_json(
        "/trajectory.csv",
        &json!({"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 1, "samples": 5}).to_string(),
    )
    .await;
    assert_eq!(csv.status, StatusCode::OK);
    assert!(
        csv.content_type.starts_with("text/csv"),
        "{}",
        csv.content_type
    );
    assert_eq!(csv.text, posted.text);
}

#[tokio::test]
async fn get_trajectory_errors_name_the_parameters() {
    let cases = [
        (
            "/trajectory?n=1&j=0.3&periods=1&samples=5",
            400,
            "invalid_query",
            Some("h"),
        ),
        (
            "/trajectory?n=1&j=2&h=0&periods=1&samples=5",
            422,
            "out_of_range",
            Some("j"),
        ),
        (
            "/trajectory?n=1&j=0.3&h=0.05&periods=1",
            400,
            "invalid_query",
            Some("samples"),
        ),
        (
            "/trajectory?n=1&j=0.3&h=0.05&samples=3",
            400,
            "invalid_query",
            Some("t_end"),
        ),
        (
            "/trajectory?n=1&j=0.3&h=0.05&t_end=1&periods=1&samples=3",
            422,
            "invalid_times",
            None,
        ),
        (
            "/trajectory?n=1&j=0.3&h=0.05&t_start=2&t_end=1&samples=3",
            422,
            "out_of_range",
            Some("t_end"),
        ),
        (
            "/trajectory?n=1&j=0.3&h=0.05&g=-1&length=1&periods=1&samples=3",
            422,
            "out_of_range",
            Some("g"),
        ),
        (
            "/trajectory?n=1&j=0.3&h=0.05&x=1&periods=1&samples=3",
            422,
            "invalid_state",
            None,
        ),
        (
            "/trajectory?x=0&y=0&z=0.03&vx=0&vy=0&vz=0&g=9.81&periods=1&samples=3",
            400,
            "invalid_query",
            Some("length"),
        ),
        (
            "/trajectory?n=1&j=0.3&h=0.05&model=quartic&periods=1&samples=3",
            400,
            "invalid_query",
            Some("model"),
        ),
        (
            "/trajectory?n=1&j=0.3&h=0.05&periods=1&samples=3&times=0",
            400,
            "invalid_query",
            Some("times"),
        ),
    ];
    for (uri, status, code, field) in cases {
        let reply = get(uri).await;
        assert_error(
            &reply,
            StatusCode::from_u16(status).expect("status"),
            code,
            field,
        );
        assert!(
            reply.headers.get("etag").is_none(),
            "{uri}: an error has no ETag"
        );
    }
}

#[tokio::test]
async fn get_inverse_is_the_post_of_the_body_it_stands_for() {
    let cases = [
        (
            "/inverse?n=1&p=0.9&precession_deg=30",
            json!({"n": 1, "p": 0.9, "precession_deg": 30}),
        ),
        (
            "/inverse?n=0.001&p=0.8&precession_rad=-0.4&method=approximate&alpha=0.3&g=9.81&length=2",
            json!({"n": 0.001, "p": 0.8, "precession_rad": -0.4, "method": "approximate", "alpha": 0.3, "pendulum": {"g": 9.81, "length": 2}}),
        ),
    ];
    for (uri, body) in cases {
        let got = get(uri).await;
        let posted = post_json("/inverse", &body.to_string()).await;
        assert_eq!(got.status, StatusCode::OK, "{uri}: {}", got.json);
        assert_eq!(got.text, posted.text, "{uri}");
    }
    let errors = [
        (
            "/inverse?n=1&p=0.9",
            400,
            "invalid_query",
            Some("precession_deg"),
        ),
        (
            "/inverse?n=1&p=1.5&precession_deg=10",
            422,
            "out_of_range",
            Some("p"),
        ),
        (
            "/inverse?n=1&p=0.9&precession_deg=30&g=9.81",
            400,
            "invalid_query",
            Some("length"),
        ),
        (
            "/inverse?n=1&p=0.9&precession_deg=30&g=0&length=1",
            422,
            "out_of_range",
            Some("g"),
        ),
        (
            "/inverse?p=0.9&precession_deg=30",
            400,
            "invalid_query",
            Some("n"),
        ),
    ];
    for (uri, status, code, field) in errors {
        assert_error(
            &get(uri).await,
            StatusCode::from_u16(status).expect("status"),
            code,
            field,
        );
    }
}
