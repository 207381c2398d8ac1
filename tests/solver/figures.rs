//! What the time and bloom figures sample: the span in periods, the number of
//! samples, uniform times from 0, and amplitudes that keep the state's
//! invariants. Each expected value is derived from the envelope the solver
//! reports for the same state, so the tests pin the rules, not numbers.

use swinging_spring::solver::figures::{
    bloom, periods_within, time_plot, AmplitudeSamples, BLOOM_SAMPLES, BLOOM_SAMPLES_PER_PERIOD,
    MAX_BLOOM_PERIODS, MAX_TIME_PLOT_PERIODS, TIME_PLOT_SAMPLES,
};
use swinging_spring::solver::{h_max, Invariants, SolverError};

fn state(n: f64, j: f64, u: f64) -> Invariants {
    Invariants::new(n, j, u * h_max(n, j)).expect("a valid state")
}

/// The field an error names, when it is the caller's input.
fn field(error: SolverError) -> &'static str {
    match error {
        SolverError::Invalid(invalid) => invalid.field,
        other => panic!("not an input error: {other}"),
    }
}

/// Uniform times `t_i = t_end·i/(count−1)` from 0 to exactly `t_end`, and
/// `|A|, |B|, |C|` keeping `N = |A|²+|B|²+2|C|²` and `J = |A|²−|B|²`.
fn assert_samples(samples: &AmplitudeSamples, inv: &Invariants, t_end: f64, count: usize) {
    let t = &samples.t;
    assert_eq!(t.len(), count);
    assert_eq!(samples.phi.len(), count);
    assert_eq!(t[0], 0.0);
    // `t_end·(count−1)/(count−1)`: two roundings.
    assert!((t[count - 1] - t_end).abs() <= 2.0 * f64::EPSILON * t_end);
    let step = t_end / (count - 1) as f64;
    for (i, &ti) in t.iter().enumerate() {
        assert!(
            (ti - step * i as f64).abs() <= 1e-13 * t_end,
            "t[{i}] = {ti}"
        );
    }
    let [a, b, c] = &samples.abs;
    for i in [0, 1, count / 3, count - 1] {
        let (a2, b2, c2) = (a[i] * a[i], b[i] * b[i], c[i] * c[i]);
        let tol = 1e-12 * inv.n();
        assert!(
            (a2 + b2 + 2.0 * c2 - inv.n()).abs() <= tol,
            "N at sample {i}"
        );
        assert!((a2 - b2 - inv.j()).abs() <= tol, "J at sample {i}");
    }
}

#[test]
fn periods_are_checked_to_lie_in_zero_to_the_maximum() {
    for max in [MAX_TIME_PLOT_PERIODS, MAX_BLOOM_PERIODS] {
        for periods in [f64::MIN_POSITIVE, 0.75, max.next_down(), max] {
            assert_eq!(periods_within(periods, max).ok(), Some(periods));
        }
        for periods in [0.0, -0.0, -1.0, max.next_up(), f64::INFINITY, f64::NAN] {
            let error = periods_within(periods, max).expect_err("out of range");
            assert_eq!(error.field, "periods", "{periods}");
        }
    }
}

#[test]
fn a_time_plot_spans_its_periods_with_a_fixed_number_of_samples() {
    for (inv, periods) in [
        (state(1.0, 0.3, 0.4), 3.0),
        (state(0.02, -0.005, -0.9), 0.5),
        (state(7.0, 0.0, 0.6), MAX_TIME_PLOT_PERIODS),
    ] {
        let figure = time_plot(&inv, periods).expect("a time plot");
        let period = figure.envelope.period.expect("a pulsation period");
        assert_eq!(figure.periods, periods);
        assert_samples(&figure.samples, &inv, periods * period, TIME_PLOT_SAMPLES);
    }
    // The homoclinic orbit has no pulsation period: the EP period instead.
    let inv = Invariants::new(1.0, 0.0, 0.0).expect("valid");
    let figure = time_plot(&inv, 2.0).expect("a time plot");
    let ep_period = 2.0 * std::f64::consts::PI / figure.envelope.ep_frequency;
    assert_samples(&figure.samples, &inv, 2.0 * ep_period, TIME_PLOT_SAMPLES);
    assert_eq!(
        field(time_plot(&inv, MAX_TIME_PLOT_PERIODS.next_up()).expect_err("too long")),
        "periods"
    );
}

