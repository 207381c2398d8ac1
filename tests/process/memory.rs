//! Memory under legitimate load: large trajectories for clients that read
//! slowly stay within the response budget. Every answer is a whole 200 or a
//! 503 `overloaded`. Floods of heavy requests leave memory at one level.

use crate::support::Service;
use std::sync::Arc;
use std::time::Duration;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// 100 000 samples of the three-wave envelope: about 25 MB of JSON.
const LARGE: &str = r#"{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 100, "samples": 100000}"#;

/// One request on its own connection, read slowly (64 KiB, then a pause: a
/// client on a slow link holds the body in the server for a while); returns
/// the status, `Retry-After` and the body.
async fn post_read_slowly(addr: std::net::SocketAddr, body: &str) -> (u16, Option<u64>, Vec<u8>) {
    let mut stream = TcpStream::connect(addr).await.expect("connect");
    let request = format!(
        "POST /trajectory HTTP/1.1\r\nhost: {addr}\r\nconnection: close\r\ncontent-type: application/json\r\ncontent-length: {}\r\n\r\n{body}",
        body.len()
    );
    stream.write_all(request.as_bytes()).await.expect("send");
    let mut reply = Vec::new();
    let mut buffer = vec![0u8; 64 * 1024];
    loop {
        let read = tokio::time::timeout(Duration::from_secs(60), stream.read(&mut buffer))
            .await
            .expect("the server stalled for 60 s")
            .expect("read");
        if read == 0 {
            break;
        }
        reply.extend_from_slice(&buffer[..read]);
        tokio::time::sleep(Duration::from_millis(1)).await;
    }
    let split = reply
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a complete head");
    let head = String::from_utf8_lossy(&reply[..split]).to_lowercase();
    let status = head
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("status");
    let retry_after = head
        .lines()
        .find_map(|l| l.strip_prefix("retry-after:"))
        .and_then(|v| v.trim().parse().ok());
    (status, retry_after, reply[split + 4..].to_vec())
}

/// 64 requests for a 100 000-sample trajectory, 32 at a time from slow
/// readers, against the default settings (budget 128 MiB): peak RSS stays under
/// the budget plus the baseline plus allocator slack, and each answer is a
/// 200 whose body parses whole or a 503 `overloaded` with `Retry-After`, after
/// which the client retries: all 64 are served in the end.
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn slow_readers_of_large_trajectories_stay_within_the_budget() {
    let service = Service::start(&["--log", "warn"]);
    let budget_kib: u64 = 128 * 1024;
    let baseline = service.rss_kib();
    let gate = Arc::new(tokio::sync::Semaphore::new(32));
    let mut tasks = tokio::task::JoinSet::new();
    for _ in 0..64 {
        let (addr, gate) = (service.addr, gate.clone());
        tasks.spawn(async move {
            let _slot = gate.acquire_owned().await.expect("gate");
            let mut shed = 0;
            loop {
                let (status, retry_after, body) = post_read_slowly(addr, LARGE).await;
                let json: serde_json::Value = serde_json::from_slice(&body).unwrap_or_else(|e| {
                    panic!(
                        "status {status}: body of {} bytes does not parse: {e}",
                        body.len()
                    )
                });
                match status {
                    200 => {
                        assert_eq!(json["samples"], 100_000);
                        assert_eq!(json["series"]["t"].as_array().map(Vec::len), Some(100_000));
                        return shed;
                    }
                    503 => {
                        assert_eq!(json["error"]["code"], "overloaded", "{json}");
                        let wait = retry_after.expect("503 without Retry-After");
                        shed += 1;
                        assert!(shed < 200, "still refused after {shed} tries");
                        tokio::time::sleep(Duration::from_secs(wait)).await;
                    }
                    other => panic!("status {other}: {json}"),
                }
            }
        });
    }
    let (mut ok, mut shed) = (0, 0);
    while let Some(result) = tasks.join_next().await {
        shed += result.expect("task");
        ok += 1;
    }
    let peak = service.peak_rss_kib();
    println!(
        "slow readers: {ok} × 200, {shed} × 503; RSS baseline {baseline} KiB, peak {peak} KiB, budget {budget_kib} KiB"
    );
    assert_eq!(ok, 64);
    // Allocator slack: freed bodies are not all returned to the system at once.
    let slack_kib = 48 * 1024;
    assert!(
        peak <= baseline + budget_kib + slack_kib,
        "peak RSS {peak} KiB over baseline {baseline} + budget {budget_kib} + slack {slack_kib} KiB"
    );
}

/// Memory after floods: bounded above the baseline by what the allocator keeps
/// of the floods' peaks (jemalloc returns dirty pages over seconds, not within
/// the 300 ms waited here), and no growth beyond that from flood to flood
/// (nothing leaks).
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn memory_returns_to_its_level_after_each_flood() {
    let service = Service::start(&["--max-concurrent-solves", "2", "--max-queued-solves", "8"]);
    let client = reqwest::Client::new();
    let baseline = service.rss_kib();
    let mut after = Vec::new();
    for _ in 0..4 {
        let mut tasks = tokio::task::JoinSet::new();
        for _ in 0..256 {
            let (client, base) = (client.clone(), service.base.clone());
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
        after.push(service.rss_kib());
    }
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
