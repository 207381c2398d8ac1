//! The roots `C1² ≥ C2² ≥ C3²` of `Φ(Z) = Z(Z−N+)(Z−N−) − H²` (defPhi0, dcsqdt)
//! and the small differences between them, each computed without subtracting
//! nearly equal numbers.
//!
//! Everything here works on a *reduced* state: `J ≥ 0`, `H ≥ 0` (the roots
//! depend on `J²` and `H²` only) and `N ∈ [1, 4)` after an exact power-of-4
//! rescaling (see [`Reduced`]).
//!
//! # Method
//! 1. `C1²` by Newton's method on `G(Z) = (Z − N/2) − √(J²/4 + H²/Z)`, a form of
//!    `Φ(Z) = 0` that is well conditioned everywhere (`G′ ∈ [1, 1.25]`), also at
//!    the homoclinic corner where `C1²` and `C2²` nearly coincide.
//! 2. The cubic is re-expanded about its maximum `Z̃ ≈ Z_max`:
//!    `Φ(Z̃ + w) = w³ + φ2 w² + φ1 w + φ0`, with `φ0 = Φ(Z̃)` and `φ1 = Φ′(Z̃)`
//!    evaluated in double-double arithmetic (`φ0 → 0` at the edge `h → h_max`,
//!    where the plain evaluation would lose all digits).
//! 3. Deflation by `w1 = C1² − Z̃` gives `w2 + w3 = (φ1 w1 + φ0)/w1²` and
//!    `w2 w3 = −φ0/w1`, a quadratic solved in its stable form: `C2² = Z̃ + w2`,
//!    `C2² − C3² = w2 − w3`, both sums of positive numbers.
//! 4. `C1² − C2² = √(J²/4 + H²/C1²) + √(J²/4 + H²/C2²)`, from
//!    `(Z − N/2)² = J²/4 + H²/Z`, which holds at every root; `C2² = C1² − (C1²−C2²)`
//!    where `C2² ≥ C1²/2`.
//! 5. `C3² = H²/(C1² C2²)` (Vieta), or `C2² − (w2 − w3)` near the double root.
//!
//! The results are consistently ordered: `C1² ≥ C2² ≥ C3² ≥ 0`, and
//! `(C2²−C3²) + (C1²−C2²) = C1²−C3²` holds exactly as computed.

use crate::elliptic::double_double::DoubleDouble as Dd;
use crate::solver::state::Invariants;

/// A state reduced to `J ≥ 0`, `H ≥ 0`, `N ∈ [1, 4)`.
///
/// `N = 4^q N′`, `J = ±4^q J′`, `H = ±8^q H′` is an exact rescaling (powers of
/// two), so nothing is lost; lengths of time scale by `2^{−q}`.
///
/// Built only from validated [`Invariants`], so `N′ ∈ [1, 4)` always holds
/// (the fields are readable inside the crate, not settable outside it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduced {
    /// `N′ = N / 4^q ∈ [1, 4)`.
    pub(crate) n: f64,
    /// `J′ = |J| / 4^q`.
    pub(crate) j: f64,
    /// `H′ = |H| / 8^q`.
    pub(crate) h: f64,
    /// The exponent `q` of the rescaling.
    pub(crate) q: i32,
}

/// `2^k` for `|k| ≤ 1000` (exact), written as the double's exponent bits.
pub(crate) fn pow2(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((1023 + k) as u64) << 52)
}

impl Reduced {
    /// Reduce a state.
    pub fn new(invariants: &Invariants) -> Reduced {
        let (n, j, h) = (invariants.n(), invariants.j(), invariants.h());
        // n = m · 2^e with m in [1, 2): e from the exponent bits (n is normal).
        let e = ((n.to_bits() >> 52) & 0x7ff) as i32 - 1023;
        let q = e.div_euclid(2);
        let sn = pow2(-2 * q);
        let sh = pow2(-3 * q);
        Reduced {
            n: n * sn,
            j: j.abs() * sn,
            h: h.abs() * sh,
            q,
        }
    }
}

/// Roots of `Φ` and their differences, for a [`Reduced`] state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roots {
    pub c1_sq: f64,
    pub c2_sq: f64,
    pub c3_sq: f64,
    /// `C2² − C3²`.
    pub d21: f64,
    /// `C1² − C3²`.
    pub d13: f64,
    /// `C1² − C2²`.
    pub d12: f64,
    /// `N/2 − C2² = √(J²/4 + H²/C2²)` (≥ J/2).
    pub y2: f64,
    /// `C1² − N/2 = √(J²/4 + H²/C1²)` (≥ J/2).
    pub y1: f64,
}

