//! Shared helpers: the router, requests, JSON bodies, and a spawned server.

use axum::body::Body;
use axum::http::{Request, StatusCode};
use http_body_util::BodyExt;
use serde_json::Value;
use swinging_spring::http::{app, AppState, Settings};
use swinging_spring::startup::{Application, ServeSettings};
use tower::ServiceExt;

/// A response: status, content type, JSON body (or `Value::Null` if not JSON).
pub struct Reply {
    pub status: StatusCode,
    pub content_type: String,
    pub json: Value,
    /// The body as text (lossy UTF-8).
    pub text: String,
    pub headers: axum::http::HeaderMap,
}

/// Send `request` through a fresh router.
pub async fn send(request: Request<Body>) -> Reply {
    send_with(Settings::default(), request).await
}

/// Send `request` through a router built with `settings`.
pub async fn send_with(settings: Settings, request: Request<Body>) -> Reply {
    let response = app(AppState::new(&settings))
        .oneshot(request)
        .await
        .expect("infallible");
    let status = response.status();
    let headers = response.headers().clone();
    let content_type = headers
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_string();
    let bytes = body_bytes(response).await;
    let json = serde_json::from_slice(&bytes).unwrap_or(Value::Null);
    Reply {
        status,
        content_type,
        json,
        text: String::from_utf8_lossy(&bytes).into_owned(),
        headers,
    }
}

/// `GET uri`.
pub async fn get(uri: &str) -> Reply {
    send(Request::get(uri).body(Body::empty()).expect("request")).await
}

/// `GET uri` through a fresh router, expecting 200: the headers and the body
/// as text (for SVG, HTML, scripts).
pub async fn get_text(uri: &str) -> (axum::http::HeaderMap, String) {
    let response = app(AppState::new(&Settings::default()))
        .oneshot(Request::get(uri).body(Body::empty()).expect("request"))
        .await
        .expect("infallible");
    assert_eq!(response.status(), StatusCode::OK, "{uri}");
    let headers = response.headers().clone();
    let bytes = body_bytes(response).await;
    (headers, String::from_utf8(bytes.to_vec()).expect("utf-8"))
}

/// The whole body of a response.
async fn body_bytes(response: axum::response::Response) -> bytes::Bytes {
    response
        .into_body()
        .collect()
        .await
        .expect("body")
        .to_bytes()
}

/// `POST uri` with a JSON body.
pub async fn post_json(uri: &str, body: &str) -> Reply {
    send(
        Request::post(uri)
            .header("content-type", "application/json")
            .body(Body::from(body.to_string()))
            .expect("request"),
    )
    .await
}

/// A number at a JSON pointer.
pub fn num(value: &Value, pointer: &str) -> f64 {
    value
        .pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("no number at {pointer} in {value}"))
}

/// Assert the JSON error envelope: status, code and (optionally) field.
pub fn assert_error(reply: &Reply, status: StatusCode, code: &str, field: Option<&str>) {
    assert_eq!(reply.status, status, "{}", reply.json);
    assert!(
        reply.content_type.starts_with("application/json"),
        "{}",
        reply.content_type
    );
    assert_eq!(reply.json["error"]["code"], code, "{}", reply.json);
    assert!(reply.json["error"]["message"]
        .as_str()
        .is_some_and(|m| !m.is_empty()));
    // A field names an input, or is null: never the empty name.
    let named = &reply.json["error"]["field"];
    assert!(
        named.is_null() || named.as_str().is_some_and(|f| !f.is_empty()),
        "{}",
        reply.json
    );
    if let Some(field) = field {
        assert_eq!(reply.json["error"]["field"], field, "{}", reply.json);
    }
}

/// A service on a free port of 127.0.0.1, and a client for it (zero2prod's
/// `spawn_app`): `TestApp::spawn().await.get("/healthz")`.
#[derive(Clone)]
pub struct TestApp {
    /// `http://127.0.0.1:PORT`.
    pub address: String,
    /// A client with its own connection pool.
    pub client: reqwest::Client,
}

impl TestApp {
    /// A service with the default settings.
    pub async fn spawn() -> TestApp {
        TestApp::spawn_with(Settings::default()).await
    }

    /// A service with `settings`.
    pub async fn spawn_with(settings: Settings) -> TestApp {
        let serve = ServeSettings {
            bind: "127.0.0.1:0".parse().expect("address"),
            ..ServeSettings::DEFAULT
        };
        let application = Application::bind(serve, settings).await.expect("bind");
        let addr = application.local_addr().expect("address");
        tokio::spawn(application.serve_until(std::future::pending()));
        TestApp {
            address: format!("http://{addr}"),
            client: reqwest::Client::new(),
        }
    }

    /// The URL of `path_and_query`.
    pub fn url(&self, path_and_query: &str) -> String {
        format!("{}{path_and_query}", self.address)
    }

    /// `GET path_and_query`, sent.
    pub async fn get(&self, path_and_query: &str) -> reqwest::Response {
        self.client
            .get(self.url(path_and_query))
            .send()
            .await
            .unwrap_or_else(|e| panic!("GET {path_and_query}: {e}"))
    }

    /// `POST path` with a JSON body, sent.
    pub async fn post_json(&self, path: &str, body: &serde_json::Value) -> reqwest::Response {
        self.client
            .post(self.url(path))
            .json(body)
            .send()
            .await
            .unwrap_or_else(|e| panic!("POST {path}: {e}"))
    }
}
