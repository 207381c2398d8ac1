//! Request bodies are taken uncompressed: a `Content-Encoding` other than
//! `identity` is a 415 naming the coding (with `Accept-Encoding: identity`),
//! on every route that reads a body, before the body is read.

use crate::helpers::{assert_error, send};
use axum::body::Body;
use axum::http::{Request, StatusCode};
use std::io::Write;

const STATE: &str = r#"{"invariants": {"n": 1, "j": 0.3, "h": 0.05}}"#;

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut encoder = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    encoder.write_all(bytes).expect("gzip");
    encoder.finish().expect("gzip")
}

fn post(uri: &str, encoding: &str, body: Vec<u8>) -> Request<Body> {
    Request::post(uri)
        .header("content-type", "application/json")
        .header("content-encoding", encoding)
        .body(Body::from(body))
        .expect("request")
}

#[tokio::test]
async fn a_gzip_body_is_refused_with_415_naming_the_coding_not_misread() {
    let reply = send(post("/envelope", "gzip", gzip(STATE.as_bytes()))).await;
    assert_error(
        &reply,
        StatusCode::UNSUPPORTED_MEDIA_TYPE,
        "unsupported_media_type",
        None,
    );
    let message = reply.json["error"]["message"].as_str().unwrap_or("");
    assert!(message.contains("gzip"), "{message}");
    assert_eq!(
        reply.headers.get("accept-encoding").map(|v| v.as_bytes()),
        Some(&b"identity"[..])
    );
}

#[tokio::test]
async fn every_coding_but_identity_is_refused_on_the_batch_route_too() {
    let batch = br#"{"n": [1], "j": [0.3], "h": [0.05]}"#.to_vec();
    for coding in ["br", "deflate", "GZIP", "identity, gzip", "zstd"] {
        let reply = send(post("/envelopes", coding, batch.clone())).await;
        assert_error(
            &reply,
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported_media_type",
            None,
        );
    }
}

#[tokio::test]
async fn an_identity_coding_is_the_body_as_sent() {
    let reply = send(post("/envelope", "identity", STATE.as_bytes().to_vec())).await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.text);
    assert!(
        reply.json["precession"]["rad"].is_number(),
        "{}",
        reply.text
    );
}
