//! The HTTP layer's settings: a plain value, [`Settings`], filled from its
//! flags ([`SettingsFlags`], which the process's `crate::config` flattens into
//! its own), or by tests directly. Each default is written here once; the
//! flags take their defaults from these constants. A new limit is a field of
//! both, its default, and the check where a handler reads it.

use crate::solver::lanes::KernelPath;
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
/// Default of [`Settings::response_budget_bytes`] in tests and the library
/// (the binary derives its own from its memory limit, `crate::memory`).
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
    /// Bytes of working memory of the requests in flight.
    pub response_budget_bytes: u64,
    /// How long browsers and CDNs may keep a GET answer
    /// (`Cache-Control: public, max-age`).
    pub cache_max_age: Duration,
    /// Mount the fault-injection routes (robustness tests only).
    pub fault_routes: bool,
    /// The kernel that evaluates batches and maps (every path gives the
    /// same bits; they differ in speed).
    pub kernel: KernelPath,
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
            kernel: KernelPath::fastest(),
        }
    }
}

/// The flags of [`Settings`], each with its environment twin (the README's
/// configuration table lists them; a test compares).
#[derive(Debug, Clone, clap::Args)]
pub struct SettingsFlags {
    /// Maximum number of solver computations running at once on the blocking pool.
    #[arg(long, env = "SPRING_MAX_CONCURRENT_SOLVES", default_value_t = DEFAULT_SOLVER_SLOTS, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub max_concurrent_solves: u32,
    /// Requests that may wait for a solver slot when all are busy; more are
    /// refused at once (503 `overloaded`, `Retry-After: 1`).
    #[arg(long, env = "SPRING_MAX_QUEUED_SOLVES", default_value_t = DEFAULT_SOLVER_QUEUE, value_parser = clap::value_parser!(u32).range(0..=100_000))]
    pub max_queued_solves: u32,
    /// Largest accepted request body, in bytes (larger: 413).
    #[arg(long, env = "SPRING_BODY_LIMIT", default_value_t = DEFAULT_BODY_LIMIT)]
    pub body_limit: usize,
    /// Most states of one `POST /envelopes` (more: 422).
    #[arg(long, env = "SPRING_MAX_BATCH_STATES", default_value_t = DEFAULT_MAX_BATCH_STATES, value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    pub max_batch_states: u64,
    /// Largest body of `POST /envelopes`, in bytes (larger: 413).
    #[arg(long, env = "SPRING_BATCH_BODY_LIMIT", default_value_t = DEFAULT_BATCH_BODY_LIMIT)]
    pub batch_body_limit: usize,
    /// Time limit of a request, in milliseconds (exceeded: 503).
    #[arg(long, env = "SPRING_REQUEST_TIMEOUT_MS", default_value_t = DEFAULT_REQUEST_TIMEOUT_MS, value_parser = clap::value_parser!(u64).range(1..))]
    pub request_timeout_ms: u64,
    /// Origins allowed by CORS: `*` for any, or a comma-separated list.
    #[arg(long, env = "SPRING_CORS_ORIGINS", default_value = DEFAULT_CORS_ORIGINS)]
    pub cors_origins: String,
    /// Also allow cross-origin POST (JSON bodies), not only GET/HEAD.
    #[arg(long, env = "SPRING_CORS_ALLOW_POST", default_value_t = false)]
    pub cors_allow_post: bool,
    /// Most samples of one trajectory request.
    #[arg(long, env = "SPRING_MAX_SAMPLES", default_value_t = Limits::DEFAULT.max_samples, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub max_samples: u64,
    /// Longest three-wave trajectory, in pulsation periods.
    #[arg(long, env = "SPRING_MAX_PULSATION_PERIODS", default_value_t = Limits::DEFAULT.max_pulsation_periods)]
    pub max_pulsation_periods: f64,
    /// Longest cubic or full-model trajectory, in pendular periods 2π/ω_R.
    #[arg(long, env = "SPRING_MAX_PENDULAR_PERIODS", default_value_t = Limits::DEFAULT.max_pendular_periods)]
    pub max_pendular_periods: f64,
    /// Mount the fault-injection routes `/_fault/panic` and `/_fault/sleep`
    /// (for the robustness tests only; never enable in production).
    #[arg(
        long,
        env = "SPRING_ENABLE_FAULT_ROUTES",
        default_value_t = false,
        hide = true
    )]
    pub enable_fault_routes: bool,
    /// Budget, in bytes, of the working memory of the requests in flight
    /// (decoded bodies, computations, answers until sent): each large request
    /// reserves its predicted working memory before any work and holds its
    /// answer's size until it is sent; past it, 503 `overloaded` with
    /// `Retry-After`. `auto`: from the memory limit of the process's cgroup
    /// (the limit less its memory at rest, the connections' share and the
    /// allocator's; SECURITY.md, "Memory"), or 128 MiB without a limit.
    #[arg(long, env = "SPRING_RESPONSE_BUDGET_BYTES", default_value = "auto", value_parser = parse_budget)]
    pub response_budget_bytes: BudgetFlag,
    /// How long browsers and CDNs may keep a GET answer, in seconds
    /// (`Cache-Control: public, max-age`, with a strong `ETag` for
    /// revalidation); every GET answer is a pure function of its URL.
    #[arg(long, env = "SPRING_CACHE_MAX_AGE_S", default_value_t = DEFAULT_CACHE_MAX_AGE_S, value_parser = clap::value_parser!(u64).range(0..=31_536_000))]
    pub cache_max_age_s: u64,
    /// The kernel of `POST /envelopes` and `/map`: `auto` (the fastest this
    /// CPU runs), `scalar`, `avx2`, `avx2-pairs` or `avx512`. Every path
    /// answers the same bits; a path this CPU does not run is refused at
    /// start.
    #[arg(long, env = "SPRING_KERNEL", default_value = "auto", value_parser = parse_kernel)]
    pub kernel: KernelPath,
}

