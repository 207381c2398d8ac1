//! Admission to the solver pool, exactly: with `slots` computations running,
//! `queue` more requests wait and are all served once the slots free up, and
//! the one after them is shed at once (503 `overloaded`, `Retry-After: 1`).
//! The same holds after every flood: neither a refused nor a served request
//! leaves a count behind.
//!
//! No timing: the slots are held by computations that wait on a channel, and
//! a request counts as queued when its first poll returns `Pending` (a shed
//! one is `Ready` at once).

use axum::body::Body;
use axum::http::{Request, StatusCode};
use http_body_util::BodyExt;
use std::future::Future;
use std::pin::Pin;
use std::sync::mpsc;
use std::task::Poll;
use swinging_spring::http::internals::ApiError;
use swinging_spring::http::internals::SolverPool;
use swinging_spring::http::ErrorCode;
use swinging_spring::http::{app, AppState, Settings};
use tower::ServiceExt;

type Boxed<'a, T> = Pin<Box<dyn Future<Output = T> + Send + 'a>>;

/// Poll `future` once, from the calling task.
async fn poll_once<T>(future: &mut Boxed<'_, T>) -> Poll<T> {
    std::future::poll_fn(|cx| Poll::Ready(future.as_mut().poll(cx))).await
}

/// Computations that hold every slot of a pool until released.
struct Held {
    release: Vec<mpsc::Sender<()>>,
    tasks: tokio::task::JoinSet<Result<usize, ApiError>>,
}

impl Held {
    /// Take `slots` slots of `pool`, returning once each computation runs.
    async fn take(pool: &SolverPool, slots: usize) -> Held {
        let mut held = Held {
            release: Vec::new(),
            tasks: tokio::task::JoinSet::new(),
        };
        for i in 0..slots {
            let (started, running) = tokio::sync::oneshot::channel();
            let (release, released) = mpsc::channel::<()>();
            let pool = pool.clone();
            held.tasks.spawn(async move {
                pool.run(move || {
                    started.send(()).expect("the test waits for the start");
                    released.recv().expect("released");
                    Ok(i)
                })
                .await
            });
            running.await.expect("a holder did not start");
            held.release.push(release);
        }
        held
    }

    /// Let the computations finish; each returns its index.
    async fn release(mut self) {
        for release in &self.release {
            release.send(()).expect("holder alive");
        }
        let mut done = Vec::new();
        while let Some(result) = self.tasks.join_next().await {
            done.push(result.expect("holder task").expect("holder served"));
        }
        done.sort_unstable();
        assert_eq!(done, (0..self.release.len()).collect::<Vec<_>>());
    }
}

fn assert_overloaded(e: &ApiError) {
    assert_eq!(e.status, StatusCode::SERVICE_UNAVAILABLE, "{e:?}");
    assert_eq!(e.code, ErrorCode::Overloaded, "{e:?}");
    assert_eq!(e.retry_after_s, Some(1), "{e:?}");
}

