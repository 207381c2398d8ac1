//! Faults and floods: a panic is a 500 JSON error and the server goes on; a
//! flood of heavy requests gets 200 or a fast 503, never a hang. (What needs
//! the binary as a process, SIGTERM, memory after floods and the healthcheck
//! subcommand, is in `tests/process/`.)

use crate::helpers::{get, TestApp};
use std::time::{Duration, Instant};
use swinging_spring::http::Settings;

fn with_faults() -> Settings {
    Settings {
        fault_routes: true,
        ..Settings::default()
    }
}

#[tokio::test]
async fn fault_routes_are_absent_by_default() {
    assert_eq!(get("/_fault/panic").await.status, 404);
}

#[tokio::test]
async fn a_panic_is_a_500_json_error_and_the_server_goes_on() {
    let app = TestApp::spawn_with(with_faults()).await;
    for _ in 0..3 {
        let reply = app.get("/_fault/panic").await;
        assert_eq!(reply.status(), 500);
        let body: serde_json::Value = reply.json().await.expect("JSON body");
        assert_eq!(body["error"]["code"], "internal", "{body}");
        assert_eq!(app.get("/healthz").await.status(), 200);
    }
}

/// A heavy request: the full pendulum over 2 000 pendular periods (DOP853).
const HEAVY: &str = r#"{"state": {"pendulum": {"g": 9.81, "length": 1, "x": 0.05, "y": 0, "z": 0.03, "vx": 0, "vy": 0.1, "vz": 0}}, "model": "full", "t_end": 4000, "samples": 200}"#;

/// 256 heavy requests, 64 at a time, against 2 solver slots and a queue of
/// 8: each gets a 200 or a 503 (`overloaded`, quickly, or `timeout`, at the
/// configured limit), never anything else nor a wait past the limit, while
/// `/healthz` keeps answering.
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn a_flood_gets_200_or_a_fast_503_and_health_answers_throughout() {
    let timeout = Duration::from_millis(4_000);
    let app = TestApp::spawn_with(Settings {
        solver_slots: 2,
        solver_queue: 8,
        request_timeout: timeout,
        ..Settings::default()
    })
    .await;
    let (client, base) = (app.client.clone(), app.address.clone());
    let gate = std::sync::Arc::new(tokio::sync::Semaphore::new(64));
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let health = {
        let (client, base, done) = (client.clone(), base.clone(), done.clone());
        tokio::spawn(async move {
            let mut slowest = Duration::ZERO;
            let mut answered = 0;
            while !done.load(std::sync::atomic::Ordering::Acquire) {
                let started = Instant::now();
                let reply = client
                    .get(format!("{base}/healthz"))
                    .send()
                    .await
                    .expect("healthz");
                assert_eq!(reply.status(), 200, "healthz during the flood");
                slowest = slowest.max(started.elapsed());
                answered += 1;
                tokio::time::sleep(Duration::from_millis(20)).await;
            }
            (answered, slowest)
        })
    };
    let mut tasks = tokio::task::JoinSet::new();
    for _ in 0..256 {
        let (client, base, gate) = (client.clone(), base.clone(), gate.clone());
        tasks.spawn(async move {
            let _slot = gate.acquire_owned().await.expect("gate");
            let started = Instant::now();
            let reply = client
                .post(format!("{base}/trajectory"))
                .header("content-type", "application/json")
                .body(HEAVY)
                .send()
                .await
                .expect("reply");
            let status = reply.status().as_u16();
            let body: serde_json::Value = reply.json().await.unwrap_or_default();
            (
                status,
                body["error"]["code"].as_str().unwrap_or("").to_string(),
                started.elapsed(),
            )
        });
    }
    let (mut ok, mut shed, mut timed_out) = (0, 0, 0);
    while let Some(result) = tasks.join_next().await {
        let (status, code, elapsed) = result.expect("task");
        match (status, code.as_str()) {
            (200, _) => ok += 1,
            (503, "overloaded") => {
                shed += 1;
                assert!(
                    elapsed < Duration::from_millis(1_000),
                    "a refusal took {elapsed:?}"
                );
            }
            (503, "timeout") => timed_out += 1,
            other => panic!("unexpected answer {other:?}"),
        }
        assert!(
            elapsed < timeout + Duration::from_millis(1_500),
            "waited {elapsed:?}"
        );
    }
    done.store(true, std::sync::atomic::Ordering::Release);
    let (answered, slowest) = health.await.expect("health task");
    println!("flood: {ok} × 200, {shed} × 503 overloaded, {timed_out} × 503 timeout; healthz {answered} answers, slowest {slowest:?}");
    assert!(ok > 0, "nothing was served");
    assert!(
        shed > 0,
        "nothing was shed: the flood did not reach the limit"
    );
    assert!(answered > 0);
    assert!(
        slowest < Duration::from_millis(1_000),
        "healthz took {slowest:?}"
    );
}

/// The readiness flag of the state: `/readyz` is 200 until the process turns
/// it off, then 503 `draining` (the JSON error body, no field, and a
/// `Retry-After`); `/healthz` stays 200.
#[tokio::test]
async fn readyz_follows_the_readiness_flag_and_healthz_does_not() {
    use axum::body::Body;
    use axum::http::Request;
    use tower::ServiceExt;
    let state = swinging_spring::http::AppState::new(&Settings::default());
    let readiness = state.readiness.clone();
    let router = swinging_spring::http::app(state);
    let status_of = |uri: &'static str| {
        let router = router.clone();
        async move {
            let response = router
                .oneshot(Request::get(uri).body(Body::empty()).expect("request"))
                .await
                .expect("infallible");
            let status = response.status();
            let retry_after = response
                .headers()
                .get(axum::http::header::RETRY_AFTER)
                .map(|v| v.to_str().expect("ASCII").to_owned());
            let bytes = http_body_util::BodyExt::collect(response.into_body())
                .await
                .expect("body")
                .to_bytes();
            let json: serde_json::Value = serde_json::from_slice(&bytes).expect("JSON");
            (status, json, retry_after)
        }
    };
    let (status, _, retry_after) = status_of("/readyz").await;
    assert_eq!(status, 200);
    assert_eq!(retry_after, None, "ready: no Retry-After");
    readiness.start_draining();
    let (status, body, retry_after) = status_of("/readyz").await;
    assert_eq!(status, 503, "{body}");
    assert_eq!(body["error"]["code"], "draining", "{body}");
    assert!(body["error"]["field"].is_null(), "{body}");
    let seconds: u32 = retry_after
        .as_deref()
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("Retry-After of the draining 503: {retry_after:?}"));
    assert!(seconds >= 1, "Retry-After: {seconds}");
    assert_eq!(status_of("/healthz").await.0, 200);
}
