//! `/envelope`: roots, pulsation, period, exact precession and regime of a state.

use crate::http::error::{ApiError, ErrorBody};
use crate::http::extract::{ApiJson, ApiQuery};
use crate::http::openapi::refusals::{JsonBodyRejections, QueryRejections, Unavailable};
use crate::http::state::AppState;
use crate::http::wire::physical::{physical_block, PhysicalOut};
use crate::http::wire::regime::RegimeOut;
use crate::http::wire::state::{StateBody, StateBodySchema, StateOnSpring, StateQuery};
use crate::http::wire::InvariantsOut;
use crate::solver::{Alpha, Envelope};
use axum::extract::State;
use axum::Json;
use serde::Serialize;
use utoipa::ToSchema;

/// The envelope of a state (the paper's Question 1).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct EnvelopeResponse {
    /// The invariants used.
    pub invariants: InvariantsOut,
    /// Roots of `Φ(Z) = Z(Z−N+)(Z−N−) − H²`.
    pub roots: RootsOut,
    /// Pulsation amplitude and period.
    pub pulsation: PulsationOut,
    /// Exact precession per pulsation, eq. (dphi).
    pub precession: PrecessionOut,
    /// Elliptic-function data.
    pub elliptic: EllipticOut,
    /// Where the state sits in the domain (the paper's Fig. QED).
    pub regime: RegimeOut,
    /// The `α` used for `p_approx`.
    pub alpha: f64,
    /// The envelope in the units of the spring, when one is known (a
    /// `pendulum` state, or `spring` / `g` and `length` beside the state).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub physical: Option<PhysicalOut>,
}

/// Roots `C1² ≥ C2² ≥ C3²` of `Φ`; `|C|²` oscillates between `C3²` and `C2²`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct RootsOut {
    /// `C1²` (`≥ N+`, never reached).
    pub c1_sq: f64,
    /// `C2²`, the maximum of `|C|²`.
    pub c2_sq: f64,
    /// `C3²`, the minimum of `|C|²`.
    pub c3_sq: f64,
}

/// Pulsation of the envelope.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct PulsationOut {
    /// Exact pulsation amplitude `P = 2(C2²−C3²)/N`, eq. (Pana), in `[0, 1]`.
    pub p: f64,
    /// Approximate `P`, eq. (Papprox), `Z0 = (N+α|J|)/2`; can be negative where
    /// the approximation fails.
    pub p_approx: f64,
    /// Period `T = 2K(k)/(ν√N)` of `|C|²`, eq. (Period-T), in the time unit of
    /// the three-wave equations; `null` at the homoclinic point (infinite, see
    /// `period_note`). At `h = ±h_max` it is the limit `2π/ω_P`.
    #[schema(required = true)]
    pub period: Option<f64>,
    /// Why `period` is `null`, when it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period_note: Option<String>,
    /// Angular pulsation frequency `2π/T` (0 at the homoclinic point).
    pub frequency: f64,
    /// Small-amplitude (EP-mode) pulsation frequency `ω_P = √2 (N²+3J²)^{1/4}`,
    /// eq. (pulsefreq).
    pub ep_frequency: f64,
}

/// Exact precession of the swing plane per pulsation.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct PrecessionOut {
    /// `Δφ` in radians, eq. (dphi); `Δφ(−J,H) = Δφ(J,−H) = −Δφ(J,H)`.
    pub rad: f64,
    /// `Δφ` in degrees.
    pub deg: f64,
    /// Mean precession rate `Δφ/T`, radians per time unit (0 at the homoclinic point).
    pub rate: f64,
}

/// Elliptic-function data of the state.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct EllipticOut {
    /// Parameter `m = k² = (C2²−C3²)/(C1²−C3²)`.
    pub m: f64,
    /// `K(k)`; `null` at the homoclinic point (infinite).
    #[schema(required = true)]
    pub k_complete: Option<f64>,
}

/// Why the period is `null` at the homoclinic point.
pub const HOMOCLINIC_PERIOD_NOTE: &str = "infinite: at j = h = 0 the motion is the homoclinic orbit, which takes infinitely long to leave (and return to) the unstable vertical oscillation";

