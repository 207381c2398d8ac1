//! Running solver work: on tokio's blocking pool, bounded by a semaphore, or,
//! for work of a few microseconds, right on the async worker.

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use tokio::sync::Semaphore;

/// A bound on concurrent solver computations, and on the requests waiting
/// for one: beyond that queue a request is shed at once (503 `overloaded`),
/// so a flood gets fast refusals instead of a pile of requests that would
/// each time out.
#[derive(Debug, Clone)]
pub struct SolverPool {
    permits: Arc<Semaphore>,
    waiting: Arc<AtomicUsize>,
    max_waiting: usize,
}

/// Counts a request as waiting for a permit while it lives.
struct Waiting<'a>(&'a AtomicUsize);

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

impl SolverPool {
    /// At most `max_concurrent` computations at once and `max_waiting`
    /// requests waiting for one (bounded by the request timeout); more are shed.
    pub fn new(max_concurrent: usize, max_waiting: usize) -> Self {
        SolverPool {
            permits: Arc::new(Semaphore::new(max_concurrent.max(1))),
            waiting: Arc::new(AtomicUsize::new(0)),
            max_waiting,
        }
    }

    /// Run `work` on the blocking pool. A panic inside becomes a 500; a full
    /// queue a 503 `overloaded` with `Retry-After`.
    pub async fn run<T, F>(&self, work: F) -> Result<T, ApiError>
    where
        F: FnOnce() -> Result<T, ApiError> + Send + 'static,
        T: Send + 'static,
    {
        let permit = match self.permits.clone().try_acquire_owned() {
            Ok(permit) => permit,
            Err(_) => {
                if self.waiting.fetch_add(1, Ordering::AcqRel) >= self.max_waiting {
                    self.waiting.fetch_sub(1, Ordering::AcqRel);
                    return Err(overloaded());
                }
                let _waiting = Waiting(&self.waiting);
                self.permits
                    .clone()
                    .acquire_owned()
                    .await
                    .map_err(ApiError::internal)?
            }
        };
        tokio::task::spawn_blocking(move || {
            let _permit = permit;
            work()
        })
        .await
        .map_err(ApiError::internal)?
    }

    /// Run `work` of bounded, microsecond cost (one state's envelope or
    /// precession) on the calling async worker. Handing such work to the
    /// blocking pool costs more than the work itself (BENCHMARKS.md, "Blocking
    /// pool or inline"); a panic inside still becomes a 500 (the panic layer).
    pub fn run_inline<T, F>(&self, work: F) -> Result<T, ApiError>
    where
        F: FnOnce() -> Result<T, ApiError>,
    {
        work()
    }
}

/// 503: every solver slot is busy and the queue is full.
fn overloaded() -> ApiError {
    ApiError::new(
        ErrorCode::Overloaded,
        "the service is at its limit of concurrent and queued computations; retry shortly",
    )
    .with_retry_after(1)
}
