//! The physical swinging spring: conservation along the cubic and full
//! models, the three-wave reconstruction of a bob, and the physics check that
//! the envelope's precession is the small-amplitude limit of the real pendulum.
//!
//! # Measured (`cargo test --test solver pendulum -- --nocapture`)
//!
//! State `(N, J, H) = (1, 0.3, 0.5·h_max)` at a turning point, amplitudes
//! scaled by `κε` (`g = 9.81`, `ℓ = 1`, resonant), integrated by DOP853 over
//! 2.3 pulsation periods at 32 samples per pendular period; `Δφ` measured
//! between the first two maxima of the period-averaged horizontal excursion.
//!
//! | ε     | Δφ full  | Δφ cubic | Δφ envelope | err full | err cubic | ratio full | ratio cubic |
//! |-------|----------|----------|-------------|----------|-----------|------------|-------------|
//! | 0.04  | 1.071204 | 1.056408 | 1.068086    | 3.12e-3  | 1.17e-2   | —          | —           |
//! | 0.02  | 1.069558 | 1.062286 | 1.068086    | 1.47e-3  | 5.80e-3   | 0.472      | 0.497       |
//! | 0.01  | 1.068800 | 1.065199 | 1.068086    | 7.14e-4  | 2.89e-3   | 0.485      | 0.498       |
//! | 0.005 | 1.068439 | 1.066645 | 1.068086    | 3.53e-4  | 1.44e-3   | 0.494      | 0.499       |
//!
//! The same procedure on the exact three-wave trajectory returns 1.068085
//! (error 4.9e-7 rad at every ε, from the averaging and the fits). The
//! pulsation period is 48.0 s (23.9 pendular periods) at ε = 0.04 and scales
//! as 1/ε. The errors are
//! first order in ε (about 0.07ε rad for the full model, 0.29ε for the
//! cubic one, with opposite signs); both corrections flip with the sign of
//! `h` (ε = 0.01, `h = −0.5·h_max`: full −1.067413, cubic −1.070949).

use std::f64::consts::{FRAC_PI_2, PI};
use swinging_spring::solver::spring::{PendulumParams, PendulumState};
use swinging_spring::solver::trajectory::pendulum::lz;
use swinging_spring::solver::trajectory::{
    amplitudes_at_turning_point, compute, InitialState, Limits, Model, Series, TimeSpec,
    TrajectoryRequest,
};
use swinging_spring::solver::{
    h_max, Alpha, Amplitudes, Envelope, InvalidKind, Invariants, SolverError,
};

use crate::tolerances::{
    ABS_PENDULUM_PRECESSION_RAD, ABS_PRECESSION_PROCEDURE_RAD, ABS_RECONSTRUCTION,
    MAX_PRECESSION_ERROR_RATIO, REL_PENDULUM_DRIFT,
};

fn resonant() -> PendulumParams {
    PendulumParams::new(9.81, 1.0, None).expect("valid parameters")
}

fn pendular_period(p: &PendulumParams) -> f64 {
    2.0 * PI / p.omega_r()
}

fn simulate(
    state: PendulumState,
    model: Model,
    t_end: f64,
    samples: u64,
    limits: &Limits,
) -> Series {
    compute(
        &TrajectoryRequest {
            state: InitialState::Pendulum(state),
            model,
            method: None,
            times: TimeSpec::uniform(0.0, t_end, samples).expect("valid times"),
        },
        limits,
    )
    .expect("trajectory")
    .series
}

