//! The working-memory model of every endpoint, checked: each request below
//! (typical and maximum sizes, JSON and Arrow, every picture, the refusals)
//! goes through the app once, and the most bytes it allocated at once (its
//! body included, counted by this binary's global allocator) must not exceed
//! the most the memory budget had reserved at once for it. A request that
//! reserves nothing must stay within `UNRESERVED_REQUEST_BYTES` and the body
//! limit, the share of each connection the budget's arithmetic sets aside
//! (`src/memory.rs`, SECURITY.md).
//!
//! Its own test binary, because the allocator counts every thread's
//! allocations; the cases run one at a time. Bodies arrive in frames of
//! 64 KiB, as hyper delivers them.

#[path = "../support/batches.rs"]
mod batches;
#[path = "../decoders/counting.rs"]
mod counting;

use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use batches::{arrow_batch, json_batch};
use bytes::Bytes;
use counting::{peak_since, PeakScope};
use http_body::Frame;
use http_body_util::BodyExt;
use std::collections::VecDeque;
use std::convert::Infallible;
use std::pin::Pin;
use std::task::{Context, Poll};
use swinging_spring::http::{app, AppState, Settings};
use swinging_spring::memory::UNRESERVED_REQUEST_BYTES;
use tower::ServiceExt;

#[global_allocator]
static ALLOCATOR: counting::Counting = counting::Counting;

const ARROW: &str = "application/vnd.apache.arrow.stream";

/// One request of the table.
struct Case {
    name: String,
    method: &'static str,
    uri: String,
    content_type: Option<&'static str>,
    accept: Option<&'static str>,
    body: Vec<u8>,
}

impl Case {
    fn get(name: &str, uri: &str) -> Self {
        Case {
            name: name.to_string(),
            method: "GET",
            uri: uri.to_string(),
            content_type: None,
            accept: None,
            body: Vec::new(),
        }
    }

    fn post(name: &str, uri: &str, content_type: &'static str, body: Vec<u8>) -> Self {
        Case {
            method: "POST",
            content_type: Some(content_type),
            body,
            ..Case::get(name, uri)
        }
    }

    fn accept(mut self, accept: &'static str) -> Self {
        self.accept = Some(accept);
        self
    }
}

/// What one request took.
struct Measured {
    status: StatusCode,
    answer_bytes: usize,
    /// The most bytes allocated at once while it was served, its body included.
    allocated: u64,
    /// The most bytes the budget had reserved at once.
    reserved: u64,
}

/// Serve `case` once through a fresh app and measure it.
async fn measure(case: Case) -> Measured {
    let state = AppState::new(&Settings::default());
    let budget = state.responses.clone();
    let router = app(state);
    let body_bytes = case.body.len() as u64;
    // The body's frames share its one allocation, made before the scope:
    // its bytes are added to the peak instead.
    let whole = Bytes::from(case.body);
    let frames = (0..whole.len())
        .step_by(64 * 1024)
        .map(|at| whole.slice(at..whole.len().min(at + 64 * 1024)))
        .collect();
    drop(whole);
    let mut request = Request::builder()
        .method(case.method)
        .uri(&case.uri)
        .header(header::CONTENT_LENGTH, body_bytes);
    if let Some(content_type) = case.content_type {
        request = request.header(header::CONTENT_TYPE, content_type);
    }
    if let Some(accept) = case.accept {
        request = request.header(header::ACCEPT, accept);
    }
    let request = request.body(Body::new(Frames(frames))).expect("request");
    let scope = PeakScope::start();
    // The router (documents, routes) outlives the request: a clone serves it.
    let response = router.clone().oneshot(request).await.expect("infallible");
    let status = response.status();
    // Taken frame by frame and each dropped, as hyper writes a body to the
    // socket (collecting it would count the client's copy too).
    let mut body = response.into_body();
    let mut answer_bytes = 0;
    while let Some(frame) = body.frame().await {
        answer_bytes += frame.expect("body").data_ref().map_or(0, Bytes::len);
    }
    drop(body);
    let allocated = peak_since(&scope) as u64 + body_bytes;
    drop(router);
    Measured {
        status,
        answer_bytes,
        allocated,
        reserved: budget.peak_reserved_bytes(),
    }
}

/// A body that yields its frames one by one.
struct Frames(VecDeque<Bytes>);