#[test]
fn a_bloom_turns_about_half_a_revolution_unless_told_otherwise() {
    // By default ⌈π/|Δφ|⌉ pulsations, at most the maximum.
    for inv in [
        state(1.0, 0.3, 0.4),
        state(1.0, -0.3, 0.4),
        state(3.0, 0.01, 0.2),
    ] {
        let figure = bloom(&inv, None).expect("a bloom");
        let turn = figure.envelope.precession_rad.abs();
        let expected = (std::f64::consts::PI / turn).ceil().min(MAX_BLOOM_PERIODS);
        assert_eq!(figure.periods, expected, "Δφ = {turn}");
    }
    // A precession so slow that half a turn would take more: the maximum.
    let slow = state(1.0, 1e-6, 0.5);
    assert_eq!(
        bloom(&slow, None).expect("a bloom").periods,
        MAX_BLOOM_PERIODS
    );
    // No precession (J = 0): two pulsations.
    assert_eq!(
        bloom(&state(1.0, 0.0, 0.5), None).expect("a bloom").periods,
        2.0
    );
    // The homoclinic orbit has nothing to draw; the error names `j`.
    let homoclinic = Invariants::new(1.0, 0.0, 0.0).expect("valid");
    assert_eq!(field(bloom(&homoclinic, None).expect_err("no bloom")), "j");
    assert_eq!(
        field(bloom(&slow, Some(0.0)).expect_err("no periods")),
        "periods"
    );
}

#[test]
fn a_bloom_has_its_samples_per_period_within_bounds() {
    let inv = state(1.0, 0.3, 0.4);
    let (fewest, most) = BLOOM_SAMPLES;
    for (periods, count) in [
        // 0.5 × 200 = 100 samples: raised to the fewest.
        (0.5, fewest),
        (3.0, (3.0 * BLOOM_SAMPLES_PER_PERIOD) as usize),
        (7.25, (7.25 * BLOOM_SAMPLES_PER_PERIOD) as usize),
        // 200 × 200 = 40 000: the most.
        (MAX_BLOOM_PERIODS, most),
    ] {
        let figure = bloom(&inv, Some(periods)).expect("a bloom");
        let period = figure.envelope.period.expect("a pulsation period");
        assert_eq!(figure.periods, periods);
        assert_samples(&figure.samples, &inv, periods * period, count);
    }
    assert!(
        (MAX_BLOOM_PERIODS * BLOOM_SAMPLES_PER_PERIOD) as usize <= most,
        "the most samples of a bloom are reached only at the most periods"
    );
}

/// The bloom's radius is the swing's semi-major axis `|A| + |B|`: the same
/// as the `a_major` of a trajectory sampled at the bloom's times.
#[test]
fn the_bloom_radius_is_the_trajectory_s_semi_major_axis() {
    use swinging_spring::solver::trajectory::{
        amplitudes_at_turning_point, compute, InitialState, Limits, Model, TimeSpec,
        TrajectoryRequest,
    };
    let inv = state(1.0, 0.3, 0.5);
    let figure = bloom(&inv, Some(2.0)).expect("bloom");
    let radius = figure.samples.semi_major();
    let times = figure.samples.t.clone();
    let count = times.len();
    let trajectory = compute(
        &TrajectoryRequest {
            state: InitialState::Amplitudes(amplitudes_at_turning_point(&inv).expect("amplitudes")),
            model: Model::ThreeWave,
            method: None,
            times: TimeSpec::times(times).expect("ascending times"),
        },
        &Limits::default(),
    )
    .expect("trajectory");
    let series = &trajectory.series;
    assert_eq!(radius.len(), count);
    for i in [0, 1, count / 3, count / 2, count - 1] {
        let a_major = series.a[i].norm() + series.b[i].norm();
        assert!(
            (radius[i] - a_major).abs() <= 1e-13,
            "sample {i}: {} vs {a_major}",
            radius[i]
        );
    }
    // It pulsates: between its extremes by the factor of the envelope.
    let (lo, hi) = radius
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &r| {
            (lo.min(r), hi.max(r))
        });
    assert!(hi - lo > 0.1 * hi, "{lo}..{hi}");
}
