//! Exact precession angle per pulsation, Jacobi form, eq. (dphi):
//! `Δφ = −(λ+ Π(γ+², k) − λ− Π(γ−², k))`.

use crate::elliptic::{
    complete_e, complete_k_and_lambda_pi, lambda_pi, lambda_pi_heuman, EllipticError,
    BULIRSCH_MIN_MC,
};
use crate::solver::cubic::{Reduced, Roots};
use crate::solver::tol::HEUMAN_SWITCH_NC;
use std::f64::consts::FRAC_PI_2;

/// The complete elliptic integrals of the state's modulus, shared by both terms
/// and by the period.
#[derive(Debug, Clone, Copy)]
pub struct Modulus {
    /// `m = k² = (C2²−C3²)/(C1²−C3²)`.
    pub m: f64,
    /// `mc = 1 − m = (C1²−C2²)/(C1²−C3²)`, from the accurate difference.
    pub mc: f64,
    /// The complete integral `K(m)`; `None` at the homoclinic point (`mc = 0`,
    /// `K = ∞`).
    pub k_complete: Option<f64>,
}

impl Modulus {
    /// `m`, `mc` and `K(m)` (by the AGM) of the roots.
    pub fn new(roots: &Roots) -> Result<Modulus, EllipticError> {
        Ok(modulus_and_integrals(roots, [], [])?.0)
    }
}

/// The modulus of the roots and, in the same Gauss transformation, `λᵢ Π(nᵢ, m)`
/// for the sides given by `(λᵢ, 1 − nᵢ)` (all of them finite, `1 − nᵢ > 0`).
/// At the homoclinic point (`mc = 0`) the integrals are not formed (`None`).
fn modulus_and_integrals<const C: usize>(
    roots: &Roots,
    lambda: [f64; C],
    nc: [f64; C],
) -> Result<(Modulus, Option<[f64; C]>), EllipticError> {
    let m = roots.d21 / roots.d13;
    let mc = roots.d12 / roots.d13;
    if mc > 0.0 {
        let (k, integrals) = complete_k_and_lambda_pi(mc, lambda, nc)?;
        let modulus = Modulus {
            m,
            mc,
            k_complete: Some(k),
        };
        Ok((modulus, Some(integrals)))
    } else {
        let modulus = Modulus {
            m,
            mc,
            k_complete: None,
        };
        Ok((modulus, None))
    }
}

/// One side (`+`: `|A|`, `−`: `|B|`) of eq. (dphi), for `J ≥ 0`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Side {
    /// `λ = H / (ν√N (N± − C3²))`.
    pub lambda: f64,
    /// `γ² = (C2²−C3²)/(N± − C3²)`.
    pub gamma_sq: f64,
    /// `1 − γ² = (N± − C2²)/(N± − C3²)`.
    pub nc: f64,
    /// `C1² − N±`.
    pub gap1: f64,
    /// `√(N± − C2²)`, formed without squaring `H`.
    pub sqrt_gap: f64,
    /// `N± − C3²`, the largest value of `|A|²` (`+`) or `|B|²` (`−`).
    pub to_c3: f64,
    /// Heuman's `sin ε = √((1 − γ²)/mc)` and `cos²ε = (γ² − m)/mc`, formed as
    /// ratios of root differences of like size (`J/N` may be subnormal, and
    /// `1 − γ²`, `mc` then carry only a few bits each while their ratio is
    /// exact); only where Heuman's form is used (`1 − γ²` below the switch).
    pub sin_eps: f64,
    /// See `sin_eps`.
    pub cos2_eps: f64,
}

impl Side {
    /// `sqrt_gap = √(N± − C2²)`, `gap1 = C1² − N±`.
    fn new(h: f64, roots: &Roots, sqrt_gap: f64, gap1: f64) -> Side {
        let gap = sqrt_gap * sqrt_gap;
        let to_c3 = gap + roots.d21; // N± − C3²
        let heuman = gap / to_c3 < HEUMAN_SWITCH_NC && roots.d12 > 0.0;
        Side {
            lambda: h / (roots.d13.sqrt() * to_c3),
            gamma_sq: roots.d21 / to_c3,
            nc: gap / to_c3,
            gap1,
            sqrt_gap,
            to_c3,
            sin_eps: if heuman {
                (sqrt_gap / roots.d12.sqrt()) * (roots.d13 / to_c3).sqrt()
            } else {
                0.0
            },
            cos2_eps: if heuman {
                roots.d21 * gap1 / (to_c3 * roots.d12)
            } else {
                0.0
            },
        }
    }

    /// `√(1 − γ²)`, formed without squaring `H`.
    pub fn sqrt_nc(&self) -> f64 {
        self.sqrt_gap / self.to_c3.sqrt()
    }

