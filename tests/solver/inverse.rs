//! The inverse problem: the paper's Fig. Blooms targets, a round trip over a
//! grid of targets, the edges, and the approximate formula's error table.

use swinging_spring::solver::inverse::{inverse_approximate, inverse_exact, InverseError, Target};
use swinging_spring::solver::trajectory::amplitudes_at_turning_point;
use swinging_spring::solver::{Alpha, Envelope, Scale};

/// The exact forward solve from the initial amplitudes the service returns
/// (`|C(0)|² = C2²`, real phases): `(P, Δφ)`.
fn achieved(inv: &swinging_spring::solver::Invariants) -> (f64, f64) {
    let amps = amplitudes_at_turning_point(inv).expect("amplitudes");
    let env =
        Envelope::new(&amps.invariants().expect("invariants"), Alpha::default()).expect("envelope");
    (env.p, env.precession_rad)
}

#[test]
fn fig_blooms_targets() {
    for deg in [10.0f64, 20.0, 30.0, 45.0, 60.0, 90.0] {
        let target = Target::new(0.9, deg.to_radians()).expect("target");
        let approx =
            inverse_approximate(Scale::ONE, target, Alpha::default()).expect("inside the domain");
        let (p, _) = achieved(&approx.invariants);
        assert!((p - 0.9).abs() <= 0.02 * 0.9, "{deg}°: approximate P = {p}");
        let exact = inverse_exact(Scale::ONE, target, Alpha::default()).expect("exact");
        let (p, d) = achieved(&exact.invariants);
        assert!(
            (p - 0.9).abs() <= 1e-10 && (d - deg.to_radians()).abs() <= 1e-10,
            "{deg}°: {p}, {d}"
        );
    }
}

#[test]
fn exact_inverse_round_trips_over_a_grid() {
    let mut worst: f64 = 0.0;
    let mut worst_direct: f64 = 0.0;
    let mut worst_at = String::new();
    let mut most_iterations = 0;
    let mut total_iterations = 0;
    let (mut approx_outside, mut approx_total) = (0, 0);
    let (mut approx_dp, mut approx_dphi): (f64, f64) = (0.0, 0.0);
    println!("approximate inverse by P: P | max |ΔP| | max |Δ(Δφ)| (deg) | outside the domain");
    for &p in &[
        0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999,
    ] {
        let (mut row_dp, mut row_dphi, mut row_out, mut row_n): (f64, f64, u32, u32) =
            (0.0, 0.0, 0, 0);
        for &deg in &[
            0.5, 1.0, 5.0, 10.0, 20.0, 30.0, 45.0, 60.0, 75.0, 85.0, 89.0, 89.9, -30.0,
        ] {
            let target = Target::new(p, f64::to_radians(deg)).expect("target");
            let exact = inverse_exact(Scale::ONE, target, Alpha::default())
                .unwrap_or_else(|e| panic!("P={p} Δφ={deg}°: {e}"));
            let (ap, ad) = achieved(&exact.invariants);
            let err = (ap - p).abs().max((ad - target.precession_rad()).abs());
            if err > worst {
                worst_at = format!("P={p} Δφ={deg}°");
            }
            worst = worst.max(err);
            // On the invariants themselves (no rounding through amplitudes).
            let env = Envelope::new(&exact.invariants, Alpha::default()).expect("envelope");
            let direct = (env.p - p)
                .abs()
                .max((env.precession_rad - target.precession_rad()).abs());
            worst_direct = worst_direct.max(direct);
            assert!(direct <= 1e-12, "P={p} Δφ={deg}°: residual {direct:e}");
            most_iterations = most_iterations.max(exact.iterations);
            total_iterations += exact.iterations;
            assert!(
                err <= 1e-10,
                "P={p} Δφ={deg}°: achieved ({ap}, {ad}), error {err:e}"
            );
            approx_total += 1;
            match inverse_approximate(Scale::ONE, target, Alpha::default()) {
                Ok(a) => {
                    let (ap, ad) = achieved(&a.invariants);
                    approx_dp = approx_dp.max((ap - p).abs());
                    approx_dphi = approx_dphi.max((ad - target.precession_rad()).abs());
                    row_dp = row_dp.max((ap - p).abs());
                    row_dphi = row_dphi.max((ad - target.precession_rad()).abs());
                }
                Err(InverseError::OutsideDomain { .. }) => {
                    approx_outside += 1;
                    row_out += 1;
                }
                Err(e) => panic!("{e}"),
            }
            row_n += 1;
        }
        println!(
            "  {p} | {row_dp:.4} | {:.3} | {row_out}/{row_n}",
            row_dphi.to_degrees()
        );
    }
    println!("exact inverse: worst residual {worst_direct:.2e}; worst round trip through the amplitudes {worst:.2e} at {worst_at}; at most {most_iterations} iterations, {total_iterations} in all");
    // Newton from the approximate inverse converges quadratically: a worse
    // start or a wrong Jacobian still finds the target, but in more steps.
    assert!(
        most_iterations <= MAX_NEWTON_ITERATIONS
            && total_iterations <= MAX_NEWTON_ITERATIONS_IN_ALL,
        "{most_iterations} iterations at most, {total_iterations} in all"
    );
    println!(
        "approximate inverse: max |ΔP| {approx_dp:.3}, max |ΔΔφ| {:.2}°, outside the domain {approx_outside}/{approx_total}",
        approx_dphi.to_degrees()
    );
}

