//! The byte budget of large responses, exactly: a reservation is its bytes
//! plus 64 KiB of overhead, counted in whole KiB; one that fits the whole
//! budget exactly is granted, one a byte larger is a 422 naming the field and
//! the budget, and one that fits but finds the budget taken is a 503
//! `overloaded` with `Retry-After: 1`.

use axum::http::StatusCode;
use swinging_spring::http::internals::ResponseBudget;
use swinging_spring::http::ErrorCode;

const KIB: u64 = 1024;
const MIB: u64 = 1024 * KIB;
const OVERHEAD: u64 = 64 * KIB;

#[test]
fn a_reservation_of_the_whole_budget_fits_and_one_byte_more_never_does() {
    let budget = ResponseBudget::new(2 * MIB);
    assert_eq!(budget.total_bytes(), 2 * MIB);
    let whole = budget
        .reserve(2 * MIB - OVERHEAD, "samples")
        .expect("exactly the whole budget");
    assert_eq!(budget.available_bytes(), 0);
    drop(whole);
    assert_eq!(budget.available_bytes(), 2 * MIB);

    let e = budget
        .reserve(2 * MIB - OVERHEAD + 1, "nj")
        .expect_err("a byte over the whole budget");
    assert_eq!(e.status, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(e.code, ErrorCode::OutOfRange);
    assert_eq!(e.field.as_deref(), Some("nj"));
    assert!(
        e.message.contains("budget for requests in flight (2 MB)"),
        "{}",
        e.message
    );
    // Refused, it took nothing.
    assert_eq!(budget.available_bytes(), 2 * MIB);
}

#[test]
fn a_reservation_counts_whole_kib_with_the_overhead() {
    let budget = ResponseBudget::new(MIB);
    let one_byte = budget.reserve(1, "samples").expect("fits");
    assert_eq!(budget.available_bytes(), MIB - OVERHEAD - KIB);
    let one_kib = budget.reserve(KIB, "samples").expect("fits");
    assert_eq!(budget.available_bytes(), MIB - 2 * OVERHEAD - 2 * KIB);
    drop((one_byte, one_kib));
    assert_eq!(budget.available_bytes(), MIB);
}

#[test]
fn a_request_that_fits_but_finds_the_budget_taken_is_shed() {
    let budget = ResponseBudget::new(MIB);
    let held = budget.reserve(MIB / 2, "samples").expect("fits");
    let e = budget
        .reserve(MIB / 2, "samples")
        .expect_err("the budget is taken");
    assert_eq!(e.status, StatusCode::SERVICE_UNAVAILABLE);
    assert_eq!(e.code, ErrorCode::Overloaded);
    assert_eq!(e.retry_after_s, Some(1));
    drop(held);
    assert!(budget.reserve(MIB / 2, "samples").is_ok());
}

/// A reservation resized as its request moves on: grown while the budget
/// has room (the peak reserved follows), refused when it has not (503,
/// keeping what it held) or never could (422 naming the field, with the whole
/// size), shrunk at will; grown by a part (a batch's rows that may fail) and
/// given back by whole KiB, at least one staying.
#[test]
fn a_reservation_grows_within_the_budget_and_shrinks() {
    let budget = ResponseBudget::new(10 * MIB);
    let mut held = budget.reserve(MIB, "body").expect("fits");
    assert_eq!(budget.available_bytes(), 10 * MIB - MIB - OVERHEAD);
    assert_eq!(budget.peak_reserved_bytes(), MIB + OVERHEAD);
    held.resize_to(4 * MIB, "body").expect("grows");
    assert_eq!(budget.available_bytes(), 10 * MIB - 4 * MIB - OVERHEAD);
    assert_eq!(budget.peak_reserved_bytes(), 4 * MIB + OVERHEAD);
    let other = budget.reserve(5 * MIB, "samples").expect("the rest");
    assert_eq!(budget.peak_reserved_bytes(), 9 * MIB + 2 * OVERHEAD);
    let refused = held.resize_to(6 * MIB, "fields").expect_err("no room");
    assert_eq!(refused.code, ErrorCode::Overloaded);
    assert_eq!(budget.available_bytes(), MIB - 2 * OVERHEAD);
    let never = held.resize_to(11 * MIB, "fields").expect_err("never fits");
    assert_eq!(never.code, ErrorCode::OutOfRange);
    assert_eq!(never.field.as_deref(), Some("fields"));
    assert!(never.message.contains("about 12 MB"), "{}", never.message);
    held.resize_to(2 * MIB, "fields").expect("shrinks");
    assert_eq!(budget.available_bytes(), 3 * MIB - 2 * OVERHEAD);

    held.grow_by(MIB / 2, "body").expect("grows by a part");
    assert_eq!(budget.available_bytes(), 3 * MIB - MIB / 2 - 2 * OVERHEAD);
    let refused = held.grow_by(3 * MIB, "body").expect_err("no room");
    assert_eq!(refused.code, ErrorCode::Overloaded);
    let never = held.grow_by(9 * MIB, "body").expect_err("never fits");
    assert_eq!(never.code, ErrorCode::OutOfRange);
    assert!(never.message.contains("about 13 MB"), "{}", never.message);
    held.shrink_by((MIB / 2) as usize + 1023);
    assert_eq!(budget.available_bytes(), 3 * MIB - 2 * OVERHEAD);
    held.shrink_by(100 * MIB as usize);
    assert_eq!(budget.available_bytes(), 5 * MIB - OVERHEAD - KIB);
    drop((held, other));
    assert_eq!(budget.available_bytes(), 10 * MIB);
    assert_eq!(budget.peak_reserved_bytes(), 9 * MIB + 2 * OVERHEAD);
}

#[test]
fn a_shrunk_reservation_keeps_whole_kib_of_its_body_and_at_least_one() {
    let budget = ResponseBudget::new(MIB);
    for (body, kept) in [(0, KIB), (1, KIB), (KIB, KIB), (KIB + 1, 2 * KIB)] {
        let mut held = budget.reserve(100 * KIB, "samples").expect("fits");
        held.shrink_to(body as usize);
        assert_eq!(
            budget.available_bytes(),
            MIB - kept,
            "a body of {body} bytes"
        );
        // Growing back is not possible: the reservation stays as it is.
        held.shrink_to(10 * MIB as usize);
        assert_eq!(
            budget.available_bytes(),
            MIB - kept,
            "a body of {body} bytes"
        );
        drop(held);
        assert_eq!(budget.available_bytes(), MIB);
    }
}

/// Through the service: a trajectory reserves, before any work, 41 bytes per
/// value (its JSON text and, while rendered, the series and its DTO) for its
/// 13 columns, 21 with the bob; the largest request that fits the budget is
/// served and one sample more is a 422 naming `samples`.
#[tokio::test]
async fn a_trajectory_is_admitted_by_its_predicted_size() {
    use crate::helpers::send_with;
    use axum::body::Body;
    use axum::http::Request;
    use swinging_spring::http::internals::SeriesOut;
    const MAX_JSON_NUMBER_BYTES: u64 = swinging_spring::http::internals::JSON_NUMBER_MAX as u64;
    use swinging_spring::http::Settings;

    let settings = Settings {
        response_budget_bytes: MIB,
        ..Settings::default()
    };
    let per_value = MAX_JSON_NUMBER_BYTES + 16;
    assert_eq!(per_value, 41);
    for (state, columns) in [
        (
            r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}}"#,
            SeriesOut::COLUMNS,
        ),
        (
            r#"{"pendulum": {"g": 9.81, "length": 1, "x": 0.05, "y": 0, "z": 0.03, "vx": 0, "vy": 0.1, "vz": 0}}"#,
            SeriesOut::COLUMNS_WITH_BOB,
        ),
    ] {
        let largest = (MIB - OVERHEAD) / (columns * per_value);
        for (samples, fits) in [(largest, true), (largest + 1, false)] {
            let request = Request::post("/trajectory")
                .header("content-type", "application/json")
                .body(Body::from(format!(
                    r#"{{"state": {state}, "t_end": 10, "samples": {samples}}}"#
                )))
                .expect("request");
            let reply = send_with(settings.clone(), request).await;
            if fits {
                assert_eq!(
                    reply.status,
                    StatusCode::OK,
                    "{samples} samples: {}",
                    reply.json
                );
                assert_eq!(reply.json["samples"], samples);
            } else {
                assert_over_the_budget(&reply, "samples");
            }
        }
    }
}

