//! `/trajectory`: time series of the amplitudes and of the bob, as columnar
//! JSON or CSV.

pub mod forms;
pub mod query;

use crate::http::encode::media::{Media, SeriesEncoding};
use crate::http::encode::size;
use crate::http::encode::table::{Column, Table, Values};
use crate::http::error::code::ErrorCode;
use crate::http::error::{ApiError, ErrorBody};
use crate::http::extract::negotiate::{answer_encoding, varies_by_accept};
use crate::http::extract::ApiJson;
use crate::http::openapi::refusals::{JsonBodyRejections, Unavailable};
use crate::http::routes::trajectory::forms::{MethodDto, ModelDto, TrajectoryBodySchema};
use crate::http::runtime::large_response::{render, Caching, Rendered};
use crate::http::state::AppState;
use crate::http::wire::regime::RegimeOut;
use crate::http::wire::state::{GivenState, StateKeys};
use crate::http::wire::{present, InvariantsOut, SpringDto};
use crate::solver::spring::{PendulumParams, PendulumState};
use crate::solver::trajectory::{
    amplitudes_at_turning_point, compute, InitialState, Limits, Method, Model, TimeSpec,
    Trajectory, TrajectoryRequest,
};
use crate::solver::{Amplitudes, SolverError};
use axum::extract::{Query, State};
use axum::http::HeaderMap;
use axum::response::Response;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

/// A trajectory request as the service reads it: the keys of the three forms
/// of [`TrajectoryBodySchema`], the time keys optional (a body with none or
/// a mix gets the service's own message), none of them `null`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryBody {
    pub state: StateKeys,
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

/// Query parameters of `POST /trajectory`.
#[derive(Debug, Clone, Copy, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct FormatQuery {
    /// `csv` for CSV, `json` for JSON, whatever `Accept` says; without it,
    /// `Accept` chooses (with its `q` values; JSON by default).
    #[param(inline)]
    pub format: Option<SeriesEncoding>,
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
    pub series: SeriesOut,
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
    pub regime: RegimeOut,
}

