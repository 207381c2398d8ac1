//! Cost of trajectories: the analytic three-wave solution, DOP853 on the
//! three-wave equations, and DOP853 on the full elastic pendulum. Each group
//! reports time per call and, via its throughput, per sample.
//! Run: `cargo bench --bench trajectory`.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use std::f64::consts::PI;
use swinging_spring::solver::spring::{PendulumParams, PendulumState};
use swinging_spring::solver::trajectory::{
    compute, InitialState, Limits, Method, Model, TimeSpec, TrajectoryRequest,
};
use swinging_spring::solver::{h_max, Invariants};

fn bench(c: &mut Criterion) {
    let limits = Limits::default();
    let invariants = Invariants::new(1.0, 0.3, 0.5 * h_max(1.0, 0.3)).expect("valid");
    let three_wave = |method, samples| TrajectoryRequest {
        state: InitialState::Invariants(invariants),
        model: Model::ThreeWave,
        method: Some(method),
        times: TimeSpec::periods(0.0, 10.0, samples).expect("valid times"),
    };
    let params = PendulumParams::new(9.81, 1.0, None).expect("valid");
    let bob = PendulumState::new(params, [0.05, -0.02, 0.01, 0.03, 0.12, -0.02]).expect("valid");
    let full = TrajectoryRequest {
        state: InitialState::Pendulum(bob),
        model: Model::Full,
        method: None,
        times: TimeSpec::uniform(0.0, 100.0 * 2.0 * PI / params.omega_r(), 1000)
            .expect("valid times"),
    };
    let cases = [
        (
            "three-wave analytic, 10 periods",
            three_wave(Method::Analytic, 10_000),
            10_000,
        ),
        (
            "three-wave DOP853, 10 periods",
            three_wave(Method::Numerical, 100),
            100,
        ),
        ("full pendulum DOP853, 100 pendular periods", full, 1000),
    ];
    for (name, request, samples) in cases {
        let mut group = c.benchmark_group(name);
        group.throughput(Throughput::Elements(samples));
        group.bench_function(format!("{samples} samples"), |b| {
            b.iter(|| black_box(compute(black_box(&request), &limits).expect("trajectory")))
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
