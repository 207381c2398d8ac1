//! Special functions with no knowledge of springs.
//!
//! Thin wrappers over the [`ellip`] crate's Carlson symmetric integrals, and
//! the few functions no maintained crate offers, written here: Jacobi's
//! `sn, cn, dn, am` ([`JacobiElliptic`]), theta functions of complex argument
//! ([`Theta`]), Jacobi's zeta of complex argument ([`jacobi_zeta`]) and the
//! Weierstrass functions ([`Weierstrass`]).
//!
//! Each wrapper over `ellip` takes the *complements* (`1 − m`, `1 − n`) as
//! arguments instead of forming them internally: near the edges of the swinging
//! spring's domain those complements are tiny and are known accurately from
//! identities of the cubic, while `1 − m` formed from a rounded `m` would
//! lose most of its digits. Accuracy is therefore that of `ellip`'s Carlson
//! and Bulirsch routines in the complements as given.
//!
//! Each public function's `# Accuracy` states its worst error measured
//! against the committed mpmath tables (`tests/data/*.csv`) by the tests in
//! `tests/elliptic/` and `tests/solver/`, and the bound those tests assert.

mod complete;
pub mod double_double;
pub(crate) mod gauss;
mod incomplete;
mod jacobi;
mod jacobi_complementary;
mod jacobi_zeta;
mod theta;
mod third_kind;
mod weierstrass;

pub use complete::{complete_e, complete_k};
pub use gauss::complete_k_and_lambda_pi;
pub use incomplete::incomplete_f;
pub use jacobi::{JacobiElliptic, JacobiValues};
pub use jacobi_zeta::jacobi_zeta;
pub use theta::Theta;
pub use third_kind::{
    lambda_pi, lambda_pi_bulirsch, lambda_pi_carlson, lambda_pi_heuman, BULIRSCH_MIN_MC,
};
pub use weierstrass::Weierstrass;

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
