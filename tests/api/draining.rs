//! While draining, every answer closes its connection (`Connection: close`),
//! whatever its status; before, none does.

use axum::body::Body;
use axum::http::Request;
use swinging_spring::http::{app, AppState, Settings};
use tower::ServiceExt;

async fn connection_headers(state: &AppState) -> Vec<(String, u16, Option<String>)> {
    let mut seen = Vec::new();
    for uri in [
        "/healthz",
        "/readyz",
        "/envelope?n=1&j=0.3&h=0.05",
        "/envelope?n=0&j=0&h=0",
        "/nowhere",
    ] {
        let request = Request::get(uri).body(Body::empty()).expect("request");
        let response = app(state.clone())
            .oneshot(request)
            .await
            .expect("infallible");
        let connection = response
            .headers()
            .get("connection")
            .and_then(|v| v.to_str().ok())
            .map(str::to_owned);
        seen.push((uri.to_owned(), response.status().as_u16(), connection));
    }
    seen
}

#[tokio::test]
async fn every_answer_closes_its_connection_once_draining_has_begun() {
    let state = AppState::new(&Settings::default());
    for (uri, status, connection) in connection_headers(&state).await {
        assert_eq!(connection, None, "{uri} ({status}) before draining");
    }
    state.readiness.start_draining();
    let seen = connection_headers(&state).await;
    let statuses: Vec<u16> = seen.iter().map(|(_, status, _)| *status).collect();
    assert_eq!(statuses, [200, 503, 200, 422, 404]);
    for (uri, status, connection) in seen {
        assert_eq!(
            connection.as_deref(),
            Some("close"),
            "{uri} ({status}) while draining"
        );
    }
}
