//! Properties of the envelope over random valid states (proptest): no error,
//! finite outputs, the ranges of `P`, `Δφ` and the roots, the sign convention,
//! sign and scale invariances, and states built from random amplitudes.

use crate::tolerances::{
    ABS_PRECESSION_BOUND_CORNER_RAD, ABS_PRECESSION_BOUND_RAD, ABS_SIGN_SYMMETRY_RAD,
    REL_SCALE_INVARIANCE,
};
use num_complex::Complex64;
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;
use swinging_spring::solver::trajectory::amplitudes_at_turning_point;
use swinging_spring::solver::trajectory::analytic::AnalyticThreeWave;
use swinging_spring::solver::{h_max, Alpha, Amplitudes, Envelope, Invariants};

const CASES: u32 = 512;

fn envelope(n: f64, j: f64, h: f64) -> Result<Envelope, TestCaseError> {
    let inv = Invariants::new(n, j, h)
        .map_err(|e| TestCaseError::fail(format!("Invariants::new({n:e}, {j:e}, {h:e}): {e}")))?;
    Envelope::new(&inv, Alpha::default())
        .map_err(|e| TestCaseError::fail(format!("Envelope::new({n:e}, {j:e}, {h:e}): {e}")))
}

/// Every `f64` output of the envelope, with its name (`Option`s when `Some`).
fn outputs(env: &Envelope) -> Vec<(&'static str, f64)> {
    let a = &env.approximations;
    let mut out = vec![
        ("h_max", env.h_max),
        ("c1_sq", env.c1_sq),
        ("c2_sq", env.c2_sq),
        ("c3_sq", env.c3_sq),
        ("p", env.p),
        ("p_approx", env.p_approx),
        ("frequency", env.frequency),
        ("ep_frequency", env.ep_frequency),
        ("precession_rad", env.precession_rad),
        ("precession_rate", env.precession_rate),
        ("m", env.m),
        ("approximations.dgc", a.dgc),
        ("approximations.alternative", a.alternative),
        ("approximations.optimal", a.optimal),
        ("approximations.appendix_c", a.appendix_c),
    ];
    for (name, value) in [
        ("period", env.period),
        ("k_complete", env.k_complete),
        ("approximations.elliptic_parabolic", a.elliptic_parabolic),
    ] {
        if let Some(v) = value {
            out.push((name, v));
        }
    }
    out
}

/// `|a − b| ≤ tol · |b|` (or `a == b`, which also covers infinities).
fn close_rel(a: f64, b: f64, tol: f64) -> bool {
    a == b || (a - b).abs() <= tol * b.abs()
}

/// The single-state properties: finiteness, ranges, sign convention and sign
/// invariances.
fn check_state(n: f64, j: f64, h: f64) -> Result<Envelope, TestCaseError> {
    check_state_within(n, j, h, ABS_PRECESSION_BOUND_RAD)
}

/// [`check_state`] with a given bound on `|Δφ| − π/2`.
fn check_state_within(n: f64, j: f64, h: f64, bound: f64) -> Result<Envelope, TestCaseError> {
    let env = envelope(n, j, h)?;
    let at = format!("(n, j, h) = ({n:e}, {j:e}, {h:e})");
    for (name, value) in outputs(&env) {
        prop_assert!(value.is_finite(), "{at}: {name} = {value}");
    }
    prop_assert!((0.0..=1.0).contains(&env.p), "{at}: P = {}", env.p);
    prop_assert!(
        env.precession_rad.abs() <= FRAC_PI_2 + bound,
        "{at}: Δφ = {}",
        env.precession_rad
    );
    prop_assert!(
        env.c1_sq >= env.c2_sq && env.c2_sq >= env.c3_sq && env.c3_sq >= 0.0,
        "{at}: roots {:e} {:e} {:e}",
        env.c1_sq,
        env.c2_sq,
        env.c3_sq
    );

    // Sign convention: Δφ(−j, h) = Δφ(j, −h) = −Δφ(j, h).
    let flip_j = envelope(n, -j, h)?;
    // At j = h = 0 (homoclinic) the convention reports +π/2 for either signed
    // zero of j, so the j-flip is no antisymmetry there.
    if !(j == 0.0 && h == 0.0) {
        prop_assert!(
            (flip_j.precession_rad + env.precession_rad).abs() <= ABS_SIGN_SYMMETRY_RAD,
            "{at}: Δφ(−j, h) = {:e}, Δφ(j, h) = {:e}",
            flip_j.precession_rad,
            env.precession_rad
        );
    }
    prop_assert_eq!(flip_j.p, env.p, "{}: P(−j, h)", &at);
    prop_assert_eq!(flip_j.period, env.period, "{}: T(−j, h)", &at);
    // At h = 0 the convention reports sign(j)·π/2 for h = +0 and h = −0 alike.
    let flip_h = envelope(n, j, -h)?;
    if h != 0.0 {
        prop_assert!(
            (flip_h.precession_rad + env.precession_rad).abs() <= ABS_SIGN_SYMMETRY_RAD,
            "{at}: Δφ(j, −h) = {:e}, Δφ(j, h) = {:e}",
            flip_h.precession_rad,
            env.precession_rad
        );
        prop_assert!(
            (flip_h.precession_rad - flip_j.precession_rad).abs() <= ABS_SIGN_SYMMETRY_RAD,
            "{at}: Δφ(j, −h) = {:e} ≠ Δφ(−j, h) = {:e}",
            flip_h.precession_rad,
            flip_j.precession_rad
        );
    }
    prop_assert_eq!(flip_h.p, env.p, "{}: P(j, −h)", &at);
    prop_assert_eq!(flip_h.period, env.period, "{}: T(j, −h)", &at);
    Ok(env)
}

