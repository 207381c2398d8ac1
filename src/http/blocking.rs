//! Running solver work: on tokio's blocking pool, bounded by a semaphore, or,
//! for work of a few microseconds, right on the async worker.

use super::error::ApiError;
use std::sync::Arc;
use tokio::sync::Semaphore;

/// A bound on concurrent solver computations.
#[derive(Debug, Clone)]
pub struct SolverPool {
    permits: Arc<Semaphore>,
}

impl SolverPool {
    /// At most `max_concurrent` computations at once; others wait (bounded by
    /// the request timeout).
    pub fn new(max_concurrent: usize) -> Self {
        SolverPool {
            permits: Arc::new(Semaphore::new(max_concurrent.max(1))),
        }
    }

    /// Run `work` on the blocking pool. A panic inside becomes a 500.
    pub async fn run<T, F>(&self, work: F) -> Result<T, ApiError>
    where
        F: FnOnce() -> Result<T, ApiError> + Send + 'static,
        T: Send + 'static,
    {
        let permit = self
            .permits
            .clone()
            .acquire_owned()
            .await
            .map_err(ApiError::internal)?;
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
    pub fn run_small<T, F>(&self, work: F) -> Result<T, ApiError>
    where
        F: FnOnce() -> Result<T, ApiError>,
    {
        work()
    }
}
