//! Slow and idle clients against the binary: a flood of connections that
//! trickle their request head is closed at the header read timeout while
//! `/healthz` stays fast; a head that stops halfway gets a `408` before the
//! close, a connection that sends nothing gets none; past the connection cap
//! a new connection takes the place of the one idle longest, or a probe
//! place, or is refused at once; a
//! kept-alive connection with no request is closed at the idle timeout, not
//! before.
//!
//! The settings go through the `SPRING_*` environment twins of the flags.

use crate::support::Service;
use std::io::{Read, Write};
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// Raise this process's soft limit of open files to its hard limit (the
/// service, a child, inherits it): the floods need more than the usual 1024.
fn raise_fd_limit(needed: u64) {
    let mut limit = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit/setrlimit only read and write the struct passed.
    unsafe {
        assert_eq!(libc::getrlimit(libc::RLIMIT_NOFILE, &mut limit), 0);
        limit.rlim_cur = limit.rlim_max;
        assert_eq!(libc::setrlimit(libc::RLIMIT_NOFILE, &limit), 0);
    }
    assert!(
        limit.rlim_cur >= needed,
        "RLIMIT_NOFILE hard limit {} < {needed}: cannot run this test",
        limit.rlim_cur
    );
}

/// `GET /healthz` on a fresh connection (blocking, `Connection: close`):
/// the status line and how long it took.
fn probe_healthz(addr: SocketAddr) -> (String, Duration) {
    let started = Instant::now();
    let mut stream = std::net::TcpStream::connect(addr).expect("connect for the probe");
    stream
        .set_read_timeout(Some(Duration::from_secs(5)))
        .expect("timeout");
    stream
        .write_all(b"GET /healthz HTTP/1.1\r\nHost: probe\r\nConnection: close\r\n\r\n")
        .expect("probe request");
    let mut reply = Vec::new();
    let _ = stream.read_to_end(&mut reply);
    let elapsed = started.elapsed();
    let text = String::from_utf8_lossy(&reply);
    (text.lines().next().unwrap_or("").to_owned(), elapsed)
}

/// Read one response (head and `content-length` body) from a kept-alive
/// connection: its full text, or `None` if the connection closed first.
async fn read_response(stream: &mut TcpStream) -> Option<String> {
    let mut buf = Vec::new();
    let mut chunk = [0u8; 4096];
    loop {
        if let Some(end) = buf.windows(4).position(|w| w == b"\r\n\r\n") {
            let head = String::from_utf8_lossy(&buf[..end]).to_lowercase();
            let length: usize = head
                .lines()
                .find_map(|l| l.strip_prefix("content-length:"))
                .and_then(|v| v.trim().parse().ok())
                .unwrap_or(0);
            if buf.len() >= end + 4 + length {
                return Some(String::from_utf8_lossy(&buf).into_owned());
            }
        }
        match stream.read(&mut chunk).await {
            Ok(0) | Err(_) => return None,
            Ok(n) => buf.extend_from_slice(&chunk[..n]),
        }
    }
}

/// A kept-alive connection that has had one `GET /healthz` answered 200.
async fn good_connection(addr: SocketAddr) -> TcpStream {
    let mut stream = TcpStream::connect(addr).await.expect("connect");
    assert!(healthz_again(&mut stream).await, "first request");
    stream
}

/// One more `GET /healthz` on a kept-alive connection; true if answered 200.
async fn healthz_again(stream: &mut TcpStream) -> bool {
    if stream
        .write_all(b"GET /healthz HTTP/1.1\r\nHost: keep\r\n\r\n")
        .await
        .is_err()
    {
        return false;
    }
    match tokio::time::timeout(Duration::from_secs(5), read_response(stream)).await {
        Ok(Some(reply)) => reply.starts_with("HTTP/1.1 200"),
        _ => false,
    }
}

