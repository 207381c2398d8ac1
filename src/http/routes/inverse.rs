//! `/inverse`: initial conditions for a prescribed envelope (the paper's
//! Question 2), approximately (InverseJH) or exactly.
// The schema bounds of `precession_rad` are ±π/2 written out: utoipa's
// `minimum`/`maximum` take literals only.
#![allow(clippy::approx_constant)]

use crate::http::error::code::ErrorCode;
use crate::http::error::{ApiError, ErrorBody};
use crate::http::extract::{ApiJson, ApiQuery};
use crate::http::openapi::refusals::{JsonBodyRejections, QueryRejections, Unavailable};
use crate::http::state::AppState;
use crate::http::wire::{
    parse_alpha, parse_scale, present, required, AmplitudesOut, InvariantsNjhOut, PendulumOut,
    SpringDto,
};
use crate::solver::inverse::{self, solve_target, Target};
use crate::solver::spring::PendulumParams;
use crate::solver::{Alpha, InvalidInput, Scale};
use axum::extract::State;
use axum::Json;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

/// Which inverse.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, ToSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum InverseMethod {
    /// Damped Newton on the exact map (default).
    Exact,
    /// The paper's closed form, eq. (InverseJH).
    Approximate,
}

impl InverseMethod {
    /// The solver's inverse of this name.
    fn solver(self) -> inverse::Method {
        match self {
            InverseMethod::Exact => inverse::Method::Exact,
            InverseMethod::Approximate => inverse::Method::Approximate,
        }
    }
}

/// The body of `POST /inverse` as the service reads it: the keys of both
/// forms of [`InverseBodySchema`], the precession keys optional (none or
/// both get the service's own message) and never `null`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InverseBody {
    pub n: f64,
    pub p: f64,
    #[serde(default, deserialize_with = "present")]
    pub precession_deg: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    pub precession_rad: Option<f64>,
    #[serde(default)]
    pub method: Option<InverseMethod>,
    #[serde(default)]
    pub alpha: Option<f64>,
    #[serde(default)]
    pub pendulum: Option<SpringDto>,
}

/// A target envelope `P`, `Δφ`, with the precession in exactly one unit.
/// Whether a target is reachable depends on both (`|Δφ|` shrinks as `P → 1`);
/// an unreachable one is a 422 `unreachable_target`.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(untagged)]
#[schema(as = InverseRequest)]
#[allow(
    dead_code,
    reason = "the document's twin of the body: utoipa reads its shape, the body is read by its own parser"
)]
pub enum InverseBodySchema {
    /// Precession in degrees.
    Degrees(InverseInDegrees),
    /// Precession in radians.
    Radians(InverseInRadians),
}

/// A target envelope with the precession in degrees.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"n": 1.0, "p": 0.9, "precession_deg": 30.0}))]
pub struct InverseInDegrees {
    /// Scale `N` of the three-wave amplitudes, in `[1e-100, 1e100]`.
    #[schema(minimum = 1e-100, maximum = 1e100)]
    pub n: f64,
    /// Pulsation amplitude `P ∈ [0, 1]` (P = 1 only with zero precession).
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub p: f64,
    /// Precession per pulsation in degrees, `|Δφ| ≤ 90`; its sign is given to `J`.
    #[schema(minimum = -90.0, maximum = 90.0)]
    pub precession_deg: f64,
    /// `exact` (default) or `approximate`.
    #[serde(default)]
    pub method: Option<InverseMethod>,
    /// `α ∈ [0, 1]` of `Z0 = (N + α|J|)/2` in (InverseJH), and of the exact
    /// solve's starting point; default 0.458.
    #[serde(default)]
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
    /// Also return the bob's initial position and velocity for this spring
    /// (ModSolA–C inverted). The amplitude scale is `√N/κ`: choose `n` small
    /// for motion the three-wave equations describe well.
    #[serde(default)]
    pub pendulum: Option<SpringDto>,
}

