//! The accept loop: HTTP/1.1 connections served by hyper, each watched for a
//! header read timeout and an idle timeout, under a cap on open connections.
//!
//! Hand-written on hyper and hyper-util because `axum::serve` has none of
//! these knobs: no header read timeout, no idle timeout, no connection cap.
//!
//! Why the timeouts are not hyper's `header_read_timeout`: hyper (1.x, see
//! `proto/h1/conn.rs`, `poll_read_head`) starts that timer whenever it begins
//! waiting for a request head, which on a kept-alive connection is right after
//! the previous response, before the client has sent anything. It would
//! therefore also cut every idle kept-alive connection at the header timeout.
//! Here a connection is instead in one of three phases, tracked by
//! [`Activity`]:
//!
//! - reading a head (from the accept, or from the first byte of a later
//!   request): closed when the head is not complete within the header timeout,
//!   after a `408` `timeout` when a byte of the head had arrived (see
//!   [`head_timeout_response`]);
//! - serving a request (from the head until hyper has taken the response
//!   body's last frame): no deadline here, the request time limit of the HTTP
//!   layer applies;
//! - idle after a response: closed when no byte of a next request arrives
//!   within the idle timeout, counted from the last byte of the response
//!   written (hyper takes a body's last frame long before a slow client has
//!   read it).
//!
//! Across all three, a write that the client's socket refuses (it is full:
//! the client reads nothing) starts the write timeout; any byte written
//! stops it. A client reading slowly but steadily is never cut.
//!
//! At the cap, a new connection first takes the place of the connection that
//! has been idle longest (closed as at its idle timeout: no request is in
//! flight or begun on it), so that idle keep-alive connections cannot starve
//! new clients and the kubelet's probes; with none idle, it is served on one
//! of [`PROBE_SLOTS`] places that answer only `/healthz` and `/readyz` (a
//! `503` for anything else), and past those refused with a fast `503`.
//!
//! A head hyper cannot parse (malformed, a target or a head over its limits)
//! hyper answers itself, with no body: that answer is held back from the
//! socket ([`hyper_parse_error_answer`]) and the loop writes the same status
//! with the JSON error body every other refusal has.

use crate::http::error::{ErrorBody, ErrorCode, ErrorDetail};
use axum::Router;
use bytes::Bytes;
use hyper::body::Incoming;
use hyper_util::rt::TokioIo;
use hyper_util::server::graceful::{GracefulShutdown, Watcher};
use std::future::Future;
use std::io;
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, AtomicU16, AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::Duration;
use tokio::io::{AsyncRead, AsyncReadExt, AsyncWrite, AsyncWriteExt, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{Notify, OwnedSemaphorePermit, Semaphore};
use tokio::time::Instant;

/// Limits on connections.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConnectionLimits {
    /// Time to send a complete request head.
    pub header_read_timeout: Duration,
    /// Time a kept-alive connection may wait for its next request.
    pub idle_timeout: Duration,
    /// Time a response may wait for a client that accepts none of its bytes.
    pub write_timeout: Duration,
    /// Most connections served at once.
    pub max_connections: usize,
}

impl ConnectionLimits {
    /// The flags' defaults: 5 s for a request head, 60 s idle, 30 s with no
    /// byte written, 768 connections (below the common limit of 1 024 open
    /// files, with room for the refusals and the process's own files).
    pub const DEFAULT: ConnectionLimits = ConnectionLimits {
        header_read_timeout: Duration::from_millis(5_000),
        idle_timeout: Duration::from_millis(60_000),
        write_timeout: Duration::from_millis(30_000),
        max_connections: 768,
    };
}

/// Connections past the cap being placed (waiting at most [`EVICTION_WAIT`]
/// for the place of an idle one) or answered the 503 (for at most
/// [`REFUSAL_TIME`]); past these, new connections are closed without a word.
/// Counted in the descriptor budget of `--max-connections`.
pub const REFUSAL_SLOTS: usize = 64;

/// Connections past the cap, when none is idle, served for the probes only
/// (`/healthz`, `/readyz`; one request each). Counted in the descriptor
/// budget of `--max-connections`.
pub const PROBE_SLOTS: usize = 4;

/// The paths a probe place serves.
const PROBE_PATHS: [&str; 2] = ["/healthz", "/readyz"];

/// How long a connection that arrived at the cap waits for the place of the
/// idle connection it has closed.
const EVICTION_WAIT: Duration = Duration::from_millis(200);

