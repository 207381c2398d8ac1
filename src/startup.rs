//! Binding, serving and graceful shutdown.

mod accept;

pub use accept::{ConnectionLimits, REFUSAL_SLOTS};

use crate::config::Config;
use crate::http::{app, AppState};
use std::time::Duration;
use tokio::net::TcpListener;

/// A bound, not yet serving, application.
pub struct Application {
    listener: TcpListener,
    config: Config,
}

impl Application {
    /// Bind `config.bind` (port 0 picks a free port).
    pub async fn bind(config: Config) -> std::io::Result<Application> {
        let listener = TcpListener::bind(config.bind).await?;
        Ok(Application { listener, config })
    }

    /// The address actually bound.
    pub fn local_addr(&self) -> std::io::Result<std::net::SocketAddr> {
        self.listener.local_addr()
    }

    /// Serve until `shutdown` resolves, then let in-flight requests finish
    /// (for at most the configured grace period).
    pub async fn serve_until<F>(self, shutdown: F) -> std::io::Result<()>
    where
        F: std::future::Future<Output = ()> + Send + 'static,
    {
        let grace = Duration::from_millis(self.config.shutdown_grace_ms);
        let limits = ConnectionLimits {
            header_read_timeout: Duration::from_millis(self.config.header_read_timeout_ms),
            idle_timeout: Duration::from_millis(self.config.idle_timeout_ms),
            max_connections: self.config.max_connections as usize,
        };
        let router = app(AppState::new(&self.config));
        let stop = async move {
            shutdown.await;
            tracing::info!("shutdown requested: finishing in-flight requests");
        };
        let server = tokio::spawn(accept::serve(self.listener, router, limits, stop, grace));
        server.await.unwrap_or(Ok(()))
    }

    /// Serve until SIGTERM or Ctrl-C.
    pub async fn serve(self) -> std::io::Result<()> {
        self.serve_until(shutdown_signal()).await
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
