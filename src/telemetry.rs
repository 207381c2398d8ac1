//! Logging through `tracing`, as text or JSON, written to stderr by a
//! background thread through a bounded, lossy buffer: a log sink that stalls
//! (a full pipe nobody reads) loses lines, never requests. The lines lost are
//! counted ([`dropped_log_lines`], `log_lines_dropped_total` in `/metrics`).

use std::sync::OnceLock;
use std::time::Duration;
use tracing_appender::non_blocking::{ErrorCounter, NonBlockingBuilder, WorkerGuard};
use tracing_subscriber::EnvFilter;

/// Log output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LogFormat {
    /// Human-readable lines.
    Text,
    /// One JSON object per line.
    Json,
}

/// Lines buffered for the writer thread before new ones are dropped. At info,
/// a request logs one line of ~250 bytes, so the buffer holds at most ~2 MB
/// and absorbs a sink's pause of a few tenths of a second at full load
/// (~40 000 requests/s); a longer stall costs lines, not memory. (The
/// library's default, 128 000 lines, could hold ~30 MB.)
pub const LOG_BUFFER_LINES: usize = 8_192;

/// How long [`Logging::flush`] waits for the buffered lines to be written at
/// shutdown before giving up on a stalled sink.
pub const FLUSH_LIMIT: Duration = Duration::from_secs(2);

/// How long [`report_failure`] waits for its message to reach stderr before
/// giving up on a stalled sink.
pub const FAILURE_MESSAGE_LIMIT: Duration = Duration::from_secs(1);

static DROPPED: OnceLock<ErrorCounter> = OnceLock::new();

/// Write `message` (and a line end) to stderr, waiting at most
/// [`FAILURE_MESSAGE_LIMIT`]: for the last words of a process that is about
/// to exit with a failure status (bad flags, an address in use), which must
/// exit even when stderr is a full pipe nobody reads. The write runs on a
/// thread of its own, left blocked behind when the limit passes (the exit
/// ends it); the message is then lost. Setting `O_NONBLOCK` on stderr instead
/// would change the flags of a file description shared with the parent (a
/// shell's terminal).
pub fn report_failure(message: &str) {
    let mut text = message.trim_end().to_owned();
    text.push('\n');
    let (done, written) = std::sync::mpsc::channel();
    let spawned = std::thread::Builder::new()
        .name("failure-message".into())
        .spawn(move || {
            use std::io::Write;
            let _ = std::io::stderr().write_all(text.as_bytes());
            let _ = done.send(());
        });
    if spawned.is_ok() {
        let _ = written.recv_timeout(FAILURE_MESSAGE_LIMIT);
    }
}

/// Log lines dropped so far because the buffer was full (0 when the
/// non-blocking writer is not installed).
pub fn dropped_log_lines() -> u64 {
    DROPPED
        .get()
        .map_or(0, |counter| counter.dropped_lines() as u64)
}

/// The installed logging; keep it alive while the service runs, then call
/// [`Logging::flush`] after the runtime has shut down.
#[must_use = "dropping it stops the log writer"]
#[derive(Debug)]
pub struct Logging {
    guard: Option<WorkerGuard>,
}

impl Logging {
    /// Write what is buffered, waiting at most [`FLUSH_LIMIT`] (the writer's
    /// own shutdown waits ~1.1 s and may then print a notice to stdout, which
    /// could block on a stalled pipe: it runs on a thread of its own, left
    /// behind when the limit passes).
    pub fn flush(mut self) {
        let Some(guard) = self.guard.take() else {
            return;
        };
        let (done, finished) = std::sync::mpsc::channel();
        let spawned = std::thread::Builder::new()
            .name("log-flush".into())
            .spawn(move || {
                drop(guard);
                let _ = done.send(());
            });
        if spawned.is_ok() {
            let _ = finished.recv_timeout(FLUSH_LIMIT);
        }
    }
}

/// Install the global subscriber. `RUST_LOG`, when set, overrides `filter`.
/// If a subscriber is already installed (tests), it is kept and nothing else
/// happens.
pub fn init(format: LogFormat, filter: &str) -> Logging {
    let filter = EnvFilter::try_from_default_env()
        .or_else(|_| EnvFilter::try_new(filter))
        .unwrap_or_else(|_| EnvFilter::new("info"));
    let (writer, guard) = NonBlockingBuilder::default()
        .lossy(true)
        .buffered_lines_limit(LOG_BUFFER_LINES)
        .thread_name("log-writer")
        .finish(std::io::stderr());
    let counter = writer.error_counter();
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_writer(writer);
    let installed = match format {
        LogFormat::Text => builder.try_init(),
        LogFormat::Json => builder.json().flatten_event(true).try_init(),
    };
    if installed.is_ok() {
        let _ = DROPPED.set(counter);
        Logging { guard: Some(guard) }
    } else {
        // Another subscriber was first: this writer is unused, let it go.
        drop(guard);
        Logging { guard: None }
    }
}