/// A target envelope with the precession in radians.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"n": 1.0, "p": 0.9, "precession_rad": 0.5}))]
pub struct InverseInRadians {
    /// Scale `N` of the three-wave amplitudes, in `[1e-100, 1e100]`.
    #[schema(minimum = 1e-100, maximum = 1e100)]
    pub n: f64,
    /// Pulsation amplitude `P ∈ [0, 1]` (P = 1 only with zero precession).
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub p: f64,
    /// Precession per pulsation in radians, `|Δφ| ≤ π/2`; its sign is given to `J`.
    #[schema(minimum = -1.5707963267948966, maximum = 1.5707963267948966)]
    pub precession_rad: f64,
    /// `exact` (default) or `approximate`.
    #[serde(default)]
    pub method: Option<InverseMethod>,
    /// `α ∈ [0, 1]` of `Z0 = (N + α|J|)/2` in (InverseJH), and of the exact
    /// solve's starting point; default 0.458.
    #[serde(default)]
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
    /// Also return the bob's initial position and velocity for this spring
    /// (ModSolA–C inverted). The amplitude scale is `√N/κ`: choose `n` small
    /// for motion the three-wave equations describe well.
    #[serde(default)]
    pub pendulum: Option<SpringDto>,
}

/// An envelope: `P` and `Δφ`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct EnvelopeTarget {
    /// Pulsation amplitude.
    pub p: f64,
    /// Precession per pulsation, radians.
    pub precession_rad: f64,
    /// The same in degrees.
    pub precession_deg: f64,
}

/// Initial conditions: the paper's choice `|C(0)|² = C2²`, Manley–Rowe `|A|²`,
/// `|B|²`, all phases zero (`C` signed by `H`).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct InitialConditions {
    /// The amplitudes.
    pub amplitudes: AmplitudesOut,
    /// The bob, when a spring was given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pendulum: Option<PendulumOut>,
}

/// An inverse.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct InverseResponse {
    /// Method used.
    pub method: InverseMethod,
    /// The invariants found.
    pub invariants: InvariantsNjhOut,
    /// Initial conditions with these invariants.
    pub initial_conditions: InitialConditions,
    /// `P`, `Δφ` of the exact forward solve from `initial_conditions` (end to end).
    pub achieved: EnvelopeTarget,
    /// The target as requested.
    pub target: EnvelopeTarget,
    /// Iterations of the exact solve (0 for closed forms).
    pub iterations: u32,
}

fn angle(p: f64, rad: f64) -> EnvelopeTarget {
    EnvelopeTarget {
        p,
        precession_rad: rad,
        precession_deg: rad.to_degrees(),
    }
}

/// Invariants and initial conditions for a target envelope.
///
/// Given `n`, a pulsation amplitude `p` and a precession per pulsation (in
/// exactly one of degrees or radians), the invariants J, H that give that
/// envelope, exactly (default) or by (InverseJH), with the paper's initial
/// amplitudes and, with `pendulum`, the bob's initial state. Not every pair is
/// reachable (`|Δφ|` shrinks to 0 as `p → 1`): an unreachable target is a 422
/// `unreachable_target`.
#[utoipa::path(
    post,
    path = "/inverse", operation_id = "post_inverse",
    tag = "inverse",
    request_body(content = InverseBodySchema, examples(
        ("exact" = (value = json!({"n": 1.0, "p": 0.9, "precession_deg": 30.0}))),
        ("approximate, with the bob" = (value = json!({"n": 0.001, "p": 0.9, "precession_deg": 45.0, "method": "approximate", "pendulum": {"g": 9.81, "length": 1.0}}))),
    )),
    responses(
        (status = 200, description = "Invariants, initial conditions, and the envelope they achieve", body = InverseResponse),
        (status = 422, description = "Invalid or unreachable target; approximate inverse outside the domain (with `details.h`, `details.h_max`)", body = ErrorBody),
        JsonBodyRejections,
        Unavailable,
    )
)]
pub async fn inverse_post(
    State(state): State<AppState>,
    ApiJson(request): ApiJson<InverseBody>,
) -> Result<Json<InverseResponse>, ApiError> {
    let input = request.parse()?;
    Ok(Json(state.solver.run(move || solve(input)).await?))
}