/// 2 000 connections each send a partial request line, then one header
/// line about every second. With a 2 s header read timeout the service closes
/// every one of them within 2 s + 1.5 s of its connect, and a fresh
/// `GET /healthz` is answered in under 100 ms throughout.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn trickling_heads_are_closed_at_the_header_timeout_and_health_stays_fast() {
    const CONNECTIONS: usize = 2_000;
    let header_timeout = Duration::from_millis(2_000);
    let margin = Duration::from_millis(1_500);
    raise_fd_limit(CONNECTIONS as u64 + 200);
    let service = Service::start_with_env(
        &[],
        &[
            ("SPRING_HEADER_READ_TIMEOUT_MS", "2000"),
            // The cap is not what this test is about: room for all of them.
            ("SPRING_MAX_CONNECTIONS", "4000"),
        ],
    );
    let addr = service.addr;

    let done = Arc::new(AtomicBool::new(false));
    let prober = {
        let done = done.clone();
        std::thread::spawn(move || {
            let mut latencies = Vec::new();
            while !done.load(Ordering::Acquire) {
                let (status, elapsed) = probe_healthz(addr);
                assert_eq!(status, "HTTP/1.1 200 OK", "healthz during the flood");
                latencies.push(elapsed);
                std::thread::sleep(Duration::from_millis(50));
            }
            latencies
        })
    };

    // How long until the service closed each connection (None: still open
    // when the test stopped waiting).
    let give_up = header_timeout + Duration::from_secs(6);
    let mut tasks = Vec::with_capacity(CONNECTIONS);
    for i in 0..CONNECTIONS {
        let mut stream = TcpStream::connect(addr).await.expect("connect");
        let connected = Instant::now();
        tasks.push(tokio::spawn(async move {
            if stream.write_all(b"GET /healthz HTT").await.is_err() {
                return Some(connected.elapsed());
            }
            // Spread the trickle: 0.8 s to 1.2 s between lines.
            let pause = Duration::from_millis(800 + (i % 400) as u64);
            let mut line = 0;
            let mut buf = [0u8; 256];
            while connected.elapsed() < give_up {
                tokio::select! {
                    read = stream.read(&mut buf) => match read {
                        Ok(0) | Err(_) => return Some(connected.elapsed()),
                        // Anything the service says (a 408) is fine; wait for the close.
                        Ok(_) => {}
                    },
                    _ = tokio::time::sleep(pause) => {
                        line += 1;
                        let header = format!("\r\nX-Trickle-{line}: 1");
                        if stream.write_all(header.as_bytes()).await.is_err() {
                            return Some(connected.elapsed());
                        }
                    }
                }
            }
            None
        }));
    }
    let mut closed_after = Vec::with_capacity(CONNECTIONS);
    for task in tasks {
        closed_after.push(task.await.expect("trickle task"));
    }
    done.store(true, Ordering::Release);
    let latencies = prober.join().expect("prober");

    let still_open = closed_after.iter().filter(|c| c.is_none()).count();
    let slowest_close = closed_after.iter().flatten().max().copied();
    let slowest_probe = latencies.iter().max().copied().unwrap_or_default();
    eprintln!(
        "{CONNECTIONS} trickling connections: {still_open} still open after {give_up:?}, \
         slowest close {slowest_close:?}; {} healthz probes, slowest {slowest_probe:?}",
        latencies.len()
    );
    assert_eq!(still_open, 0, "connections held open past {give_up:?}");
    let late = closed_after
        .iter()
        .flatten()
        .filter(|c| **c > header_timeout + margin)
        .count();
    assert_eq!(
        late, 0,
        "connections closed later than the header timeout + {margin:?} (slowest {slowest_close:?})"
    );
    assert!(latencies.len() >= 10, "too few probes: {}", latencies.len());
    assert!(
        slowest_probe < Duration::from_millis(100),
        "slowest healthz during the flood: {slowest_probe:?}"
    );
}

