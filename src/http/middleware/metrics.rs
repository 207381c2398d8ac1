//! `/metrics`: request counts and latency histograms per endpoint, in the
//! Prometheus text format (`metrics` + `metrics-exporter-prometheus`), and
//! `log_lines_dropped_total`: the log lines lost to a stalled log sink, and
//! `build_info`: what the binary was built from.

use axum::extract::{MatchedPath, Request};
use axum::http::header;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use metrics_exporter_prometheus::{Matcher, PrometheusBuilder, PrometheusHandle};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Latency buckets (seconds): the cheap endpoints answer in microseconds, a
/// large map or trajectory in tens of milliseconds, the limit is 10 s.
const BUCKETS: [f64; 14] = [
    0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 1.0, 2.5, 10.0,
];

/// How often the recorded latency samples are folded into the histograms'
/// buckets when nobody scrapes `/metrics`.
pub const UPKEEP_INTERVAL: Duration = Duration::from_secs(1);

static HANDLE: OnceLock<Option<PrometheusHandle>> = OnceLock::new();

/// The process-wide recorder (installed on first use; `None` if another
/// recorder was installed first, and then `/metrics` says so).
fn handle() -> Option<&'static PrometheusHandle> {
    HANDLE
        .get_or_init(|| {
            let handle = PrometheusBuilder::new()
                .set_buckets_for_metric(
                    Matcher::Full("http_request_duration_seconds".to_string()),
                    &BUCKETS,
                )
                .ok()
                .and_then(|builder| builder.install_recorder().ok())?;
            start_upkeep(handle.clone());
            record_build_info();
            Some(handle)
        })
        .as_ref()
}

/// `build_info{version, commit, dirty} 1`: what the binary was built from
/// (the Prometheus convention: a constant 1, the facts in its labels).
fn record_build_info() {
    metrics::describe_gauge!(
        "build_info",
        "Always 1; its labels say what the binary was built from: the crate's version, the git commit, and whether the tree had uncommitted changes (true, false, unknown)"
    );
    let dirty = match crate::build_info::dirty() {
        Some(dirty) => dirty.to_string(),
        None => "unknown".to_string(),
    };
    metrics::gauge!(
        "build_info",
        "version" => crate::build_info::VERSION,
        "commit" => crate::build_info::commit(),
        "dirty" => dirty
    )
    .set(1.0);
}

/// Fold the recorded samples into the buckets every [`UPKEEP_INTERVAL`], on
/// a thread of its own. A histogram keeps each sample (~20 bytes a request)
/// until they are drained, and `install_recorder`, unlike the exporter's
/// `install`/`build` (which need its HTTP listener or push gateway, not used
/// here), starts no task to drain them: only a scrape of `/metrics` did, so a
/// service nobody scrapes grew with every request it served
/// (metrics-rs/metrics#467). The bucket counts are fixed in size, so memory
/// no longer depends on the number of requests.
fn start_upkeep(handle: PrometheusHandle) {
    let spawned = std::thread::Builder::new()
        .name("metrics-upkeep".into())
        .spawn(move || loop {
            std::thread::sleep(UPKEEP_INTERVAL);
            handle.run_upkeep();
        });
    if let Err(e) = spawned {
        tracing::warn!(error = %e, "cannot start the metrics upkeep thread: latency samples are drained only by scrapes of /metrics");
    }
}

/// Install the recorder (idempotent).
pub fn init() {
    let _ = handle();
}

/// Middleware: count each routed request by method, route template and
/// status, and time it.
pub async fn track(request: Request, next: Next) -> Response {
    let started = Instant::now();
    let method = request.method().as_str().to_owned();
    let route = request
        .extensions()
        .get::<MatchedPath>()
        .map(|p| p.as_str().to_owned())
        .unwrap_or_else(|| "unmatched".to_owned());
    let response = next.run(request).await;
    let status = response.status().as_u16().to_string();
    metrics::counter!("http_requests_total", "method" => method.clone(), "route" => route.clone(), "status" => status)
        .increment(1);
    metrics::histogram!("http_request_duration_seconds", "method" => method, "route" => route)
        .record(started.elapsed().as_secs_f64());
    response
}

/// Where `log_lines_dropped_total` is read from: set once by the process
/// (its log writer's count); 0 until then, as in tests of the router alone.
static DROPPED_LOG_LINES: std::sync::OnceLock<fn() -> u64> = std::sync::OnceLock::new();

/// Report `source()` as `log_lines_dropped_total` (the first call wins).
pub fn report_dropped_log_lines(source: fn() -> u64) {
    let _ = DROPPED_LOG_LINES.set(source);
}

/// `GET /metrics` (Prometheus text exposition format; not in the API document).
pub async fn render() -> Response {
    match handle() {
        Some(handle) => {
            metrics::describe_counter!(
                "log_lines_dropped_total",
                "Log lines dropped because the log buffer was full (a stalled log sink)"
            );
            let dropped = DROPPED_LOG_LINES.get().map_or(0, |source| source());
            metrics::counter!("log_lines_dropped_total").absolute(dropped);
            (
                [
                    (
                        header::CONTENT_TYPE,
                        "text/plain; version=0.0.4; charset=utf-8",
                    ),
                    (header::CACHE_CONTROL, "no-store"),
                ],
                handle.render(),
            )
                .into_response()
        }
        None => (
            axum::http::StatusCode::SERVICE_UNAVAILABLE,
            "metrics recorder unavailable\n",
        )
            .into_response(),
    }
}
