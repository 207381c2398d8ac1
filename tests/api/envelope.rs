//! `/envelope`: both input forms, both methods, against the reference table.

use crate::helpers::{get, num, post_json};
use crate::table;
use axum::http::StatusCode;

/// A row of the 120-digit reference table (tests/data/envelope_reference.csv).
fn reference_row(label: &str) -> table::Row {
    table::parse(include_str!("../data/envelope_reference.csv"))
        .into_iter()
        .find(|row| row.label == label)
        .unwrap_or_else(|| panic!("no row {label}"))
}

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-14 * want.abs().max(1e-300)
}

#[tokio::test]
async fn get_envelope_matches_reference_table() {
    let row = reference_row("grid_j0.5_h0.3");
    let uri = format!(
        "/envelope?n={}&j={}&h={}",
        row.num("n"),
        row.num("j"),
        row.num("h")
    );
    let reply = get(&uri).await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    let body = &reply.json;
    for (pointer, column) in [
        ("/invariants/h_max", "h_max"),
        ("/roots/c1_sq", "c1_sq"),
        ("/roots/c2_sq", "c2_sq"),
        ("/roots/c3_sq", "c3_sq"),
        ("/pulsation/p", "p"),
        ("/pulsation/p_approx", "p_approx"),
        ("/pulsation/period", "period"),
        ("/precession/rad", "precession_rad"),
        ("/elliptic/m", "m"),
        ("/elliptic/k_complete", "k_complete"),
    ] {
        assert!(
            close(num(body, pointer), row.num(column)),
            "{pointer}: {} vs {}",
            body,
            row.num(column)
        );
    }
    assert_eq!(body["regime"], "pulsating");
    let rad = num(body, "/precession/rad");
    assert!((num(body, "/precession/deg") - rad.to_degrees()).abs() < 1e-12);
    let rate = num(body, "/precession/rate") * num(body, "/pulsation/period");
    assert!((rate - rad).abs() < 1e-14);
}

#[tokio::test]
async fn post_invariants_equals_get() {
    let posted = post_json(
        "/envelope",
        r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}}"#,
    )
    .await;
    let got = get("/envelope?n=1&j=0.3&h=0.05").await;
    assert_eq!(posted.status, StatusCode::OK);
    assert_eq!(posted.json, got.json);
}

#[tokio::test]
async fn amplitudes_give_their_invariants() {
    // A = 0.6, B = 0.3 + 0.1i, C = 0.2 − 0.1i:
    // N = 0.36 + 0.10 + 2·0.05 = 0.56, J = 0.36 − 0.10 = 0.26,
    // H = Re(A B C*) = Re(0.6 (0.3+0.1i)(0.2+0.1i)) = 0.6 (0.06 − 0.01) = 0.03.
    let reply = post_json(
        "/envelope",
        r#"{"amplitudes": {"a": {"re": 0.6, "im": 0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}}"#,
    )
    .await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    for (pointer, want) in [
        ("/invariants/n", 0.56),
        ("/invariants/j", 0.26),
        ("/invariants/h", 0.03),
        ("/invariants/n_plus", 0.41),
        ("/invariants/n_minus", 0.15),
    ] {
        assert!(
            (num(&reply.json, pointer) - want).abs() < 1e-15,
            "{pointer}"
        );
    }
    let same = get(&format!(
        "/envelope?n={}&j={}&h={}",
        num(&reply.json, "/invariants/n"),
        num(&reply.json, "/invariants/j"),
        num(&reply.json, "/invariants/h")
    ))
    .await;
    assert_eq!(same.json["precession"], reply.json["precession"]);
}

#[tokio::test]
async fn homoclinic_period_is_null_with_a_reason() {
    let reply = get("/envelope?n=1&j=0&h=0").await;
    assert_eq!(reply.status, StatusCode::OK);
    assert!(reply.json["pulsation"]["period"].is_null());
    assert!(reply.json["pulsation"]["period_note"]
        .as_str()
        .is_some_and(|s| s.contains("infinite")));
    assert!(reply.json["elliptic"]["k_complete"].is_null());
    assert_eq!(reply.json["regime"], "homoclinic");
    assert_eq!(num(&reply.json, "/pulsation/p"), 1.0);
}

#[tokio::test]
async fn edge_period_is_the_ep_limit() {
    // h = h_max: P = 0 and T = 2π/ω_P.
    let h_max = swinging_spring::solver::h_max(1.0, 0.4);
    let reply = get(&format!("/envelope?n=1&j=0.4&h={h_max}")).await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    let body = &reply.json;
    assert!(num(body, "/pulsation/p") < 1e-7);
    let limit = 2.0 * std::f64::consts::PI / num(body, "/pulsation/ep_frequency");
    assert!((num(body, "/pulsation/period") - limit).abs() < 1e-7 * limit);
    assert_eq!(body["regime"], "elliptic_parabolic");
}

#[tokio::test]
async fn regimes_follow_fig_qed() {
    let h00 = 1.0 / 54f64.sqrt();
    for (query, regime) in [
        ("n=1&j=1&h=0".to_string(), "conical"),
        (format!("n=1&j=0&h={h00}"), "cup"),
        (format!("n=1&j=0&h=-{h00}"), "cap"),
        ("n=1&j=0&h=0.05".to_string(), "planar"),
        ("n=1&j=0.3&h=0.05".to_string(), "pulsating"),
    ] {
        let reply = get(&format!("/envelope?{query}")).await;
        assert_eq!(reply.status, StatusCode::OK, "{query}: {}", reply.json);
        assert_eq!(reply.json["regime"], regime, "{query}");
    }
}
