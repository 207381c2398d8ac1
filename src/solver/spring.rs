//! The physical swinging spring: its parameters, the bob's state, and the
//! map to and from the three-wave amplitudes (ModSolA–C). The bob's
//! equations of motion are in [`crate::solver::trajectory::pendulum`].
//!
//! Units: SI by default (metres, seconds, m/s²), but any consistent units
//! work. Coordinates are centred at the bob's equilibrium, `z` up, the pivot
//! at `(0, 0, ℓ)`; energies are per unit mass.

use crate::solver::error::{InvalidInput, InvalidKind};
use crate::solver::state::Amplitudes;
use nalgebra::SVector;
use num_complex::Complex64;

/// Position and velocity `(x, y, z, vx, vy, vz)`.
pub type PhaseState = SVector<f64, 6>;

/// Validated parameters of the spring; the derived frequencies and lengths
/// are computed from `g`, `length`, `omega_z` once, and cannot be set apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendulumParams {
    g: f64,
    length: f64,
    omega_z: f64,
    omega_r: f64,
    length0: f64,
    lambda: f64,
    kappa: f64,
}

impl PendulumParams {
    /// Gravity `g > 0`.
    pub fn g(&self) -> f64 {
        self.g
    }
    /// Equilibrium length `ℓ > 0`.
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Elastic frequency `ω_Z`; `2ω_R` at resonance (the default).
    pub fn omega_z(&self) -> f64 {
        self.omega_z
    }
    /// Pendular frequency `ω_R = √(g/ℓ)`.
    pub fn omega_r(&self) -> f64 {
        self.omega_r
    }
    /// `κ = λ/(4ω_R)`.
    pub fn kappa(&self) -> f64 {
        self.kappa
    }

    /// Unstretched length `ℓ0 = ℓ − g/ω_Z²`.
    pub(crate) fn length0(&self) -> f64 {
        self.length0
    }
    /// Coupling `λ = ℓ0 ω_Z²/ℓ²` of (Lag-3D).
    pub(crate) fn lambda(&self) -> f64 {
        self.lambda
    }

    /// Validate `g`, `length` and the optional detuned `omega_z`.
    pub fn new(g: f64, length: f64, omega_z: Option<f64>) -> Result<Self, InvalidInput> {
        let g = positive("g", g)?;
        let length = positive("length", length)?;
        let omega_r = (g / length).sqrt();
        let omega_z = match omega_z {
            Some(w) => positive("omega_z", w)?,
            None => 2.0 * omega_r,
        };
        let length0 = length - g / (omega_z * omega_z);
        if length0.is_nan() || length0 <= 0.0 {
            return Err(InvalidInput::new(
                "omega_z",
                InvalidKind::OutOfRange,
                format!("omega_z = {omega_z} must exceed ω_R = √(g/ℓ) = {omega_r} so that the spring's unstretched length ℓ − g/ω_Z² is positive"),
            ));
        }
        let lambda = length0 * omega_z * omega_z / (length * length);
        let params = PendulumParams {
            g,
            length,
            omega_z,
            omega_r,
            length0,
            lambda,
            kappa: lambda / (4.0 * omega_r),
        };
        for (name, v) in [("omega_r", omega_r), ("lambda", lambda)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(InvalidInput::new(
                    name,
                    InvalidKind::OutOfRange,
                    format!("g and length give {name} = {v}: choose values of ordinary magnitude"),
                ));
            }
        }
        Ok(params)
    }

    /// Whether `ω_Z = 2ω_R` (to rounding): the three-wave model assumes it.
    pub fn is_resonant(&self) -> bool {
        (self.omega_z - 2.0 * self.omega_r).abs() <= 1e-12 * self.omega_z
    }

    /// The three-wave amplitudes of a physical state at `t = 0` (ModSolA–C):
    /// `a = x − i ẋ/ω_R`, `b = y − i ẏ/ω_R`, `c = z − i ż/(2ω_R)`,
    /// `A = κ(a+ib)/2`, `B = κ(a−ib)/2`, `C = κc`.
    pub fn amplitudes(&self, y: &PhaseState) -> (Complex64, Complex64, Complex64) {
        self.demodulate(y, 0.0)
    }

    /// The slowly varying amplitudes of a state at time `t`: the map above
    /// with the fast phases `e^{−iω_R t}`, `e^{−2iω_R t}` removed.
    pub fn demodulate(&self, y: &PhaseState, t: f64) -> (Complex64, Complex64, Complex64) {
        let w = self.omega_r;
        let fast = Complex64::from_polar(1.0, -w * t);
        let a = Complex64::new(y[0], -y[3] / w) * fast;
        let b = Complex64::new(y[1], -y[4] / w) * fast;
        let c = Complex64::new(y[2], -y[5] / (2.0 * w)) * fast * fast;
        let i = Complex64::i();
        (
            self.kappa * (a + i * b) / 2.0,
            self.kappa * (a - i * b) / 2.0,
            self.kappa * c,
        )
    }

    /// The bob's position and velocity at `t` reconstructed from three-wave
    /// amplitudes (ModSolA–C): `x = Re(a e^{iω_R t})`, `ẋ ≈ Re(iω_R a e^{iω_R t})`.
    pub fn reconstruct(
        &self,
        a_amp: Complex64,
        b_amp: Complex64,
        c_amp: Complex64,
        t: f64,
    ) -> PhaseState {
        let w = self.omega_r;
        let i = Complex64::i();
        let a = (a_amp + b_amp) / self.kappa;
        // `/ (iκ)` as `× (−i) / κ`: a complex divisor's squared modulus
        // underflows for κ below ~1e-154 (a weak or very long spring).
        let b = (a_amp - b_amp) * (-i) / self.kappa;
        let c = c_amp / self.kappa;
        let e1 = Complex64::from_polar(1.0, w * t);
        let e2 = e1 * e1;
        PhaseState::from([
            (a * e1).re,
            (b * e1).re,
            (c * e2).re,
            (i * w * a * e1).re,
            (i * w * b * e1).re,
            (2.0 * i * w * c * e2).re,
        ])
    }
}