#[test]
fn energy_and_angular_momentum_are_conserved() {
    let p = resonant();
    // A swing with both elastic and pendular motion and L_z = x·vy − y·vx ≠ 0.
    let state = PendulumState::new(p, [0.05, -0.02, 0.01, 0.03, 0.12, -0.02]).expect("state");
    let rest = PendulumState::new(p, [0.0; 6]).expect("rest");
    assert!(
        p.energy_full(&rest.y0()).abs() < 1e-15,
        "energy_full at rest"
    );
    assert_eq!(p.energy_cubic(&rest.y0()), 0.0);
    let t_end = 100.0 * pendular_period(&p);
    for (model, name) in [(Model::Full, "full"), (Model::Cubic, "cubic")] {
        let series = simulate(state, model, t_end, 2000, &Limits::default());
        let physical = series.physical.expect("physical columns");
        let e0 = if model == Model::Full {
            p.energy_full(&state.y0())
        } else {
            p.energy_cubic(&state.y0())
        };
        let l0 = lz(&state.y0());
        assert!(e0 > 0.0 && l0.abs() > 1e-3);
        assert_eq!((physical.energy[0], physical.lz[0]), (e0, l0));
        let mut worst_e: f64 = 0.0;
        let mut worst_l: f64 = 0.0;
        for (i, y) in physical.states.iter().enumerate() {
            let e = if model == Model::Full {
                p.energy_full(y)
            } else {
                p.energy_cubic(y)
            };
            assert_eq!(e, physical.energy[i]);
            assert_eq!(lz(y), physical.lz[i]);
            worst_e = worst_e.max(((e - e0) / e0).abs());
            worst_l = worst_l.max(((lz(y) - l0) / l0).abs());
        }
        println!(
            "{name}: worst relative drift over 100 pendular periods: energy {worst_e:.2e}, L_z {worst_l:.2e}"
        );
        assert!(
            worst_e <= REL_PENDULUM_DRIFT,
            "{name}: energy drift {worst_e:e}"
        );
        assert!(
            worst_l <= REL_PENDULUM_DRIFT,
            "{name}: L_z drift {worst_l:e}"
        );
    }
}

/// Means of `values` over consecutive windows of `width` samples (one
/// pendular period: the uniform sum cancels every harmonic of `ω_R` below
/// the `width`-th), with the mean time of each window.
fn boxcar(t: &[f64], values: &[f64], width: usize) -> (Vec<f64>, Vec<f64>) {
    let windows = t.len() + 1 - width;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    (0..windows)
        .map(|k| (mean(&t[k..k + width]), mean(&values[k..k + width])))
        .unzip()
}

/// Least-squares polynomial of degree `D − 1` through `(t, y)` in the variable
/// `u = (t − t0)/scale`; coefficients from the constant term up.
fn fit<const D: usize>(t: &[f64], y: &[f64], t0: f64, scale: f64) -> [f64; D] {
    let mut m = [[0.0; D]; D];
    let mut r = [0.0; D];
    for (&ti, &yi) in t.iter().zip(y) {
        let u = (ti - t0) / scale;
        let mut pow = [1.0; D];
        for k in 1..D {
            pow[k] = pow[k - 1] * u;
        }
        for ((row, ri), pi) in m.iter_mut().zip(r.iter_mut()).zip(&pow) {
            *ri += pi * yi;
            for (mij, pj) in row.iter_mut().zip(&pow) {
                *mij += pi * pj;
            }
        }
    }
    // Gaussian elimination with partial pivoting (D ≤ 4, well conditioned
    // for u ∈ [−1, 1] and thousands of points).
    for col in 0..D {
        let pivot = (col..D)
            .max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))
            .expect("rows");
        m.swap(col, pivot);
        r.swap(col, pivot);
        for row in col + 1..D {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (x, p) in m[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            r[row] -= f * r[col];
        }
    }
    let mut c = [0.0; D];
    for i in (0..D).rev() {
        let s: f64 = (i + 1..D).map(|k| m[i][k] * c[k]).sum();
        c[i] = (r[i] - s) / m[i][i];
    }
    c
}

fn eval<const D: usize>(c: &[f64; D], u: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * u + ck)
}