/// `Z_max = (2N − √(N²+3J²))/6 = 2N+N−/(2N+s)`, the maximum of `Φ0` on `[0, N−]`.
pub fn z_max(n: f64, j: f64) -> f64 {
    let s = (n * n + 3.0 * j * j).sqrt();
    0.5 * (n - j) * (n + j) / (2.0 * n + s)
}

/// `Φ(Z̃)` and `Φ′(Z̃)` in double-double arithmetic, rounded to `f64`.
fn shifted_coefficients(n: f64, j: f64, h: f64, z: f64) -> (f64, f64) {
    let n_plus = Dd::sum(n, j).mul_f64(0.5);
    let n_minus = Dd::diff(n, j).mul_f64(0.5);
    let zz = Dd::from_f64(z);
    let phi0 = zz * (zz - n_plus) * (zz - n_minus) - Dd::product(h, h);
    let phi1 = Dd::product(3.0 * z, z) - Dd::product(2.0 * n, z) + n_plus * n_minus;
    (phi0.to_f64(), phi1.to_f64())
}

/// The largest root and what its solve found on the way.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LargestRoot {
    /// `C1²`.
    c1_sq: f64,
    /// `C1² − N/2 = √(J²/4 + H²/C1²)`.
    y1: f64,
    /// Newton steps taken.
    steps: usize,
}

/// `C1²` by Newton's method on `G(Z) = (Z − N/2) − √(J²/4 + H²/Z)`, with
/// `C1² − N/2` and the number of Newton steps taken.
///
/// `G` is increasing and concave on `Z > N/2` (`G′ = 1 + H²/(2Z²√(…)) ≥ 1`
/// decreases), and the start `N+ ≤ C1²` lies left of the root, so every
/// tangent step lands between the iterate and the root: the iterates increase
/// to `C1²`, none falls to `N/2`, and convergence is quadratic.
///
/// `y1 = √(J²/4 + H²/C1²)` comes from the last iterate `Z` and its step `s`:
/// `y(Z − s) = y(Z) + s H²/(2Z²y) + O(s²)` (the `O(s²)` below `10⁻¹⁶ y`), the
/// correction sharing the step's division.
fn largest_root_and_steps(n: f64, j: f64, h: f64) -> LargestRoot {
    let half_n = 0.5 * n;
    let half_j = 0.5 * j;
    let mut z = half_n + half_j;
    let squares = Squares::of(half_j, h);
    let done = |c1_sq: f64, y1: f64, steps: usize| LargestRoot { c1_sq, y1, steps };
    for steps in 0..super::tol::ROOT_MAX_ITER {
        let y = squares.distance_to_half_n(z);
        if y == 0.0 {
            return done(half_n, 0.0, steps); // J = H = 0: the double root N/2.
        }
        let g = (z - half_n) - y;
        // G′ = 1 + H²/(2Z²y): the step G/G′ = G·2Z²y/(2Z²y + H²).
        let (step, y_next) = match squares.h_sq {
            Some(h_sq) => {
                let w = 2.0 * z * z * y;
                let d = g / (w + h_sq);
                (w * d, y + h_sq * d)
            }
            None => {
                let step = g / (1.0 + (h / z) * (h / z) / (2.0 * y));
                (step, squares.distance_to_half_n(z - step))
            }
        };
        let next = z - step;
        if step.abs() <= NEWTON_LAST_STEP * z {
            return done(next, y_next, steps + 1);
        }
        z = next;
    }
    let y = squares.distance_to_half_n(z);
    done(z, y, super::tol::ROOT_MAX_ITER)
}

/// A Newton step below this fraction of `Z` is the last one needed: with
/// `|G″| ≤ 1.25 y/Z² ≤ 1.25/Z` (from `H²/Z ≤ y²` and `y < Z`) and `G′ ≥ 1`, the
/// error after a step `s` is at most `0.625 s²/Z`, which for `|s| ≤ 10⁻⁸ Z` is
/// below `0.3 ε Z`: the step that would confirm it (about a third of the
/// solve) is not taken.
pub(crate) const NEWTON_LAST_STEP: f64 = 1e-8;

/// `J²/4` and `H²` where squaring loses nothing (`H²` a normal double): then
/// `√(J²/4 + H²/Z)` costs one division and one root; `None` (tiny or zero
/// `H`) falls back to [`super::hypot::hypot`], which forms no square.
#[derive(Debug, Clone, Copy)]
struct Squares {
    half_j: f64,
    h: f64,
    quarter_j_sq: f64,
    h_sq: Option<f64>,
}

