//! The parts of the HTTP layer that this project's own tests, fuzz targets
//! and binary reach past the public API ([`crate::http::app`], [`crate::http::AppState`],
//! [`crate::http::Settings`], the documents and [`crate::http::ErrorCode`]). Not a stable
//! API: hidden from the docs, and free to change with the layer.
//!
//! Each name is here because something outside `src/http/` uses it:
//! - the decoders of request bytes, which the fuzz targets and
//!   `tests/decoders/` drive without HTTP: `decode_states`, `Encoding`, the
//!   query structs with `parse_query`, and `decoding_bytes`, the bound their
//!   peak allocation is checked against;
//! - the working-memory model that `tests/memory/` checks: `ResponseBudget`
//!   (its peak reservation);
//! - the admission, budget and error tests: `SolverPool`, `ResponseBudget`,
//!   `ApiError`, `Field`, `json_error_bodies`;
//! - the size bound of the trajectory answer: `SeriesOut`, `JSON_NUMBER_MAX`;
//! - the window of text a streamed answer reserves on top of what it is
//!   made from, for the map's admission test: `STREAM_WINDOW_BYTES`;
//! - the page's versioned modules: `EMBED_MODULES`, `versioned_path`,
//!   `web_version`;
//! - the binary's log writer: `report_dropped_log_lines`.

pub use crate::http::encode::media::Encoding;
pub use crate::http::encode::size::JSON_NUMBER_MAX;
pub use crate::http::error::{json_error_bodies, ApiError, Field};
pub use crate::http::extract::parse_query;
pub use crate::http::middleware::metrics::report_dropped_log_lines;
pub use crate::http::routes::envelopes::{decode_states, decoding_bytes, EnvelopesQuery};
pub use crate::http::routes::inverse::InverseQuery;
pub use crate::http::routes::map::MapQuery;
pub use crate::http::routes::page::{versioned_path, web_version, EMBED_MODULES};
pub use crate::http::routes::plot::{PlotMapQuery, PlotStateQuery};
pub use crate::http::routes::trajectory::query::TrajectoryQuery;
pub use crate::http::routes::trajectory::SeriesOut;
pub use crate::http::runtime::budget::ResponseBudget;
pub use crate::http::runtime::large_response::STREAM_WINDOW_BYTES;
pub use crate::http::runtime::solver_pool::SolverPool;
pub use crate::http::wire::state::StateQuery;
