//! `/map`: the grid of the paper's contour figures, as data.

use super::error::{ApiError, ErrorBody};
use super::extract::ApiQuery;
use super::AppState;
use crate::solver::map::{map, Map, MapPoint, Worst};
use crate::solver::Alpha;
use axum::extract::State;
use axum::Json;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

/// Query of `GET /map`.
#[derive(Debug, Clone, Copy, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct MapQuery {
    /// `N`, in `[1e-100, 1e100]` (the map is scale invariant; default 1).
    #[param(example = 1.0)]
    pub n: Option<f64>,
    /// Points in `j` (interior of `(0, n)`), ≥ 2; `nj × nh ≤ 250 000`.
    #[param(example = 60)]
    pub nj: u64,
    /// Points in `h` for each `j`, from 0 to `h_max` (edge included), ≥ 2.
    #[param(example = 60)]
    pub nh: u64,
    /// `α ∈ [0, 1]` of (Optform) and (Papprox); default 0.458.
    #[param(example = 0.458)]
    pub alpha: Option<f64>,
}

/// Where an approximation is worst.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct WorstOut {
    /// Largest |error|, with its sign (degrees; for `p_approx`, in `P`).
    pub error: f64,
    /// `j` there.
    pub j: f64,
    /// `h` there.
    pub h: f64,
}

/// Largest errors of the approximations over the grid.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MaxErrors {
    /// (DulCush).
    pub dgc: WorstOut,
    /// (Altform).
    pub alternative: WorstOut,
    /// (Optform) with the request's α.
    pub optimal: WorstOut,
    /// (delphiEP), where defined (`h > 0`).
    pub elliptic_parabolic: WorstOut,
    /// Appendix C.
    pub appendix_c: WorstOut,
    /// (Papprox), in units of `P`.
    pub p_approx: WorstOut,
}

/// The α that minimises the largest error of (Optform) over the grid.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct BestAlpha {
    /// α (the paper found 0.458 by experiment).
    pub alpha: f64,
    /// The largest |error| of (Optform) at this α, degrees.
    pub max_abs_error_deg: f64,
}

/// Summary of the grid.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapSummary {
    /// Largest errors.
    pub max_abs_error_deg: MaxErrors,
    /// Best α.
    pub best_alpha: BestAlpha,
}

/// The grid: axes, `[nj][nh]` arrays, summary.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapResponse {
    /// `N`.
    pub n: f64,
    /// α used.
    pub alpha: f64,
    /// `j_i` (length nj).
    pub j: Vec<f64>,
    /// `h_max(n, j_i)` (length nj).
    pub h_max: Vec<f64>,
    /// `u_k = h/h_max` (length nh), from 0 to 1: `h_{ik} = u_k h_max_i`.
    pub u: Vec<f64>,
    /// Exact `Δφ`, eq. (dphi), radians.
    pub precession_rad: Vec<Vec<f64>>,
    /// Exact `P`, eq. (Pana).
    pub p: Vec<Vec<f64>>,
    /// (Papprox).
    pub p_approx: Vec<Vec<f64>>,
    /// Period, eq. (Period-T).
    pub period: Vec<Vec<Option<f64>>>,
    /// Errors (approximation − exact) in degrees.
    pub error_deg_dgc: Vec<Vec<f64>>,
    /// See `error_deg_dgc`.
    pub error_deg_alternative: Vec<Vec<f64>>,
    /// See `error_deg_dgc`.
    pub error_deg_optimal: Vec<Vec<f64>>,
    /// See `error_deg_dgc`; `null` at `h = 0`, where (delphiEP) diverges.
    pub error_deg_elliptic_parabolic: Vec<Vec<Option<f64>>>,
    /// See `error_deg_dgc`.
    pub error_deg_appendix_c: Vec<Vec<f64>>,
    /// `p_approx − p`.
    pub error_p_approx: Vec<Vec<f64>>,
    /// Summary.
    pub summary: MapSummary,
}

fn grid<T>(m: &Map, f: impl Fn(&MapPoint) -> T) -> Vec<Vec<T>> {
    m.points
        .iter()
        .map(|row| row.iter().map(&f).collect())
        .collect()
}

fn worst(w: Worst) -> WorstOut {
    WorstOut {
        error: w.error,
        j: w.j,
        h: w.h,
    }
}

impl MapResponse {
    fn new(m: &Map) -> MapResponse {
        let [dgc, alternative, optimal, ep, appendix_c, p_approx] = m.worst;
        MapResponse {
            n: m.n,
            alpha: m.alpha,
            j: m.j.clone(),
            h_max: m.h_max.clone(),
            u: m.u.clone(),
            precession_rad: grid(m, |p| p.precession_rad),
            p: grid(m, |p| p.p),
            p_approx: grid(m, |p| p.p_approx),
            period: grid(m, |p| p.period),
            error_deg_dgc: grid(m, |p| p.error_deg_dgc),
            error_deg_alternative: grid(m, |p| p.error_deg_alternative),
            error_deg_optimal: grid(m, |p| p.error_deg_optimal),
            error_deg_elliptic_parabolic: grid(m, |p| p.error_deg_elliptic_parabolic),
            error_deg_appendix_c: grid(m, |p| p.error_deg_appendix_c),
            error_p_approx: grid(m, |p| p.error_p_approx),
            summary: MapSummary {
                max_abs_error_deg: MaxErrors {
                    dgc: worst(dgc),
                    alternative: worst(alternative),
                    optimal: worst(optimal),
                    elliptic_parabolic: worst(ep),
                    appendix_c: worst(appendix_c),
                    p_approx: worst(p_approx),
                },
                best_alpha: BestAlpha {
                    alpha: m.best_alpha.0,
                    max_abs_error_deg: m.best_alpha.1,
                },
            },
        }
    }
}

/// The exact precession, pulsation and the approximations' errors on a grid
/// over the accessible domain (Figs. NumAna, DgcAna, Pamp).
#[utoipa::path(
    get,
    path = "/map",
    tag = "map",
    params(MapQuery),
    responses(
        (status = 200, description = "The grid", body = MapResponse),
        (status = 400, description = "Missing, unknown or non-numeric parameter", body = ErrorBody),
        (status = 422, description = "Grid too large or parameters out of range", body = ErrorBody),
    )
)]
pub async fn map_get(
    State(state): State<AppState>,
    ApiQuery(query): ApiQuery<MapQuery>,
) -> Result<Json<MapResponse>, ApiError> {
    let alpha = query
        .alpha
        .map(Alpha::new)
        .transpose()
        .map_err(|e| ApiError::invalid("", e))?
        .unwrap_or_default();
    crate::solver::map::check_grid(query.nj, query.nh).map_err(|e| ApiError::invalid("", e))?;
    let n = query.n.unwrap_or(1.0);
    state
        .solver
        .run(move || Ok(Json(MapResponse::new(&map(n, query.nj, query.nh, alpha)?))))
        .await
}
