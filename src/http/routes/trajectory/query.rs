//! `GET /trajectory`: the common trajectory requests as query parameters, so
//! that a trajectory is a URL: kept by browser and CDN caches, linked to,
//! fetched with a bare `curl URL`. A query is read as the body of
//! `POST /trajectory` it stands for, and answered by the same code; errors
//! name the query's parameters.

use crate::http::encode::media::SeriesEncoding;
use crate::http::error::code::ErrorCode;
use crate::http::error::{ApiError, ErrorBody};
use crate::http::extract::ApiQuery;
use crate::http::openapi::refusals::{QueryRejections, Unavailable};
use crate::http::routes::trajectory::forms::{MethodDto, ModelDto};
use crate::http::routes::trajectory::{
    series_response, Answer, TrajectoryBody, TrajectoryResponse,
};
use crate::http::state::AppState;
use crate::http::wire::missing;
use crate::http::wire::state::state_of_parameters;
use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::Deserialize;
use utoipa::IntoParams;

/// Query form of a trajectory: the state as `n`, `j`, `h` (with an optional
/// spring `g`, `length`) or as the bob `x, y, z, vx, vy, vz` with `g`,
/// `length`; the times as `t_end` or `periods`, with `samples` and an
/// optional `t_start`.
///
/// Its state parameters repeat those of [`crate::http::wire::state::StateQuery`] (the
/// envelope's and precession's query) with other meanings for `g`, `length`
/// and `omega_z` (here they place the bob and may detune the spring; there
/// they add the `physical` block and must be resonant). They are written out
/// rather than shared by `#[serde(flatten)]`, which does not work with query
/// strings (a flattened field is buffered as text and a number no longer
/// parses) nor with `deny_unknown_fields`.
#[derive(Debug, Clone, Copy, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct TrajectoryQuery {
    /// `N`, in `[1e-100, 1e100]` (with `j`, `h`; not with the bob).
    #[param(example = 1.0, minimum = 1e-100, maximum = 1e100)]
    pub n: Option<f64>,
    /// `J`, `|j| ≤ n`.
    #[param(example = 0.3)]
    pub j: Option<f64>,
    /// `H`, `|h| ≤ h_max(n, j)`.
    #[param(example = 0.05)]
    pub h: Option<f64>,
    /// The bob's position from its equilibrium, z up (with `y`, `z`, `vx`,
    /// `vy`, `vz`, `g`, `length`; not with `n`, `j`, `h`).
    pub x: Option<f64>,
    /// See `x`.
    pub y: Option<f64>,
    /// See `x`.
    pub z: Option<f64>,
    /// The bob's velocity.
    pub vx: Option<f64>,
    /// See `vx`.
    pub vy: Option<f64>,
    /// See `vx`.
    pub vz: Option<f64>,
    /// Gravity > 0: required with the bob; with `n`, `j`, `h` (and then with
    /// `length`) it places the bob, whose columns the answer then has.
    #[param(exclusive_minimum = 0.0)]
    pub g: Option<f64>,
    /// Equilibrium length ℓ > 0 (with `g`).
    #[param(exclusive_minimum = 0.0)]
    pub length: Option<f64>,
    /// Elastic frequency ω_Z, to detune the cubic and full models (default
    /// `2√(g/length)`); it must exceed `√(g/length)`.
    #[param(exclusive_minimum = 0.0)]
    pub omega_z: Option<f64>,
    /// Which equations; default `three_wave`.
    #[param(inline)]
    pub model: Option<ModelDto>,
    /// How they are solved; default `analytic` for `three_wave`, `numerical`
    /// otherwise.
    #[param(inline)]
    pub method: Option<MethodDto>,
    /// Start of the window (default 0); the motion always starts at `t = 0`.
    #[param(minimum = 0.0)]
    pub t_start: Option<f64>,
    /// End of the window (with `samples`; not with `periods`).
    #[param(minimum = 0.0)]
    pub t_end: Option<f64>,
    /// Length of the window in pulsation periods (with `samples`; not with `t_end`).
    #[param(exclusive_minimum = 0.0)]
    pub periods: Option<f64>,
    /// Uniform samples on the window, 1 to the sample limit (100 000 by
    /// default).
    #[param(minimum = 1, maximum = 100000)]
    pub samples: Option<u64>,
    /// `csv` for CSV, `json` for JSON, whatever `Accept` says; without it,
    /// `Accept` chooses (with its `q` values; JSON by default), and the
    /// answer has `Vary: accept`.
    #[param(inline)]
    pub format: Option<SeriesEncoding>,
}

impl TrajectoryQuery {
    /// The `POST /trajectory` body this query stands for.
    pub fn body(&self) -> Result<TrajectoryBody, ApiError> {
        let (state, spring) = state_of_parameters(
            [self.n, self.j, self.h],
            [self.x, self.y, self.z, self.vx, self.vy, self.vz],
            [self.g, self.length, self.omega_z],
        )?;
        match (self.t_end, self.periods) {
            (None, None) => {
                return Err(ApiError::new(
                    ErrorCode::InvalidQuery,
                    "missing field `t_end`: give the window's end as `t_end` or its length as `periods`, with `samples`",
                )
                .with_field("t_end"))
            }
            (Some(_), Some(_)) => {
                return Err(ApiError::new(
                    ErrorCode::InvalidTimes,
                    "give the window's end as `t_end` or its length as `periods`, not both",
                ))
            }
            _ => {}
        }
        if self.samples.is_none() {
            return Err(missing("samples"));
        }
        Ok(TrajectoryBody {
            state,
            model: self.model,
            method: self.method,
            times: None,
            t_end: self.t_end,
            periods: self.periods,
            t_start: self.t_start,
            samples: self.samples,
            spring,
        })
    }
}

/// Sample a trajectory given as query parameters.
///
/// The same answer as `POST /trajectory` for the body it stands for: the
/// state `n`, `j`, `h` (optionally with `g`, `length`) or the bob `x` … `vz`
/// with `g`, `length`; `model`, `method`; `t_end` or `periods`, with
/// `samples` and an optional `t_start`. JSON, or CSV with `format=csv` or
/// `Accept: text/csv`. The
/// rules of `POST /trajectory` hold (422 naming the parameter); a GET answer
/// has a strong `ETag` and `Cache-Control: public` and may be cached.
#[utoipa::path(
    get,
    path = "/trajectory", operation_id = "get_trajectory",
    tag = "trajectory",
    params(TrajectoryQuery),
    responses(
        (status = 200, description = "Columnar series (JSON), or CSV with `format=csv` or `Accept: text/csv`", content(
            (TrajectoryResponse = "application/json"),
        )),
        (status = 422, description = "Invalid state, times or limits", body = ErrorBody),
        QueryRejections,
        Unavailable,
    )
)]
pub async fn trajectory_get(
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiQuery(query): ApiQuery<TrajectoryQuery>,
) -> Result<Response, ApiError> {
    let body = query.body()?;
    let answer = Answer::of(query.format, &headers)?;
    series_response(state, body, answer, true)
        .await
        .map_err(ApiError::named_by_query_parameter)
}
