//! Time series of the three-wave amplitudes and of the pendulum bob, by the
//! analytic solution, by DOP853, or from the cubic and exact equations of motion.

pub mod analytic;
pub mod numerical;
pub mod pendulum;

use crate::solver::error::{InvalidInput, InvalidKind, SolverError};
use crate::solver::state::{Amplitudes, Invariants};
use crate::solver::{Alpha, Envelope};
use analytic::AnalyticThreeWave;
use num_complex::Complex64;
use numerical::integrate_sampled;
use pendulum::{lz, CubicModel, FullModel, PendulumState, PhaseState, ThreeWaveModel};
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

/// When to sample. The initial state is the state at `t = 0` whatever the
/// times: a window that starts later samples the same motion.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeSpec {
    /// Explicit times, `≥ 0`, strictly ascending.
    Times(Vec<f64>),
    /// `samples` times uniform on `[t_start, t_end]`.
    Uniform {
        /// Start of the window (`0` for a run from the initial state).
        t_start: f64,
        /// End time.
        t_end: f64,
        /// Number of samples (both ends included; `1`: `t_start` alone).
        samples: u64,
    },
    /// `samples` times uniform on `[t_start, t_start + periods · T]`, `T` the
    /// pulsation period.
    Periods {
        /// Start of the window, a time (not a number of periods).
        t_start: f64,
        /// Length of the window in pulsation periods, whole or fractional.
        periods: f64,
        /// Number of samples.
        samples: u64,
    },
}

impl TimeSpec {
    /// How many samples are asked for (before any check).
    pub fn sample_count(&self) -> u64 {
        match self {
            TimeSpec::Times(times) => times.len() as u64,
            TimeSpec::Uniform { samples, .. } | TimeSpec::Periods { samples, .. } => *samples,
        }
    }
}

/// Limits on the work of one request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Most samples per request.
    pub max_samples: u64,
    /// Longest three-wave time span, in pulsation periods (the EP period
    /// `2π/ω_P` stands in at the homoclinic point).
    pub max_pulsation_periods: f64,
    /// Longest span of the cubic and full models, in pendular periods `2π/ω_R`.
    pub max_pendular_periods: f64,
    /// Time a request may take, in seconds: requests whose predicted cost
    /// ([`predicted_seconds`]) exceeds it are refused before any work.
    pub time_budget_s: f64,
}

impl Limits {
    /// The service's default limits (its flags' defaults): 100 000 samples,
    /// 10 000 pulsation periods, 100 000 pendular periods, 10 s.
    pub const DEFAULT: Limits = Limits {
        max_samples: 100_000,
        max_pulsation_periods: 10_000.0,
        max_pendular_periods: 100_000.0,
        time_budget_s: 10.0,
    };
}

impl Default for Limits {
    fn default() -> Self {
        Limits::DEFAULT
    }
}

/// Conservative cost per unit of work, in seconds, twice what
/// `cargo bench --bench trajectory` measured on the 2-core development VM
/// (see BENCHMARKS.md): per sample (analytic solution and output), per
/// pulsation period of DOP853 on the three-wave equations, per pendular
/// period of DOP853 on the cubic and full models.
const COST_PER_SAMPLE_S: f64 = 2.0e-6;
const COST_PER_PULSATION_PERIOD_S: f64 = 25e-6;
const COST_PER_PENDULAR_PERIOD_S: f64 = 40e-6;

/// DOP853 intervals are cut at multiples of this many periods (pulsation
/// periods for the three-wave equations, pendular periods `2π/ω_R` for the
/// cubic and full models): a few hundred steps each, so the steps held per
/// interval stay few and far below the integrator's step limit.
const CHUNK_PULSATION_PERIODS: f64 = 4.0;
const CHUNK_PENDULAR_PERIODS: f64 = 16.0;

/// Predicted run time of a request: samples, plus integration span for the
/// numerical methods.
pub fn predicted_seconds(samples: usize, method: Method, model: Model, span_periods: f64) -> f64 {
    let integration = match (model, method) {
        (Model::ThreeWave, Method::Analytic) => 0.0,
        (Model::ThreeWave, Method::Numerical) => span_periods * COST_PER_PULSATION_PERIOD_S,
        (Model::Cubic | Model::Full, _) => span_periods * COST_PER_PENDULAR_PERIOD_S,
    };
    samples as f64 * COST_PER_SAMPLE_S + integration
}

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
    /// Position and velocity of the bob, when there is one.
    pub physical: Option<Physical>,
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

/// The bob's columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Physical {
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

/// A trajectory request, validated piecewise by [`compute`].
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

