//! `/trajectory`: forms of input, models, CSV, limits and errors.

use crate::helpers::{assert_error, post_json, send};
use axum::body::Body;
use axum::http::{Request, StatusCode};
use serde_json::Value;

const AMPLITUDES: &str = r#"{"amplitudes": {"a": {"re": 0.6, "im": 0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}}"#;
const PENDULUM: &str = r#"{"pendulum": {"g": 9.81, "length": 1, "x": 0.02, "y": 0, "z": 0.03, "vx": 0, "vy": 0.01, "vz": 0}}"#;

fn column<'a>(body: &'a Value, name: &str) -> &'a Vec<Value> {
    body["series"][name]
        .as_array()
        .unwrap_or_else(|| panic!("no column {name} in {body}"))
}

#[tokio::test]
async fn analytic_three_wave_is_columnar_and_consistent() {
    let reply = post_json(
        "/trajectory",
        &format!(r#"{{"state": {AMPLITUDES}, "t_end": 20, "samples": 41}}"#),
    )
    .await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    let body = &reply.json;
    assert_eq!(body["model"], "three_wave");
    assert_eq!(body["method"], "analytic");
    assert_eq!(body["samples"], 41);
    for name in [
        "t", "a_re", "a_im", "b_re", "b_im", "c_re", "c_im", "abs_a", "abs_b", "abs_c", "phi",
        "a_major", "a_minor",
    ] {
        assert_eq!(column(body, name).len(), 41, "{name}");
    }
    assert!(body["series"].get("x").is_none());
    // Column identities and the invariants along the series.
    let n = body["invariants"]["n"].as_f64().expect("n");
    for i in 0..41 {
        let get = |c: &str| column(body, c)[i].as_f64().expect("number");
        let (aa, bb, cc) = (get("abs_a"), get("abs_b"), get("abs_c"));
        assert!((get("a_major") - (aa + bb)).abs() < 1e-15);
        assert!((aa * aa + bb * bb + 2.0 * cc * cc - n).abs() < 1e-12);
    }
    assert_eq!(column(body, "t")[40], 20.0);
}

#[tokio::test]
async fn numerical_and_analytic_agree_through_the_api() {
    let body = |method: &str| {
        format!(r#"{{"state": {AMPLITUDES}, "method": "{method}", "periods": 2, "samples": 9}}"#)
    };
    let analytic = post_json("/trajectory", &body("analytic")).await;
    let numerical = post_json("/trajectory", &body("numerical")).await;
    assert_eq!(numerical.status, StatusCode::OK, "{}", numerical.json);
    for name in ["a_re", "b_im", "c_re", "phi"] {
        for (x, y) in column(&analytic.json, name)
            .iter()
            .zip(column(&numerical.json, name))
        {
            assert!(
                (x.as_f64().expect("x") - y.as_f64().expect("y")).abs() < 1e-8,
                "{name}"
            );
        }
    }
}

#[tokio::test]
async fn pendulum_models_add_the_bob() {
    for model in ["three_wave", "cubic", "full"] {
        let reply = post_json(
            "/trajectory",
            &format!(r#"{{"state": {PENDULUM}, "model": "{model}", "periods": 1, "samples": 50}}"#),
        )
        .await;
        assert_eq!(reply.status, StatusCode::OK, "{model}: {}", reply.json);
        for name in ["x", "y", "z", "vx", "vy", "vz", "energy", "lz"] {
            assert_eq!(column(&reply.json, name).len(), 50, "{model} {name}");
        }
        let x0 = column(&reply.json, "x")[0].as_f64().expect("x");
        assert!((x0 - 0.02).abs() < 1e-12, "{model}: x(0) = {x0}");
    }
}

/// Invariants or amplitudes with a `spring` become that spring's bob: every
/// model runs, the invariants are those given, and the three-wave series of the
/// state with and without the spring agree.
#[tokio::test]
async fn a_spring_turns_invariants_into_a_bob() {
    let spring = r#""spring": {"g": 9.81, "length": 1.0}"#;
    let plain = post_json(
        "/trajectory",
        r#"{"state": {"invariants": {"n": 0.01, "j": 0.003, "h": 0.00005}}, "periods": 1, "samples": 40}"#,
    )
    .await;
    assert_eq!(plain.status, StatusCode::OK, "{}", plain.json);
    for model in ["three_wave", "cubic", "full"] {
        let reply = post_json(
            "/trajectory",
            &format!(
                r#"{{"state": {{"invariants": {{"n": 0.01, "j": 0.003, "h": 0.00005}}}}, {spring}, "model": "{model}", "periods": 1, "samples": 40}}"#
            ),
        )
        .await;
        assert_eq!(reply.status, StatusCode::OK, "{model}: {}", reply.json);
        for (name, given) in [("n", 0.01), ("j", 0.003), ("h", 0.00005)] {
            let got = reply.json["invariants"][name].as_f64().expect(name);
            assert!(
                (got - given).abs() <= 1e-13 * given,
                "{model} {name}: {got}"
            );
        }
        for name in ["x", "y", "z", "vx", "vy", "vz", "energy", "lz"] {
            assert_eq!(column(&reply.json, name).len(), 40, "{model} {name}");
        }
        if model == "three_wave" {
            for name in ["abs_a", "abs_b", "abs_c", "phi"] {
                for (x, y) in column(&reply.json, name)
                    .iter()
                    .zip(column(&plain.json, name))
                {
                    let (x, y) = (x.as_f64().expect("x"), y.as_f64().expect("y"));
                    assert!((x - y).abs() < 1e-12, "{name}: {x} vs {y}");
                }
            }
        }
    }
    let both = post_json(
        "/trajectory",
        &format!(r#"{{"state": {PENDULUM}, {spring}, "periods": 1, "samples": 4}}"#),
    )
    .await;
    assert_error(
        &both,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_state",
        Some("spring"),
    );
    let bad = post_json(
        "/trajectory",
        r#"{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "spring": {"g": -1, "length": 1}, "periods": 1, "samples": 4}"#,
    )
    .await;
    assert_eq!(bad.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", bad.json);
    assert!(
        bad.json["error"]["field"]
            .as_str()
            .unwrap_or("")
            .starts_with("spring"),
        "{}",
        bad.json
    );
}

#[tokio::test]
async fn csv_by_accept_header_or_query() {
    let body = format!(r#"{{"state": {AMPLITUDES}, "times": [0, 1, 2.5]}}"#);
    for (uri, accept) in [
        ("/trajectory?format=csv", "application/json"),
        ("/trajectory", "text/csv"),
    ] {
        let request = Request::post(uri)
            .header("content-type", "application/json")
            .header("accept", accept)
            .body(Body::from(body.clone()))
            .expect("request");
        let response = tower::ServiceExt::oneshot(
            swinging_spring::http::app(swinging_spring::http::AppState::new(&Default::default())),
            request,
        )
        .await
        .expect("response");
        assert_eq!(response.status(), StatusCode::OK);
        assert!(response.headers()["content-type"]
            .to_str()
            .expect("ct")
            .starts_with("text/csv"));
        let bytes = http_body_util::BodyExt::collect(response.into_body())
            .await
            .expect("body")
            .to_bytes();
        let text = String::from_utf8(bytes.to_vec()).expect("utf-8");
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("t,a_re,a_im,b_re,b_im,c_re,c_im,abs_a,abs_b,abs_c,phi,a_major,a_minor")
        );
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), 3);
        assert!(rows[2].starts_with("2.5,"));
    }
}

#[tokio::test]
async fn invalid_requests_are_422_naming_the_field() {
    for (body, code, field) in [
        (format!(r#"{{"state": {AMPLITUDES}, "t_end": 10, "samples": 0}}"#), "out_of_range", Some("samples")),
        (format!(r#"{{"state": {AMPLITUDES}, "t_end": 10, "samples": 1000000000}}"#), "out_of_range", Some("samples")),
        (format!(r#"{{"state": {AMPLITUDES}, "t_end": -1, "samples": 10}}"#), "out_of_range", Some("t_end")),
        (format!(r#"{{"state": {AMPLITUDES}, "t_end": 1e12, "samples": 10}}"#), "out_of_range", Some("t_end")),
        (format!(r#"{{"state": {AMPLITUDES}, "times": [0, 2, 1]}}"#), "out_of_range", Some("times")),
        (format!(r#"{{"state": {AMPLITUDES}, "times": [-1, 2]}}"#), "out_of_range", Some("times")),
        // A span or a count set by explicit times names `times` (they used to
        // name `t_end` and `samples`, keys the request did not have).
        (format!(r#"{{"state": {AMPLITUDES}, "times": [0, 1e12]}}"#), "out_of_range", Some("times")),
        (format!(r#"{{"state": {AMPLITUDES}, "times": []}}"#), "out_of_range", Some("times")),
        (r#"{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 1e12, "samples": 4}"#.to_string(), "out_of_range", Some("periods")),
        (r#"{"state": {"pendulum": {"g": 9.81, "length": 1, "x": 0.02, "y": 0, "z": 0.03, "vx": 0, "vy": 0.01, "vz": 0, "omega_z": 7}}, "t_end": 1, "samples": 4}"#.to_string(), "out_of_range", Some("state.pendulum.omega_z")),
        (format!(r#"{{"state": {AMPLITUDES}, "times": [0, 1], "t_end": 3, "samples": 4}}"#), "invalid_times", None),
        (format!(r#"{{"state": {AMPLITUDES}, "model": "cubic", "t_end": 1, "samples": 4}}"#), "out_of_range", Some("model")),
        (format!(r#"{{"state": {PENDULUM}, "model": "full", "method": "analytic", "t_end": 1, "samples": 4}}"#), "out_of_range", Some("method")),
        (r#"{"state": {"invariants": {"n": 1, "j": 0, "h": 0}}, "periods": 2, "samples": 4}"#.to_string(), "out_of_range", Some("periods")),
        (r#"{"state": {"pendulum": {"g": -9.81, "length": 1, "x": 0.02, "y": 0, "z": 0, "vx": 0, "vy": 0, "vz": 0}}, "model": "full", "t_end": 1, "samples": 4}"#.to_string(), "out_of_range", Some("state.pendulum.g")),
        (r#"{"state": {}, "t_end": 1, "samples": 4}"#.to_string(), "invalid_state", Some("state")),
    ] {
        let reply = post_json("/trajectory", &body).await;
        assert_error(&reply, StatusCode::UNPROCESSABLE_ENTITY, code, field);
    }
    let unknown_model = post_json(
        "/trajectory",
        &format!(r#"{{"state": {AMPLITUDES}, "model": "quantum", "t_end": 1, "samples": 4}}"#),
    )
    .await;
    assert_error(
        &unknown_model,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_body",
        Some("model"),
    );
}

#[tokio::test]
async fn wrong_method_on_trajectory_is_405() {
    let reply = send(
        Request::delete("/trajectory")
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
}

#[tokio::test]
async fn work_predicted_past_the_time_limit_is_refused_up_front() {
    let config = swinging_spring::http::Settings {
        request_timeout: std::time::Duration::from_millis(200),
        ..Default::default()
    };
    // 50 000 pendular periods (2π/ω_R ≈ 2 s) of the full model: seconds of work.
    let body =
        format!(r#"{{"state": {PENDULUM}, "model": "full", "t_end": 100000, "samples": 1000}}"#);
    let reply = crate::helpers::send_with(
        config,
        Request::post("/trajectory")
            .header("content-type", "application/json")
            .body(Body::from(body))
            .expect("request"),
    )
    .await;
    assert_error(
        &reply,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("t_end"),
    );
    let message = reply.json["error"]["message"].as_str().expect("message");
    assert!(message.contains("predicted"), "{message}");
}

/// Sample grids whose segments end an ulp away from the sample time (most
/// grids of this full-model request did) are served, not refused.
#[tokio::test]
async fn full_model_grids_of_any_length_are_served() {
    for samples in [821, 826, 838, 852] {
        let reply = post_json(
            "/trajectory",
            &format!(
                r#"{{"state": {{"pendulum": {{"g": 9.81, "length": 1, "x": 0.0903807, "y": 0, "z": 0.0757306, "vx": 0, "vy": 0.224444, "vz": 0}}}}, "model": "full", "periods": 3, "samples": {samples}}}"#
            ),
        )
        .await;
        assert_eq!(reply.status, StatusCode::OK, "{samples}: {}", reply.json);
    }
}

/// The issue's reproduction: the full model from a bob, sampled at
/// `[0.5, 1.0]`, gives the samples of `[0, 0.5, 1.0]` at those times (it used
/// to report the initial state as the state at 0.5); `t_start` windows too.
#[tokio::test]
async fn windows_that_start_after_zero_continue_the_motion_from_zero() {
    let full = |times: &str| format!(r#"{{"state": {PENDULUM}, "model": "full", {times}}}"#);
    let whole = post_json("/trajectory", &full(r#""times": [0, 0.5, 1.0]"#)).await;
    let window = post_json("/trajectory", &full(r#""times": [0.5, 1.0]"#)).await;
    let uniform = post_json(
        "/trajectory",
        &full(r#""t_start": 0.5, "t_end": 1.0, "samples": 2"#),
    )
    .await;
    for reply in [&whole, &window, &uniform] {
        assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    }
    for name in [
        "t", "x", "y", "z", "vx", "vy", "vz", "a_re", "c_im", "phi", "energy",
    ] {
        let all = column(&whole.json, name);
        for part in [&window.json, &uniform.json] {
            let part = column(part, name);
            assert_eq!(part.len(), 2);
            for (i, v) in part.iter().enumerate() {
                let (v, w) = (
                    v.as_f64().expect("number"),
                    all[i + 1].as_f64().expect("number"),
                );
                assert!((v - w).abs() <= 1e-12, "{name}[{i}]: {v} vs {w}");
            }
        }
    }
    assert_ne!(
        column(&window.json, "x")[0],
        column(&whole.json, "x")[0],
        "x(0.5) reported as x(0)"
    );
}

#[tokio::test]
async fn t_start_is_checked() {
    let cases = [
        (r#""t_start": 2, "t_end": 2, "samples": 3"#, "t_end"),
        (r#""t_start": 3, "t_end": 2, "samples": 3"#, "t_end"),
        (r#""t_start": -1, "t_end": 2, "samples": 3"#, "t_start"),
    ];
    for (times, field) in cases {
        let reply = post_json(
            "/trajectory",
            &format!(r#"{{"state": {AMPLITUDES}, {times}}}"#),
        )
        .await;
        assert_error(
            &reply,
            StatusCode::UNPROCESSABLE_ENTITY,
            "out_of_range",
            Some(field),
        );
    }
    let reply = post_json(
        "/trajectory",
        &format!(r#"{{"state": {AMPLITUDES}, "t_start": 1, "times": [1, 2]}}"#),
    )
    .await;
    assert_error(
        &reply,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_times",
        None,
    );
    let reply = post_json(
        "/trajectory",
        &format!(r#"{{"state": {AMPLITUDES}, "t_start": 5, "t_end": 7, "samples": 1}}"#),
    )
    .await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    assert_eq!(column(&reply.json, "t")[0], 5.0);
}

/// `POST /trajectory.csv` answers the CSV of `POST /trajectory?format=csv`,
/// as its only media type (one per operation, for generated clients).
#[tokio::test]
async fn the_csv_route_answers_the_csv_of_the_format_query() {
    let body = format!(r#"{{"state": {AMPLITUDES}, "t_start": 2.5, "t_end": 4, "samples": 4}}"#);
    let by_query = send(
        Request::post("/trajectory?format=csv")
            .header("content-type", "application/json")
            .body(Body::from(body.clone()))
            .expect("request"),
    )
    .await;
    let by_route = send(
        Request::post("/trajectory.csv")
            .header("content-type", "application/json")
            .body(Body::from(body))
            .expect("request"),
    )
    .await;
    assert_eq!(by_route.status, StatusCode::OK);
    assert!(
        by_route.content_type.starts_with("text/csv"),
        "{}",
        by_route.content_type
    );
    assert_eq!(by_route.text, by_query.text);
    assert_eq!(by_route.text.lines().count(), 5);
    assert!(by_route
        .text
        .lines()
        .nth(1)
        .is_some_and(|row| row.starts_with("2.5,")));
}