/// Longest time spent on one refused connection.
const REFUSAL_TIME: Duration = Duration::from_millis(500);

/// Longest time spent on the `408` of a head that timed out (writing it, then
/// reading what the client still sends until it closes).
const HEAD_TIMEOUT_ANSWER_TIME: Duration = Duration::from_millis(1_000);

/// Pause after an accept error that is not about one connection (such as
/// running out of descriptors), so the loop does not spin; short, so the
/// service resumes as soon as descriptors are free again.
const ACCEPT_BACKOFF: Duration = Duration::from_millis(20);

/// Serve `router` on `listener` until `stop` resolves; then stop accepting,
/// let open connections finish their requests for at most `grace`, and return.
pub async fn serve<F>(
    listener: TcpListener,
    router: Router,
    limits: ConnectionLimits,
    stop: F,
    grace: Duration,
) -> io::Result<()>
where
    F: Future<Output = ()>,
{
    let slots = Arc::new(Semaphore::new(limits.max_connections));
    let refusals = Arc::new(Semaphore::new(REFUSAL_SLOTS));
    let probe_slots = Arc::new(Semaphore::new(PROBE_SLOTS));
    let graceful = GracefulShutdown::new();
    let mut builder = hyper::server::conn::http1::Builder::new();
    // Timeouts are the watchdog's (see the module comment), not hyper's.
    builder.keep_alive(true).header_read_timeout(None);
    let server = Arc::new(Server {
        router,
        builder,
        limits,
        refusal: refusal_response(),
        head_timeout: head_timeout_response(),
        unparsed_head: unparsed_head_responses(),
        open: OpenConnections::default(),
    });
    let mut last_warning: Option<Instant> = None;
    tokio::pin!(stop);
    loop {
        let accepted = tokio::select! {
            accepted = listener.accept() => accepted,
            () = &mut stop => break,
        };
        let stream = match accepted {
            Ok((stream, _peer)) => stream,
            Err(e) if is_connection_error(&e) => continue,
            Err(e) => {
                if last_warning.is_none_or(|t| t.elapsed() >= Duration::from_secs(1)) {
                    tracing::warn!(error = %e, "accept failed; retrying");
                    last_warning = Some(Instant::now());
                }
                tokio::time::sleep(ACCEPT_BACKOFF).await;
                continue;
            }
        };
        match slots.clone().try_acquire_owned() {
            Ok(permit) => server.serve(stream, permit, Lane::Full, graceful.watcher()),
            Err(_) => at_the_cap(
                stream,
                &server,
                &slots,
                &probe_slots,
                &refusals,
                graceful.watcher(),
            ),
        }
    }
    drop(listener);
    tracing::info!("stopped accepting connections; finishing in-flight requests");
    if tokio::time::timeout(grace, graceful.shutdown())
        .await
        .is_err()
    {
        tracing::warn!(?grace, "grace period over: dropping remaining connections");
    }
    Ok(())
}

/// What every connection is served with.
struct Server {
    router: Router,
    builder: hyper::server::conn::http1::Builder,
    limits: ConnectionLimits,
    refusal: Bytes,
    head_timeout: Bytes,
    unparsed_head: UnparsedHeadResponses,
    open: OpenConnections,
}

/// What a connection's place lets it ask for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Lane {
    /// Every route, keep-alive.
    Full,
    /// One request, answered only on the probes' paths ([`PROBE_SLOTS`]).
    ProbesOnly,
}

