//! Special functions with no knowledge of springs.
//!
//! Thin wrappers over the [`ellip`] crate's Carlson symmetric integrals. Every
//! function here takes the *complements* (`1 − m`, `1 − n`) as arguments
//! instead of forming them internally: near the edges of the swinging
//! spring's domain those complements are tiny and are known accurately from
//! identities of the cubic, while `1 − m` formed from a rounded `m` would
//! lose most of its digits. Accuracy is therefore that of `ellip`'s Carlson
//! routines (a few ε) in the complements as given.

mod complete;
mod third_kind;

pub use complete::{complete_e, complete_k};
pub use third_kind::{lambda_pi_carlson, lambda_pi_heuman};

/// A Carlson integral was called outside its domain.
///
/// The solver only calls these functions with arguments it has proven to be
/// in range, so this error signals a bug, never bad user input.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("elliptic integral outside its domain: {0}")]
pub struct EllipticError(pub &'static str);

impl From<ellip::StrErr> for EllipticError {
    fn from(message: ellip::StrErr) -> Self {
        EllipticError(message)
    }
}