/// With `--max-connections 50`: 10 kept-alive connections idle after one
/// request each, then 200 more that send nothing. Each of the first 10 past
/// the cap takes the place of an idle one (closed, oldest first), 4 more
/// get the probe places, and the rest are refused within 500 ms (closed, or
/// a 503 `overloaded` with `Retry-After`): 54 flood connections held, the
/// idle ones closed. A fresh probe is answered once the flood is gone.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn past_the_connection_cap_idle_connections_make_room_then_new_ones_are_refused() {
    raise_fd_limit(600);
    let service = Service::start_with_env(
        &[],
        &[
            ("SPRING_MAX_CONNECTIONS", "50"),
            ("SPRING_HEADER_READ_TIMEOUT_MS", "30000"),
        ],
    );
    let addr = service.addr;
    let mut idle = Vec::new();
    for _ in 0..10 {
        idle.push(good_connection(addr).await);
    }

    // Connect all 200 first, then see what each gets within 500 ms.
    let mut attempts = Vec::new();
    for _ in 0..200 {
        let started = Instant::now();
        let stream = TcpStream::connect(addr).await.expect("connect");
        attempts.push(tokio::spawn(async move {
            let mut stream = stream;
            let mut reply = Vec::new();
            let outcome =
                tokio::time::timeout(Duration::from_millis(500), stream.read_to_end(&mut reply))
                    .await;
            let refused_after = outcome.is_ok().then(|| started.elapsed());
            (stream, refused_after, reply)
        }));
    }
    let mut flood = Vec::new();
    let mut held = 0;
    let mut slowest_refusal = Duration::ZERO;
    for attempt in attempts {
        let (stream, refused_after, reply) = attempt.await.expect("flood task");
        match refused_after {
            None => held += 1,
            Some(after) => {
                slowest_refusal = slowest_refusal.max(after);
                if !reply.is_empty() {
                    let text = String::from_utf8_lossy(&reply);
                    assert!(text.starts_with("HTTP/1.1 503"), "refusal: {text}");
                    assert!(
                        text.to_lowercase().contains("\r\nretry-after: 1\r\n"),
                        "{text}"
                    );
                    assert!(text.contains(r#""code":"overloaded""#), "{text}");
                }
            }
        }
        flood.push(stream);
    }
    eprintln!(
        "cap 50, 10 idle + 200 flood: {held} held, {} refused, slowest refusal {slowest_refusal:?}",
        200 - held
    );
    assert_eq!(
        held,
        40 + 10 + 4,
        "the 40 free places, the 10 idle ones' and the 4 probe places"
    );
    for (i, stream) in idle.iter_mut().enumerate() {
        assert!(
            !healthz_again(stream).await,
            "idle connection {i} kept its place past the cap"
        );
    }
    drop(flood);
    // The service notices the closed flood connections and frees their places.
    let started = Instant::now();
    loop {
        let (status, _) = probe_healthz(addr);
        if status == "HTTP/1.1 200 OK" {
            break;
        }
        assert!(
            started.elapsed() < Duration::from_secs(3),
            "fresh connections after the flood: {status:?}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// With `--max-connections 20` all taken by connections that send nothing
/// (none idle): a probe on a new connection is answered on a probe place,
/// `/healthz` 200 and `/readyz` 200, while any other request there is a 503
/// `overloaded` with `Connection: close`.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_full_house_still_answers_the_probes() {
    let service = Service::start_with_env(
        &[],
        &[
            ("SPRING_MAX_CONNECTIONS", "20"),
            ("SPRING_HEADER_READ_TIMEOUT_MS", "30000"),
        ],
    );
    let addr = service.addr;
    let mut silent = Vec::new();
    for _ in 0..20 {
        silent.push(TcpStream::connect(addr).await.expect("connect"));
    }
    // Let the accept loop take them all.
    tokio::time::sleep(Duration::from_millis(300)).await;
    for path in ["/healthz", "/readyz"] {
        let reply = get_once(addr, path).await;
        assert!(reply.starts_with("HTTP/1.1 200"), "{path}: {reply}");
    }
    let reply = get_once(addr, "/envelope?n=1&j=0.3&h=0.05").await;
    assert!(reply.starts_with("HTTP/1.1 503"), "{reply}");
    assert!(
        reply.to_lowercase().contains("\r\nconnection: close\r\n"),
        "{reply}"
    );
    assert!(reply.contains(r#""code":"overloaded""#), "{reply}");
    drop(silent);
}

/// `GET path` on a new connection: the whole answer as text.
async fn get_once(addr: SocketAddr, path: &str) -> String {
    let mut stream = TcpStream::connect(addr).await.expect("connect");
    stream
        .write_all(
            format!("GET {path} HTTP/1.1\r\nHost: probe\r\nConnection: close\r\n\r\n").as_bytes(),
        )
        .await
        .expect("send");
    let mut reply = Vec::new();
    let _ = tokio::time::timeout(Duration::from_secs(5), stream.read_to_end(&mut reply)).await;
    String::from_utf8_lossy(&reply).into_owned()
}

/// A kept-alive connection that had one request answered and then says
/// nothing is closed at the idle timeout (3 s) — not at the shorter header
/// read timeout (1 s), which is for a request head once it has begun.
#[tokio::test]
async fn an_idle_kept_alive_connection_is_closed_at_the_idle_timeout() {
    let service = Service::start_with_env(
        &[],
        &[
            ("SPRING_HEADER_READ_TIMEOUT_MS", "1000"),
            ("SPRING_IDLE_TIMEOUT_MS", "3000"),
        ],
    );
    let mut stream = good_connection(service.addr).await;
    let idle_from = Instant::now();
    let mut buf = [0u8; 64];
    let early = tokio::time::timeout(Duration::from_millis(2_000), stream.read(&mut buf)).await;
    assert!(
        early.is_err(),
        "closed or answered after {:?} of idleness: {early:?}",
        idle_from.elapsed()
    );
    let late = tokio::time::timeout(Duration::from_millis(2_500), stream.read(&mut buf)).await;
    let idle_for = idle_from.elapsed();
    eprintln!("idle kept-alive connection: {late:?} after {idle_for:?}");
    assert!(
        matches!(late, Ok(Ok(0)) | Ok(Err(_))),
        "not closed after {idle_for:?} of idleness: {late:?}"
    );
    assert!(idle_for >= Duration::from_millis(2_900), "{idle_for:?}");
}

/// Everything the service sends on `stream` until it closes it (a safety
/// net of 20 s against a hang, far past the timeouts of these tests).
async fn read_until_closed(stream: &mut TcpStream) -> String {
    let mut reply = Vec::new();
    let read = tokio::time::timeout(Duration::from_secs(20), stream.read_to_end(&mut reply)).await;
    assert!(
        read.is_ok(),
        "still open: {:?}",
        String::from_utf8_lossy(&reply)
    );
    String::from_utf8_lossy(&reply).into_owned()
}

/// The `408` of a head that timed out: its status line, `Connection: close`,
/// and the JSON error body `timeout` with no field.
fn assert_head_timeout_answer(reply: &str) {
    assert!(
        reply.starts_with("HTTP/1.1 408 Request Timeout\r\n"),
        "{reply:?}"
    );
    let (head, body) = reply.split_once("\r\n\r\n").expect("a head and a body");
    let head = head.to_lowercase();
    assert!(head.contains("\r\nconnection: close"), "{head}");
    assert!(
        head.contains("\r\ncontent-type: application/json"),
        "{head}"
    );
    let length = head
        .lines()
        .find_map(|l| l.strip_prefix("content-length:"))
        .and_then(|v| v.trim().parse::<usize>().ok());
    assert_eq!(length, Some(body.len()), "{reply:?}");
    let json: serde_json::Value = serde_json::from_str(body).expect("a JSON body");
    assert_eq!(json["error"]["code"], "timeout", "{json}");
    assert!(json["error"]["field"].is_null(), "{json}");
    assert!(json["error"]["message"].is_string(), "{json}");
}

/// A new connection that sends part of a request head and then nothing gets
/// a `408 Request Timeout` (`timeout`, `Connection: close`) at the header
/// read timeout, then the service closes it.
#[tokio::test]
async fn a_partial_head_gets_a_408_then_the_connection_closes() {
    let service = Service::start_with_env(&[], &[("SPRING_HEADER_READ_TIMEOUT_MS", "1000")]);
    let mut stream = TcpStream::connect(service.addr).await.expect("connect");
    stream
        .write_all(b"GET /healthz HTTP/1.1\r\nHost: slow\r\n")
        .await
        .expect("part of a head");
    let reply = read_until_closed(&mut stream).await;
    assert_head_timeout_answer(&reply);
}

/// On a kept-alive connection, a second request whose head stops halfway
/// gets the `408` too (the first was answered 200 on the same connection).
#[tokio::test]
async fn a_partial_second_head_on_a_kept_alive_connection_gets_a_408() {
    let service = Service::start_with_env(
        &[],
        &[
            ("SPRING_HEADER_READ_TIMEOUT_MS", "1000"),
            ("SPRING_IDLE_TIMEOUT_MS", "30000"),
        ],
    );
    let mut stream = good_connection(service.addr).await;
    stream
        .write_all(b"GET /envelope?n=1&j=0.3")
        .await
        .expect("part of a second head");
    let reply = read_until_closed(&mut stream).await;
    assert_head_timeout_answer(&reply);
}

/// A connection that sends nothing at all is closed at the header read
/// timeout without a word: the client may be about to send its first
/// request, and would take an unsolicited 408 for its answer.
#[tokio::test]
async fn a_connection_that_sends_nothing_is_closed_without_a_408() {
    let service = Service::start_with_env(&[], &[("SPRING_HEADER_READ_TIMEOUT_MS", "1000")]);
    let mut stream = TcpStream::connect(service.addr).await.expect("connect");
    let reply = read_until_closed(&mut stream).await;
    assert_eq!(reply, "", "an answer to no request");
}

/// A body that stops arriving: at the request time limit the client gets a
/// `408` `timeout` (its delay, not the service's) and the connection closes,
/// as nothing tells where the rest of the body would have begun.
#[tokio::test]
async fn a_body_that_stops_arriving_gets_a_408_and_the_connection_closes() {
    let service = Service::start_with_env(&[], &[("SPRING_REQUEST_TIMEOUT_MS", "1000")]);
    let mut stream = TcpStream::connect(service.addr).await.expect("connect");
    let started = Instant::now();
    stream
        .write_all(
            b"POST /envelopes HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: 4096\r\n\r\n{\"n\": [1,",
        )
        .await
        .expect("send");
    let reply = read_until_closed(&mut stream).await;
    let waited = started.elapsed();
    eprintln!("stalled body: answered and closed after {waited:?}");
    assert!(
        reply.starts_with("HTTP/1.1 408 Request Timeout\r\n"),
        "{reply:?}"
    );
    let (head, body) = reply.split_once("\r\n\r\n").expect("a head and a body");
    assert!(
        head.to_lowercase().contains("\r\nconnection: close"),
        "{head}"
    );
    assert!(body.contains(r#""code":"timeout""#), "{body}");
    assert!(waited >= Duration::from_millis(900), "{waited:?}");
}
