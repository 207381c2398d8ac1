//! The envelope of a real spring in its own units: frequencies, the
//! small-amplitude parameter, the pulsation period and the turning of the
//! swing plane in seconds, the bob's largest excursions and its energy.
//!
//! The amplitudes of a spring are `A = κ(a + ib)/2`, `B = κ(a − ib)/2`,
//! `C = κc` (ModSolA–C), with `a = x − iẋ/ω_R`, `b = y − iẏ/ω_R`,
//! `c = z − iż/(2ω_R)` and `κ = λ/(4ω_R)`, so that the three-wave time is the
//! spring's time: `T`, `Δφ/T` are in the units of `g` (seconds in SI).
//!
//! Everything but the spring's frequencies and `ε` is a value of envelope
//! theory: it carries the theory's error, first order in `ε` (the
//! convergence table in `tests/solver/pendulum.rs`: about `0.07ε` rad in `Δφ`
//! for the full pendulum).

use super::envelope::Envelope;
use super::error::{InvalidInput, InvalidKind};
use super::spring::PendulumParams;
use std::f64::consts::FRAC_PI_2;

/// The envelope of a state on a given spring, in the spring's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Physical {
    /// Pendular frequency `ω_R = √(g/ℓ)` (rad per time unit).
    pub omega_r: f64,
    /// Elastic frequency `ω_Z = 2ω_R` (rad per time unit).
    pub omega_z: f64,
    /// The small-amplitude parameter `ε = √N/(κℓ)`: the size of the motion
    /// over the spring's length (the `ε` of the convergence table).
    pub epsilon: f64,
    /// Pulsation period `T`, eq. (Period-T); `None` at the homoclinic point.
    pub pulsation_period: Option<f64>,
    /// Precession of the swing plane per pulsation `Δφ` (rad), eq. (dphi).
    pub precession_per_pulsation: f64,
    /// Mean rotation rate of the swing plane `Δφ/T` (rad per time unit; 0 at
    /// the homoclinic point).
    pub precession_rate: f64,
    /// Time for the swing plane to turn by 90°, `(π/2)/|Δφ/T|`; `None` when
    /// it does not turn (`J = 0`, or the homoclinic point).
    pub quarter_turn_time: Option<f64>,
    /// Largest horizontal distance of the bob from its equilibrium:
    /// `(√(N+ − C3²) + √(N− − C3²))/κ`, the semi-major axis `(|A| + |B|)/κ` of
    /// the swing where `|C|²` is least.
    pub max_horizontal: f64,
    /// Largest vertical distance of the bob from its equilibrium: `√(C2²)/κ`,
    /// the bounce `|C|/κ` where `|C|²` is greatest.
    pub max_vertical: f64,
    /// Energy per unit mass of the oscillations about the equilibrium,
    /// `½|v|² + ½ω_R²(x² + y²) + ½ω_Z²z² = ω_R² N/κ²` to the order of the
    /// envelope (which conserves it).
    pub energy: f64,
}

impl Physical {
    /// The envelope `envelope` of a state on the resonant spring `spring`.
    ///
    /// # Errors
    /// `length` out of range when a value overflows (a state of ordinary size
    /// on an extreme spring, e.g. `κ` below 1e-200).
    ///
    /// # Examples
    /// ```
    /// use swinging_spring::solver::physical::Physical;
    /// use swinging_spring::solver::spring::PendulumParams;
    /// use swinging_spring::solver::{Alpha, Envelope, Invariants};
    /// let spring = PendulumParams::new(9.81, 1.0, None).unwrap();
    /// let state = Invariants::new(1e-4, 3e-5, 0.0).unwrap();
    /// let envelope = Envelope::new(&state, Alpha::default()).unwrap();
    /// let physical = Physical::new(&envelope, &spring).unwrap();
    /// assert_eq!(physical.omega_z, 2.0 * physical.omega_r);
    /// assert!(physical.epsilon < 0.01);
    /// ```
    pub fn new(envelope: &Envelope, spring: &PendulumParams) -> Result<Self, InvalidInput> {
        let invariants = &envelope.invariants;
        let kappa = spring.kappa();
        let (n_plus, n_minus) = (invariants.n_plus(), invariants.n_minus());
        // |A|² = N+ − |C|², |B|² = N− − |C|²: both at least C3²'s complement.
        let swing =
            (n_plus - envelope.c3_sq).max(0.0).sqrt() + (n_minus - envelope.c3_sq).max(0.0).sqrt();
        let rate = envelope.precession_rate;
        let physical = Physical {
            omega_r: spring.omega_r(),
            omega_z: spring.omega_z(),
            epsilon: invariants.n().sqrt() / kappa / spring.length(),
            pulsation_period: envelope.period,
            precession_per_pulsation: envelope.precession_rad,
            precession_rate: rate,
            quarter_turn_time: (rate != 0.0).then(|| FRAC_PI_2 / rate.abs()),
            max_horizontal: swing / kappa,
            max_vertical: envelope.c2_sq.sqrt() / kappa,
            energy: (spring.omega_r() / kappa).powi(2) * invariants.n(),
        };
        let values = [
            physical.epsilon,
            physical.max_horizontal,
            physical.max_vertical,
            physical.energy,
            physical.quarter_turn_time.unwrap_or(0.0),
        ];
        if values.iter().all(|v| v.is_finite()) {
            Ok(physical)
        } else {
            Err(InvalidInput::new(
                "length",
                InvalidKind::OutOfRange,
                "this state on this spring has an excursion or energy beyond the range of doubles: choose a spring of ordinary size".to_string(),
            ))
        }
    }
}
