//! Trajectories: analytic against numerical and against the mpmath reference
//! (`tests/data/trajectory_reference.csv`), invariants along them, degenerate
//! cases, physical models.

use crate::tolerances::{ABS_INVARIANT_DRIFT, ABS_TRAJECTORY};
use num_complex::Complex64;
use swinging_spring::solver::trajectory::{
    compute, InitialState, Limits, Method, Model, TimeSpec, TrajectoryRequest,
};
use swinging_spring::solver::Amplitudes;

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
            times: TimeSpec::Uniform { t_end, samples },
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
                    times: TimeSpec::Times(times.clone()),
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
        let d0 =
            (an.a[0] - state.a).norm() + (an.b[0] - state.b).norm() + (an.c[0] - state.c).norm();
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