/// Scale invariance: `(n, j, h) → (s² n, s² j, s³ h)` leaves `P` and `Δφ`
/// unchanged and multiplies `T` by `1/s`, to `tol` (relative; absolute for `Δφ`
/// in radians).
fn check_scaling(n: f64, j: f64, h: f64, s: f64, tol: f64) -> Result<(), TestCaseError> {
    let env = envelope(n, j, h)?;
    let (n2, j2, h2) = (s * s * n, s * s * j, s * s * s * h);
    // Rounding of s³ h can put |h2| an ulp or two above h_max(n2, j2) when
    // |h| = h_max; the state is then on the edge all the same.
    let h_edge = h_max(n2, j2);
    let h2 = h2.clamp(-h_edge, h_edge);
    let scaled = envelope(n2, j2, h2)?;
    let at = format!("(n, j, h) = ({n:e}, {j:e}, {h:e}), s = {s}");
    prop_assert!(
        (scaled.p - env.p).abs() <= tol,
        "{at}: P {:e} → {:e}",
        env.p,
        scaled.p
    );
    prop_assert!(
        (scaled.precession_rad - env.precession_rad).abs() <= tol,
        "{at}: Δφ {:e} → {:e}",
        env.precession_rad,
        scaled.precession_rad
    );
    match (env.period, scaled.period) {
        (Some(t), Some(t2)) => prop_assert!(
            close_rel(t2, t / s, tol),
            "{at}: T {t:e} → {t2:e}, want {:e} (rel err {:e})",
            t / s,
            (t2 - t / s) / (t / s)
        ),
        (None, None) => {}
        (t, t2) => prop_assert!(false, "{at}: T {t:?} → {t2:?}"),
    }
    Ok(())
}

/// `n` log-uniform in `[1e-3, 1e3]`.
fn any_n() -> impl Strategy<Value = f64> {
    (-3.0..=3.0f64).prop_map(|e| 10f64.powf(e))
}

/// `(n, j, h)` with `j = n u`, `h = v h_max(n, j)`, `u, v` uniform in `[−1, 1]`.
fn interior_state() -> impl Strategy<Value = (f64, f64, f64)> {
    (any_n(), -1.0..=1.0f64, -1.0..=1.0f64).prop_map(|(n, u, v)| {
        let j = n * u;
        (n, j, v * h_max(n, j))
    })
}

fn edge_value() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(1.0), Just(-1.0), Just(-0.0)]
}

/// `(n, j, h)` on the edges of the domain: `u ∈ {0, ±1}` and/or `v ∈ {0, ±1}`.
fn edge_state() -> impl Strategy<Value = (f64, f64, f64)> {
    let uv = prop_oneof![
        (edge_value(), -1.0..=1.0f64),
        (-1.0..=1.0f64, edge_value()),
        (edge_value(), edge_value()),
    ];
    (any_n(), uv).prop_map(|(n, (u, v))| {
        let j = n * u;
        (n, j, v * h_max(n, j))
    })
}

