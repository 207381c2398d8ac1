//! `/trajectory`: time series of the amplitudes and of the bob, as columnar
//! JSON or CSV.

pub mod forms;
pub mod query;

use crate::http::error::code::ErrorCode;
use crate::http::error::{ApiError, ErrorBody};
use crate::http::extract::ApiJson;
use crate::http::openapi::refusals::{JsonBodyRejections, Unavailable};
use crate::http::routes::trajectory::forms::{MethodDto, ModelDto, TrajectoryRequestForms};
use crate::http::runtime::budget::MAX_JSON_NUMBER_BYTES;
use crate::http::runtime::large_response::{render, Caching, Rendered};
use crate::http::state::AppState;
use crate::http::wire::regime::RegimeDto;
use crate::http::wire::{
    present, AmplitudesDto, InvariantsDto, InvariantsOut, PendulumDto, SpringDto,
};
use crate::solver::spring::{PendulumParams, PendulumState};
use crate::solver::trajectory::{
    amplitudes_at_turning_point, compute, InitialState, Limits, Method, Model, TimeSpec,
    Trajectory, TrajectoryRequest,
};
use crate::solver::{Amplitudes, InvalidInput, Invariants, SolverError};
use axum::extract::{Query, State};
use axum::http::{header, HeaderMap, HeaderValue};
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

/// The initial state as the service reads it: the keys of the three forms of
/// [`TrajectoryStateForms`](crate::http::routes::trajectory::forms::TrajectoryStateForms), each optional (none or several get the service's
/// own message), none of them `null`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryStateDto {
    #[serde(default, deserialize_with = "present")]
    pub invariants: Option<InvariantsDto>,
    #[serde(default, deserialize_with = "present")]
    pub amplitudes: Option<AmplitudesDto>,
    #[serde(default, deserialize_with = "present")]
    pub pendulum: Option<PendulumDto>,
}

/// A trajectory request as the service reads it: the keys of the three forms
/// of [`TrajectoryRequestForms`], the time keys optional (a body with none or
/// a mix gets the service's own message), none of them `null`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryRequestDto {
    pub state: TrajectoryStateDto,
    #[serde(default)]
    pub model: Option<ModelDto>,
    #[serde(default)]
    pub method: Option<MethodDto>,
    #[serde(default, deserialize_with = "present")]
    pub times: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "present")]
    pub t_end: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    pub periods: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    pub t_start: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    pub samples: Option<u64>,
    #[serde(default)]
    pub spring: Option<SpringDto>,
}

/// Output format.
#[derive(Debug, Clone, Copy, Deserialize, ToSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FormatDto {
    /// Columnar JSON (default).
    Json,
    /// CSV with a header row (same columns).
    Csv,
}

/// Query parameters of `POST /trajectory`.
#[derive(Debug, Clone, Copy, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct TrajectoryQuery {
    /// `csv` for CSV (as does `Accept: text/csv`); default JSON.
    #[param(inline)]
    pub format: Option<FormatDto>,
}

/// A trajectory.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct TrajectoryResponse {
    /// Model used.
    pub model: ModelDto,
    /// Method used.
    pub method: MethodDto,
    /// Invariants of the initial three-wave state.
    pub invariants: InvariantsOut,
    /// Its envelope.
    pub envelope: EnvelopeSummary,
    /// Number of samples.
    pub samples: usize,
    /// The columns, each of length `samples`.
    pub series: SeriesDto,
}

/// The envelope of the initial state.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct EnvelopeSummary {
    /// Pulsation amplitude `P`, eq. (Pana).
    pub p: f64,
    /// Period `T`, eq. (Period-T); `null` at the homoclinic point.
    #[schema(required = true)]
    pub period: Option<f64>,
    /// Exact precession per pulsation, eq. (dphi).
    pub precession_rad: f64,
    /// Where the state sits in the domain (the paper's Fig. QED).
    pub regime: RegimeDto,
}

