//! `/metrics`: Prometheus text with request counts and latency histograms per
//! endpoint.

use crate::helpers::TestApp;

#[tokio::test]
async fn metrics_count_requests_per_route_and_time_them() {
    let app = TestApp::spawn().await;
    for _ in 0..3 {
        assert_eq!(app.get("/envelope?n=1&j=0.3&h=0.05").await.status(), 200);
    }
    assert_eq!(app.get("/envelope?n=1&j=2&h=0").await.status(), 422);
    let reply = app.get("/metrics").await;
    assert_eq!(reply.status(), 200);
    assert!(reply.headers()["content-type"]
        .to_str()
        .unwrap_or("")
        .starts_with("text/plain"));
    let text = reply.text().await.expect("text");
    let count = |status: &str| -> f64 {
        text.lines()
            .find(|l| {
                l.starts_with("http_requests_total{")
                    && l.contains(r#"route="/envelope""#)
                    && l.contains(&format!(r#"status="{status}""#))
                    && l.contains(r#"method="GET""#)
            })
            .and_then(|l| l.rsplit(' ').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.0)
    };
    // Other tests of this binary share the process-wide recorder: at least ours.
    assert!(count("200") >= 3.0, "{text}");
    assert!(count("422") >= 1.0, "{text}");
    assert!(
        text.lines()
            .any(|l| l.starts_with("http_request_duration_seconds_bucket{")
                && l.contains(r#"route="/envelope""#)
                && l.contains(r#"le="0.001""#)),
        "{text}"
    );
    assert!(
        text.contains("http_request_duration_seconds_count{"),
        "{text}"
    );
}

/// `log_lines_dropped_total` is always exposed (0 here: these tests do not
/// log through the lossy writer), so an alert on it has a series to watch.
#[tokio::test]
async fn metrics_report_dropped_log_lines() {
    let text = TestApp::spawn()
        .await
        .get("/metrics")
        .await
        .text()
        .await
        .expect("text");
    assert!(
        text.contains("# TYPE log_lines_dropped_total counter"),
        "{text}"
    );
    let value: Option<f64> = text
        .lines()
        .find(|l| l.starts_with("log_lines_dropped_total "))
        .and_then(|l| l.rsplit(' ').next())
        .and_then(|v| v.parse().ok());
    assert_eq!(value, Some(0.0), "{text}");
}
