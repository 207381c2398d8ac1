//! Request and response types shared by several resources, with their OpenAPI
//! schemas, and their conversion into validated solver types.

pub mod physical;
pub mod regime;

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use crate::solver::spring::{PendulumParams, PendulumState};
use crate::solver::{Alpha, Amplitudes, Envelope, InvalidInput, Invariants, Scale};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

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

/// The body of `POST /envelope` and `POST /precession` as the service reads
/// it: the keys of every form of [`StateRequestForms`], each optional, so that
/// a body with none or two gets the service's own message. A form's key may
/// be left out but not sent as `null` (the schema has no `null` for it).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateRequest {
    #[serde(default, deserialize_with = "present")]
    pub invariants: Option<InvariantsDto>,
    #[serde(default, deserialize_with = "present")]
    pub amplitudes: Option<AmplitudesDto>,
    #[serde(default, deserialize_with = "present")]
    pub pendulum: Option<PendulumDto>,
    #[serde(default, deserialize_with = "present")]
    pub spring: Option<SpringDto>,
    #[serde(default)]
    pub alpha: Option<f64>,
}

/// A state in exactly one of its three forms, the spring of the first two
/// (optional), and the optional `α` of the optimal formula.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(untagged)]
#[schema(as = StateRequest)]
pub enum StateRequestForms {
    /// The state as invariants.
    Invariants(StateFromInvariants),
    /// The state as complex amplitudes.
    Amplitudes(StateFromAmplitudes),
    /// The state as the bob of a spring.
    Pendulum(StateFromPendulum),
}

/// A state given by its invariants.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"invariants": {"n": 1.0, "j": 0.3, "h": 0.05}}))]
pub struct StateFromInvariants {
    /// The state as invariants.
    pub invariants: InvariantsDto,
    /// The spring, for the answer's `physical` block (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring: Option<SpringDto>,
    /// `α ∈ [0, 1]` of (Optform) and of `Z0` in (Papprox); default 0.458.
    #[serde(default)]
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
}

/// A state given by its complex amplitudes (N, J, H are computed from them).
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"amplitudes": {"a": {"re": 0.6, "im": 0.0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}}))]
pub struct StateFromAmplitudes {
    /// The state as complex amplitudes.
    pub amplitudes: AmplitudesDto,
    /// The spring, for the answer's `physical` block (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring: Option<SpringDto>,
    /// `α ∈ [0, 1]` of (Optform) and of `Z0` in (Papprox); default 0.458.
    #[serde(default)]
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
}

/// A state given by the bob of a resonant spring (its amplitudes at `t = 0`,
/// ModSolA–C, give N, J, H); the answer has the `physical` block.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"pendulum": {"g": 9.81, "length": 1.0, "x": 0.05, "y": 0.0, "z": 0.03, "vx": 0.0, "vy": 0.1, "vz": 0.0}}))]
pub struct StateFromPendulum {
    /// The bob and its spring.
    pub pendulum: PendulumDto,
    /// `α ∈ [0, 1]` of (Optform) and of `Z0` in (Papprox); default 0.458.
    #[serde(default)]
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
}

