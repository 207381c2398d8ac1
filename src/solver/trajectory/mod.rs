//! Time series of the three-wave amplitudes and of the pendulum bob, by the
//! analytic solution, by DOP853, or from the cubic and exact equations of motion.

pub mod analytic;
mod limits;
pub mod numerical;
pub mod pendulum;
mod times;

pub use limits::{predicted_seconds, Limits};
pub use times::TimeSpec;

use crate::solver::error::{InvalidInput, InvalidKind, SolverError};
use crate::solver::spring::{PendulumParams, PendulumState, PhaseState};
use crate::solver::state::{Amplitudes, Invariants};
use crate::solver::{Alpha, Envelope};
use analytic::AnalyticThreeWave;
use num_complex::Complex64;
use numerical::integrate_sampled;
use pendulum::{lz, CubicModel, FullModel, ThreeWaveModel};
use std::f64::consts::PI;

/// Which equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// The three-wave envelope equations (TWEa)–(TWEc).
    ThreeWave,
    /// The cubic-order Lagrangian (Lag-3D).
    Cubic,
    /// The exact elastic pendulum in 3-D.
    Full,
}

/// How they are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The closed-form solution (three-wave model only).
    Analytic,
    /// DOP853 at rtol = atol = 1e-12.
    Numerical,
}

/// The initial state.
#[derive(Debug, Clone, PartialEq)]
pub enum InitialState {
    /// Three-wave amplitudes.
    Amplitudes(Amplitudes),
    /// Invariants, started from the amplitudes of [`amplitudes_at_turning_point`];
    /// the envelope is reported for the invariants exactly as given.
    Invariants(Invariants),
    /// The physical bob.
    Pendulum(PendulumState),
}

/// DOP853 intervals are cut at multiples of this many periods (pulsation
/// periods for the three-wave equations, pendular periods `2π/ω_R` for the
/// cubic and full models): a few hundred steps each, so the steps held per
/// interval stay few and far below the integrator's step limit.
const CHUNK_PULSATION_PERIODS: f64 = 4.0;
const CHUNK_PENDULAR_PERIODS: f64 = 16.0;

/// The columns of a trajectory, one entry per sample time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Times.
    pub t: Vec<f64>,
    /// `A`, `B`, `C`.
    pub a: Vec<Complex64>,
    /// See `a`.
    pub b: Vec<Complex64>,
    /// See `a`.
    pub c: Vec<Complex64>,
    /// Unwrapped azimuth `φ = ½(arg A − arg B)` of the osculating ellipse.
    pub phi: Vec<f64>,
    /// The bob's columns, when there is a bob.
    pub physical: Option<BobSeries>,
}

impl Series {
    /// An empty series with room for `samples` samples.
    pub fn with_capacity(samples: usize) -> Series {
        Series {
            t: Vec::with_capacity(samples),
            a: Vec::with_capacity(samples),
            b: Vec::with_capacity(samples),
            c: Vec::with_capacity(samples),
            phi: Vec::with_capacity(samples),
            physical: None,
        }
    }
}

/// The bob's columns of a series: its position and velocity, energy and
/// `L_z` at each sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BobSeries {
    /// `(x, y, z, vx, vy, vz)` per sample.
    pub states: Vec<PhaseState>,
    /// Energy per unit mass (of the model integrated; the cubic energy for a
    /// three-wave reconstruction).
    pub energy: Vec<f64>,
    /// `L_z` per unit mass.
    pub lz: Vec<f64>,
}

/// A computed trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Model used.
    pub model: Model,
    /// Method used.
    pub method: Method,
    /// The envelope of the initial three-wave state.
    pub envelope: Envelope,
    /// The samples.
    pub series: Series,
}

/// A trajectory request. Its parts are valid on their own; [`compute`]
/// checks how they combine (model and method, model and state) and the limits.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryRequest {
    /// Initial state.
    pub state: InitialState,
    /// Model.
    pub model: Model,
    /// Method; `None` for the model's default (analytic for three-wave,
    /// numerical otherwise).
    pub method: Option<Method>,
    /// Sample times.
    pub times: TimeSpec,
}

fn invalid(field: &'static str, message: String) -> SolverError {
    SolverError::Invalid(InvalidInput::new(field, InvalidKind::OutOfRange, message))
}

/// The amplitudes the paper uses for invariants given alone: `|C(0)|² = C2²`
/// (a turning point), `|A|²`, `|B|²` from the Manley–Rowe relations, real
/// phases, `C` signed by `H` (Sec. Numerics, "Control of the envelope").
pub fn amplitudes_at_turning_point(inv: &Invariants) -> Result<Amplitudes, SolverError> {
    let env = Envelope::new(inv, Alpha::default())?;
    let a = (inv.n_plus() - env.c2_sq).max(0.0).sqrt();
    let b = (inv.n_minus() - env.c2_sq).max(0.0).sqrt();
    let c = env.c2_sq.sqrt() * if inv.h() < 0.0 { -1.0 } else { 1.0 };
    Ok(Amplitudes::new(
        Complex64::new(a, 0.0),
        Complex64::new(b, 0.0),
        Complex64::new(c, 0.0),
    )?)
}

