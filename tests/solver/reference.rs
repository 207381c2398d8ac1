//! The envelope against `tests/data/envelope_reference.csv`, computed at 120
//! digits by `tests/data/generate_envelope_reference.py` (mpmath, independent
//! of this code).

use crate::table::{parse, rel_err, report, Row, Worst};
use crate::tolerances::{ABS_APPROX_RAD, ABS_PRECESSION_RAD, REL_ENVELOPE};
use swinging_spring::solver::{Alpha, Envelope, Invariants};

fn table() -> Vec<Row> {
    parse(include_str!("../data/envelope_reference.csv"))
}

fn envelope(row: &Row) -> Envelope {
    let state = Invariants::new(row.num("n"), row.num("j"), row.num("h"))
        .unwrap_or_else(|e| panic!("{}: {e}", row.label));
    Envelope::new(&state, Alpha::default()).unwrap_or_else(|e| panic!("{}: {e}", row.label))
}

#[test]
fn table_covers_every_edge() {
    let rows = table();
    assert!(rows.len() >= 50, "only {} rows", rows.len());
    for needle in ["rel1e-6", "homoclinic", "conical"] {
        assert!(
            rows.iter().any(|r| r.label.contains(needle)),
            "no {needle} row"
        );
    }
}

#[test]
fn envelope_matches_reference_table() {
    let mut checks = [
        Worst::new("h_max", REL_ENVELOPE),
        Worst::new("c1_sq", REL_ENVELOPE),
        Worst::new("c2_sq", REL_ENVELOPE),
        Worst::new("c3_sq", REL_ENVELOPE),
        Worst::new("m", REL_ENVELOPE),
        Worst::new("k_complete", REL_ENVELOPE),
        Worst::new("p", REL_ENVELOPE),
        Worst::new("period", REL_ENVELOPE),
        Worst::new("precession_rad", ABS_PRECESSION_RAD),
        Worst::new("dgc_rad", ABS_APPROX_RAD),
        Worst::new("alternative_rad", ABS_APPROX_RAD),
        Worst::new("optimal_rad", ABS_APPROX_RAD),
        Worst::new("appendix_c_rad", ABS_APPROX_RAD),
        Worst::new("ep_rad", REL_ENVELOPE),
        Worst::new("p_approx", ABS_APPROX_RAD),
    ];
    for row in table() {
        let env = envelope(&row);
        let a = env.approximations;
        let values: [(Option<f64>, bool); 15] = [
            (Some(env.h_max), true),
            (Some(env.c1_sq), true),
            (Some(env.c2_sq), true),
            (Some(env.c3_sq), true),
            (Some(env.m), true),
            (env.k_complete, true),
            (Some(env.p), true),
            (env.period, true),
            (Some(env.precession_rad), false),
            (Some(a.dgc), false),
            (Some(a.alternative), false),
            (Some(a.optimal), false),
            (Some(a.appendix_c), false),
            (a.elliptic_parabolic, true),
            (Some(env.p_approx), false),
        ];
        for (check, (got, relative)) in checks.iter_mut().zip(values) {
            let want = row.opt(check.name);
            match (got, want) {
                (Some(g), Some(w)) => {
                    let err = if relative {
                        rel_err(g, w)
                    } else {
                        (g - w).abs()
                    };
                    check.record(&row.label, err, g, w);
                }
                (None, None) => {}
                (g, w) => check.failures.push(format!(
                    "{}: {} is {g:?}, table says {w:?}",
                    row.label, check.name
                )),
            }
        }
    }
    report(&checks);
}