fn positive(field: &'static str, v: f64) -> Result<f64, InvalidInput> {
    let v = InvalidInput::finite(field, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(InvalidInput::new(
            field,
            InvalidKind::OutOfRange,
            format!("{field} = {v} must be positive"),
        ))
    }
}

/// A validated physical state: parameters and `(x, y, z, vx, vy, vz)` at `t = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendulumState {
    params: PendulumParams,
    y0: PhaseState,
}

impl PendulumState {
    /// The spring.
    pub fn params(&self) -> PendulumParams {
        self.params
    }

    /// Position and velocity `(x, y, z, vx, vy, vz)`.
    pub fn y0(&self) -> PhaseState {
        self.y0
    }

    /// Validate: every number finite, the bob not at the pivot.
    pub fn new(params: PendulumParams, y0: [f64; 6]) -> Result<Self, InvalidInput> {
        for (field, v) in ["x", "y", "z", "vx", "vy", "vz"].into_iter().zip(y0) {
            InvalidInput::finite(field, v)?;
        }
        let r = (y0[0] * y0[0] + y0[1] * y0[1] + (y0[2] - params.length).powi(2)).sqrt();
        if r.is_nan() || r <= 1e-9 * params.length {
            return Err(InvalidInput::new(
                "z",
                InvalidKind::OutOfRange,
                "the bob is at the pivot (0, 0, length)".to_string(),
            ));
        }
        Ok(PendulumState {
            params,
            y0: PhaseState::from(y0),
        })
    }

    /// The bob whose three-wave amplitudes are `amplitudes` (ModSolA–C at
    /// `t = 0`, the inverse of [`PendulumState::amplitudes`]): amplitudes in
    /// units of `κ` × length, time in the spring's units.
    pub fn from_amplitudes(
        params: PendulumParams,
        amplitudes: &Amplitudes,
    ) -> Result<Self, InvalidInput> {
        let y = params.reconstruct(amplitudes.a(), amplitudes.b(), amplitudes.c(), 0.0);
        PendulumState::new(params, [y[0], y[1], y[2], y[3], y[4], y[5]])
    }

    /// Its three-wave amplitudes (validated: some motion, `N` in range).
    ///
    /// An error names no single field (all of the bob's numbers and its
    /// spring's make each amplitude); its message names them.
    pub fn amplitudes(&self) -> Result<Amplitudes, InvalidInput> {
        let (a, b, c) = self.params.amplitudes(&self.y0);
        Amplitudes::new(a, b, c).map_err(|mut e| {
            e.field = "";
            e.message = format!(
                "the bob's x, y, z, vx, vy, vz with g and length: {}",
                e.message
            );
            e
        })
    }
}
