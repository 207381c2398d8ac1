//! The Weierstrass (delphi1) and theta (delphi3) forms of the exact precession,
//! beside the Jacobi form (dphi) that [`crate::solver::Envelope`] uses.

use super::jacobi::Modulus;
use super::lattice::Lattice;
use super::sign_factor;
use super::theta::precession_theta;
use super::weierstrass::precession_weierstrass;
use crate::solver::cubic::{roots, Reduced};
use crate::solver::error::SolverError;
use crate::solver::state::Invariants;

/// A form's value: `Δφ` (signed by the convention) and the imaginary part that
/// the formula leaves from rounding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FormValue {
    /// `Re Δφ`, radians.
    pub rad: f64,
    /// `Im Δφ` (zero in exact arithmetic).
    pub imag: f64,
}

/// The Weierstrass and theta forms of one state; `Err(reason)` where the
/// lattice degenerates.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactForms {
    /// eq. (delphi1).
    pub weierstrass: Result<FormValue, &'static str>,
    /// eq. (delphi3).
    pub theta: Result<FormValue, &'static str>,
}

/// Why the two forms are undefined at the edge `|h| = h_max` (and at `|j| = n`).
pub const DEGENERATE_EDGE: &str = "undefined where the pulsation vanishes (|h| = h_max or |j| = n): the period lattice degenerates (K' and ω3 are infinite); the Jacobi form gives the limit";
/// Why the two forms are undefined at the homoclinic point.
pub const DEGENERATE_HOMOCLINIC: &str =
    "undefined at the homoclinic point j = h = 0: K and ω1 are infinite (Δφ = 0 there)";

impl ExactForms {
    /// Evaluate eqs. (delphi1) and (delphi3) for `invariants`.
    ///
    /// # Examples
    /// ```
    /// use swinging_spring::solver::{ExactForms, Invariants};
    /// let forms = ExactForms::new(&Invariants::new(1.0, 0.3, 0.05).unwrap()).unwrap();
    /// let (w, t) = (forms.weierstrass.unwrap(), forms.theta.unwrap());
    /// assert!((w.rad - t.rad).abs() < 1e-13 && w.imag.abs() < 1e-12);
    /// ```
    pub fn new(invariants: &Invariants) -> Result<ExactForms, SolverError> {
        let (j, h) = (invariants.j(), invariants.h());
        let reduced = Reduced::new(invariants);
        let r = roots(&reduced);
        let modulus = Modulus::new(&r)?;
        if modulus.k_complete.is_none() {
            return Ok(ExactForms {
                weierstrass: Err(DEGENERATE_HOMOCLINIC),
                theta: Err(DEGENERATE_HOMOCLINIC),
            });
        }
        let Some(lattice) = Lattice::new(&reduced, &r, &modulus)? else {
            return Ok(ExactForms {
                weierstrass: Err(DEGENERATE_EDGE),
                theta: Err(DEGENERATE_EDGE),
            });
        };
        let sign = sign_factor(j, h);
        let signed = |z: num_complex::Complex64| FormValue {
            rad: sign * z.re,
            imag: sign * z.im,
        };
        Ok(ExactForms {
            weierstrass: Ok(signed(precession_weierstrass(&lattice))),
            theta: Ok(signed(precession_theta(&lattice))),
        })
    }
}