/// Swing-plane azimuth at the successive maxima of the horizontal excursion
/// `|A|² + |B|² = κ²(semi-axes² sum)/2`, from the demodulated amplitudes
/// averaged over each pendular period: the maxima located by a least-squares
/// parabola over `±period/8`, recentred twice; the azimuth `φ = ½ arg(A B*)`
/// (unwrapped) from a least-squares cubic over the same window.
fn pulse_maxima(series: &Series, per_pendular: usize, period: f64) -> Vec<(f64, f64)> {
    let horizontal: Vec<f64> = series
        .a
        .iter()
        .zip(&series.b)
        .map(|(a, b)| a.norm_sqr() + b.norm_sqr())
        .collect();
    let (ts, hs) = boxcar(&series.t, &horizontal, per_pendular);
    let (_, phis) = boxcar(&series.t, &series.phi, per_pendular);
    let dt = ts[1] - ts[0];
    let quarter = (0.25 * period / dt) as usize;
    let half_window = (0.125 * period / dt) as usize;
    let mut out = Vec::new();
    for i in quarter..hs.len().saturating_sub(quarter) {
        let neighbourhood = &hs[i - quarter..=i + quarter];
        if neighbourhood.iter().any(|&v| v > hs[i]) {
            continue;
        }
        let mut centre = i;
        let mut t_peak = ts[i];
        for _ in 0..3 {
            let (lo, hi) = (centre - half_window, centre + half_window + 1);
            let scale = half_window as f64 * dt;
            let c = fit::<3>(&ts[lo..hi], &hs[lo..hi], ts[centre], scale);
            assert!(c[2] < 0.0, "not a maximum near t = {}", ts[centre]);
            t_peak = ts[centre] - 0.5 * c[1] / c[2] * scale;
            centre = ((t_peak - ts[0]) / dt).round() as usize;
        }
        let (lo, hi) = (centre - half_window, centre + half_window + 1);
        let scale = half_window as f64 * dt;
        let c = fit::<4>(&ts[lo..hi], &phis[lo..hi], ts[centre], scale);
        out.push((t_peak, eval(&c, (t_peak - ts[centre]) / scale)));
    }
    out
}

/// An angle between two lines, in `(−π/2, π/2]`.
fn mod_pi(x: f64) -> f64 {
    let r = x.rem_euclid(PI);
    if r > FRAC_PI_2 {
        r - PI
    } else {
        r
    }
}

struct Measured {
    full: f64,
    cubic: f64,
    three_wave: f64,
    predicted: f64,
}

/// Δφ per pulsation of the state `(N, J, H) = (1, j, h_frac·h_max(1, j))`
/// scaled to bob excursions of order `eps·ℓ`, measured on the full, cubic and
/// three-wave trajectories, and predicted by the envelope.
fn measure_precession(eps: f64, j: f64, h_frac: f64) -> Measured {
    let p = resonant();
    let unit = Invariants::new(1.0, j, h_frac * h_max(1.0, j)).expect("invariants");
    let unit_env = Envelope::new(&unit, Alpha::default()).expect("envelope");
    let a0 = amplitudes_at_turning_point(&unit).expect("amplitudes");
    let s = p.kappa() * eps;
    let scaled = Amplitudes::new(a0.a() * s, a0.b() * s, a0.c() * s).expect("scaled amplitudes");
    let env = Envelope::new(&scaled.invariants().expect("invariants"), Alpha::default())
        .expect("envelope");
    assert!(
        (env.precession_rad - unit_env.precession_rad).abs() < 1e-12,
        "Δφ is scale invariant: {} vs {}",
        env.precession_rad,
        unit_env.precession_rad
    );
    let period = env.period.expect("finite period");
    assert!((period * s - unit_env.period.expect("period")).abs() < 1e-10 * period * s);
    let y0 = p.reconstruct(scaled.a(), scaled.b(), scaled.c(), 0.0);
    let state = PendulumState::new(p, y0.into()).expect("state");
    // The bob's horizontal excursion is O(ε): the semi-major axis (|A|+|B|)/κ.
    let excursion = (scaled.a().norm() + scaled.b().norm()) / p.kappa();
    assert!(
        excursion > 0.5 * eps && excursion < 2.0 * eps,
        "excursion {excursion}"
    );

    let per_pendular = 32usize;
    let dt = pendular_period(&p) / per_pendular as f64;
    let samples = (2.3 * period / dt).ceil() as u64 + 1;
    let t_end = dt * (samples - 1) as f64;
    let limits = Limits::default();
    assert!(samples <= limits.max_samples, "{samples} samples");
    println!(
        "ε = {eps}: pulsation period {period:.1} = {:.1} pendular periods, {samples} samples",
        period / pendular_period(&p)
    );

    let three_wave = compute(
        &TrajectoryRequest {
            state: InitialState::Amplitudes(scaled),
            model: Model::ThreeWave,
            method: None,
            times: TimeSpec::uniform(0.0, t_end, samples).expect("valid times"),
        },
        &limits,
    )
    .expect("three-wave trajectory")
    .series;
    let measure = |series: &Series| -> f64 {
        let maxima = pulse_maxima(series, per_pendular, period);
        assert!(maxima.len() >= 2, "pulse maxima: {maxima:?}");
        let gap = maxima[1].0 - maxima[0].0;
        assert!(
            (gap / period - 1.0).abs() < 0.2,
            "successive maxima {gap} apart, period {period}"
        );
        mod_pi(maxima[1].1 - maxima[0].1)
    };
    Measured {
        full: measure(&simulate(state, Model::Full, t_end, samples, &limits)),
        cubic: measure(&simulate(state, Model::Cubic, t_end, samples, &limits)),
        three_wave: measure(&three_wave),
        predicted: env.precession_rad,
    }
}

