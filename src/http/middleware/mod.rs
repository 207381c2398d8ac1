//! Layers around the routes: caching headers and conditional GET
//! ([`caching`]), request metrics ([`metrics`]), request content-codings
//! refused ([`content_encoding`]), the request time limit ([`deadline`]),
//! `Connection: close` while draining ([`draining`]).

pub mod caching;
pub mod content_encoding;
pub mod deadline;
pub mod draining;
pub mod metrics;
