//! `/inverse`: exact and approximate, the bob, errors, and an end-to-end check
//! through `/trajectory`.

use crate::helpers::{assert_error, num, post_json};
use axum::http::StatusCode;

#[tokio::test]
async fn exact_inverse_hits_the_target_end_to_end() {
    let reply = post_json("/inverse", r#"{"n": 1, "p": 0.9, "precession_deg": 30}"#).await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    let body = &reply.json;
    assert_eq!(body["method"], "exact");
    assert!((num(body, "/achieved/p") - 0.9).abs() < 1e-10);
    assert!((num(body, "/achieved/precession_deg") - 30.0).abs() < 1e-8);
    assert_eq!(num(body, "/target/precession_deg"), 30.0);
    assert!(body["iterations"].as_u64().is_some());
    // The initial condition follows the paper: real amplitudes at |C(0)|² = C2².
    for w in ["a", "b", "c"] {
        assert_eq!(
            num(body, &format!("/initial_conditions/amplitudes/{w}/im")),
            0.0
        );
    }
}

#[tokio::test]
async fn approximate_inverse_and_its_domain_error() {
    let ok = post_json(
        "/inverse",
        r#"{"n": 1, "p": 0.9, "precession_deg": 45, "method": "approximate"}"#,
    )
    .await;
    assert_eq!(ok.status, StatusCode::OK, "{}", ok.json);
    assert!((num(&ok.json, "/achieved/p") - 0.9).abs() < 0.02 * 0.9);
    let outside = post_json(
        "/inverse",
        r#"{"n": 1, "p": 0.3, "precession_deg": 30, "method": "approximate"}"#,
    )
    .await;
    assert_error(
        &outside,
        StatusCode::UNPROCESSABLE_ENTITY,
        "outside_accessible_domain",
        Some("p"),
    );
    let details = &outside.json["error"]["details"];
    assert!(num(details, "/h") > num(details, "/h_max"));
    assert!(outside.json["error"]["message"]
        .as_str()
        .is_some_and(|m| m.contains("exact")));
}

#[tokio::test]
async fn invalid_and_unreachable_targets() {
    for (body, code, field) in [
        (
            r#"{"n": 1, "p": 1.5, "precession_deg": 30}"#,
            "out_of_range",
            Some("p"),
        ),
        (
            r#"{"n": 1, "p": 0.5, "precession_deg": 120}"#,
            "out_of_range",
            Some("precession_deg"),
        ),
        (
            r#"{"n": 1, "p": 0.5, "precession_rad": 2.0}"#,
            "out_of_range",
            Some("precession_rad"),
        ),
        (r#"{"n": 1, "p": 0.5}"#, "invalid_body", None),
        (
            r#"{"n": 1, "p": 0.5, "precession_deg": 30, "precession_rad": 0.5}"#,
            "invalid_body",
            None,
        ),
        (
            r#"{"n": 0, "p": 0.5, "precession_deg": 30}"#,
            "out_of_range",
            Some("n"),
        ),
        (
            r#"{"n": 1, "p": 1, "precession_deg": 30}"#,
            "unreachable_target",
            Some("p"),
        ),
        (
            r#"{"n": 1, "p": 0.5, "precession_deg": 30, "alpha": 3}"#,
            "out_of_range",
            Some("alpha"),
        ),
        (
            r#"{"n": 1, "p": 0.5, "precession_deg": 30, "pendulum": {"g": 0, "length": 1}}"#,
            "out_of_range",
            Some("pendulum.g"),
        ),
    ] {
        let reply = post_json("/inverse", body).await;
        assert_error(&reply, StatusCode::UNPROCESSABLE_ENTITY, code, field);
    }
}

/// `/inverse`'s initial conditions fed to `/trajectory` (numerical): P and Δφ
/// measured from the series.
#[tokio::test]
async fn inverse_then_trajectory_shows_the_target_envelope() {
    let inverse = post_json("/inverse", r#"{"n": 1, "p": 0.8, "precession_deg": -40}"#).await;
    assert_eq!(inverse.status, StatusCode::OK, "{}", inverse.json);
    let amplitudes = &inverse.json["initial_conditions"]["amplitudes"];
    let body = serde_json::json!({
        "state": {"amplitudes": amplitudes},
        "method": "numerical",
        "periods": 1.0,
        "samples": 4001,
    });
    let trajectory = post_json("/trajectory", &body.to_string()).await;
    assert_eq!(trajectory.status, StatusCode::OK, "{}", trajectory.json);
    let series = &trajectory.json["series"];
    let col = |name: &str| -> Vec<f64> {
        series[name]
            .as_array()
            .expect("column")
            .iter()
            .map(|v| v.as_f64().expect("number"))
            .collect()
    };
    let (abs_c, phi) = (col("abs_c"), col("phi"));
    let (max, min) = abs_c.iter().fold((0.0f64, f64::INFINITY), |(hi, lo), c| {
        (hi.max(c * c), lo.min(c * c))
    });
    let p_measured = 2.0 * (max - min) / num(&inverse.json, "/invariants/n");
    let dphi_measured = phi[phi.len() - 1] - phi[0];
    assert!((p_measured - 0.8).abs() < 1e-6, "P measured {p_measured}");
    assert!(
        (dphi_measured.to_degrees() + 40.0).abs() < 1e-6,
        "Δφ measured {}°",
        dphi_measured.to_degrees()
    );
}

#[tokio::test]
async fn the_bob_is_returned_for_a_spring() {
    let reply = post_json(
        "/inverse",
        r#"{"n": 0.001, "p": 0.9, "precession_deg": 30, "pendulum": {"g": 9.81, "length": 1}}"#,
    )
    .await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    let bob = &reply.json["initial_conditions"]["pendulum"];
    for k in ["x", "y", "z", "vx", "vy", "vz"] {
        assert!(bob[k].as_f64().is_some_and(f64::is_finite), "{k}");
    }
    // The inverse's spring is resonant: `omega_z` is left out, as its schema says.
    let keys: Vec<&str> = bob
        .as_object()
        .expect("object")
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(keys.len(), 8, "{bob}");
    assert!(!keys.contains(&"omega_z"), "{bob}");
    // Feeding the bob back gives the same three-wave amplitudes (ModSol is exact at t = 0).
    let state = serde_json::json!({"state": {"pendulum": bob}, "t_end": 0.0, "samples": 1});
    let traj = post_json("/trajectory", &state.to_string()).await;
    assert_eq!(traj.status, StatusCode::OK, "{}", traj.json);
    let a = &reply.json["initial_conditions"]["amplitudes"]["a"];
    let got = traj.json["series"]["a_re"][0].as_f64().expect("a_re");
    assert!((got - a["re"].as_f64().expect("re")).abs() < 1e-12);
}

/// Found by schema fuzzing: a weak, very long spring (κ ≈ 4e-198) gave the
/// bob `y: null, vy: null` in a 200 (dividing by `iκ` squared κ to zero). The
/// bob is finite, and `y` is where `B = κ(a − i b)/2` puts it.
#[tokio::test]
async fn the_bob_of_an_extreme_spring_is_finite() {
    let reply = post_json(
        "/inverse",
        r#"{"pendulum": {"length": 3.557909763705753e+116, "g": 1.401298464324817e-45}, "precession_deg": 89.0, "p": 0.5600994164874854, "n": 2.3358003734900972e+16}"#,
    )
    .await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    let bob = &reply.json["initial_conditions"]["pendulum"];
    for key in ["x", "y", "z", "vx", "vy", "vz"] {
        assert!(bob[key].is_f64(), "{key}: {bob}");
    }
    // Real amplitudes put the bob at y = 0, x = (A + B)/κ ≈ 2.5e205, moving
    // sideways at vy = ω_R (A − B)/κ.
    assert_eq!(num(bob, "/y"), 0.0, "{bob}");
    assert!(num(bob, "/x") > 1e205, "{bob}");
}
