//! A grid over the accessible `(J, H)` domain: the exact precession and
//! pulsation, the approximations and their errors — the data of the paper's
//! Figs. NumAna, DgcAna and Pamp — and the `α` that makes the optimal formula
//! best (the paper found 0.458 by experiment).

use super::envelope::EnvelopeCore;
use super::error::{InvalidInput, InvalidKind, SolverError};
use super::lanes::{for_each_core, KernelPath};
use super::state::{h_max, Invariants, Scale};
use super::Alpha;
use rayon::prelude::*;
use std::f64::consts::SQRT_2;

/// Most grid points of one map.
pub const MAX_MAP_POINTS: usize = 250_000;

/// Resolution of the search for the best `α` (the paper quotes 3 digits; the
/// golden section needs about 24 evaluations for 1e-5).
const ALPHA_RESOLUTION: f64 = 1e-5;

/// Iteration cap of that search.
const ALPHA_SEARCH_ITER: usize = 60;

/// What a map computes beyond the exact `Δφ`, `P` and `T` (which come with
/// the roots at no further cost): the approximations cost about as much
/// again, and the summary a search over the grid besides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Wanted {
    /// `p_approx` and `error_p_approx`.
    pub p_approx: bool,
    /// The approximate angles' errors.
    pub approximations: bool,
    /// The worst errors and the best `α` (which need both of the above).
    pub summary: bool,
}

impl Wanted {
    /// Everything.
    pub const ALL: Wanted = Wanted {
        p_approx: true,
        approximations: true,
        summary: true,
    };

    /// The exact `Δφ`, `P` and `T` only.
    pub const EXACT: Wanted = Wanted {
        p_approx: false,
        approximations: false,
        summary: false,
    };
}

/// One grid point. A value the map was not asked for ([`Wanted`]) is NaN
/// (`None` where the field is optional).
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

/// The worst signed error of each approximation over the grid, one field per
/// approximation (the columns of [`MapPoint`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstErrors {
    /// (DulCush), degrees.
    pub dgc: Worst,
    /// (Altform), degrees.
    pub alternative: Worst,
    /// (Optform) with the map's `α`, degrees.
    pub optimal: Worst,
    /// (delphiEP), degrees, over the points where it is defined (`h > 0`).
    pub elliptic_parabolic: Worst,
    /// Appendix C, degrees.
    pub appendix_c: Worst,
    /// (Papprox), in units of `P`.
    pub p_approx: Worst,
}

impl WorstErrors {
    /// No error yet: every worst `0` at `(0, 0)`.
    const NONE: WorstErrors = {
        let none = Worst {
            error: 0.0,
            j: 0.0,
            h: 0.0,
        };
        WorstErrors {
            dgc: none,
            alternative: none,
            optimal: none,
            elliptic_parabolic: none,
            appendix_c: none,
            p_approx: none,
        }
    };

    /// Each approximation's name (its field's) and worst error, in the order
    /// of the fields.
    pub fn named(&self) -> [(&'static str, Worst); 6] {
        [
            ("dgc", self.dgc),
            ("alternative", self.alternative),
            ("optimal", self.optimal),
            ("elliptic_parabolic", self.elliptic_parabolic),
            ("appendix_c", self.appendix_c),
            ("p_approx", self.p_approx),
        ]
    }

    /// The fields, in the order of [`WorstErrors::named`].
    fn each_mut(&mut self) -> [&mut Worst; 6] {
        [
            &mut self.dgc,
            &mut self.alternative,
            &mut self.optimal,
            &mut self.elliptic_parabolic,
            &mut self.appendix_c,
            &mut self.p_approx,
        ]
    }
}

/// The `α` that makes (Optform) best over the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BestAlpha {
    /// The `α ∈ [0, 1]` minimising the largest |error| of (Optform) over the grid.
    pub alpha: f64,
    /// That largest |error| of (Optform) at `alpha`, degrees.
    pub max_abs_error_deg: f64,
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
    /// The summary, if it was asked for ([`Wanted::summary`]).
    pub summary: Option<Summary>,
}

/// What the map finds over its whole grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Worst signed errors of the approximations.
    pub worst: WorstErrors,
    /// The `α` minimising the largest |error| of the optimal formula over the grid, and that error.
    pub best_alpha: BestAlpha,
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

/// Compute the whole map (rows in parallel with rayon).
pub fn map(scale: Scale, nj: u64, nh: u64, alpha: Alpha) -> Result<Map, SolverError> {
    map_of(KernelPath::fastest(), scale, nj, nh, alpha, Wanted::ALL)
}