/// Columns of the trajectory. Three-wave columns always; the bob's
/// (`x` … `lz`) for the cubic and full models and for a three-wave model given
/// a pendulum state.
#[derive(Debug, Clone, Default, Serialize, ToSchema)]
pub struct SeriesDto {
    /// Time.
    pub t: Vec<f64>,
    /// `Re A`.
    pub a_re: Vec<f64>,
    /// `Im A`.
    pub a_im: Vec<f64>,
    /// `Re B`.
    pub b_re: Vec<f64>,
    /// `Im B`.
    pub b_im: Vec<f64>,
    /// `Re C`.
    pub c_re: Vec<f64>,
    /// `Im C`.
    pub c_im: Vec<f64>,
    /// `|A|`.
    pub abs_a: Vec<f64>,
    /// `|B|`.
    pub abs_b: Vec<f64>,
    /// `|C|`.
    pub abs_c: Vec<f64>,
    /// Azimuth `φ = ½(arg A − arg B)` of the swing plane, unwrapped (continuous).
    pub phi: Vec<f64>,
    /// Major axis `|A| + |B|` of the osculating ellipse.
    pub a_major: Vec<f64>,
    /// Minor axis `|A| − |B|`.
    pub a_minor: Vec<f64>,
    /// Bob position and velocity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x: Option<Vec<f64>>,
    /// See `x`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y: Option<Vec<f64>>,
    /// See `x`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub z: Option<Vec<f64>>,
    /// See `x`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vx: Option<Vec<f64>>,
    /// See `x`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vy: Option<Vec<f64>>,
    /// See `x`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vz: Option<Vec<f64>>,
    /// Energy per unit mass (of the model; the cubic energy for a three-wave reconstruction).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy: Option<Vec<f64>>,
    /// Angular momentum about the vertical per unit mass.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lz: Option<Vec<f64>>,
}

impl SeriesDto {
    fn new(t: &Trajectory) -> SeriesDto {
        let s = &t.series;
        let col = |f: &dyn Fn(usize) -> f64| (0..s.t.len()).map(f).collect::<Vec<f64>>();
        let mut out = SeriesDto {
            t: s.t.clone(),
            a_re: col(&|i| s.a[i].re),
            a_im: col(&|i| s.a[i].im),
            b_re: col(&|i| s.b[i].re),
            b_im: col(&|i| s.b[i].im),
            c_re: col(&|i| s.c[i].re),
            c_im: col(&|i| s.c[i].im),
            abs_a: col(&|i| s.a[i].norm()),
            abs_b: col(&|i| s.b[i].norm()),
            abs_c: col(&|i| s.c[i].norm()),
            phi: s.phi.clone(),
            a_major: col(&|i| s.a[i].norm() + s.b[i].norm()),
            a_minor: col(&|i| s.a[i].norm() - s.b[i].norm()),
            ..SeriesDto::default()
        };
        if let Some(p) = &s.physical {
            let c = |k: usize| Some(p.states.iter().map(|y| y[k]).collect());
            out.x = c(0);
            out.y = c(1);
            out.z = c(2);
            out.vx = c(3);
            out.vy = c(4);
            out.vz = c(5);
            out.energy = Some(p.energy.clone());
            out.lz = Some(p.lz.clone());
        }
        out
    }

    /// The columns in order, with their names.
    /// Columns of a series without a bob.
    pub const COLUMNS: u64 = 13;
    /// Columns of a series with the bob's `x … vz`, `energy`, `lz`.
    pub const COLUMNS_WITH_BOB: u64 = 21;

