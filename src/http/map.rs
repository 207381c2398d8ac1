//! `/map`: the grid of the paper's contour figures, as data.

use super::budget::MAX_JSON_NUMBER_BYTES;
use super::dto::{parse_alpha, parse_scale};
use super::error::{ApiError, ErrorBody};
use super::extract::ApiQuery;
use super::responses::{QueryRejections, Unavailable};
use super::AppState;
use crate::solver::map::{map, Map, MapPoint, Worst};
use axum::extract::State;
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;
use utoipa::{IntoParams, ToSchema};

/// Query of `GET /map`.
#[derive(Debug, Clone, Copy, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct MapQuery {
    /// `N`, in `[1e-100, 1e100]` (the map is scale invariant; default 1).
    #[param(example = 1.0)]
    #[param(minimum = 1e-100, maximum = 1e100)]
    pub n: Option<f64>,
    /// Points in `j` (interior of `(0, n)`), ≥ 2; `nj × nh ≤ 250 000`.
    #[param(example = 60)]
    #[param(minimum = 2, maximum = 125000)]
    pub nj: u64,
    /// Points in `h` for each `j`, from 0 to `h_max` (edge included), ≥ 2.
    #[param(example = 60)]
    #[param(minimum = 2, maximum = 125000)]
    pub nh: u64,
    /// `α ∈ [0, 1]` of (Optform) and (Papprox); default 0.458.
    #[param(example = 0.458)]
    #[param(minimum = 0.0, maximum = 1.0)]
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
    #[schema(value_type = Vec<Vec<f64>>)]
    pub precession_rad: Box<RawValue>,
    /// Exact `P`, eq. (Pana).
    #[schema(value_type = Vec<Vec<f64>>)]
    pub p: Box<RawValue>,
    /// (Papprox).
    #[schema(value_type = Vec<Vec<f64>>)]
    pub p_approx: Box<RawValue>,
    /// Period, eq. (Period-T).
    #[schema(value_type = Vec<Vec<Option<f64>>>)]
    pub period: Box<RawValue>,
    /// Errors (approximation − exact) in degrees.
    #[schema(value_type = Vec<Vec<f64>>)]
    pub error_deg_dgc: Box<RawValue>,
    /// See `error_deg_dgc`.
    #[schema(value_type = Vec<Vec<f64>>)]
    pub error_deg_alternative: Box<RawValue>,
    /// See `error_deg_dgc`.
    #[schema(value_type = Vec<Vec<f64>>)]
    pub error_deg_optimal: Box<RawValue>,
    /// See `error_deg_dgc`; `null` at `h = 0`, where (delphiEP) diverges.
    #[schema(value_type = Vec<Vec<Option<f64>>>)]
    pub error_deg_elliptic_parabolic: Box<RawValue>,
    /// See `error_deg_dgc`.
    #[schema(value_type = Vec<Vec<f64>>)]
    pub error_deg_appendix_c: Box<RawValue>,
    /// `p_approx − p`.
    #[schema(value_type = Vec<Vec<f64>>)]
    pub error_p_approx: Box<RawValue>,
    /// Summary.
    pub summary: MapSummary,
}

/// `[]`, as raw JSON.
fn empty_array() -> Box<RawValue> {
    serde_json::value::to_raw_value(&[0u8; 0]).unwrap_or_default()
}

/// One `[nj][nh]` array of the map, rendered as JSON.
fn grid<T: Serialize>(m: &Map, f: impl Fn(&MapPoint) -> T) -> Box<RawValue> {
    let rows: Vec<Vec<T>> = m
        .points
        .iter()
        .map(|row| row.iter().map(&f).collect())
        .collect();
    // Serializing floats and `None` cannot fail (serde_json writes a
    // non-finite float as `null`); the fallback keeps the handler panic-free.
    serde_json::value::to_raw_value(&rows).unwrap_or_else(|_| empty_array())
}

fn worst(w: Worst) -> WorstOut {
    WorstOut {
        error: w.error,
        j: w.j,
        h: w.h,
    }
}

