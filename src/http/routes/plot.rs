//! `/plot/*.svg`: the paper's pictures, recomputed on demand.

use crate::http::error::code::ErrorCode;
use crate::http::error::{ApiError, ErrorBody};
use crate::http::extract::ApiQuery;
use crate::http::openapi::refusals::{QueryRejections, Unavailable};
use crate::http::runtime::large_response::{render, Caching, Rendered};
use crate::http::state::AppState;
use crate::http::wire::{parse_alpha, parse_scale};
use crate::plot::{bloom::bloom_svg, map::map_svg, trajectory::trajectory_svg};
use crate::solver::figures;
use crate::solver::inverse::{inverse_exact, Target};
use crate::solver::map::{map_of, Wanted};
use crate::solver::{Alpha, InvalidInput, InvalidKind, Invariants};
use axum::extract::State;
use axum::http::HeaderValue;
use axum::response::Response;
use serde::Deserialize;
use utoipa::{IntoParams, ToSchema};

/// A state for a picture: invariants `n, j, h`, or a target `p` + `precession_deg`
/// (reached with the exact inverse).
#[derive(Debug, Clone, Copy, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct PlotStateQuery {
    /// `N` (default 1).
    #[param(minimum = 1e-100, maximum = 1e100)]
    pub n: Option<f64>,
    /// `J` (with `h`).
    pub j: Option<f64>,
    /// `H` (with `j`).
    pub h: Option<f64>,
    /// Target pulsation amplitude (with `precession_deg`).
    #[param(minimum = 0.0, maximum = 1.0)]
    pub p: Option<f64>,
    /// Target precession per pulsation, degrees (with `p`).
    #[param(minimum = -90.0, maximum = 90.0)]
    pub precession_deg: Option<f64>,
    /// Pulsation periods to draw: trajectory default 3; bloom default enough
    /// for about 180° of total precession (the paper's choice); at most 50 and
    /// 200 respectively. A commensurate Δφ closes into a star after the right
    /// number (80° → 9 pulsations, nine points).
    #[param(exclusive_minimum = 0.0)]
    pub periods: Option<f64>,
}

impl PlotStateQuery {
    fn invariants(&self) -> Result<Invariants, ApiError> {
        let scale = parse_scale(self.n)?;
        let n = scale.n();
        match (self.j, self.h, self.p, self.precession_deg) {
            (Some(j), Some(h), None, None) => Invariants::new(n, j, h).map_err(ApiError::from),
            (None, None, Some(p), Some(deg)) => {
                let target = Target::new(
                    p,
                    InvalidInput::finite("precession_deg", deg)
                        .map_err(ApiError::from)?
                        .to_radians(),
                )
                .map_err(ApiError::from)?;
                // Mapped as `/inverse` maps it: an unreachable target is a 422
                // naming `p`, an internal failure a 500.
                let inverse = inverse_exact(scale, target, Alpha::default())?;
                Ok(inverse.invariants)
            }
            _ => Err(ApiError::new(
                ErrorCode::InvalidState,
                "give either `j` and `h` (with optional `n`) or `p` and `precession_deg`",
            )),
        }
    }
}

/// Which quantity a map shows.
#[derive(Debug, Clone, Copy, Deserialize, ToSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PictureQuantity {
    /// Exact Δφ in degrees (Fig. NumAna).
    Precession,
    /// Exact P (Fig. Pamp).
    Pulsation,
    /// Error of (DulCush), degrees (Fig. DgcAna A).
    ErrorDgc,
    /// Error of (Altform), degrees (Fig. DgcAna B).
    ErrorAlternative,
    /// Error of (Optform), degrees (Fig. DgcAna C).
    ErrorOptimal,
    /// Error of Appendix C, degrees.
    ErrorAppendixC,
    /// `p_approx − p` (Fig. Pamp C).
    ErrorPApprox,
    /// The schematic of Fig. QED with the special solutions marked (no grid).
    Regimes,
}

/// Query of `/plot/map.svg`.
#[derive(Debug, Clone, Copy, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct PlotMapQuery {
    /// What to show.
    #[param(inline)]
    pub quantity: PictureQuantity,
    /// `N` (default 1).
    #[param(minimum = 1e-100, maximum = 1e100)]
    pub n: Option<f64>,
    /// Grid points in `j` (default 60, 2…400).
    #[param(minimum = 2, maximum = 400)]
    pub nj: Option<u64>,
    /// Grid points in `h` (default 60, 2…400).
    #[param(minimum = 2, maximum = 400)]
    pub nh: Option<u64>,
    /// `α` (default 0.458).
    #[param(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
}

