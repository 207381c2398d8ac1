//! The inverse problem, the paper's Question 2: invariants `(J, H)` for a
//! prescribed pulsation amplitude `P` and precession angle `Δφ`.
//!
//! - Approximate: eq. (InverseJH), `J = N(1−P) sin Δφ`,
//!   `H = (√Z0/2) N(1−P) cos Δφ`, `Z0 = (N + α|J|)/2`; often outside the
//!   accessible domain for weak pulsation.
//! - Exact: the exact map `(J, H) → (P(J,H), Δφ(J,H))` (eqs. Pana, dphi) solved
//!   by a damped 2-D Newton iteration in `(j, θ)` with `J = N j`,
//!   `H = h_max(N, J) cos θ`, which keeps every iterate inside the domain and
//!   is smooth at its edge (`P ∝ √(h_max² − H²) ∝ sin θ` there).
//!
//! # Reachable targets
//! `P ∈ [0, 1]`, `|Δφ| ≤ 90°`; the sign of `Δφ` is given to `J` (`H ≥ 0`), so
//! that `Δφ = ±90°` (`H = 0`) needs no special sign rule. Edges:
//! `Δφ = ±90°` is `H = 0`, `J = ±N(1−P)` exactly; `P = 0` is the
//! elliptic-parabolic edge `H = h_max(N, J)` with `Δφ` the EP limit, a 1-D
//! solve for `J`; `Δφ = 0` is `J = 0`, a 1-D solve for `H`; `P = 1` is only the
//! homoclinic orbit `J = H = 0` (no precession), so `P = 1` with `Δφ ≠ 0` is
//! refused (every such `Δφ` is approached as `P → 1`).

use super::error::{InvalidInput, InvalidKind, SolverError};
use super::spring::{PendulumParams, PendulumState};
use super::state::{h_max, Amplitudes, Invariants, Scale};
use super::tol::H_MAX_ACCEPT_REL;
use super::trajectory::amplitudes_at_turning_point;
use super::{Alpha, Envelope};
use std::f64::consts::FRAC_PI_2;

/// Residual reached by the exact inverse in both `P` and `Δφ` (radians).
pub const INVERSE_TOL: f64 = 1e-13;
/// Iteration cap of the Newton and bracketing solves.
pub const INVERSE_MAX_ITER: u32 = 80;

/// A validated target envelope: `P ∈ [0, 1]`, `|Δφ| ≤ π/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    p: f64,
    precession_rad: f64,
}

impl Target {
    /// Validate `p` and `Δφ` (radians).
    pub fn new(p: f64, precession_rad: f64) -> Result<Target, InvalidInput> {
        let p = InvalidInput::finite("p", p)?;
        let d = InvalidInput::finite("precession", precession_rad)?;
        if !(0.0..=1.0).contains(&p) {
            return Err(InvalidInput::new(
                "p",
                InvalidKind::OutOfRange,
                format!("p = {p} is outside [0, 1]"),
            ));
        }
        if d.abs() > FRAC_PI_2 {
            return Err(InvalidInput::new(
                "precession",
                InvalidKind::OutOfRange,
                format!(
                    "|Δφ| = {}° exceeds 90°: the precession per pulsation lies in [−90°, 90°]",
                    d.abs().to_degrees()
                ),
            ));
        }
        Ok(Target {
            p,
            precession_rad: d,
        })
    }

    /// Pulsation amplitude `P`.
    pub fn p(&self) -> f64 {
        self.p
    }

    /// Precession per pulsation `Δφ`, radians.
    pub fn precession_rad(&self) -> f64 {
        self.precession_rad
    }
}