/// A signed magnitude `±10^{−e}`, `e` uniform in `[0, 330]` (down to
/// subnormal and zero).
fn tiny_fraction() -> impl Strategy<Value = f64> {
    (0.0..=330.0f64, any::<bool>()).prop_map(|(e, neg)| {
        let x = 10f64.powf(-e);
        if neg {
            -x
        } else {
            x
        }
    })
}

/// `(n, j, h)` anywhere in the accepted `n` range with `j/n` and `h/h_max`
/// anywhere from 1 down to zero: the homoclinic corner and the edges at every
/// scale (where schema fuzzing found `cel` failing to converge).
fn extreme_state() -> impl Strategy<Value = (f64, f64, f64)> {
    (-100.0..=100.0f64, tiny_fraction(), tiny_fraction()).prop_map(|(e, u, v)| {
        let n = 10f64.powf(e);
        // |j|/n below 1e-300 is refused (tested on its own); 0 is kept.
        let u = if u.abs() < 1e-300 { 0.0 } else { u };
        let j = n * u;
        (n, j, v * h_max(n, j))
    })
}

/// A complex amplitude: zero sometimes, otherwise components of magnitude
/// log-uniform in `[1e-3, 10]` with random signs (or a zero component).
fn amplitude() -> impl Strategy<Value = Complex64> {
    let component = prop_oneof![
        1 => Just(0.0),
        6 => (-3.0..=1.0f64, any::<bool>()).prop_map(|(e, neg)| {
            let x = 10f64.powf(e);
            if neg { -x } else { x }
        }),
    ];
    prop_oneof![
        1 => Just(Complex64::new(0.0, 0.0)),
        5 => (component.clone(), component).prop_map(|(re, im)| Complex64::new(re, im)),
    ]
}

/// Found by schema fuzzing: `m` within 1e-300 of 1, where `ellip::cel` does not
/// converge (Carlson's form is used there). The fuzzer's own state has
/// `|j|/n` below 1e-300 and is refused; the same corner above that bound works.
#[test]
fn next_to_the_homoclinic_orbit_at_large_n() {
    let (n, h) = (3.685812287953834e16, 1.5712215235533799e-87);
    assert!(Invariants::new(n, 8.635057128249813e-303, h).is_err());
    for j in [n * 1e-300, n * 1e-250, n * 1e-120] {
        let inv = Invariants::new(n, j, h).expect("valid");
        let env = Envelope::new(&inv, Alpha::default()).expect("envelope");
        assert!(env.precession_rad.is_finite() && env.p.is_finite());
        swinging_spring::solver::ExactForms::new(&inv).expect("exact forms");
    }
}