impl Server {
    /// Serve `stream` on a task of its own, holding `permit` (its place)
    /// until it ends.
    fn serve(
        self: &Arc<Self>,
        stream: TcpStream,
        permit: OwnedSemaphorePermit,
        lane: Lane,
        watcher: Watcher,
    ) {
        let activity = Arc::new(Activity::new());
        let socket = Arc::new(std::sync::Mutex::new(Some(stream)));
        let io = TokioIo::new(Watched {
            inner: socket.clone(),
            activity: activity.clone(),
        });
        let service = {
            let activity = activity.clone();
            let router = self.router.clone();
            hyper::service::service_fn(move |request: hyper::Request<Incoming>| {
                let guard = activity.request_started();
                let router = router.clone();
                async move {
                    let response = if lane == Lane::ProbesOnly
                        && !PROBE_PATHS.contains(&request.uri().path())
                    {
                        Ok(probes_only_refusal())
                    } else {
                        tower::ServiceExt::oneshot(router, request).await
                    };
                    response.map(|r| {
                        r.map(|body| Tracked {
                            body,
                            _guard: guard,
                        })
                    })
                }
            })
        };
        let mut builder = self.builder.clone();
        if lane == Lane::ProbesOnly {
            builder.keep_alive(false);
        }
        let server = self.clone();
        tokio::spawn(async move {
            let registration = server.open.register(&activity);
            let connection = watcher.watch(builder.serve_connection(io, service));
            let ended = supervise(connection, &activity, server.limits).await;
            let unparsed = activity.unparsed_head.load(Ordering::Acquire);
            if ended == Ended::HeadTimedOut {
                answer_and_close(&socket, &server.head_timeout).await;
            } else if let Some(answer) = server.unparsed_head.for_status(unparsed) {
                answer_and_close(&socket, answer).await;
            }
            drop(registration);
            drop(permit);
        });
    }
}

/// A connection that arrived with every place taken: on a task of its own
/// (while one of [`REFUSAL_SLOTS`] is free; else closed at once), it closes
/// the connection idle longest and takes its place, or else a probe place,
/// or else is answered the fast `503`.
fn at_the_cap(
    stream: TcpStream,
    server: &Arc<Server>,
    slots: &Arc<Semaphore>,
    probe_slots: &Arc<Semaphore>,
    refusals: &Arc<Semaphore>,
    watcher: Watcher,
) {
    let Ok(waiting) = refusals.clone().try_acquire_owned() else {
        metrics::counter!("http_connections_refused_total").increment(1);
        return;
    };
    let (server, slots, probe_slots) = (server.clone(), slots.clone(), probe_slots.clone());
    tokio::spawn(async move {
        if server.open.close_oldest_idle() {
            metrics::counter!("http_connections_evicted_total").increment(1);
            if let Ok(Ok(permit)) = tokio::time::timeout(EVICTION_WAIT, slots.acquire_owned()).await
            {
                drop(waiting);
                server.serve(stream, permit, Lane::Full, watcher);
                return;
            }
        }
        if let Ok(permit) = probe_slots.try_acquire_owned() {
            drop(waiting);
            server.serve(stream, permit, Lane::ProbesOnly, watcher);
            return;
        }
        metrics::counter!("http_connections_refused_total").increment(1);
        refuse(stream, &server.refusal).await;
        drop(waiting);
    });
}

/// The answer on a probe place to anything but a probe: `503 overloaded`
/// with the JSON error body, the connection closed after it.
fn probes_only_refusal() -> axum::response::Response {
    use axum::response::IntoResponse;
    let mut response = crate::http::error::ApiError::new(
        ErrorCode::Overloaded,
        "too many open connections; this one serves only /healthz and /readyz: retry later",
    )
    .with_retry_after(1)
    .into_response();
    response.headers_mut().insert(
        axum::http::header::CONNECTION,
        axum::http::HeaderValue::from_static("close"),
    );
    response
}

/// The open connections, for closing the one idle longest at the cap.
#[derive(Debug, Default)]
struct OpenConnections {
    next: AtomicU64,
    by_id: std::sync::Mutex<std::collections::HashMap<u64, Arc<Activity>>>,
}

/// A connection's entry in [`OpenConnections`], removed when dropped.
struct Registration<'a> {
    open: &'a OpenConnections,
    id: u64,
}

impl Drop for Registration<'_> {
    fn drop(&mut self) {
        self.open.lock().remove(&self.id);
    }
}

impl OpenConnections {
    fn lock(&self) -> std::sync::MutexGuard<'_, std::collections::HashMap<u64, Arc<Activity>>> {
        self.by_id
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    fn register(&self, activity: &Arc<Activity>) -> Registration<'_> {
        let id = self.next.fetch_add(1, Ordering::Relaxed);
        self.lock().insert(id, activity.clone());
        Registration { open: self, id }
    }

    /// Tell the connection idle longest to close; whether there was one.
    fn close_oldest_idle(&self) -> bool {
        let open = self.lock();
        let oldest = open
            .values()
            .filter_map(|a| a.idle_since().map(|at| (at, a)))
            .min_by_key(|(at, _)| *at);
        match oldest {
            Some((_, activity)) => {
                activity.close_if_idle();
                true
            }
            None => false,
        }
    }
}

