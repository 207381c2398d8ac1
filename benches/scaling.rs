//! How cost grows with the work of a request: samples of the analytic
//! trajectory, periods of a DOP853 integration, points of a map. The lines in
//! BENCHMARKS.md are fitted to these points.
//! Run: `cargo bench --bench scaling`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use swinging_spring::solver::map::map;
use swinging_spring::solver::trajectory::{
    compute, InitialState, Limits, Method, Model, TimeSpec, TrajectoryRequest,
};
use swinging_spring::solver::{h_max, Alpha, Invariants, Scale};

fn bench(c: &mut Criterion) {
    let limits = Limits::default();
    let invariants = Invariants::new(1.0, 0.3, 0.5 * h_max(1.0, 0.3)).expect("valid");
    let request = |method, periods: f64, samples| TrajectoryRequest {
        state: InitialState::Invariants(invariants),
        model: Model::ThreeWave,
        method: Some(method),
        times: TimeSpec::periods(0.0, periods, samples).expect("valid times"),
    };
    let mut group = c.benchmark_group("analytic trajectory, 10 periods, by samples");
    group.sample_size(10);
    for samples in [1_000u64, 10_000, 100_000] {
        let r = request(Method::Analytic, 10.0, samples);
        group.bench_with_input(BenchmarkId::from_parameter(samples), &r, |b, r| {
            b.iter(|| black_box(compute(black_box(r), &limits).expect("trajectory")))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("DOP853 three-wave, 100 samples, by periods");
    group.sample_size(10);
    for periods in [10.0f64, 100.0, 1000.0] {
        let r = request(Method::Numerical, periods, 100);
        group.bench_with_input(BenchmarkId::from_parameter(periods), &r, |b, r| {
            b.iter(|| black_box(compute(black_box(r), &limits).expect("trajectory")))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("map, by grid side");
    group.sample_size(10);
    for side in [50u64, 100, 200, 400] {
        group.bench_with_input(BenchmarkId::from_parameter(side), &side, |b, &side| {
            b.iter(|| black_box(map(Scale::ONE, side, side, Alpha::default()).expect("map")))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
