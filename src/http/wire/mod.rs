//! Request and response types shared by several resources, with their OpenAPI
//! schemas, and their conversion into validated solver types.

pub mod physical;
pub mod regime;
pub mod state;

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use crate::solver::spring::PendulumState;
use crate::solver::{Alpha, Amplitudes, Envelope, Invariants, Scale};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// A complex number.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"re": 0.6, "im": 0.0}))]
pub struct ComplexDto {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl From<ComplexDto> for Complex64 {
    fn from(c: ComplexDto) -> Self {
        Complex64::new(c.re, c.im)
    }
}

/// The invariants of the three-wave equations.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"n": 1.0, "j": 0.3, "h": 0.05}))]
pub struct InvariantsDto {
    /// `N = |A|²+|B|²+2|C|²`, in `[1e-100, 1e100]`.
    #[schema(minimum = 1e-100, maximum = 1e100)]
    pub n: f64,
    /// `J = |A|²−|B|²` (angular momentum), `|j| ≤ n`.
    pub j: f64,
    /// `H = Re(A B C*)` (Hamiltonian), `|h| ≤ h_max(n, j)`.
    pub h: f64,
}

impl From<&Invariants> for InvariantsDto {
    fn from(i: &Invariants) -> Self {
        InvariantsDto {
            n: i.n(),
            j: i.j(),
            h: i.h(),
        }
    }
}

/// The three-wave amplitudes `A`, `B`, `C` (eqs. TWEa–TWEc).
#[derive(Debug, Clone, Copy, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"a": {"re": 0.6, "im": 0.0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}))]
pub struct AmplitudesDto {
    /// `A = κ(a + i b)/2` of the pendulum's horizontal amplitudes.
    pub a: ComplexDto,
    /// `B = κ(a − i b)/2`.
    pub b: ComplexDto,
    /// `C = κ c` of the vertical amplitude.
    pub c: ComplexDto,
}

impl From<&Amplitudes> for AmplitudesDto {
    fn from(a: &Amplitudes) -> Self {
        let c = |z: Complex64| ComplexDto { re: z.re, im: z.im };
        AmplitudesDto {
            a: c(a.a()),
            b: c(a.b()),
            c: c(a.c()),
        }
    }
}

/// The physical bob: parameters and initial position and velocity.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"g": 9.81, "length": 1.0, "x": 0.01, "y": 0.0, "z": 0.02, "vx": 0.0, "vy": 0.005, "vz": 0.0}))]
pub struct PendulumDto {
    /// Gravity, > 0 (SI: m/s²; any consistent units work).
    #[schema(exclusive_minimum = 0.0)]
    pub g: f64,
    /// Equilibrium length ℓ, > 0.
    #[schema(exclusive_minimum = 0.0)]
    pub length: f64,
    /// Position relative to the equilibrium of the bob (pivot at (0, 0, ℓ), z up).
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// See `x`.
    pub z: f64,
    /// Velocity.
    pub vx: f64,
    /// See `vx`.
    pub vy: f64,
    /// See `vx`.
    pub vz: f64,
    /// Elastic frequency ω_Z, to detune the cubic and full models (default
    /// 2√(g/ℓ), exact resonance; left out of answers at resonance). It must
    /// exceed ω_R = √(g/ℓ), so that the unstretched length is positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(exclusive_minimum = 0.0)]
    pub omega_z: Option<f64>,
}

impl From<&PendulumState> for PendulumDto {
    /// The bob as the API writes it (`omega_z` only when detuned).
    fn from(bob: &PendulumState) -> Self {
        let p = &bob.params();
        let y = &bob.y0();
        PendulumDto {
            g: p.g(),
            length: p.length(),
            x: y[0],
            y: y[1],
            z: y[2],
            vx: y[3],
            vy: y[4],
            vz: y[5],
            omega_z: (!p.is_resonant()).then_some(p.omega_z()),
        }
    }
}

/// A spring: gravity, equilibrium length, and (to detune it) `omega_z`. Given with a state
/// of invariants or amplitudes, the bob is placed where those amplitudes put
/// it (ModSolA–C): amplitudes are in units of `κ` × length, with
/// `κ = 3√g / (4 ℓ^{3/2})`, and times in the units of `g`.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SpringDto {
    /// Gravity (> 0), e.g. 9.81 m/s².
    #[schema(exclusive_minimum = 0.0)]
    pub g: f64,
    /// Length ℓ of the stretched spring at rest (> 0), e.g. 1 m.
    #[schema(exclusive_minimum = 0.0)]
    pub length: f64,
    /// Elastic frequency ω_Z (default 2√(g/ℓ), exact resonance); it must
    /// exceed ω_R = √(g/ℓ). Detuned springs run only the cubic and full models.
    #[serde(default)]
    #[schema(exclusive_minimum = 0.0)]
    pub omega_z: Option<f64>,
}

