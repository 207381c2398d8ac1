//! Faults and floods: a panic is a 500 JSON error and the server goes on; a
//! flood of heavy requests gets 200 or a fast 503, never a hang; SIGTERM lets
//! a slow request finish and the process exits 0.

use crate::helpers::{get, TestApp};
use std::process::{Child, Command, Stdio};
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

/// The service binary on port 0, with extra flags; returns once it has
/// logged the port it listens on (`tests/support/listening.rs`: no port
/// chosen beforehand that another process could take), with its stderr on a
/// pipe nobody reads after that line. Panics with its stderr when it exits
/// first or does not listen within 20 s.
fn spawn_binary(extra: &[&str]) -> (Child, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_swinging-spring"));
    // Warnings only, and the service's own few lines at info: the
    // `listening` line (target `swinging_spring`) is how the port is learnt.
    command
        .args([
            "--bind",
            "127.0.0.1:0",
            "--log",
            "warn,swinging_spring=info",
        ])
        .args(extra)
        .env_remove("RUST_LOG")
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    let started = crate::listening::spawn_until_listening(&mut command);
    (started.child, format!("http://{}", started.addr))
}

async fn wait_until_up(client: &reqwest::Client, base: &str) {
    for _ in 0..100 {
        if let Ok(reply) = client.get(format!("{base}/healthz")).send().await {
            if reply.status() == 200 {
                return;
            }
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    panic!("the service did not come up");
}

fn rss_kib(pid: u32) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1).map(str::to_owned))
        })
        .and_then(|v| v.parse().ok())
        .unwrap_or(0)
}

/// SIGTERM during a slow request: the request finishes, then the process
/// exits 0 (graceful shutdown within the grace period).
#[tokio::test]
async fn sigterm_lets_a_slow_request_finish_and_exits_zero() {
    let (mut child, base) =
        spawn_binary(&["--enable-fault-routes", "--shutdown-grace-ms", "10000"]);
    let client = reqwest::Client::new();
    wait_until_up(&client, &base).await;
    let slow = {
        let (client, base) = (client.clone(), base.clone());
        tokio::spawn(async move {
            let reply = client
                .get(format!("{base}/_fault/sleep?ms=1500"))
                .send()
                .await
                .expect("reply");
            (
                reply.status().as_u16(),
                reply.text().await.unwrap_or_default(),
            )
        })
    };
    tokio::time::sleep(Duration::from_millis(300)).await;
    let started = Instant::now();
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(killed.success());
    let (status, text) = slow.await.expect("slow request");
    assert_eq!(status, 200, "the in-flight request was cut: {text}");
    assert_eq!(text.trim(), "slept 1500 ms");
    let exit = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        assert!(
            started.elapsed() < Duration::from_secs(10),
            "the process did not exit"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    assert!(exit.success(), "exit status {exit:?}");
    assert!(
        started.elapsed() >= Duration::from_millis(1_000),
        "exited before the request finished"
    );
}

/// Memory after floods: bounded above the baseline by what the allocator keeps
/// of the floods' peaks (jemalloc returns dirty pages over seconds, not within
/// the 300 ms waited here; this test binary, an unoptimised build, settles at
/// 54–80 MB against 11 MB at rest), and no growth beyond that from flood to
/// flood (nothing leaks).
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn memory_returns_to_its_level_after_each_flood() {
    let (mut child, base) =
        spawn_binary(&["--max-concurrent-solves", "2", "--max-queued-solves", "8"]);
    let client = reqwest::Client::new();
    wait_until_up(&client, &base).await;
    let pid = child.id();
    let baseline = rss_kib(pid);
    let mut after = Vec::new();
    for _ in 0..4 {
        let mut tasks = tokio::task::JoinSet::new();
        for _ in 0..256 {
            let (client, base) = (client.clone(), base.clone());
            tasks.spawn(async move {
                client
                    .post(format!("{base}/trajectory"))
                    .header("content-type", "application/json")
                    .body(r#"{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 20, "samples": 20000}"#)
                    .send()
                    .await
                    .map(|r| r.status().as_u16())
                    .unwrap_or(0)
            });
        }
        while let Some(status) = tasks.join_next().await {
            let status = status.expect("task");
            assert!(status == 200 || status == 503, "status {status}");
        }
        tokio::time::sleep(Duration::from_millis(300)).await;
        after.push(rss_kib(pid));
    }
    let _ = child.kill();
    let _ = child.wait();
    println!("RSS: baseline {baseline} KiB, after each flood {after:?} KiB");
    assert!(baseline > 0);
    assert!(
        after.iter().all(|&a| a <= baseline + 96 * 1024),
        "RSS {after:?} KiB after floods, baseline {baseline} KiB"
    );
    // No leak: four floods leave no more than the first one's level plus one
    // flood's worth of arena slack (each flood moves ~1 GB of bodies).
    assert!(
        after.iter().all(|&a| a <= after[0] + 48 * 1024),
        "RSS grows flood after flood: {after:?} KiB"
    );
}

/// `swinging-spring healthcheck` (the container's health check): 0 while the
/// service at `SPRING_BIND` answers, 1 when nothing listens there.
#[tokio::test]
async fn the_healthcheck_subcommand_reports_up_and_down() {
    let (mut child, base) = spawn_binary(&[]);
    let client = reqwest::Client::new();
    wait_until_up(&client, &base).await;
    let bind = base.trim_start_matches("http://").to_string();
    let check = |bind: String| {
        Command::new(env!("CARGO_BIN_EXE_swinging-spring"))
            .env("SPRING_BIND", bind)
            .arg("healthcheck")
            .stderr(Stdio::null())
            .status()
            .expect("healthcheck")
    };
    let up = tokio::task::spawn_blocking({
        let bind = bind.clone();
        move || check(bind)
    })
    .await
    .expect("join");
    assert!(up.success(), "{up:?}");
    let _ = child.kill();
    let _ = child.wait();
    let down = tokio::task::spawn_blocking(move || check(bind))
        .await
        .expect("join");
    assert_eq!(down.code(), Some(1));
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