/// Compute what `wanted` asks of the map (rows in parallel with rayon, the
/// roots of each row by the batch's vector kernel on `path`; a path this
/// CPU does not run is replaced by the scalar path).
pub fn map_of(
    path: KernelPath,
    scale: Scale,
    nj: u64,
    nh: u64,
    alpha: Alpha,
    wanted: Wanted,
) -> Result<Map, SolverError> {
    check_grid(nj, nh)?;
    let wanted = if wanted.summary { Wanted::ALL } else { wanted };
    let n = scale.n();
    let (nj, nh) = (nj as usize, nh as usize);
    let j: Vec<f64> = (0..nj)
        .map(|i| n * (i + 1) as f64 / (nj + 1) as f64)
        .collect();
    let edges: Vec<f64> = j.iter().map(|&ji| h_max(n, ji)).collect();
    let u: Vec<f64> = (0..nh).map(|k| k as f64 / (nh - 1) as f64).collect();
    let path = if path.is_available() {
        path
    } else {
        KernelPath::Scalar
    };
    let points: Vec<Vec<MapPoint>> = j
        .par_iter()
        .zip(&edges)
        .map(|(&ji, &edge)| {
            let states = u
                .iter()
                .map(|&uk| Invariants::new(n, ji, uk * edge))
                .collect::<Result<Vec<_>, _>>()?;
            let mut row = Vec::with_capacity(nh);
            let mut failure = None;
            let each = |_, core: Result<&EnvelopeCore, SolverError>| match core {
                Ok(core) => row.push(point(core, alpha, wanted)),
                Err(error) => failure = failure.take().or(Some(error)),
            };
            for_each_core(path, &states, each).ok_or(SolverError::Elliptic(NO_KERNEL))?;
            failure.map_or(Ok(row), Err)
        })
        .collect::<Result<_, SolverError>>()?;
    let summary = wanted.summary.then(|| Summary {
        worst: worst_errors(&j, &edges, &u, &points),
        best_alpha: best_alpha(n, &j, &edges, &u, &points),
    });
    Ok(Map {
        n,
        alpha: alpha.value(),
        j,
        h_max: edges,
        u,
        points,
        summary,
    })
}

/// `KernelPath::fastest` is always a path the CPU runs.
const NO_KERNEL: crate::elliptic::EllipticError =
    crate::elliptic::EllipticError("map: the fastest kernel path is not available");

/// The worst signed error of each approximation over the grid, and where.
fn worst_errors(j: &[f64], edges: &[f64], u: &[f64], points: &[Vec<MapPoint>]) -> WorstErrors {
    let mut worst = WorstErrors::NONE;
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
            for (w, e) in worst.each_mut().into_iter().zip(errors) {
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
    worst
}

/// A grid point from its core: what [`crate::solver::Envelope::new`] gives
/// there, bit for bit (the same methods of the core), the parts `wanted`.
fn point(core: &EnvelopeCore, alpha: Alpha, wanted: Wanted) -> MapPoint {
    let exact = core.precession_rad();
    let p = core.p();
    let err = |v: f64| (v - exact).to_degrees();
    let p_approx = if wanted.p_approx {
        core.p_approx(alpha)
    } else {
        f64::NAN
    };
    let mut pt = MapPoint {
        precession_rad: exact,
        p,
        p_approx,
        period: core.period(),
        error_deg_dgc: f64::NAN,
        error_deg_alternative: f64::NAN,
        error_deg_optimal: f64::NAN,
        error_deg_elliptic_parabolic: None,
        error_deg_appendix_c: f64::NAN,
        error_p_approx: p_approx - p,
    };
    if wanted.approximations {
        let a = core.approximations(alpha);
        pt.error_deg_dgc = err(a.dgc);
        pt.error_deg_alternative = err(a.alternative);
        pt.error_deg_optimal = err(a.optimal);
        pt.error_deg_elliptic_parabolic = a.elliptic_parabolic.map(err);
        pt.error_deg_appendix_c = err(a.appendix_c);
    }
    pt
}

/// The `α ∈ [0, 1]` that minimises the largest |error| of (Optform) over the
/// grid, and that error (degrees).
///
/// Golden-section search (the maximum is unimodal in α wherever DGC, α = 0,
/// and the alternative, α = 1, err on opposite sides, as the paper observed),
/// run on a working subset of the points and certified on all of them: the
/// maximum over all points is at least the maximum over the subset for every
/// α, so if at the subset's optimum `α*` no point of the grid exceeds the
/// subset's maximum, `α*` is the optimum of the whole grid too. Points that
/// do exceed it join the subset and the search runs again. The subset starts
/// as the `h = h_max` edge, where the paper found the extreme errors; in
/// practice one certification pass over the grid suffices.
fn best_alpha(n: f64, j: &[f64], edges: &[f64], u: &[f64], points: &[Vec<MapPoint>]) -> BestAlpha {
    let all: Vec<Candidate> = points
        .iter()
        .enumerate()
        .flat_map(|(i, row)| {
            row.iter().enumerate().map(move |(k, pt)| Candidate {
                j: j[i],
                h: u[k] * edges[i],
                exact: pt.precession_rad,
            })
        })
        .collect();
    let edge_column = u.len() - 1;
    let mut subset: Vec<Candidate> = all
        .iter()
        .skip(edge_column)
        .step_by(u.len())
        .copied()
        .collect();
    for _ in 0..MAX_CERTIFICATION_ROUNDS {
        let (alpha, subset_max) = golden_section(|alpha| max_error(n, &subset, alpha));
        let bar = subset_max * (1.0 + CERTIFICATION_MARGIN);
        let mut exceeding: Vec<(f64, Candidate)> = all
            .par_iter()
            .filter_map(|p| {
                let e = p.error(n, alpha).abs();
                (e > bar).then_some((e, *p))
            })
            .collect();
        exceeding.sort_unstable_by(|x, y| y.0.total_cmp(&x.0));
        exceeding.truncate(MAX_ADDED_PER_ROUND);
        if exceeding.is_empty() {
            return BestAlpha {
                alpha,
                max_abs_error_deg: max_error(n, &all, alpha).to_degrees(),
            };
        }
        subset.extend(exceeding.into_iter().map(|(_, p)| p));
    }
    let (alpha, grid_max) = golden_section(|alpha| max_error(n, &all, alpha));
    BestAlpha {
        alpha,
        max_abs_error_deg: grid_max.to_degrees(),
    }
}

/// Rounds of the certification in [`best_alpha`] before it falls back to the
/// search over every point (never reached on the grids tested).
const MAX_CERTIFICATION_ROUNDS: usize = 8;

/// The worst this many exceeding points join the subset in each round.
const MAX_ADDED_PER_ROUND: usize = 64;

/// Relative slack of the certification, for rounding of the errors.
const CERTIFICATION_MARGIN: f64 = 1e-12;

/// The largest |error| of (Optform) over `points` at `alpha` (radians).
fn max_error(n: f64, points: &[Candidate], alpha: f64) -> f64 {
    let at = |p: &Candidate| p.error(n, alpha).abs();
    if points.len() > PARALLEL_CANDIDATES {
        points.par_iter().map(at).reduce(|| 0.0, f64::max)
    } else {
        points.iter().map(at).fold(0.0, f64::max)
    }
}

/// Above this many points an evaluation runs in parallel.
const PARALLEL_CANDIDATES: usize = 4096;

/// Golden-section search of `f` on `[0, 1]` to [`ALPHA_RESOLUTION`]: the
/// midpoint of the final bracket and `f` there.
fn golden_section(f: impl Fn(f64) -> f64) -> (f64, f64) {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..ALPHA_SEARCH_ITER {
        if b - a < ALPHA_RESOLUTION {
            break;
        }
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = f(d);
        }
    }
    let best = 0.5 * (a + b);
    (best, f(best))
}

