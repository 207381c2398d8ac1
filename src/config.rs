//! Process configuration: command-line flags, each with an environment twin.
//! Their defaults are the constants of the layers that use them
//! ([`ServeSettings::DEFAULT`] here; the HTTP layer's flags are its own,
//! [`SettingsFlags`] in `http/settings.rs`); the flags become those layers'
//! plain settings values here.

use crate::http::settings::{BudgetFlag, Settings, SettingsFlags};
use crate::startup::{ConnectionLimits, ServeSettings};
pub use crate::telemetry::LogFormat;
use clap::{Parser, Subcommand};
use std::net::SocketAddr;
use std::time::Duration;

/// The swinging-spring service.
#[derive(Debug, Clone, Parser)]
#[command(name = "swinging-spring", version = crate::build_info::version_line(), about)]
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
    Openapi {
        /// Print the OpenAPI 3.0.3 rendering instead (regenerates
        /// `openapi/openapi-3.0.json`; also served at `/openapi-3.0.json`).
        #[arg(long = "v3-0")]
        v3_0: bool,
    },
    /// GET `/healthz` of the service at `--bind` (as seen from inside its
    /// container: `0.0.0.0` means loopback) and exit 0 if it answers 200
    /// within 2 s, 1 otherwise. For container health checks without a shell.
    Healthcheck,
}

/// Settings of the service.
#[derive(Debug, Clone, Parser)]
pub struct Config {
    /// Address to listen on.
    #[arg(long, env = "SPRING_BIND", default_value_t = ServeSettings::DEFAULT.bind)]
    pub bind: SocketAddr,
    /// Log format.
    #[arg(long, env = "SPRING_LOG_FORMAT", value_enum, default_value = "text")]
    pub log_format: LogFormat,
    /// Log filter (tracing-subscriber `EnvFilter` syntax); `RUST_LOG` overrides it.
    #[arg(long, env = "SPRING_LOG", default_value = "info")]
    pub log: String,
    /// Threads of tokio's blocking pool.
    #[arg(long, env = "SPRING_MAX_BLOCKING_THREADS", default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub max_blocking_threads: u32,
    /// Settings of the HTTP layer (`http::settings`).
    #[command(flatten)]
    pub http: SettingsFlags,
    /// Grace period for in-flight requests after SIGTERM / Ctrl-C, in milliseconds.
    #[arg(long, env = "SPRING_SHUTDOWN_GRACE_MS", default_value_t = millis(ServeSettings::DEFAULT.shutdown_grace))]
    pub shutdown_grace_ms: u64,
    /// After SIGTERM / Ctrl-C, time to keep accepting and serving while
    /// `/readyz` answers 503 `draining` (so load balancers stop sending new
    /// traffic), in milliseconds; then the listener closes and the grace
    /// period begins.
    #[arg(long, env = "SPRING_SHUTDOWN_DELAY_MS", default_value_t = millis(ServeSettings::DEFAULT.shutdown_delay))]
    pub shutdown_delay_ms: u64,
    /// Time a client has to send a complete request head (request line and
    /// headers), in milliseconds: from the connection's accept, or from the
    /// first byte of a later request on a kept-alive connection. Exceeded:
    /// the connection is closed.
    #[arg(long, env = "SPRING_HEADER_READ_TIMEOUT_MS", default_value_t = millis(ConnectionLimits::DEFAULT.header_read_timeout), value_parser = clap::value_parser!(u64).range(1..))]
    pub header_read_timeout_ms: u64,
    /// A kept-alive connection with no request for this long, in
    /// milliseconds, is closed.
    #[arg(long, env = "SPRING_IDLE_TIMEOUT_MS", default_value_t = millis(ConnectionLimits::DEFAULT.idle_timeout), value_parser = clap::value_parser!(u64).range(1..))]
    pub idle_timeout_ms: u64,
    /// Time a response may wait, in milliseconds, for a client that accepts
    /// none of its bytes (its socket stays full); exceeded: the connection is
    /// closed. A client reading slowly but steadily is never cut.
    #[arg(long, env = "SPRING_WRITE_TIMEOUT_MS", default_value_t = millis(ConnectionLimits::DEFAULT.write_timeout), value_parser = clap::value_parser!(u64).range(1..))]
    pub write_timeout_ms: u64,
    /// Most connections open at once; more are refused at once (a minimal
    /// 503 `overloaded` with `Retry-After: 1`, then closed). Keep it below the
    /// process's limit of open files (`ulimit -n`, often 1024).
    #[arg(long, env = "SPRING_MAX_CONNECTIONS", default_value_t = ConnectionLimits::DEFAULT.max_connections as u32, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub max_connections: u32,
}

