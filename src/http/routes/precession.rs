//! `/precession`: the exact precession angle and every approximation, with errors.

use crate::http::error::{ApiError, ErrorBody};
use crate::http::extract::{ApiJson, ApiQuery};
use crate::http::openapi::refusals::{JsonBodyRejections, QueryRejections, Unavailable};
use crate::http::state::AppState;
use crate::http::wire::physical::{physical_block, PhysicalOut};
use crate::http::wire::state::{StateBody, StateBodySchema, StateOnSpring, StateQuery};
use crate::http::wire::InvariantsOut;
use crate::solver::{Alpha, Envelope, ExactForms, FormValue};
use axum::extract::State;
use axum::Json;
use serde::Serialize;
use utoipa::ToSchema;

/// The precession angle per pulsation, exact and approximate.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct PrecessionResponse {
    /// The invariants used.
    pub invariants: InvariantsOut,
    /// The exact angle (Jacobi form, eq. (dphi)).
    pub exact: Angle,
    /// Every method: the exact forms (jacobi, weierstrass, theta), then the
    /// approximations.
    pub methods: Vec<MethodResult>,
    /// The `α` used by `optimal`.
    pub alpha: f64,
    /// The envelope in the units of the spring, when one is known (a
    /// `pendulum` state, or `spring` / `g` and `length` beside the state).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub physical: Option<PhysicalOut>,
}

/// An angle in radians and degrees.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Angle {
    /// Radians.
    pub rad: f64,
    /// Degrees.
    pub deg: f64,
}

/// Which formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum PrecessionMethod {
    /// Exact, Jacobi form with complete elliptic integrals of the third kind, eq. (dphi).
    Jacobi,
    /// Exact, Weierstrass form with `ζ(κ±)`, eq. (delphi1).
    Weierstrass,
    /// Exact, theta form of Appendix B with Jacobi's `Z(d±)`, eq. (delphi3).
    Theta,
    /// Small-amplitude EP estimate `Ω T_P`, eq. (delphiEP).
    EllipticParabolic,
    /// Dullin–Giacobbe–Cushman, eq. (DulCush).
    Dgc,
    /// Alternative quadratic fit, eq. (Altform).
    Alternative,
    /// Optimal formula with parameter α, eq. (Optform).
    Optimal,
    /// Best quadratic fit at `Z = N+`, Appendix C.
    AppendixC,
}

impl PrecessionMethod {
    /// The paper's equation label.
    pub fn equation(self) -> &'static str {
        match self {
            PrecessionMethod::Jacobi => "dphi",
            PrecessionMethod::Weierstrass => "delphi1",
            PrecessionMethod::Theta => "delphi3",
            PrecessionMethod::EllipticParabolic => "delphiEP",
            PrecessionMethod::Dgc => "DulCush",
            PrecessionMethod::Alternative => "Altform",
            PrecessionMethod::Optimal => "Optform",
            PrecessionMethod::AppendixC => "Appendix C",
        }
    }
}

/// One method's value and its difference from the exact angle.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MethodResult {
    /// The method.
    pub method: PrecessionMethod,
    /// The paper's equation label.
    pub equation: String,
    /// Radians; `null` where the formula is undefined (see `note`).
    #[schema(required = true)]
    pub rad: Option<f64>,
    /// Degrees; `null` where the formula is undefined.
    #[schema(required = true)]
    pub deg: Option<f64>,
    /// `deg − exact.deg`; `null` where the formula is undefined.
    #[schema(required = true)]
    pub error_deg: Option<f64>,
    /// Why the value is `null`, when it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl MethodResult {
    fn new(method: PrecessionMethod, rad: Option<f64>, exact_rad: f64, note: &str) -> Self {
        MethodResult {
            method,
            equation: method.equation().to_string(),
            rad,
            deg: rad.map(f64::to_degrees),
            error_deg: rad.map(|r| (r - exact_rad).to_degrees()),
            note: rad.is_none().then(|| note.to_string()),
        }
    }
}

