//! The binary under the Deployment's memory limit, attacked from outside:
//! the limit of `deploy/base/deployment.yaml` set on a memory cgroup (v2, or
//! v1's memory controller where that is what the machine has) that the
//! service runs in with the flags of `deploy/base/configmap.yaml`, the
//! kernel's memcg OOM killer as Kubernetes uses it. Each phase is one of the
//! worst concurrent mixes of SECURITY.md ("Memory"); throughout, a prober
//! asks `/healthz` on a new connection every 500 ms, as the kubelet does.
//! Passing: no OOM kill, the process alive, only 200, 4xx, the documented
//! 503 `overloaded` and connections closed past the cap, every probe
//! answered 200, the cgroup's peak below the limit.
//!
//! The same phases run against the default flags without a cgroup
//! (`the_same_attacks_without_a_limit_print_their_peaks`): their peaks are
//! printed. Both need root (they make cgroups or compare with that run) and
//! are run by `scripts/memory_limit_test.sh`, a step of `.ci/run`.

use crate::batches::{arrow_batch, json_batch};
use crate::support::Service;
use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

#[test]
#[ignore = "needs root and a memory cgroup: run by scripts/memory_limit_test.sh (a step of .ci/run)"]
fn under_the_deployments_memory_limit_no_attack_kills_the_pod() {
    let limit = deployment_memory_limit();
    let cgroup = MemoryCgroup::create(limit);
    let env = configmap_flags();
    let env: Vec<(&str, &str)> = env.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
    let service = cgroup.start(&env);
    // The binary read the limit from its cgroup and derived its budget.
    let said = service
        .startup_lines
        .iter()
        .find(|l| l.contains("memory budget"))
        .expect("the memory budget's line");
    assert!(said.contains(&format!("memory_limit={limit}")), "{said}");
    let report = attack(&service, Some(&cgroup));
    eprintln!("{report}");
    let kills = cgroup.oom_kills();
    assert_eq!(
        kills, 0,
        "the kernel's OOM killer struck {kills} times:\n{report}"
    );
    assert!(
        report.problems.is_empty(),
        "{}\n{report}",
        report.problems.join("\n")
    );
    let peak = cgroup.peak_bytes();
    assert!(
        peak < limit,
        "the cgroup's peak {peak} reached the limit {limit}"
    );
}

#[test]
#[ignore = "needs the release binary and minutes: run by scripts/memory_limit_test.sh (a step of .ci/run)"]
fn the_same_attacks_without_a_limit_print_their_peaks() {
    let service = Service::start(&[]);
    let report = attack(&service, None);
    eprintln!("default flags, no limit:\n{report}");
    assert!(
        report.problems.is_empty(),
        "{}\n{report}",
        report.problems.join("\n")
    );
}

/// `resources.limits.memory` of the Deployment, in bytes (`256Mi`).
fn deployment_memory_limit() -> u64 {
    let text = std::fs::read_to_string(repo("deploy/base/deployment.yaml")).expect("deployment");
    // The file's one `limits:` block holds `memory: <n>Mi`.
    let limits = text.split("limits:").nth(1).expect("a limits block");
    let value = limits
        .lines()
        .find_map(|l| l.trim().strip_prefix("memory:"))
        .expect("a memory limit")
        .trim();
    let mebibytes: u64 = value
        .strip_suffix("Mi")
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("a memory limit in Mi, not {value}"));
    mebibytes * 1024 * 1024
}

/// The `SPRING_*` settings of the ConfigMap but the address (the test binds
/// port 0) and the log format (the test reads the text `listening` line).
fn configmap_flags() -> Vec<(String, String)> {
    let text = std::fs::read_to_string(repo("deploy/base/configmap.yaml")).expect("configmap");
    // The ConfigMap's `data:` is a flat map of `KEY: "value"` lines.
    text.lines()
        .filter_map(|l| l.trim().split_once(": "))
        .filter(|(key, _)| {
            key.starts_with("SPRING_") && !matches!(*key, "SPRING_BIND" | "SPRING_LOG_FORMAT")
        })
        .map(|(key, value)| (key.to_owned(), value.trim_matches('"').to_owned()))
        .collect()
}

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A memory cgroup of its own, removed when dropped.
struct MemoryCgroup {
    dir: PathBuf,
    v2: bool,
}