impl MapResponse {
    pub fn new(m: &Map) -> MapResponse {
        let [dgc, alternative, optimal, ep, appendix_c, worst_p_approx] = m.worst;
        // The ten arrays are most of the work of a large response (about 40 %
        // of a 200 × 200 request): render them side by side.
        let ((precession_rad, p, p_approx), (period, error_deg_dgc, error_deg_alternative)) =
            rayon::join(
                || {
                    let (a, (b, c)) = rayon::join(
                        || grid(m, |p| p.precession_rad),
                        || rayon::join(|| grid(m, |p| p.p), || grid(m, |p| p.p_approx)),
                    );
                    (a, b, c)
                },
                || {
                    let (a, (b, c)) = rayon::join(
                        || grid(m, |p| p.period),
                        || {
                            rayon::join(
                                || grid(m, |p| p.error_deg_dgc),
                                || grid(m, |p| p.error_deg_alternative),
                            )
                        },
                    );
                    (a, b, c)
                },
            );
        let (
            (error_deg_optimal, error_deg_elliptic_parabolic),
            (error_deg_appendix_c, error_p_approx),
        ) = rayon::join(
            || {
                rayon::join(
                    || grid(m, |p| p.error_deg_optimal),
                    || grid(m, |p| p.error_deg_elliptic_parabolic),
                )
            },
            || {
                rayon::join(
                    || grid(m, |p| p.error_deg_appendix_c),
                    || grid(m, |p| p.error_p_approx),
                )
            },
        );
        MapResponse {
            n: m.n,
            alpha: m.alpha,
            j: m.j.clone(),
            h_max: m.h_max.clone(),
            u: m.u.clone(),
            precession_rad,
            p,
            p_approx,
            period,
            error_deg_dgc,
            error_deg_alternative,
            error_deg_optimal,
            error_deg_elliptic_parabolic,
            error_deg_appendix_c,
            error_p_approx,
            summary: MapSummary {
                max_abs_error_deg: MaxErrors {
                    dgc: worst(dgc),
                    alternative: worst(alternative),
                    optimal: worst(optimal),
                    elliptic_parabolic: worst(ep),
                    appendix_c: worst(appendix_c),
                    p_approx: worst(worst_p_approx),
                },
                best_alpha: BestAlpha {
                    alpha: m.best_alpha.0,
                    max_abs_error_deg: m.best_alpha.1,
                },
            },
        }
    }
}

/// The exact precession, pulsation and the approximations' errors on a grid.
///
/// The grid covers the accessible domain (Figs. NumAna, DgcAna, Pamp): `nj`
/// values of `j` in `[0, n)` and, for each, `nh` values of `h` from 0 to
/// `h_max(n, j)`. Rules beyond the schema: `nj × nh ≤ 250 000`, and a
/// response predicted larger than the response budget is a 422 naming `nj`.
#[utoipa::path(
    get,
    path = "/map", operation_id = "get_map",
    tag = "map",
    params(MapQuery),
    responses(
        (status = 200, description = "The grid", body = MapResponse),
        (status = 422, description = "Grid too large or parameters out of range", body = ErrorBody),
        QueryRejections,
        Unavailable,
    )
)]
pub async fn map_get(
    State(state): State<AppState>,
    ApiQuery(query): ApiQuery<MapQuery>,
) -> Result<Response, ApiError> {
    let alpha = parse_alpha(query.alpha)?;
    let n = parse_scale(query.n)?;
    crate::solver::map::check_grid(query.nj, query.nh).map_err(|e| ApiError::invalid("", e))?;
    let reservation = state
        .responses
        .reserve(predicted_bytes(query.nj * query.nh), "nj")?;
    let body = state
        .solver
        .run(move || {
            let grid = map(n, query.nj, query.nh, alpha)?;
            let response = MapResponse::new(&grid);
            drop(grid);
            // Rendered on the blocking pool: tens of MB for the largest grids.
            serde_json::to_vec(&response).map_err(ApiError::internal)
        })
        .await?;
    // Tagged here: the held body must not be collected again to hash it.
    let tag = super::caching::etag_of(&body);
    Ok((
        [
            (
                header::CONTENT_TYPE,
                HeaderValue::from_static("application/json"),
            ),
            (header::ETAG, tag),
        ],
        reservation.hold(body),
    )
        .into_response())
}

/// Arrays of one value per grid point in the response.
const ARRAYS_PER_POINT: u64 = 10;

/// Memory a map may take until its body is sent: per point, each array's
/// JSON text twice (the arrays are rendered, then copied into the body; the
/// solver's points, about fifteen doubles, are dropped before the copy).
fn predicted_bytes(points: u64) -> u64 {
    points * 2 * ARRAYS_PER_POINT * MAX_JSON_NUMBER_BYTES
}
