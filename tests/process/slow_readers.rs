//! Clients that read a large response slowly, or stop reading it: a slow but
//! steady reader gets the whole body however long it takes (the idle timeout
//! is about time between requests, not during one), a reader that stops is
//! cut after the write timeout and its share of the response budget returns.

use crate::support::Service;
use std::net::SocketAddr;
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// 100 000 samples of the three-wave envelope: about 25 MB of JSON.
const LARGE: &str = r#"{"state": {"invariants": {"n": 1, "j": 0.3, "h": 0.05}}, "periods": 100, "samples": 100000}"#;

async fn send_large(addr: SocketAddr) -> TcpStream {
    let mut stream = TcpStream::connect(addr).await.expect("connect");
    let request = format!(
        "POST /trajectory HTTP/1.1\r\nhost: {addr}\r\nconnection: close\r\ncontent-type: application/json\r\ncontent-length: {}\r\n\r\n{LARGE}",
        LARGE.len()
    );
    stream.write_all(request.as_bytes()).await.expect("send");
    stream
}

/// Read to the end (or an error), pausing `pause` after each 64 KiB.
async fn read_all(stream: &mut TcpStream, pause: Duration) -> Vec<u8> {
    let mut reply = Vec::new();
    let mut buffer = vec![0u8; 64 * 1024];
    while let Ok(read) = stream.read(&mut buffer).await {
        if read == 0 {
            break;
        }
        reply.extend_from_slice(&buffer[..read]);
        tokio::time::sleep(pause).await;
    }
    reply
}

/// The status and the body of a complete response, or `None`.
fn parse(reply: &[u8]) -> Option<(u16, &[u8])> {
    let split = reply.windows(4).position(|w| w == b"\r\n\r\n")?;
    let head = std::str::from_utf8(&reply[..split]).ok()?.to_lowercase();
    let status = head.split_whitespace().nth(1)?.parse().ok()?;
    let length: usize = head
        .lines()
        .find_map(|l| l.strip_prefix("content-length:"))?
        .trim()
        .parse()
        .ok()?;
    let body = &reply[split + 4..];
    (body.len() == length).then_some((status, body))
}

/// 25 MB read over about 3 s by a client of a service whose idle timeout is
/// 1 s: the whole body arrives (it used to be cut once hyper had taken the
/// body's last frame and the connection counted as idle).
#[tokio::test]
async fn a_slow_steady_reader_gets_the_whole_body_past_the_idle_timeout() {
    let service = Service::start(&[
        "--log",
        "warn",
        "--idle-timeout-ms",
        "1000",
        "--header-read-timeout-ms",
        "1000",
    ]);
    let mut stream = send_large(service.addr).await;
    let started = Instant::now();
    let reply = read_all(&mut stream, Duration::from_millis(8)).await;
    let elapsed = started.elapsed();
    let (status, body) = parse(&reply).unwrap_or_else(|| {
        panic!(
            "incomplete response: {} bytes after {elapsed:?}",
            reply.len()
        )
    });
    assert_eq!(status, 200);
    let json: serde_json::Value = serde_json::from_slice(body).expect("JSON");
    assert_eq!(json["samples"], 100_000);
    assert!(
        elapsed > Duration::from_millis(1500),
        "read in {elapsed:?}: not slower than the idle timeout, the test tests nothing"
    );
}

/// A client that requests 25 MB and reads none of it is cut after the write
/// timeout (1 s here), and the budget its body held is free again: a second
/// large request is refused while the first holds the budget and served after.
#[tokio::test]
async fn a_reader_that_stops_is_cut_at_the_write_timeout_and_frees_the_budget() {
    let service = Service::start(&[
        "--log",
        "warn",
        "--write-timeout-ms",
        "1000",
        "--response-budget-bytes",
        "67108864",
    ]);
    let mut stalled = send_large(service.addr).await;
    // Let the server compute and start writing into the socket buffers.
    tokio::time::sleep(Duration::from_millis(500)).await;
    let mut second = send_large(service.addr).await;
    let refused = read_all(&mut second, Duration::ZERO).await;
    assert_eq!(
        parse(&refused).map(|(status, _)| status),
        Some(503),
        "the stalled body should hold the budget"
    );
    tokio::time::sleep(Duration::from_millis(2500)).await;
    let started = Instant::now();
    let cut = tokio::time::timeout(
        Duration::from_secs(10),
        read_all(&mut stalled, Duration::ZERO),
    )
    .await
    .expect("the stalled connection is closed");
    assert!(
        parse(&cut).is_none(),
        "the stalled client got the whole body ({} bytes) instead of being cut",
        cut.len()
    );
    assert!(started.elapsed() < Duration::from_secs(10));
    let mut third = send_large(service.addr).await;
    let served = read_all(&mut third, Duration::ZERO).await;
    assert_eq!(parse(&served).map(|(status, _)| status), Some(200));
}
