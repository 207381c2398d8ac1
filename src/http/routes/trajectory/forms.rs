//! The OpenAPI schema of a trajectory request: each "exactly one of" rule as
//! a `oneOf` of complete alternatives, so that a schema-valid body has exactly
//! one form of the state and exactly one form of the sample times.
//!
//! These types describe the body; the service reads it as
//! [`TrajectoryBody`](crate::http::routes::trajectory::TrajectoryBody), whose
//! optional keys let a body with no form, or a mix, get the service's own
//! message. The tests below check that every alternative reads as that type.
//! Rules a schema cannot state are in the descriptions: `spring` only with an
//! `invariants` or `amplitudes` state, `|j| ≤ n`, the cost limit.

use crate::http::wire::{AmplitudesDto, InvariantsDto};
use crate::http::wire::{PendulumDto, SpringDto};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Which equations.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, ToSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ModelDto {
    /// The three-wave envelope equations (default).
    ThreeWave,
    /// The cubic-order Lagrangian (Lag-3D); needs a pendulum state.
    Cubic,
    /// The exact elastic pendulum in 3-D; needs a pendulum state.
    Full,
}

/// How they are solved.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, ToSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MethodDto {
    /// Closed form (three-wave only; its default).
    Analytic,
    /// DOP853, rtol = atol = 1e-12 (the cubic and full models' default).
    Numerical,
}

/// The initial state at `t = 0`, in exactly one of three forms.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(untagged)]
#[schema(as = TrajectoryStateDto)]
#[allow(
    dead_code,
    reason = "the document's twin of the body: utoipa reads its shape, the body is read by its own parser"
)]
pub enum TrajectoryStateSchema {
    /// By invariants.
    Invariants(InitialInvariants),
    /// By three-wave amplitudes.
    Amplitudes(InitialAmplitudes),
    /// By the physical bob.
    Pendulum(InitialPendulum),
}

/// Invariants: the paper's initial condition is used (`|C(0)|² = C2²`, real phases).
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct InitialInvariants {
    /// The invariants.
    pub invariants: InvariantsDto,
}

/// Three-wave amplitudes.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct InitialAmplitudes {
    /// The amplitudes.
    pub amplitudes: AmplitudesDto,
}

/// The physical bob (not with `spring`: it has its own `g` and `length`).
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct InitialPendulum {
    /// The bob.
    pub pendulum: PendulumDto,
}

/// A trajectory request: an initial state, a model and method, and the
/// sample times in exactly one of three forms. The predicted cost is limited
/// by the service; over the limit is a 422 `out_of_range` refused up front.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(untagged)]
#[schema(as = TrajectoryRequestDto)]
#[allow(
    dead_code,
    reason = "the document's twin of the body: utoipa reads its shape, the body is read by its own parser"
)]
pub enum TrajectoryBodySchema {
    /// At explicit times.
    AtTimes(TrajectoryAtTimes),
    /// Uniformly on `[t_start, t_end]`.
    UntilTime(TrajectoryUntilTime),
    /// Uniformly over a number of pulsation periods from `t_start`.
    OverPeriods(TrajectoryOverPeriods),
}

/// Samples at explicit times.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryAtTimes {
    /// Initial state.
    pub state: TrajectoryStateSchema,
    /// Model; default `three_wave`.
    #[serde(default)]
    pub model: Option<ModelDto>,
    /// Method; default `analytic` for `three_wave`, `numerical` otherwise.
    #[serde(default)]
    pub method: Option<MethodDto>,
    /// A spring for an `invariants` or `amplitudes` state.
    #[serde(default)]
    pub spring: Option<SpringDto>,
    /// Sample times (≥ 0, strictly ascending; at most the sample limit,
    /// 100 000 by default); the state given is the state at `t = 0`.
    #[schema(min_items = 1, max_items = 100000)]
    pub times: Vec<f64>,
}

/// `samples` uniform samples on `[t_start, t_end]`, both ends included.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryUntilTime {
    /// Initial state.
    pub state: TrajectoryStateSchema,
    /// Model; default `three_wave`.
    #[serde(default)]
    pub model: Option<ModelDto>,
    /// Method; default `analytic` for `three_wave`, `numerical` otherwise.
    #[serde(default)]
    pub method: Option<MethodDto>,
    /// A spring for an `invariants` or `amplitudes` state.
    #[serde(default)]
    pub spring: Option<SpringDto>,
    /// End of the window (`> t_start` when `samples > 1`).
    #[schema(minimum = 0.0)]
    pub t_end: f64,
    /// Start of the window (≥ 0, default 0): the state given is the state at
    /// `t = 0` whatever the window, so consecutive windows continue one motion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 0.0, nullable = false)]
    pub t_start: Option<f64>,
    /// Number of samples (1 to the sample limit, 100 000 by default).
    #[schema(minimum = 1, maximum = 100000)]
    pub samples: u64,
}

/// `samples` uniform samples over `periods` pulsation periods from `t_start`.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryOverPeriods {
    /// Initial state.
    pub state: TrajectoryStateSchema,
    /// Model; default `three_wave`.
    #[serde(default)]
    pub model: Option<ModelDto>,
    /// Method; default `analytic` for `three_wave`, `numerical` otherwise.
    #[serde(default)]
    pub method: Option<MethodDto>,
    /// A spring for an `invariants` or `amplitudes` state.
    #[serde(default)]
    pub spring: Option<SpringDto>,
    /// Length of the window in pulsation periods (of the envelope; the
    /// pendular period for a state without pulsation).
    #[schema(exclusive_minimum = 0.0)]
    pub periods: f64,
    /// Start of the window, a time (≥ 0, default 0): the state given is the
    /// state at `t = 0` whatever the window.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 0.0, nullable = false)]
    pub t_start: Option<f64>,
    /// Number of samples (1 to the sample limit, 100 000 by default).
    #[schema(minimum = 1, maximum = 100000)]
    pub samples: u64,
}
