//! Draining after SIGTERM: `/readyz` answers 503 `draining` (with
//! `Retry-After`) at once while the listener still accepts and serves for the
//! shutdown delay; then new connections are refused, the request in flight
//! completes and the process exits 0.

use crate::support::Service;
use std::time::{Duration, Instant};

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_turns_readiness_off_serves_for_the_delay_then_drains() {
    let delay = Duration::from_millis(2_000);
    let mut service = Service::start_with_env(
        &["--enable-fault-routes"],
        &[("SPRING_SHUTDOWN_DELAY_MS", "2000")],
    );
    let base = service.base.clone();
    // No connection reuse: every request below comes on a new connection.
    let client = reqwest::Client::builder()
        .pool_max_idle_per_host(0)
        .timeout(Duration::from_secs(10))
        .build()
        .expect("client");
    let ready = client.get(format!("{base}/readyz")).send().await;
    assert_eq!(ready.expect("readyz").status(), 200, "ready before SIGTERM");

    let slow = {
        let (client, base) = (client.clone(), base.clone());
        tokio::spawn(async move {
            let reply = client
                .get(format!("{base}/_fault/sleep?ms=4000"))
                .send()
                .await
                .expect("the slow request");
            let status = reply.status();
            (status, reply.text().await.unwrap_or_default())
        })
    };
    tokio::time::sleep(Duration::from_millis(300)).await;
    let signalled = Instant::now();
    service.terminate();
    tokio::time::sleep(Duration::from_millis(200)).await;

    for at in ["at once", "later in the delay"] {
        let ready = client
            .get(format!("{base}/readyz"))
            .send()
            .await
            .unwrap_or_else(|e| panic!("readyz {at} after SIGTERM: {e}"));
        assert_eq!(ready.status(), 503, "readyz {at} after SIGTERM");
        let retry_after = ready
            .headers()
            .get(reqwest::header::RETRY_AFTER)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.parse::<u32>().ok());
        assert!(
            retry_after.is_some_and(|s| s >= 1),
            "Retry-After of readyz {at} after SIGTERM: {:?}",
            ready.headers().get(reqwest::header::RETRY_AFTER)
        );
        let body: serde_json::Value = ready.json().await.expect("JSON body");
        assert_eq!(body["error"]["code"], "draining", "{body}");
        assert!(body["error"]["field"].is_null(), "{body}");
        assert!(body["error"]["message"].is_string(), "{body}");
        let health = client
            .get(format!("{base}/healthz"))
            .send()
            .await
            .unwrap_or_else(|e| panic!("healthz {at} after SIGTERM: {e}"));
        assert_eq!(health.status(), 200, "healthz {at} after SIGTERM");
        tokio::time::sleep(Duration::from_millis(1_200)).await;
    }

    let after_delay = delay + Duration::from_millis(500);
    tokio::time::sleep(after_delay.saturating_sub(signalled.elapsed())).await;
    assert!(
        service.child.try_wait().expect("wait").is_none(),
        "exited before the request in flight finished"
    );
    assert!(
        std::net::TcpStream::connect(service.addr).is_err(),
        "a new connection was accepted {:?} after SIGTERM (delay {delay:?})",
        signalled.elapsed()
    );

    let (status, text) = slow.await.expect("slow task");
    assert_eq!(status, 200, "the request in flight: {text}");
    assert_eq!(text, "slept 4000 ms\n");
    let exit = service.wait_exit(Duration::from_secs(10));
    assert!(exit.success(), "exit status {exit:?}");
}

/// SIGTERM during a slow request (the fault route `/_fault/sleep`): the
/// request finishes, then the process exits 0 within the grace period.
#[tokio::test]
async fn sigterm_lets_a_slow_request_finish_and_exits_zero() {
    let mut service = Service::start(&["--enable-fault-routes", "--shutdown-grace-ms", "10000"]);
    let slow = {
        let base = service.base.clone();
        tokio::spawn(async move {
            let reply = reqwest::get(format!("{base}/_fault/sleep?ms=1500"))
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
    service.terminate();
    let (status, text) = slow.await.expect("slow request");
    assert_eq!(status, 200, "the in-flight request was cut: {text}");
    assert_eq!(text.trim(), "slept 1500 ms");
    // Every task of this runtime has finished: waiting here blocks nothing.
    let exit = service.wait_exit(Duration::from_secs(10));
    assert!(exit.success(), "exit status {exit:?}");
    assert!(
        started.elapsed() >= Duration::from_millis(1_000),
        "exited before the request finished"
    );
}

/// One `GET /healthz` on a kept-alive connection: the answer's head
/// (lower-cased), after its `content-length` body has been read.
async fn healthz_on(stream: &mut tokio::net::TcpStream) -> String {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    stream
        .write_all(b"GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n")
        .await
        .expect("send");
    let mut received = Vec::new();
    let mut buf = [0u8; 1024];
    loop {
        let read = tokio::time::timeout(Duration::from_secs(5), stream.read(&mut buf))
            .await
            .expect("an answer within 5 s")
            .expect("read");
        assert!(
            read > 0,
            "closed before an answer: {:?}",
            String::from_utf8_lossy(&received)
        );
        received.extend_from_slice(&buf[..read]);
        let text = String::from_utf8_lossy(&received).to_lowercase();
        if let Some((head, body)) = text.split_once("\r\n\r\n") {
            let length: usize = head
                .lines()
                .find_map(|l| l.strip_prefix("content-length: "))
                .and_then(|v| v.trim().parse().ok())
                .expect("a content-length");
            if body.len() >= length {
                return head.to_owned();
            }
        }
    }
}

/// A kept-alive connection: answered without `Connection: close` before
/// SIGTERM; in the drain delay its next answer says `Connection: close` and
/// the service closes it, so the client's next request goes on a new
/// connection (to another pod) instead of racing the close.
#[tokio::test]
async fn in_the_drain_delay_a_kept_alive_connection_is_closed_after_its_answer() {
    use tokio::io::AsyncReadExt;
    let mut service = Service::start_with_env(&[], &[("SPRING_SHUTDOWN_DELAY_MS", "3000")]);
    let mut stream = tokio::net::TcpStream::connect(service.addr)
        .await
        .expect("connect");
    let before = healthz_on(&mut stream).await;
    assert!(before.starts_with("http/1.1 200"), "{before}");
    assert!(!before.contains("\r\nconnection: close"), "{before}");
    service.terminate();
    tokio::time::sleep(Duration::from_millis(300)).await;
    let during = healthz_on(&mut stream).await;
    assert!(during.starts_with("http/1.1 200"), "{during}");
    assert!(during.contains("\r\nconnection: close"), "{during}");
    let mut rest = Vec::new();
    let closed = tokio::time::timeout(Duration::from_secs(2), stream.read_to_end(&mut rest)).await;
    assert!(
        matches!(closed, Ok(Ok(0))),
        "not closed after its answer in the drain delay: {closed:?}"
    );
    let exit = service.wait_exit(Duration::from_secs(10));
    assert!(exit.success(), "exit status {exit:?}");
}