/// `--response-budget-bytes`: derived from the memory limit, or given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BudgetFlag {
    /// From the process's memory limit (`crate::memory::budget`).
    Auto,
    /// This many bytes.
    Bytes(u64),
}

/// `--response-budget-bytes`: `auto`, or at least 1 KiB.
fn parse_budget(value: &str) -> Result<BudgetFlag, String> {
    if value == "auto" {
        return Ok(BudgetFlag::Auto);
    }
    match value.parse::<u64>() {
        Ok(bytes) if bytes >= 1024 => Ok(BudgetFlag::Bytes(bytes)),
        Ok(_) => Err("at least 1024 bytes, or auto".to_string()),
        Err(_) => Err(format!("`{value}` is neither a number of bytes nor auto")),
    }
}

/// `--kernel`: `auto` or a path's name, which this CPU must run.
fn parse_kernel(name: &str) -> Result<KernelPath, String> {
    let runs = || {
        KernelPath::available()
            .iter()
            .map(|path| path.name())
            .collect::<Vec<_>>()
            .join(", ")
    };
    if name == "auto" {
        return Ok(KernelPath::fastest());
    }
    match KernelPath::ALL.into_iter().find(|path| path.name() == name) {
        Some(path) if path.is_available() => Ok(path),
        Some(_) => Err(format!(
            "this CPU does not run `{name}`; it runs auto, {}",
            runs()
        )),
        None => Err(format!(
            "no kernel `{name}`; this CPU runs auto, {}",
            runs()
        )),
    }
}

impl SettingsFlags {
    /// The settings the flags say, with a budget of `response_budget_bytes`
    /// (the flag's, or the process's own when it says `auto`).
    pub fn settings(&self, response_budget_bytes: u64) -> Settings {
        Settings {
            solver_slots: self.max_concurrent_solves as usize,
            solver_queue: self.max_queued_solves as usize,
            body_limit: self.body_limit,
            max_batch_states: self.max_batch_states,
            batch_body_limit: self.batch_body_limit,
            request_timeout: Duration::from_millis(self.request_timeout_ms),
            cors_origins: self.cors_origins.clone(),
            cors_allow_post: self.cors_allow_post,
            max_samples: self.max_samples,
            max_pulsation_periods: self.max_pulsation_periods,
            max_pendular_periods: self.max_pendular_periods,
            response_budget_bytes,
            cache_max_age: Duration::from_secs(self.cache_max_age_s),
            fault_routes: self.enable_fault_routes,
            kernel: self.kernel,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `--response-budget-bytes`: `auto`, or a number of bytes of at least
    /// 1 KiB; anything else refused.
    #[test]
    fn budget_flags_are_auto_or_bytes() {
        assert_eq!(parse_budget("auto"), Ok(BudgetFlag::Auto));
        assert_eq!(parse_budget("1024"), Ok(BudgetFlag::Bytes(1024)));
        assert_eq!(
            parse_budget("134217728"),
            Ok(BudgetFlag::Bytes(134_217_728))
        );
        assert!(parse_budget("1023").is_err());
        assert!(parse_budget("Auto").is_err());
        assert!(parse_budget("-1").is_err());
    }

    /// `--kernel`: `auto` is the fastest path, a name the CPU runs is that
    /// path, and anything else is refused with the paths it does run.
    #[test]
    fn kernel_names_parse_or_are_refused_with_what_runs() {
        assert_eq!(parse_kernel("auto"), Ok(KernelPath::fastest()));
        assert_eq!(parse_kernel("scalar"), Ok(KernelPath::Scalar));
        let unknown = parse_kernel("sse9").expect_err("no such path");
        assert!(unknown.contains("no kernel `sse9`"), "{unknown}");
        assert!(unknown.contains("auto, scalar"), "{unknown}");
        for path in KernelPath::ALL {
            match parse_kernel(path.name()) {
                Ok(parsed) => assert!(parsed == path && path.is_available()),
                Err(refused) => {
                    assert!(!path.is_available(), "{refused}");
                    assert!(refused.contains("this CPU does not run"), "{refused}");
                }
            }
        }
    }
}