/// Newton steps of the exact inverse over the grid of
/// `exact_inverse_round_trips_over_a_grid` (182 targets): measured at most 7
/// for one target and 636 in all; one step to spare, and about 4 % in all.
const MAX_NEWTON_ITERATIONS: u32 = 8;
const MAX_NEWTON_ITERATIONS_IN_ALL: u32 = 660;

#[test]
fn edges_of_the_target_set() {
    use std::f64::consts::FRAC_PI_2;
    // Δφ = 90°: H = 0, J = N(1 − P), exactly.
    let e = inverse_exact(
        Scale::new(2.0).expect("n"),
        Target::new(0.3, FRAC_PI_2).expect("t"),
        Alpha::default(),
    )
    .expect("ok");
    assert_eq!((e.invariants.j(), e.invariants.h()), (2.0 * 0.7, 0.0));
    // Δφ = −90°: the sign goes to J.
    let e = inverse_exact(
        Scale::ONE,
        Target::new(0.3, -FRAC_PI_2).expect("t"),
        Alpha::default(),
    )
    .expect("ok");
    assert!(e.invariants.j() < 0.0 && e.invariants.h() == 0.0);
    // P = 0: the elliptic-parabolic edge with the EP precession.
    for deg in [5.0f64, 40.0, 80.0] {
        let e = inverse_exact(
            Scale::ONE,
            Target::new(0.0, deg.to_radians()).expect("t"),
            Alpha::default(),
        )
        .expect("ok");
        let env = Envelope::new(&e.invariants, Alpha::default()).expect("env");
        assert_eq!(env.p, 0.0);
        assert!(
            (env.precession_rad - deg.to_radians()).abs() < 1e-10,
            "{deg}: {}",
            env.precession_rad
        );
    }
    // Δφ = 0: planar.
    let e = inverse_exact(
        Scale::ONE,
        Target::new(0.4, 0.0).expect("t"),
        Alpha::default(),
    )
    .expect("ok");
    let env = Envelope::new(&e.invariants, Alpha::default()).expect("env");
    assert_eq!(e.invariants.j(), 0.0);
    assert!((env.p - 0.4).abs() < 1e-10);
    // P = 1: the homoclinic orbit, only without precession.
    let e = inverse_exact(
        Scale::ONE,
        Target::new(1.0, 0.0).expect("t"),
        Alpha::default(),
    )
    .expect("ok");
    assert_eq!((e.invariants.j(), e.invariants.h()), (0.0, 0.0));
    assert!(matches!(
        inverse_exact(
            Scale::ONE,
            Target::new(1.0, 0.5).expect("t"),
            Alpha::default()
        ),
        Err(InverseError::Unreachable(_))
    ));
    // The paper's weak-pulsation failures of the approximate formula.
    for (p, deg) in [(0.6, 10.0f64), (0.3, 10.0), (0.3, 60.0)] {
        let r = inverse_approximate(
            Scale::ONE,
            Target::new(p, deg.to_radians()).expect("t"),
            Alpha::default(),
        );
        assert!(
            matches!(r, Err(InverseError::OutsideDomain { .. })),
            "P={p} Δφ={deg}°"
        );
    }
    assert!(Target::new(1.2, 0.0).is_err() && Target::new(0.5, 1.6).is_err());
}