/// Accept errors about one connection only (it was reset before the accept):
/// retry at once.
fn is_connection_error(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::ConnectionRefused
            | io::ErrorKind::ConnectionAborted
            | io::ErrorKind::ConnectionReset
    )
}

/// A complete answer written on the socket by the accept loop itself (not
/// through hyper): the status line, the JSON error body of `code` with
/// `message`, `Cache-Control: no-store` (as on every error), `extra` header
/// lines, `Connection: close`.
fn raw_answer(status: &str, code: ErrorCode, message: &str, extra: &str) -> Bytes {
    let body = ErrorBody {
        error: ErrorDetail {
            code,
            field: None,
            message: message.to_string(),
            details: None,
        },
    };
    let body = serde_json::to_string(&body).unwrap_or_else(|_| "{}".to_string());
    Bytes::from(format!(
        "HTTP/1.1 {status}\r\ncontent-type: application/json\r\ncache-control: no-store\r\n{extra}connection: close\r\ncontent-length: {}\r\n\r\n{body}",
        body.len()
    ))
}

/// The answer to a connection past the cap: a complete minimal 503 with the
/// JSON error body, then close.
fn refusal_response() -> Bytes {
    raw_answer(
        "503 Service Unavailable",
        ErrorCode::Overloaded,
        "too many open connections; retry later",
        "retry-after: 1\r\n",
    )
}

/// The answer to a request head not received in full within the header read
/// timeout: a complete `408` with the JSON error body (`timeout`, no field),
/// then close.
fn head_timeout_response() -> Bytes {
    raw_answer(
        "408 Request Timeout",
        ErrorCode::Timeout,
        "the request head was not received in full within the header read timeout",
        "",
    )
}

/// The answers to a request head hyper cannot parse, in place of hyper's own
/// (the same statuses, with no body): the status hyper chose, the JSON error
/// body. Hyper's limits: a request target of at most 65 534 bytes, at most
/// 100 headers, a head of about 400 KiB (hyper refuses a head still
/// incomplete once its read buffer holds 417 792 bytes; one read may take
/// more).
fn unparsed_head_responses() -> UnparsedHeadResponses {
    UnparsedHeadResponses {
        malformed: raw_answer(
            "400 Bad Request",
            ErrorCode::BadRequest,
            "the request could not be parsed: its request line or a header is malformed",
            "",
        ),
        uri_too_long: raw_answer(
            "414 URI Too Long",
            ErrorCode::UriTooLong,
            "the request target is longer than 65534 bytes",
            "",
        ),
        head_too_large: raw_answer(
            "431 Request Header Fields Too Large",
            ErrorCode::HeadTooLarge,
            "the request head has more than 100 headers, or more bytes than the server reads (about 400 KiB)",
            "",
        ),
    }
}

/// See [`unparsed_head_responses`].
struct UnparsedHeadResponses {
    malformed: Bytes,
    uri_too_long: Bytes,
    head_too_large: Bytes,
}

impl UnparsedHeadResponses {
    /// The answer in place of hyper's bodiless one of `status`.
    fn for_status(&self, status: u16) -> Option<&Bytes> {
        match status {
            400 => Some(&self.malformed),
            414 => Some(&self.uri_too_long),
            431 => Some(&self.head_too_large),
            _ => None,
        }
    }
}

/// Write `answer` on the socket of a connection hyper has let go (its
/// connection dropped or ended, so nothing else writes): the `408` of a head
/// that timed out, or the answer to a head hyper could not parse. Then close
/// it, within [`HEAD_TIMEOUT_ANSWER_TIME`].
async fn answer_and_close(socket: &Socket, answer: &Bytes) {
    let taken = socket
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .take();
    let Some(mut stream) = taken else {
        return;
    };
    let _ = tokio::time::timeout(HEAD_TIMEOUT_ANSWER_TIME, async {
        stream.write_all(answer).await?;
        stream.shutdown().await?;
        // As for a refusal: read until the client closes, so that the rest
        // of its head does not reset the connection before it reads the answer.
        let mut sink = [0u8; 1024];
        while stream.read(&mut sink).await? > 0 {}
        Ok::<(), io::Error>(())
    })
    .await;
}

