//! Request heads hyper cannot parse, sent to the binary on raw sockets: each
//! is answered with hyper's status (400, 414, 431) and the service's JSON
//! error body, `Connection: close`, then the connection closes; a request
//! that parses, before one that does not on the same connection, is answered
//! as usual first.

use crate::support::Service;
use std::io::{Read, Write};
use std::net::SocketAddr;
use std::time::Duration;

/// Send `bytes`, close the sending side, and read everything until the
/// service closes.
fn exchange(addr: SocketAddr, bytes: &[u8]) -> String {
    let mut stream = std::net::TcpStream::connect(addr).expect("connect");
    stream
        .set_read_timeout(Some(Duration::from_secs(10)))
        .expect("timeout");
    stream.write_all(bytes).expect("send");
    let _ = stream.shutdown(std::net::Shutdown::Write);
    let mut reply = Vec::new();
    stream.read_to_end(&mut reply).expect("read until closed");
    String::from_utf8_lossy(&reply).into_owned()
}

/// The last answer of `reply`: its status, lower-cased head and JSON body.
fn last_answer(reply: &str) -> (u16, String, serde_json::Value) {
    let start = reply.rfind("HTTP/1.1 ").expect("an answer");
    let (head, body) = reply[start..]
        .split_once("\r\n\r\n")
        .expect("a head and a body");
    let status = head[9..12].parse().expect("a status");
    let json = serde_json::from_str(body).unwrap_or(serde_json::Value::Null);
    (status, head.to_lowercase(), json)
}

#[test]
fn heads_hyper_cannot_parse_get_its_status_with_the_json_error_body() {
    let service = Service::start(&[]);
    let headers: String = (0..101).map(|i| format!("x-h{i}: 1\r\n")).collect();
    let cases: Vec<(&str, Vec<u8>, u16, &str)> = vec![
        (
            "a header line without a colon",
            b"GET /healthz HTTP/1.1\r\nHost: t\r\nno colon here\r\n\r\n".to_vec(),
            400,
            "bad_request",
        ),
        (
            "a space in the method",
            b"G T /healthz HTTP/1.1\r\nHost: t\r\n\r\n".to_vec(),
            400,
            "bad_request",
        ),
        (
            "an unknown version",
            b"GET /healthz HTTP/7.3\r\nHost: t\r\n\r\n".to_vec(),
            400,
            "bad_request",
        ),
        (
            "a NUL in a header value",
            b"GET /healthz HTTP/1.1\r\nHost: t\r\nx-a: a\0b\r\n\r\n".to_vec(),
            400,
            "bad_request",
        ),
        (
            "a control byte in the target",
            b"GET /heal\x01thz HTTP/1.1\r\nHost: t\r\n\r\n".to_vec(),
            400,
            "bad_request",
        ),
        (
            "a target of 70 000 bytes",
            format!("GET /{} HTTP/1.1\r\nHost: t\r\n\r\n", "a".repeat(70_000)).into_bytes(),
            414,
            "uri_too_long",
        ),
        (
            "101 headers",
            format!("GET /healthz HTTP/1.1\r\nHost: t\r\n{headers}\r\n").into_bytes(),
            431,
            "head_too_large",
        ),
        (
            "a header of 2 000 000 bytes",
            format!(
                "GET /healthz HTTP/1.1\r\nHost: t\r\nx-big: {}\r\n\r\n",
                "b".repeat(2_000_000)
            )
            .into_bytes(),
            431,
            "head_too_large",
        ),
    ];
    for (what, bytes, status, code) in cases {
        let reply = exchange(service.addr, &bytes);
        assert_eq!(
            reply.matches("HTTP/1.1 ").count(),
            1,
            "{what}: one answer: {reply}"
        );
        let (got, head, json) = last_answer(&reply);
        assert_eq!(got, status, "{what}: {reply}");
        assert!(
            head.contains("\r\ncontent-type: application/json"),
            "{what}: {head}"
        );
        assert!(head.contains("\r\nconnection: close"), "{what}: {head}");
        assert!(
            head.contains("\r\ncache-control: no-store"),
            "{what}: {head}"
        );
        assert_eq!(json["error"]["code"], code, "{what}: {reply}");
        assert!(
            json["error"]["message"]
                .as_str()
                .is_some_and(|m| !m.is_empty()),
            "{what}"
        );
        assert!(json["error"]["field"].is_null(), "{what}");
    }
}

#[test]
fn a_request_that_parses_is_answered_before_the_one_after_it_that_does_not() {
    let service = Service::start(&[]);
    let reply = exchange(
        service.addr,
        b"GET /healthz HTTP/1.1\r\nHost: t\r\n\r\nGET /healthz HTTP/1.1\r\nHost: t\r\nbroken\r\n\r\n",
    );
    assert_eq!(reply.matches("HTTP/1.1 ").count(), 2, "{reply}");
    assert!(reply.starts_with("HTTP/1.1 200 OK\r\n"), "{reply}");
    assert!(reply.contains(r#"{"status":"ok"}"#), "{reply}");
    let (status, _, json) = last_answer(&reply);
    assert_eq!(status, 400, "{reply}");
    assert_eq!(json["error"]["code"], "bad_request", "{reply}");
    // The service is alive and answers a new connection as usual.
    let again = exchange(
        service.addr,
        b"GET /healthz HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n",
    );
    assert!(again.starts_with("HTTP/1.1 200 OK\r\n"), "{again}");
}
