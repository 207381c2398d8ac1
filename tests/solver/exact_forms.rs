//! The Weierstrass (delphi1) and theta (delphi3) forms of the exact precession
//! against `tests/data/weierstrass_reference.csv` (mpmath, where all three
//! forms agree to 1e-25), against each other and against the Jacobi form.

use crate::table::{parse, report, Worst};
use crate::tolerances::{ABS_FORMS_IMAG, ABS_FORMS_RAD};
use std::f64::consts::FRAC_PI_2;
use swinging_spring::solver::{h_max, Alpha, Envelope, ExactForms, Invariants};

fn forms(n: f64, j: f64, h: f64) -> (f64, ExactForms) {
    let state = Invariants::new(n, j, h).expect("valid");
    let jacobi = Envelope::new(&state, Alpha::default())
        .expect("envelope")
        .precession_rad;
    (jacobi, ExactForms::new(&state).expect("forms"))
}

#[test]
fn three_forms_agree_with_the_reference_table() {
    let rows = parse(include_str!("../data/weierstrass_reference.csv"));
    assert!(rows.len() >= 30);
    let mut checks = [
        Worst::new("jacobi (dphi)", ABS_FORMS_RAD),
        Worst::new("weierstrass (delphi1)", ABS_FORMS_RAD),
        Worst::new("theta (delphi3)", ABS_FORMS_RAD),
        Worst::new("Im delphi1", ABS_FORMS_IMAG),
        Worst::new("Im delphi3", ABS_FORMS_IMAG),
        Worst::new("weierstrass − theta", ABS_FORMS_RAD),
    ];
    for row in &rows {
        let want = row.num("precession_dphi");
        let (jacobi, f) = forms(row.num("n"), row.num("j"), row.num("h"));
        let w = f
            .weierstrass
            .unwrap_or_else(|e| panic!("{}: {e}", row.label));
        let t = f.theta.unwrap_or_else(|e| panic!("{}: {e}", row.label));
        let l = &row.label;
        checks[0].record(l, (jacobi - want).abs(), jacobi, want);
        checks[1].record(l, (w.rad - want).abs(), w.rad, want);
        checks[2].record(l, (t.rad - want).abs(), t.rad, want);
        checks[3].record(l, w.imag.abs(), w.imag, 0.0);
        checks[4].record(l, t.imag.abs(), t.imag, 0.0);
        checks[5].record(l, (w.rad - t.rad).abs(), w.rad, t.rad);
    }
    report(&checks);
}

/// Over a dense grid of the whole domain (including 1e-6 from its edges), the
/// three forms agree with each other, with the sign convention applied alike.
#[test]
fn three_forms_agree_over_the_domain() {
    let mut worst: f64 = 0.0;
    let fractions = [1e-6, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 1.0 - 1e-6];
    let js = [1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1.0 - 1e-6];
    for &j in &js {
        for &f in &fractions {
            for (sj, sh) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0)] {
                let h = sh * f * h_max(1.0, j);
                let (jacobi, forms) = forms(1.0, sj * j, h);
                let w = forms.weierstrass.expect("weierstrass");
                let t = forms.theta.expect("theta");
                assert!(w.imag.abs() <= ABS_FORMS_IMAG && t.imag.abs() <= ABS_FORMS_IMAG);
                worst = worst
                    .max((w.rad - jacobi).abs())
                    .max((t.rad - jacobi).abs());
            }
        }
    }
    println!("three forms over the domain: worst disagreement {worst:.2e} rad");
    assert!(worst <= ABS_FORMS_RAD, "{worst:e}");
}

#[test]
fn special_cases_of_every_form() {
    // J = 0: no precession.
    let (jacobi, f) = forms(1.0, 0.0, 0.05);
    assert_eq!(jacobi, 0.0);
    assert!(f.weierstrass.expect("w").rad.abs() < 1e-15);
    assert!(f.theta.expect("t").rad.abs() < 1e-15);
    // H → 0 and H = 0: a quarter turn (dphihalfpi).
    for j in [0.2, 0.6] {
        for h in [1e-9 * h_max(1.0, j), 0.0] {
            let (jacobi, f) = forms(1.0, j, h);
            for value in [
                jacobi,
                f.weierstrass.expect("w").rad,
                f.theta.expect("t").rad,
            ] {
                assert!((value - FRAC_PI_2).abs() < 1e-8, "j={j} h={h}: {value}");
            }
        }
    }
    // The degenerate lattices are reported, not evaluated.
    assert!(forms(1.0, 0.0, 0.0).1.weierstrass.is_err());
    // On the edge (h at or beyond the true h_max, within the accepted rounding): P = 0.
    let on_edge = h_max(1.0, 0.4) * (1.0 + 2.0 * f64::EPSILON);
    let edge = Envelope::new(
        &Invariants::new(1.0, 0.4, on_edge).expect("accepted"),
        Alpha::default(),
    )
    .expect("envelope");
    assert_eq!(edge.p, 0.0);
    assert!(forms(1.0, 0.4, on_edge).1.theta.is_err());
    assert!(forms(1.0, 1.0, 0.0).1.theta.is_err());
}
