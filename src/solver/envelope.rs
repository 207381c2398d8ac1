//! The envelope of a state: roots, pulsation, period, exact precession,
//! approximations and regime — the answer to the paper's Question 1.

use super::alpha::Alpha;
use super::cubic::{pow2, roots, Reduced, Roots};
use super::error::SolverError;
use super::precession::jacobi::{modulus_and_precession, Modulus};
use super::precession::{approximations::pulsation_approx, sign_factor, Approximations, Signs};
use super::regime::Regime;
use super::state::Invariants;
use std::f64::consts::{PI, SQRT_2};

/// Everything the service reports about a state's envelope.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// The validated invariants.
    pub invariants: Invariants,
    /// `h_max(n, j)`.
    pub h_max: f64,
    /// `C1²`, the largest root of `Φ` (never reached by `|C|²`).
    pub c1_sq: f64,
    /// `C2²`: the maximum of `|C|²`.
    pub c2_sq: f64,
    /// `C3²`: the minimum of `|C|²`.
    pub c3_sq: f64,
    /// Exact pulsation amplitude `P = 2(C2²−C3²)/N`, eq. (Pana).
    pub p: f64,
    /// Approximate `P`, eq. (Papprox), with `Z0 = (N+α|J|)/2`.
    pub p_approx: f64,
    /// Pulsation period `T = 2K(k)/(ν√N)`, eq. (Period-T); `None` at the
    /// homoclinic point, where it is infinite. At `h = ±h_max` it is the limit
    /// `2π/ω_P`.
    pub period: Option<f64>,
    /// Angular pulsation frequency `2π/T` (0 at the homoclinic point).
    pub frequency: f64,
    /// EP-mode pulsation frequency `ω_P = √2 (N²+3J²)^{1/4}`, eq. (pulsefreq).
    pub ep_frequency: f64,
    /// Exact precession per pulsation, eq. (dphi), signed by the convention.
    pub precession_rad: f64,
    /// Mean precession rate `Δφ/T` (0 at the homoclinic point, its limit).
    pub precession_rate: f64,
    /// Parameter `m = k²` of the elliptic functions.
    pub m: f64,
    /// `K(k)`; `None` at the homoclinic point.
    pub k_complete: Option<f64>,
    /// The approximate precession angles.
    pub approximations: Approximations,
    /// The regime (Fig. QED).
    pub regime: Regime,
}

impl Envelope {
    /// Compute the envelope of `invariants` with parameter `alpha`.
    ///
    /// # Examples
    /// ```
    /// use swinging_spring::solver::{Alpha, Envelope, Invariants};
    /// let state = Invariants::new(1.0, 0.0, 0.0).unwrap();
    /// let env = Envelope::new(&state, Alpha::default()).unwrap();
    /// assert_eq!(env.p, 1.0);
    /// assert_eq!(env.period, None); // homoclinic: infinite period
    /// ```
    pub fn new(invariants: &Invariants, alpha: Alpha) -> Result<Envelope, SolverError> {
        let core = EnvelopeCore::new(invariants)?;
        let h_max = core.h_max();
        let [c1_sq, c2_sq, c3_sq] = core.roots();
        let period = core.period();
        Ok(Envelope {
            invariants: *invariants,
            h_max,
            c1_sq,
            c2_sq,
            c3_sq,
            p: core.p(),
            p_approx: core.p_approx(alpha),
            period,
            frequency: core.frequency(),
            ep_frequency: core.ep_frequency(),
            precession_rad: core.precession_rad(),
            precession_rate: core.precession_rate(),
            m: core.m(),
            k_complete: core.k_complete(),
            approximations: core.approximations(alpha),
            regime: core.regime_given(h_max),
        })
    }
}

/// What every quantity of an envelope is computed from: the reduced state, the
/// roots of `Φ`, the modulus and the exact `Δφ`. Each other quantity is a
/// method, computed only when asked for (the batch of
/// [`crate::solver::batch`] asks for a few); [`Envelope::new`] calls them
/// all, so both give the same numbers, bit for bit.
#[derive(Debug, Clone, Copy)]
pub struct EnvelopeCore {
    invariants: Invariants,
    reduced: Reduced,
    roots: Roots,
    modulus: Modulus,
    /// `Δφ`, eq. (dphi), signed by the convention.
    precession_rad: f64,
}

