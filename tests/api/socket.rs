//! Over a real socket: a server on port 0, reached with reqwest.

use crate::helpers::spawn_app;

#[tokio::test]
async fn envelope_and_precession_over_tcp() {
    let base = spawn_app().await;
    let client = reqwest::Client::new();
    let health = client
        .get(format!("{base}/healthz"))
        .send()
        .await
        .expect("healthz");
    assert_eq!(health.status(), 200);
    let ready = client
        .get(format!("{base}/readyz"))
        .send()
        .await
        .expect("readyz");
    assert_eq!(ready.status(), 200);
    let reply = client
        .post(format!("{base}/precession"))
        .json(&serde_json::json!({"invariants": {"n": 1, "j": 0.3, "h": 0.05}}))
        .send()
        .await
        .expect("precession");
    assert_eq!(reply.status(), 200);
    assert!(reply.headers().contains_key("x-request-id"));
    let body: serde_json::Value = reply.json().await.expect("json");
    let exact = body["exact"]["rad"].as_f64().expect("rad");
    let envelope: serde_json::Value = client
        .get(format!("{base}/envelope?n=1&j=0.3&h=0.05"))
        .send()
        .await
        .expect("envelope")
        .json()
        .await
        .expect("json");
    assert_eq!(envelope["precession"]["rad"].as_f64(), Some(exact));
    let bad = client
        .get(format!("{base}/envelope?n=1&j=0.5&h=0.2"))
        .send()
        .await
        .expect("envelope");
    assert_eq!(bad.status(), 422);
}

#[tokio::test]
async fn responses_are_gzipped_on_request() {
    let base = spawn_app().await;
    let reply = reqwest::Client::new()
        .get(format!("{base}/openapi.json"))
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
    let base = spawn_app().await;
    let reply = reqwest::Client::new()
        .get(format!("{base}/healthz"))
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