/// What a map shows: title, unit, and the value of a grid point.
type MapQuantity = (
    &'static str,
    &'static str,
    fn(&crate::solver::map::MapPoint) -> Option<f64>,
);

/// The shape every picture shares: its working memory (`predicted` bytes,
/// refused naming `parameter`) reserved in the budget, drawn on the blocking
/// pool, answered as SVG held in the budget until sent.
async fn picture<F>(
    state: &AppState,
    predicted: u64,
    parameter: &'static str,
    draw: F,
) -> Result<Response, ApiError>
where
    F: FnOnce() -> Result<String, ApiError> + Send + 'static,
{
    render(state, predicted, parameter, Caching::Tagged, move || {
        Ok(Rendered {
            bytes: draw()?.into_bytes(),
            content_type: HeaderValue::from_static("image/svg+xml"),
        })
    })
    .await
}

/// Working memory of a picture at its peak, measured (`tests/memory/`): per
/// point of a map, its solver point, its value and its share of the SVG
/// text while the text grows; per sample of a bloom or time plot, the
/// samples and their share of the text. What any picture takes besides (the
/// frame, the axes, the colour bar, the regimes diagram: at most 63 KB
/// measured, a 2 × 2 map's) is within the 64 KiB every reservation carries
/// on top of its prediction (`ResponseBudget::reserve`).
mod working_memory {
    /// Bytes of a map picture per grid point (388 measured at 400 × 400,
    /// 400 at 60 × 60).
    pub const MAP_POINT: u64 = 420;
    /// Bytes of a bloom or time plot per sample (150 measured).
    pub const SAMPLE: u64 = 200;
}

fn plot_failed(e: crate::plot::PlotError) -> ApiError {
    ApiError::internal(e)
}

/// The bloom: `A_maj` against `φ` over about 180° of precession (Fig. Blooms).
///
/// The state is either `j` and `h` (with optional `n`) or a target `p` and
/// `precession_deg`, reached with the exact inverse: exactly one pair, a rule
/// query parameters cannot state in the schema (422 `invalid_state` otherwise).
/// Also beyond the schema: `|j| ≤ n`, `|h| ≤ h_max(n, j)`, a reachable target.
#[utoipa::path(get, path = "/plot/bloom.svg", operation_id = "plot_bloom_svg", tag = "plot", params(PlotStateQuery),
    responses(
        (status = 200, description = "SVG picture", content_type = "image/svg+xml", body = String),
        (status = 422, description = "Invalid state or target", body = ErrorBody),
        QueryRejections,
        Unavailable,
    ))]
pub async fn bloom_get(
    State(state): State<AppState>,
    ApiQuery(q): ApiQuery<PlotStateQuery>,
) -> Result<Response, ApiError> {
    let inv = q.invariants()?;
    // One envelope, here: it says how many samples the picture takes.
    let plan = figures::BloomPlan::new(&inv, q.periods)?;
    let predicted = working_memory::SAMPLE * plan.samples as u64;
    picture(&state, predicted, "periods", move || {
        let figure = figures::bloom_of(&inv, plan)?;
        let a_major = figure.samples.semi_major();
        let env = &figure.envelope;
        let title = format!(
            "Bloom: P = {:.3}, Δφ = {:.2}° ({} pulsations)",
            env.p,
            env.precession_rad.to_degrees(),
            figure.periods
        );
        bloom_svg(&a_major, &figure.samples.phi, &title).map_err(plot_failed)
    })
    .await
}

/// `|A|, |B|, |C|` and `φ` against time.
///
/// The analytic three-wave solution from the paper's initial condition. The
/// state is either `j` and `h` (with optional `n`) or a target `p` and
/// `precession_deg`: exactly one pair, a rule query parameters cannot state in
/// the schema (422 `invalid_state` otherwise); `|j| ≤ n`, `|h| ≤ h_max(n, j)`.
#[utoipa::path(get, path = "/plot/trajectory.svg", operation_id = "plot_trajectory_svg", tag = "plot", params(PlotStateQuery),
    responses(
        (status = 200, description = "SVG picture", content_type = "image/svg+xml", body = String),
        (status = 422, description = "Invalid state", body = ErrorBody),
        QueryRejections,
        Unavailable,
    ))]