impl PrecessionResponse {
    /// Build the response from a computed envelope and the other exact forms.
    pub fn new(
        env: &Envelope,
        forms: &ExactForms,
        alpha: Alpha,
        physical: Option<PhysicalOut>,
    ) -> Self {
        let exact = env.precession_rad;
        let a = env.approximations;
        let m = |method, rad| MethodResult::new(method, rad, exact, "");
        let form = |method, value: &Result<FormValue, &'static str>| match value {
            Ok(v) => MethodResult::new(method, Some(v.rad), exact, ""),
            Err(reason) => MethodResult::new(method, None, exact, reason),
        };
        PrecessionResponse {
            invariants: InvariantsOut::from(env),
            exact: Angle {
                rad: exact,
                deg: exact.to_degrees(),
            },
            methods: vec![
                m(PrecessionMethod::Jacobi, Some(exact)),
                form(PrecessionMethod::Weierstrass, &forms.weierstrass),
                form(PrecessionMethod::Theta, &forms.theta),
                MethodResult::new(
                    PrecessionMethod::EllipticParabolic,
                    a.elliptic_parabolic,
                    exact,
                    "undefined at h = 0: the small-amplitude estimate diverges there",
                ),
                m(PrecessionMethod::Dgc, Some(a.dgc)),
                m(PrecessionMethod::Alternative, Some(a.alternative)),
                m(PrecessionMethod::Optimal, Some(a.optimal)),
                m(PrecessionMethod::AppendixC, Some(a.appendix_c)),
            ],
            alpha: alpha.value(),
            physical,
        }
    }
}

/// The answer to a body (the POST's, or the one a GET's query stands for).
async fn answer(
    state: &AppState,
    request: &StateBody,
) -> Result<Json<PrecessionResponse>, ApiError> {
    let (input, alpha) = request.parse()?;
    respond(state, input, alpha).await
}

async fn respond(
    state: &AppState,
    input: StateOnSpring,
    alpha: Alpha,
) -> Result<Json<PrecessionResponse>, ApiError> {
    state.solver.run_inline(move || {
        let env = Envelope::new(&input.invariants, alpha)?;
        let forms = ExactForms::new(&input.invariants)?;
        let physical = physical_block(&env, &input)?;
        Ok(Json(PrecessionResponse::new(&env, &forms, alpha, physical)))
    })
}

/// Precession of a state given in the body.
///
/// The exact Δφ per pulsation, eq. (dphi), in its three forms, and every
/// elementary approximation with its error. The state is exactly one of
/// `invariants` or `amplitudes`; rules beyond the schema: `|j| ≤ n`,
/// `|h| ≤ h_max(n, j)` (422 naming the field).
#[utoipa::path(
    post,
    path = "/precession", operation_id = "post_precession",
    tag = "precession",
    request_body(content = StateBodySchema, examples(
        ("invariants" = (value = json!({"invariants": {"n": 1.0, "j": 0.3, "h": 0.05}, "alpha": 0.458}))),
        ("amplitudes" = (value = json!({"amplitudes": {"a": {"re": 0.6, "im": 0.0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}}))),
    )),
    responses(
        (status = 200, description = "Exact and approximate precession", body = PrecessionResponse),
        (status = 422, description = "Invalid state or alpha", body = ErrorBody),
        JsonBodyRejections,
        Unavailable,
    )
)]
pub async fn precession_post(
    State(state): State<AppState>,
    ApiJson(request): ApiJson<StateBody>,
) -> Result<Json<PrecessionResponse>, ApiError> {
    answer(&state, &request).await
}

/// Precession of a state given as query parameters.
///
/// The same answer as `POST /precession` for invariants {n, j, h}. Rules beyond
/// the schema: `|j| ≤ n`, `|h| ≤ h_max(n, j)` (422 naming the parameter).
#[utoipa::path(
    get,
    path = "/precession", operation_id = "get_precession",
    tag = "precession",
    params(StateQuery),
    responses(
        (status = 200, description = "Exact and approximate precession", body = PrecessionResponse),
        (status = 422, description = "Invalid state or alpha", body = ErrorBody),
        QueryRejections,
        Unavailable,
    )
)]
pub async fn precession_get(
    State(state): State<AppState>,
    ApiQuery(query): ApiQuery<StateQuery>,
) -> Result<Json<PrecessionResponse>, ApiError> {
    let request = query.body()?;
    answer(&state, &request)
        .await
        .map_err(ApiError::named_by_query_parameter)
}
