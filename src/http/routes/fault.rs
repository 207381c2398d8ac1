//! Fault-injection routes for the robustness tests, mounted only with
//! `--enable-fault-routes` (never in the API document, off by default):
//! `GET /_fault/panic` panics inside a handler, `GET /_fault/sleep?ms=N` answers
//! after `N` ms (at most 60 000), a slow request for the graceful-shutdown test.

use axum::extract::Query;
use axum::routing::get;
use axum::Router;
use serde::Deserialize;
use std::time::Duration;

#[derive(Debug, Deserialize)]
struct Sleep {
    ms: u64,
}

async fn panic() -> &'static str {
    panic!("fault injected by GET /_fault/panic")
}

async fn sleep(Query(q): Query<Sleep>) -> String {
    let ms = q.ms.min(60_000);
    tokio::time::sleep(Duration::from_millis(ms)).await;
    format!("slept {ms} ms\n")
}

/// The fault routes.
pub fn routes<S: Clone + Send + Sync + 'static>() -> Router<S> {
    Router::new()
        .route("/_fault/panic", get(panic))
        .route("/_fault/sleep", get(sleep))
}
