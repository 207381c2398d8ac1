//! The HTTP layer: routes, wire types, errors and the OpenAPI document.
//! Handlers are thin: extract → validated solver types → solver on the
//! blocking pool → response. ARCHITECTURE.md says where new code goes.

mod app;
pub mod encode;
pub mod error;
pub mod extract;
pub mod middleware;
mod openapi;
mod router;
pub mod routes;
pub mod runtime;
pub mod settings;
mod state;
pub mod wire;

pub use app::app;
pub use openapi::{openapi, openapi_json, v3_0::openapi_3_0_json};
pub use settings::Settings;
pub use state::AppState;
