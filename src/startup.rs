//! Binding, serving and graceful shutdown.

mod accept;

pub use accept::{ConnectionLimits, REFUSAL_SLOTS};

use crate::config::Config;
use crate::http::{app, AppState};
use std::time::Duration;
use tokio::net::TcpListener;

/// Connections the kernel may hold complete but not yet accepted (capped by
/// `net.core.somaxconn`). tokio's default, 1024, overflowed under a burst of
/// 2 000 connects: the kernel then drops SYNs, and a client, even a health
/// probe, waits for its 1 s retransmission.
const LISTEN_BACKLOG: u32 = 4096;

/// A bound, not yet serving, application.
pub struct Application {
    listener: TcpListener,
    config: Config,
}

impl Application {
    /// Bind `config.bind` (port 0 picks a free port).
    pub async fn bind(config: Config) -> std::io::Result<Application> {
        let socket = if config.bind.is_ipv4() {
            tokio::net::TcpSocket::new_v4()?
        } else {
            tokio::net::TcpSocket::new_v6()?
        };
        socket.set_reuseaddr(true)?;
        socket.bind(config.bind)?;
        let listener = socket.listen(LISTEN_BACKLOG)?;
        Ok(Application { listener, config })
    }

    /// The address actually bound.
    pub fn local_addr(&self) -> std::io::Result<std::net::SocketAddr> {
        self.listener.local_addr()
    }

    /// Serve until `shutdown` resolves; then answer `/readyz` with 503
    /// `draining` while still serving for the shutdown delay, then stop
    /// accepting and let in-flight requests finish (for at most the grace
    /// period).
    pub async fn serve_until<F>(self, shutdown: F) -> std::io::Result<()>
    where
        F: std::future::Future<Output = ()> + Send + 'static,
    {
        let grace = Duration::from_millis(self.config.shutdown_grace_ms);
        let limits = ConnectionLimits {
            header_read_timeout: Duration::from_millis(self.config.header_read_timeout_ms),
            idle_timeout: Duration::from_millis(self.config.idle_timeout_ms),
            write_timeout: Duration::from_millis(self.config.write_timeout_ms),
            max_connections: self.config.max_connections as usize,
        };
        let delay = Duration::from_millis(self.config.shutdown_delay_ms);
        let state = AppState::new(&self.config);
        let readiness = state.readiness.clone();
        let router = app(state);
        let stop = async move {
            shutdown.await;
            readiness.start_draining();
            tracing::info!(
                ?delay,
                "shutdown requested: /readyz answers 503 draining; still serving for the delay"
            );
            tokio::time::sleep(delay).await;
        };
        let server = tokio::spawn(accept::serve(self.listener, router, limits, stop, grace));
        server_outcome(server.await)
    }

    /// Serve until SIGTERM or Ctrl-C.
    pub async fn serve(self) -> std::io::Result<()> {
        self.serve_until(shutdown_signal()).await
    }
}

/// What the server task's end means for the process: its own result, or an
/// error if it panicked or was cancelled (never a clean exit). The caller
/// (`main`) logs the error and exits non-zero.
fn server_outcome(
    joined: Result<std::io::Result<()>, tokio::task::JoinError>,
) -> std::io::Result<()> {
    match joined {
        Ok(result) => result,
        Err(e) if e.is_panic() => Err(std::io::Error::other(format!(
            "the server task panicked: {e}"
        ))),
        Err(e) => Err(std::io::Error::other(format!(
            "the server task did not finish: {e}"
        ))),
    }
}

/// Resolves on Ctrl-C or (on Unix) SIGTERM.
pub async fn shutdown_signal() {
    let ctrl_c = async {
        if tokio::signal::ctrl_c().await.is_err() {
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut signal) => {
                signal.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = terminate => {},
    }
}

#[cfg(test)]
mod tests {
    use super::server_outcome;

    #[tokio::test]
    async fn a_server_task_that_panics_is_an_error() {
        let joined = tokio::spawn(async { panic!("accept loop bug") }).await;
        let outcome = server_outcome(joined);
        let error = outcome.expect_err("a panic reported as a clean exit");
        assert!(error.to_string().contains("accept loop bug"), "{error}");
    }

    #[tokio::test]
    async fn a_server_task_that_fails_is_that_error() {
        let joined = tokio::spawn(async { Err(std::io::Error::other("listener broke")) }).await;
        let error = server_outcome(joined).expect_err("failure reported as success");
        assert_eq!(error.to_string(), "listener broke");
    }

    #[tokio::test]
    async fn a_server_task_that_ends_well_is_ok() {
        let joined = tokio::spawn(async { Ok(()) }).await;
        assert!(server_outcome(joined).is_ok());
    }
}