impl EnvelopeResponse {
    /// Build the response from a computed envelope.
    pub fn new(env: &Envelope, alpha: Alpha, physical: Option<PhysicalOut>) -> Self {
        EnvelopeResponse {
            invariants: InvariantsOut::from(env),
            roots: RootsOut {
                c1_sq: env.c1_sq,
                c2_sq: env.c2_sq,
                c3_sq: env.c3_sq,
            },
            pulsation: PulsationOut {
                p: env.p,
                p_approx: env.p_approx,
                period: env.period,
                period_note: env
                    .period
                    .is_none()
                    .then(|| HOMOCLINIC_PERIOD_NOTE.to_string()),
                frequency: env.frequency,
                ep_frequency: env.ep_frequency,
            },
            precession: PrecessionOut {
                rad: env.precession_rad,
                deg: env.precession_rad.to_degrees(),
                rate: env.precession_rate,
            },
            elliptic: EllipticOut {
                m: env.m,
                k_complete: env.k_complete,
            },
            regime: env.regime.into(),
            alpha: alpha.value(),
            physical,
        }
    }
}

/// The answer to a body (the POST's, or the one a GET's query stands for).
async fn answer(state: &AppState, request: &StateBody) -> Result<Json<EnvelopeResponse>, ApiError> {
    let (input, alpha) = request.parse()?;
    respond(state, input, alpha).await
}

async fn respond(
    state: &AppState,
    input: StateOnSpring,
    alpha: Alpha,
) -> Result<Json<EnvelopeResponse>, ApiError> {
    state.solver.run_inline(move || {
        let env = Envelope::new(&input.invariants, alpha)?;
        let physical = physical_block(&env, &input)?;
        Ok(Json(EnvelopeResponse::new(&env, alpha, physical)))
    })
}

/// Envelope of a state given in the body.
///
/// The state is exactly one of `invariants` (N, J, H) or `amplitudes` (A, B, C).
/// Rules beyond the schema: `|j| ≤ n`, `j = 0` or `|j|/n ≥ 1e-300`, and
/// `|h| ≤ h_max(n, j)` (the edge of the accessible domain, within 4 ulps);
/// amplitudes must have some motion. Each is a 422 naming its field.
#[utoipa::path(
    post,
    path = "/envelope", operation_id = "post_envelope",
    tag = "envelope",
    request_body(content = StateBodySchema, examples(
        ("invariants" = (value = json!({"invariants": {"n": 1.0, "j": 0.3, "h": 0.05}}))),
        ("amplitudes" = (value = json!({"amplitudes": {"a": {"re": 0.6, "im": 0.0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}}))),
    )),
    responses(
        (status = 200, description = "The envelope", body = EnvelopeResponse),
        (status = 422, description = "Invalid state", body = ErrorBody),
        JsonBodyRejections,
        Unavailable,
    )
)]
pub async fn envelope_post(
    State(state): State<AppState>,
    ApiJson(request): ApiJson<StateBody>,
) -> Result<Json<EnvelopeResponse>, ApiError> {
    answer(&state, &request).await
}

/// Envelope of a state given as query parameters.
///
/// The same answer as `POST /envelope` for `invariants` {n, j, h}. Rules beyond
/// the schema: `|j| ≤ n`, `j = 0` or `|j|/n ≥ 1e-300`, `|h| ≤ h_max(n, j)`
/// (422 naming the parameter).
#[utoipa::path(
    get,
    path = "/envelope", operation_id = "get_envelope",
    tag = "envelope",
    params(StateQuery),
    responses(
        (status = 200, description = "The envelope", body = EnvelopeResponse),
        (status = 422, description = "Invalid state", body = ErrorBody),
        QueryRejections,
        Unavailable,
    )
)]
pub async fn envelope_get(
    State(state): State<AppState>,
    ApiQuery(query): ApiQuery<StateQuery>,
) -> Result<Json<EnvelopeResponse>, ApiError> {
    let request = query.body()?;
    answer(&state, &request)
        .await
        .map_err(ApiError::named_by_query_parameter)
}