/// Columns of the trajectory. Three-wave columns always; the bob's
/// (`x` … `lz`) for the cubic and full models and for a three-wave model given
/// a pendulum state.
// An answer's part (`…Out`); the document keeps its first name, `SeriesDto`,
// which generated clients use.
#[derive(Debug, Clone, Default, Serialize, ToSchema)]
#[schema(as = SeriesDto)]
pub struct SeriesOut {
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

impl SeriesOut {
    /// Columns of a series without a bob.
    pub const COLUMNS: u64 = 13;
    /// Columns of a series with the bob's `x … vz`, `energy`, `lz`.
    pub const COLUMNS_WITH_BOB: u64 = 21;
}

/// The series of a trajectory as a table: the columns of [`SeriesOut`], in
/// its order and with its names, from which both the JSON and the CSV
/// answers are written.
fn series_table(t: &Trajectory) -> Table {
    let s = &t.series;
    let column = |name: &str, values: Vec<f64>| Column::new(name, Values::Numbers(values));
    let of = |f: &dyn Fn(usize) -> f64| (0..s.t.len()).map(f).collect::<Vec<f64>>();
    let mut columns = vec![
        column("t", s.t.clone()),
        column("a_re", of(&|i| s.a[i].re)),
        column("a_im", of(&|i| s.a[i].im)),
        column("b_re", of(&|i| s.b[i].re)),
        column("b_im", of(&|i| s.b[i].im)),
        column("c_re", of(&|i| s.c[i].re)),
        column("c_im", of(&|i| s.c[i].im)),
        column("abs_a", of(&|i| s.a[i].norm())),
        column("abs_b", of(&|i| s.b[i].norm())),
        column("abs_c", of(&|i| s.c[i].norm())),
        column("phi", s.phi.clone()),
        column("a_major", of(&|i| s.a[i].norm() + s.b[i].norm())),
        column("a_minor", of(&|i| s.a[i].norm() - s.b[i].norm())),
    ];
    if let Some(p) = &s.physical {
        for (k, name) in ["x", "y", "z", "vx", "vy", "vz"].into_iter().enumerate() {
            columns.push(column(name, p.states.iter().map(|y| y[k]).collect()));
        }
        columns.push(column("energy", p.energy.clone()));
        columns.push(column("lz", p.lz.clone()));
    }
    Table {
        columns,
        metadata: Vec::new(),
    }
}

/// What a trajectory's JSON answer holds beside its series: the keys of
/// [`TrajectoryResponse`] before `series`, in its order.
#[derive(Serialize)]
struct TrajectoryHead {
    model: ModelDto,
    method: MethodDto,
    invariants: InvariantsOut,
    envelope: EnvelopeSummary,
    samples: usize,
}

/// The JSON answer: [`TrajectoryResponse`]'s keys, the series' columns
/// written by the table.
fn trajectory_json(head: &TrajectoryHead, series: &Table) -> Result<Vec<u8>, ApiError> {
    let mut bytes = Vec::with_capacity(series.json_bytes_bound() + 1024);
    serde_json::to_writer(&mut bytes, head).map_err(ApiError::internal)?;
    // `{…}` becomes `{…,"series":{…}}`.
    bytes.pop();
    bytes.extend_from_slice(b",\"series\":");
    series.write_json_columns(&mut bytes);
    bytes.push(b'}');
    Ok(bytes)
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
fn with_spring(spring: PendulumParams, amplitudes: &Amplitudes) -> Result<InitialState, ApiError> {
    Ok(InitialState::Pendulum(
        PendulumState::from_amplitudes(spring, amplitudes)
            .map_err(|e| ApiError::invalid("spring", e))?,
    ))
}

impl TrajectoryBody {
    /// Validate into the solver's request.
    pub fn parse(&self) -> Result<TrajectoryRequest, ApiError> {
        let parsed = self.state.parse(self.spring, Some("state"))?;
        let state = match (parsed.state, parsed.spring) {
            (GivenState::Invariants(inv), None) => InitialState::Invariants(inv),
            (GivenState::Amplitudes(a), None) => InitialState::Amplitudes(a),
            (GivenState::Pendulum(bob), _) => InitialState::Pendulum(bob),
            (GivenState::Invariants(inv), Some(spring)) => {
                with_spring(spring, &amplitudes_at_turning_point(&inv)?)?
            }
            (GivenState::Amplitudes(a), Some(spring)) => with_spring(spring, &a)?,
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
    params(FormatQuery),
    request_body(content = TrajectoryBodySchema, examples(
        ("analytic three-wave" = (value = json!({"state": {"amplitudes": {"a": {"re": 0.6, "im": 0.0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}}, "t_end": 20.0, "samples": 5}))),
        ("full pendulum over 2 pulsation periods" = (value = json!({"state": {"pendulum": {"g": 9.81, "length": 1.0, "x": 0.02, "y": 0.0, "z": 0.03, "vx": 0.0, "vy": 0.01, "vz": 0.0}}, "model": "full", "periods": 2.0, "samples": 400}))),
    )),
    responses(
        (status = 200, description = "Columnar series (JSON), or CSV with `Accept: text/csv` or `?format=csv`", content(
            (TrajectoryResponse = "application/json"),
        )),
        (status = 422, description = "Invalid state, times or limits", body = ErrorBody),
        JsonBodyRejections,
        Unavailable,
    )
)]
pub async fn trajectory_post(
    State(state): State<AppState>,
    query: Result<Query<FormatQuery>, axum::extract::rejection::QueryRejection>,
    headers: HeaderMap,
    ApiJson(request): ApiJson<TrajectoryBody>,
) -> Result<Response, ApiError> {
    let query = query
        .map_err(|e| ApiError::new(ErrorCode::InvalidQuery, e.body_text()))?
        .0;
    series_response(state, request, Answer::of(query.format, &headers)?, false).await
}

/// Sample a trajectory, as CSV only.
///
/// The same request, rules and columns as `POST /trajectory`, for clients (and
/// generated clients) that want one media type per operation.
#[utoipa::path(
    post,
    path = "/trajectory.csv", operation_id = "post_trajectory_csv",
    tag = "trajectory",
    request_body(content = TrajectoryBodySchema, examples(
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
    ApiJson(request): ApiJson<TrajectoryBody>,
) -> Result<Response, ApiError> {
    series_response(state, request, Answer::always(SeriesEncoding::Csv), false).await
}

/// The encoding of a trajectory's answer, and whether `Accept` chose it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Answer {
    encoding: SeriesEncoding,
    by_accept: bool,
}

impl Answer {
    /// The encoding `format` names, or else the one `Accept` prefers (JSON
    /// without either; 406 when `Accept` allows neither JSON nor CSV).
    pub(super) fn of(
        format: Option<SeriesEncoding>,
        headers: &HeaderMap,
    ) -> Result<Answer, ApiError> {
        Ok(match format {
            Some(encoding) => Answer::always(encoding),
            None => Answer {
                encoding: answer_encoding(headers, SeriesEncoding::ALL)?,
                by_accept: true,
            },
        })
    }

    /// Always `encoding`, whatever `Accept` says (an operation of one media
    /// type, such as `POST /trajectory.csv`).
    pub(super) fn always(encoding: SeriesEncoding) -> Answer {
        Answer {
            encoding,
            by_accept: false,
        }
    }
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
    request: TrajectoryBody,
    answer: Answer,
    tagged: bool,
) -> Result<Response, ApiError> {
    let encoding = answer.encoding;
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
            let head = TrajectoryHead {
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
            };
            let series = series_table(&trajectory);
            drop(trajectory);
            // Rendered here, on the blocking pool: a large body takes tens of
            // milliseconds, too long for an async worker.
            let bytes = encoding.encode(&series, |series| trajectory_json(&head, series))?;
            Ok(Rendered {
                bytes,
                content_type: encoding.content_type(),
            })
        },
    )
    .await
    .map(|response| {
        if answer.by_accept {
            varies_by_accept(response)
        } else {
            response
        }
    })
}

/// Memory a trajectory request may take until its body is sent: per value,
/// its JSON text and, while the body is rendered, the series and its DTO.
fn predicted_bytes(request: &TrajectoryRequest, limits: &Limits) -> u64 {
    let samples = request.times.sample_count().min(limits.max_samples);
    let columns = if matches!(request.state, InitialState::Pendulum(_)) {
        SeriesOut::COLUMNS_WITH_BOB
    } else {
        SeriesOut::COLUMNS
    };
    samples * columns * (size::JSON_NUMBER_MAX as u64 + 2 * size::F64 as u64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::http::routes::trajectory::forms::*;
    use crate::http::wire::{AmplitudesDto, InvariantsDto, PendulumDto};
    use crate::solver::trajectory::Limits;
    use crate::solver::Invariants;

    /// The column counts the response budget predicts with are the columns
    /// the series has.
    #[test]
    fn column_counts_match_the_series() {
        let spring = PendulumParams::new(9.81, 1.0, None).expect("spring");
        for (state, expected) in [
            (
                InitialState::Invariants(Invariants::new(1.0, 0.3, 0.05).expect("invariants")),
                SeriesOut::COLUMNS,
            ),
            (
                InitialState::Pendulum(
                    PendulumState::new(spring, [0.02, 0.0, 0.01, 0.0, 0.01, 0.0]).expect("bob"),
                ),
                SeriesOut::COLUMNS_WITH_BOB,
            ),
        ] {
            let request = TrajectoryRequest {
                state,
                model: Model::ThreeWave,
                method: None,
                times: TimeSpec::times(vec![0.0, 1.0]).expect("times"),
            };
            let trajectory = compute(&request, &Limits::default()).expect("trajectory");
            assert_eq!(series_table(&trajectory).columns.len() as u64, expected);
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
            TrajectoryStateSchema::Invariants(InitialInvariants {
                invariants: invariants(),
            }),
            TrajectoryStateSchema::Amplitudes(InitialAmplitudes {
                amplitudes: AmplitudesDto {
                    a: crate::http::wire::ComplexDto { re: 0.6, im: 0.0 },
                    b: crate::http::wire::ComplexDto { re: 0.3, im: 0.1 },
                    c: crate::http::wire::ComplexDto { re: 0.2, im: -0.1 },
                },
            }),
            TrajectoryStateSchema::Pendulum(InitialPendulum {
                pendulum: pendulum(),
            }),
        ];
        for state in states {
            let bodies = [
                TrajectoryBodySchema::AtTimes(TrajectoryAtTimes {
                    state: state.clone(),
                    model: Some(ModelDto::ThreeWave),
                    method: None,
                    spring: None,
                    times: vec![0.5, 1.0],
                }),
                TrajectoryBodySchema::UntilTime(TrajectoryUntilTime {
                    state: state.clone(),
                    model: None,
                    method: Some(MethodDto::Numerical),
                    spring: None,
                    t_end: 2.0,
                    t_start: Some(1.0),
                    samples: 3,
                }),
                TrajectoryBodySchema::OverPeriods(TrajectoryOverPeriods {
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
                let read: TrajectoryBody =
                    serde_json::from_str(&json).unwrap_or_else(|e| panic!("{json}: {e}"));
                if let Err(e) = read.parse() {
                    panic!("{json}: {e:?}");
                }
            }
        }
    }
}