impl http_body::Body for Frames {
    type Data = Bytes;
    type Error = Infallible;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        _: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, Infallible>>> {
        Poll::Ready(self.0.pop_front().map(|data| Ok(Frame::data(data))))
    }
}

fn cases() -> Vec<Case> {
    let state = "n=1&j=0.3&h=0.05";
    let bob = r#"{"pendulum": {"g": 9.81, "length": 1, "x": 0.02, "y": 0, "z": 0.03, "vx": 0, "vy": 0.01, "vz": 0}}"#;
    let every_field = r#","fields":["n","j","h","h_max","c1_sq","c2_sq","c3_sq","p","p_approx","period","frequency","ep_frequency","precession_rad","precession_deg","precession_rate","m","k_complete","regime","dgc_rad","alternative_rad","optimal_rad","elliptic_parabolic_rad","appendix_c_rad"]"#;
    // The largest JSON batch under the default 48 MiB body limit.
    let json_rows_max = 800_000;
    vec![
        // Requests that reserve nothing.
        Case::get("envelope", &format!("/envelope?{state}")),
        Case::get("precession", &format!("/precession?{state}")),
        Case::get("inverse", "/inverse?n=1&p=0.9&precession_deg=30"),
        Case::get("healthz", "/healthz"),
        Case::get("openapi", "/openapi.json"),
        Case::post(
            "envelope POST, 60 KB of spaces",
            "/envelope",
            "application/json",
            format!(r#"{{"invariants": {{"n": 1, "j": 0.3, "h": 0.05}}{}}}"#, " ".repeat(60_000))
                .into_bytes(),
        ),
        // Maps.
        Case::get("map 60×60 JSON", "/map?nj=60&nh=60"),
        Case::get("map 500×500 JSON", "/map?nj=500&nh=500"),
        Case::get("map 500×500 Arrow", "/map?nj=500&nh=500").accept(ARROW),
        Case::get("map 500×500 JSON p", "/map?nj=500&nh=500&fields=p"),
        // Few arrays: the points and the table's columns at once outweigh the
        // columns and their encoding.
        Case::get("map 500×500 Arrow p", "/map?nj=500&nh=500&fields=p").accept(ARROW),
        // Trajectories.
        Case::get(
            "trajectory 2000 JSON",
            &format!("/trajectory?{state}&periods=2&samples=2000"),
        ),
        Case::get(
            "trajectory 100 000 JSON",
            &format!("/trajectory?{state}&periods=20&samples=100000"),
        ),
        Case::get(
            "trajectory 100 000 CSV",
            &format!("/trajectory?{state}&periods=20&samples=100000"),
        )
        .accept("text/csv"),
        Case::post(
            "trajectory bob full 100 000 JSON",
            "/trajectory",
            "application/json",
            format!(r#"{{"state": {bob}, "model": "full", "periods": 20, "samples": 100000}}"#)
                .into_bytes(),
        ),
        // Batches.
        Case::post(
            "batch 10 000 JSON",
            "/envelopes",
            "application/json",
            json_batch(10_000, "", true),
        ),
        Case::post(
            "batch 100 000 JSON every field",
            "/envelopes",
            "application/json",
            json_batch(100_000, every_field, true),
        ),
        Case::post(
            "batch 100 000 JSON refused rows",
            "/envelopes",
            "application/json",
            json_batch(100_000, "", false),
        ),
        Case::post(
            "batch 1 000 000 JSON refused rows (refused)",
            "/envelopes",
            "application/json",
            json_batch(1_000_000, "", false),
        ),
        Case::post(
            &format!("batch {json_rows_max} JSON"),
            "/envelopes",
            "application/json",
            json_batch(json_rows_max, "", true),
        ),
        Case::post(
            "batch 1 000 000 Arrow",
            "/envelopes",
            ARROW,
            arrow_batch(1_000_000),
        )
        .accept(ARROW),
        Case::post(
            "batch 100 000 Arrow every field",
            &format!("/envelopes?fields={}", "n,j,h,h_max,c1_sq,c2_sq,c3_sq,p,p_approx,period,frequency,ep_frequency,precession_rad,precession_deg,precession_rate,m,k_complete,regime,dgc_rad,alternative_rad,optimal_rad,elliptic_parabolic_rad,appendix_c_rad"),
            ARROW,
            arrow_batch(100_000),
        )
        .accept(ARROW),
        Case::post(
            "batch 1 000 000 Arrow, JSON answer (refused)",
            "/envelopes",
            ARROW,
            arrow_batch(1_000_000),
        ),
        Case::post(
            "batch of 24 000 000 zeros (refused)",
            "/envelopes",
            "application/json",
            format!(r#"{{"n":[{0}],"j":[{0}],"h":[{0}]}}"#, vec!["0"; 8_000_000].join(","))
                .into_bytes(),
        ),
        // Pictures.
        // The smallest grid: its frame, axes and colour bar alone.
        Case::get("plot map 2×2", "/plot/map.svg?quantity=precession&nj=2&nh=2"),
        Case::get("plot map 60×60", "/plot/map.svg?quantity=precession"),
        Case::get(
            "plot map 400×400",
            "/plot/map.svg?quantity=precession&nj=400&nh=400",
        ),
        Case::get(
            "plot map 400×400 error",
            "/plot/map.svg?quantity=error_optimal&nj=400&nh=400",
        ),
        Case::get("plot regimes", "/plot/map.svg?quantity=regimes"),
        Case::get("plot bloom", &format!("/plot/bloom.svg?{state}")),
        Case::get("plot bloom 200 periods", &format!("/plot/bloom.svg?{state}&periods=200")),
        Case::get("plot trajectory", &format!("/plot/trajectory.svg?{state}")),
        Case::get(
            "plot trajectory 50 periods",
            &format!("/plot/trajectory.svg?{state}&periods=50"),
        ),
    ]
}

/// One small request of each kind.
fn warm_up() -> Vec<Case> {
    let state = "n=1&j=0.3&h=0.05";
    vec![
        Case::get("", &format!("/envelope?{state}")),
        Case::get("", &format!("/precession?{state}")),
        Case::get("", "/inverse?n=1&p=0.9&precession_deg=30"),
        Case::get("", "/openapi.json"),
        Case::get("", "/map?nj=20&nh=20"),
        Case::get("", "/map?nj=20&nh=20").accept(ARROW),
        Case::get("", &format!("/trajectory?{state}&samples=100")),
        Case::get("", &format!("/trajectory?{state}&samples=100")).accept("text/csv"),
        Case::post(
            "",
            "/envelopes",
            "application/json",
            json_batch(100, "", true),
        ),
        Case::post("", "/envelopes", ARROW, arrow_batch(100)).accept(ARROW),
        Case::get("", "/plot/map.svg?quantity=error_optimal&nj=20&nh=20"),
        Case::get("", "/plot/map.svg?quantity=regimes"),
        Case::get("", &format!("/plot/bloom.svg?{state}")),
        Case::get("", &format!("/plot/trajectory.svg?{state}")),
    ]
}

#[test]
fn every_request_allocates_at_most_what_it_reserved() {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("runtime");
    runtime.block_on(async {
        // What the first request of a kind sets up once (the thread pools,
        // the kernel's choice, the documents) is not a request's memory.
        for case in warm_up() {
            measure(case).await;
        }
        let mut over = Vec::new();
        eprintln!(
            "{:<46} {:>6} {:>12} {:>12} {:>12}",
            "request", "status", "answer", "allocated", "reserved"
        );
        for case in cases() {
            let name = case.name.clone();
            let m = measure(case).await;
            eprintln!(
                "{name:<46} {:>6} {:>12} {:>12} {:>12}",
                m.status.as_u16(),
                m.answer_bytes,
                m.allocated,
                m.reserved
            );
            let unreserved = UNRESERVED_REQUEST_BYTES + Settings::default().body_limit as u64;
            let allowed = if m.reserved == 0 {
                unreserved
            } else {
                m.reserved
            };
            if m.allocated > allowed {
                over.push(format!(
                    "{name}: allocated {} bytes, allowed {allowed}",
                    m.allocated
                ));
            }
            // Each case is served whole within the default budget but those
            // named refused (a budget that refused more would be reserving
            // more than the work takes).
            if name.ends_with("(refused)") {
                assert!(
                    m.status.is_client_error() || m.status == StatusCode::SERVICE_UNAVAILABLE,
                    "{name}: {}",
                    m.status
                );
            } else {
                assert_eq!(m.status, StatusCode::OK, "{name}");
            }
        }
        assert!(
            over.is_empty(),
            "over their reservation:\n{}",
            over.join("\n")
        );
    });
}
