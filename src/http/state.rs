//! `AppState`: what the handlers share (the solver pool, the limits, the
//! readiness, the response budget) and the settings the app was built from.

use crate::http::runtime::budget::ResponseBudget;
use crate::http::runtime::readiness::Readiness;
use crate::http::runtime::solver_pool::SolverPool;
use crate::http::settings::Settings;
use std::sync::Arc;

/// What the handlers share, and the settings the app was built from.
#[derive(Debug, Clone)]
pub struct AppState {
    /// Bounded access to the blocking pool.
    pub solver: SolverPool,
    /// Limits on the work of a trajectory request (from the settings).
    pub limits: crate::solver::trajectory::Limits,
    /// Readiness for `/readyz`; the process turns it off when it begins to
    /// shut down.
    pub readiness: Readiness,
    /// Bytes of large responses in flight.
    pub responses: ResponseBudget,
    /// The settings: the limits handlers check and the layers' settings,
    /// read where they are used (never copied field by field).
    pub settings: Arc<Settings>,
}

impl AppState {
    /// State for the given settings.
    pub fn new(settings: &Settings) -> Self {
        AppState {
            solver: SolverPool::new(settings.solver_slots, settings.solver_queue),
            limits: settings.trajectory_limits(),
            readiness: Readiness::new(),
            responses: ResponseBudget::new(settings.response_budget_bytes),
            settings: Arc::new(settings.clone()),
        }
    }
}
