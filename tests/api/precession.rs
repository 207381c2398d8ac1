//! `/precession`: methods, errors against the exact value, sign convention, alpha.

use crate::helpers::{get, num, post_json};
use axum::http::StatusCode;
use serde_json::Value;

fn method<'a>(body: &'a Value, name: &str) -> &'a Value {
    body["methods"]
        .as_array()
        .and_then(|m| m.iter().find(|m| m["method"] == name))
        .unwrap_or_else(|| panic!("no method {name} in {body}"))
}

#[tokio::test]
async fn every_method_is_reported_with_its_error() {
    let reply = get("/precession?n=1&j=0.3&h=0.05").await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    let body = &reply.json;
    let exact_deg = num(body, "/exact/deg");
    for (name, equation) in [
        ("jacobi", "dphi"),
        ("weierstrass", "delphi1"),
        ("theta", "delphi3"),
        ("elliptic_parabolic", "delphiEP"),
        ("dgc", "DulCush"),
        ("alternative", "Altform"),
        ("optimal", "Optform"),
        ("appendix_c", "Appendix C"),
    ] {
        let m = method(body, name);
        assert_eq!(m["equation"], equation);
        let deg = m["deg"].as_f64().expect("deg");
        let err = m["error_deg"].as_f64().expect("error_deg");
        assert!((deg - exact_deg - err).abs() < 1e-12, "{name}");
    }
    assert_eq!(method(body, "jacobi")["error_deg"], 0.0);
    // The three exact forms agree to rounding.
    for name in ["weierstrass", "theta"] {
        let err = method(body, name)["error_deg"].as_f64().expect("error_deg");
        assert!(err.abs() < 1e-11, "{name}: {err}");
    }
    // The paper: the optimal formula is within 0.4° everywhere.
    assert!(
        method(body, "optimal")["error_deg"]
            .as_f64()
            .expect("err")
            .abs()
            < 0.4
    );
}

#[tokio::test]
async fn sign_convention_holds_through_the_api() {
    let base = num(
        &get("/precession?n=1&j=0.3&h=0.05").await.json,
        "/exact/rad",
    );
    assert!(base > 0.0);
    let flip_j = num(
        &get("/precession?n=1&j=-0.3&h=0.05").await.json,
        "/exact/rad",
    );
    let flip_h = num(
        &get("/precession?n=1&j=0.3&h=-0.05").await.json,
        "/exact/rad",
    );
    let flip_both = num(
        &get("/precession?n=1&j=-0.3&h=-0.05").await.json,
        "/exact/rad",
    );
    assert_eq!(flip_j, -base);
    assert_eq!(flip_h, -base);
    assert_eq!(flip_both, base);
}

#[tokio::test]
async fn exact_forms_follow_the_sign_convention_and_report_degenerate_lattices() {
    let reply = get("/precession?n=1&j=-0.4&h=0.03").await;
    let exact = num(&reply.json, "/exact/rad");
    assert!(exact < 0.0);
    for name in ["weierstrass", "theta"] {
        let rad = method(&reply.json, name)["rad"].as_f64().expect("rad");
        assert!((rad - exact).abs() < 1e-13, "{name}");
    }
    let homoclinic = get("/precession?n=1&j=0&h=0").await;
    assert_eq!(homoclinic.status, StatusCode::OK);
    let w = method(&homoclinic.json, "weierstrass");
    assert!(w["rad"].is_null() && w["note"].as_str().is_some_and(|n| n.contains("homoclinic")));
    let conical = get("/precession?n=1&j=1&h=0").await;
    assert!(method(&conical.json, "theta")["rad"].is_null());
}

#[tokio::test]
async fn h_zero_gives_the_quarter_turn_limit_and_ep_is_null() {
    let reply = get("/precession?n=1&j=0.5&h=0").await;
    assert_eq!(reply.status, StatusCode::OK);
    assert_eq!(num(&reply.json, "/exact/rad"), std::f64::consts::FRAC_PI_2);
    let ep = method(&reply.json, "elliptic_parabolic");
    assert!(ep["rad"].is_null() && ep["error_deg"].is_null());
    assert!(ep["note"].as_str().is_some_and(|n| n.contains("h = 0")));
}

#[tokio::test]
async fn alpha_moves_only_the_optimal_formula() {
    let body = r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}, "alpha": 0}"#;
    let a0 = post_json("/precession", body).await;
    assert_eq!(a0.status, StatusCode::OK, "{}", a0.json);
    assert_eq!(
        method(&a0.json, "optimal")["rad"],
        method(&a0.json, "dgc")["rad"]
    );
    let a1 = get("/precession?n=1&j=0.3&h=0.05&alpha=1").await;
    assert_eq!(
        method(&a1.json, "optimal")["rad"],
        method(&a1.json, "alternative")["rad"]
    );
    assert_eq!(a1.json["alpha"], 1.0);
    assert_eq!(a0.json["exact"], a1.json["exact"]);
}