/// Deserialize a key of one form of an "exactly one of" body: absent is
/// `None` (with `#[serde(default)]`), `null` is refused like any other value
/// of the wrong type, as the schema's alternatives say.
pub fn present<'de, D, T>(deserializer: D) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    T::deserialize(deserializer).map(Some)
}

/// 400 `invalid_query`: the parameter `name` is required.
pub fn missing(name: &'static str) -> ApiError {
    ApiError::new(ErrorCode::InvalidQuery, format!("missing field `{name}`")).with_field(name)
}

/// Every value of `values`, or the name of the first missing one.
pub fn required<const K: usize>(
    values: [(&'static str, Option<f64>); K],
) -> Result<[f64; K], ApiError> {
    let mut out = [0.0; K];
    for (slot, (name, value)) in out.iter_mut().zip(values) {
        *slot = value.ok_or_else(|| missing(name))?;
    }
    Ok(out)
}

/// The optional `alpha` of a request: absent is the paper's 0.458. The one
/// parser of `alpha` for every resource (errors name `alpha`).
pub fn parse_alpha(alpha: Option<f64>) -> Result<Alpha, ApiError> {
    alpha
        .map(Alpha::new)
        .transpose()
        .map(Option::unwrap_or_default)
        .map_err(ApiError::from)
}

/// The optional scale `n` of a request (absent: `N = 1`; errors name `n`).
pub fn parse_scale(n: Option<f64>) -> Result<Scale, ApiError> {
    n.map_or(Ok(Scale::ONE), Scale::new).map_err(ApiError::from)
}

/// A complex number in an answer: [`ComplexDto`]'s keys, open to new ones
/// (requests are strict, answers may gain fields).
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
pub struct ComplexOut {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// Three-wave amplitudes in an answer: [`AmplitudesDto`]'s keys, open to
/// new ones.
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
pub struct AmplitudesOut {
    /// `A = κ(a + i b)/2`.
    pub a: ComplexOut,
    /// `B = κ(a − i b)/2`.
    pub b: ComplexOut,
    /// `C = κ c`.
    pub c: ComplexOut,
}

impl From<&Amplitudes> for AmplitudesOut {
    fn from(a: &Amplitudes) -> Self {
        let c = |z: Complex64| ComplexOut { re: z.re, im: z.im };
        AmplitudesOut {
            a: c(a.a()),
            b: c(a.b()),
            c: c(a.c()),
        }
    }
}

/// The bob in an answer: [`PendulumDto`]'s keys, open to new ones.
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
pub struct PendulumOut {
    /// Gravity.
    pub g: f64,
    /// Equilibrium length ℓ.
    pub length: f64,
    /// Position relative to the equilibrium of the bob (pivot at (0, 0, ℓ), z up).
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// See `x`.
    pub z: f64,
    /// Velocity.
    pub vx: f64,
    /// See `vx`.
    pub vy: f64,
    /// See `vx`.
    pub vz: f64,
    /// Elastic frequency ω_Z, only when detuned.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega_z: Option<f64>,
}

impl From<&PendulumState> for PendulumOut {
    fn from(bob: &PendulumState) -> Self {
        let d = PendulumDto::from(bob);
        PendulumOut {
            g: d.g,
            length: d.length,
            x: d.x,
            y: d.y,
            z: d.z,
            vx: d.vx,
            vy: d.vy,
            vz: d.vz,
            omega_z: d.omega_z,
        }
    }
}

/// The invariants `N`, `J`, `H` in an answer: [`InvariantsDto`]'s keys,
/// open to new ones.
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
pub struct InvariantsNjhOut {
    /// `N`.
    pub n: f64,
    /// `J`.
    pub j: f64,
    /// `H`.
    pub h: f64,
}

impl From<&Invariants> for InvariantsNjhOut {
    fn from(i: &Invariants) -> Self {
        InvariantsNjhOut {
            n: i.n(),
            j: i.j(),
            h: i.h(),
        }
    }
}

/// The invariants of the state as the service used them.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct InvariantsOut {
    /// `N`.
    pub n: f64,
    /// `J`.
    pub j: f64,
    /// `H`.
    pub h: f64,
    /// Manley–Rowe `N+ = (N+J)/2`.
    pub n_plus: f64,
    /// Manley–Rowe `N− = (N−J)/2`.
    pub n_minus: f64,
    /// `h_max(n, j) = √Φ0(Z_max)`, the edge of the accessible domain.
    pub h_max: f64,
}

impl From<&Envelope> for InvariantsOut {
    fn from(env: &Envelope) -> Self {
        let i = env.invariants;
        InvariantsOut {
            n: i.n(),
            j: i.j(),
            h: i.h(),
            n_plus: i.n_plus(),
            n_minus: i.n_minus(),
            h_max: env.h_max,
        }
    }
}