    /// `γ² − m = (C2²−C3²)(C1² − N±)/((N± − C3²)(C1²−C3²))`.
    pub fn gamma_sq_minus_m(&self, roots: &Roots) -> f64 {
        roots.d21 * self.gap1 / (self.to_c3 * roots.d13)
    }

    /// `λ Π(γ², m)`, in Bulirsch's (or, next to `m = 1`, Carlson's) form, or
    /// Heuman's near `γ² → 1`.
    fn lambda_pi(&self, modulus: &Modulus, k: f64) -> Result<f64, EllipticError> {
        if self.nc >= HEUMAN_SWITCH_NC {
            lambda_pi(self.lambda, self.gamma_sq, self.nc, modulus.mc, k)
        } else {
            let e = complete_e(modulus.mc)?;
            lambda_pi_heuman(
                self.lambda,
                self.gamma_sq,
                self.sin_eps,
                self.cos2_eps,
                modulus.mc,
                k,
                e,
            )
        }
    }
}

/// The `+` and `−` sides of a reduced state with `0 ≤ J < N`.
pub(crate) fn sides(state: &Reduced, roots: &Roots) -> [Side; 2] {
    let (j, h) = (state.j, state.h);
    let half_j = 0.5 * j;
    // N+ − C2² = J/2 + y2; N− − C2² = (H²/C2²)/(J/2 + y2), as square roots.
    let sqrt_gap_plus = (half_j + roots.y2).sqrt();
    let sqrt_gap_minus = if h == 0.0 {
        0.0
    } else {
        (h / roots.c2_sq.sqrt()) / (half_j + roots.y2).sqrt()
    };
    // C1² − N+ = (H²/C1²)/(y1 + J/2); C1² − N− = y1 + J/2.
    let gap1_plus = if h == 0.0 {
        0.0
    } else {
        let t = h / roots.c1_sq.sqrt();
        t * t / (roots.y1 + half_j)
    };
    let gap1_minus = roots.y1 + half_j;
    [
        Side::new(h, roots, sqrt_gap_plus, gap1_plus),
        Side::new(h, roots, sqrt_gap_minus, gap1_minus),
    ]
}

/// What the analytic solution needs of one of `|A|` (the `+` side for
/// `J ≥ 0`) and `|B|` (the `−` side): its modulus, eq. (Jsoln),
/// `|X|² = (N± − C3²)(1 − γ² sn² s) = (N± − C3²)((1 − γ²) + γ² cn² s)`, and the
/// rate of its phase, eq. (xixi01), `−λ dΠ(s; γ²)/ds`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WaveConstants {
    /// `λ = |H| / (ν√N (N± − C3²))`.
    pub lambda: f64,
    /// The characteristic `γ² = (C2²−C3²)/(N± − C3²)`.
    pub gamma_sq: f64,
    /// `1 − γ² = (N± − C2²)/(N± − C3²)`, from the accurate difference.
    pub nc: f64,
    /// `N± − C3²`, the largest value of `|X|²`.
    pub to_c3: f64,
}

/// The [`WaveConstants`] of the `+` and `−` sides of a reduced state with
/// `0 ≤ J < N`, the same numbers eq. (dphi) uses.
pub(crate) fn wave_constants(state: &Reduced, roots: &Roots) -> [WaveConstants; 2] {
    sides(state, roots).map(|side| WaveConstants {
        lambda: side.lambda,
        gamma_sq: side.gamma_sq,
        nc: side.nc,
        to_c3: side.to_c3,
    })
}

/// The modulus of a reduced state (`J ≥ 0`, `H ≥ 0`) and its `Δφ ≥ 0`,
/// eq. (dphi), `K` and both `λ Π` from one Gauss transformation
/// ([`complete_k_and_lambda_pi`]) wherever Bulirsch's form applies.
///
/// # Special cases
/// - `J = 0` (planar, including the homoclinic point): `λ+ = λ−`, `γ+ = γ−`, so `Δφ = 0`.
/// - `J = N` (conical; then `H = 0`): `π/2`, the common limit of `h → 0` and of
///   the elliptic-parabolic edge (`delphiEP → π/2` as `J → N`).
/// - `H → 0`: `λ− Π(γ−², k) → π/2` while `λ+ Π(γ+², k) → 0`, so `Δφ → π/2`
///   (eq. dphihalfpi). This is not a special case in the code: Heuman's form
///   of `λ Π` is regular there (see [`crate::elliptic::lambda_pi_heuman`]).
/// - `m` within `BULIRSCH_MIN_MC` of 1: Carlson's form of each `λ Π`
///   ([`lambda_pi`] chooses), with `K` from the same mean.
pub fn modulus_and_precession(
    state: &Reduced,
    roots: &Roots,
) -> Result<(Modulus, f64), EllipticError> {
    let (n, j) = (state.n, state.j);
    if j == 0.0 || n - j == 0.0 {
        let modulus = Modulus::new(roots)?;
        return Ok((modulus, if j == 0.0 { 0.0 } else { FRAC_PI_2 }));
    }
    let [plus, minus] = sides(state, roots);
    let bulirsch = |side: &Side| side.nc >= HEUMAN_SWITCH_NC;
    let mc = roots.d12 / roots.d13;
    if mc >= BULIRSCH_MIN_MC && bulirsch(&plus) && bulirsch(&minus) {
        // The production path: one transformation for K and both sides.
        let (modulus, integrals) =
            modulus_and_integrals(roots, [plus.lambda, minus.lambda], [plus.nc, minus.nc])?;
        let [pi_plus, pi_minus] = integrals.ok_or(NO_K)?;
        return Ok((modulus, pi_minus - pi_plus));
    }
    let modulus = Modulus::new(roots)?;
    let k = modulus.k_complete.ok_or(NO_K)?;
    Ok((
        modulus,
        minus.lambda_pi(&modulus, k)? - plus.lambda_pi(&modulus, k)?,
    ))
}