/// Through the service: a JSON map reserves, before any work, its points
/// (with the summary, the best-α search's copies too), its axes and the
/// window of its streamed text; with a budget of 2 MiB the largest grid of
/// two columns that fits is served, and one more row is a 422 naming `nj`.
#[tokio::test]
async fn a_map_is_admitted_by_its_predicted_size() {
    use crate::helpers::send_with;
    use axum::body::Body;
    use axum::http::Request;
    use swinging_spring::http::internals::STREAM_WINDOW_BYTES;
    use swinging_spring::http::Settings;
    use swinging_spring::solver::map::{MapPoint, SUMMARY_BYTES_PER_POINT};

    let settings = Settings {
        response_budget_bytes: 2 * MIB,
        ..Settings::default()
    };
    let per_point = std::mem::size_of::<MapPoint>() as u64 + SUMMARY_BYTES_PER_POINT;
    // nj × 2 points; axes of nj values of j and of h_max, and 2 of u.
    let nj_max = (2 * MIB - OVERHEAD - STREAM_WINDOW_BYTES - 2 * 8) / (2 * per_point + 2 * 8);
    assert!((1_000..10_000).contains(&nj_max), "{nj_max}");
    for (nj, fits) in [(nj_max, true), (nj_max + 1, false)] {
        let request = Request::get(format!("/map?nj={nj}&nh=2"))
            .body(Body::empty())
            .expect("request");
        let reply = send_with(settings.clone(), request).await;
        if fits {
            assert_eq!(reply.status, StatusCode::OK, "{nj} × 2: {}", reply.json);
            assert_eq!(reply.json["p"].as_array().map(Vec::len), Some(nj as usize));
        } else {
            assert_over_the_budget(&reply, "nj");
        }
    }
}