/// Above this `H` (and below 1, as every reduced state is) `H²` and `H²/Z`
/// are normal doubles, and `J²/4` is either normal or negligible beside them.
pub(crate) const H_SQUARE_MIN: f64 = 1e-140;

impl Squares {
    fn of(half_j: f64, h: f64) -> Squares {
        Squares {
            half_j,
            h,
            quarter_j_sq: half_j * half_j,
            h_sq: (h >= H_SQUARE_MIN).then_some(h * h),
        }
    }

    /// `|Z − N/2| = √(J²/4 + H²/Z)` at a root `Z` of `Φ`.
    fn distance_to_half_n(&self, z: f64) -> f64 {
        match self.h_sq {
            Some(h_sq) => (self.quarter_j_sq + h_sq / z).sqrt(),
            None => distance_to_half_n(self.half_j, self.h, z),
        }
    }
}

/// `|Z − N/2| = √(J²/4 + H²/Z)` at a root `Z` of `Φ` (no `H²` formed, so no underflow).
fn distance_to_half_n(half_j: f64, h: f64, z: f64) -> f64 {
    if h == 0.0 {
        half_j
    } else {
        super::hypot::hypot(half_j, h / z.sqrt())
    }
}

/// Solve for the roots of `Φ` of a reduced state.
pub fn roots(state: &Reduced) -> Roots {
    let (n, j, h) = (state.n, state.j, state.h);
    let squares = Squares::of(0.5 * j, h);
    // The shifted cubic does not depend on C1²: formed first, it runs beside
    // the Newton iteration's chain of divisions and roots.
    let z = z_max(n, j);
    let (phi0, phi1) = shifted_coefficients(n, j, h, z);
    let LargestRoot { c1_sq, y1, .. } = largest_root_and_steps(n, j, h);
    let w1 = c1_sq - z;
    let (w2, w3) = if phi0 <= 0.0 {
        // Only a state accepted within rounding of h_max (tol::H_MAX_ACCEPT_REL)
        // has Φ(Z_max) ≤ 0: it lies on the edge, the double root C2² = C3².
        (0.0, 0.0)
    } else {
        deflate(phi0, phi1, w1)
    };
    // C1² − C2² = (C1² − N/2) + (N/2 − C2²), both terms from the root identity.
    let d12_estimate = y1 + squares.distance_to_half_n(z + w2);
    // C2²: from C1² where that subtraction is benign (C2² ≥ C1²/2; this makes
    // C2² = C1² exact at the homoclinic point), else from the shifted cubic.
    let c2_sq = if d12_estimate <= 0.5 * c1_sq {
        c1_sq - d12_estimate
    } else {
        z + w2
    };
    let y2 = squares.distance_to_half_n(c2_sq);
    let d12 = y1 + y2;
    // C3² and C2² − C3²: near the double root (h → h_max) from w2 − w3, which
    // keeps C3² ≤ C2²; elsewhere from Vieta's C1²C2²C3² = H².
    let near_double_root = w2 - w3 <= 0.5 * c2_sq;
    let (c3_sq, d21) = if near_double_root {
        (c2_sq - (w2 - w3), w2 - w3)
    } else {
        let c3_sq = match squares.h_sq {
            Some(h_sq) => h_sq / (c1_sq * c2_sq),
            None if h == 0.0 => 0.0,
            None => (h / c1_sq) * (h / c2_sq),
        };
        (c3_sq, c2_sq - c3_sq)
    };
    Roots {
        c1_sq,
        c2_sq,
        c3_sq,
        d21,
        // C1² − C3² = (C1² − C2²) + (C2² − C3²): a sum of two accurate
        // positives, so m = d21/d13 and mc = d12/d13 add up to 1 and lie in [0, 1].
        d13: d12 + d21,
        d12,
        y1,
        y2,
    }
}

