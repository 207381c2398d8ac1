//! `/map`: axes, arrays, nulls where a formula is undefined, limits.

use crate::helpers::{assert_error, get};
use axum::http::StatusCode;

#[tokio::test]
async fn map_has_axes_arrays_and_summary() {
    let reply = get("/map?n=1&nj=12&nh=9").await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    let body = &reply.json;
    assert_eq!(body["j"].as_array().map(Vec::len), Some(12));
    assert_eq!(body["u"].as_array().map(Vec::len), Some(9));
    assert_eq!(body["u"][8], 1.0);
    for name in [
        "precession_rad",
        "p",
        "p_approx",
        "period",
        "error_deg_dgc",
        "error_deg_optimal",
        "error_deg_elliptic_parabolic",
    ] {
        let rows = body[name].as_array().expect("rows");
        assert_eq!(rows.len(), 12, "{name}");
        assert!(
            rows.iter().all(|r| r.as_array().map(Vec::len) == Some(9)),
            "{name}"
        );
    }
    // On the edge h = h_max, P = 0 (to the rounding of h_max); at h = 0 the EP formula is undefined.
    assert!(body["p"][3][8].as_f64().expect("p") < 1e-7);
    assert!(body["error_deg_elliptic_parabolic"][3][0].is_null());
    assert!(body["summary"]["best_alpha"]["alpha"].as_f64().is_some());
    assert!(body["summary"]["max_abs_error_deg"]["dgc"]["error"]
        .as_f64()
        .is_some());
}

#[tokio::test]
async fn map_limits_and_bad_parameters() {
    assert_error(
        &get("/map?nj=600&nh=600").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("nj"),
    );
    assert_error(
        &get("/map?nj=1&nh=10").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("nj"),
    );
    assert_error(
        &get("/map?nj=10&nh=10&alpha=2").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("alpha"),
    );
    assert_error(
        &get("/map?nj=10&nh=10&n=-1").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("n"),
    );
    assert_error(
        &get("/map?nj=-3&nh=10").await,
        StatusCode::BAD_REQUEST,
        "invalid_query",
        None,
    );
    assert_error(
        &get("/map?nh=10").await,
        StatusCode::BAD_REQUEST,
        "invalid_query",
        None,
    );
}
