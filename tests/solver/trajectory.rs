//! Trajectories: analytic against numerical and against the mpmath reference
//! (`tests/data/trajectory_reference.csv`), invariants along them, degenerate
//! cases, physical models.

use crate::tolerances::{ABS_INVARIANT_DRIFT, ABS_TRAJECTORY};
use num_complex::Complex64;
use std::f64::consts::{FRAC_PI_2, PI};
use swinging_spring::solver::trajectory::{
    compute, InitialState, Limits, Method, Model, TimeSpec, TrajectoryRequest,
};
use swinging_spring::solver::Amplitudes;

/// Amplitudes from `(modulus, argument)` pairs.
fn polar(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> Amplitudes {
    let z = |(r, theta): (f64, f64)| Complex64::from_polar(r, theta);
    Amplitudes::new(z(a), z(b), z(c)).expect("valid")
}

fn amps(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> Amplitudes {
    Amplitudes::new(
        Complex64::new(a.0, a.1),
        Complex64::new(b.0, b.1),
        Complex64::new(c.0, c.1),
    )
    .expect("valid")
}

fn three_wave(
    state: Amplitudes,
    method: Method,
    t_end: f64,
    samples: u64,
) -> swinging_spring::solver::trajectory::Series {
    compute(
        &TrajectoryRequest {
            state: InitialState::Amplitudes(state),
            model: Model::ThreeWave,
            method: Some(method),
            times: TimeSpec::uniform(0.0, t_end, samples).expect("valid times"),
        },
        &Limits::default(),
    )
    .expect("trajectory")
    .series
}

#[test]
fn analytic_matches_numerical_for_generic_states() {
    let cases = [
        amps((0.6, 0.0), (0.3, 0.1), (0.2, -0.1)),
        amps((0.2, 0.1), (-0.5, 0.3), (0.35, 0.2)),
        amps((-0.31, 0.44), (0.12, -0.05), (0.5, 0.27)),
        amps((0.7, 0.0), (0.0, 0.001), (0.1, 0.05)),
    ];
    let mut worst: f64 = 0.0;
    for state in cases {
        let an = three_wave(state, Method::Analytic, 20.0, 201);
        let nu = three_wave(state, Method::Numerical, 20.0, 201);
        for i in 0..an.t.len() {
            let d = (an.a[i] - nu.a[i]).norm()
                + (an.b[i] - nu.b[i]).norm()
                + (an.c[i] - nu.c[i]).norm();
            worst = worst.max(d);
            assert!(
                (an.phi[i] - nu.phi[i]).abs() < 1e-7,
                "phi at t={}: {} vs {}",
                an.t[i],
                an.phi[i],
                nu.phi[i]
            );
        }
    }
    println!("analytic vs numerical: worst |Δ| = {worst:e}");
    assert!(worst < 1e-8, "{worst:e}");
}

/// Against `tests/data/trajectory_reference.csv` (mpmath Taylor-series
/// integration at 30 digits): 8 initial conditions, mostly not at a turning
/// point, sampled at t = 0, 0.5, …, 20.
#[test]
fn analytic_and_numerical_match_the_mpmath_reference() {
    use crate::table::parse;
    let cases = parse(include_str!("../data/trajectory_cases.csv"));
    let reference = parse(include_str!("../data/trajectory_reference.csv"));
    let (mut worst_analytic, mut worst_numerical, mut worst_invariant): (f64, f64, f64) =
        (0.0, 0.0, 0.0);
    for case in &cases {
        let id = case.num("case");
        let state = amps(
            (case.num("a_re"), case.num("a_im")),
            (case.num("b_re"), case.num("b_im")),
            (case.num("c_re"), case.num("c_im")),
        );
        let rows: Vec<_> = reference.iter().filter(|r| r.num("case") == id).collect();
        let times: Vec<f64> = rows.iter().map(|r| r.num("t")).collect();
        for method in [Method::Analytic, Method::Numerical] {
            let series = compute(
                &TrajectoryRequest {
                    state: InitialState::Amplitudes(state),
                    model: Model::ThreeWave,
                    method: Some(method),
                    times: TimeSpec::times(times.clone()).expect("valid times"),
                },
                &Limits::default(),
            )
            .expect("trajectory")
            .series;
            for (i, row) in rows.iter().enumerate() {
                let want = [
                    Complex64::new(row.num("a_re"), row.num("a_im")),
                    Complex64::new(row.num("b_re"), row.num("b_im")),
                    Complex64::new(row.num("c_re"), row.num("c_im")),
                ];
                let got = [series.a[i], series.b[i], series.c[i]];
                let err = got
                    .iter()
                    .zip(&want)
                    .map(|(g, w)| (g - w).norm())
                    .fold(0.0, f64::max);
                match method {
                    Method::Analytic => worst_analytic = worst_analytic.max(err),
                    Method::Numerical => worst_numerical = worst_numerical.max(err),
                }
                let inv = Amplitudes::new(got[0], got[1], got[2])
                    .and_then(|a| a.invariants())
                    .expect("invariants");
                let drift = (inv.n() - case.num("n"))
                    .abs()
                    .max((inv.j() - case.num("j")).abs())
                    .max((inv.h() - case.num("h")).abs());
                worst_invariant = worst_invariant.max(drift);
            }
        }
    }
    println!(
        "vs mpmath over t ∈ [0, 20]: analytic {worst_analytic:.2e}, numerical {worst_numerical:.2e}; invariant drift {worst_invariant:.2e}"
    );
    assert!(
        worst_analytic <= ABS_TRAJECTORY,
        "analytic {worst_analytic:e}"
    );
    assert!(
        worst_numerical <= ABS_TRAJECTORY,
        "numerical {worst_numerical:e}"
    );
    assert!(
        worst_invariant <= ABS_INVARIANT_DRIFT,
        "{worst_invariant:e}"
    );
}

/// The degenerate cases have finite, invariant-preserving solutions.
#[test]
fn degenerate_states_have_finite_solutions() {
    use swinging_spring::solver::trajectory::amplitudes_at_turning_point;
    use swinging_spring::solver::{h_max, Invariants};
    let states = [
        ("H = 0", amps((0.7, 0.0), (0.0, 0.3), (0.2, 0.0))),
        ("H = 0, J < 0", amps((0.0, 0.3), (0.7, 0.0), (0.2, 0.0))),
        ("J = 0", amps((0.5, 0.1), (0.1, 0.5), (0.2, -0.3))),
        ("homoclinic", amps((0.3, 0.0), (0.0, 0.3), (0.4, 0.0))),
        (
            "vertical oscillation",
            amps((0.0, 0.0), (0.0, 0.0), (0.5, 0.2)),
        ),
        ("conical", amps((0.6, 0.2), (0.0, 0.0), (0.0, 0.0))),
        (
            "P = 0",
            amplitudes_at_turning_point(&Invariants::new(1.0, 0.4, h_max(1.0, 0.4)).expect("edge"))
                .expect("amplitudes"),
        ),
        ("tiny H", amps((0.7, 0.0), (0.3, 0.0), (1e-200, 0.2))),
        // The same with A and B not real: their phases enter C's phase and φ
        // (H = 0 needs arg A + arg B − arg C = π/2). The homoclinic orbit is
        // unstable, so its J and H are exactly 0 (|A|² = |B|² term by term,
        // Re(A B) = 0.18·0.24 − 0.24·0.18).
        (
            "H = 0, every phase",
            polar((0.7, 0.4), (0.3, 0.9), (0.2, 1.3 - FRAC_PI_2)),
        ),
        (
            "H = 0, J < 0, every phase",
            polar((0.3, 0.9), (0.7, 0.4), (0.2, 1.3 - FRAC_PI_2)),
        ),
        (
            "homoclinic, A and B not real",
            amps((0.18, 0.24), (0.24, 0.18), (0.4, 0.0)),
        ),
    ];
    for (name, state) in states {
        let inv = state.invariants().expect("invariants");
        for method in [Method::Analytic, Method::Numerical] {
            let series = three_wave(state, method, 30.0, 301);
            for i in 0..series.t.len() {
                let (a, b, c) = (series.a[i], series.b[i], series.c[i]);
                assert!(
                    [a.re, a.im, b.re, b.im, c.re, c.im, series.phi[i]]
                        .iter()
                        .all(|v| v.is_finite()),
                    "{name} {method:?}: non-finite at t = {}",
                    series.t[i]
                );
                let n = a.norm_sqr() + b.norm_sqr() + 2.0 * c.norm_sqr();
                assert!(
                    (n - inv.n()).abs() <= 1e-10,
                    "{name} {method:?}: N drifts to {n} at t = {}",
                    series.t[i]
                );
            }
            // The analytic form is the exact solution: it matches DOP853 here too.
            if method == Method::Analytic {
                let numerical = three_wave(state, Method::Numerical, 30.0, 301);
                for i in 0..series.t.len() {
                    let d = (series.a[i] - numerical.a[i]).norm()
                        + (series.b[i] - numerical.b[i]).norm()
                        + (series.c[i] - numerical.c[i]).norm();
                    assert!(
                        d <= 1e-8,
                        "{name}: analytic vs numerical differ by {d:e} at t = {}",
                        series.t[i]
                    );
                    // The swing plane's azimuth too, modulo π (a plane; where
                    // `H = 0` makes φ jump, the two unwrap it apart), and 0
                    // for the vertical oscillation, which has no swing. (The
                    // conical motion swings in a circle: it has no plane.)
                    if name != "conical" {
                        let gap = series.phi[i] - numerical.phi[i];
                        let dphi = ((gap + FRAC_PI_2).rem_euclid(PI) - FRAC_PI_2).abs();
                        assert!(
                            dphi <= 1e-8,
                            "{name}: φ differs by {dphi:e} at t = {}",
                            series.t[i]
                        );
                    }
                }
            }
        }
    }
}

/// Starting exactly at a turning point (the paper's `|C(0)|² = C2²`): the
/// analytic solution reproduces the initial amplitudes to rounding (not to the
/// `√ε` a naive inversion of `sn²` would give) and follows DOP853.
#[test]
fn turning_point_starts_are_exact() {
    use swinging_spring::solver::trajectory::amplitudes_at_turning_point;
    use swinging_spring::solver::{h_max, Invariants};
    for (j, f) in [
        (0.3, 0.4),
        (0.7, 0.9),
        (0.05, 0.05),
        (0.5, 0.0),
        (-0.4, -0.3),
    ] {
        let inv = Invariants::new(1.0, j, f * h_max(1.0, j)).expect("valid");
        let state = amplitudes_at_turning_point(&inv).expect("amplitudes");
        let an = three_wave(state, Method::Analytic, 10.0, 101);
        let d0 = (an.a[0] - state.a()).norm()
            + (an.b[0] - state.b()).norm()
            + (an.c[0] - state.c()).norm();
        assert!(d0 < 1e-14, "j={j} f={f}: initial amplitudes off by {d0:e}");
        let nu = three_wave(state, Method::Numerical, 10.0, 101);
        for i in 0..an.t.len() {
            let d = (an.a[i] - nu.a[i]).norm()
                + (an.b[i] - nu.b[i]).norm()
                + (an.c[i] - nu.c[i]).norm();
            assert!(d < 1e-9, "j={j} f={f}: {d:e} at t = {}", an.t[i]);
        }
    }
}

/// The state given is the state at `t = 0`: sampling a window that starts
/// later gives the samples that a run from 0 gives at the same times, for
/// every model and method and every form of the sample times.
mod windows {
    use super::amps;
    use swinging_spring::solver::spring::{PendulumParams, PendulumState};
    use swinging_spring::solver::trajectory::{
        compute, InitialState, Limits, Method, Model, Series, TimeSpec, TrajectoryRequest,
    };

    /// Same computation, same steps: equal to rounding.
    const ABS_SAME_MOTION: f64 = 1e-12;

    fn run(state: &InitialState, model: Model, method: Method, times: TimeSpec) -> Series {
        compute(
            &TrajectoryRequest {
                state: state.clone(),
                model,
                method: Some(method),
                times,
            },
            &Limits::default(),
        )
        .unwrap_or_else(|e| panic!("{model:?} {method:?}: {e}"))
        .series
    }

    fn bob() -> InitialState {
        let params = PendulumParams::new(9.81, 1.0, None).expect("spring");
        InitialState::Pendulum(
            PendulumState::new(params, [0.02, 0.0, 0.01, 0.0, 0.01, 0.0]).expect("state"),
        )
    }

    fn cases() -> Vec<(&'static str, InitialState, Model, Method)> {
        let a = InitialState::Amplitudes(amps((0.6, 0.0), (0.3, 0.1), (0.2, -0.1)));
        vec![
            ("analytic", a.clone(), Model::ThreeWave, Method::Analytic),
            ("numerical", a, Model::ThreeWave, Method::Numerical),
            ("bob analytic", bob(), Model::ThreeWave, Method::Analytic),
            ("bob numerical", bob(), Model::ThreeWave, Method::Numerical),
            ("cubic", bob(), Model::Cubic, Method::Numerical),
            ("full", bob(), Model::Full, Method::Numerical),
        ]
    }

    /// Every column of `window` against the rows of `whole` from `offset` on.
    fn assert_same_samples(label: &str, whole: &Series, offset: usize, window: &Series) {
        assert_eq!(whole.t.len(), window.t.len() + offset, "{label}: lengths");
        for (i, &t) in window.t.iter().enumerate() {
            let j = i + offset;
            assert_eq!(whole.t[j], t, "{label}: times");
            let mut worst = [
                (whole.a[j] - window.a[i]).norm(),
                (whole.b[j] - window.b[i]).norm(),
                (whole.c[j] - window.c[i]).norm(),
                (whole.phi[j] - window.phi[i]).abs(),
            ]
            .into_iter()
            .fold(0.0f64, f64::max);
            match (&whole.physical, &window.physical) {
                (Some(w), Some(v)) => {
                    worst = worst
                        .max((w.states[j] - v.states[i]).amax())
                        .max((w.energy[j] - v.energy[i]).abs())
                        .max((w.lz[j] - v.lz[i]).abs());
                }
                (None, None) => {}
                _ => panic!("{label}: bob columns in one series only"),
            }
            assert!(
                worst <= super::windows::ABS_SAME_MOTION,
                "{label}: at t = {t} the window differs from the run from 0 by {worst:e}"
            );
        }
    }

    #[test]
    fn explicit_times_after_zero_sample_the_motion_from_zero() {
        for (label, state, model, method) in cases() {
            for start in [0.5, 7.5, 20.0] {
                let window: Vec<f64> = [0.0, 0.25, 1.0, 3.3].iter().map(|d| start + d).collect();
                let mut from_zero = vec![0.0];
                from_zero.extend(&window);
                let whole = run(
                    &state,
                    model,
                    method,
                    TimeSpec::times(from_zero).expect("valid times"),
                );
                let part = run(
                    &state,
                    model,
                    method,
                    TimeSpec::times(window).expect("valid times"),
                );
                assert_same_samples(&format!("{label}, window at {start}"), &whole, 1, &part);
            }
        }
    }

    #[test]
    fn t_start_windows_sample_the_motion_from_zero() {
        for (label, state, model, method) in cases() {
            for (t_start, t_end, samples) in [(0.5, 4.5, 9u64), (7.5, 9.0, 4), (20.0, 21.0, 2)] {
                let part = run(
                    &state,
                    model,
                    method,
                    TimeSpec::uniform(t_start, t_end, samples).expect("valid times"),
                );
                assert_eq!(part.t.first(), Some(&t_start), "{label}: first sample");
                assert_eq!(part.t.last(), Some(&t_end), "{label}: last sample");
                let mut from_zero = vec![0.0];
                from_zero.extend(&part.t);
                let whole = run(
                    &state,
                    model,
                    method,
                    TimeSpec::times(from_zero).expect("valid times"),
                );
                assert_same_samples(&format!("{label}, t_start {t_start}"), &whole, 1, &part);
            }
            let part = run(
                &state,
                model,
                method,
                TimeSpec::periods(7.5, 1.5, 5).expect("valid times"),
            );
            assert_eq!(part.t.first(), Some(&7.5), "{label}: periods window start");
            let mut from_zero = vec![0.0];
            from_zero.extend(&part.t);
            let whole = run(
                &state,
                model,
                method,
                TimeSpec::times(from_zero).expect("valid times"),
            );
            assert_same_samples(&format!("{label}, periods from 7.5"), &whole, 1, &part);
        }
    }

    /// The analytic and the numerical three-wave series on windows that start
    /// at 0 and later: the same motion to ≤ 1e-9 in the amplitudes and φ.
    #[test]
    fn analytic_and_numerical_agree_on_windows() {
        let states = [
            amps((0.6, 0.0), (0.3, 0.1), (0.2, -0.1)),
            amps((0.2, 0.1), (-0.5, 0.3), (0.35, 0.2)),
            amps((-0.31, 0.44), (0.12, -0.05), (0.5, 0.27)),
        ];
        let mut worst: f64 = 0.0;
        for amplitudes in states {
            let state = InitialState::Amplitudes(amplitudes);
            for start in [0.0, 0.5, 7.5, 20.0] {
                let window = || TimeSpec::uniform(start, start + 10.0, 41).expect("valid times");
                let an = run(&state, Model::ThreeWave, Method::Analytic, window());
                let nu = run(&state, Model::ThreeWave, Method::Numerical, window());
                for i in 0..an.t.len() {
                    let d = [
                        (an.a[i] - nu.a[i]).norm(),
                        (an.b[i] - nu.b[i]).norm(),
                        (an.c[i] - nu.c[i]).norm(),
                        (an.phi[i] - nu.phi[i]).abs(),
                    ]
                    .into_iter()
                    .fold(0.0f64, f64::max);
                    assert!(d <= 1e-9, "window at {start}, t = {}: {d:e}", an.t[i]);
                    worst = worst.max(d);
                }
            }
        }
        println!("analytic vs numerical on windows: worst {worst:e}");
    }
}
