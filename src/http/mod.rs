//! The HTTP layer: routes, wire types, errors and the OpenAPI document.
//! Handlers are thin: extract → validated solver types → solver on the
//! blocking pool → response. ARCHITECTURE.md says where new code goes.
//!
//! The public API is what is re-exported here; the folders are the crate's
//! own (`pub(crate)`), and [`internals`] names what the project's tests and
//! fuzz targets reach past it.

mod app;
pub(crate) mod encode;
pub(crate) mod error;
pub(crate) mod extract;
#[doc(hidden)]
pub mod internals;
pub(crate) mod middleware;
mod openapi;
mod router;
pub(crate) mod routes;
pub(crate) mod runtime;
pub(crate) mod settings;
mod state;
pub(crate) mod wire;

pub use app::app;
pub use error::ErrorCode;
pub use openapi::{openapi, openapi_json, v3_0::openapi_3_0_json};
pub use settings::Settings;
pub use state::AppState;