#[test]
fn envelope_precession_is_the_small_amplitude_limit_of_the_pendulum() {
    let eps = [0.04, 0.02, 0.01, 0.005];
    let rows: Vec<Measured> = eps
        .iter()
        .map(|&e| measure_precession(e, 0.3, 0.5))
        .collect();
    println!("| ε | Δφ full | Δφ cubic | Δφ three-wave (measured) | Δφ envelope | err full | err cubic | ratio full | ratio cubic |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let err = |r: &Measured, v: f64| (v - r.predicted).abs();
    for (i, r) in rows.iter().enumerate() {
        let (ef, ec) = (err(r, r.full), err(r, r.cubic));
        let ratio = |f: &dyn Fn(&Measured) -> f64| {
            if i == 0 {
                "—".to_string()
            } else {
                format!("{:.3}", f(r) / f(&rows[i - 1]))
            }
        };
        println!(
            "| {} | {:.6} | {:.6} | {:.6} | {:.6} | {:.2e} | {:.2e} | {} | {} |",
            eps[i],
            r.full,
            r.cubic,
            r.three_wave,
            r.predicted,
            ef,
            ec,
            ratio(&|m: &Measured| err(m, m.full)),
            ratio(&|m: &Measured| err(m, m.cubic)),
        );
    }
    for (i, r) in rows.iter().enumerate() {
        // The measuring procedure itself, on the exact envelope.
        println!(
            "ε = {}: procedure error on the three-wave trajectory {:.2e}",
            eps[i],
            err(r, r.three_wave)
        );
        assert!(
            err(r, r.three_wave) < ABS_PRECESSION_PROCEDURE_RAD,
            "ε = {}: three-wave measured {} vs {}",
            eps[i],
            r.three_wave,
            r.predicted
        );
        if i > 0 {
            let prev = &rows[i - 1];
            for (name, now, before) in [
                ("full", err(r, r.full), err(prev, prev.full)),
                ("cubic", err(r, r.cubic), err(prev, prev.cubic)),
            ] {
                assert!(
                    now <= MAX_PRECESSION_ERROR_RATIO * before,
                    "{name}: error {now:e} at ε = {} vs {before:e} at ε = {}",
                    eps[i],
                    eps[i - 1]
                );
            }
        }
    }
    let last = rows.last().expect("rows");
    assert!(err(last, last.full) < ABS_PENDULUM_PRECESSION_RAD);
    assert!(err(last, last.cubic) < ABS_PENDULUM_PRECESSION_RAD);
}

#[test]
fn precession_sign_follows_j_and_h_on_the_pendulum() {
    // Δφ is odd in j and in h (signed by sgn(j)·sgn(h)); the bob must agree.
    for (j, h_frac) in [(-0.3, 0.5), (0.3, -0.5), (-0.3, -0.5)] {
        let r = measure_precession(0.01, j, h_frac);
        println!(
            "j = {j}, h = {h_frac}·h_max: full {:.6}, cubic {:.6}, envelope {:.6}",
            r.full, r.cubic, r.predicted
        );
        assert!(r.predicted.signum() == j.signum() * h_frac.signum());
        for v in [r.full, r.cubic, r.three_wave] {
            assert!(
                (v - r.predicted).abs() < 10.0 * ABS_PENDULUM_PRECESSION_RAD,
                "j = {j}, h = {h_frac}·h_max: measured {v} vs envelope {}",
                r.predicted
            );
        }
    }
}

#[test]
fn three_wave_model_reconstructs_the_given_bob() {
    let p = resonant();
    let y0 = [0.03, -0.01, 0.004, 0.02, 0.05, -0.01];
    let state = PendulumState::new(p, y0).expect("state");
    let traj = compute(
        &TrajectoryRequest {
            state: InitialState::Pendulum(state),
            model: Model::ThreeWave,
            method: None,
            times: TimeSpec::uniform(0.0, 10.0 * pendular_period(&p), 101).expect("valid times"),
        },
        &Limits::default(),
    )
    .expect("trajectory");
    let physical = traj.series.physical.as_ref().expect("reconstructed bob");
    let first = physical.states[0];
    let mut worst_position: f64 = 0.0;
    let mut worst_velocity: f64 = 0.0;
    for k in 0..3 {
        worst_position = worst_position.max((first[k] - y0[k]).abs());
        worst_velocity = worst_velocity.max((first[k + 3] - y0[k + 3]).abs());
    }
    println!(
        "reconstruction at t = 0: positions {worst_position:.2e}, velocities {worst_velocity:.2e}"
    );
    assert!(
        worst_position < ABS_RECONSTRUCTION,
        "positions: {first:?} vs {y0:?}"
    );
    // The amplitudes at t = 0 are those of the bob, and their envelope is reported.
    let (a, b, c) = p.amplitudes(&state.y0());
    let series = &traj.series;
    let d = (series.a[0] - a).norm() + (series.b[0] - b).norm() + (series.c[0] - c).norm();
    assert!(d < 1e-15, "amplitudes at t = 0 off by {d:e}");
    let inv = Amplitudes::new(a, b, c)
        .expect("amplitudes")
        .invariants()
        .expect("invariants");
    assert_eq!(traj.envelope.invariants, inv);
    // L_z of the reconstruction is the constant `ω_R J/κ²` (J = −κ² Im(a* b)).
    let lz_from_j = p.omega_r() * inv.j() / (p.kappa() * p.kappa());
    for l in &physical.lz {
        assert!((l - lz_from_j).abs() < 1e-12, "L_z {l} vs {lz_from_j}");
    }

    let detuned = PendulumParams::new(9.81, 1.0, Some(7.0)).expect("detuned parameters");
    assert!(!detuned.is_resonant());
    let detuned_state = PendulumState::new(detuned, y0).expect("state");
    let request = |model| TrajectoryRequest {
        state: InitialState::Pendulum(detuned_state),
        model,
        method: None,
        times: TimeSpec::uniform(0.0, 10.0, 11).expect("valid times"),
    };
    let err = compute(&request(Model::ThreeWave), &Limits::default())
        .expect_err("the three-wave model assumes resonance");
    println!("detuned three-wave: {err}");
    match err {
        SolverError::Invalid(e) => {
            assert_eq!((e.field, e.kind), ("omega_z", InvalidKind::OutOfRange))
        }
        other => panic!("unexpected error {other:?}"),
    }
    // The cubic and full models accept the detuning.
    for model in [Model::Cubic, Model::Full] {
        assert!(compute(&request(model), &Limits::default()).is_ok());
    }
}

/// Demodulation (ModSolA–C with the fast phases removed) and reconstruction
/// are inverse maps at every time, not only at `t = 0` where the fast phases
/// `e^{iω_R t}`, `e^{2iω_R t}` are 1: the bob from amplitudes and back, and
/// amplitudes from a bob and back, to rounding. On a detuned spring too (the
/// cubic and full models demodulate with `ω_R`).
#[test]
fn demodulation_and_reconstruction_are_inverse_at_every_time() {
    use num_complex::Complex64;
    use swinging_spring::solver::spring::PhaseState;
    let a = Complex64::new(0.03, -0.02);
    let b = Complex64::new(-0.01, 0.015);
    let c = Complex64::new(0.004, 0.025);
    let y = PhaseState::from([0.03, -0.01, 0.004, 0.02, 0.05, -0.01]);
    for p in [
        resonant(),
        PendulumParams::new(9.81, 1.0, Some(7.0)).expect("detuned"),
    ] {
        let swing = 2.0 * PI / p.omega_r();
        for t in [0.3, 0.25 * swing, 1.7 * swing, 40.0 * swing + 0.1] {
            let bob = p.reconstruct(a, b, c, t);
            let (a2, b2, c2) = p.demodulate(&bob, t);
            let d = (a2 - a).norm() + (b2 - b).norm() + (c2 - c).norm();
            assert!(d <= 1e-15, "t = {t}: amplitudes back off by {d:e}");
            let (a3, b3, c3) = p.demodulate(&y, t);
            let back = p.reconstruct(a3, b3, c3, t);
            let e = (back - y).amax();
            assert!(e <= 1e-15, "t = {t}: bob back off by {e:e}");
        }
    }
}

/// A spring keeps the `g` and `length` it was given and derives the rest:
/// `ω_R = √(g/ℓ)`, `ω_Z = 2ω_R` unless given, `κ = 3√g/(4ℓ^{3/2})` at
/// resonance. Resonance is `ω_Z = 2ω_R` to a relative 1e-12 at every scale
/// of the frequencies: a few ulps off is resonant, 1e-9 off is not. Zero
/// `g`, `length` or `omega_z` is refused at its field.
#[test]
fn a_spring_holds_its_parameters_and_knows_its_resonance_at_every_scale() {
    for (g, length) in [(9.81, 1.0), (3.7, 2.5), (2.5e7, 1.0), (1e-6, 4.0)] {
        let p = PendulumParams::new(g, length, None).expect("spring");
        assert_eq!((p.g(), p.length()), (g, length));
        let omega_r = (g / length).sqrt();
        assert_eq!(p.omega_r(), omega_r);
        assert_eq!(p.omega_z(), 2.0 * omega_r);
        let kappa = 3.0 * g.sqrt() / (4.0 * length.powf(1.5));
        assert!(
            (p.kappa() / kappa - 1.0).abs() <= 8.0 * f64::EPSILON,
            "κ = {}",
            p.kappa()
        );
        assert!(p.is_resonant());
        let near = PendulumParams::new(g, length, Some(2.0 * omega_r * (1.0 + 4.0 * f64::EPSILON)))
            .expect("spring");
        assert!(near.is_resonant(), "g = {g}, ℓ = {length}: 4 ulps off");
        let off =
            PendulumParams::new(g, length, Some(2.0 * omega_r * (1.0 + 1e-9))).expect("spring");
        assert!(!off.is_resonant(), "g = {g}, ℓ = {length}: 1e-9 off");
        assert_eq!(off.omega_z(), 2.0 * omega_r * (1.0 + 1e-9));
    }
    // Zero is not positive: refused at its own field, not later as a
    // zero frequency.
    for (g, length, field) in [(0.0, 1.0, "g"), (9.81, 0.0, "length")] {
        let e = PendulumParams::new(g, length, None).expect_err("refused");
        assert_eq!(e.field, field, "g = {g}, ℓ = {length}: {e:?}");
    }
    let e = PendulumParams::new(9.81, 1.0, Some(0.0)).expect_err("refused");
    assert_eq!(e.field, "omega_z");
}
