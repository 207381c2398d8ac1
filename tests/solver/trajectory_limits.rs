//! Trajectory sampling and the limits of a request, exactly: the times each
//! form of `times` gives, every refusal at its boundary (the value at the
//! limit accepted, just past it refused, naming the field; a form's own rules
//! when it is built, the state's and the limits' by `compute`), and the cost
//! model that refuses work predicted past the time budget.

use std::f64::consts::PI;
use swinging_spring::solver::trajectory::{
    compute, predicted_seconds, InitialState, Limits, Method, Model, TimeSpec, Trajectory,
    TrajectoryRequest,
};
use swinging_spring::solver::{Alpha, Envelope, InvalidInput, Invariants, SolverError};

/// A generic state (period about 9.1) and the homoclinic one (no period), at
/// `n ≠ 1` so that no frequency is 1 by chance.
fn generic() -> Invariants {
    Invariants::new(0.37, 0.1, 0.01).expect("invariants")
}

fn homoclinic() -> Invariants {
    Invariants::new(0.37, 0.0, 0.0).expect("invariants")
}

fn run(state: Invariants, times: TimeSpec, limits: &Limits) -> Result<Trajectory, SolverError> {
    compute(
        &TrajectoryRequest {
            state: InitialState::Invariants(state),
            model: Model::ThreeWave,
            method: Some(Method::Analytic),
            times,
        },
        limits,
    )
}

fn times(times: TimeSpec) -> Vec<f64> {
    run(generic(), times, &Limits::default())
        .expect("trajectory")
        .series
        .t
}

/// The field a refusal names.
fn refused(result: Result<Trajectory, SolverError>) -> &'static str {
    match result {
        Err(SolverError::Invalid(e)) => e.field,
        Err(e) => panic!("refused, but not as an invalid input: {e}"),
        Ok(t) => panic!("accepted: {} samples", t.series.t.len()),
    }
}

/// The field a form's refusal names when it is built.
fn refused_when_built(result: Result<TimeSpec, InvalidInput>) -> &'static str {
    match result {
        Err(e) => e.field,
        Ok(spec) => panic!("built: {spec:?}"),
    }
}

fn uniform(t_start: f64, t_end: f64, samples: u64) -> TimeSpec {
    TimeSpec::uniform(t_start, t_end, samples).expect("a valid window")
}

fn periods(t_start: f64, periods: f64, samples: u64) -> TimeSpec {
    TimeSpec::periods(t_start, periods, samples).expect("a valid window")
}

fn explicit(times: Vec<f64>) -> TimeSpec {
    TimeSpec::times(times).expect("valid times")
}

#[test]
fn sample_count_is_what_each_form_asks_for() {
    assert_eq!(explicit(vec![0.0, 1.0, 3.0]).sample_count(), 3);
    assert_eq!(uniform(0.0, 1.0, 17).sample_count(), 17);
    assert_eq!(periods(0.0, 2.0, 5).sample_count(), 5);
}

#[test]
fn uniform_times_are_evenly_spaced_and_end_exactly_at_t_end() {
    assert_eq!(
        times(uniform(0.0, 10.0, 11)),
        (0..=10).map(f64::from).collect::<Vec<_>>()
    );
    // 0.3 + 0.7 · 3/3 rounds to 0.9999999999999998: the last time is t_end itself.
    let t = times(uniform(0.3, 1.0, 4));
    assert_eq!(t.len(), 4);
    assert_eq!(t[0], 0.3);
    assert_eq!(t[1], 0.3 + 0.7 / 3.0);
    assert_eq!(t[2], 0.3 + 0.7 * 2.0 / 3.0);
    assert_eq!(t[3], 1.0);
    // One sample: t_start alone, whatever t_end.
    assert_eq!(times(uniform(5.0, 7.0, 1)), vec![5.0]);
    assert_eq!(times(uniform(5.0, 0.0, 1)), vec![5.0]);
}

#[test]
fn a_window_in_periods_spans_that_many_pulsation_periods() {
    let period = Envelope::new(&generic(), Alpha::default())
        .expect("envelope")
        .period
        .expect("a period");
    let t = times(periods(2.0, 1.5, 3));
    assert_eq!(t.len(), 3);
    assert_eq!(t[0], 2.0);
    assert!(
        (t[1] - (2.0 + 0.75 * period)).abs() <= 1e-12 * period,
        "{t:?}"
    );
    assert_eq!(t[2], 2.0 + 1.5 * period);
}

#[test]
fn explicit_times_are_taken_as_given() {
    let given = vec![0.0, 0.25, 3.0, 3.5];
    assert_eq!(times(explicit(given.clone())), given);
}

