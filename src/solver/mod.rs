//! The mathematics of Lynch & Houghton, *Pulsation and precession of the
//! resonant swinging spring*: validated states, the cubic's roots, the
//! envelope and the precession angle. Pure functions, no HTTP.

pub mod alpha;
pub mod batch;
pub mod cubic;
pub mod envelope;
pub mod error;
pub mod figures;
pub mod hypot;
pub mod inverse;
pub mod lanes;
pub mod map;
pub mod physical;
pub mod precession;
pub mod regime;
pub mod spring;
pub mod state;
pub mod tol;
pub mod trajectory;

pub use alpha::Alpha;
pub use envelope::Envelope;
pub use error::{InvalidInput, InvalidKind, SolverError};
pub use precession::{Approximations, ExactForms, FormValue};
pub use regime::Regime;
pub use state::{h_max, Amplitudes, Invariants, Scale};
