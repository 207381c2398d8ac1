//! The state of a request in exactly one of its three forms — invariants,
//! amplitudes, or the bob of a spring — and THE one parser of it
//! ([`StateKeys::parse`]): `POST /envelope`, `POST /precession` and
//! `POST /trajectory` read their bodies with it, and every GET form builds the
//! body its query stands for and reads it with the same parser (errors then
//! name the query's parameters, [`ApiError::named_by_query_parameter`]).

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use crate::http::wire::{
    parse_alpha, present, required, AmplitudesDto, InvariantsDto, PendulumDto, SpringDto,
};
use crate::solver::spring::{PendulumParams, PendulumState};
use crate::solver::{Alpha, Amplitudes, InvalidInput, Invariants};
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

/// The keys of the three forms of a state as a request gives them, read but
/// not yet validated: exactly one must be there.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateKeys {
    /// `n`, `j`, `h`.
    #[serde(default, deserialize_with = "present")]
    pub invariants: Option<InvariantsDto>,
    /// `a`, `b`, `c`.
    #[serde(default, deserialize_with = "present")]
    pub amplitudes: Option<AmplitudesDto>,
    /// The bob and its spring.
    #[serde(default, deserialize_with = "present")]
    pub pendulum: Option<PendulumDto>,
}

/// A validated state, in the form it was given.
#[derive(Debug, Clone, Copy)]
pub enum GivenState {
    /// By its invariants.
    Invariants(Invariants),
    /// By its three-wave amplitudes.
    Amplitudes(Amplitudes),
    /// By the bob of a spring (its own `g`, `length`, `omega_z`).
    Pendulum(PendulumState),
}

/// A validated state and the spring given beside it (for an `invariants` or
/// `amplitudes` state; a `pendulum` brings its own).
#[derive(Debug, Clone, Copy)]
pub struct ParsedState {
    /// The state.
    pub state: GivenState,
    /// The separate `spring`, validated (any `omega_z` above `√(g/ℓ)`).
    pub spring: Option<PendulumParams>,
}

/// The JSON path of `key` in a body whose state keys are inside `within`
/// (`state` in `/trajectory`) or at the top (`None`).
fn path(within: Option<&'static str>, key: &'static str) -> String {
    match within {
        Some(object) => format!("{object}.{key}"),
        None => key.to_owned(),
    }
}

impl StateKeys {
    /// THE state parser: exactly one form, each validated (422 naming the
    /// invalid input by its JSON path), and `spring` only beside an
    /// `invariants` or `amplitudes` state. `within` is the object the keys
    /// are in (`Some("state")`), or `None` at the top of the body.
    pub fn parse(
        &self,
        spring: Option<SpringDto>,
        within: Option<&'static str>,
    ) -> Result<ParsedState, ApiError> {
        let at = |key| path(within, key);
        let one_form = |message: &'static str| {
            let error = ApiError::new(ErrorCode::InvalidState, message);
            match within {
                Some(object) => error.with_field(object),
                None => error,
            }
        };
        let state = match (&self.invariants, &self.amplitudes, &self.pendulum) {
            (Some(i), None, None) => GivenState::Invariants(
                Invariants::new(i.n, i.j, i.h).map_err(|e| ApiError::invalid(&at("invariants"), e))?,
            ),
            (None, Some(a), None) => GivenState::Amplitudes(
                Amplitudes::new(a.a.into(), a.b.into(), a.c.into())
                    .map_err(|e| ApiError::invalid(&at("amplitudes"), e))?,
            ),
            (None, None, Some(p)) => {
                if spring.is_some() {
                    return Err(ApiError::new(
                        ErrorCode::InvalidState,
                        "`spring` is for an `invariants` or `amplitudes` state; a `pendulum` state has its own `g` and `length`",
                    )
                    .with_field("spring"));
                }
                let bad = |e: InvalidInput| ApiError::invalid(&at("pendulum"), e);
                let params = PendulumParams::new(p.g, p.length, p.omega_z).map_err(bad)?;
                GivenState::Pendulum(
                    PendulumState::new(params, [p.x, p.y, p.z, p.vx, p.vy, p.vz]).map_err(bad)?,
                )
            }
            (None, None, None) => return Err(one_form(
                "a state is required: `invariants` {n, j, h}, `amplitudes` {a, b, c} or `pendulum` {g, length, x, y, z, vx, vy, vz}",
            )),
            _ => return Err(one_form(
                "give the state in exactly one form: `invariants`, `amplitudes` or `pendulum`",
            )),
        };
        let spring = spring
            .map(|s| PendulumParams::new(s.g, s.length, s.omega_z))
            .transpose()
            .map_err(|e| ApiError::invalid("spring", e))?;
        Ok(ParsedState { state, spring })
    }
}

/// The body of `POST /envelope` and `POST /precession` as the service reads
/// it: the keys of every form of [`StateBodySchema`], each optional, so that
/// a body with none or two gets the service's own message. A form's key may
/// be left out but not sent as `null` (the schema has no `null` for it);
/// `spring` and `alpha` may be `null`, as the schema says.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateBody {
    #[serde(default, deserialize_with = "present")]
    pub invariants: Option<InvariantsDto>,
    #[serde(default, deserialize_with = "present")]
    pub amplitudes: Option<AmplitudesDto>,
    #[serde(default, deserialize_with = "present")]
    pub pendulum: Option<PendulumDto>,
    #[serde(default)]
    pub spring: Option<SpringDto>,
    #[serde(default)]
    pub alpha: Option<f64>,
}