    fn columns(&self) -> Vec<(&'static str, &Vec<f64>)> {
        let mut cols: Vec<(&'static str, &Vec<f64>)> = vec![
            ("t", &self.t),
            ("a_re", &self.a_re),
            ("a_im", &self.a_im),
            ("b_re", &self.b_re),
            ("b_im", &self.b_im),
            ("c_re", &self.c_re),
            ("c_im", &self.c_im),
            ("abs_a", &self.abs_a),
            ("abs_b", &self.abs_b),
            ("abs_c", &self.abs_c),
            ("phi", &self.phi),
            ("a_major", &self.a_major),
            ("a_minor", &self.a_minor),
        ];
        for (name, column) in [
            ("x", &self.x),
            ("y", &self.y),
            ("z", &self.z),
            ("vx", &self.vx),
            ("vy", &self.vy),
            ("vz", &self.vz),
            ("energy", &self.energy),
            ("lz", &self.lz),
        ] {
            if let Some(c) = column {
                cols.push((name, c));
            }
        }
        cols
    }

    fn to_csv(&self) -> String {
        let cols = self.columns();
        let mut out = String::with_capacity(self.t.len() * cols.len() * TYPICAL_JSON_NUMBER_BYTES);
        // Shortest round-trip representation, as in the JSON body.
        let mut number = ryu::Buffer::new();
        let header: Vec<&str> = cols.iter().map(|(n, _)| *n).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for i in 0..self.t.len() {
            for (k, (_, c)) in cols.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                out.push_str(number.format(c[i]));
            }
            out.push('\n');
        }
        out
    }
}

fn model_of(m: Model) -> ModelDto {
    match m {
        Model::ThreeWave => ModelDto::ThreeWave,
        Model::Cubic => ModelDto::Cubic,
        Model::Full => ModelDto::Full,
    }
}

fn method_of(m: Method) -> MethodDto {
    match m {
        Method::Analytic => MethodDto::Analytic,
        Method::Numerical => MethodDto::Numerical,
    }
}

/// The bob of `spring` with the three-wave `amplitudes`.
fn with_spring(spring: SpringDto, amplitudes: &Amplitudes) -> Result<InitialState, ApiError> {
    let bad = |e: InvalidInput| ApiError::invalid("spring", e);
    let params = PendulumParams::new(spring.g, spring.length, spring.omega_z).map_err(bad)?;
    Ok(InitialState::Pendulum(
        PendulumState::from_amplitudes(params, amplitudes).map_err(bad)?,
    ))
}

impl TrajectoryRequestDto {
    /// Validate into the solver's request.
    pub fn parse(&self) -> Result<TrajectoryRequest, ApiError> {
        let s = &self.state;
        let state = match (&s.invariants, &s.amplitudes, &s.pendulum) {
            (Some(i), None, None) => {
                let inv = Invariants::new(i.n, i.j, i.h)
                    .map_err(|e| ApiError::invalid("state.invariants", e))?;
                InitialState::Invariants(inv)
            }
            (None, Some(a), None) => InitialState::Amplitudes(
                Amplitudes::new(a.a.into(), a.b.into(), a.c.into())
                    .map_err(|e| ApiError::invalid("state.amplitudes", e))?,
            ),
            (None, None, Some(p)) => {
                let bad = |e: InvalidInput| ApiError::invalid("state.pendulum", e);
                let params = PendulumParams::new(p.g, p.length, p.omega_z).map_err(bad)?;
                InitialState::Pendulum(
                    PendulumState::new(params, [p.x, p.y, p.z, p.vx, p.vy, p.vz]).map_err(bad)?,
                )
            }
            _ => {
                return Err(ApiError::new(
                    ErrorCode::InvalidState,
                    "give `state` in exactly one form: `invariants`, `amplitudes` or `pendulum`",
                )
                .with_field("state"))
            }
        };
        let state = match (self.spring, state) {
            (None, state) => state,
            (Some(_), InitialState::Pendulum(_)) => {
                return Err(ApiError::new(
                    ErrorCode::InvalidState,
                    "`spring` is for an `invariants` or `amplitudes` state; a `pendulum` state has its own `g` and `length`",
                )
                .with_field("spring"))
            }
            (Some(spring), InitialState::Invariants(inv)) => {
                with_spring(spring, &amplitudes_at_turning_point(&inv)?)?
            }
            (Some(spring), InitialState::Amplitudes(a)) => with_spring(spring, &a)?,
        };
        let t_start = self.t_start.unwrap_or(0.0);
        let times = match (&self.times, self.t_end, self.periods, self.samples) {
            (Some(t), None, None, None) if self.t_start.is_none() => TimeSpec::times(t.clone()),
            (None, Some(t_end), None, Some(samples)) => TimeSpec::uniform(t_start, t_end, samples),
            (None, None, Some(periods), Some(samples)) => {
                TimeSpec::periods(t_start, periods, samples)
            }
            _ => {
                return Err(ApiError::new(
                    ErrorCode::InvalidTimes,
                    "give the sample times as exactly one of: `times`, `t_end` + `samples`, `periods` + `samples` (the last two with an optional `t_start`)",
                ))
            }
        }
        .map_err(ApiError::from)?;
        Ok(TrajectoryRequest {
            state,
            model: match self.model.unwrap_or(ModelDto::ThreeWave) {
                ModelDto::ThreeWave => Model::ThreeWave,
                ModelDto::Cubic => Model::Cubic,
                ModelDto::Full => Model::Full,
            },
            method: self.method.map(|m| match m {
                MethodDto::Analytic => Method::Analytic,
                MethodDto::Numerical => Method::Numerical,
            }),
            times,
        })
    }
}

