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

/// Only what `fields` names is computed and answered: the summary comes
/// when it is named or when all six error arrays (its inputs) are, and the
/// arrays are the same numbers whichever others come beside them.
#[tokio::test]
async fn map_answers_the_summary_only_with_its_inputs_or_when_named() {
    let full = get("/map?n=3&nj=5&nh=7&alpha=0.3").await;
    assert_eq!(full.status, StatusCode::OK, "{}", full.json);
    let exact = get("/map?n=3&nj=5&nh=7&alpha=0.3&fields=precession_rad,p,period").await;
    assert_eq!(exact.status, StatusCode::OK, "{}", exact.json);
    assert!(exact.json.get("summary").is_none(), "{}", exact.json);
    for name in ["precession_rad", "p", "period"] {
        assert_eq!(exact.json[name], full.json[name], "{name}");
    }
    let named = get("/map?n=3&nj=5&nh=7&alpha=0.3&fields=p_approx,summary").await;
    assert_eq!(named.status, StatusCode::OK, "{}", named.json);
    assert_eq!(named.json["summary"], full.json["summary"]);
    assert_eq!(named.json["p_approx"], full.json["p_approx"]);
    assert!(named.json.get("p").is_none(), "only the arrays asked for");
    let inputs = get(
        "/map?n=3&nj=5&nh=7&alpha=0.3&fields=error_deg_dgc,error_deg_alternative,\
         error_deg_optimal,error_deg_elliptic_parabolic,error_deg_appendix_c,error_p_approx",
    )
    .await;
    assert_eq!(inputs.status, StatusCode::OK, "{}", inputs.json);
    assert_eq!(inputs.json["summary"], full.json["summary"]);
    for name in [
        "error_deg_dgc",
        "error_deg_elliptic_parabolic",
        "error_p_approx",
    ] {
        assert_eq!(inputs.json[name], full.json[name], "{name}");
    }
    let five = get(
        "/map?n=3&nj=5&nh=7&fields=error_deg_dgc,error_deg_alternative,\
         error_deg_optimal,error_deg_elliptic_parabolic,error_deg_appendix_c",
    )
    .await;
    assert_eq!(five.status, StatusCode::OK, "{}", five.json);
    assert!(five.json.get("summary").is_none(), "one input missing");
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