/// Answer a connection refused at the cap with the 503 and close it, within
/// [`REFUSAL_TIME`].
async fn refuse(mut stream: TcpStream, answer: &Bytes) {
    let _ = tokio::time::timeout(REFUSAL_TIME, async {
        stream.write_all(answer).await?;
        stream.shutdown().await?;
        // Read what the client sent until it closes: closing with unread
        // data would reset the connection, and the client might lose the
        // 503.
        let mut sink = [0u8; 1024];
        while stream.read(&mut sink).await? > 0 {}
        Ok::<(), io::Error>(())
    })
    .await;
}

/// How [`supervise`] let a connection go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ended {
    /// Hyper finished with it (closed by either side, or an error).
    Finished,
    /// Dropped at a deadline, with nothing more to say.
    TimedOut,
    /// Dropped at the header timeout with part of a head received: the
    /// client is owed a `408` (nothing of a response to that head was sent).
    HeadTimedOut,
}

/// Poll the connection until it ends or misses its current deadline (then
/// drop it; the socket closes unless the client is owed a `408`).
///
/// The `408` (RFC 9110 §15.5.9) goes only to a head that has begun: a byte of
/// it arrived. A connection that sent nothing since the accept is closed
/// without a word at the header timeout, and an idle kept-alive one at the
/// idle timeout, as HTTP allows (RFC 9112 §9.5: either side may close a
/// connection at any time): such a client may be sending a request just now
/// (a browser's pre-opened connection, a pool's reused one) and would read an
/// unsolicited 408 as its answer, while a closed connection it retries.
async fn supervise<C>(connection: C, activity: &Activity, limits: ConnectionLimits) -> Ended
where
    C: Future<Output = hyper::Result<()>>,
{
    tokio::pin!(connection);
    loop {
        let deadline = activity.deadline(limits);
        let expired = async {
            match deadline {
                Some((at, _)) => tokio::time::sleep_until(at).await,
                None => std::future::pending().await,
            }
        };
        tokio::select! {
            result = &mut connection => {
                if let Err(e) = result {
                    tracing::debug!(error = %e, "connection ended with an error");
                }
                return Ended::Finished;
            }
            () = activity.changed.notified() => {}
            () = expired => {
                if let Some((at, phase)) = activity.deadline(limits) {
                    if at <= Instant::now() {
                        tracing::debug!(phase, "closing the connection: timeout");
                        // The header phase means no request in flight and
                        // no write refused: hyper has begun no response to
                        // this head, and has written all of the previous one.
                        return if phase == "header" && activity.head_begun() {
                            Ended::HeadTimedOut
                        } else {
                            Ended::TimedOut
                        };
                    }
                }
            }
        }
    }
}

/// What one connection is doing, as seen from its socket reads and its
/// requests. Times are milliseconds since `epoch`.
#[derive(Debug)]
struct Activity {
    epoch: Instant,
    /// Requests between head and end of the response body.
    in_flight: AtomicUsize,
    /// 1 + the time a request head began; 0 when no head is being read.
    head_since: AtomicU64,
    /// Whether a byte of the head being read has arrived (a just-accepted
    /// connection reads its first head before it has).
    head_bytes: AtomicBool,
    /// When the last response ended, or its last byte was written.
    idle_since: AtomicU64,
    /// 1 + the time a write was first refused (the socket full); 0 while
    /// writes go through.
    write_blocked_since: AtomicU64,
    /// Told to close at once if it is idle (its place is wanted).
    evicted: AtomicBool,
    /// The status of hyper's bodiless answer to a head it could not parse
    /// (400, 414, 431), held back from the socket so that the accept loop
    /// answers with the JSON error body instead; 0 if none.
    unparsed_head: AtomicU16,
    /// Woken on every change of phase (the deadline moves).
    changed: Notify,
}

impl Activity {
    /// A just-accepted connection: reading its first head from now.
    fn new() -> Self {
        Activity {
            epoch: Instant::now(),
            in_flight: AtomicUsize::new(0),
            head_since: AtomicU64::new(1),
            head_bytes: AtomicBool::new(false),
            idle_since: AtomicU64::new(0),
            write_blocked_since: AtomicU64::new(0),
            evicted: AtomicBool::new(false),
            unparsed_head: AtomicU16::new(0),
            changed: Notify::new(),
        }
    }

    /// Whether no request is in flight or begun and no write is refused.
    fn idle(&self) -> bool {
        self.in_flight.load(Ordering::Acquire) == 0
            && self.head_since.load(Ordering::Acquire) == 0
            && self.write_blocked_since.load(Ordering::Acquire) == 0
    }