/// Why an inverse has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InverseError {
    /// The approximate formulas land outside the accessible domain.
    #[error("the approximate inverse (InverseJH) gives h = {h}, beyond h_max(n, j = {j}) = {h_max}: outside the accessible domain; the exact inverse reaches this target")]
    OutsideDomain {
        /// `J` of the approximate formula.
        j: f64,
        /// `H` of the approximate formula.
        h: f64,
        /// `h_max(N, J)`.
        h_max: f64,
    },
    /// The target is not the envelope of any motion.
    #[error("{0}")]
    Unreachable(String),
    /// The iteration did not reach the tolerance (should not happen).
    #[error("the exact inverse did not converge in {0} iterations")]
    NotConverged(u32),
    /// A solver failure.
    #[error(transparent)]
    Solver(#[from] SolverError),
}

impl From<InvalidInput> for InverseError {
    fn from(e: InvalidInput) -> Self {
        InverseError::Solver(SolverError::Invalid(e))
    }
}

/// An inverse: the invariants and the iterations it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inverse {
    /// The invariants found.
    pub invariants: Invariants,
    /// Newton or bracketing iterations (0 for closed forms).
    pub iterations: u32,
}

/// eq. (InverseJH).
pub fn inverse_approximate(
    scale: Scale,
    target: Target,
    alpha: Alpha,
) -> Result<Inverse, InverseError> {
    let n = scale.n();
    let (p, d) = (target.p, target.precession_rad);
    let j = n * (1.0 - p) * d.sin();
    let z0 = 0.5 * (n + alpha.value() * j.abs());
    let h = 0.5 * z0.sqrt() * n * (1.0 - p) * d.cos();
    let edge = h_max(n, j);
    if h > edge * (1.0 + H_MAX_ACCEPT_REL) {
        return Err(InverseError::OutsideDomain { j, h, h_max: edge });
    }
    Ok(Inverse {
        invariants: Invariants::new(n, j, h)?,
        iterations: 0,
    })
}

/// Which inverse.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The exact map solved by damped Newton: [`inverse_exact`].
    Exact,
    /// The paper's closed form, eq. (InverseJH): [`inverse_approximate`].
    Approximate,
}

/// A target solved end to end: the inverse, the paper's initial condition
/// with the invariants found, and the envelope that condition achieves.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetSolution {
    /// The invariants found and the iterations it took.
    pub inverse: Inverse,
    /// The paper's initial amplitudes with these invariants: `|C(0)|² = C2²`,
    /// Manley–Rowe `|A|²`, `|B|²`, real phases ([`amplitudes_at_turning_point`]).
    pub amplitudes: Amplitudes,
    /// The envelope of the exact forward solve from `amplitudes`: `P`,
    /// `Δφ` (eqs. Pana, dphi) of their invariants.
    pub achieved: Envelope,
}

impl TargetSolution {
    /// The bob on `spring` whose three-wave amplitudes are `amplitudes`
    /// (ModSolA–C inverted), validated like any bob: an extreme spring and
    /// `N` can put it beyond the doubles.
    pub fn bob(&self, spring: PendulumParams) -> Result<PendulumState, InvalidInput> {
        PendulumState::from_amplitudes(spring, &self.amplitudes)
    }
}

/// Solve a target end to end: the inverse by `method`, the paper's initial
/// amplitudes with the invariants found, and the envelope of the exact
/// forward solve from them (what the initial condition achieves).
pub fn solve_target(
    scale: Scale,
    target: Target,
    alpha: Alpha,
    method: Method,
) -> Result<TargetSolution, InverseError> {
    let inverse = match method {
        Method::Exact => inverse_exact(scale, target, alpha),
        Method::Approximate => inverse_approximate(scale, target, alpha),
    }?;
    let amplitudes = amplitudes_at_turning_point(&inverse.invariants)?;
    let achieved = Envelope::new(&amplitudes.invariants()?, Alpha::default())?;
    Ok(TargetSolution {
        inverse,
        amplitudes,
        achieved,
    })
}

/// `(P, |Δφ|)` of the normalised state `N = 1`, `j ≥ 0`, `h = h_max(1, j) cos θ`.
fn forward(j: f64, theta: f64) -> Result<(f64, f64), InverseError> {
    let h = theta.cos() * h_max(1.0, j);
    let env = Envelope::new(&Invariants::new(1.0, j, h)?, Alpha::default())?;
    Ok((env.p, env.precession_rad.abs()))
}

