//! The exact precession `Δφ` (eq. dphi) against an independent numerical
//! integration of the three-wave equations (TWEa)–(TWEc) with DOP853.
//!
//! For each state `(N = 1, J, H)` of a grid, amplitudes with these invariants
//! are built at a point that is *not* a turning point of `|C|²`, integrated over
//! exactly one period `T = env.period`, and the azimuth `φ = ½(ξ − η)` (the
//! phase of `A · conj(B)`, halved) is tracked continuously. Since `dφ/dt`
//! depends only on `|C|²`, which is `T`-periodic, `φ(T) − φ(0) = Δφ` from any
//! starting point.
//!
//! `ode_solvers` 0.6's `Dense` output is not used (it extrapolates a `t_end`
//! that lies on its grid); the integration runs segment by segment in `Sparse`
//! mode, restarting from the last state, and each segment's last output time is
//! checked to be exactly the requested end.
//!
//! Worst disagreement measured over the grid: 6.4e-15 rad, at
//! `(1, −0.1, −0.05·h_max)` (limit: `ABS_DOP853_PRECESSION_RAD` = 1e-9).

use crate::tolerances::{
    ABS_DOP853_INVARIANT_DRIFT, ABS_DOP853_PERIODICITY, ABS_DOP853_PRECESSION_RAD,
    ABS_SETUP_INVARIANT, DOP853_TOL, MAX_PHASE_STEP_RAD,
};
use nalgebra::SVector;
use num_complex::Complex64;
use ode_solvers::dop_shared::OutputType;
use ode_solvers::{Dop853, System};
use std::f64::consts::{FRAC_PI_2, PI};
use std::time::Instant;
use swinging_spring::solver::{h_max, Alpha, Amplitudes, Envelope, Invariants};

/// `(Re A, Im A, Re B, Im B, Re C, Im C)`.
type State = SVector<f64, 6>;

/// Integration segments per period (samples of the phase). The step-size
/// controller caps a step at the segment length, so each segment is typically
/// a single DOP853 step.
const SEGMENTS: usize = 1000;

/// The three-wave equations `A' = −i B* C`, `B' = −i C A*`, `C' = −i A B`.
struct ThreeWave;

impl System<f64, State> for ThreeWave {
    fn system(&self, _t: f64, y: &State, dy: &mut State) {
        let (a, b, c) = unpack(y);
        let minus_i = Complex64::new(0.0, -1.0);
        let da = minus_i * b.conj() * c;
        let db = minus_i * c * a.conj();
        let dc = minus_i * a * b;
        *dy = pack(da, db, dc);
    }
}

fn unpack(y: &State) -> (Complex64, Complex64, Complex64) {
    (
        Complex64::new(y[0], y[1]),
        Complex64::new(y[2], y[3]),
        Complex64::new(y[4], y[5]),
    )
}

fn pack(a: Complex64, b: Complex64, c: Complex64) -> State {
    State::from([a.re, a.im, b.re, b.im, c.re, c.im])
}

/// `(N, J, H)` of a state vector, straight from the definitions.
fn invariants_of(y: &State) -> (f64, f64, f64) {
    let (a, b, c) = unpack(y);
    (
        a.norm_sqr() + b.norm_sqr() + 2.0 * c.norm_sqr(),
        a.norm_sqr() - b.norm_sqr(),
        (a * b * c.conj()).re,
    )
}