/// A state in exactly one of its three forms, the spring of the first two
/// (optional), and the optional `α` of the optimal formula.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(untagged)]
#[schema(as = StateRequest)]
#[allow(
    dead_code,
    reason = "the document's twin of the body: utoipa reads its shape, the body is read by its own parser"
)]
pub enum StateBodySchema {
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
    /// The invariants of a parsed state and its spring, which must be
    /// resonant: the envelope is the theory of the spring at exact 2:1
    /// resonance (422 `out_of_range` naming its `omega_z` otherwise).
    pub fn new(parsed: ParsedState) -> Result<Self, ApiError> {
        let (invariants, spring) = match parsed.state {
            GivenState::Invariants(invariants) => {
                (invariants, parsed.spring.map(|s| (s, "spring")))
            }
            GivenState::Amplitudes(amplitudes) => (
                amplitudes
                    .invariants()
                    .map_err(|e| ApiError::invalid("amplitudes", e))?,
                parsed.spring.map(|s| (s, "spring")),
            ),
            GivenState::Pendulum(bob) => (
                bob.amplitudes()
                    .and_then(|amplitudes| amplitudes.invariants())
                    .map_err(|e| ApiError::invalid("pendulum", e))?,
                Some((bob.params(), "pendulum")),
            ),
        };
        if let Some((spring, field)) = spring {
            if !spring.is_resonant() {
                return Err(ApiError::new(
                    ErrorCode::OutOfRange,
                    "the envelope is the theory of the resonant spring, omega_z = 2√(g/length): leave omega_z out (a detuned spring runs the cubic and full models of /trajectory)",
                )
                .with_field(format!("{field}.omega_z")));
            }
        }
        Ok(StateOnSpring { invariants, spring })
    }
}

impl StateBody {
    /// Validate into solver types (errors name the body's keys).
    pub fn parse(&self) -> Result<(StateOnSpring, Alpha), ApiError> {
        let alpha = parse_alpha(self.alpha)?;
        let keys = StateKeys {
            invariants: self.invariants,
            amplitudes: self.amplitudes,
            pendulum: self.pendulum,
        };
        let state = StateOnSpring::new(keys.parse(self.spring, None)?)?;
        Ok((state, alpha))
    }
}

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

/// The state keys and the spring a GET form's parameters stand for, read but
/// not yet validated. Parameters `[n, j, h]`, `[x, y, z, vx, vy, vz]` and
/// `[g, length, omega_z]`: exactly one form (422 `invalid_state` for both),
/// each complete (400 `invalid_query` naming the first missing parameter);
/// `g`, `length` (and `omega_z`) are the bob's spring with `x` … `vz`, the
/// separate `spring` with `n`, `j`, `h`.
pub fn state_of_parameters(
    [n, j, h]: [Option<f64>; 3],
    [x, y, z, vx, vy, vz]: [Option<f64>; 6],
    [g, length, omega_z]: [Option<f64>; 3],
) -> Result<(StateKeys, Option<SpringDto>), ApiError> {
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
        let pendulum = PendulumDto {
            g,
            length,
            x,
            y,
            z,
            vx,
            vy,
            vz,
            omega_z,
        };
        let keys = StateKeys {
            pendulum: Some(pendulum),
            ..StateKeys::default()
        };
        return Ok((keys, None));
    }
    let [n, j, h] = required(invariant)?;
    let spring = match (g, length, omega_z) {
        (None, None, None) => None,
        (g, length, omega_z) => {
            let [g, length] = required([("g", g), ("length", length)])?;
            Some(SpringDto { g, length, omega_z })
        }
    };
    let keys = StateKeys {
        invariants: Some(InvariantsDto { n, j, h }),
        ..StateKeys::default()
    };
    Ok((keys, spring))
}

impl StateQuery {
    /// The `POST /envelope` (`/precession`) body this query stands for.
    pub fn body(&self) -> Result<StateBody, ApiError> {
        let (keys, spring) = state_of_parameters(
            [self.n, self.j, self.h],
            [self.x, self.y, self.z, self.vx, self.vy, self.vz],
            [self.g, self.length, self.omega_z],
        )?;
        Ok(StateBody {
            invariants: keys.invariants,
            amplitudes: keys.amplitudes,
            pendulum: keys.pendulum,
            spring,
            alpha: self.alpha,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::http::wire::ComplexDto;

    /// Every alternative of the schema reads as the body the service parses.
    #[test]
    fn every_alternative_reads_as_the_request_the_service_parses() {
        let c = |re, im| ComplexDto { re, im };
        let bodies = [
            StateBodySchema::Invariants(StateFromInvariants {
                invariants: InvariantsDto {
                    n: 1.0,
                    j: 0.3,
                    h: 0.05,
                },
                spring: None,
                alpha: Some(0.5),
            }),
            StateBodySchema::Invariants(StateFromInvariants {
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
            StateBodySchema::Amplitudes(StateFromAmplitudes {
                amplitudes: AmplitudesDto {
                    a: c(0.6, 0.0),
                    b: c(0.3, 0.1),
                    c: c(0.2, -0.1),
                },
                spring: None,
                alpha: None,
            }),
            StateBodySchema::Pendulum(StateFromPendulum {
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
            let read: StateBody =
                serde_json::from_str(&json).unwrap_or_else(|e| panic!("{json}: {e}"));
            assert!(read.parse().is_ok(), "{json}");
        }
    }
}