/// Sample a trajectory.
///
/// The state at `t = 0` in exactly one form, and the sample times in exactly
/// one form (explicit `times`; `t_end` + `samples`; `periods` + `samples`, the
/// last two on a window from `t_start`). JSON by default, CSV with
/// `Accept: text/csv` or `?format=csv` (for generated clients:
/// `POST /trajectory.csv`). Rules beyond the schema: `|j| ≤ n`,
/// `|h| ≤ h_max(n, j)`; `times` strictly ascending; `t_end > t_start` for more
/// than one sample; `spring` only with an `invariants` or `amplitudes` state;
/// `cubic` and `full` need a bob (a `pendulum` state or a `spring`) and the
/// `numerical` method; at most 10 000 pulsation or
/// 100 000 pendular periods; and the predicted cost within the request time
/// limit (422 `out_of_range` naming `t_end`, `periods` or `times`, refused
/// before any work).
#[utoipa::path(
    post,
    path = "/trajectory", operation_id = "post_trajectory",
    tag = "trajectory",
    params(TrajectoryQuery),
    request_body(content = TrajectoryRequestForms, examples(
        ("analytic three-wave" = (value = json!({"state": {"amplitudes": {"a": {"re": 0.6, "im": 0.0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}}, "t_end": 20.0, "samples": 5}))),
        ("full pendulum over 2 pulsation periods" = (value = json!({"state": {"pendulum": {"g": 9.81, "length": 1.0, "x": 0.02, "y": 0.0, "z": 0.03, "vx": 0.0, "vy": 0.01, "vz": 0.0}}, "model": "full", "periods": 2.0, "samples": 400}))),
    )),
    responses(
        (status = 200, description = "Columnar series (JSON), or CSV with `Accept: text/csv` or `?format=csv`", content(
            (TrajectoryResponse = "application/json"),
            (String = "text/csv"),
        )),
        (status = 422, description = "Invalid state, times or limits", body = ErrorBody),
        JsonBodyRejections,
        Unavailable,
    )
)]
pub async fn trajectory_post(
    State(state): State<AppState>,
    query: Result<Query<TrajectoryQuery>, axum::extract::rejection::QueryRejection>,
    headers: HeaderMap,
    ApiJson(request): ApiJson<TrajectoryRequestDto>,
) -> Result<Response, ApiError> {
    let query = query
        .map_err(|e| ApiError::new(ErrorCode::InvalidQuery, e.body_text()))?
        .0;
    let csv = query.format == Some(FormatDto::Csv)
        || (query.format.is_none()
            && headers
                .get(header::ACCEPT)
                .and_then(|v| v.to_str().ok())
                .is_some_and(|v| v.contains("text/csv")));
    series_response(state, request, csv, false).await
}