/// Amplitudes with invariants `(n, j, h)` and `|C|² = C3² + f (C2² − C3²)`,
/// `ζ = γ − (ξ + η)` on the branch `sign(sin ζ) = zeta_sign`, and arbitrary
/// overall phases `ξ`, `η`.
fn initial_amplitudes(
    env: &Envelope,
    (n, j, h): (f64, f64, f64),
    f: f64,
    zeta_sign: f64,
    (xi, eta): (f64, f64),
) -> State {
    let c_sq = env.c3_sq + f * (env.c2_sq - env.c3_sq);
    let a_sq = 0.5 * (n + j) - c_sq;
    let b_sq = 0.5 * (n - j) - c_sq;
    assert!(
        a_sq > 0.0 && b_sq > 0.0 && c_sq > 0.0,
        "{a_sq} {b_sq} {c_sq}"
    );
    let (a_abs, b_abs, c_abs) = (a_sq.sqrt(), b_sq.sqrt(), c_sq.sqrt());
    let cos_zeta = h / (a_abs * b_abs * c_abs);
    assert!(
        cos_zeta.abs() <= 1.0,
        "cos ζ = {cos_zeta}: |C|² outside [C3², C2²]"
    );
    let sin_zeta = zeta_sign * (1.0 - cos_zeta * cos_zeta).sqrt();
    let ea = Complex64::from_polar(1.0, xi);
    let eb = Complex64::from_polar(1.0, eta);
    // C = |C| e^{i(ξ+η+ζ)}, so A B C* = |A||B||C| e^{−iζ}: Re = H.
    let c = ea * eb * Complex64::new(cos_zeta, sin_zeta) * c_abs;
    pack(ea * a_abs, eb * b_abs, c)
}

struct Outcome {
    precession: f64,
    c_sq_end: f64,
    max_drift: f64,
    max_phase_step: f64,
    steps: u32,
}

/// Integrate over `[0, period]` in `SEGMENTS` restarted segments; return the
/// unwrapped `φ(T) − φ(0)` and diagnostics.
fn integrate_one_period(y0: State, period: f64) -> Outcome {
    let (n0, j0, h0) = invariants_of(&y0);
    let mut y = y0;
    let mut phase = 0.0; // arg(A conj B), unwrapped, minus its initial value
    let (mut max_drift, mut max_phase_step, mut steps) = (0.0f64, 0.0f64, 0);
    let z_of = |y: &State| {
        let (a, b, _) = unpack(y);
        a * b.conj()
    };
    let mut z_prev = z_of(&y);
    let mut t_start = 0.0;
    for k in 1..=SEGMENTS {
        // k / SEGMENTS is exactly 1 for the last segment, so it ends at `period`.
        let t_end = period * (k as f64 / SEGMENTS as f64);
        let mut stepper = Dop853::new(
            ThreeWave,
            t_start,
            t_end,
            t_end - t_start,
            y,
            DOP853_TOL,
            DOP853_TOL,
        );
        stepper.set_output(OutputType::Sparse);
        let stats = stepper
            .integrate()
            .unwrap_or_else(|e| panic!("segment {k}: {e}"));
        steps += stats.accepted_steps;
        let t_last = *stepper.x_out().last().expect("output");
        assert_eq!(
            t_last, t_end,
            "segment {k} ended at {t_last:e}, not {t_end:e}"
        );
        for state in stepper.y_out() {
            let (n, j, h) = invariants_of(state);
            max_drift = max_drift
                .max((n - n0).abs())
                .max((j - j0).abs())
                .max((h - h0).abs());
        }
        y = *stepper.y_out().last().expect("output");
        let z = z_of(&y);
        let step = (z * z_prev.conj()).arg();
        max_phase_step = max_phase_step.max(step.abs());
        phase += step;
        z_prev = z;
        t_start = t_end;
    }
    let (_, _, c) = unpack(&y);
    Outcome {
        precession: 0.5 * phase,
        c_sq_end: c.norm_sqr(),
        max_drift,
        max_phase_step,
        steps,
    }
}

/// `x ≤ limit`, false for NaN.
fn within(x: f64, limit: f64) -> bool {
    x <= limit
}