impl EnvelopeCore {
    /// Roots, modulus and `Δφ` of a state.
    pub fn new(invariants: &Invariants) -> Result<EnvelopeCore, SolverError> {
        let reduced = Reduced::new(invariants);
        let roots = roots(&reduced);
        let (modulus, precession_abs) = modulus_and_precession(&reduced, &roots)?;
        Ok(EnvelopeCore::from_parts(
            invariants,
            reduced,
            roots,
            modulus,
            precession_abs,
        ))
    }

    /// The core from what [`EnvelopeCore::new`] computes (the batch's vector
    /// kernel, [`crate::solver::lanes`], computes the same parts), with
    /// `Δφ ≥ 0` of the reduced state signed by the convention.
    pub(crate) fn from_parts(
        invariants: &Invariants,
        reduced: Reduced,
        roots: Roots,
        modulus: Modulus,
        precession_abs: f64,
    ) -> EnvelopeCore {
        EnvelopeCore {
            invariants: *invariants,
            reduced,
            roots,
            modulus,
            precession_rad: sign_factor(invariants.j(), invariants.h()) * precession_abs,
        }
    }

    /// The state.
    pub fn invariants(&self) -> &Invariants {
        &self.invariants
    }

    /// `2^{−q}`: lengths of time of the reduced state times this are the state's.
    fn time_scale(&self) -> f64 {
        pow2(-self.reduced.q)
    }

    /// `h_max(n, j)`.
    pub fn h_max(&self) -> f64 {
        self.invariants.h_max()
    }

    /// `[C1², C2², C3²]`.
    pub fn roots(&self) -> [f64; 3] {
        let scale = pow2(2 * self.reduced.q);
        let r = &self.roots;
        [r.c1_sq * scale, r.c2_sq * scale, r.c3_sq * scale]
    }

    /// `P = 2(C2²−C3²)/N`, eq. (Pana).
    pub fn p(&self) -> f64 {
        2.0 * self.roots.d21 / self.reduced.n
    }

    /// `P` of eq. (Papprox) with `Z0 = (N+α|J|)/2`.
    pub fn p_approx(&self, alpha: Alpha) -> f64 {
        let r = &self.reduced;
        pulsation_approx(r.n, r.j, r.h, alpha)
    }

    /// `T = 2K(k)/(ν√N)`, eq. (Period-T); `None` at the homoclinic point.
    pub fn period(&self) -> Option<f64> {
        let time_scale = self.time_scale();
        let d13 = self.roots.d13;
        self.modulus
            .k_complete
            .map(|k| 2.0 * k / d13.sqrt() * time_scale)
    }

    /// `2π/T` (0 at the homoclinic point).
    pub fn frequency(&self) -> f64 {
        self.period().map_or(0.0, |t| 2.0 * PI / t)
    }

    /// `ω_P = √2 (N²+3J²)^{1/4}`, eq. (pulsefreq).
    ///
    /// Not inlined: where a caller chooses among quantities by a `match`,
    /// the compiler would otherwise evaluate this `powf` for every one.
    #[inline(never)]
    pub fn ep_frequency(&self) -> f64 {
        let r = &self.reduced;
        SQRT_2 * (r.n * r.n + 3.0 * r.j * r.j).powf(0.25) / self.time_scale()
    }

    /// `Δφ`, eq. (dphi), signed by the convention.
    pub fn precession_rad(&self) -> f64 {
        self.precession_rad
    }

    /// `Δφ/T` (0 at the homoclinic point).
    pub fn precession_rate(&self) -> f64 {
        self.period().map_or(0.0, |t| self.precession_rad / t)
    }

    /// `m = k²`.
    pub fn m(&self) -> f64 {
        self.modulus.m
    }

    /// `K(k)`; `None` at the homoclinic point.
    pub fn k_complete(&self) -> Option<f64> {
        self.modulus.k_complete
    }

    /// The approximate precession angles.
    pub fn approximations(&self, alpha: Alpha) -> Approximations {
        let (j, h) = (self.invariants.j(), self.invariants.h());
        let (j_reduced, h_reduced) = Signs::of(j, h).restore(self.reduced.j, self.reduced.h);
        Approximations::new(self.reduced.n, j_reduced, h_reduced, alpha)
    }

    /// The regime (Fig. QED).
    pub fn regime(&self) -> Regime {
        self.regime_given(self.h_max())
    }

    /// The regime, given this state's `h_max`.
    fn regime_given(&self, h_max: f64) -> Regime {
        let i = &self.invariants;
        Regime::classify(i.n(), i.j(), i.h(), h_max)
    }
}
