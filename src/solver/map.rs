//! A grid over the accessible `(J, H)` domain: the exact precession and
//! pulsation, the approximations and their errors — the data of the paper's
//! Figs. NumAna, DgcAna and Pamp — and the `α` that makes the optimal formula
//! best (the paper found 0.458 by experiment).

use super::error::{InvalidInput, InvalidKind, SolverError};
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
        p_approx: env.p_approx,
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
/// At every point the value of (Optform) increases monotonically with α, so on
/// a bracket `[a, b]` its error lies between the errors at `a` and `b`: at most
/// the larger of their magnitudes, and at least the smaller one unless they
/// differ in sign. The largest of those lower bounds bounds the maximum from
/// below anywhere in the bracket, so a point whose upper bound falls below it
/// can never be the maximum there and is dropped. The search stays exact and,
/// as the bracket shrinks, visits only the few points that decide the optimum.
fn best_alpha(n: f64, j: &[f64], edges: &[f64], u: &[f64], points: &[Vec<MapPoint>]) -> (f64, f64) {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let mut active: Vec<Candidate> = points
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, row)| {
            row.iter().enumerate().map(move |(k, pt)| {
                let mut p = Candidate {
                    j: j[i],
                    h: u[k] * edges[i],
                    exact: pt.precession_rad,
                    errors: [0.0; 4],
                };
                for (slot, alpha) in [a, b, c, d].into_iter().enumerate() {
                    p.errors[slot] = p.error(n, alpha);
                }
                p
            })
        })
        .collect();
    let max_at = |active: &[Candidate], slot: usize| -> f64 {
        active
            .iter()
            .fold(0.0, |worst, p| worst.max(p.errors[slot].abs()))
    };
    prune(&mut active);
    let (mut fc, mut fd) = (max_at(&active, C), max_at(&active, D));
    for _ in 0..ALPHA_SEARCH_ITER {
        if b - a < ALPHA_RESOLUTION {
            break;
        }
        if fc <= fd {
            // The minimum lies in [a, d]: d becomes the end, c the upper golden point.
            b = d;
            d = c;
            c = b - ratio * (b - a);
            fd = fc;
            fc = step(&mut active, |p| {
                p.errors[B] = p.errors[D];
                p.errors[D] = p.errors[C];
                p.errors[C] = p.error(n, c);
                p.errors[C].abs()
            });
        } else {
            // The minimum lies in [c, b].
            a = c;
            c = d;
            d = a + ratio * (b - a);
            fc = fd;
            fd = step(&mut active, |p| {
                p.errors[A] = p.errors[C];
                p.errors[C] = p.errors[D];
                p.errors[D] = p.error(n, d);
                p.errors[D].abs()
            });
        }
        prune(&mut active);
    }
    let best = 0.5 * (a + b);
    let max_error = active
        .iter()
        .fold(0.0f64, |worst, p| worst.max(p.error(n, best).abs()));
    (best, max_error.to_degrees())
}

/// Slots of [`Candidate::errors`]: the bracket's ends and its golden points.
const A: usize = 0;
const B: usize = 1;
const C: usize = 2;
const D: usize = 3;

/// Relative margin of the pruning test, for rounding of the monotone errors.
const PRUNE_MARGIN: f64 = 1e-9;

/// One grid point in the search for the best `α`.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    j: f64,
    h: f64,
    /// Exact `Δφ` there.
    exact: f64,
    /// Errors of (Optform) at `α = a, b, c, d` (radians).
    errors: [f64; 4],
}

impl Candidate {
    /// Error of (Optform), as in `Approximations::new` for `j > 0, h ≥ 0`.
    fn error(&self, n: f64, alpha: f64) -> f64 {
        (self.j * (n + alpha * self.j).sqrt()).atan2(2.0 * SQRT_2 * self.h) - self.exact
    }

    /// The largest |error| anywhere in the bracket.
    fn upper(&self) -> f64 {
        self.errors[A].abs().max(self.errors[B].abs())
    }

    /// The smallest |error| anywhere in the bracket.
    fn lower(&self) -> f64 {
        if self.errors[A].signum() == self.errors[B].signum() {
            self.errors[A].abs().min(self.errors[B].abs())
        } else {
            0.0
        }
    }
}

/// Apply one golden step to every point (in parallel for many); the largest
/// |error| at the new golden point.
fn step(active: &mut [Candidate], update: impl Fn(&mut Candidate) -> f64 + Sync + Send) -> f64 {
    if active.len() > PARALLEL_CANDIDATES {
        active.par_iter_mut().map(update).reduce(|| 0.0, f64::max)
    } else {
        active.iter_mut().map(update).fold(0.0, f64::max)
    }
}

/// Above this many points a golden step runs in parallel.
const PARALLEL_CANDIDATES: usize = 4096;

/// Drop the points that cannot be the maximum anywhere in the bracket.
fn prune(active: &mut Vec<Candidate>) {
    let lower = active.iter().fold(0.0f64, |l, p| l.max(p.lower()));
    active.retain(|p| p.upper() * (1.0 + PRUNE_MARGIN) >= lower);
}