/// Sample a trajectory, as CSV only.
///
/// The same request, rules and columns as `POST /trajectory`, for clients (and
/// generated clients) that want one media type per operation.
#[utoipa::path(
    post,
    path = "/trajectory.csv", operation_id = "post_trajectory_csv",
    tag = "trajectory",
    request_body(content = TrajectoryRequestForms, examples(
        ("analytic three-wave" = (value = json!({"state": {"invariants": {"n": 1.0, "j": 0.3, "h": 0.05}}, "periods": 1.0, "samples": 3}))),
    )),
    responses(
        (status = 200, description = "The series as CSV: a header row of column names (those of `SeriesDto`), then one row per sample", content_type = "text/csv", body = String),
        (status = 422, description = "Invalid state, times or limits", body = ErrorBody),
        JsonBodyRejections,
        Unavailable,
    )
)]
pub async fn trajectory_csv_post(
    State(state): State<AppState>,
    ApiJson(request): ApiJson<TrajectoryRequestDto>,
) -> Result<Response, ApiError> {
    series_response(state, request, true, false).await
}

/// A solver error with its field as a path in the request body: the bob's
/// `omega_z` is `state.pendulum.omega_z`; the other inputs of
/// [`compute`] are keys at the top of the body already.
fn at_request_path(e: SolverError) -> ApiError {
    match e {
        SolverError::Invalid(mut invalid) => {
            if invalid.field == "omega_z" {
                invalid.field = "state.pendulum.omega_z";
            }
            ApiError::from(invalid)
        }
        other => other.into(),
    }
}

/// Compute the series of `request` within the limits and the response
/// budget, and render it as CSV or JSON; a GET answer (`tagged`) carries the
/// `ETag` of its bytes.
pub(super) async fn series_response(
    state: AppState,
    request: TrajectoryRequestDto,
    csv: bool,
    tagged: bool,
) -> Result<Response, ApiError> {
    let request = request.parse()?;
    let limits = state.limits;
    let predicted = predicted_bytes(&request, &limits);
    render(
        &state,
        predicted,
        "samples",
        Caching::of_get(tagged),
        move || {
            let trajectory = compute(&request, &limits).map_err(at_request_path)?;
            let env = &trajectory.envelope;
            let response = TrajectoryResponse {
                model: model_of(trajectory.model),
                method: method_of(trajectory.method),
                invariants: InvariantsOut::from(env),
                envelope: EnvelopeSummary {
                    p: env.p,
                    period: env.period,
                    precession_rad: env.precession_rad,
                    regime: env.regime.into(),
                },
                samples: trajectory.series.t.len(),
                series: SeriesDto::new(&trajectory),
            };
            drop(trajectory);
            // Rendered here, on the blocking pool: a large body takes tens of
            // milliseconds, too long for an async worker.
            if csv {
                Ok(Rendered {
                    bytes: response.series.to_csv().into_bytes(),
                    content_type: HeaderValue::from_static("text/csv; charset=utf-8"),
                })
            } else {
                let values = response.samples * response.series.columns().len();
                let mut bytes = Vec::with_capacity(values * TYPICAL_JSON_NUMBER_BYTES);
                serde_json::to_writer(&mut bytes, &response).map_err(ApiError::internal)?;
                Ok(Rendered {
                    bytes,
                    content_type: HeaderValue::from_static("application/json"),
                })
            }
        },
    )
    .await
}

/// Length of a sample's text in JSON, on average (shortest round trip, e.g.
/// `0.5689191823211712,`): the body's first allocation, which grows if needed.
const TYPICAL_JSON_NUMBER_BYTES: usize = 20;

