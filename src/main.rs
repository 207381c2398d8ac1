//! The `swinging-spring` binary: parse flags, then serve (or print the OpenAPI document).

use clap::Parser;
use swinging_spring::config::{Cli, Command};
use swinging_spring::startup::Application;

// The global allocator of the binary: jemalloc by default (after floods it keeps
// less memory than glibc's per-thread arenas, and steadily; BENCHMARKS.md,
// "Memory allocator").

#[cfg(feature = "mimalloc")]
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[cfg(all(feature = "jemalloc", not(feature = "mimalloc")))]
#[global_allocator]
static GLOBAL: tikv_jemallocator::Jemalloc = tikv_jemallocator::Jemalloc;

/// jemalloc's options, read at its start (its `malloc_conf`; the
/// `_RJEM_MALLOC_CONF` environment variable still overrides them): freed
/// pages go back to the kernel at once, so that the resident memory follows
/// the memory budget's reservations. With jemalloc's default decay (10 s) the
/// attacks of `tests/process/memory_limit.rs` under the Deployment's 256 MiB
/// peaked at 238 MiB, with these at 126 MiB (SECURITY.md, "Memory").
#[cfg(all(feature = "jemalloc", not(feature = "mimalloc")))]
#[unsafe(export_name = "_rjem_malloc_conf")]
static MALLOC_CONF: &[u8; 34] = b"dirty_decay_ms:0,muzzy_decay_ms:0\0";

fn main() -> std::process::ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // `--help` and `--version` (on stdout, exit 0) as clap prints them.
        Err(e) if !e.use_stderr() => e.exit(),
        // Bad flags: the message must not block the exit on a stalled stderr.
        Err(e) => {
            swinging_spring::telemetry::report_failure(&e.render().to_string());
            return std::process::ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    match cli.command {
        Some(Command::Openapi { v3_0 }) => {
            let document = if v3_0 {
                swinging_spring::http::openapi_3_0_json()
            } else {
                swinging_spring::http::openapi_json()
            };
            println!("{document}");
            std::process::ExitCode::SUCCESS
        }
        Some(Command::Healthcheck) => {
            match swinging_spring::healthcheck::healthy(cli.config.bind) {
                Ok(()) => std::process::ExitCode::SUCCESS,
                Err(reason) => {
                    swinging_spring::telemetry::report_failure(&format!("unhealthy: {reason}"));
                    std::process::ExitCode::FAILURE
                }
            }
        }
        Some(Command::Serve) | None => serve(cli.config),
    }
}

fn serve(config: swinging_spring::config::Config) -> std::process::ExitCode {
    let logging = swinging_spring::telemetry::init(config.log_format, &config.log);
    // The first line: what this binary is.
    tracing::info!(
        version = swinging_spring::build_info::VERSION,
        commit = swinging_spring::build_info::commit(),
        tree = swinging_spring::build_info::tree(),
        "starting swinging-spring"
    );
    swinging_spring::http::internals::report_dropped_log_lines(
        swinging_spring::telemetry::dropped_log_lines,
    );
    let code = run(config);
    // After the runtime has shut down: write what the log buffer still holds
    // (bounded wait, the sink may be stalled).
    logging.flush();
    code
}

fn run(config: swinging_spring::config::Config) -> std::process::ExitCode {
    swinging_spring::startup::open_files::prepare(config.max_connections as usize);
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .max_blocking_threads(config.max_blocking_threads as usize)
        .build();
    let runtime = match runtime {
        Ok(rt) => rt,
        Err(e) => {
            swinging_spring::telemetry::report_failure(&format!("cannot start the runtime: {e}"));
            return std::process::ExitCode::FAILURE;
        }
    };
    let result = runtime.block_on(async move {
        let memory_limit = swinging_spring::memory::cgroup_limit();
        let settings = config
            .http_settings(memory_limit)
            .map_err(std::io::Error::other)?;
        tracing::info!(
            memory_limit,
            budget = settings.response_budget_bytes,
            "memory budget of the requests in flight"
        );
        let kernel = settings.kernel.name();
        let app = Application::bind(config.serve_settings(), settings).await?;
        tracing::info!(addr = %app.local_addr()?, kernel, "listening");
        app.serve().await
    });
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            tracing::error!(error = %e, "server failed");
            // Bounded: stderr may be a full pipe (a stalled log collector).
            swinging_spring::telemetry::report_failure(&format!("swinging-spring: {e}"));
            std::process::ExitCode::FAILURE
        }
    }
}