impl MemoryCgroup {
    fn create(limit: u64) -> Self {
        let name = format!("swinging-spring-memory-limit-{}", std::process::id());
        let v2_root = PathBuf::from("/sys/fs/cgroup");
        let v2 = v2_root.join("cgroup.controllers").exists();
        let dir = if v2 {
            let controllers =
                std::fs::read_to_string(v2_root.join("cgroup.subtree_control")).unwrap_or_default();
            if !controllers.split_whitespace().any(|c| c == "memory") {
                std::fs::write(v2_root.join("cgroup.subtree_control"), "+memory")
                    .expect("enable the memory controller");
            }
            v2_root.join(&name)
        } else {
            v2_root.join("memory").join(&name)
        };
        std::fs::create_dir(&dir)
            .unwrap_or_else(|e| panic!("mkdir {}: {e} (root?)", dir.display()));
        let cgroup = MemoryCgroup { dir, v2 };
        if v2 {
            cgroup.write("memory.max", &limit.to_string());
            cgroup.write_if_present("memory.swap.max", "0");
        } else {
            cgroup.write("memory.limit_in_bytes", &limit.to_string());
            cgroup.write_if_present("memory.memsw.limit_in_bytes", &limit.to_string());
        }
        cgroup
    }

    fn write(&self, file: &str, value: &str) {
        std::fs::write(self.dir.join(file), value)
            .unwrap_or_else(|e| panic!("{file} = {value}: {e}"));
    }

    fn write_if_present(&self, file: &str, value: &str) {
        if self.dir.join(file).exists() {
            self.write(file, value);
        }
    }

    fn read(&self, file: &str) -> String {
        std::fs::read_to_string(self.dir.join(file)).unwrap_or_default()
    }

    /// The service, moved into the cgroup before it runs a line of its own:
    /// the child writes `0` (itself) to `cgroup.procs` between fork and exec.
    fn start(&self, env: &[(&str, &str)]) -> Service {
        let procs = std::ffi::CString::new(
            self.dir
                .join("cgroup.procs")
                .into_os_string()
                .into_encoded_bytes(),
        )
        .expect("a path without NUL");
        Service::start_with(&[], env, move |command| {
            use std::os::unix::process::CommandExt;
            // SAFETY: between fork and exec only async-signal-safe calls
            // (open, write, close) on memory prepared before the fork.
            unsafe {
                command.pre_exec(move || {
                    let fd = libc::open(procs.as_ptr(), libc::O_WRONLY);
                    if fd < 0 {
                        return Err(std::io::Error::last_os_error());
                    }
                    let written = libc::write(fd, b"0".as_ptr().cast(), 1);
                    libc::close(fd);
                    if written != 1 {
                        return Err(std::io::Error::last_os_error());
                    }
                    Ok(())
                });
            }
        })
    }

    /// The kernel's count of OOM kills in the cgroup: the `oom_kill` line
    /// (not `oom_kill_disable`, not `oom_group_kill`).
    fn oom_kills(&self) -> u64 {
        let file = if self.v2 {
            "memory.events"
        } else {
            "memory.oom_control"
        };
        let text = self.read(file);
        let count = text.lines().find_map(|l| {
            let mut words = l.split_whitespace();
            (words.next() == Some("oom_kill")).then(|| words.next().and_then(|v| v.parse().ok()))
        });
        count
            .flatten()
            .unwrap_or_else(|| panic!("no oom_kill count in {file}: {text:?}"))
    }

    fn peak_bytes(&self) -> u64 {
        let file = if self.v2 {
            "memory.peak"
        } else {
            "memory.max_usage_in_bytes"
        };
        self.read(file).trim().parse().unwrap_or(0)
    }
}

