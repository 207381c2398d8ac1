//! Process configuration: command-line flags, each with an environment twin.

use clap::{Parser, Subcommand, ValueEnum};
use std::net::SocketAddr;

/// The swinging-spring service.
#[derive(Debug, Clone, Parser)]
#[command(name = "swinging-spring", version, about)]
pub struct Cli {
    /// What to do (default: serve).
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Settings of the service.
    #[command(flatten)]
    pub config: Config,
}

/// Subcommands.
#[derive(Debug, Clone, Subcommand)]
pub enum Command {
    /// Serve HTTP (the default).
    Serve,
    /// Print the OpenAPI document (regenerates `openapi/openapi.json`).
    Openapi,
    /// GET `/healthz` of the service at `--bind` (as seen from inside its
    /// container: `0.0.0.0` means loopback) and exit 0 if it answers 200
    /// within 2 s, 1 otherwise. For container health checks without a shell.
    Healthcheck,
}

/// Log output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LogFormat {
    /// Human-readable lines.
    Text,
    /// One JSON object per line.
    Json,
}

/// Settings of the service.
#[derive(Debug, Clone, Parser)]
pub struct Config {
    /// Address to listen on.
    #[arg(long, env = "SPRING_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,
    /// Log format.
    #[arg(long, env = "SPRING_LOG_FORMAT", value_enum, default_value = "text")]
    pub log_format: LogFormat,
    /// Log filter (tracing-subscriber `EnvFilter` syntax); `RUST_LOG` overrides it.
    #[arg(long, env = "SPRING_LOG", default_value = "info")]
    pub log: String,
    /// Maximum number of solver computations running at once on the blocking pool.
    #[arg(long, env = "SPRING_MAX_CONCURRENT_SOLVES", default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub max_concurrent_solves: u32,
    /// Requests that may wait for a solver slot when all are busy; more are
    /// refused at once (503 `overloaded`, `Retry-After: 1`).
    #[arg(long, env = "SPRING_MAX_QUEUED_SOLVES", default_value_t = 64, value_parser = clap::value_parser!(u32).range(0..=100_000))]
    pub max_queued_solves: u32,
    /// Threads of tokio's blocking pool.
    #[arg(long, env = "SPRING_MAX_BLOCKING_THREADS", default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub max_blocking_threads: u32,
    /// Largest accepted request body, in bytes (larger: 413).
    #[arg(long, env = "SPRING_BODY_LIMIT", default_value_t = 64 * 1024)]
    pub body_limit: usize,
    /// Time limit of a request, in milliseconds (exceeded: 503).
    #[arg(long, env = "SPRING_REQUEST_TIMEOUT_MS", default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(1..))]
    pub request_timeout_ms: u64,
    /// Origins allowed by CORS: `*` for any, or a comma-separated list.
    #[arg(long, env = "SPRING_CORS_ORIGINS", default_value = "*")]
    pub cors_origins: String,
    /// Also allow cross-origin POST (JSON bodies), not only GET/HEAD.
    #[arg(long, env = "SPRING_CORS_ALLOW_POST", default_value_t = false)]
    pub cors_allow_post: bool,
    /// Most samples of one trajectory request.
    #[arg(long, env = "SPRING_MAX_SAMPLES", default_value_t = 100_000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub max_samples: u64,
    /// Longest three-wave trajectory, in pulsation periods.
    #[arg(long, env = "SPRING_MAX_PULSATION_PERIODS", default_value_t = 10_000.0)]
    pub max_pulsation_periods: f64,
    /// Longest cubic or full-model trajectory, in pendular periods 2π/ω_R.
    #[arg(long, env = "SPRING_MAX_PENDULAR_PERIODS", default_value_t = 100_000.0)]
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
    /// Budget, in bytes, of the large response bodies in flight (trajectories,
    /// maps): each reserves its predicted size before any work and holds its
    /// body's size until the body is sent; past it, 503 `overloaded` with
    /// `Retry-After`. Size it to the memory limit minus the baseline and the
    /// allocator's slack.
    #[arg(long, env = "SPRING_RESPONSE_BUDGET_BYTES", default_value_t = 128 * 1024 * 1024, value_parser = clap::value_parser!(u64).range(1024..))]
    pub response_budget_bytes: u64,
    /// Grace period for in-flight requests after SIGTERM / Ctrl-C, in milliseconds.
    #[arg(long, env = "SPRING_SHUTDOWN_GRACE_MS", default_value_t = 20_000)]
    pub shutdown_grace_ms: u64,
    /// After SIGTERM / Ctrl-C, time to keep accepting and serving while
    /// `/readyz` answers 503 `draining` (so load balancers stop sending new
    /// traffic), in milliseconds; then the listener closes and the grace
    /// period begins.
    #[arg(long, env = "SPRING_SHUTDOWN_DELAY_MS", default_value_t = 0)]
    pub shutdown_delay_ms: u64,
    /// Time a client has to send a complete request head (request line and
    /// headers), in milliseconds: from the connection's accept, or from the
    /// first byte of a later request on a kept-alive connection. Exceeded:
    /// the connection is closed.
    #[arg(long, env = "SPRING_HEADER_READ_TIMEOUT_MS", default_value_t = 5_000, value_parser = clap::value_parser!(u64).range(1..))]
    pub header_read_timeout_ms: u64,
    /// A kept-alive connection with no request for this long, in
    /// milliseconds, is closed.
    #[arg(long, env = "SPRING_IDLE_TIMEOUT_MS", default_value_t = 60_000, value_parser = clap::value_parser!(u64).range(1..))]
    pub idle_timeout_ms: u64,
    /// Time a response may wait, in milliseconds, for a client that accepts
    /// none of its bytes (its socket stays full); exceeded: the connection is
    /// closed. A client reading slowly but steadily is never cut.
    #[arg(long, env = "SPRING_WRITE_TIMEOUT_MS", default_value_t = 30_000, value_parser = clap::value_parser!(u64).range(1..))]
    pub write_timeout_ms: u64,
    /// Most connections open at once; more are refused at once (a minimal
    /// 503 `overloaded` with `Retry-After: 1`, then closed). Keep it below the
    /// process's limit of open files (`ulimit -n`, often 1024).
    #[arg(long, env = "SPRING_MAX_CONNECTIONS", default_value_t = 768, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub max_connections: u32,
}