/// Query form of a target:
/// `?n=0.001&p=0.9&precession_deg=30[&method=exact][&alpha=0.458][&g=9.81&length=1]`.
#[derive(Debug, Clone, Copy, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct InverseQuery {
    /// Scale `N` of the three-wave amplitudes, in `[1e-100, 1e100]`.
    #[param(example = 0.001, minimum = 1e-100, maximum = 1e100)]
    pub n: f64,
    /// Pulsation amplitude `P ∈ [0, 1]`.
    #[param(example = 0.9, minimum = 0.0, maximum = 1.0)]
    pub p: f64,
    /// Precession per pulsation in degrees, `|Δφ| ≤ 90` (or `precession_rad`).
    #[param(example = 30.0, minimum = -90.0, maximum = 90.0)]
    pub precession_deg: Option<f64>,
    /// Precession per pulsation in radians, `|Δφ| ≤ π/2` (or `precession_deg`).
    #[param(minimum = -1.5707963267948966, maximum = 1.5707963267948966)]
    pub precession_rad: Option<f64>,
    /// `exact` (default) or `approximate`.
    #[param(inline)]
    pub method: Option<InverseMethod>,
    /// `α ∈ [0, 1]`; default 0.458.
    #[param(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
    /// Gravity > 0 of a spring (with `length`): the answer then has the bob.
    #[param(exclusive_minimum = 0.0)]
    pub g: Option<f64>,
    /// Equilibrium length ℓ > 0 of the spring (with `g`).
    #[param(exclusive_minimum = 0.0)]
    pub length: Option<f64>,
}

impl InverseQuery {
    /// The `POST /inverse` body this query stands for.
    pub fn body(&self) -> Result<InverseBody, ApiError> {
        match (self.precession_deg, self.precession_rad) {
            (None, None) => {
                return Err(ApiError::new(
                    ErrorCode::InvalidQuery,
                    "missing field `precession_deg`: give the target's precession as `precession_deg` or `precession_rad`",
                )
                .with_field("precession_deg"))
            }
            (Some(_), Some(_)) => {
                return Err(ApiError::new(
                    ErrorCode::InvalidQuery,
                    "give the target's precession as `precession_deg` or `precession_rad`, not both",
                )
                .with_field("precession_rad"))
            }
            _ => {}
        }
        let pendulum = match (self.g, self.length) {
            (None, None) => None,
            (g, length) => {
                let [g, length] = required([("g", g), ("length", length)])?;
                Some(SpringDto {
                    g,
                    length,
                    omega_z: None,
                })
            }
        };
        Ok(InverseBody {
            n: self.n,
            p: self.p,
            precession_deg: self.precession_deg,
            precession_rad: self.precession_rad,
            method: self.method,
            alpha: self.alpha,
            pendulum,
        })
    }
}

/// Invariants and initial conditions for a target given as query parameters.
///
/// The same answer as `POST /inverse` for the body the query stands for (the
/// spring as `g` and `length`); errors name the parameters. A GET answer has a
/// strong `ETag` and `Cache-Control: public` and may be cached.
#[utoipa::path(
    get,
    path = "/inverse", operation_id = "get_inverse",
    tag = "inverse",
    params(InverseQuery),
    responses(
        (status = 200, description = "Invariants, initial conditions, and the envelope they achieve", body = InverseResponse),
        (status = 422, description = "Invalid or unreachable target; approximate inverse outside the domain (with `details.h`, `details.h_max`)", body = ErrorBody),
        QueryRejections,
        Unavailable,
    )
)]
pub async fn inverse_get(
    State(state): State<AppState>,
    ApiQuery(query): ApiQuery<InverseQuery>,
) -> Result<Json<InverseResponse>, ApiError> {
    let input = query
        .body()?
        .parse()
        .map_err(ApiError::named_by_query_parameter)?;
    let answer = state.solver.run(move || solve(input)).await;
    Ok(Json(answer.map_err(ApiError::named_by_query_parameter)?))
}

