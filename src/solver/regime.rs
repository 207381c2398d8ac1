//! The qualitative regime of a state, after the paper's Fig. QED.

use super::tol::REGIME_REL_TOL;

/// Where a state sits in the accessible `(J, H)` domain (Fig. QED).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// `j = h = 0`: the homoclinic orbit (includes the unstable purely vertical
    /// oscillation); infinite period.
    Homoclinic,
    /// `|j| = n` (then `h = 0`): the bob moves on a circle, the spring traces a cone.
    Conical,
    /// `j = 0`, `h = +h_max`: Vitt & Gorelik's cup-like solution.
    Cup,
    /// `j = 0`, `h = −h_max`: Vitt & Gorelik's cap-like solution.
    Cap,
    /// `j = 0`, `0 < |h| < h_max`: planar swinging with pulsation, no precession.
    Planar,
    /// `|h| = h_max`, `j ≠ 0`: elliptic-parabolic mode, no pulsation (`P = 0`).
    EllipticParabolic,
    /// Everything else: pulsation with stepwise precession.
    Pulsating,
}

impl Regime {
    /// Classify `(n, j, h)` given its `h_max`, each equality holding to within
    /// [`REGIME_REL_TOL`] (relative to `n`, `h_max`, or `h00 n^{3/2}` for `h = 0`).
    pub fn classify(n: f64, j: f64, h: f64, h_max: f64) -> Regime {
        let h00 = n * n.sqrt() / 54f64.sqrt();
        let j_zero = j.abs() <= REGIME_REL_TOL * n;
        let j_full = n - j.abs() <= REGIME_REL_TOL * n;
        let h_zero = h.abs() <= REGIME_REL_TOL * h00;
        let h_edge = h_max - h.abs() <= REGIME_REL_TOL * h_max;
        match () {
            _ if j_zero && h_zero => Regime::Homoclinic,
            _ if j_full => Regime::Conical,
            _ if j_zero && h_edge && h > 0.0 => Regime::Cup,
            _ if j_zero && h_edge => Regime::Cap,
            _ if j_zero => Regime::Planar,
            _ if h_edge => Regime::EllipticParabolic,
            _ => Regime::Pulsating,
        }
    }
}
