//! `AppState`: what the handlers share (the solver pool, the limits, the
//! readiness, the response budget), plus the settings the layers read.

use crate::http::runtime::budget::ResponseBudget;
use crate::http::runtime::readiness::Readiness;
use crate::http::runtime::solver_pool::SolverPool;
use crate::http::settings::Settings;
use std::time::Duration;

/// Shared state of the handlers, plus the settings the layers need.
#[derive(Debug, Clone)]
pub struct AppState {
    /// Bounded access to the blocking pool.
    pub solver: SolverPool,
    /// Limits on the work of a trajectory request.
    pub limits: crate::solver::trajectory::Limits,
    /// Readiness for `/readyz`; the process turns it off when it begins to
    /// shut down.
    pub readiness: Readiness,
    /// Bytes of large responses in flight.
    pub responses: ResponseBudget,
    /// Most states of one `POST /envelopes`.
    pub max_batch_states: u64,
    /// Largest body of `POST /envelopes`, in bytes.
    pub batch_body_limit: usize,
    pub(crate) body_limit: usize,
    pub(crate) request_timeout: Duration,
    pub(crate) cache_max_age: Duration,
    pub(crate) cors_origins: String,
    pub(crate) cors_allow_post: bool,
    pub(crate) fault_routes: bool,
}

impl AppState {
    /// State for the given settings.
    pub fn new(settings: &Settings) -> Self {
        AppState {
            solver: SolverPool::new(settings.solver_slots, settings.solver_queue),
            limits: settings.trajectory_limits(),
            readiness: Readiness::new(),
            responses: ResponseBudget::new(settings.response_budget_bytes),
            max_batch_states: settings.max_batch_states,
            batch_body_limit: settings.batch_body_limit,
            body_limit: settings.body_limit,
            request_timeout: settings.request_timeout,
            cache_max_age: settings.cache_max_age,
            cors_origins: settings.cors_origins.clone(),
            cors_allow_post: settings.cors_allow_post,
            fault_routes: settings.fault_routes,
        }
    }
}