impl Drop for MemoryCgroup {
    fn drop(&mut self) {
        // The service (dropped first, killed) has left it; empty, it goes.
        for _ in 0..50 {
            if std::fs::remove_dir(&self.dir).is_ok() {
                return;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        eprintln!("could not remove {}", self.dir.display());
    }
}

/// What the phases saw.
#[derive(Default)]
struct Report {
    lines: Vec<String>,
    problems: Vec<String>,
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for line in &self.lines {
            writeln!(f, "{line}")?;
        }
        Ok(())
    }
}

/// Statuses by count, and the answers that were neither.
#[derive(Default)]
struct Tally {
    statuses: BTreeMap<u16, usize>,
    failures: Vec<String>,
}

impl Tally {
    fn add(&mut self, outcome: Result<u16, String>) {
        match outcome {
            Ok(status) => *self.statuses.entry(status).or_default() += 1,
            Err(e) => self.failures.push(e),
        }
    }
}

/// Run every phase against `service`; the cgroup, when given, is read after
/// each.
fn attack(service: &Service, cgroup: Option<&MemoryCgroup>) -> Report {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("runtime");
    let addr = service.addr;
    let json_batch = Arc::new(json_batch(800_000, "", true));
    let arrow_batch = Arc::new(arrow_batch(1_000_000));
    let zeros = Arc::new(
        format!(
            r#"{{"n":[{0}],"j":[{0}],"h":[{0}]}}"#,
            vec!["0"; 2_500_000].join(",")
        )
        .into_bytes(),
    );
    let mut report = Report::default();
    runtime.block_on(async {
        let stop = Arc::new(AtomicBool::new(false));
        let probes = Arc::new(Mutex::new(Tally::default()));
        let prober = tokio::spawn(probe(addr, stop.clone(), probes.clone()));
        let map_svg = "/plot/map.svg?quantity=precession&nj=400&nh=400";
        let phases: Vec<(&str, Vec<Request>)> = vec![
            (
                "16 maximum map pictures at once",
                (0..16).map(|_| Request::get(map_svg)).collect(),
            ),
            (
                "16 clients that never read a maximum map picture, 8 that do",
                (0..16)
                    .map(|_| Request::get(map_svg).unread(Duration::from_secs(12)))
                    .chain((0..8).map(|_| Request::get(map_svg)))
                    .collect(),
            ),
            (
                "8 maximum JSON batches (800 000 states) and 8 maximum Arrow batches (1 000 000)",
                (0..8)
                    .map(|_| Request::post("/envelopes", "application/json", json_batch.clone()))
                    .chain((0..8).map(|_| {
                        Request::post("/envelopes", ARROW, arrow_batch.clone()).accept(ARROW)
                    }))
                    .collect(),
            ),
            (
                "8 bodies of 2 500 000 states (15 MB), refused",
                (0..8)
                    .map(|_| Request::post("/envelopes", "application/json", zeros.clone()))
                    .collect(),
            ),
            (
                "4 bodies that declare 48 MiB and send one byte, and 4 maximum maps one after another",
                (0..4)
                    .map(|_| Request::pinning("/envelopes", 50_331_648, Duration::from_secs(12)))
                    // One after another: each alone fits the budget, which
                    // the declared lengths must not hold.
                    .chain((1..=4).map(|k| {
                        Request::get("/map?nj=500&nh=500&fields=p,precession_rad")
                            .after(Duration::from_secs(2 * k))
                            .must_succeed()
                    }))
                    .collect(),
            ),
            (
                "1 000 idle keep-alive connections",
                (0..1000)
                    .map(|_| Request::get("/healthz").idle_after(Duration::from_secs(15)))
                    .collect(),
            ),
            ("a mixed load on 64 connections", mixed_load()),
        ];
        for (name, requests) in phases {
            let started = Instant::now();
            let tally = Arc::new(Mutex::new(Tally::default()));
            let tasks: Vec<_> = requests
                .into_iter()
                .map(|request| {
                    let tally = tally.clone();
                    tokio::spawn(async move {
                        let mut request = request;
                        let following = std::mem::take(&mut request.then);
                        for request in std::iter::once(request).chain(following) {
                            let must = request.must_succeed;
                            let outcome = request.send(addr).await;
                            let outcome = match outcome {
                                Ok(status) if must && status != 200 => {
                                    Err(format!("a {status} where a 200 was due"))
                                }
                                other => other,
                            };
                            tally.lock().expect("tally").add(outcome);
                        }
                    })
                })
                .collect();
            for task in tasks {
                task.await.expect("task");
            }
            let tally = std::mem::take(&mut *tally.lock().expect("tally"));
            let memory = match cgroup {
                Some(c) => format!("cgroup peak {} MiB", c.peak_bytes() >> 20),
                None => String::new(),
            };
            report.lines.push(format!(
                "{name}: {:?} in {:.1} s; VmHWM {} MiB {memory}",
                tally.statuses,
                started.elapsed().as_secs_f64(),
                service.peak_rss_kib() >> 10
            ));
            for status in tally.statuses.keys() {
                // 0: closed without an answer, as past the connection cap.
                if !matches!(status, 0 | 200 | 400..=499 | 503) {
                    report.problems.push(format!("{name}: a {status}"));
                }
            }
            if name.starts_with("a mixed load") && tally.statuses.contains_key(&503) {
                report.problems.push(format!("{name}: ordinary traffic shed: {:?}", tally.statuses));
            }
            for failure in tally.failures {
                report.problems.push(format!("{name}: {failure}"));
            }
            if service_exited(service) {
                report.problems.push(format!("{name}: the service died"));
                break;
            }
        }
        stop.store(true, Ordering::SeqCst);
        prober.await.expect("prober");
        let probes = std::mem::take(&mut *probes.lock().expect("probes"));
        report.lines.push(format!(
            "probes of /healthz: {:?}, {} failed",
            probes.statuses,
            probes.failures.len()
        ));
        if probes.statuses.keys().any(|&s| s != 200) || !probes.failures.is_empty() {
            report.problems.push(format!(
                "the liveness probe was not answered 200 every time: {:?} {:?}",
                probes.statuses,
                probes.failures.iter().take(3).collect::<Vec<_>>()
            ));
        }
    });
    report
}

fn service_exited(service: &Service) -> bool {
    let stat = std::fs::read_to_string(format!("/proc/{}/stat", service.pid())).unwrap_or_default();
    let state = stat
        .rsplit(") ")
        .next()
        .and_then(|s| s.split(' ').next())
        .unwrap_or("");
    matches!(state, "" | "Z" | "X")
}

/// `/healthz` on a new connection every 500 ms, with the kubelet's 2 s
/// timeout, until told to stop.
async fn probe(addr: SocketAddr, stop: Arc<AtomicBool>, probes: Arc<Mutex<Tally>>) {
    while !stop.load(Ordering::SeqCst) {
        let outcome =
            tokio::time::timeout(Duration::from_secs(2), Request::get("/healthz").send(addr))
                .await
                .unwrap_or_else(|_| Err("no answer within 2 s".to_owned()));
        probes.lock().expect("probes").add(outcome);
        tokio::time::sleep(Duration::from_millis(500)).await;
    }
}

const ARROW: &str = "application/vnd.apache.arrow.stream";

/// One request on a connection of its own, and what the client then does.
struct Request {
    head: String,
    body: Option<Arc<Vec<u8>>>,
    /// Send only this many bytes of the body, then hold the connection.
    pinning: Option<Duration>,
    /// Read nothing of the answer for this long, then close.
    unread: Option<Duration>,
    /// After the answer, keep the connection open and silent this long.
    idle: Option<Duration>,
    delay: Duration,
    must_succeed: bool,
    /// Sent one after another once this one is answered.
    then: Vec<Request>,
}

impl Request {
    fn get(path: &str) -> Self {
        Request {
            head: format!("GET {path} HTTP/1.1\r\nhost: spring\r\n"),
            body: None,
            pinning: None,
            unread: None,
            idle: None,
            delay: Duration::ZERO,
            must_succeed: false,
            then: Vec::new(),
        }
    }