/// eq. (InverseJH) against the mpmath table: `J` and `H` for targets at
/// several scales, pulsations, precessions of both signs and values of `α`,
/// and the states it puts outside the accessible domain refused as such.
#[test]
fn approximate_inverse_matches_the_reference_table() {
    use crate::table::parse;
    use crate::tolerances::REL_INVERSE_APPROXIMATE;
    let rows = parse(include_str!("../data/inverse_approximate_reference.csv"));
    assert!(rows.len() >= 200, "{} rows", rows.len());
    let (mut inside, mut outside, mut worst) = (0, 0, 0.0f64);
    for row in &rows {
        let n = row.num("n");
        let target = Target::new(row.num("p"), row.num("precession_rad")).expect("a target");
        let alpha = Alpha::new(row.num("alpha")).expect("an alpha");
        let result = inverse_approximate(Scale::new(n).expect("a scale"), target, alpha);
        if row.num("inside") == 1.0 {
            inside += 1;
            let found = result.unwrap_or_else(|e| panic!("{}: {e}", row.label));
            assert_eq!(found.iterations, 0);
            let inv = found.invariants;
            assert_eq!(inv.n(), n);
            // Relative to N for J (and N^{3/2} for H) where they vanish.
            let err_j = (inv.j() - row.num("j")).abs() / row.num("j").abs().max(f64::EPSILON * n);
            let h_scale = row.num("h").abs().max(f64::EPSILON * n * n.sqrt());
            let err_h = (inv.h() - row.num("h")).abs() / h_scale;
            worst = worst.max(err_j).max(err_h);
            assert!(
                err_j <= REL_INVERSE_APPROXIMATE && err_h <= REL_INVERSE_APPROXIMATE,
                "{}: j {} vs {}, h {} vs {}",
                row.label,
                inv.j(),
                row.num("j"),
                inv.h(),
                row.num("h")
            );
        } else {
            outside += 1;
            match result {
                Err(InverseError::OutsideDomain { j, h, h_max }) => {
                    assert!(h > h_max, "{}", row.label);
                    assert!((j - row.num("j")).abs() <= REL_INVERSE_APPROXIMATE * n);
                }
                other => panic!("{}: outside the domain, got {other:?}", row.label),
            }
        }
    }
    println!("approximate inverse: {inside} inside, {outside} outside, worst {worst:e} relative");
    assert!(inside > 0 && outside > 0);
}

#[test]
fn a_target_holds_what_it_was_given() {
    let target = Target::new(0.37, -0.61).expect("a target");
    assert_eq!((target.p(), target.precession_rad()), (0.37, -0.61));
}

/// The exact inverse at scales other than `N = 1` reaches its target (`P` and
/// `Δφ` do not depend on the scale), on the edges too; a target without
/// precession gives `J = +0`, never `−0`.
#[test]
fn exact_inverse_reaches_its_target_at_every_scale() {
    for n in [1e-6, 0.37, 37.0, 2.5e6] {
        for (p, deg) in [(0.9, 40.0f64), (0.0, 40.0), (0.4, 0.0), (0.3, -70.0)] {
            let target = Target::new(p, deg.to_radians()).expect("a target");
            let found =
                inverse_exact(Scale::new(n).expect("n"), target, Alpha::default()).expect("exact");
            assert_eq!(found.invariants.n(), n);
            let env = Envelope::new(&found.invariants, Alpha::default()).expect("envelope");
            assert!(
                (env.p - p).abs() <= 1e-10
                    && (env.precession_rad - deg.to_radians()).abs() <= 1e-10,
                "n = {n}, P = {p}, {deg}°: got P = {}, Δφ = {}",
                env.p,
                env.precession_rad
            );
            if deg == 0.0 {
                assert_eq!(found.invariants.j().to_bits(), 0.0f64.to_bits(), "J = +0");
            }
        }
    }
}

/// The one-dimensional solves of the edges (`P = 0`: along `h = h_max`;
/// `Δφ = 0`: along `j = 0`) are secant steps safeguarded by bisection:
/// superlinear, far fewer steps than bisection alone (about 50 to 4ε).
#[test]
fn the_edge_solves_take_few_iterations() {
    let mut most = 0;
    for (p, deg) in [
        (0.0, 5.0f64),
        (0.0, 40.0),
        (0.0, 80.0),
        (0.05, 0.0),
        (0.4, 0.0),
        (0.95, 0.0),
    ] {
        let target = Target::new(p, deg.to_radians()).expect("a target");
        let found = inverse_exact(Scale::ONE, target, Alpha::default()).expect("exact");
        most = most.max(found.iterations);
    }
    assert!(most <= MAX_EDGE_ITERATIONS, "{most} iterations");
}

/// Measured 20 (at most, over the cases of the test), with 2 to spare.
const MAX_EDGE_ITERATIONS: u32 = 22;