/// The exact inverse.
pub fn inverse_exact(scale: Scale, target: Target, alpha: Alpha) -> Result<Inverse, InverseError> {
    let n = scale.n();
    let sign = if target.precession_rad < 0.0 {
        -1.0
    } else {
        1.0
    };
    let (p, t) = (target.p, target.precession_rad.abs());
    let (j, h, iterations) = if p == 1.0 {
        if t != 0.0 {
            return Err(InverseError::Unreachable(
                "P = 1 is only the homoclinic orbit j = h = 0, which has no precession (and an infinite period); every Δφ in (0°, 90°] is approached as P → 1: ask for P < 1".to_string(),
            ));
        }
        (0.0, 0.0, 0)
    } else if t == FRAC_PI_2 {
        (1.0 - p, 0.0, 0)
    } else if p == 0.0 {
        // The elliptic-parabolic edge, accepted just beyond the rounded h_max so
        // that P = 0 exactly; Δφ rises from 0 (j = 0) to π/2 (j = 1).
        let on_edge = |j: f64| h_max(1.0, j) * (1.0 + 2.0 * f64::EPSILON);
        let f = |j: f64| -> Result<f64, InverseError> {
            let env = Envelope::new(&Invariants::new(1.0, j, on_edge(j))?, Alpha::default())?;
            Ok(env.precession_rad - t)
        };
        let (j, it) = bracket(f, 0.0, 1.0)?;
        (j, on_edge(j), it)
    } else if t == 0.0 {
        // Planar: P falls from 1 (h = 0) to 0 (h = h00).
        let h00 = h_max(1.0, 0.0);
        let f = |h: f64| -> Result<f64, InverseError> {
            let env = Envelope::new(&Invariants::new(1.0, 0.0, h)?, Alpha::default())?;
            Ok(p - env.p)
        };
        let (h, it) = bracket(f, 0.0, h00)?;
        (0.0, h, it)
    } else {
        newton(p, t, alpha)?
    };
    let invariants = Invariants::new(n, sign * n * j, n * n.sqrt() * h)?;
    Ok(Inverse {
        invariants,
        iterations,
    })
}

/// A root of an increasing `f` on `[lo, hi]` with `f(lo) ≤ 0 ≤ f(hi)`, by
/// bisection safeguarding the secant (Illinois) step.
fn bracket<F>(f: F, lo: f64, hi: f64) -> Result<(f64, u32), InverseError>
where
    F: Fn(f64) -> Result<f64, InverseError>,
{
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (f(a)?, f(b)?);
    for it in 1..=INVERSE_MAX_ITER {
        if fa.abs() <= INVERSE_TOL {
            return Ok((a, it));
        }
        if fb.abs() <= INVERSE_TOL {
            return Ok((b, it));
        }
        let secant = b - fb * (b - a) / (fb - fa);
        let mid = 0.5 * (a + b);
        let x = if secant > a && secant < b && it % 3 != 0 {
            secant
        } else {
            mid
        };
        let fx = f(x)?;
        if fx <= 0.0 {
            a = x;
            fa = fx;
        } else {
            b = x;
            fb = fx;
        }
        if b - a <= 4.0 * f64::EPSILON * b.abs().max(f64::MIN_POSITIVE) {
            return Ok((if fa.abs() < fb.abs() { a } else { b }, it));
        }
    }
    Err(InverseError::NotConverged(INVERSE_MAX_ITER))
}