    fn post(path: &str, content_type: &str, body: Arc<Vec<u8>>) -> Self {
        Request {
            head: format!(
                "POST {path} HTTP/1.1\r\nhost: spring\r\ncontent-type: {content_type}\r\ncontent-length: {}\r\n",
                body.len()
            ),
            body: Some(body),
            ..Request::get(path)
        }
    }

    /// Declares `length` bytes of JSON and sends one.
    fn pinning(path: &str, length: u64, hold: Duration) -> Self {
        Request {
            head: format!(
                "POST {path} HTTP/1.1\r\nhost: spring\r\ncontent-type: application/json\r\ncontent-length: {length}\r\n"
            ),
            body: Some(Arc::new(b"{".to_vec())),
            pinning: Some(hold),
            ..Request::get(path)
        }
    }

    fn accept(mut self, accept: &str) -> Self {
        self.head.push_str(&format!("accept: {accept}\r\n"));
        self
    }

    fn unread(mut self, hold: Duration) -> Self {
        self.unread = Some(hold);
        self
    }

    fn idle_after(mut self, hold: Duration) -> Self {
        self.idle = Some(hold);
        self
    }

    fn after(mut self, delay: Duration) -> Self {
        self.delay = delay;
        self
    }

    fn then(mut self, next: Vec<Request>) -> Self {
        self.then = next;
        self
    }

    fn must_succeed(mut self) -> Self {
        self.must_succeed = true;
        self
    }