/// One flood against the pool: `slots` held, `queue` waiting, one shed; then
/// every waiting request served.
async fn flood(pool: &SolverPool, slots: usize, queue: usize, round: usize) {
    let held = Held::take(pool, slots).await;
    let mut waiting: Vec<Boxed<'_, Result<usize, ApiError>>> = Vec::new();
    for k in 0..queue {
        let mut request: Boxed<'_, _> = Box::pin(pool.run(move || Ok(k)));
        match poll_once(&mut request).await {
            Poll::Pending => waiting.push(request),
            Poll::Ready(reply) => {
                panic!("round {round}: request {k} of a queue of {queue} was not queued: {reply:?}")
            }
        }
    }
    let mut one_more: Boxed<'_, Result<usize, ApiError>> = Box::pin(pool.run(|| Ok(usize::MAX)));
    match poll_once(&mut one_more).await {
        Poll::Ready(Err(e)) => assert_overloaded(&e),
        Poll::Ready(Ok(_)) => panic!("round {round}: served past a full queue"),
        Poll::Pending => panic!("round {round}: queued past a full queue of {queue}"),
    }
    held.release().await;
    for (k, request) in waiting.into_iter().enumerate() {
        assert_eq!(request.await.expect("queued request served"), k);
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn slots_plus_queue_are_served_and_one_more_is_shed_flood_after_flood() {
    for (slots, queue) in [(1, 1), (2, 3), (3, 0)] {
        let pool = SolverPool::new(slots, queue);
        for round in 0..3 {
            flood(&pool, slots, queue, round).await;
        }
        // Idle again: a request runs at once.
        assert_eq!(pool.run(|| Ok(7)).await.expect("idle pool"), 7);
    }
}

/// A request that gives up while queued (its client went, or the timeout
/// fired) leaves the queue: its place is free for the next.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_request_dropped_while_queued_frees_its_place() {
    let (slots, queue) = (1, 2);
    let pool = SolverPool::new(slots, queue);
    let held = Held::take(&pool, slots).await;
    for _ in 0..5 {
        let mut waiting = Vec::new();
        for k in 0..queue {
            let mut request: Boxed<'_, Result<usize, ApiError>> = Box::pin(pool.run(move || Ok(k)));
            assert!(poll_once(&mut request).await.is_pending(), "request {k}");
            waiting.push(request);
        }
        let mut one_more: Boxed<'_, Result<usize, ApiError>> = Box::pin(pool.run(|| Ok(0)));
        match poll_once(&mut one_more).await {
            Poll::Ready(Err(e)) => assert_overloaded(&e),
            other => panic!("past a full queue: {:?}", other.map(|r| r.map(|_| ()))),
        }
        drop(waiting);
    }
    held.release().await;
    assert_eq!(pool.run(|| Ok(3)).await.expect("idle pool"), 3);
}

/// A panic inside a computation is a 500 `internal`, and its slot is freed.
#[tokio::test]
async fn a_panic_in_a_computation_is_an_internal_error_and_frees_its_slot() {
    let pool = SolverPool::new(1, 0);
    let e = pool
        .run(|| -> Result<(), ApiError> { panic!("fault injected into the solver pool") })
        .await
        .expect_err("a panic is an error");
    assert_eq!(e.status, StatusCode::INTERNAL_SERVER_ERROR);
    assert_eq!(e.code, ErrorCode::Internal);
    assert_eq!(pool.run(|| Ok(1)).await.expect("slot freed"), 1);
}

/// A cheap request that takes a solver slot: a 2 × 2 map.
fn map_request() -> Request<Body> {
    Request::get("/map?nj=2&nh=2")
        .body(Body::empty())
        .expect("request")
}

/// The same through the service: `slots + queue` concurrent map requests are
/// all answered 200, the one after them a 503 `overloaded` JSON error with
/// `Retry-After: 1`; flood after flood.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn through_the_service_the_queue_is_served_and_the_next_request_shed() {
    let (slots, queue) = (2, 3);
    let state = AppState::new(&Settings {
        solver_slots: slots,
        solver_queue: queue,
        ..Settings::default()
    });
    let pool = state.solver.clone();
    let router = app(state);
    type Reply = Boxed<'static, Result<axum::response::Response, std::convert::Infallible>>;
    for round in 0..3 {
        let held = Held::take(&pool, slots).await;
        let mut waiting: Vec<Reply> = Vec::new();
        for k in 0..queue {
            let mut request: Reply = Box::pin(router.clone().oneshot(map_request()));
            match poll_once(&mut request).await {
                Poll::Pending => waiting.push(request),
                Poll::Ready(reply) => panic!(
                    "round {round}: request {k} answered {} instead of waiting",
                    reply.expect("infallible").status()
                ),
            }
        }
        let mut one_more: Reply = Box::pin(router.clone().oneshot(map_request()));
        let Poll::Ready(reply) = poll_once(&mut one_more).await else {
            panic!("round {round}: queued past a full queue of {queue}");
        };
        let reply = reply.expect("infallible");
        assert_eq!(reply.status(), StatusCode::SERVICE_UNAVAILABLE);
        assert_eq!(reply.headers()["retry-after"], "1");
        let body = reply.into_body().collect().await.expect("body").to_bytes();
        let json: serde_json::Value = serde_json::from_slice(&body).expect("JSON body");
        assert_eq!(json["error"]["code"], "overloaded", "{json}");
        held.release().await;
        for request in waiting {
            let reply = request.await.expect("infallible");
            assert_eq!(reply.status(), StatusCode::OK, "round {round}");
            let body = reply.into_body().collect().await.expect("body").to_bytes();
            let json: serde_json::Value = serde_json::from_slice(&body).expect("JSON body");
            assert!(json.is_object(), "{json}");
        }
    }
}
