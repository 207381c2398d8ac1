//! The swinging spring's equations of motion: the cubic (Lag-3D) and exact
//! 3-D equations of the bob, the energies they conserve, and the three-wave
//! equations as a real system. The spring and the bob's state are in
//! [`crate::solver::spring`], in its units and coordinates.

use crate::solver::spring::{PendulumParams, PhaseState};
use num_complex::Complex64;
use ode_solvers::System;

impl PendulumParams {
    /// Energy per unit mass of the exact model, zero at rest in equilibrium:
    /// `½|v|² + ½ω_Z²(|R| − ℓ0)² + g z − ½(g/ω_Z)²`.
    pub fn energy_full(&self, y: &PhaseState) -> f64 {
        let r = (y[0] * y[0] + y[1] * y[1] + (y[2] - self.length()).powi(2)).sqrt();
        let stretch = r - self.length0();
        let rest = self.g() / self.omega_z();
        0.5 * (y[3] * y[3] + y[4] * y[4] + y[5] * y[5])
            + 0.5
                * self.omega_z()
                * self.omega_z()
                * (stretch - rest / self.omega_z())
                * (stretch + rest / self.omega_z())
            + self.g() * y[2]
    }

    /// Energy per unit mass of the cubic Lagrangian (Lag-3D):
    /// `½|v|² + ½(ω_R²(x²+y²) + ω_Z² z²) − ½λ(x²+y²)z`.
    pub fn energy_cubic(&self, y: &PhaseState) -> f64 {
        let rho2 = y[0] * y[0] + y[1] * y[1];
        0.5 * (y[3] * y[3] + y[4] * y[4] + y[5] * y[5])
            + 0.5
                * (self.omega_r() * self.omega_r() * rho2
                    + self.omega_z() * self.omega_z() * y[2] * y[2])
            - 0.5 * self.lambda() * rho2 * y[2]
    }
}

/// Angular momentum about the vertical per unit mass, `x ẏ − y ẋ`.
pub fn lz(y: &PhaseState) -> f64 {
    y[0] * y[4] - y[1] * y[3]
}

/// The cubic-order equations of (Lag-3D):
/// `ẍ = −ω_R² x + λxz`, `ÿ = −ω_R² y + λyz`, `z̈ = −ω_Z² z + ½λ(x²+y²)`.
#[derive(Debug, Clone, Copy)]
pub struct CubicModel(pub PendulumParams);

impl System<f64, PhaseState> for CubicModel {
    fn system(&self, _t: f64, y: &PhaseState, dy: &mut PhaseState) {
        let p = &self.0;
        let (wr2, wz2) = (p.omega_r() * p.omega_r(), p.omega_z() * p.omega_z());
        dy[0] = y[3];
        dy[1] = y[4];
        dy[2] = y[5];
        dy[3] = -wr2 * y[0] + p.lambda() * y[0] * y[2];
        dy[4] = -wr2 * y[1] + p.lambda() * y[1] * y[2];
        dy[5] = -wz2 * y[2] + 0.5 * p.lambda() * (y[0] * y[0] + y[1] * y[1]);
    }
}

/// The exact elastic pendulum in 3-D: `r̈ = −ω_Z²(1 − ℓ0/|R|) R − g ẑ`, `R` the
/// bob's position from the pivot.
#[derive(Debug, Clone, Copy)]
pub struct FullModel(pub PendulumParams);

impl System<f64, PhaseState> for FullModel {
    fn system(&self, _t: f64, y: &PhaseState, dy: &mut PhaseState) {
        let p = &self.0;
        let (rx, ry, rz) = (y[0], y[1], y[2] - p.length());
        let r = (rx * rx + ry * ry + rz * rz).sqrt();
        let f = -p.omega_z() * p.omega_z() * (1.0 - p.length0() / r);
        dy[0] = y[3];
        dy[1] = y[4];
        dy[2] = y[5];
        dy[3] = f * rx;
        dy[4] = f * ry;
        dy[5] = f * rz - p.g();
    }
}

/// The three-wave equations (TWEa)–(TWEc) as 6 real components
/// `(Re A, Im A, Re B, Im B, Re C, Im C)`: `A′ = −i B* C`, `B′ = −i C A*`, `C′ = −i A B`.
#[derive(Debug, Clone, Copy)]
pub struct ThreeWaveModel;

impl System<f64, PhaseState> for ThreeWaveModel {
    fn system(&self, _t: f64, y: &PhaseState, dy: &mut PhaseState) {
        let a = Complex64::new(y[0], y[1]);
        let b = Complex64::new(y[2], y[3]);
        let c = Complex64::new(y[4], y[5]);
        let mi = Complex64::new(0.0, -1.0);
        let (da, db, dc) = (mi * b.conj() * c, mi * c * a.conj(), mi * a * b);
        *dy = PhaseState::from([da.re, da.im, db.re, db.im, dc.re, dc.im]);
    }
}