    /// The answer's status (its body read whole and dropped), or why there
    /// was none. A connection the server closes under a client that never
    /// reads, or one refused at the connection cap, counts by its status or
    /// as a 0 (closed) when there was none.
    async fn send(self, addr: SocketAddr) -> Result<u16, String> {
        tokio::time::sleep(self.delay).await;
        let mut stream = TcpStream::connect(addr)
            .await
            .map_err(|e| format!("connect: {e}"))?;
        let keep_alive = self.idle.is_some();
        let mut head = self.head;
        if !keep_alive {
            head.push_str("connection: close\r\n");
        }
        head.push_str("\r\n");
        stream
            .write_all(head.as_bytes())
            .await
            .map_err(|e| format!("send: {e}"))?;
        if let Some(body) = &self.body {
            if stream.write_all(body).await.is_err() {
                // The server may answer (413, 422, 503) and close before the
                // whole body is sent: its answer is read below.
            }
        }
        if let Some(hold) = self.pinning {
            // The server may refuse at once; else the connection is held.
            let mut first = [0u8; 12];
            return match tokio::time::timeout(hold, stream.read(&mut first)).await {
                Ok(Ok(n)) if n >= 12 => Ok(status_of(&first)),
                Ok(_) => Ok(0),
                Err(_) => Ok(0),
            };
        }
        if let Some(hold) = self.unread {
            tokio::time::sleep(hold).await;
            let mut first = [0u8; 12];
            return match stream.read(&mut first).await {
                Ok(n) if n >= 12 => Ok(status_of(&first)),
                _ => Ok(0),
            };
        }
        let (status, _length) = read_answer(&mut stream).await?;
        if let Some(hold) = self.idle {
            tokio::time::sleep(hold).await;
        }
        Ok(status)
    }
}

fn status_of(head: &[u8]) -> u16 {
    std::str::from_utf8(&head[9..12])
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0)
}

/// Read one answer: its status and its body's length (`content-length` or
/// chunked, or to the close).
async fn read_answer(stream: &mut TcpStream) -> Result<(u16, usize), String> {
    let mut buffer = Vec::new();
    let mut chunk = vec![0u8; 64 * 1024];
    let head_end = loop {
        if let Some(at) = buffer.windows(4).position(|w| w == b"\r\n\r\n") {
            break at + 4;
        }
        let read = tokio::time::timeout(Duration::from_secs(60), stream.read(&mut chunk))
            .await
            .map_err(|_| "no answer within 60 s".to_owned())?;
        match read {
            // Closed without an answer (past the connection cap, when the
            // refusals themselves are at their limit): status 0.
            Ok(0) | Err(_) => return Ok((0, 0)),
            Ok(n) => buffer.extend_from_slice(&chunk[..n]),
        }
    };
    let head = String::from_utf8_lossy(&buffer[..head_end]).to_lowercase();
    let status = status_of(&buffer);
    let length = head
        .lines()
        .find_map(|l| l.strip_prefix("content-length:"))
        .and_then(|v| v.trim().parse::<usize>().ok());
    let mut read = buffer.len() - head_end;
    // Keep-alive answers carry a length; the rest end at the close.
    loop {
        if length.is_some_and(|l| read >= l) {
            break;
        }
        let n = tokio::time::timeout(Duration::from_secs(60), stream.read(&mut chunk))
            .await
            .map_err(|_| "the answer stalled for 60 s".to_owned())?
            .map_err(|e| format!("read: {e}"))?;
        if n == 0 {
            break;
        }
        read += n;
    }
    Ok((status, read))
}

/// Ordinary traffic: 64 clients, each sending 40 requests one after another
/// (each on a new connection) of the kinds a teaching page and a few
/// services send.
fn mixed_load() -> Vec<Request> {
    let kinds = [
        "/envelope?n=1&j=0.3&h=0.05",
        "/precession?n=1&j=0.2&h=0.01",
        "/inverse?n=1&p=0.9&precession_deg=30",
        "/trajectory?n=1&j=0.3&h=0.05&periods=2&samples=2000",
        "/map?nj=60&nh=60",
        "/plot/bloom.svg?n=1&j=0.3&h=0.05",
        "/plot/map.svg?quantity=pulsation",
    ];
    (0..64)
        .map(|client| {
            let mut requests = (0..40).map(|i| Request::get(kinds[(client + i) % kinds.len()]));
            let first = requests.next().expect("a first request");
            first.then(requests.collect())
        })
        .collect()
}
