//! The regime of a state, as the envelope, the batch and the trajectory
//! answers name it.

use crate::solver::Regime;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// The regime of a state (Fig. QED), each equality to a relative 1e-10.
// An answer's part (`…Out`); the document keeps its first name, `RegimeDto`,
// which generated clients use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
#[schema(as = RegimeDto)]
pub enum RegimeOut {
    /// `j = h = 0`: homoclinic orbit, infinite period.
    Homoclinic,
    /// `|j| = n`: conical motion.
    Conical,
    /// `j = 0`, `h = +h_max`: cup-like (Vitt & Gorelik).
    Cup,
    /// `j = 0`, `h = −h_max`: cap-like.
    Cap,
    /// `j = 0`: planar swinging, no precession.
    Planar,
    /// `|h| = h_max`: elliptic-parabolic mode, no pulsation.
    EllipticParabolic,
    /// Pulsation with stepwise precession.
    Pulsating,
}

impl RegimeOut {
    /// The name the JSON answers use.
    pub fn as_str(self) -> &'static str {
        match self {
            RegimeOut::Homoclinic => "homoclinic",
            RegimeOut::Conical => "conical",
            RegimeOut::Cup => "cup",
            RegimeOut::Cap => "cap",
            RegimeOut::Planar => "planar",
            RegimeOut::EllipticParabolic => "elliptic_parabolic",
            RegimeOut::Pulsating => "pulsating",
        }
    }
}

impl From<Regime> for RegimeOut {
    fn from(r: Regime) -> Self {
        match r {
            Regime::Homoclinic => RegimeOut::Homoclinic,
            Regime::Conical => RegimeOut::Conical,
            Regime::Cup => RegimeOut::Cup,
            Regime::Cap => RegimeOut::Cap,
            Regime::Planar => RegimeOut::Planar,
            Regime::EllipticParabolic => RegimeOut::EllipticParabolic,
            Regime::Pulsating => RegimeOut::Pulsating,
        }
    }
}
