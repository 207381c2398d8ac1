//! The regime of a state, as the envelope, the batch and the trajectory
//! answers name it.

use crate::solver::Regime;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// The regime of a state (Fig. QED), each equality to a relative 1e-10.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum RegimeDto {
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

impl RegimeDto {
    /// The name the JSON answers use.
    pub fn as_str(self) -> &'static str {
        match self {
            RegimeDto::Homoclinic => "homoclinic",
            RegimeDto::Conical => "conical",
            RegimeDto::Cup => "cup",
            RegimeDto::Cap => "cap",
            RegimeDto::Planar => "planar",
            RegimeDto::EllipticParabolic => "elliptic_parabolic",
            RegimeDto::Pulsating => "pulsating",
        }
    }
}

impl From<Regime> for RegimeDto {
    fn from(r: Regime) -> Self {
        match r {
            Regime::Homoclinic => RegimeDto::Homoclinic,
            Regime::Conical => RegimeDto::Conical,
            Regime::Cup => RegimeDto::Cup,
            Regime::Cap => RegimeDto::Cap,
            Regime::Planar => RegimeDto::Planar,
            Regime::EllipticParabolic => RegimeDto::EllipticParabolic,
            Regime::Pulsating => RegimeDto::Pulsating,
        }
    }
}