/// At the edge of the domain the approximate inverse accepts what the
/// invariants accept: a target whose (InverseJH) `h` lies within rounding of
/// `h_max` (found by bisecting the precession at `P = 1/2`, to adjacent
/// doubles) is a state; a target past the edge by more than the acceptance
/// margin is `OutsideDomain`.
#[test]
fn the_approximate_inverse_accepts_up_to_the_edge_of_the_invariants() {
    use swinging_spring::solver::h_max;
    let (scale, alpha, p) = (Scale::new(1.0).expect("scale"), Alpha::default(), 0.5);
    // (InverseJH) at N = 1.
    let closed_form = |d: f64| -> (f64, f64) {
        let j = (1.0 - p) * d.sin();
        let z0 = 0.5 * (1.0 + alpha.value() * j.abs());
        (j, 0.5 * z0.sqrt() * (1.0 - p) * d.cos())
    };
    // h/h_max: 1.14 at Δφ = 0.8, 0.95 at 1.0.
    let ratio = |d: f64| {
        let (j, h) = closed_form(d);
        h / h_max(1.0, j)
    };
    let (mut outside, mut inside) = (0.8_f64, 1.0_f64);
    assert!(ratio(outside) > 1.0 && ratio(inside) < 1.0);
    while outside.next_up() < inside {
        let mid = 0.5 * (inside + outside);
        if ratio(mid) <= 1.0 {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    let inside_ratio = ratio(inside);
    assert!(
        inside_ratio <= 1.0 && inside_ratio > 1.0 - 4.0 * f64::EPSILON,
        "{inside_ratio}"
    );
    let state = inverse_approximate(scale, Target::new(p, inside).expect("target"), alpha)
        .expect("a state within rounding of the edge");
    assert_eq!(state.invariants.h(), closed_form(inside).1);
    // Past the margin: refused by the closed form's own check.
    let mut far = outside;
    while ratio(far) <= 1.0 + 8.0 * f64::EPSILON {
        far = far.next_down();
    }
    match inverse_approximate(scale, Target::new(p, far).expect("target"), alpha) {
        Err(InverseError::OutsideDomain { .. }) => {}
        other => panic!("Δφ = {far}: {other:?}"),
    }
}

/// Targets next to the corners of the domain, where Newton's iterates come
/// within 1e-7 of `j = 1` (the conical corner, `P → 0`, `Δφ → 90°`) or of
/// `θ = π/2` (`h → 0`, `Δφ → 90°`): the central differences must stay inside
/// the domain (steps of 1e-7 of the distance to its edge), and the target is
/// reached.
#[test]
fn the_exact_inverse_reaches_targets_next_to_the_corners() {
    let mut reached = 0;
    for (p, deg) in [
        (1e-6, 89.99f64),
        (1e-9, 89.999),
        (1e-8, 89.9999),
        (0.5, 89.9999),
        (0.3, 89.99999),
        (0.7, 89.99999),
    ] {
        let target = Target::new(p, deg.to_radians()).expect("a target");
        let found = match inverse_exact(Scale::ONE, target, Alpha::default()) {
            Ok(found) => found,
            Err(InverseError::Unreachable(_)) => continue,
            Err(e) => panic!("P = {p}, {deg}°: {e}"),
        };
        let env = Envelope::new(&found.invariants, Alpha::default()).expect("envelope");
        assert!(
            (env.p - p).abs() <= 1e-10 && (env.precession_rad - deg.to_radians()).abs() <= 1e-10,
            "P = {p}, {deg}°: got P = {}, Δφ = {}°",
            env.p,
            env.precession_rad.to_degrees()
        );
        reached += 1;
    }
    assert!(reached >= 4, "{reached} corner targets reached");
}

/// Every target of a fine grid is reached: `P = (i + ½)/200` and `Δφ` from
/// 0.1° to 89.9° in 200 steps, 40 000 targets. Newton's iterates may come
/// within 1e-5 of the elliptic-parabolic edge `θ = 0` (`h = h_max`) on the way
/// (P = 0.0025, Δφ ≈ 83.58° does), where `h = h_max cos θ` moves by less than
/// an ulp for a step of 1e-7 θ: the Jacobian's step must still resolve `h`.
#[test]
fn the_exact_inverse_reaches_every_target_of_a_fine_grid() {
    let mut failed = Vec::new();
    let mut worst: f64 = 0.0;
    for i in 0..200 {
        let p = (f64::from(i) + 0.5) / 200.0;
        for k in 0..200 {
            let deg = 0.1 + 89.8 * f64::from(k) / 199.0;
            let target = Target::new(p, deg.to_radians()).expect("a target");
            match inverse_exact(Scale::ONE, target, Alpha::default()) {
                Ok(found) => {
                    let env = Envelope::new(&found.invariants, Alpha::default()).expect("envelope");
                    let residual = (env.p - p)
                        .abs()
                        .max((env.precession_rad - target.precession_rad()).abs());
                    worst = worst.max(residual);
                }
                Err(e) => failed.push(format!("P = {p}, Δφ = {deg}°: {e}")),
            }
        }
    }
    assert!(
        failed.is_empty(),
        "{} targets failed: {failed:?}",
        failed.len()
    );
    assert!(worst <= 1e-12, "worst residual {worst:e}");
}
