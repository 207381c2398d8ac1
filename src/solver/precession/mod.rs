//! The precession angle per pulsation: exact (Jacobi form, eq. (dphi)) and the
//! paper's elementary approximations.
//!
//! # Sign convention
//! The paper's formulas assume `J ≥ 0`, `H ≥ 0`. For other signs,
//! `Δφ(−J, H) = Δφ(J, −H) = −Δφ(J, H)`: every form here is evaluated at
//! `(|J|, |H|)` and multiplied by `sign(J) · sign(H)`, where `H = 0` (either
//! signed zero) counts as positive. At `h = 0` the precession is `±π/2`, and
//! `+π/2` and `−π/2` describe the same swing plane (an ellipse turned by `π`
//! is itself), so the limit `h → 0⁺` is reported: `sign(j) · π/2`.

pub mod approximations;
pub mod exact_forms;
pub mod jacobi;
pub mod lattice;
pub mod theta;
pub mod weierstrass;

pub use approximations::Approximations;
pub use exact_forms::{ExactForms, FormValue};

/// `sign(J) · sign(H)` of the sign convention, with `sign(±0 H) = +1`.
pub(crate) fn sign_factor(j: f64, h: f64) -> f64 {
    let sj = if j < 0.0 { -1.0 } else { 1.0 };
    let sh = if h < 0.0 { -1.0 } else { 1.0 };
    sj * sh
}