    /// Since when the connection has been idle, if it is (and not already
    /// told to close).
    fn idle_since(&self) -> Option<Instant> {
        (self.idle() && !self.evicted.load(Ordering::Acquire))
            .then(|| self.epoch + Duration::from_millis(self.idle_since.load(Ordering::Acquire)))
    }

    /// Close now if still idle when the supervisor looks (a request that
    /// began meanwhile keeps the connection).
    fn close_if_idle(&self) {
        self.evicted.store(true, Ordering::Release);
        self.changed.notify_one();
    }

    fn now_ms(&self) -> u64 {
        u64::try_from(self.epoch.elapsed().as_millis()).unwrap_or(u64::MAX - 1)
    }

    /// Bytes arrived: if the connection was idle, a request head has begun.
    fn on_read(&self) {
        if self.in_flight.load(Ordering::Acquire) == 0 {
            self.head_bytes.store(true, Ordering::Release);
            if self.head_since.load(Ordering::Acquire) == 0 {
                self.head_since.store(self.now_ms() + 1, Ordering::Release);
                self.changed.notify_one();
            }
        }
    }

    /// Whether part of a head has arrived and its request has not begun.
    fn head_begun(&self) -> bool {
        self.in_flight.load(Ordering::Acquire) == 0 && self.head_bytes.load(Ordering::Acquire)
    }

    /// The socket refused a write: the client is not reading now.
    fn on_write_refused(&self) {
        if self.write_blocked_since.load(Ordering::Acquire) == 0 {
            self.write_blocked_since
                .store(self.now_ms() + 1, Ordering::Release);
            self.changed.notify_one();
        }
    }

    /// Bytes were written: the client reads; after the last response the
    /// connection is idle from now.
    fn on_written(&self) {
        if self.in_flight.load(Ordering::Acquire) == 0 {
            self.idle_since.store(self.now_ms(), Ordering::Release);
        }
        if self.write_blocked_since.swap(0, Ordering::AcqRel) != 0 {
            self.changed.notify_one();
        }
    }

    /// A complete head was read: serving until the guard is dropped.
    fn request_started(self: &Arc<Self>) -> RequestGuard {
        self.in_flight.fetch_add(1, Ordering::AcqRel);
        self.head_since.store(0, Ordering::Release);
        self.head_bytes.store(false, Ordering::Release);
        self.changed.notify_one();
        RequestGuard(self.clone())
    }

    fn request_finished(&self) {
        if self.in_flight.fetch_sub(1, Ordering::AcqRel) == 1 {
            self.idle_since.store(self.now_ms(), Ordering::Release);
            self.changed.notify_one();
        }
    }

    /// When the connection is to be closed, and which timeout that is; `None`
    /// while a request is being served.
    fn deadline(&self, limits: ConnectionLimits) -> Option<(Instant, &'static str)> {
        let at = |ms: u64, timeout: Duration| self.epoch + Duration::from_millis(ms) + timeout;
        match self.write_blocked_since.load(Ordering::Acquire) {
            0 => {}
            since => return Some((at(since - 1, limits.write_timeout), "write")),
        }
        if self.in_flight.load(Ordering::Acquire) > 0 {
            return None;
        }
        if self.evicted.load(Ordering::Acquire) && self.idle() {
            return Some((self.epoch, "evicted"));
        }
        match self.head_since.load(Ordering::Acquire) {
            0 => Some((
                at(self.idle_since.load(Ordering::Acquire), limits.idle_timeout),
                "idle",
            )),
            since => Some((at(since - 1, limits.header_read_timeout), "header")),
        }
    }
}

/// Marks a request as being served while it lives.
#[derive(Debug)]
struct RequestGuard(Arc<Activity>);

impl Drop for RequestGuard {
    fn drop(&mut self) {
        self.0.request_finished();
    }
}

/// A response body that keeps its request counted as in flight until hyper
/// has written it and drops it.
struct Tracked {
    body: axum::body::Body,
    _guard: RequestGuard,
}

impl http_body::Body for Tracked {
    type Data = Bytes;
    type Error = axum::Error;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<http_body::Frame<Self::Data>, Self::Error>>> {
        Pin::new(&mut self.body).poll_frame(cx)
    }

    fn is_end_stream(&self) -> bool {
        self.body.is_end_stream()
    }