/// Compute a trajectory within `limits`.
pub fn compute(request: &TrajectoryRequest, limits: &Limits) -> Result<Trajectory, SolverError> {
    let model = request.model;
    let method =
        match (model, request.method) {
            (Model::ThreeWave, m) => m.unwrap_or(Method::Analytic),
            (_, None | Some(Method::Numerical)) => Method::Numerical,
            (_, Some(Method::Analytic)) => return Err(invalid(
                "method",
                "the cubic and full models have no closed-form solution: use method \"numerical\""
                    .to_string(),
            )),
        };
    let (amplitudes, pendulum, given) = match &request.state {
        InitialState::Amplitudes(a) => (*a, None, None),
        InitialState::Invariants(i) => (amplitudes_at_turning_point(i)?, None, Some(*i)),
        InitialState::Pendulum(p) => (p.amplitudes()?, Some(*p), None),
    };
    if model != Model::ThreeWave && pendulum.is_none() {
        return Err(invalid(
            "model",
            "the cubic and full models need a physical state: give `state.pendulum`".to_string(),
        ));
    }
    if let (Model::ThreeWave, Some(p)) = (model, &pendulum) {
        if !p.params.is_resonant() {
            return Err(invalid(
                "state.pendulum.omega_z",
                "the three-wave model assumes exact resonance ω_Z = 2ω_R: omega_z detunes only the cubic and full models".to_string(),
            ));
        }
    }
    let invariants = match given {
        Some(i) => i,
        None => amplitudes.invariants()?,
    };
    let envelope = Envelope::new(&invariants, Alpha::default())?;
    let times = sample_times(&request.times, &envelope, limits)?;
    let t_end = times.last().copied().unwrap_or(0.0);
    let span_periods = match model {
        Model::ThreeWave => {
            let reference = reference_period(&envelope);
            if t_end > limits.max_pulsation_periods * reference {
                return Err(invalid(
                    "t_end",
                    format!(
                        "the time span {t_end} exceeds the limit of {} pulsation periods (period {reference})",
                        limits.max_pulsation_periods
                    ),
                ));
            }
            t_end / reference
        }
        Model::Cubic | Model::Full => {
            let p = pendulum
                .map(|p| p.params)
                .ok_or_else(|| invalid("model", String::new()))?;
            let pendular = 2.0 * PI / p.omega_r;
            if t_end > limits.max_pendular_periods * pendular {
                return Err(invalid(
                    "t_end",
                    format!(
                        "the time span {t_end} exceeds the limit of {} pendular periods (2π/ω_R = {pendular})",
                        limits.max_pendular_periods
                    ),
                ));
            }
            t_end / pendular
        }
    };
    let predicted = predicted_seconds(times.len(), method, model, span_periods);
    if predicted > limits.time_budget_s {
        return Err(invalid(
            "t_end",
            format!(
                "this request is predicted to take about {predicted:.1} s, over the request time limit of {} s: ask for fewer samples or a shorter span",
                limits.time_budget_s
            ),
        ));
    }
    let series = match (model, method) {
        (Model::ThreeWave, Method::Analytic) => {
            let solution = AnalyticThreeWave::new(&amplitudes)?;
            let mut series = Series::with_capacity(times.len());
            for &t in &times {
                let p = solution.at(t)?;
                series.t.push(t);
                series.a.push(p.a);
                series.b.push(p.b);
                series.c.push(p.c);
                series.phi.push(p.phi);
            }
            series
        }
        (Model::ThreeWave, Method::Numerical) => {
            let y0 = PhaseState::from([
                amplitudes.a.re,
                amplitudes.a.im,
                amplitudes.b.re,
                amplitudes.b.im,
                amplitudes.c.re,
                amplitudes.c.im,
            ]);
            let chunk = CHUNK_PULSATION_PERIODS * reference_period(&envelope);
            let mut swing_plane = ContinuousArg::default();
            let samples = integrate_sampled(&ThreeWaveModel, y0, 0.0, &times, chunk, |_, y| {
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
            series
        }
        (Model::Cubic | Model::Full, _) => {
            let p = pendulum.ok_or_else(|| invalid("model", String::new()))?;
            let chunk = CHUNK_PENDULAR_PERIODS * 2.0 * PI / p.params.omega_r;
            let mut swing_plane = ContinuousArg::default();
            let mut follow = |t: f64, y: &PhaseState| {
                let (a, b, _) = p.params.demodulate(y, t);
                swing_plane.follow(a * b.conj())
            };
            let samples = if model == Model::Cubic {
                integrate_sampled(&CubicModel(p.params), p.y0, 0.0, &times, chunk, &mut follow)?
            } else {
                integrate_sampled(&FullModel(p.params), p.y0, 0.0, &times, chunk, &mut follow)?
            };
            let mut series = Series::with_capacity(times.len());
            for (t, (y, psi)) in times.iter().zip(&samples) {
                let (a, b, c) = p.params.demodulate(y, *t);
                series.t.push(*t);
                series.a.push(a);
                series.b.push(b);
                series.c.push(c);
                series.phi.push(0.5 * psi);
            }
            let states: Vec<PhaseState> = samples.into_iter().map(|(y, _)| y).collect();
            let energy = states
                .iter()
                .map(|y| {
                    if model == Model::Cubic {
                        p.params.energy_cubic(y)
                    } else {
                        p.params.energy_full(y)
                    }
                })
                .collect();
            series.physical = Some(Physical {
                energy,
                lz: states.iter().map(lz).collect(),
                states,
            });
            series
        }
    };
    let mut series = series;
    if let (Model::ThreeWave, Some(p)) = (model, &pendulum) {
        // The bob reconstructed from the envelope (ModSolA–C).
        let states: Vec<PhaseState> = (0..series.t.len())
            .map(|i| {
                p.params
                    .reconstruct(series.a[i], series.b[i], series.c[i], series.t[i])
            })
            .collect();
        series.physical = Some(Physical {
            energy: states.iter().map(|y| p.params.energy_cubic(y)).collect(),
            lz: states.iter().map(lz).collect(),
            states,
        });
    }
    Ok(Trajectory {
        model,
        method,
        envelope,
        series,
    })
}

/// `φ = ½ arg(A B*)`, unwrapped sample to sample (each step taken in `(−π, π]`
/// of `arg(A B*)`; samples must resolve the rotation of the swing plane).
pub fn unwrapped_phi(a: &[Complex64], b: &[Complex64]) -> Vec<f64> {
    let mut swing_plane = ContinuousArg::default();
    a.iter()
        .zip(b)
        .map(|(x, y)| 0.5 * swing_plane.follow(x * y.conj()))
        .collect()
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

/// The sample times of a request, validated against the limits.
fn sample_times(
    spec: &TimeSpec,
    envelope: &Envelope,
    limits: &Limits,
) -> Result<Vec<f64>, SolverError> {
    let uniform = |t_start: f64,
                   t_end: f64,
                   samples: u64,
                   field: &'static str|
     -> Result<Vec<f64>, SolverError> {
        if !(t_start.is_finite() && t_start >= 0.0) {
            return Err(invalid(
                "t_start",
                format!("t_start = {t_start} must be a finite number ≥ 0"),
            ));
        }
        if !(t_end.is_finite() && t_end >= 0.0) {
            return Err(invalid(
                field,
                format!("{field} = {t_end} must be a finite number ≥ 0"),
            ));
        }
        check_samples(samples, limits)?;
        if samples == 1 {
            return Ok(vec![t_start]);
        }
        if t_end <= t_start {
            return Err(invalid(
                field,
                format!("{samples} samples need a window of positive length: the end {t_end} must exceed the start {t_start}"),
            ));
        }
        let last = (samples - 1) as f64;
        let span = t_end - t_start;
        let times: Vec<f64> = (0..samples)
            .map(|k| {
                if k == samples - 1 {
                    t_end
                } else {
                    t_start + span * (k as f64) / last
                }
            })
            .collect();
        if times.windows(2).any(|w| w[1] <= w[0]) {
            return Err(invalid(
                field,
                format!("{samples} samples on [{t_start}, {t_end}] are closer than the resolution of the times: ask for fewer samples or a wider window"),
            ));
        }
        Ok(times)
    };
    match spec {
        TimeSpec::Times(times) => {
            check_samples(times.len() as u64, limits)?;
            let mut previous = -1.0;
            for &t in times {
                if !t.is_finite() || t < 0.0 {
                    return Err(invalid(
                        "times",
                        format!("times must be finite and ≥ 0, got {t}"),
                    ));
                }
                if t <= previous {
                    return Err(invalid(
                        "times",
                        format!("times must be strictly ascending: {t} follows {previous}"),
                    ));
                }
                previous = t;
            }
            Ok(times.clone())
        }
        TimeSpec::Uniform {
            t_start,
            t_end,
            samples,
        } => uniform(*t_start, *t_end, *samples, "t_end"),
        TimeSpec::Periods {
            t_start,
            periods,
            samples,
        } => {
            let Some(period) = envelope.period else {
                return Err(invalid(
                    "periods",
                    "the period is infinite at the homoclinic point: give t_end or times"
                        .to_string(),
                ));
            };
            if !(periods.is_finite() && *periods > 0.0) {
                return Err(invalid(
                    "periods",
                    format!("periods = {periods} must be a finite number > 0"),
                ));
            }
            uniform(*t_start, t_start + periods * period, *samples, "periods")
        }
    }
}

fn check_samples(samples: u64, limits: &Limits) -> Result<(), SolverError> {
    if samples == 0 || samples > limits.max_samples {
        return Err(invalid(
            "samples",
            format!(
                "{samples} samples requested: between 1 and {} are allowed",
                limits.max_samples
            ),
        ));
    }
    Ok(())
}