#[test]
fn exact_precession_matches_dop853_integration() {
    let started = Instant::now();
    let js = [-0.9, -0.5, -0.1, 0.1, 0.3, 0.5, 0.7, 0.9];
    let fs = [-0.8, -0.05, 0.05, 0.2, 0.5, 0.8, 0.95];
    // Where on [C3², C2²] the integration starts, cycled over the grid.
    let start_fractions = [0.3, 0.6, 0.85, 0.1];
    let n = 1.0;
    let mut worst = (0.0f64, String::new());
    let (mut worst_periodicity, mut worst_drift, mut worst_phase_step) = (0.0f64, 0.0f64, 0.0f64);
    let mut failures = Vec::new();
    let mut point = 0usize;
    for &j in &js {
        for &fh in &fs {
            let h = fh * h_max(n, j);
            let label = format!("(n, j, h) = (1, {j}, {fh}·h_max = {h:e})");
            let inv = Invariants::new(n, j, h).expect("valid state");
            let env = Envelope::new(&inv, Alpha::default()).expect("envelope");
            let period = env
                .period
                .expect("finite period away from the homoclinic corner");

            let f = start_fractions[point % start_fractions.len()];
            let zeta_sign = if point % 2 == 0 { 1.0 } else { -1.0 };
            let phases = (0.37 + 0.91 * point as f64, -1.3 + 0.53 * point as f64);
            point += 1;
            let y0 = initial_amplitudes(&env, (n, j, h), f, zeta_sign, phases);

            // The initial amplitudes carry the requested invariants.
            let (a, b, c) = unpack(&y0);
            let from_amps = Amplitudes::new(a, b, c)
                .expect("amplitudes")
                .invariants()
                .expect("invariants");
            for (name, got, want) in [
                ("n", from_amps.n(), n),
                ("j", from_amps.j(), j),
                ("h", from_amps.h(), h),
            ] {
                assert!(
                    (got - want).abs() <= ABS_SETUP_INVARIANT,
                    "{label}: initial {name} = {got:e}, want {want:e}"
                );
            }

            let out = integrate_one_period(y0, period);
            let err = (out.precession - env.precession_rad).abs();
            let periodicity = (out.c_sq_end - c.norm_sqr()).abs();
            println!(
                "{label}: Δφ numerical {:.15} exact {:.15} err {err:.1e}; \
                 |C|² periodicity {periodicity:.1e}; drift {:.1e}; max phase step {:.2e}; {} steps",
                out.precession, env.precession_rad, out.max_drift, out.max_phase_step, out.steps
            );
            if err > worst.0 || err.is_nan() {
                worst = (err, label.clone());
            }
            worst_periodicity = worst_periodicity.max(periodicity);
            worst_drift = worst_drift.max(out.max_drift);
            worst_phase_step = worst_phase_step.max(out.max_phase_step);
            if !within(err, ABS_DOP853_PRECESSION_RAD) {
                failures.push(format!("{label}: Δφ err {err:e}"));
            }
            if !within(periodicity, ABS_DOP853_PERIODICITY) {
                failures.push(format!("{label}: |C(T)|² − |C(0)|² = {periodicity:e}"));
            }
            if !within(out.max_drift, ABS_DOP853_INVARIANT_DRIFT) {
                failures.push(format!("{label}: invariant drift {:e}", out.max_drift));
            }
            if !within(out.max_phase_step, MAX_PHASE_STEP_RAD) {
                failures.push(format!(
                    "{label}: phase step {:e} too large to unwrap safely",
                    out.max_phase_step
                ));
            }
            // The sign convention, read off the ODE itself: Δφ has the sign of J·H.
            assert!(
                out.precession * j * h > 0.0 && out.precession.abs() < FRAC_PI_2 + 1e-9,
                "{label}: Δφ numerical = {}",
                out.precession
            );
        }
    }
    println!(
        "DOP853 vs exact Δφ: worst {:.2e} rad at {}; worst |C|² periodicity {worst_periodicity:.1e}; \
         worst invariant drift {worst_drift:.1e}; worst phase step {worst_phase_step:.2e} (π/2 = {:.2}); {:.2?}",
        worst.0,
        worst.1,
        PI / 2.0,
        started.elapsed()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