impl Default for Config {
    /// The defaults of the flags (as if run with no arguments and no environment).
    fn default() -> Self {
        Config {
            bind: SocketAddr::from(([127, 0, 0, 1], 8080)),
            log_format: LogFormat::Text,
            log: "info".to_string(),
            max_concurrent_solves: 16,
            max_queued_solves: 64,
            max_blocking_threads: 16,
            body_limit: 64 * 1024,
            request_timeout_ms: 10_000,
            cors_origins: "*".to_string(),
            cors_allow_post: false,
            max_samples: 100_000,
            max_pulsation_periods: 10_000.0,
            max_pendular_periods: 100_000.0,
            enable_fault_routes: false,
            response_budget_bytes: 128 * 1024 * 1024,
            shutdown_grace_ms: 20_000,
            shutdown_delay_ms: 0,
            header_read_timeout_ms: 5_000,
            idle_timeout_ms: 60_000,
            write_timeout_ms: 30_000,
            max_connections: 768,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Config::default()` lists the same defaults as the clap attributes
    /// (when no `SPRING_*` variable is set).
    #[test]
    fn default_matches_the_flag_defaults() {
        if std::env::vars().any(|(k, _)| k.starts_with("SPRING_")) {
            eprintln!("SPRING_* set in the environment: not comparable");
            return;
        }
        let parsed = Cli::try_parse_from(["swinging-spring"]).expect("no arguments");
        assert_eq!(
            format!("{:?}", parsed.config),
            format!("{:?}", Config::default())
        );
    }
}
