//! One module per resource: its handlers with their `#[utoipa::path]`, its
//! request and response types. A route imports anything outside `routes/`,
//! never another route.

pub mod envelope;
pub mod envelopes;
pub mod fault;
pub mod health;
pub mod inverse;
pub mod map;
pub mod page;
pub mod plot;
pub mod precession;
pub mod trajectory;
