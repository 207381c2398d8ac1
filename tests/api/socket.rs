//! Over a real socket: a server on port 0, reached with reqwest.

use crate::helpers::TestApp;

#[tokio::test]
async fn envelope_and_precession_over_tcp() {
    let app = TestApp::spawn().await;
    assert_eq!(app.get("/healthz").await.status(), 200);
    assert_eq!(app.get("/readyz").await.status(), 200);
    let reply = app
        .post_json(
            "/precession",
            &serde_json::json!({"invariants": {"n": 1, "j": 0.3, "h": 0.05}}),
        )
        .await;
    assert_eq!(reply.status(), 200);
    assert!(reply.headers().contains_key("x-request-id"));
    let body: serde_json::Value = reply.json().await.expect("json");
    let exact = body["exact"]["rad"].as_f64().expect("rad");
    let envelope: serde_json::Value = app
        .get("/envelope?n=1&j=0.3&h=0.05")
        .await
        .json()
        .await
        .expect("json");
    assert_eq!(envelope["precession"]["rad"].as_f64(), Some(exact));
    assert_eq!(app.get("/envelope?n=1&j=0.5&h=0.2").await.status(), 422);
}

#[tokio::test]
async fn responses_are_gzipped_on_request() {
    let app = TestApp::spawn().await;
    let reply = app
        .client
        .get(app.url("/openapi.json"))
        .header("accept-encoding", "gzip")
        .send()
        .await
        .expect("openapi");
    assert_eq!(reply.status(), 200);
    assert_eq!(
        reply
            .headers()
            .get("content-encoding")
            .and_then(|v| v.to_str().ok()),
        Some("gzip")
    );
}

#[tokio::test]
async fn cors_allows_any_origin_to_get() {
    let app = TestApp::spawn().await;
    let reply = app
        .client
        .get(app.url("/healthz"))
        .header("origin", "https://teaching.example")
        .send()
        .await
        .expect("healthz");
    assert_eq!(
        reply
            .headers()
            .get("access-control-allow-origin")
            .and_then(|v| v.to_str().ok()),
        Some("*")
    );
}