/// Where the exact inverse starts, `(j, θ)` with `h = h_max(1, j) cos θ`: the
/// approximate inverse (InverseJH) at `N = 1`, projected into the domain;
/// where its `h` lies on or beyond the edge, the `θ` at which the linearised
/// pulsation `P ≈ 4 h_max θ/√(s/2)`, `s = √(1 + 3j²)`, is the target.
fn newton_start(p: f64, t: f64, alpha: Alpha) -> (f64, f64) {
    let j = ((1.0 - p) * t.sin()).clamp(1e-12, 1.0 - 1e-12);
    let edge = h_max(1.0, j);
    let approximate = inverse_approximate(
        Scale::ONE,
        Target {
            p,
            precession_rad: t,
        },
        alpha,
    );
    let theta = match approximate {
        Ok(inside) if inside.invariants.h() < edge => (inside.invariants.h() / edge).acos(),
        _ => {
            let s = (1.0 + 3.0 * j * j).sqrt();
            p * (0.5 * s).sqrt() / (4.0 * edge)
        }
    };
    (j, theta.clamp(1e-9, FRAC_PI_2 - 1e-12))
}

/// The exact inverse away from the edges: [`damped_newton`] in `(j, θ)` on
/// `(0, 1) × (0, π/2)`, from [`newton_start`]; `(j, h, iterations)`.
fn newton(p: f64, t: f64, alpha: Alpha) -> Result<(f64, f64, u32), InverseError> {
    let residual = |[j, theta]: [f64; 2]| -> Result<[f64; 2], InverseError> {
        let (pp, tt) = forward(j, theta)?;
        Ok([pp - p, tt - t])
    };
    // Difference steps of 1e-7 of the distance to the edge; in θ at least
    // 1000 ulps of h = h_max cos θ, which moves by h_max sin θ dθ (near θ = 0
    // a step of 1e-7 θ would not move h at all).
    let steps = |[j, theta]: [f64; 2]| {
        [
            1e-7 * j.min(1.0 - j),
            (1e-7 * theta.min(FRAC_PI_2 - theta)).max(1e3 * f64::EPSILON / theta.sin()),
        ]
    };
    let (start_j, start_theta) = newton_start(p, t, alpha);
    let ([j, theta], iterations) =
        damped_newton([start_j, start_theta], [1.0, FRAC_PI_2], residual, steps)?;
    Ok((j, theta.cos() * h_max(1.0, j), iterations))
}

/// A root of `residual` on the open box `(0, upper[0]) × (0, upper[1])` to
/// [`INVERSE_TOL`] in the largest component, by Newton's method with a
/// difference Jacobian (`steps(x)` per coordinate, central where both points
/// lie inside the box) and step halving that keeps every iterate inside the
/// box and lowers the residual at every step. Where no halving lowers it (or
/// the Jacobian is singular), the residual is taken to be at its rounding
/// level: accepted up to `100 INVERSE_TOL`, else not converged.
///
/// Returns the root and the iterations taken.
fn damped_newton<F, S>(
    start: [f64; 2],
    upper: [f64; 2],
    residual: F,
    steps: S,
) -> Result<([f64; 2], u32), InverseError>
where
    F: Fn([f64; 2]) -> Result<[f64; 2], InverseError>,
    S: Fn([f64; 2]) -> [f64; 2],
{
    let norm = |r: [f64; 2]| r[0].abs().max(r[1].abs());
    let inside = |x: [f64; 2]| x[0] > 0.0 && x[0] < upper[0] && x[1] > 0.0 && x[1] < upper[1];
    let mut x = start;
    let mut r = residual(x)?;
    for it in 1..=INVERSE_MAX_ITER {
        if norm(r) <= INVERSE_TOL {
            return Ok((x, it - 1));
        }
        let step = steps(x);
        let mut jac = [[0.0; 2]; 2];
        for (c, (&xc, &hc)) in x.iter().zip(&step).enumerate() {
            let (lo, hi) = inside_around(xc, hc, upper[c]);
            let (mut x_lo, mut x_hi) = (x, x);
            x_lo[c] = lo;
            x_hi[c] = hi;
            let (r_lo, r_hi) = (residual(x_lo)?, residual(x_hi)?);
            jac[0][c] = (r_hi[0] - r_lo[0]) / (hi - lo);
            jac[1][c] = (r_hi[1] - r_lo[1]) / (hi - lo);
        }
        // A singular Jacobian gives a step of infinities or NaNs, which no
        // halving brings inside the box: no descent.
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        let newton_step = [
            (jac[1][1] * r[0] - jac[0][1] * r[1]) / det,
            (jac[0][0] * r[1] - jac[1][0] * r[0]) / det,
        ];
        let mut scale = 1.0;
        let mut accepted = false;
        for _ in 0..60 {
            let next = [x[0] - scale * newton_step[0], x[1] - scale * newton_step[1]];
            if inside(next) {
                let next_r = residual(next)?;
                if norm(next_r) < norm(r) {
                    x = next;
                    r = next_r;
                    accepted = true;
                    break;
                }
            }
            scale *= 0.5;
        }
        if !accepted {
            if norm(r) <= 100.0 * INVERSE_TOL {
                return Ok((x, it));
            }
            return Err(InverseError::NotConverged(it));
        }
    }
    Err(InverseError::NotConverged(INVERSE_MAX_ITER))
}

