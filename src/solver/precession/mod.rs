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

/// The signs of `(J, H)` under the sign convention: `−1` or `+1` each, with
/// either signed zero counting as `+1`. The one place the convention is
/// written; every form is evaluated at `(|J|, |H|)` and then signed here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Signs {
    j: f64,
    h: f64,
}

impl Signs {
    /// The signs of `j` and `h`.
    pub(crate) fn of(j: f64, h: f64) -> Signs {
        let sign = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
        Signs {
            j: sign(j),
            h: sign(h),
        }
    }

    /// `sign(J) · sign(H)`: `Δφ(J, H) = sign(J) sign(H) Δφ(|J|, |H|)`.
    pub(crate) fn precession(self) -> f64 {
        self.j * self.h
    }

    /// `(J, H)` from their magnitudes.
    pub(crate) fn restore(self, j_abs: f64, h_abs: f64) -> (f64, f64) {
        (self.j * j_abs, self.h * h_abs)
    }
}

/// `sign(J) · sign(H)` of the sign convention ([`Signs::precession`]).
pub(crate) fn sign_factor(j: f64, h: f64) -> f64 {
    Signs::of(j, h).precession()
}
