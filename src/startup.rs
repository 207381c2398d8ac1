//! Binding, serving and graceful shutdown.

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
        let router = app(AppState::new(&self.config));
        let (stopped_tx, stopped_rx) = tokio::sync::oneshot::channel::<()>();
        let signal = async move {
            shutdown.await;
            tracing::info!("shutdown requested: finishing in-flight requests");
            let _ = stopped_tx.send(());
        };
        let server = axum::serve(self.listener, router).with_graceful_shutdown(signal);
        let server = tokio::spawn(async move { server.await });
        tokio::pin!(server);
        tokio::select! {
            result = &mut server => return result.unwrap_or(Ok(())),
            _ = stopped_rx => {}
        }
        match tokio::time::timeout(grace, &mut server).await {
            Ok(result) => result.unwrap_or(Ok(())),
            Err(_) => {
                tracing::warn!(?grace, "grace period over: dropping remaining connections");
                Ok(())
            }
        }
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