/// Compute a trajectory within `limits`: resolve the request into a plan,
/// admit it (limits and predicted cost, before any work), integrate, and add
/// the bob's columns.
///
/// Errors name the solver's inputs: `model`, `method`, `omega_z` (of the
/// bob), `times`, `t_end`, `periods` (whichever set the span), `samples`.
pub fn compute(request: &TrajectoryRequest, limits: &Limits) -> Result<Trajectory, SolverError> {
    let plan = Plan::resolve(request)?;
    limits::admit_samples(
        limits,
        request.times.sample_count(),
        request.times.count_field(),
    )?;
    let times = request.times.resolve(plan.envelope.period)?;
    let t_end = times.last().copied().unwrap_or(0.0);
    limits::admit(
        limits,
        (plan.model, plan.method),
        times.len(),
        (t_end, plan.span_unit()),
        request.times.span_field(),
    )?;
    let mut series = plan.integrate(&times)?;
    if let Some(params) = plan.reconstructed_bob {
        series.physical = Some(reconstruct_bob(&params, &series));
    }
    Ok(Trajectory {
        model: plan.model,
        method: plan.method,
        envelope: plan.envelope,
        series,
    })
}

/// What is integrated, and how.
#[derive(Debug, Clone, Copy)]
enum Integration {
    /// The closed-form three-wave solution from these amplitudes.
    Analytic(Amplitudes),
    /// DOP853 on the three-wave equations from these amplitudes.
    ThreeWave(Amplitudes),
    /// DOP853 on the cubic equations of motion of this bob.
    Cubic(PendulumState),
    /// DOP853 on the exact equations of motion of this bob.
    Full(PendulumState),
}

/// A request resolved into what to integrate, with the envelope of its
/// initial three-wave state.
#[derive(Debug, Clone)]
struct Plan {
    model: Model,
    method: Method,
    integration: Integration,
    /// The spring whose bob is reconstructed from a three-wave solution
    /// (ModSolA–C), when the state was a bob.
    reconstructed_bob: Option<PendulumParams>,
    envelope: Envelope,
}

impl Plan {
    fn resolve(request: &TrajectoryRequest) -> Result<Plan, SolverError> {
        let model = request.model;
        let method = match (model, request.method) {
            (Model::ThreeWave, m) => m.unwrap_or(Method::Analytic),
            (_, None | Some(Method::Numerical)) => Method::Numerical,
            (_, Some(Method::Analytic)) => return Err(invalid(
                "method",
                "the cubic and full models have no closed-form solution: use the numerical method"
                    .to_string(),
            )),
        };
        let (amplitudes, bob, given) = match &request.state {
            InitialState::Amplitudes(a) => (*a, None, None),
            InitialState::Invariants(i) => (amplitudes_at_turning_point(i)?, None, Some(*i)),
            InitialState::Pendulum(p) => (p.amplitudes()?, Some(*p), None),
        };
        let integration = match (model, method, bob) {
            (Model::ThreeWave, _, Some(p)) if !p.params().is_resonant() => {
                return Err(invalid(
                    "omega_z",
                    "the three-wave model assumes exact resonance ω_Z = 2ω_R: omega_z detunes only the cubic and full models".to_string(),
                ))
            }
            (Model::ThreeWave, Method::Analytic, _) => Integration::Analytic(amplitudes),
            (Model::ThreeWave, Method::Numerical, _) => Integration::ThreeWave(amplitudes),
            (Model::Cubic, _, Some(p)) => Integration::Cubic(p),
            (Model::Full, _, Some(p)) => Integration::Full(p),
            (Model::Cubic | Model::Full, _, None) => {
                return Err(invalid(
                    "model",
                    "the cubic and full models integrate the bob's equations of motion: they need the bob's state (or a spring for the amplitudes)".to_string(),
                ))
            }
        };
        let invariants = match given {
            Some(i) => i,
            None => amplitudes.invariants()?,
        };
        Ok(Plan {
            model,
            method,
            integration,
            reconstructed_bob: bob
                .filter(|_| model == Model::ThreeWave)
                .map(|p| p.params()),
            envelope: Envelope::new(&invariants, Alpha::default())?,
        })
    }

    /// The unit in which the span is limited: the pulsation period (the EP
    /// period at the homoclinic orbit) for the three-wave model, the pendular
    /// period `2π/ω_R` for the bob's equations.
    fn span_unit(&self) -> f64 {
        match self.integration {
            Integration::Analytic(_) | Integration::ThreeWave(_) => {
                reference_period(&self.envelope)
            }
            Integration::Cubic(p) | Integration::Full(p) => 2.0 * PI / p.params().omega_r(),
        }
    }