/// A validated `POST /inverse` body.
struct InverseInput {
    scale: Scale,
    target: Target,
    alpha: Alpha,
    spring: Option<PendulumParams>,
    method: InverseMethod,
    /// The target as requested (degrees echoed exactly when given in degrees).
    echoed: EnvelopeTarget,
}

impl InverseBody {
    /// Validate into solver types (errors name the body's keys).
    fn parse(&self) -> Result<InverseInput, ApiError> {
        let rad = match (self.precession_deg, self.precession_rad) {
            (Some(d), None) => InvalidInput::finite("precession_deg", d)
                .map_err(ApiError::from)?
                .to_radians(),
            (None, Some(r)) => r,
            _ => {
                return Err(ApiError::new(
                    ErrorCode::InvalidBody,
                    "give exactly one of `precession_deg` and `precession_rad`",
                ))
            }
        };
        let target = Target::new(self.p, rad).map_err(|mut e| {
            if e.field == "precession" {
                e.field = if self.precession_deg.is_some() {
                    "precession_deg"
                } else {
                    "precession_rad"
                };
            }
            ApiError::from(e)
        })?;
        let spring = self
            .pendulum
            .map(|s| PendulumParams::new(s.g, s.length, s.omega_z))
            .transpose()
            .map_err(|e| ApiError::invalid("pendulum", e))?;
        Ok(InverseInput {
            scale: parse_scale(Some(self.n))?,
            target,
            alpha: parse_alpha(self.alpha)?,
            spring,
            method: self.method.unwrap_or(InverseMethod::Exact),
            echoed: EnvelopeTarget {
                p: target.p(),
                precession_rad: target.precession_rad(),
                precession_deg: self
                    .precession_deg
                    .unwrap_or(target.precession_rad().to_degrees()),
            },
        })
    }
}

/// Solve the target end to end ([`solve_target`]), with the bob for a
/// spring, as the answer.
fn solve(input: InverseInput) -> Result<InverseResponse, ApiError> {
    let InverseInput {
        scale,
        target,
        alpha,
        spring,
        method,
        echoed,
    } = input;
    let solution = solve_target(scale, target, alpha, method.solver())?;
    // A bob out of range is named by the body's `pendulum`.
    let pendulum = spring
        .map(|params| solution.bob(params))
        .transpose()
        .map_err(|e| ApiError::invalid("pendulum", e))?;
    Ok(InverseResponse {
        method,
        invariants: InvariantsNjhOut::from(&solution.inverse.invariants),
        initial_conditions: InitialConditions {
            amplitudes: AmplitudesOut::from(&solution.amplitudes),
            pendulum: pendulum.as_ref().map(PendulumOut::from),
        },
        achieved: angle(solution.achieved.p, solution.achieved.precession_rad),
        target: echoed,
        iterations: solution.inverse.iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both alternatives of the schema read as the body the service parses.
    #[test]
    fn both_alternatives_read_as_the_request_the_service_parses() {
        let bodies = [
            InverseBodySchema::Degrees(InverseInDegrees {
                n: 1.0,
                p: 0.9,
                precession_deg: 30.0,
                method: Some(InverseMethod::Exact),
                alpha: None,
                pendulum: None,
            }),
            InverseBodySchema::Radians(InverseInRadians {
                n: 1.0,
                p: 0.9,
                precession_rad: 0.5,
                method: None,
                alpha: Some(0.5),
                pendulum: Some(SpringDto {
                    g: 9.81,
                    length: 1.0,
                    omega_z: None,
                }),
            }),
        ];
        for body in bodies {
            let json = serde_json::to_string(&body).expect("serialisable");
            let read: Result<InverseBody, _> = serde_json::from_str(&json);
            assert!(read.is_ok(), "{json}: {read:?}");
        }
    }
}