/// A duration in whole milliseconds, as the flags take it.
fn millis(d: Duration) -> u64 {
    d.as_millis() as u64
}

impl Config {
    /// The HTTP layer's settings under a memory limit of `limit` bytes (the
    /// process's: `crate::memory::cgroup_limit`), its memory budget derived
    /// from the limit unless the flag gives it; `Err` when the limit leaves
    /// too little.
    pub fn http_settings(&self, limit: Option<u64>) -> Result<Settings, String> {
        let budget = match self.http.response_budget_bytes {
            BudgetFlag::Bytes(bytes) => bytes,
            BudgetFlag::Auto => {
                crate::memory::budget(limit, self.max_connections as usize, self.http.body_limit)?
            }
        };
        Ok(self.http.settings(budget))
    }

    /// Where and how the process serves.
    pub fn serve_settings(&self) -> ServeSettings {
        ServeSettings {
            bind: self.bind,
            connections: ConnectionLimits {
                header_read_timeout: Duration::from_millis(self.header_read_timeout_ms),
                idle_timeout: Duration::from_millis(self.idle_timeout_ms),
                write_timeout: Duration::from_millis(self.write_timeout_ms),
                max_connections: self.max_connections as usize,
            },
            shutdown_delay: Duration::from_millis(self.shutdown_delay_ms),
            shutdown_grace: Duration::from_millis(self.shutdown_grace_ms),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With no flags (and no `SPRING_*` variable) the process runs with the
    /// layers' default settings: the flags add no default of their own.
    #[test]
    fn no_flags_give_the_default_settings() {
        if std::env::vars().any(|(k, _)| k.starts_with("SPRING_")) {
            eprintln!("SPRING_* set in the environment: not comparable");
            return;
        }
        let config = Cli::try_parse_from(["swinging-spring"])
            .expect("no arguments")
            .config;
        assert_eq!(config.http_settings(None), Ok(Settings::default()));
        assert_eq!(config.serve_settings(), ServeSettings::DEFAULT);
    }

    /// The flags reach the settings; the budget is the flag's when given,
    /// else derived from the memory limit with the connections' share.
    #[test]
    fn flags_and_the_memory_limit_make_the_settings() {
        let config = Cli::try_parse_from([
            "swinging-spring",
            "--max-samples",
            "5",
            "--max-connections",
            "512",
        ])
        .expect("flags")
        .config;
        let settings = config.http_settings(Some(256 << 20)).expect("fits");
        assert_eq!(settings.max_samples, 5);
        assert_eq!(settings.response_budget_bytes, 120 << 20);
        let given = Cli::try_parse_from(["swinging-spring", "--response-budget-bytes", "4096"])
            .expect("flags")
            .config;
        assert_eq!(
            given
                .http_settings(Some(256 << 20))
                .map(|s| s.response_budget_bytes),
            Ok(4096)
        );
        assert!(config.http_settings(Some(64 << 20)).is_err());
    }

    /// The README's configuration table lists every visible flag with its
    /// environment twin and its default, and nothing else.
    #[test]
    fn the_readme_documents_every_flag_and_its_default() {
        use clap::CommandFactory;
        let readme = include_str!("../README.md");
        let rows: Vec<Vec<String>> = readme
            .lines()
            .filter(|line| line.starts_with("| `--"))
            .map(|line| {
                line.split('|')
                    .map(|cell| cell.trim().trim_matches('`').to_string())
                    .filter(|cell| !cell.is_empty())
                    .collect()
            })
            .collect();
        let command = Cli::command();
        let flags: Vec<_> = command
            .get_arguments()
            .filter(|arg| !arg.is_hide_set())
            .filter_map(|arg| arg.get_long().map(|long| (long, arg)))
            .filter(|(long, _)| *long != "help" && *long != "version")
            .collect();
        for (long, arg) in &flags {
            let flag = format!("--{long}");
            let row = rows
                .iter()
                .find(|row| row[0] == flag)
                .unwrap_or_else(|| panic!("{flag} is not in the README's table"));
            let env = arg.get_env().map(|e| e.to_string_lossy().into_owned());
            assert_eq!(Some(&row[1]), env.as_ref(), "{flag}: environment twin");
            let default: Vec<_> = arg
                .get_default_values()
                .iter()
                .map(|v| v.to_string_lossy().into_owned())
                .collect();
            assert_eq!(vec![row[2].clone()], default, "{flag}: default");
        }
        assert_eq!(
            rows.len(),
            flags.len(),
            "the README lists flags that do not exist"
        );
    }
}
