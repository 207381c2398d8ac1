//! Memory independent of the number of requests served: cheap requests over
//! kept-alive connections, with nobody scraping `/metrics`, leave the
//! resident set where a warm-up left it. (Latency samples that were drained
//! only by a scrape once grew it by ~20 bytes a request.) The limit is set
//! in bytes a request, so that fewer requests prove the same: CI serves
//! 100 000 to warm up and 300 000 measured, in three rounds;
//! `SPRING_SOAK_REQUESTS` sets the measured count (the million the test once
//! served: 900000), and `scripts/soak.sh` is the long mixed soak.

use crate::support::Service;
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// Requests served before the resident set is taken as the baseline: the
/// allocator's arenas, the connections' buffers and the metrics' histograms
/// reach their size.
const WARM_UP: usize = 100_000;
/// Requests measured, in [`ROUNDS`] rounds (the resident set after each is
/// printed), unless `SPRING_SOAK_REQUESTS` says otherwise.
const MEASURED: usize = 300_000;
const ROUNDS: usize = 3;
/// Growth allowed per measured request: half the ~20 bytes the leak this
/// test guards against cost, so that leak fails at any count.
const GROWTH_LIMIT_BYTES_PER_REQUEST: u64 = 10;
/// Growth allowed on top for allocator noise at any count.
const NOISE_KIB: u64 = 1024;
const CONNECTIONS: usize = 16;
/// Requests written at once on a connection before their answers are read.
const DEPTH: usize = 32;
/// A stalled server fails the test instead of hanging it.
const STALL: Duration = Duration::from_secs(30);

const PATH: &str = "/envelope?n=1&j=0.3&h=0.05";

/// The end of the head of the response at the start of `buffer` and the
/// length of its body, once the head is complete; the status must be 200.
fn parse_head(buffer: &[u8]) -> Result<Option<(usize, usize)>, String> {
    let Some(end) = buffer.windows(4).position(|w| w == b"\r\n\r\n") else {
        return Ok(None);
    };
    let head = String::from_utf8_lossy(&buffer[..end]).to_ascii_lowercase();
    let status = head.split_whitespace().nth(1).unwrap_or("");
    if status != "200" {
        return Err(format!("status {status}: {head}"));
    }
    let length = head
        .lines()
        .find_map(|line| line.strip_prefix("content-length:"))
        .and_then(|value| value.trim().parse::<usize>().ok())
        .ok_or_else(|| format!("no content-length: {head}"))?;
    Ok(Some((end + 4, length)))
}

/// `count` requests on one kept-alive connection, pipelined [`DEPTH`] at a
/// time; returns how many were answered 200 with a whole body.
async fn serve_on_one_connection(
    addr: std::net::SocketAddr,
    count: usize,
) -> Result<usize, String> {
    let mut stream = TcpStream::connect(addr)
        .await
        .map_err(|e| format!("connect: {e}"))?;
    stream
        .set_nodelay(true)
        .map_err(|e| format!("nodelay: {e}"))?;
    let request = format!("GET {PATH} HTTP/1.1\r\nhost: {addr}\r\n\r\n");
    let batch = request.repeat(DEPTH);
    let mut buffer: Vec<u8> = Vec::with_capacity(64 * 1024);
    let mut chunk = vec![0u8; 64 * 1024];
    let mut answered = 0;
    while answered < count {
        let depth = DEPTH.min(count - answered);
        stream
            .write_all(&batch.as_bytes()[..request.len() * depth])
            .await
            .map_err(|e| format!("send: {e}"))?;
        let mut pending = depth;
        let mut start = 0;
        while pending > 0 {
            if let Some((head, length)) = parse_head(&buffer[start..])? {
                if buffer.len() - start >= head + length {
                    start += head + length;
                    pending -= 1;
                    answered += 1;
                    continue;
                }
            }
            let read = tokio::time::timeout(STALL, stream.read(&mut chunk))
                .await
                .map_err(|_| format!("no byte for {STALL:?} after {answered} answers"))?
                .map_err(|e| format!("read: {e}"))?;
            if read == 0 {
                return Err(format!("connection closed after {answered} answers"));
            }
            buffer.extend_from_slice(&chunk[..read]);
        }
        buffer.drain(..start);
    }
    Ok(answered)
}

/// `count` requests spread over [`CONNECTIONS`] connections.
async fn serve(addr: std::net::SocketAddr, count: usize) -> usize {
    let mut tasks = tokio::task::JoinSet::new();
    for c in 0..CONNECTIONS {
        let share = count / CONNECTIONS + usize::from(c < count % CONNECTIONS);
        tasks.spawn(serve_on_one_connection(addr, share));
    }
    let mut answered = 0;
    while let Some(result) = tasks.join_next().await {
        match result.expect("client task") {
            Ok(n) => answered += n,
            Err(failure) => panic!("{failure}"),
        }
    }
    answered
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn requests_without_a_scrape_do_not_grow_memory() {
    let measured: usize = std::env::var("SPRING_SOAK_REQUESTS")
        .map(|v| v.parse().expect("SPRING_SOAK_REQUESTS: a count"))
        .unwrap_or(MEASURED);
    let service = Service::start(&["--log", "warn"]);
    let at_start = service.rss_kib();
    let started = Instant::now();
    assert_eq!(serve(service.addr, WARM_UP).await, WARM_UP);
    let baseline = service.rss_kib();
    assert!(baseline > 0, "no VmRSS for the service");
    let mut rounds = Vec::with_capacity(ROUNDS);
    for round in 0..ROUNDS {
        let share = measured / ROUNDS + usize::from(round < measured % ROUNDS);
        assert_eq!(serve(service.addr, share).await, share);
        rounds.push(service.rss_kib());
    }
    let end = *rounds.last().expect("rounds");
    println!(
        "soak: {} requests in {:.1?}; RSS at start {at_start} KiB, after {WARM_UP} (warm-up) {baseline} KiB, after each round of {} {rounds:?} KiB",
        WARM_UP + measured,
        started.elapsed(),
        measured / ROUNDS,
    );
    let growth = end.saturating_sub(baseline);
    let limit = NOISE_KIB + measured as u64 * GROWTH_LIMIT_BYTES_PER_REQUEST / 1024;
    assert!(
        growth < limit,
        "RSS grew by {growth} KiB over {measured} requests after the warm-up ({baseline} → {end} KiB; limit {limit} KiB)"
    );
}