/// The two points `x ± step` of a difference quotient on `(0, end)`, the
/// one outside replaced by `x` itself (a one-sided difference).
fn inside_around(x: f64, step: f64, end: f64) -> (f64, f64) {
    let lo = if x - step > 0.0 { x - step } else { x };
    let hi = if x + step < end { x + step } else { x };
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Beyond the edge the start is the linearised solution: the pulsation
    /// there is the target's to first order in `θ` (within 1% for `P` up to
    /// 1e-2, the error falling like `P²`).
    #[test]
    fn a_start_beyond_the_edge_has_the_target_pulsation_to_first_order() {
        for t in [0.05, 0.3, 0.7, 1.0, 1.4] {
            for p in [1e-4, 1e-3, 1e-2] {
                let (j, theta) = newton_start(p, t, Alpha::default());
                let (got, _) = forward(j, theta).expect("a state");
                assert!(
                    (got / p - 1.0).abs() < 100.0 * p,
                    "t = {t}, p = {p}: P = {got} at the start"
                );
            }
        }
    }

    /// Inside the domain the start is the approximate inverse's state (its
    /// `h` to the rounding of `h_max cos(acos(h/h_max))`, a few ulps of `h_max`).
    #[test]
    fn a_start_inside_the_domain_is_the_approximate_inverse() {
        let mut inside = 0;
        for t in [0.05, 0.3, 0.7, 1.0, 1.4] {
            for p in [0.5, 0.7, 0.9, 0.99] {
                let target = Target::new(p, t).expect("target");
                let Ok(approximate) = inverse_approximate(Scale::ONE, target, Alpha::default())
                else {
                    continue;
                };
                let (j, theta) = newton_start(p, t, Alpha::default());
                let h = theta.cos() * h_max(1.0, j);
                assert_eq!(j, approximate.invariants.j(), "t = {t}, p = {p}");
                let want = approximate.invariants.h();
                let rounding = 8.0 * f64::EPSILON * h_max(1.0, j);
                assert!(
                    (h - want).abs() <= rounding,
                    "t = {t}, p = {p}: {h} vs {want}"
                );
                inside += 1;
            }
        }
        assert!(inside >= 10, "{inside} targets inside");
    }

    /// A difference quotient's points: both sides inside, or the side
    /// beyond an end of the domain replaced by the point itself.
    #[test]
    fn a_difference_next_to_an_end_is_one_sided() {
        assert_eq!(inside_around(0.5, 0.125, 1.0), (0.375, 0.625));
        assert_eq!(inside_around(0.125, 0.125, 1.0), (0.125, 0.25));
        assert_eq!(inside_around(0.875, 0.125, 1.0), (0.75, 0.875));
    }

    /// Difference steps of 1e-7 of the distance to the box's edge.
    fn relative_steps(x: [f64; 2]) -> [f64; 2] {
        [1e-7 * x[0].min(1.0 - x[0]), 1e-7 * x[1].min(1.0 - x[1])]
    }

    /// `√x − 0.1` from `x = 0.9`: the full Newton step (1.61) leaves the box
    /// (x < 0, where the residual is NaN); halved, it stays inside, and the
    /// root 0.01 is found.
    #[test]
    fn newton_halves_a_step_that_leaves_the_box() {
        let residual =
            |x: [f64; 2]| -> Result<[f64; 2], InverseError> { Ok([x[0].sqrt() - 0.1, x[1] - 0.5]) };
        let (root, _) =
            damped_newton([0.9, 0.5], [1.0, 1.0], residual, relative_steps).expect("converges");
        assert!((root[0] - 0.01).abs() <= 1e-12, "{root:?}");
        assert_eq!(root[1], 0.5);
    }

    /// A residual whose least value is `δ > INVERSE_TOL`, at a kink (slopes 2
    /// and −1): from the kink no step lowers it, so Newton stops at once,
    /// accepting `δ` up to `100 INVERSE_TOL` and not converged above; a
    /// singular Jacobian (a residual constant in `x[0]`) ends the same way.
    #[test]
    fn newton_without_descent_accepts_only_a_residual_at_rounding_level() {
        let kink = |delta: f64| {
            move |x: [f64; 2]| -> Result<[f64; 2], InverseError> {
                let d = x[0] - 0.5;
                Ok([(2.0 * d).max(-d) + delta, x[1] - 0.5])
            }
        };
        let start = [0.5, 0.5];
        let run = |delta: f64| damped_newton(start, [1.0, 1.0], kink(delta), relative_steps);
        assert_eq!(run(50.0 * INVERSE_TOL).ok(), Some((start, 1)));
        assert!(matches!(
            run(200.0 * INVERSE_TOL),
            Err(InverseError::NotConverged(1))
        ));
        let flat = |delta: f64| {
            move |x: [f64; 2]| -> Result<[f64; 2], InverseError> { Ok([delta, x[1] - 0.5]) }
        };
        let singular = |delta: f64| damped_newton(start, [1.0, 1.0], flat(delta), relative_steps);
        assert_eq!(singular(50.0 * INVERSE_TOL).ok(), Some((start, 1)));
        assert!(matches!(
            singular(200.0 * INVERSE_TOL),
            Err(InverseError::NotConverged(1))
        ));
    }

    /// On a straight line the secant step is exact: `x − 1` on `[0, 3]`
    /// gives its root 1 at the first step, found to be a root at the second.
    #[test]
    fn the_bracket_s_secant_step_is_exact_on_a_line() {
        let line = |x: f64| -> Result<f64, InverseError> { Ok(x - 1.0) };
        assert_eq!(bracket(line, 0.0, 3.0).ok(), Some((1.0, 2)));
    }

    /// A jump from −1 to +1 at 1024 on `[0, 2048]`: the residual never falls
    /// below the tolerance, the secant step is the midpoint, and the bracket
    /// halves from 2048 until its width `2^(11−k)` reaches `4ε·1024 = 2^−40`,
    /// at step 51; the residuals tie, so the upper end, 1024, is returned.
    /// With a jump to +2 the lower end (of the smaller residual) is.
    #[test]
    fn the_bracket_stops_at_a_width_of_four_ulps_and_returns_the_better_end() {
        let step = |above: f64| {
            move |x: f64| -> Result<f64, InverseError> { Ok(if x < 1024.0 { -1.0 } else { above }) }
        };
        assert_eq!(bracket(step(1.0), 0.0, 2048.0).ok(), Some((1024.0, 51)));
        let (lower, _) = bracket(step(2.0), 0.0, 2048.0).expect("converges");
        assert!(
            lower < 1024.0 && 1024.0 - lower <= 4.0 * f64::EPSILON * 1024.0,
            "{lower}"
        );
    }
}