/// Found by the property test below: `J/N` below 1e-300 (subnormal once `N` is
/// reduced) gave Δφ 5e-4 rad off at `h = 0`, or no `K` at all; such states are
/// refused, and the smallest accepted ratio gives the `h = 0` value `±π/2`.
#[test]
fn j_over_n_below_the_resolution_of_doubles_is_refused() {
    for (n, j) in [
        (2.415331847271884e54, 3.329397644430847e-267),
        (1.0, 1e-320),
        (1.0, -5e-324),
    ] {
        let err = Invariants::new(n, j, 0.0).expect_err("refused");
        assert_eq!(err.field, "j", "{err}");
    }
    for (n, j) in [(1.0, 1e-300), (3.0e-72, -2e-320), (1e100, 1e-200)] {
        let env = Envelope::new(
            &Invariants::new(n, j, 0.0).expect("valid"),
            Alpha::default(),
        )
        .expect("envelope");
        assert!(
            (env.precession_rad - j.signum() * FRAC_PI_2).abs() <= ABS_PRECESSION_BOUND_CORNER_RAD,
            "(n, j) = ({n:e}, {j:e}): Δφ = {}",
            env.precession_rad
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: CASES,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn interior_states_are_well_behaved((n, j, h) in interior_state()) {
        check_state(n, j, h)?;
    }

    #[test]
    fn extreme_states_are_well_behaved((n, j, h) in extreme_state()) {
        check_state_within(n, j, h, ABS_PRECESSION_BOUND_CORNER_RAD)?;
    }

    #[test]
    fn edge_states_are_well_behaved((n, j, h) in edge_state()) {
        check_state(n, j, h)?;
    }

    #[test]
    fn interior_states_are_scale_invariant(
        (n, j, h) in interior_state(),
        s in (-1.0..=1.0f64).prop_map(|e| 10f64.powf(e)),
    ) {
        check_scaling(n, j, h, s, REL_SCALE_INVARIANCE)?;
    }

    /// With `s` a power of two the scaled state is exact, and so is the
    /// invariance (the solver reduces by powers of two internally).
    #[test]
    fn edge_states_are_exactly_scale_invariant(
        (n, j, h) in edge_state(),
        k in -3i32..=3,
    ) {
        check_scaling(n, j, h, 2f64.powi(k), 0.0)?;
    }

    #[test]
    fn random_amplitudes_give_finite_envelopes(
        a in amplitude(),
        b in amplitude(),
        c in amplitude(),
    ) {
        prop_assume!(a.norm_sqr() + b.norm_sqr() + c.norm_sqr() > 0.0);
        let amps = Amplitudes::new(a, b, c)
            .map_err(|e| TestCaseError::fail(format!("Amplitudes::new({a}, {b}, {c}): {e}")))?;
        let inv = amps
            .invariants()
            .map_err(|e| TestCaseError::fail(format!("invariants of ({a}, {b}, {c}): {e}")))?;
        let env = check_state(inv.n(), inv.j(), inv.h())?;
        prop_assert_eq!(env.invariants, inv);
    }
}

/// Found by schema fuzzing (`POST /trajectory`, a 500): amplitudes whose `J/N`
/// (3e-239) makes `m = 1 − 2|J|/N` round to 1 while `1 − m` is still known
/// from the roots. The analytic solution must start from them, not refuse
/// `m = 1`, and keep `|C|²` between the roots.
#[test]
fn analytic_solution_with_m_rounding_to_one() {
    let amps = Amplitudes::new(
        Complex64::new(-5.855847492541049e-263, 0.0),
        Complex64::new(3.9962826996377366e-103, 0.0),
        Complex64::new(5.0223996394000216e16, 0.0),
    )
    .expect("valid amplitudes");
    let solution = AnalyticThreeWave::new(&amps).expect("analytic solution");
    let n = amps.invariants().expect("invariants").n();
    for t in [0.0, 1e-17, 1e-16, 3e-15] {
        let point = solution.at(t).expect("a point");
        let values = [point.a, point.b, point.c];
        assert!(
            values.iter().all(|z| z.re.is_finite() && z.im.is_finite()) && point.phi.is_finite(),
            "t = {t}: {point:?}"
        );
        let c_sq = point.c.norm_sqr();
        assert!(
            c_sq <= 0.5 * n * (1.0 + 1e-15),
            "t = {t}: |C|² = {c_sq:e} > N/2"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: CASES,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// The analytic solution from the paper's initial condition of any
    /// accepted state (edges and corners at every scale) is finite over a
    /// pulsation and conserves `N` to rounding.
    #[test]
    fn analytic_solutions_of_extreme_states_are_finite((n, j, h) in extreme_state()) {
        let inv = Invariants::new(n, j, h).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let amps = amplitudes_at_turning_point(&inv)
            .map_err(|e| TestCaseError::fail(format!("({n:e}, {j:e}, {h:e}): {e}")))?;
        let solution = AnalyticThreeWave::new(&amps)
            .map_err(|e| TestCaseError::fail(format!("({n:e}, {j:e}, {h:e}): {e}")))?;
        let period = Envelope::new(&inv, Alpha::default())
            .map_err(|e| TestCaseError::fail(e.to_string()))?
            .period;
        let span = period.filter(|p| p.is_finite()).unwrap_or(1.0 / n.sqrt());
        for k in 0..=4 {
            let t = span * f64::from(k) / 4.0;
            let point = solution
                .at(t)
                .map_err(|e| TestCaseError::fail(format!("({n:e}, {j:e}, {h:e}) at {t:e}: {e}")))?;
            let n_t = point.a.norm_sqr() + point.b.norm_sqr() + 2.0 * point.c.norm_sqr();
            prop_assert!(
                (n_t - n).abs() <= 1e-12 * n,
                "({:e}, {:e}, {:e}) at t = {:e}: N = {:e}", n, j, h, t, n_t
            );
        }
    }
}