/// A state and the spring it is on, when one is known: what `/envelope` and
/// `/precession` compute from.
#[derive(Debug, Clone, Copy)]
pub struct StateOnSpring {
    /// The invariants (given, or computed from amplitudes or a bob).
    pub invariants: Invariants,
    /// The resonant spring, with the JSON path of its input (for errors).
    pub spring: Option<(PendulumParams, &'static str)>,
}

impl StateOnSpring {
    /// The state on `spring` (named `field` in errors), which must be resonant:
    /// the envelope is the theory of the spring at exact 2:1 resonance.
    fn on(
        invariants: Invariants,
        spring: PendulumParams,
        field: &'static str,
    ) -> Result<Self, ApiError> {
        if !spring.is_resonant() {
            let at = if field.is_empty() {
                "omega_z".to_string()
            } else {
                format!("{field}.omega_z")
            };
            return Err(ApiError::new(
                ErrorCode::OutOfRange,
                "the envelope is the theory of the resonant spring, omega_z = 2√(g/length): leave omega_z out (a detuned spring runs the cubic and full models of /trajectory)",
            )
            .with_field(at));
        }
        Ok(StateOnSpring {
            invariants,
            spring: Some((spring, field)),
        })
    }
}

/// The invariants of a bob: its spring and position and velocity, validated,
/// then its amplitudes at `t = 0` (errors are `field` and the bob's own names).
fn bob_invariants(
    params: Result<PendulumParams, InvalidInput>,
    y0: [f64; 6],
    field: &'static str,
) -> Result<StateOnSpring, ApiError> {
    let bad = |e: InvalidInput| ApiError::invalid(field, e);
    let params = params.map_err(bad)?;
    let invariants = PendulumState::new(params, y0)
        .and_then(|bob| bob.amplitudes())
        .and_then(|amplitudes| amplitudes.invariants())
        .map_err(bad)?;
    StateOnSpring::on(invariants, params, field)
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

impl StateRequest {
    /// Validate into solver types.
    pub fn parse(&self) -> Result<(StateOnSpring, Alpha), ApiError> {
        let alpha = parse_alpha(self.alpha)?;
        let invariants = match (&self.invariants, &self.amplitudes, &self.pendulum) {
            (Some(i), None, None) => {
                Invariants::new(i.n, i.j, i.h).map_err(|e| ApiError::invalid("invariants", e))?
            }
            (None, Some(a), None) => Amplitudes::new(a.a.into(), a.b.into(), a.c.into())
                .and_then(|amps| amps.invariants())
                .map_err(|e| ApiError::invalid("amplitudes", e))?,
            (None, None, Some(p)) => {
                if self.spring.is_some() {
                    return Err(ApiError::new(
                        ErrorCode::InvalidState,
                        "`spring` is for an `invariants` or `amplitudes` state; a `pendulum` state has its own `g` and `length`",
                    )
                    .with_field("spring"));
                }
                let params = PendulumParams::new(p.g, p.length, p.omega_z);
                let y0 = [p.x, p.y, p.z, p.vx, p.vy, p.vz];
                return Ok((bob_invariants(params, y0, "pendulum")?, alpha));
            }
            (None, None, None) => {
                return Err(ApiError::new(
                    ErrorCode::InvalidState,
                    "a state is required: `invariants` {n, j, h}, `amplitudes` {a, b, c} or `pendulum` {g, length, x, y, z, vx, vy, vz}",
                ))
            }
            _ => {
                return Err(ApiError::new(
                    ErrorCode::InvalidState,
                    "give the state in exactly one form: `invariants`, `amplitudes` or `pendulum`",
                ))
            }
        };
        let state = match self.spring {
            None => StateOnSpring {
                invariants,
                spring: None,
            },
            Some(s) => {
                let spring = PendulumParams::new(s.g, s.length, s.omega_z)
                    .map_err(|e| ApiError::invalid("spring", e))?;
                StateOnSpring::on(invariants, spring, "spring")?
            }
        };
        Ok((state, alpha))
    }
}

/// Query form of a state: `?n=1&j=0.3&h=0.05[&g=9.81&length=1][&alpha=0.458]`,
/// or the bob `?g=9.81&length=1&x=0.05&y=0&z=0.03&vx=0&vy=0.1&vz=0`.
#[derive(Debug, Clone, Copy, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct StateQuery {
    /// `N`, in `[1e-100, 1e100]` (with `j`, `h`; not with the bob).
    #[param(example = 1.0)]
    #[param(minimum = 1e-100, maximum = 1e100)]
    pub n: Option<f64>,
    /// `J`, `|j| ≤ n`.
    #[param(example = 0.3)]
    pub j: Option<f64>,
    /// `H`, `|h| ≤ h_max(n, j)`.
    #[param(example = 0.05)]
    pub h: Option<f64>,
    /// The bob's position (with `y`, `z`, `vx`, `vy`, `vz`, `g`, `length`;
    /// not with `n`, `j`, `h`), from its equilibrium, z up.
    pub x: Option<f64>,
    /// See `x`.
    pub y: Option<f64>,
    /// See `x`.
    pub z: Option<f64>,
    /// The bob's velocity.
    pub vx: Option<f64>,
    /// See `vx`.
    pub vy: Option<f64>,
    /// See `vx`.
    pub vz: Option<f64>,
    /// Gravity, > 0 (SI: m/s²): the spring, required with the bob, optional
    /// with `n`, `j`, `h` (then with `length`; the answer gets `physical`).
    #[param(exclusive_minimum = 0.0)]
    pub g: Option<f64>,
    /// Equilibrium length ℓ > 0 of the spring (with `g`).
    #[param(exclusive_minimum = 0.0)]
    pub length: Option<f64>,
    /// `ω_Z`: the envelope needs the resonant spring, `2√(g/length)` (the
    /// default); any other value is refused.
    #[param(exclusive_minimum = 0.0)]
    pub omega_z: Option<f64>,
    /// `α ∈ [0, 1]`; default 0.458.
    #[param(example = 0.458)]
    #[param(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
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

/// A state given by query parameters, read but not yet validated: the
/// invariants (with a spring, when `g`, `length` are given) or the bob.
#[derive(Debug, Clone, Copy)]
pub enum QueryState {
    /// `n`, `j`, `h`, and the optional spring.
    Invariants(InvariantsDto, Option<SpringDto>),
    /// `x` … `vz` with `g`, `length` (and `omega_z`).
    Pendulum(PendulumDto),
}

impl QueryState {
    /// The state of a GET form from its parameters, `[n, j, h]`,
    /// `[x, y, z, vx, vy, vz]` and `[g, length, omega_z]`: exactly one form
    /// (422 `invalid_state` for both), each complete (400 `invalid_query`
    /// naming the first missing parameter).
    pub fn from_parameters(
        [n, j, h]: [Option<f64>; 3],
        [x, y, z, vx, vy, vz]: [Option<f64>; 6],
        [g, length, omega_z]: [Option<f64>; 3],
    ) -> Result<QueryState, ApiError> {
        let invariant = [("n", n), ("j", j), ("h", h)];
        let bob = [
            ("x", x),
            ("y", y),
            ("z", z),
            ("vx", vx),
            ("vy", vy),
            ("vz", vz),
        ];
        let given = |values: &[(&str, Option<f64>)]| values.iter().any(|(_, v)| v.is_some());
        if given(&bob) {
            if given(&invariant) {
                return Err(ApiError::new(
                    ErrorCode::InvalidState,
                    "give the state either as `n`, `j`, `h` or as the bob's `x`, `y`, `z`, `vx`, `vy`, `vz` with `g` and `length`, not both",
                ));
            }
            let [x, y, z, vx, vy, vz] = required(bob)?;
            let [g, length] = required([("g", g), ("length", length)])?;
            return Ok(QueryState::Pendulum(PendulumDto {
                g,
                length,
                x,
                y,
                z,
                vx,
                vy,
                vz,
                omega_z,
            }));
        }
        let [n, j, h] = required(invariant)?;
        let spring = match (g, length, omega_z) {
            (None, None, None) => None,
            (g, length, omega_z) => {
                let [g, length] = required([("g", g), ("length", length)])?;
                Some(SpringDto { g, length, omega_z })
            }
        };
        Ok(QueryState::Invariants(InvariantsDto { n, j, h }, spring))
    }
}

impl StateQuery {
    /// Validate into solver types (error fields are the parameter names).
    pub fn parse(&self) -> Result<(StateOnSpring, Alpha), ApiError> {
        let alpha = parse_alpha(self.alpha)?;
        let state = QueryState::from_parameters(
            [self.n, self.j, self.h],
            [self.x, self.y, self.z, self.vx, self.vy, self.vz],
            [self.g, self.length, self.omega_z],
        )?;
        let state = match state {
            QueryState::Pendulum(p) => {
                let params = PendulumParams::new(p.g, p.length, p.omega_z);
                bob_invariants(params, [p.x, p.y, p.z, p.vx, p.vy, p.vz], "")?
            }
            QueryState::Invariants(i, spring) => {
                let invariants = Invariants::new(i.n, i.j, i.h).map_err(ApiError::from)?;
                match spring {
                    None => StateOnSpring {
                        invariants,
                        spring: None,
                    },
                    Some(s) => {
                        let spring = PendulumParams::new(s.g, s.length, s.omega_z)
                            .map_err(ApiError::from)?;
                        StateOnSpring::on(invariants, spring, "")?
                    }
                }
            }
        };
        Ok((state, alpha))
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every alternative of the schema reads as the body the service parses.
    #[test]
    fn every_alternative_reads_as_the_request_the_service_parses() {
        let c = |re, im| ComplexDto { re, im };
        let bodies = [
            StateRequestForms::Invariants(StateFromInvariants {
                invariants: InvariantsDto {
                    n: 1.0,
                    j: 0.3,
                    h: 0.05,
                },
                spring: None,
                alpha: Some(0.5),
            }),
            StateRequestForms::Invariants(StateFromInvariants {
                invariants: InvariantsDto {
                    n: 1e-4,
                    j: 3e-5,
                    h: 0.0,
                },
                spring: Some(SpringDto {
                    g: 9.81,
                    length: 1.0,
                    omega_z: None,
                }),
                alpha: None,
            }),
            StateRequestForms::Amplitudes(StateFromAmplitudes {
                amplitudes: AmplitudesDto {
                    a: c(0.6, 0.0),
                    b: c(0.3, 0.1),
                    c: c(0.2, -0.1),
                },
                spring: None,
                alpha: None,
            }),
            StateRequestForms::Pendulum(StateFromPendulum {
                pendulum: PendulumDto {
                    g: 9.81,
                    length: 1.0,
                    x: 0.05,
                    y: 0.0,
                    z: 0.03,
                    vx: 0.0,
                    vy: 0.1,
                    vz: 0.0,
                    omega_z: None,
                },
                alpha: None,
            }),
        ];
        for body in bodies {
            let json = serde_json::to_string(&body).expect("serialisable");
            let read: StateRequest =
                serde_json::from_str(&json).unwrap_or_else(|e| panic!("{json}: {e}"));
            assert!(read.parse().is_ok(), "{json}");
        }
    }
}
