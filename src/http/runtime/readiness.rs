//! Whether the service wants new traffic: read by `/readyz`, turned off by
//! the process when shutdown begins.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Whether the service wants new traffic: a flag shared between the handlers
/// and the process, which turns it off when shutdown begins (clones share it).
#[derive(Debug, Clone, Default)]
pub struct Readiness {
    draining: Arc<AtomicBool>,
}

impl Readiness {
    /// Ready (not draining).
    pub fn new() -> Self {
        Readiness::default()
    }

    /// From now on `/readyz` answers 503 `draining`.
    pub fn start_draining(&self) {
        self.draining.store(true, Ordering::Release);
    }

    /// Whether shutdown has begun.
    pub fn is_draining(&self) -> bool {
        self.draining.load(Ordering::Acquire)
    }
}