/// A 422 `out_of_range` naming `field`, saying that the response would not fit
/// the budget.
fn assert_over_the_budget(reply: &crate::helpers::Reply, field: &str) {
    crate::helpers::assert_error(
        reply,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some(field),
    );
    assert!(
        reply.json["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("budget for requests in flight")),
        "{}",
        reply.json
    );
}

/// A `POST /envelopes` body of exactly `size` bytes (JSON: one state, then
/// spaces).
fn padded_batch(size: usize) -> String {
    let state = r#"{"n":[1],"j":[0.3],"h":[0.05]"#;
    format!("{state}{}}}", " ".repeat(size - state.len() - 1))
}

/// Through the service: while a batch body is read it holds its bytes and
/// 512 KiB for the connection's read buffer (and the 64 KiB overhead), in one
/// frame without a copy. Under a budget of 1 MiB a body of 400 000 bytes is
/// read and answered, one of 470 000 is a 422 naming `body`; a body of
/// exactly the batch body limit is read.
#[tokio::test]
async fn a_batch_body_reserves_its_bytes_and_the_read_buffer_as_it_arrives() {
    use crate::helpers::send_with;
    use axum::body::Body;
    use axum::http::Request;
    use swinging_spring::http::Settings;

    let settings = Settings {
        response_budget_bytes: MIB,
        batch_body_limit: 400_000,
        ..Settings::default()
    };
    let post = |body: String| {
        Request::post("/envelopes")
            .header("content-type", "application/json")
            .body(Body::from(body))
            .expect("request")
    };
    let read = send_with(settings.clone(), post(padded_batch(400_000))).await;
    assert_eq!(read.status, StatusCode::OK, "{}", read.json);
    let larger = Settings {
        batch_body_limit: 1_000_000,
        ..settings
    };
    let refused = send_with(larger, post(padded_batch(470_000))).await;
    assert_over_the_budget(&refused, "body");
}

/// Two maximum JSON maps (500 × 500, every array and the summary) at once
/// fit the default budget: each holds its grid, not its text (about 48 MB),
/// until its last chunk has been taken; both are served whole.
#[tokio::test]
async fn two_maximum_json_maps_at_once_fit_the_default_budget() {
    use axum::body::Body;
    use axum::http::Request;
    use http_body_util::BodyExt;
    use swinging_spring::http::{app, AppState, Settings};
    use tower::ServiceExt;

    let state = AppState::new(&Settings::default());
    let budget = state.responses.clone();
    let router = app(state);
    let get = || {
        let request = Request::get("/map?nj=500&nh=500")
            .body(Body::empty())
            .expect("request");
        router.clone().oneshot(request)
    };
    let idle = budget.available_bytes();
    // Both answers are made and held (their bodies not yet taken) at once.
    let (first, second) = tokio::join!(get(), get());
    for response in [first, second] {
        let response = response.expect("infallible");
        assert_eq!(response.status(), StatusCode::OK);
        assert!(response.headers().contains_key("etag"));
        let mut body = response.into_body();
        let mut text_bytes = 0;
        while let Some(frame) = body.frame().await {
            text_bytes += frame.expect("frame").data_ref().map_or(0, |d| d.len());
        }
        assert!(text_bytes > 40_000_000, "{text_bytes}");
    }
    let peak = budget.peak_reserved_bytes();
    assert!(peak > 2 * 40 * MIB, "both held at once: peak {peak}");
    assert!(
        peak < budget.total_bytes(),
        "peak {peak} of {}",
        budget.total_bytes()
    );
    assert_eq!(budget.available_bytes(), idle, "all released");
}
