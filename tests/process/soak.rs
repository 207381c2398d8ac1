//! Memory independent of the number of requests served: a million cheap
//! requests over kept-alive connections, with nobody scraping `/metrics`,
//! leave the resident set where the first half million left it. (Latency
//! samples that were drained only by a scrape once grew it by ~20 bytes a
//! request.)

use crate::support::Service;
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

const REQUESTS: usize = 1_000_000;
const CONNECTIONS: usize = 16;
/// Requests written at once on a connection before their answers are read.
const DEPTH: usize = 32;
/// A stalled server fails the test instead of hanging it.
const STALL: Duration = Duration::from_secs(30);
/// Growth of the resident set over the second half allowed for allocator
/// noise; the leak this test guards against grew it by ~10 MB there.
const GROWTH_LIMIT_KIB: u64 = 5 * 1024;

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
async fn a_million_requests_without_a_scrape_do_not_grow_memory() {
    let service = Service::start(&["--log", "warn"]);
    let at_start = service.rss_kib();
    let started = Instant::now();
    let first = serve(service.addr, REQUESTS / 2).await;
    let after_first_half = service.rss_kib();
    let second = serve(service.addr, REQUESTS - REQUESTS / 2).await;
    let after_second_half = service.rss_kib();
    println!(
        "soak: {} requests in {:.1?}; RSS at start {at_start} KiB, after {first} {after_first_half} KiB, after {} {after_second_half} KiB",
        first + second,
        started.elapsed(),
        first + second,
    );
    assert_eq!(first + second, REQUESTS);
    assert!(after_first_half > 0, "no VmRSS for the service");
    let growth = after_second_half.saturating_sub(after_first_half);
    assert!(
        growth < GROWTH_LIMIT_KIB,
        "RSS grew by {growth} KiB over the second half million requests ({after_first_half} → {after_second_half} KiB)"
    );
}