    fn size_hint(&self) -> http_body::SizeHint {
        self.body.size_hint()
    }
}

/// A connection's socket, shared between hyper's connection (through
/// [`Watched`]) and its supervisor, which takes it to answer a head that
/// timed out with the `408` after dropping hyper's connection. Locked only
/// within a poll, by the task that polls both: never contended.
type Socket = Arc<std::sync::Mutex<Option<TcpStream>>>;

/// The socket, reporting reads to [`Activity`].
struct Watched {
    inner: Socket,
    activity: Arc<Activity>,
}

impl Watched {
    /// Run `f` on the socket, or fail with `NotConnected` once the supervisor
    /// has taken it.
    fn with_stream<T>(
        &self,
        f: impl FnOnce(Pin<&mut TcpStream>) -> Poll<io::Result<T>>,
    ) -> Poll<io::Result<T>> {
        let mut slot = self
            .inner
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        match slot.as_mut() {
            Some(stream) => f(Pin::new(stream)),
            None => Poll::Ready(Err(io::ErrorKind::NotConnected.into())),
        }
    }
}

impl AsyncRead for Watched {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        let before = buf.filled().len();
        let result = this.with_stream(|stream| stream.poll_read(cx, buf));
        if matches!(result, Poll::Ready(Ok(()))) && buf.filled().len() > before {
            this.activity.on_read();
        }
        result
    }
}

impl Watched {
    /// Report a write's outcome to [`Activity`].
    fn written(&self, result: Poll<io::Result<usize>>) -> Poll<io::Result<usize>> {
        match &result {
            Poll::Ready(Ok(n)) if *n > 0 => self.activity.on_written(),
            Poll::Pending => self.activity.on_write_refused(),
            _ => {}
        }
        result
    }
}

/// The status of hyper's own answer to a head it could not parse, if `head`
/// is one: written when no request is in flight, a status line of 400, 414 or
/// 431, `content-length: 0` and the head's end, in one write. (Every answer of
/// the application is written while its request is in flight and has a
/// JSON body.)
fn hyper_parse_error_answer(activity: &Activity, head: &[u8]) -> Option<u16> {
    if activity.in_flight.load(Ordering::Acquire) != 0 {
        return None;
    }
    let status = head.strip_prefix(b"HTTP/1.1 ")?.get(..3)?;
    let status = std::str::from_utf8(status).ok()?.parse::<u16>().ok()?;
    let text = head.to_ascii_lowercase();
    let bodiless =
        text.windows(19).any(|w| w == b"\r\ncontent-length: 0") && text.ends_with(b"\r\n\r\n");
    (matches!(status, 400 | 414 | 431) && bodiless).then_some(status)
}

impl Watched {
    /// Hold back `head` if it is hyper's answer to a head it could not parse
    /// (reported as written: the accept loop answers in its place).
    fn held_back(&self, head: &[u8]) -> bool {
        match hyper_parse_error_answer(&self.activity, head) {
            Some(status) => {
                self.activity.unparsed_head.store(status, Ordering::Release);
                true
            }
            None => false,
        }
    }

    /// Whether an answer is held back: the socket stays open for it.
    fn holding(&self) -> bool {
        self.activity.unparsed_head.load(Ordering::Acquire) != 0
    }
}

impl AsyncWrite for Watched {
    fn poll_write(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        if this.holding() || this.held_back(buf) {
            return Poll::Ready(Ok(buf.len()));
        }
        let result = this.with_stream(|stream| stream.poll_write(cx, buf));
        this.written(result)
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        self.get_mut().with_stream(|stream| stream.poll_flush(cx))
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        if this.holding() {
            return Poll::Ready(Ok(())); // the accept loop closes it after its answer
        }
        this.with_stream(|stream| stream.poll_shutdown(cx))
    }

    fn poll_write_vectored(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        let total = bufs.iter().map(|b| b.len()).sum();
        let first = bufs
            .iter()
            .find(|b| !b.is_empty())
            .map_or(&[][..], |b| &b[..]);
        if this.holding()
            || (bufs.iter().filter(|b| !b.is_empty()).count() == 1 && this.held_back(first))
        {
            return Poll::Ready(Ok(total));
        }
        let result = this.with_stream(|stream| stream.poll_write_vectored(cx, bufs));
        this.written(result)
    }

    fn is_write_vectored(&self) -> bool {
        // A TCP stream's answer, whether it is still in place or taken.
        true
    }
}
