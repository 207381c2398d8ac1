//! Integration tests of the HTTP API: through the router with `oneshot`, and
//! over a real socket on port 0.

mod admission;
mod budget;
mod caching;
mod contract;
mod deadline;
mod draining;
mod envelope;
mod envelopes;
mod error_mapping;
mod errors;
mod get_forms;
mod helpers;
mod hostile;
mod inverse;
mod layout;
mod map;
mod metrics;
mod no_garbage;
mod openapi;
mod page;
mod physical;
mod plot;
mod precession;
mod request_encoding;
mod robustness;
mod socket;
#[path = "../support/table.rs"]
mod table;
mod trajectory;