pub async fn trajectory_get(
    State(state): State<AppState>,
    ApiQuery(q): ApiQuery<PlotStateQuery>,
) -> Result<Response, ApiError> {
    let inv = q.invariants()?;
    let periods = q.periods.unwrap_or(figures::DEFAULT_TIME_PLOT_PERIODS);
    let predicted = working_memory::SAMPLE * figures::TIME_PLOT_SAMPLES as u64;
    picture(&state, predicted, "periods", move || {
        let figure = figures::time_plot(&inv, periods)?;
        let (env, samples) = (&figure.envelope, &figure.samples);
        let title = format!(
            "n = {}, j = {}, h = {:.4}: P = {:.3}, Δφ = {:.2}°",
            inv.n(),
            inv.j(),
            inv.h(),
            env.p,
            env.precession_rad.to_degrees()
        );
        let abs = &samples.abs;
        trajectory_svg(
            &samples.t,
            [&abs[0], &abs[1], &abs[2]],
            &samples.phi,
            &title,
        )
        .map_err(plot_failed)
    })
    .await
}

/// A heat map over the accessible domain with the `h_max` curve and a colour bar.
///
/// One of the `/map` quantities on an `nj × nh` grid (each at most 400),
/// drawn as the paper's figures are.
#[utoipa::path(get, path = "/plot/map.svg", operation_id = "plot_map_svg", tag = "plot", params(PlotMapQuery),
    responses(
        (status = 200, description = "SVG picture", content_type = "image/svg+xml", body = String),
        (status = 422, description = "Out-of-range parameter", body = ErrorBody),
        QueryRejections,
        Unavailable,
    ))]
pub async fn map_get(
    State(state): State<AppState>,
    ApiQuery(q): ApiQuery<PlotMapQuery>,
) -> Result<Response, ApiError> {
    let (nj, nh) = (q.nj.unwrap_or(60), q.nh.unwrap_or(60));
    for (field, v) in [("nj", nj), ("nh", nh)] {
        if !(2..=400).contains(&v) {
            return Err(ApiError::invalid(
                "",
                InvalidInput::new(
                    field,
                    InvalidKind::OutOfRange,
                    format!("{field} = {v} must lie in [2, 400]"),
                ),
            ));
        }
    }
    let alpha = parse_alpha(q.alpha)?;
    let n = parse_scale(q.n)?;
    // Every parameter is checked, even those the regimes diagram does not use.
    let Some((title, unit, pick)) = map_quantity(q.quantity) else {
        return picture(&state, 0, "quantity", || {
            crate::plot::regimes::regimes_svg().map_err(plot_failed)
        })
        .await;
    };
    let wanted = match q.quantity {
        PictureQuantity::Precession | PictureQuantity::Pulsation => Wanted::EXACT,
        PictureQuantity::ErrorPApprox => Wanted {
            p_approx: true,
            ..Wanted::EXACT
        },
        _ => Wanted {
            approximations: true,
            ..Wanted::EXACT
        },
    };
    let kernel = state.settings.kernel;
    let predicted = working_memory::MAP_POINT * nj * nh;
    picture(&state, predicted, "nj", move || {
        // Only what the picture shows is computed.
        let m = map_of(kernel, n, nj, nh, alpha, wanted)?;
        let values: Vec<Vec<Option<f64>>> = m
            .points
            .iter()
            .map(|row| row.iter().map(pick).collect())
            .collect();
        map_svg(n.n(), &m.j, &m.h_max, &m.u, &values, title, unit).map_err(plot_failed)
    })
    .await
}

/// Title, unit and value of a grid point of each quantity drawn from `/map`'s
/// data; `None` for the regimes diagram, which is drawn from no data.
fn map_quantity(quantity: PictureQuantity) -> Option<MapQuantity> {
    Some(match quantity {
        PictureQuantity::Precession => ("Exact precession Δφ, eq. (dphi)", "degrees", |p| {
            Some(p.precession_rad.to_degrees())
        }),
        PictureQuantity::Pulsation => ("Pulsation amplitude P, eq. (Pana)", "P", |p| Some(p.p)),
        PictureQuantity::ErrorDgc => ("Error of the DGC formula (DulCush)", "degrees", |p| {
            Some(p.error_deg_dgc)
        }),
        PictureQuantity::ErrorAlternative => (
            "Error of the alternative formula (Altform)",
            "degrees",
            |p| Some(p.error_deg_alternative),
        ),
        PictureQuantity::ErrorOptimal => {
            ("Error of the optimal formula (Optform)", "degrees", |p| {
                Some(p.error_deg_optimal)
            })
        }
        PictureQuantity::ErrorAppendixC => ("Error of Appendix C", "degrees", |p| {
            Some(p.error_deg_appendix_c)
        }),
        PictureQuantity::ErrorPApprox => ("Error of P_approx (Papprox)", "P", |p| {
            Some(p.error_p_approx)
        }),
        PictureQuantity::Regimes => return None,
    })
}
