//! A byte budget for the working memory of large requests in flight: a
//! request that will decode a large body or build a large answer (a batch, a
//! trajectory, a map, a picture) reserves its predicted working memory before
//! the work, resizes the reservation as the work moves on (the body decoded,
//! the answer built), and holds what its answer's bytes take until they have
//! been sent (or the client has gone). The solver semaphore bounds
//! computations; this bounds their memory, so that the process stays inside
//! the container's limit. The predictions are measured: `tests/memory/`
//! runs each endpoint at typical and maximum sizes under a counting
//! allocator and checks that the peak reserved covers the peak allocated.

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use axum::body::Body;
use bytes::Bytes;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

/// The budget is counted in units of this many bytes.
const UNIT: u64 = 1024;

/// Bytes of fixed overhead per reservation (keys, envelope, headers).
const OVERHEAD_BYTES: u64 = 64 * 1024;

/// Shared byte budget of the requests in flight.
#[derive(Debug, Clone)]
pub struct ResponseBudget {
    units: Arc<Semaphore>,
    total_units: u64,
    /// The most units reserved at once since the budget was made.
    peak_units: Arc<AtomicU64>,
}

/// Part of the budget, held by one request.
#[derive(Debug)]
pub struct Reservation {
    permit: OwnedSemaphorePermit,
    budget: ResponseBudget,
}

impl ResponseBudget {
    /// A budget of `bytes` (at least one unit).
    pub fn new(bytes: u64) -> Self {
        let total_units = (bytes / UNIT).clamp(1, Semaphore::MAX_PERMITS as u64);
        ResponseBudget {
            units: Arc::new(Semaphore::new(total_units as usize)),
            total_units,
            peak_units: Arc::new(AtomicU64::new(0)),
        }
    }

    /// The whole budget, in bytes.
    pub fn total_bytes(&self) -> u64 {
        self.total_units * UNIT
    }

    /// Bytes not reserved now.
    pub fn available_bytes(&self) -> u64 {
        self.units.available_permits() as u64 * UNIT
    }

    /// The most bytes reserved at once since the budget was made.
    pub fn peak_reserved_bytes(&self) -> u64 {
        self.peak_units.load(Ordering::Relaxed) * UNIT
    }

    /// Reserve `bytes` (a prediction, plus the fixed overhead) at once, or
    /// refuse: 503 `overloaded` with `Retry-After` while other requests hold
    /// the budget; 422 naming `field` if the request alone could never fit.
    pub fn reserve(&self, bytes: u64, field: &str) -> Result<Reservation, ApiError> {
        let whole = bytes.saturating_add(OVERHEAD_BYTES);
        let permit = self.acquire(whole, whole, bytes, field)?;
        Ok(Reservation {
            permit,
            budget: self.clone(),
        })
    }

    /// Permits for `bytes` more, toward a reservation of `whole` bytes in
    /// all (`predicted` is what a refusal reports), refused as
    /// [`ResponseBudget::reserve`] says.
    fn acquire(
        &self,
        bytes: u64,
        whole: u64,
        predicted: u64,
        field: &str,
    ) -> Result<OwnedSemaphorePermit, ApiError> {
        let units = bytes.div_ceil(UNIT);
        if whole.div_ceil(UNIT) > self.total_units {
            return Err(ApiError::new(
                ErrorCode::OutOfRange,
                format!(
                    "the request would take about {} MB of working memory, more than this server's budget for requests in flight ({} MB): ask for fewer samples, points, states or fields, or for Arrow instead of JSON",
                    predicted.div_ceil(1_000_000),
                    self.total_bytes() / 1_000_000
                ),
            )
            .with_field(field));
        }
        // `units ≤ total_units ≤ Semaphore::MAX_PERMITS < u32::MAX`.
        let count = u32::try_from(units).map_err(ApiError::internal)?;
        let permit = self
            .units
            .clone()
            .try_acquire_many_owned(count)
            .map_err(|_| {
                ApiError::new(
                    ErrorCode::Overloaded,
                    "the service is at its memory budget for requests in flight; retry shortly",
                )
                .with_retry_after(1)
            })?;
        let reserved = self.total_units - self.units.available_permits() as u64;
        self.peak_units.fetch_max(reserved, Ordering::Relaxed);
        Ok(permit)
    }
}

impl Reservation {
    /// Keep what a body of `bytes` needs and give the rest of the reservation
    /// back (a rendered body is smaller than the prediction, which also
    /// counts the computation's working memory).
    pub fn shrink_to(&mut self, bytes: usize) {
        let keep = (bytes as u64).div_ceil(UNIT).max(1) as usize;
        if keep < self.permit.num_permits() {
            drop(self.permit.split(self.permit.num_permits() - keep));
        }
    }

