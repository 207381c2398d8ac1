//! Binding, serving and graceful shutdown.

mod accept;
pub mod open_files;

pub use accept::{ConnectionLimits, PROBE_SLOTS, REFUSAL_SLOTS};

use crate::http::{app, AppState, Settings};
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::time::Duration;
use tokio::net::TcpListener;

/// How the process serves: where it listens, its connection limits, and how
/// it shuts down. The flags take their defaults from [`ServeSettings::DEFAULT`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ServeSettings {
    /// Address to listen on (port 0: a free port).
    pub bind: SocketAddr,
    /// Limits on connections.
    pub connections: ConnectionLimits,
    /// After the shutdown signal, time to keep serving while `/readyz`
    /// answers 503 `draining`.
    pub shutdown_delay: Duration,
    /// Then, time in-flight requests have to finish.
    pub shutdown_grace: Duration,
}

impl ServeSettings {
    /// The flags' defaults: `127.0.0.1:8080`, [`ConnectionLimits::DEFAULT`],
    /// no drain delay, 20 s of grace.
    pub const DEFAULT: ServeSettings = ServeSettings {
        bind: SocketAddr::new(IpAddr::V4(Ipv4Addr::new(127, 0, 0, 1)), 8080),
        connections: ConnectionLimits::DEFAULT,
        shutdown_delay: Duration::ZERO,
        shutdown_grace: Duration::from_millis(20_000),
    };
}

impl Default for ServeSettings {
    fn default() -> Self {
        ServeSettings::DEFAULT
    }
}

/// Connections the kernel may hold complete but not yet accepted (capped by
/// `net.core.somaxconn`). tokio's default, 1024, overflowed under a burst of
/// 2 000 connects: the kernel then drops SYNs, and a client, even a health
/// probe, waits for its 1 s retransmission.
const LISTEN_BACKLOG: u32 = 4096;

/// A bound, not yet serving, application.
pub struct Application {
    listener: TcpListener,
    serve: ServeSettings,
    settings: Settings,
}

impl Application {
    /// Bind `serve.bind` (port 0 picks a free port) for the HTTP layer with
    /// `settings`.
    pub async fn bind(serve: ServeSettings, settings: Settings) -> std::io::Result<Application> {
        let socket = if serve.bind.is_ipv4() {
            tokio::net::TcpSocket::new_v4()?
        } else {
            tokio::net::TcpSocket::new_v6()?
        };
        socket.set_reuseaddr(true)?;
        socket.bind(serve.bind)?;
        let listener = socket.listen(LISTEN_BACKLOG)?;
        Ok(Application {
            listener,
            serve,
            settings,
        })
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
        let ServeSettings {
            connections: limits,
            shutdown_delay: delay,
            shutdown_grace: grace,
            ..
        } = self.serve;
        let state = AppState::new(&self.settings);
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
