//! A grid over the accessible `(J, H)` domain: the exact precession and
//! pulsation, the approximations and their errors — the data of the paper's
//! Figs. NumAna, DgcAna and Pamp — and the `α` that makes the optimal formula
//! best (the paper found 0.458 by experiment).

use super::error::{InvalidInput, InvalidKind, SolverError};
use super::precession::approximations::pulsation_approx;
use super::state::{h_max, Invariants};
use super::{Alpha, Envelope};
use rayon::prelude::*;
use std::f64::consts::SQRT_2;

/// Most grid points of one map.
pub const MAX_MAP_POINTS: usize = 250_000;

/// Resolution of the search for the best `α` (the paper quotes 3 digits; the
/// golden section needs about 24 evaluations for 1e-5).
const ALPHA_RESOLUTION: f64 = 1e-5;

/// Iteration cap of that search.
const ALPHA_SEARCH_ITER: usize = 60;

/// One grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapPoint {
    /// Exact `Δφ`, eq. (dphi).
    pub precession_rad: f64,
    /// Exact `P`, eq. (Pana).
    pub p: f64,
    /// `P` of eq. (Papprox).
    pub p_approx: f64,
    /// Period; `None` only at the homoclinic point (not on the grid).
    pub period: Option<f64>,
    /// Errors in degrees (approximation − exact) of DGC, alternative, optimal,
    /// EP (`None` at `h = 0`) and Appendix C.
    pub error_deg_dgc: f64,
    /// See `error_deg_dgc`.
    pub error_deg_alternative: f64,
    /// See `error_deg_dgc`.
    pub error_deg_optimal: f64,
    /// See `error_deg_dgc`.
    pub error_deg_elliptic_parabolic: Option<f64>,
    /// See `error_deg_dgc`.
    pub error_deg_appendix_c: f64,
    /// `p_approx − p`.
    pub error_p_approx: f64,
}

/// The worst error of one approximation over the grid, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Worst {
    /// The signed error at the worst point.
    pub error: f64,
    /// `j` there.
    pub j: f64,
    /// `h` there.
    pub h: f64,
}

/// A computed map.
#[derive(Debug, Clone, PartialEq)]
pub struct Map {
    /// `N`.
    pub n: f64,
    /// `α` of the optimal formula and of `p_approx`.
    pub alpha: f64,
    /// `j_i = N (i+1)/(nj+1)`, interior points of `(0, N)`.
    pub j: Vec<f64>,
    /// `h_max(N, j_i)`.
    pub h_max: Vec<f64>,
    /// `u_k = k/(nh−1)`: `h_{ik} = u_k h_max(j_i)`, from 0 to the edge included.
    pub u: Vec<f64>,
    /// `[nj][nh]` points.
    pub points: Vec<Vec<MapPoint>>,
    /// Worst signed errors: DGC, alternative, optimal, EP, Appendix C (degrees), `p_approx`.
    pub worst: [Worst; 6],
    /// The `α` minimising the largest |error| of the optimal formula over the grid, and that error (degrees).
    pub best_alpha: (f64, f64),
}

/// Validate the grid size.
pub fn check_grid(nj: u64, nh: u64) -> Result<(), InvalidInput> {
    for (field, v) in [("nj", nj), ("nh", nh)] {
        if v < 2 {
            return Err(InvalidInput::new(
                field,
                InvalidKind::OutOfRange,
                format!("{field} = {v}: at least 2 points are needed"),
            ));
        }
    }
    if nj.saturating_mul(nh) > MAX_MAP_POINTS as u64 {
        return Err(InvalidInput::new(
            "nj",
            InvalidKind::OutOfRange,
            format!(
                "nj × nh = {} exceeds the limit of {MAX_MAP_POINTS} points",
                nj.saturating_mul(nh)
            ),
        ));
    }
    Ok(())
}