/// `K` is finite wherever `J > 0` (the homoclinic point has `J = 0`).
const NO_K: EllipticError = EllipticError("precession: K infinite off the homoclinic point");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elliptic::complete_e;
    use crate::elliptic::{lambda_pi_bulirsch, lambda_pi_carlson};
    use crate::solver::cubic::roots;
    use crate::solver::h_max;

    fn state_sides(j: f64, h: f64) -> (Roots, Modulus, Side, Side) {
        let state = Reduced::new(&crate::solver::Invariants::new(1.0, j, h).expect("valid"));
        let r = roots(&state);
        let modulus = Modulus::new(&r).expect("modulus");
        let [plus, minus] = sides(&state, &r);
        (r, modulus, plus, minus)
    }

    /// Bulirsch's, Carlson's and Heuman's forms of `λ Π` are the same
    /// function: they agree to a few ε on both sides, over the domain, down
    /// to `1 − γ²` far below anything a physical state reaches.
    #[test]
    fn bulirsch_carlson_and_heuman_forms_agree() {
        let mut worst: f64 = 0.0;
        let mut smallest_nc = f64::INFINITY;
        for &j in &[0.05, 0.2, 0.5, 0.8, 0.97] {
            for &f in &[1e-150, 1e-60, 1e-20, 1e-4, 0.01, 0.1, 0.4, 0.8, 0.99] {
                let (r, modulus, plus, minus) = state_sides(j, f * h_max(1.0, j));
                let k = modulus.k_complete.expect("K");
                let e = complete_e(modulus.mc).expect("E");
                for side in [&plus, &minus] {
                    smallest_nc = smallest_nc.min(side.nc);
                    let bulirsch =
                        lambda_pi_bulirsch(side.lambda, side.nc, modulus.mc).expect("bulirsch");
                    let carlson =
                        lambda_pi_carlson(side.lambda, side.gamma_sq, side.nc, modulus.mc, k)
                            .expect("carlson");
                    let heuman = lambda_pi_heuman(
                        side.lambda,
                        side.gamma_sq,
                        side.sqrt_nc() / modulus.mc.sqrt(),
                        side.gamma_sq_minus_m(&r) / modulus.mc,
                        modulus.mc,
                        k,
                        e,
                    )
                    .expect("heuman");
                    worst = worst
                        .max((bulirsch - heuman).abs())
                        .max((carlson - heuman).abs())
                        .max((bulirsch - carlson).abs());
                }
            }
        }
        assert!(
            smallest_nc < 1e-200_f64.sqrt(),
            "reached nc = {smallest_nc:e}"
        );
        assert!(worst < 1e-14, "forms differ by {worst:e}");
    }

    /// `h → 0`: Δφ tends to π/2 continuously (eq. dphihalfpi), and the value
    /// at h = 0 is that limit, with no jump.
    #[test]
    fn h_to_zero_limit_is_continuous() {
        for &j in &[0.01, 0.3, 0.9] {
            let at = |h: f64| {
                let state =
                    Reduced::new(&crate::solver::Invariants::new(1.0, j, h).expect("valid"));
                let r = roots(&state);
                modulus_and_precession(&state, &r).expect("dphi").1
            };
            let mut previous_gap = f64::INFINITY;
            for k in 1..=40 {
                let h = h_max(1.0, j) * 10f64.powi(-k * 5);
                let gap = FRAC_PI_2 - at(h);
                assert!(
                    gap >= -1e-15 && gap <= previous_gap + 1e-15,
                    "j={j} h={h:e}: gap {gap:e}"
                );
                previous_gap = gap;
            }
            assert!(previous_gap < 1e-15);
            assert_eq!(at(0.0), FRAC_PI_2);
            // Subnormal h: still finite and at the limit.
            assert!((at(5e-320) - FRAC_PI_2).abs() < 1e-15);
        }
    }
}
