//! Logging never stops the service: with its stdout and stderr on pipes that
//! nothing reads (a stalled log collector) and request logging at the default
//! `info`, the service answers 10 000 requests, drops the log lines it cannot
//! write (and counts them in `/metrics`), and exits 0 on SIGTERM. And a
//! start-up that fails (an address in use, a bad flag) exits with its failure
//! status even when its stderr is a full pipe.

use crate::support::{binary, Service};
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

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

/// A pipe whose buffer is full, and its read end (kept open, never read): a
/// blocking write to the write end waits forever. Both ends close on exec;
/// `Command` gives the write end to the child as its stderr.
fn full_pipe() -> (OwnedFd, OwnedFd) {
    let mut fds = [0; 2];
    // SAFETY: pipe2 writes two descriptors into the array passed; each is
    // then owned once.
    let (read, write) = unsafe {
        assert_eq!(libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC), 0, "pipe2");
        (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1]))
    };
    let fd = write.as_raw_fd();
    // Fill it without blocking, then make it blocking again: the flag belongs
    // to the file description, which the child shares.
    // SAFETY: fcntl and write on a descriptor owned here, from a live buffer.
    unsafe {
        let flags = libc::fcntl(fd, libc::F_GETFL);
        assert!(flags >= 0, "F_GETFL");
        assert_eq!(libc::fcntl(fd, libc::F_SETFL, flags | libc::O_NONBLOCK), 0);
        let chunk = [b'x'; 4096];
        for size in [chunk.len(), 1] {
            while libc::write(fd, chunk.as_ptr().cast(), size) > 0 {}
            assert_eq!(
                std::io::Error::last_os_error().raw_os_error(),
                Some(libc::EAGAIN),
                "filling the pipe"
            );
        }
        assert_eq!(libc::fcntl(fd, libc::F_SETFL, flags), 0);
    }
    (read, write)
}

/// Start the binary with `args`, its stderr the full pipe, and wait for it
/// to exit: its exit status, or `None` if it was still running after a
/// generous minute (a safety net against a hang, not a measure of time).
fn exit_status_with_a_full_stderr(args: &[&str]) -> Option<std::process::ExitStatus> {
    let (_unread, write) = full_pipe();
    let mut child = Command::new(binary())
        .args(args)
        .env_remove("RUST_LOG")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::from(write))
        .spawn()
        .expect("start the service");
    let started = Instant::now();
    while started.elapsed() < Duration::from_secs(60) {
        if let Some(status) = child.try_wait().expect("wait") {
            return Some(status);
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}

/// Start-up fails because the address is taken: the service's last words go
/// to a stderr that nobody reads and is full, and the process still exits,
/// with the failure status 1.
#[test]
fn a_failed_start_exits_with_its_status_although_stderr_is_full() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
    let addr = taken.local_addr().expect("address").to_string();
    let status = exit_status_with_a_full_stderr(&["--bind", &addr]);
    let status = status.expect("still running a minute after a failed bind: blocked on stderr?");
    assert_eq!(status.code(), Some(1), "{status:?}");
}

/// A bad flag: clap's usage message goes to the full stderr, and the
/// process still exits with clap's usage status 2.
#[test]
fn a_bad_flag_exits_with_the_usage_status_although_stderr_is_full() {
    let status =
        exit_status_with_a_full_stderr(&["--bind", "127.0.0.1:0", "--max-connections", "many"]);
    let status = status.expect("still running a minute after a bad flag: blocked on stderr?");
    assert_eq!(status.code(), Some(2), "{status:?}");
}
