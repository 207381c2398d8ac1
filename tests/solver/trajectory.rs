//! Trajectories: analytic against numerical and against the mpmath reference
//! (`tests/data/trajectory_reference.csv`), invariants along them, degenerate
//! cases, physical models.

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