/// The small roots `w2 ≥ 0 ≥ w3` of `w³ + φ2 w² + φ1 w + φ0` given its large
/// root `w1` and `φ0 > 0`: `w2 + w3 = (φ1 w1 + φ0)/w1²`, `w2 w3 = −φ0/w1`,
/// solved in the stable form of the quadratic.
fn deflate(phi0: f64, phi1: f64, w1: f64) -> (f64, f64) {
    let inverse = 1.0 / w1;
    let prod = phi0 * inverse;
    let sum = (phi1 + prod) * inverse;
    let r = (sum * sum + 4.0 * prod).sqrt();
    if sum >= 0.0 {
        let w2 = 0.5 * (sum + r);
        (w2, -prod / w2)
    } else {
        let w3 = 0.5 * (sum - r);
        (-prod / w3, w3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn phi(n: f64, j: f64, h: f64, z: f64) -> f64 {
        z * (z - 0.5 * (n + j)) * (z - 0.5 * (n - j)) - h * h
    }

    #[test]
    fn vieta_relations_hold() {
        for &(j, f) in &[(0.0, 0.5), (0.3, 0.1), (0.7, 0.9), (0.99, 0.5)] {
            let h = f * crate::solver::h_max(1.0, j);
            let r = roots(&Reduced::new(&Invariants::new(1.0, j, h).expect("valid")));
            assert!((r.c1_sq + r.c2_sq + r.c3_sq - 1.0).abs() < 1e-15);
            assert!((r.c1_sq * r.c2_sq * r.c3_sq - h * h).abs() < 1e-15 * h * h + 1e-300);
            for z in [r.c1_sq, r.c2_sq, r.c3_sq] {
                assert!(phi(1.0, j, h, z).abs() < 1e-15);
            }
            assert!(r.c1_sq >= r.c2_sq && r.c2_sq >= r.c3_sq);
        }
    }

    #[test]
    fn reduction_is_exact_powers_of_two() {
        let r = Reduced::new(&Invariants::new(1e6, -3e5, 1.0).expect("valid"));
        assert!((1.0..4.0).contains(&r.n));
        assert_eq!(r.j / r.n, 0.3);
        assert_eq!(r.h * pow2(3 * r.q), 1.0);
    }

    /// Newton's method converges quadratically from `N+` everywhere in the
    /// domain, the homoclinic corner and the edge `h = h_max` included: a
    /// wrong slope would still find the root, but only linearly.
    #[test]
    fn the_largest_root_takes_few_newton_steps() {
        let mut worst = (0, 0.0, 0.0);
        for j_frac in [0.0, 1e-8, 1e-3, 0.1, 0.3, 0.5, 0.7, 0.9, 0.999, 1.0] {
            let j = 3.0 * j_frac;
            let h_max = crate::solver::h_max(3.0, j);
            for u in [0.0, 1e-12, 1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1.0] {
                let h = u * h_max;
                let LargestRoot { c1_sq, y1, steps } = largest_root_and_steps(3.0, j, h);
                let y1_direct = Squares::of(0.5 * j, h).distance_to_half_n(c1_sq);
                assert!(
                    (y1 - y1_direct).abs() <= 2.0 * f64::EPSILON * y1_direct,
                    "y1 at j = {j}, h = {h}"
                );
                assert!(phi(3.0, j, h, c1_sq).abs() <= 1e-14, "j = {j}, h = {h}");
                if steps > worst.0 {
                    worst = (steps, j, h);
                }
            }
        }
        assert!(
            worst.0 <= MAX_NEWTON_STEPS,
            "{} steps at j = {}, h = {}",
            worst.0,
            worst.1,
            worst.2
        );
    }

    /// At `H = 0` the start `N+` is the root: one step (of size 0) ends the
    /// iteration; at `J = H = 0` the double root `N/2` is found before any.
    #[test]
    fn a_start_on_the_root_takes_one_step() {
        assert_eq!(
            largest_root_and_steps(3.0, 1.0, 0.0),
            LargestRoot {
                c1_sq: 2.0,
                y1: 0.5,
                steps: 1
            }
        );
        assert_eq!(
            largest_root_and_steps(3.0, 0.0, 0.0),
            LargestRoot {
                c1_sq: 1.5,
                y1: 0.0,
                steps: 0
            }
        );
    }

    /// Quadratic convergence from `N+` reaches a last step (below
    /// `NEWTON_LAST_STEP · Z`) in this many steps on the grid of the test
    /// (measured: 4; 5 while the iteration took one more step to confirm).
    const MAX_NEWTON_STEPS: usize = 4;

    #[test]
    fn homoclinic_roots_are_exact() {
        let r = roots(&Reduced::new(
            &Invariants::new(1.0, 0.0, 0.0).expect("valid"),
        ));
        assert_eq!(r.c1_sq, 0.5);
        assert_eq!(r.c3_sq, 0.0);
        assert_eq!(r.d12, 0.0);
        assert!((r.c2_sq - 0.5).abs() < 1e-15);
    }
}