/// Memory a trajectory request may take until its body is sent: per value,
/// its JSON text and, while the body is rendered, the series and its DTO.
fn predicted_bytes(request: &TrajectoryRequest, limits: &Limits) -> u64 {
    let samples = request.times.sample_count().min(limits.max_samples);
    let columns = if matches!(request.state, InitialState::Pendulum(_)) {
        SeriesDto::COLUMNS_WITH_BOB
    } else {
        SeriesDto::COLUMNS
    };
    samples * columns * (MAX_JSON_NUMBER_BYTES + 16)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::http::routes::trajectory::forms::*;
    use crate::solver::trajectory::Limits;

    /// The column counts the response budget predicts with are the columns
    /// the series has.
    #[test]
    fn column_counts_match_the_series() {
        let spring = PendulumParams::new(9.81, 1.0, None).expect("spring");
        for (state, expected) in [
            (
                InitialState::Invariants(Invariants::new(1.0, 0.3, 0.05).expect("invariants")),
                SeriesDto::COLUMNS,
            ),
            (
                InitialState::Pendulum(
                    PendulumState::new(spring, [0.02, 0.0, 0.01, 0.0, 0.01, 0.0]).expect("bob"),
                ),
                SeriesDto::COLUMNS_WITH_BOB,
            ),
        ] {
            let request = TrajectoryRequest {
                state,
                model: Model::ThreeWave,
                method: None,
                times: TimeSpec::times(vec![0.0, 1.0]).expect("times"),
            };
            let trajectory = compute(&request, &Limits::default()).expect("trajectory");
            assert_eq!(SeriesDto::new(&trajectory).columns().len() as u64, expected);
        }
    }

    fn invariants() -> InvariantsDto {
        InvariantsDto {
            n: 1.0,
            j: 0.3,
            h: 0.05,
        }
    }

    fn pendulum() -> PendulumDto {
        PendulumDto {
            g: 9.81,
            length: 1.0,
            x: 0.01,
            y: 0.0,
            z: 0.02,
            vx: 0.0,
            vy: 0.005,
            vz: 0.0,
            omega_z: None,
        }
    }

    /// Every alternative of the schema, as a body, is one the service reads
    /// and accepts: the two descriptions of the body agree.
    #[test]
    fn every_alternative_reads_as_the_request_the_service_parses() {
        let states = [
            TrajectoryStateForms::Invariants(InitialInvariants {
                invariants: invariants(),
            }),
            TrajectoryStateForms::Amplitudes(InitialAmplitudes {
                amplitudes: AmplitudesDto {
                    a: crate::http::wire::ComplexDto { re: 0.6, im: 0.0 },
                    b: crate::http::wire::ComplexDto { re: 0.3, im: 0.1 },
                    c: crate::http::wire::ComplexDto { re: 0.2, im: -0.1 },
                },
            }),
            TrajectoryStateForms::Pendulum(InitialPendulum {
                pendulum: pendulum(),
            }),
        ];
        for state in states {
            let bodies = [
                TrajectoryRequestForms::AtTimes(TrajectoryAtTimes {
                    state: state.clone(),
                    model: Some(ModelDto::ThreeWave),
                    method: None,
                    spring: None,
                    times: vec![0.5, 1.0],
                }),
                TrajectoryRequestForms::UntilTime(TrajectoryUntilTime {
                    state: state.clone(),
                    model: None,
                    method: Some(MethodDto::Numerical),
                    spring: None,
                    t_end: 2.0,
                    t_start: Some(1.0),
                    samples: 3,
                }),
                TrajectoryRequestForms::OverPeriods(TrajectoryOverPeriods {
                    state: state.clone(),
                    model: None,
                    method: None,
                    spring: None,
                    periods: 1.5,
                    t_start: None,
                    samples: 4,
                }),
            ];
            for body in bodies {
                let json = serde_json::to_string(&body).expect("serialisable");
                let read: TrajectoryRequestDto =
                    serde_json::from_str(&json).unwrap_or_else(|e| panic!("{json}: {e}"));
                if let Err(e) = read.parse() {
                    panic!("{json}: {e:?}");
                }
            }
        }
    }
}
