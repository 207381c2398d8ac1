//! Logging never stops the service: with its stdout and stderr on pipes that
//! nothing reads (a stalled log collector) and request logging at the default
//! `info`, the service answers 10 000 requests, drops the log lines it cannot
//! write (and counts them in `/metrics`), and exits 0 on SIGTERM.

use crate::support::Service;
use std::time::Duration;

/// A hang fails the request instead of hanging the test.
const PER_REQUEST: Duration = Duration::from_secs(5);
const REQUESTS: usize = 10_000;
const CLIENTS: usize = 4;
// One line a request at info: more requests than the buffer and a pipe's
// worth of lines, so some lines must be dropped.
const _: () = assert!(REQUESTS > swinging_spring::telemetry::LOG_BUFFER_LINES + 1_000);

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_stalled_log_pipe_drops_lines_and_never_blocks_requests() {
    let mut service = Service::start(&[]);
    let client = reqwest::Client::builder()
        .timeout(PER_REQUEST)
        .build()
        .expect("client");
    let mut tasks = tokio::task::JoinSet::new();
    for c in 0..CLIENTS {
        let (client, base) = (client.clone(), service.base.clone());
        tasks.spawn(async move {
            let mut answered = 0usize;
            for i in (c..REQUESTS).step_by(CLIENTS) {
                let path = if i % 2 == 0 {
                    "/healthz"
                } else {
                    "/envelope?n=1&j=0.3&h=0.05"
                };
                match client.get(format!("{base}{path}")).send().await {
                    Ok(reply) if reply.status() == 200 => {
                        // Read the body: the request is answered only when it is.
                        if reply.bytes().await.is_err() {
                            return (answered, Some(format!("request {i}: body cut")));
                        }
                        answered += 1;
                    }
                    Ok(reply) => {
                        return (
                            answered,
                            Some(format!("request {i}: status {}", reply.status())),
                        )
                    }
                    Err(e) => return (answered, Some(format!("request {i}: {e}"))),
                }
            }
            (answered, None)
        });
    }
    let mut answered = 0;
    let mut failures = Vec::new();
    while let Some(result) = tasks.join_next().await {
        let (n, failure) = result.expect("client task");
        answered += n;
        failures.extend(failure);
    }
    assert!(
        failures.is_empty() && answered == REQUESTS,
        "{answered} of {REQUESTS} requests answered 200; first failures: {failures:?}"
    );

    let metrics = client
        .get(format!("{}/metrics", service.base))
        .send()
        .await
        .expect("metrics");
    assert_eq!(metrics.status(), 200);
    let text = metrics.text().await.expect("metrics text");
    let dropped: f64 = text
        .lines()
        .find(|l| l.starts_with("log_lines_dropped_total"))
        .and_then(|l| l.rsplit(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.0);
    assert!(
        dropped > 0.0,
        "no dropped log lines reported although nothing reads the log pipe:\n{text}"
    );
    println!("{answered} requests answered, {dropped} log lines dropped");

    service.terminate();
    let status = service.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "exit status {status:?}");
}