    fn integrate(&self, times: &[f64]) -> Result<Series, SolverError> {
        match self.integration {
            Integration::Analytic(a) => analytic_series(&a, times),
            Integration::ThreeWave(a) => {
                three_wave_series(&a, CHUNK_PULSATION_PERIODS * self.span_unit(), times)
            }
            Integration::Cubic(p) => bob_series(&CubicModel(p.params()), &p, Model::Cubic, times),
            Integration::Full(p) => bob_series(&FullModel(p.params()), &p, Model::Full, times),
        }
    }
}

/// Samples of the closed-form solution.
fn analytic_series(amplitudes: &Amplitudes, times: &[f64]) -> Result<Series, SolverError> {
    let solution = AnalyticThreeWave::new(amplitudes)?;
    let mut series = Series::with_capacity(times.len());
    for &t in times {
        let p = solution.at(t)?;
        series.t.push(t);
        series.a.push(p.a);
        series.b.push(p.b);
        series.c.push(p.c);
        series.phi.push(p.phi);
    }
    Ok(series)
}

/// Samples of DOP853 on the three-wave equations, in intervals of `chunk`.
fn three_wave_series(
    amplitudes: &Amplitudes,
    chunk: f64,
    times: &[f64],
) -> Result<Series, SolverError> {
    let y0 = PhaseState::from([
        amplitudes.a().re,
        amplitudes.a().im,
        amplitudes.b().re,
        amplitudes.b().im,
        amplitudes.c().re,
        amplitudes.c().im,
    ]);
    let mut swing_plane = ContinuousArg::default();
    let samples = integrate_sampled(&ThreeWaveModel, y0, 0.0, times, chunk, |_, y| {
        swing_plane.follow(Complex64::new(y[0], y[1]) * Complex64::new(y[2], -y[3]))
    })?;
    let mut series = Series::with_capacity(times.len());
    for (t, (y, psi)) in times.iter().zip(&samples) {
        series.t.push(*t);
        series.a.push(Complex64::new(y[0], y[1]));
        series.b.push(Complex64::new(y[2], y[3]));
        series.c.push(Complex64::new(y[4], y[5]));
        series.phi.push(0.5 * psi);
    }
    Ok(series)
}

/// Samples of DOP853 on the bob's equations of motion (`model`: cubic or
/// full), with the amplitudes demodulated from the bob and its energy of
/// that model.
fn bob_series<S>(
    system: &S,
    bob: &PendulumState,
    model: Model,
    times: &[f64],
) -> Result<Series, SolverError>
where
    S: ode_solvers::System<f64, PhaseState> + Clone,
{
    let params = bob.params();
    let chunk = CHUNK_PENDULAR_PERIODS * 2.0 * PI / params.omega_r();
    let mut swing_plane = ContinuousArg::default();
    let samples = integrate_sampled(system, bob.y0(), 0.0, times, chunk, |t, y| {
        let (a, b, _) = params.demodulate(y, t);
        swing_plane.follow(a * b.conj())
    })?;
    let mut series = Series::with_capacity(times.len());
    for (t, (y, psi)) in times.iter().zip(&samples) {
        let (a, b, c) = params.demodulate(y, *t);
        series.t.push(*t);
        series.a.push(a);
        series.b.push(b);
        series.c.push(c);
        series.phi.push(0.5 * psi);
    }
    let states: Vec<PhaseState> = samples.into_iter().map(|(y, _)| y).collect();
    let energy = states
        .iter()
        .map(|y| match model {
            Model::Cubic => params.energy_cubic(y),
            _ => params.energy_full(y),
        })
        .collect();
    series.physical = Some(BobSeries {
        energy,
        lz: states.iter().map(lz).collect(),
        states,
    });
    Ok(series)
}

/// The bob reconstructed from a three-wave series (ModSolA–C), with its
/// cubic energy.
fn reconstruct_bob(params: &PendulumParams, series: &Series) -> BobSeries {
    let states: Vec<PhaseState> = (0..series.t.len())
        .map(|i| params.reconstruct(series.a[i], series.b[i], series.c[i], series.t[i]))
        .collect();
    BobSeries {
        energy: states.iter().map(|y| params.energy_cubic(y)).collect(),
        lz: states.iter().map(lz).collect(),
        states,
    }
}

/// The argument of a complex number followed continuously: each new value is
/// taken within `(−π, π]` of the previous one.
#[derive(Debug, Clone, Copy, Default)]
struct ContinuousArg {
    last: Option<f64>,
}

impl ContinuousArg {
    fn follow(&mut self, z: Complex64) -> f64 {
        let raw = z.arg();
        let value = match self.last {
            None => raw,
            Some(p) => p + (raw - p + PI).rem_euclid(2.0 * PI) - PI,
        };
        self.last = Some(value);
        value
    }
}

/// The pulsation period, or the EP period `2π/ω_P` where it is infinite (the
/// homoclinic orbit).
fn reference_period(envelope: &Envelope) -> f64 {
    envelope.period.unwrap_or(2.0 * PI / envelope.ep_frequency)
}