    /// Hold `bytes` (plus the fixed overhead) from now on: the next step of a
    /// request needs that much (a decoded body, an answer being built).
    /// Growing is refused as [`ResponseBudget::reserve`] refuses, and then
    /// the reservation keeps what it held; shrinking always succeeds.
    pub fn resize_to(&mut self, bytes: u64, field: &str) -> Result<(), ApiError> {
        let wanted = bytes.saturating_add(OVERHEAD_BYTES);
        let held = self.permit.num_permits() as u64 * UNIT;
        // Grown by what is missing (nothing when it holds enough), then
        // shrunk to what is wanted (nothing when it has just grown).
        self.grow_by(wanted.saturating_sub(held), field)?;
        self.shrink_to(wanted as usize);
        Ok(())
    }

    /// Give back `bytes` of what is held (in whole units; at least one unit
    /// stays).
    pub fn shrink_by(&mut self, bytes: usize) {
        let held = self.permit.num_permits() as u64;
        let give = (bytes as u64 / UNIT).min(held - 1) as usize;
        drop(self.permit.split(give));
    }

    /// Hold `bytes` more from now on (the rows of a batch that may fail),
    /// refused as [`ResponseBudget::reserve`] refuses (the reservation then
    /// keeps what it held).
    pub fn grow_by(&mut self, bytes: u64, field: &str) -> Result<(), ApiError> {
        let held = self.permit.num_permits() as u64 * UNIT;
        let whole = held.saturating_add(bytes);
        let more = self.budget.acquire(bytes, whole, whole, field)?;
        self.permit.merge(more);
        Ok(())
    }

    /// `body` as a response body whose bytes hold, until the last of them has
    /// been written to the client or dropped, the part of this reservation
    /// their allocation takes (the spare capacity is released first). The
    /// bytes, not the body, carry it: hyper drops a body as soon as it has
    /// taken its last frame, long before a slow client has read it.
    pub fn hold(mut self, mut body: Vec<u8>) -> Body {
        body.shrink_to_fit();
        self.shrink_to(body.capacity());
        Body::from(Bytes::from_owner(HeldBytes {
            bytes: body,
            _reservation: self,
        }))
    }
}

/// Bytes of a response and the reservation they hold.
struct HeldBytes {
    bytes: Vec<u8>,
    _reservation: Reservation,
}

impl AsRef<[u8]> for HeldBytes {
    fn as_ref(&self) -> &[u8] {
        &self.bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reservations_are_refused_past_the_budget_and_released_on_drop() {
        let budget = ResponseBudget::new(10 * 1024 * 1024);
        let first = budget.reserve(6 * 1024 * 1024, "samples").expect("fits");
        let refused = budget
            .reserve(6 * 1024 * 1024, "samples")
            .expect_err("over the budget");
        assert_eq!(refused.code, ErrorCode::Overloaded);
        drop(first);
        assert!(budget.reserve(6 * 1024 * 1024, "samples").is_ok());
        let never = budget
            .reserve(11 * 1024 * 1024, "samples")
            .expect_err("larger than the whole budget");
        assert_eq!(never.code, ErrorCode::OutOfRange);
    }

    #[test]
    fn a_shrunk_reservation_keeps_only_its_body() {
        let budget = ResponseBudget::new(10 * 1024 * 1024);
        let mut held = budget.reserve(8 * 1024 * 1024, "samples").expect("fits");
        held.shrink_to(1024 * 1024);
        assert_eq!(budget.available_bytes(), 9 * 1024 * 1024);
        // A body of 3 000 bytes keeps 3 units of 1 KiB until its bytes are gone,
        // even after the body itself is dropped by whoever wrote it.
        let body = held.hold(vec![b' '; 3000]);
        assert_eq!(budget.available_bytes(), 10 * 1024 * 1024 - 3 * 1024);
        let bytes = take_bytes(body);
        assert_eq!(budget.available_bytes(), 10 * 1024 * 1024 - 3 * 1024);
        drop(bytes);
        assert_eq!(budget.available_bytes(), 10 * 1024 * 1024);
    }

    /// The bytes of a one-frame body, the body dropped.
    fn take_bytes(body: Body) -> Bytes {
        use http_body::Body as _;
        let mut body = std::pin::pin!(body);
        let waker = std::task::Waker::noop();
        let mut cx = std::task::Context::from_waker(waker);
        match body.as_mut().poll_frame(&mut cx) {
            std::task::Poll::Ready(Some(Ok(frame))) => frame.into_data().expect("data"),
            _ => panic!("a one-frame body is ready at once"),
        }
    }
}