/// Compute the map (rows in parallel with rayon).
pub fn map(n: f64, nj: u64, nh: u64, alpha: Alpha) -> Result<Map, SolverError> {
    check_grid(nj, nh)?;
    Invariants::new(n, 0.0, 0.0)?;
    let (nj, nh) = (nj as usize, nh as usize);
    let j: Vec<f64> = (0..nj)
        .map(|i| n * (i + 1) as f64 / (nj + 1) as f64)
        .collect();
    let edges: Vec<f64> = j.iter().map(|&ji| h_max(n, ji)).collect();
    let u: Vec<f64> = (0..nh).map(|k| k as f64 / (nh - 1) as f64).collect();
    let points: Vec<Vec<MapPoint>> = j
        .par_iter()
        .zip(&edges)
        .map(|(&ji, &edge)| {
            u.iter()
                .map(|&uk| point(n, ji, uk * edge, alpha))
                .collect::<Result<Vec<_>, SolverError>>()
        })
        .collect::<Result<_, _>>()?;
    let mut worst = [Worst {
        error: 0.0,
        j: 0.0,
        h: 0.0,
    }; 6];
    for (i, row) in points.iter().enumerate() {
        for (k, pt) in row.iter().enumerate() {
            let h = u[k] * edges[i];
            let errors = [
                Some(pt.error_deg_dgc),
                Some(pt.error_deg_alternative),
                Some(pt.error_deg_optimal),
                pt.error_deg_elliptic_parabolic,
                Some(pt.error_deg_appendix_c),
                Some(pt.error_p_approx),
            ];
            for (w, e) in worst.iter_mut().zip(errors) {
                if let Some(e) = e {
                    if e.abs() > w.error.abs() {
                        *w = Worst {
                            error: e,
                            j: j[i],
                            h,
                        };
                    }
                }
            }
        }
    }
    let best_alpha = best_alpha(n, &j, &edges, &u, &points);
    Ok(Map {
        n,
        alpha: alpha.value(),
        j,
        h_max: edges,
        u,
        points,
        worst,
        best_alpha,
    })
}

fn point(n: f64, j: f64, h: f64, alpha: Alpha) -> Result<MapPoint, SolverError> {
    let env = Envelope::new(&Invariants::new(n, j, h)?, alpha)?;
    let a = env.approximations;
    let exact = env.precession_rad;
    let err = |v: f64| (v - exact).to_degrees();
    Ok(MapPoint {
        precession_rad: exact,
        p: env.p,
        p_approx: pulsation_approx(n, j, h, alpha),
        period: env.period,
        error_deg_dgc: err(a.dgc),
        error_deg_alternative: err(a.alternative),
        error_deg_optimal: err(a.optimal),
        error_deg_elliptic_parabolic: a.elliptic_parabolic.map(err),
        error_deg_appendix_c: err(a.appendix_c),
        error_p_approx: env.p_approx - env.p,
    })
}

/// Golden-section search on `α ∈ [0, 1]` of the largest |error| of (Optform)
/// over the grid (the maximum is unimodal in α wherever DGC, α = 0, and the
/// alternative, α = 1, err on opposite sides, as the paper observed).
///
/// At every point the optimal formula's value moves monotonically in α from
/// the DGC value to the alternative one, so its |error| is at most
/// `max(|e_DGC|, |e_alt|)`. With the points sorted by that bound, each
/// evaluation stops as soon as the bound falls below the running maximum:
/// exact, and only a few hundred points are visited.
fn best_alpha(n: f64, j: &[f64], edges: &[f64], u: &[f64], points: &[Vec<MapPoint>]) -> (f64, f64) {
    let mut candidates: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(j.len() * u.len());
    for (i, row) in points.iter().enumerate() {
        for (k, pt) in row.iter().enumerate() {
            let bound = pt
                .error_deg_dgc
                .abs()
                .max(pt.error_deg_alternative.abs())
                .to_radians();
            candidates.push((
                bound * (1.0 + 1e-12),
                j[i],
                u[k] * edges[i],
                pt.precession_rad,
            ));
        }
    }
    candidates.sort_by(|x, y| y.0.total_cmp(&x.0));
    // The largest bounds first, then the rest in parallel chunks, each starting
    // from that maximum and stopping at its first bound below its running one.
    let scan = |chunk: &[(f64, f64, f64, f64)], alpha: f64, mut worst: f64| -> f64 {
        for &(bound, ji, h, exact) in chunk {
            if bound <= worst {
                break;
            }
            // (Optform), as in `Approximations::new`, for j > 0, h ≥ 0.
            let v = (ji * (n + alpha * ji).sqrt()).atan2(2.0 * SQRT_2 * h);
            worst = worst.max((v - exact).abs());
        }
        worst
    };
    let head = candidates.len().min(1024);
    let max_error = |alpha: f64| -> f64 {
        let first = scan(&candidates[..head], alpha, 0.0);
        candidates[head..]
            .par_chunks(4096)
            .map(|chunk| scan(chunk, alpha, first))
            .reduce(|| first, f64::max)
    };
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (max_error(c), max_error(d));
    for _ in 0..ALPHA_SEARCH_ITER {
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = max_error(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = max_error(d);
        }
        if b - a < ALPHA_RESOLUTION {
            break;
        }
    }
    let best = 0.5 * (a + b);
    (best, max_error(best).to_degrees())
}