#[test]
fn times_outside_the_rules_are_refused_naming_their_field() {
    for (spec, field) in [
        // t_end must be finite and ≥ 0, even for one sample.
        (TimeSpec::uniform(0.0, f64::INFINITY, 1), "t_end"),
        (TimeSpec::uniform(0.0, -1.0, 1), "t_end"),
        (TimeSpec::uniform(0.0, f64::NAN, 3), "t_end"),
        (TimeSpec::uniform(2.0, 2.0, 3), "t_end"),
        (TimeSpec::uniform(f64::INFINITY, 1.0, 1), "t_start"),
        (TimeSpec::uniform(-1.0, 1.0, 2), "t_start"),
        (TimeSpec::uniform(0.0, 1.0, 0), "samples"),
        // Explicit times: at least one, finite, ≥ 0, strictly ascending.
        (TimeSpec::times(vec![]), "times"),
        (TimeSpec::times(vec![-0.5]), "times"),
        (TimeSpec::times(vec![f64::NAN]), "times"),
        (TimeSpec::times(vec![0.0, f64::NAN]), "times"),
        (TimeSpec::times(vec![0.0, f64::INFINITY]), "times"),
        (TimeSpec::times(vec![1.0, 1.0]), "times"),
        (TimeSpec::times(vec![1.0, 0.5]), "times"),
        // Periods: finite and > 0, even for one sample.
        (TimeSpec::periods(10.0, -1.0, 1), "periods"),
        (TimeSpec::periods(10.0, 0.0, 1), "periods"),
        (TimeSpec::periods(0.0, f64::INFINITY, 1), "periods"),
        (TimeSpec::periods(0.0, 1.0, 0), "samples"),
    ] {
        let label = format!("{spec:?}");
        assert_eq!(refused_when_built(spec), field, "{label}");
    }
    // The homoclinic orbit has no period to count in.
    let limits = Limits::default();
    assert_eq!(
        refused(run(homoclinic(), periods(0.0, 1.0, 2), &limits)),
        "periods"
    );
}

