//! The envelope of a state: roots, pulsation, period, exact precession,
//! approximations and regime — the answer to the paper's Question 1.

use super::alpha::Alpha;
use super::cubic::{pow2, roots, Reduced};
use super::error::SolverError;
use super::precession::jacobi::{precession_reduced, Modulus};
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
        let (n, j, h) = (invariants.n(), invariants.j(), invariants.h());
        let reduced = Reduced::new(invariants);
        let r = roots(&reduced);
        let modulus = Modulus::new(&r)?;
        let precession_abs = precession_reduced(&reduced, &r, &modulus)?;
        let precession_rad = sign_factor(j, h) * precession_abs;
        let time_scale = pow2(-reduced.q); // T = T′ · 2^{−q}
        let root_scale = pow2(2 * reduced.q);
        let period = modulus
            .k_complete
            .map(|k| 2.0 * k / r.d13.sqrt() * time_scale);
        let (frequency, precession_rate) = match period {
            Some(t) => (2.0 * PI / t, precession_rad / t),
            None => (0.0, 0.0),
        };
        let ep_frequency =
            SQRT_2 * (reduced.n * reduced.n + 3.0 * reduced.j * reduced.j).powf(0.25) / time_scale;
        let h_max = invariants.h_max();
        Ok(Envelope {
            invariants: *invariants,
            h_max,
            c1_sq: r.c1_sq * root_scale,
            c2_sq: r.c2_sq * root_scale,
            c3_sq: r.c3_sq * root_scale,
            p: 2.0 * r.d21 / reduced.n,
            p_approx: pulsation_approx(reduced.n, reduced.j, reduced.h, alpha),
            period,
            frequency,
            ep_frequency,
            precession_rad,
            precession_rate,
            m: modulus.m,
            k_complete: modulus.k_complete,
            approximations: {
                let (j_reduced, h_reduced) = Signs::of(j, h).restore(reduced.j, reduced.h);
                Approximations::new(reduced.n, j_reduced, h_reduced, alpha)
            },
            regime: Regime::classify(n, j, h, h_max),
        })
    }
}
