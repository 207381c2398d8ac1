//! The HTTP layer's settings: a plain value, filled by the process layer from
//! its flags (`crate::config`), or by tests directly. Each default is written
//! here once; the flags take their defaults from these constants.

use crate::solver::trajectory::Limits;
use std::time::Duration;

/// Default of [`Settings::solver_slots`].
pub const DEFAULT_SOLVER_SLOTS: u32 = 16;
/// Default of [`Settings::solver_queue`].
pub const DEFAULT_SOLVER_QUEUE: u32 = 64;
/// Default of [`Settings::body_limit`], in bytes.
pub const DEFAULT_BODY_LIMIT: usize = 64 * 1024;
/// Default of [`Settings::max_batch_states`]: a million states, about 24 MB
/// as Arrow columns.
pub const DEFAULT_MAX_BATCH_STATES: u64 = 1_000_000;
/// Default of [`Settings::batch_body_limit`], in bytes: the limit's million
/// states as Arrow (24 MB) with room, or about 700 000 as JSON; a request at
/// this size and at the state limit stays within the response budget.
pub const DEFAULT_BATCH_BODY_LIMIT: usize = 48 * 1024 * 1024;
/// Default of [`Settings::request_timeout`], in milliseconds.
pub const DEFAULT_REQUEST_TIMEOUT_MS: u64 = 10_000;
/// Default of [`Settings::cors_origins`]: any origin.
pub const DEFAULT_CORS_ORIGINS: &str = "*";
/// Default of [`Settings::response_budget_bytes`]: the Deployment's 256 Mi
/// memory limit minus the baseline and the allocator's slack.
pub const DEFAULT_RESPONSE_BUDGET_BYTES: u64 = 128 * 1024 * 1024;
/// Default of [`Settings::cache_max_age`], in seconds: one day.
pub const DEFAULT_CACHE_MAX_AGE_S: u64 = 86_400;

/// What the router and its handlers need to know.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Solver computations running at once on the blocking pool.
    pub solver_slots: usize,
    /// Requests that may wait for a solver slot; more get 503 `overloaded`.
    pub solver_queue: usize,
    /// Largest request body, in bytes (larger: 413).
    pub body_limit: usize,
    /// Most states of one `POST /envelopes` (more: 422 `out_of_range`).
    pub max_batch_states: u64,
    /// Largest body of `POST /envelopes`, in bytes (larger: 413).
    pub batch_body_limit: usize,
    /// Time limit of a request (exceeded: 503 `timeout`); also the budget of
    /// a trajectory's predicted cost.
    pub request_timeout: Duration,
    /// Origins allowed by CORS: `*` for any, or a comma-separated list.
    pub cors_origins: String,
    /// Also allow cross-origin POST, not only GET/HEAD.
    pub cors_allow_post: bool,
    /// Most samples of one trajectory.
    pub max_samples: u64,
    /// Longest three-wave trajectory, in pulsation periods.
    pub max_pulsation_periods: f64,
    /// Longest cubic or full-model trajectory, in pendular periods.
    pub max_pendular_periods: f64,
    /// Bytes of large response bodies in flight.
    pub response_budget_bytes: u64,
    /// How long browsers and CDNs may keep a GET answer
    /// (`Cache-Control: public, max-age`).
    pub cache_max_age: Duration,
    /// Mount the fault-injection routes (robustness tests only).
    pub fault_routes: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            solver_slots: DEFAULT_SOLVER_SLOTS as usize,
            solver_queue: DEFAULT_SOLVER_QUEUE as usize,
            body_limit: DEFAULT_BODY_LIMIT,
            max_batch_states: DEFAULT_MAX_BATCH_STATES,
            batch_body_limit: DEFAULT_BATCH_BODY_LIMIT,
            request_timeout: Duration::from_millis(DEFAULT_REQUEST_TIMEOUT_MS),
            cors_origins: DEFAULT_CORS_ORIGINS.to_string(),
            cors_allow_post: false,
            max_samples: Limits::DEFAULT.max_samples,
            max_pulsation_periods: Limits::DEFAULT.max_pulsation_periods,
            max_pendular_periods: Limits::DEFAULT.max_pendular_periods,
            response_budget_bytes: DEFAULT_RESPONSE_BUDGET_BYTES,
            cache_max_age: Duration::from_secs(DEFAULT_CACHE_MAX_AGE_S),
            fault_routes: false,
        }
    }
}

impl Settings {
    /// The limits of a trajectory request: its cost may take the request's
    /// whole time limit.
    pub fn trajectory_limits(&self) -> Limits {
        Limits {
            max_samples: self.max_samples,
            max_pulsation_periods: self.max_pulsation_periods,
            max_pendular_periods: self.max_pendular_periods,
            time_budget_s: self.request_timeout.as_secs_f64(),
        }
    }
}