/// Bytes the search for the best `α` ([`best_alpha`]) holds for each grid
/// point while it runs, beyond the points: its copy of the points (a
/// [`Candidate`] each), and the candidates exceeding its bar with their
/// errors, at most as many again (with room for rayon's collection of
/// them). Only a map that asks for the summary ([`Wanted::summary`]) runs it.
pub const SUMMARY_BYTES_PER_POINT: u64 = 3 * std::mem::size_of::<Candidate>() as u64;

/// One grid point in the search for the best `α`.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    j: f64,
    h: f64,
    /// Exact `Δφ` there.
    exact: f64,
}

impl Candidate {
    /// Error of (Optform), as in `Approximations::new` for `j > 0, h ≥ 0`.
    fn error(&self, n: f64, alpha: f64) -> f64 {
        (self.j * (n + alpha * self.j).sqrt()).atan2(2.0 * SQRT_2 * self.h) - self.exact
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The certified search finds what the search over every point finds.
    #[test]
    fn certified_search_matches_the_full_search() {
        for (nj, nh) in [(2, 2), (3, 50), (50, 3), (40, 40), (97, 61)] {
            let m = map(Scale::ONE, nj, nh, Alpha::default()).expect("map");
            let all: Vec<Candidate> = m
                .points
                .iter()
                .enumerate()
                .flat_map(|(i, row)| {
                    let (ji, edge, u) = (m.j[i], m.h_max[i], &m.u);
                    row.iter().enumerate().map(move |(k, pt)| Candidate {
                        j: ji,
                        h: u[k] * edge,
                        exact: pt.precession_rad,
                    })
                })
                .collect();
            let (alpha, max_rad) = golden_section(|a| max_error(1.0, &all, a));
            let BestAlpha {
                alpha: found,
                max_abs_error_deg: found_deg,
            } = m.summary.expect("summary").best_alpha;
            assert!(
                (found_deg - max_rad.to_degrees()).abs() <= 1e-9 * found_deg.max(1e-300)
                    || found_deg <= max_rad.to_degrees(),
                "{nj}×{nh}: {found_deg} vs {}",
                max_rad.to_degrees()
            );
            assert!(
                (found - alpha).abs() < 1e-3,
                "{nj}×{nh}: α {found} vs {alpha}"
            );
        }
    }
}
