//! A table of hostile inputs, one row each: every one is a 4xx with the JSON
//! error envelope, naming the field where one is to blame.

use crate::helpers::send;
use axum::body::Body;
use axum::http::{Request, StatusCode};

const TRAJ: &str = "/trajectory";
const ENV: &str = "/envelope";
const INV: &str = "/inverse";

fn state(body: &str) -> String {
    format!(r#"{{"state": {{"invariants": {{"n": 1, "j": 0.3, "h": 0.05}}}}, {body}}}"#)
}

fn nested(depth: usize) -> String {
    format!(
        r#"{{"invariants": {}1{}}}"#,
        "[".repeat(depth),
        "]".repeat(depth)
    )
}

/// `(what, method, uri, content type, body, status, field)`; a field of `""`
/// means none is checked.
fn rows() -> Vec<(
    &'static str,
    &'static str,
    String,
    &'static str,
    String,
    u16,
    &'static str,
)> {
    let json = "application/json";
    let p = |what, uri: &str, body: &str, status, field| {
        (
            what,
            "POST",
            uri.to_string(),
            json,
            body.to_string(),
            status,
            field,
        )
    };
    let g = |what, uri: &str, status, field| {
        (
            what,
            "GET",
            uri.to_string(),
            "",
            String::new(),
            status,
            field,
        )
    };
    vec![
        p("empty body", ENV, "", 400, ""),
        p("null", ENV, "null", 422, ""),
        p("array", ENV, "[1, 2]", 422, ""),
        p(
            "NaN literal",
            ENV,
            r#"{"invariants": {"n": NaN, "j": 0, "h": 0}}"#,
            400,
            "",
        ),
        p(
            "Infinity literal",
            ENV,
            r#"{"invariants": {"n": Infinity, "j": 0, "h": 0}}"#,
            400,
            "",
        ),
        p(
            "1e999",
            ENV,
            r#"{"invariants": {"n": 1e999, "j": 0, "h": 0}}"#,
            400, // out of the double range: refused by the JSON parser, with line and column
            "",
        ),
        p(
            "number as string",
            ENV,
            r#"{"invariants": {"n": "1", "j": 0, "h": 0}}"#,
            422,
            "invariants.n",
        ),
        p(
            "missing field",
            ENV,
            r#"{"invariants": {"n": 1, "j": 0}}"#,
            422,
            "invariants.h",
        ),
        p(
            "unknown field",
            ENV,
            r#"{"invariants": {"n": 1, "j": 0, "h": 0, "k": 1}}"#,
            422,
            "invariants.k",
        ),
        p(
            "both state forms",
            ENV,
            r#"{"invariants": {"n": 1, "j": 0, "h": 0}, "amplitudes": {"a": {"re": 1, "im": 0}, "b": {"re": 0, "im": 0}, "c": {"re": 0, "im": 0}}}"#,
            422,
            "",
        ),
        p(
            "zero amplitudes",
            ENV,
            r#"{"amplitudes": {"a": {"re": 0, "im": 0}, "b": {"re": 0, "im": 0}, "c": {"re": 0, "im": 0}}}"#,
            422,
            "amplitudes",
        ),
        p(
            "subnormal n",
            ENV,
            r#"{"invariants": {"n": 5e-324, "j": 0, "h": 0}}"#,
            422,
            "invariants.n",
        ),
        p(
            "h just above h_max",
            ENV,
            r#"{"invariants": {"n": 1, "j": 0.5, "h": 0.09932}}"#,
            422,
            "invariants.h",
        ),
        p(
            "|j| above n",
            ENV,
            r#"{"invariants": {"n": 1, "j": 1.0000001, "h": 0}}"#,
            422,
            "invariants.j",
        ),
        p(
            "|j|/n below 1e-300",
            ENV,
            r#"{"invariants": {"n": 1, "j": 1e-310, "h": 0}}"#,
            422,
            "invariants.j",
        ),
        p(
            "negative t_end",
            TRAJ,
            &state(r#""t_end": -1, "samples": 10"#),
            422,
            "t_end",
        ),
        p(
            "absurd t_end",
            TRAJ,
            &state(r#""t_end": 1e300, "samples": 10"#),
            422,
            "t_end",
        ),
        p(
            "samples 0",
            TRAJ,
            &state(r#""t_end": 1, "samples": 0"#),
            422,
            "samples",
        ),
        p(
            "samples 1e9",
            TRAJ,
            &state(r#""t_end": 1, "samples": 1000000000"#),
            422,
            "samples",
        ),
        p(
            "non-monotone times",
            TRAJ,
            &state(r#""times": [0, 2, 1]"#),
            422,
            "times",
        ),
        p(
            "non-finite times",
            TRAJ,
            &state(r#""times": [0, 1e999]"#),
            400,
            "",
        ),
        p(
            "negative times",
            TRAJ,
            &state(r#""times": [-1, 0]"#),
            422,
            "times",
        ),
        p(
            "unknown model",
            TRAJ,
            &state(r#""model": "quantum", "t_end": 1, "samples": 2"#),
            422,
            "model",
        ),
        p(
            "negative g",
            TRAJ,
            r#"{"state": {"pendulum": {"g": -9.81, "length": 1, "x": 0.1, "y": 0, "z": 0, "vx": 0, "vy": 0, "vz": 0}}, "model": "full", "t_end": 1, "samples": 2}"#,
            422,
            "state.pendulum.g",
        ),
        p(
            "5000-deep nested arrays in a field",
            ENV,
            &nested(5000),
            422,
            "invariants[0]",
        ),
        p(
            "5000-deep nested arrays as the body",
            ENV,
            &format!("{}{}", "[".repeat(5000), "]".repeat(5000)),
            422,
            "[0][0]",
        ),
        p(
            "P above 1",
            INV,
            r#"{"n": 1, "p": 1.5, "precession_deg": 30}"#,
            422,
            "p",
        ),
        p(
            "Δφ above 90°",
            INV,
            r#"{"n": 1, "p": 0.5, "precession_deg": 91}"#,
            422,
            "precession_deg",
        ),
        (
            "wrong content type",
            "POST",
            ENV.to_string(),
            "text/plain",
            r#"{"invariants": {"n": 1, "j": 0, "h": 0}}"#.to_string(),
            415,
            "",
        ),
        p(
            "j underflows to 0",
            ENV,
            r#"{"invariants": {"n": 1, "j": 1e-400, "h": 0}}"#,
            422,
            "invariants.j",
        ),
        p(
            "h reads as a subnormal",
            ENV,
            r#"{"invariants": {"n": 1, "j": 0.5, "h": -1e-310}}"#,
            422,
            "invariants.h",
        ),
        p(
            "p underflows to 0",
            INV,
            r#"{"n": 1, "p": 1e-400, "precession_deg": 10}"#,
            422,
            "p",
        ),
        p(
            "a batch's last row underflows",
            "/envelopes",
            r#"{"n": [1, 1, 1], "j": [0, 0.5, 2E-999], "h": [0, 0, 0]}"#,
            422,
            "j",
        ),
        p(
            "n of 301 digits",
            ENV,
            r#"{"invariants": {"n": 1e300, "j": 0, "h": 0}}"#,
            422,
            "invariants.n",
        ),
        g(
            "underflow in a query",
            "/envelope?n=1&j=1e-400&h=0",
            422,
            "j",
        ),
        g(
            "a plain literal of 402 characters that underflows",
            &format!("/precession?n=1&j=0.{}1&h=0", "0".repeat(400)),
            422,
            "j",
        ),
        g("GET /trajectory without a state", TRAJ, 400, "n"),
        g("wrong method", "/trajectory.csv", 405, ""),
        g("grid past the limit", "/map?nj=1000&nh=1000", 422, "nj"),
        g("grid of one point", "/map?nj=1&nh=10", 422, "nj"),
        g("negative grid size", "/map?nj=-5&nh=10", 400, "nj"),
        g(
            "out-of-range alpha",
            "/map?nj=10&nh=10&alpha=2",
            422,
            "alpha",
        ),
        g("out-of-range query n", "/envelope?n=0&j=0&h=0", 422, "n"),
        g("non-numeric query", "/envelope?n=one&j=0&h=0", 400, "n"),
        g(
            "unknown query parameter",
            "/envelope?n=1&j=0&h=0&xi=1",
            400,
            "xi",
        ),
        g("missing query parameter", "/envelope?n=1&j=0.3", 400, "h"),
        g(
            "missing precession query parameter",
            "/precession?j=0.3&h=0.05",
            400,
            "n",
        ),
        g(
            "plot periods out of range",
            "/plot/bloom.svg?j=0.3&h=0.05&periods=1e9",
            422,
            "periods",
        ),
    ]
}

/// Whether every number in `message` has at most 17 significant digits and
/// at most 22 characters before its exponent (`n = 5e-324`, not a decimal of
/// 324 places).
fn numbers_are_short(message: &str) -> bool {
    message
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .map(|run| run.trim_matches('.'))
        .filter(|run| !run.is_empty())
        .all(|mantissa| {
            let significant = mantissa
                .trim_start_matches(['0', '.'])
                .chars()
                .filter(char::is_ascii_digit)
                .count();
            significant <= 17 && mantissa.len() <= 22
        })
}

#[tokio::test]
async fn every_hostile_input_is_a_4xx_with_the_json_envelope() {
    let mut failures = Vec::new();
    for (what, method, uri, content_type, body, status, field) in rows() {
        let mut request = Request::builder().method(method).uri(&uri);
        if !content_type.is_empty() {
            request = request.header("content-type", content_type);
        }
        let reply = send(request.body(Body::from(body)).expect("request")).await;
        let error = &reply.json["error"];
        let ok = reply.status == StatusCode::from_u16(status).expect("status")
            && reply.content_type.starts_with("application/json")
            && error["code"].as_str().is_some_and(|c| !c.is_empty())
            && error["message"]
                .as_str()
                .is_some_and(|m| !m.is_empty() && numbers_are_short(m))
            && (field.is_empty() || error["field"] == field);
        if !ok {
            failures.push(format!("{what}: {} {}", reply.status, reply.json));
        }
    }
    assert!(
        failures.is_empty(),
        "{} rows failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[tokio::test]
async fn a_4_mib_body_is_413() {
    let body = format!(
        r#"{{"invariants": {{"n": 1, "j": 0, "h": 0, "pad": "{}"}}}}"#,
        "x".repeat(4 << 20)
    );
    let reply = send(
        Request::post(ENV)
            .header("content-type", "application/json")
            .body(Body::from(body))
            .expect("request"),
    )
    .await;
    assert_eq!(reply.status, StatusCode::PAYLOAD_TOO_LARGE);
    assert_eq!(
        reply.json["error"]["code"], "payload_too_large",
        "{}",
        reply.json
    );
}

/// A number too small to read is refused with its literal, its field and the
/// smallest magnitude read; one too long to quote is described by its length.
#[tokio::test]
async fn an_underflowing_literal_is_quoted_in_its_refusal() {
    use crate::helpers::{assert_error, get};
    let reply = get("/envelope?n=1&j=1e-400&h=0").await;
    assert_error(
        &reply,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("j"),
    );
    let message = reply.json["error"]["message"].as_str().unwrap_or("");
    assert!(message.starts_with("j = 1e-400 is nonzero"), "{message}");
    assert!(message.contains("2.2250738585072014e-308"), "{message}");
    assert_eq!(
        reply.json["error"]["details"]["smallest_magnitude"],
        f64::MIN_POSITIVE
    );
    let long = format!("/envelope?n=1&j=0.{}1&h=0", "0".repeat(400));
    let reply = get(&long).await;
    let message = reply.json["error"]["message"].as_str().unwrap_or("");
    assert!(
        message.starts_with("j, a literal of 403 characters, is nonzero"),
        "{message}"
    );
}