#[test]
fn the_sample_limit_admits_its_value_and_refuses_one_more() {
    let limits = Limits {
        max_samples: 5,
        ..Limits::default()
    };
    assert_eq!(
        run(generic(), uniform(0.0, 1.0, 5), &limits)
            .expect("at the limit")
            .series
            .t
            .len(),
        5
    );
    assert_eq!(
        refused(run(generic(), uniform(0.0, 1.0, 6), &limits)),
        "samples"
    );
    // Six explicit times: the count was set by `times`.
    let six = explicit(vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(refused(run(generic(), six, &limits)), "times");
}

/// The span limit counts pulsation periods, and at the homoclinic point (no
/// period) the EP period `2π/ω_P`.
#[test]
fn the_span_limit_counts_pulsation_periods_or_the_ep_period() {
    let limits = Limits {
        max_pulsation_periods: 10.0,
        ..Limits::default()
    };
    for state in [generic(), homoclinic()] {
        let envelope = Envelope::new(&state, Alpha::default()).expect("envelope");
        let reference = envelope.period.unwrap_or(2.0 * PI / envelope.ep_frequency);
        assert!(reference > 2.0, "{reference}");
        let within = explicit(vec![0.0, 9.99 * reference]);
        assert!(
            run(state, within, &limits).is_ok(),
            "{state:?}: 9.99 periods of {reference}"
        );
        let past = explicit(vec![0.0, 10.01 * reference]);
        assert_eq!(refused(run(state, past, &limits)), "times", "{state:?}");
        let past = uniform(0.0, 10.01 * reference, 2);
        assert_eq!(refused(run(state, past, &limits)), "t_end", "{state:?}");
    }
}

/// The cost model: 2 µs per sample, plus 25 µs per pulsation period of DOP853
/// on the three-wave equations, or 40 µs per pendular period on the cubic and
/// full models.
#[test]
fn predicted_cost_is_per_sample_plus_per_period_integrated() {
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    for (samples, method, model, periods, seconds) in [
        (1000, Method::Analytic, Model::ThreeWave, 500.0, 2e-3),
        (
            1000,
            Method::Numerical,
            Model::ThreeWave,
            500.0,
            2e-3 + 500.0 * 25e-6,
        ),
        (10, Method::Numerical, Model::ThreeWave, 3.0, 20e-6 + 75e-6),
        (
            1000,
            Method::Numerical,
            Model::Cubic,
            500.0,
            2e-3 + 500.0 * 40e-6,
        ),
        (
            1000,
            Method::Numerical,
            Model::Full,
            500.0,
            2e-3 + 500.0 * 40e-6,
        ),
        (10, Method::Numerical, Model::Full, 3.0, 20e-6 + 120e-6),
    ] {
        let predicted = predicted_seconds(samples, method, model, periods);
        assert!(
            close(predicted, seconds),
            "{samples} samples, {method:?}, {model:?}, {periods} periods: {predicted} s, not {seconds} s"
        );
    }
}

/// Work predicted past the time budget is refused before any of it is done;
/// within it, served.
#[test]
fn work_predicted_past_the_time_budget_is_refused() {
    // 100 analytic samples: 200 µs predicted.
    let spec = || uniform(0.0, 10.0, 100);
    let tight = Limits {
        time_budget_s: 199e-6,
        ..Limits::default()
    };
    assert_eq!(refused(run(generic(), spec(), &tight)), "t_end");
    let enough = Limits {
        time_budget_s: 201e-6,
        ..Limits::default()
    };
    assert!(run(generic(), spec(), &enough).is_ok());
}

/// The limits hold at their exact values: a span of exactly the limit and a
/// prediction of exactly the budget are admitted.
#[test]
fn a_span_or_a_cost_exactly_at_its_limit_is_admitted() {
    let limits = Limits {
        max_pulsation_periods: 10.0,
        ..Limits::default()
    };
    let envelope = Envelope::new(&generic(), Alpha::default()).expect("envelope");
    let period = envelope.period.expect("a period");
    let at_limit = explicit(vec![0.0, 10.0 * period]);
    assert!(run(generic(), at_limit, &limits).is_ok());
    let spec = || uniform(0.0, 10.0, 100);
    let exact = Limits {
        time_budget_s: predicted_seconds(100, Method::Analytic, Model::ThreeWave, 10.0 / period),
        ..Limits::default()
    };
    assert!(run(generic(), spec(), &exact).is_ok());
}

/// The integration's share of the cost counts the span in periods: 100
/// pulsation periods of DOP853 and 2 samples predict 2.504 ms.
#[test]
fn the_numerical_cost_counts_the_span_in_periods() {
    let envelope = Envelope::new(&generic(), Alpha::default()).expect("envelope");
    let period = envelope.period.expect("a period");
    let request = |budget: f64| {
        compute(
            &TrajectoryRequest {
                state: InitialState::Invariants(generic()),
                model: Model::ThreeWave,
                method: Some(Method::Numerical),
                times: uniform(0.0, 100.0 * period, 2),
            },
            &Limits {
                time_budget_s: budget,
                ..Limits::default()
            },
        )
    };
    assert!(request(2.6e-3).is_ok());
    assert_eq!(refused(request(2.4e-3)), "t_end");
}

/// The cubic and full models count their span in pendular periods `2π/ω_R`,
/// `ω_R = √(g/ℓ)`: exactly the limit is admitted, a little more refused.
#[test]
fn the_span_limit_of_the_bob_counts_pendular_periods() {
    use swinging_spring::solver::spring::{PendulumParams, PendulumState};
    let (g, length) = (9.81, 1.3);
    let params = PendulumParams::new(g, length, None).expect("a spring");
    let bob = PendulumState::new(params, [0.02, 0.0, 0.01, 0.0, 0.03, 0.0]).expect("a bob");
    let pendular = 2.0 * PI / (g / length).sqrt();
    let limits = Limits {
        max_pendular_periods: 10.0,
        ..Limits::default()
    };
    for model in [Model::Cubic, Model::Full] {
        let run = |t_end: f64| {
            compute(
                &TrajectoryRequest {
                    state: InitialState::Pendulum(bob),
                    model,
                    method: Some(Method::Numerical),
                    times: uniform(0.0, t_end, 2),
                },
                &limits,
            )
        };
        assert!(run(10.0 * pendular).is_ok(), "{model:?}: 10 periods");
        assert_eq!(refused(run(10.01 * pendular)), "t_end", "{model:?}");
    }
}

/// Invariants given alone start at the paper's turning point with real
/// phases and `C` signed by `H`; `H = +0` gives `C = +0`, never `−0`.
#[test]
fn the_turning_point_signs_c_by_h() {
    use swinging_spring::solver::trajectory::amplitudes_at_turning_point;
    for (h, negative) in [(0.0, false), (0.004, false), (-0.004, true)] {
        let state = Invariants::new(0.37, 0.1, h).expect("invariants");
        let c = amplitudes_at_turning_point(&state).expect("amplitudes").c();
        assert_eq!(c.re.is_sign_negative(), negative, "h = {h}: C = {c}");
        assert_eq!(c.im, 0.0);
    }
}
