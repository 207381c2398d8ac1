//! The `physical` block of `/envelope` and `/precession`: the envelope of a
//! state on a known spring, in the spring's units.

use crate::http::error::ApiError;
use crate::http::wire::state::StateOnSpring;
use crate::solver::physical::Physical;
use crate::solver::spring::PendulumParams;
use crate::solver::Envelope;
use serde::Serialize;
use utoipa::ToSchema;

/// The envelope on the spring given (a `pendulum` state's, or `spring`), in
/// the units of its `g` and `length` (SI: metres and seconds). Values marked
/// *envelope theory* carry the theory's error, which grows linearly in
/// `epsilon` (about `0.07·epsilon` rad in the precession of the full
/// pendulum); the spring's frequencies and `epsilon` are exact.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct PhysicalOut {
    /// Gravity, as given.
    pub g: f64,
    /// Equilibrium length ℓ, as given.
    pub length: f64,
    /// Pendular frequency `ω_R = √(g/ℓ)` (rad/s).
    pub omega_r: f64,
    /// Elastic frequency `ω_Z = 2ω_R` (rad/s).
    pub omega_z: f64,
    /// The small-amplitude parameter `ε = √N/(κℓ)`, `κ = 3√g/(4ℓ^{3/2})`:
    /// the size of the motion over the length of the spring.
    pub epsilon: f64,
    /// Pulsation period `T` (s), eq. (Period-T); `null` at the homoclinic
    /// point, where it is infinite. Envelope theory.
    #[schema(required = true)]
    pub pulsation_period: Option<f64>,
    /// Precession of the swing plane per pulsation `Δφ` (degrees), eq. (dphi).
    /// Envelope theory.
    pub precession_deg: f64,
    /// Mean rotation rate of the swing plane `Δφ/T` (degrees per second; 0 at
    /// the homoclinic point). Envelope theory.
    pub precession_rate_deg: f64,
    /// Time for the swing plane to turn by 90° (s); `null` when it does not
    /// turn (`J = 0`, or the homoclinic point). Envelope theory.
    #[schema(required = true)]
    pub quarter_turn_time: Option<f64>,
    /// Largest horizontal distance of the bob from its equilibrium (m),
    /// `(√(N+ − C3²) + √(N− − C3²))/κ`. Envelope theory.
    pub max_horizontal: f64,
    /// Largest vertical distance of the bob from its equilibrium (m),
    /// `√(C2²)/κ`. Envelope theory.
    pub max_vertical: f64,
    /// Energy per unit mass of the oscillation about the equilibrium (J/kg),
    /// `ω_R² N/κ²`, which the envelope conserves. Envelope theory.
    pub energy_per_mass: f64,
}

impl PhysicalOut {
    /// The block of `physical` on `spring`.
    pub fn new(physical: &Physical, spring: &PendulumParams) -> Self {
        PhysicalOut {
            g: spring.g(),
            length: spring.length(),
            omega_r: physical.omega_r,
            omega_z: physical.omega_z,
            epsilon: physical.epsilon,
            pulsation_period: physical.pulsation_period,
            precession_deg: physical.precession_per_pulsation.to_degrees(),
            precession_rate_deg: physical.precession_rate.to_degrees(),
            quarter_turn_time: physical.quarter_turn_time,
            max_horizontal: physical.max_horizontal,
            max_vertical: physical.max_vertical,
            energy_per_mass: physical.energy,
        }
    }
}

/// The `physical` block of a state's envelope when its spring is known.
pub fn physical_block(
    envelope: &Envelope,
    input: &StateOnSpring,
) -> Result<Option<PhysicalOut>, ApiError> {
    input
        .spring
        .map(|(spring, field)| {
            Physical::new(envelope, &spring)
                .map(|physical| PhysicalOut::new(&physical, &spring))
                .map_err(|e| ApiError::invalid(field, e))
        })
        .transpose()
}
