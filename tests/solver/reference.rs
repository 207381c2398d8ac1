//! The envelope against `tests/data/envelope_reference.csv`, computed at 120
//! digits by `tests/data/generate_envelope_reference.py` (mpmath, independent
//! of this code).

use crate::tolerances::{ABS_APPROX_RAD, ABS_PRECESSION_RAD, REL_ENVELOPE};
use std::collections::HashMap;
use swinging_spring::solver::{Alpha, Envelope, Invariants};

struct Row {
    label: String,
    cells: HashMap<String, String>,
}

impl Row {
    fn num(&self, column: &str) -> f64 {
        self.opt(column)
            .unwrap_or_else(|| panic!("{}: column {column} is empty", self.label))
    }
    fn opt(&self, column: &str) -> Option<f64> {
        let cell = self.cells.get(column).expect("known column");
        (!cell.is_empty()).then(|| cell.parse().expect("number"))
    }
}

fn table() -> Vec<Row> {
    let text = include_str!("../data/envelope_reference.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells.len(), header.len(), "{line}");
            Row {
                label: cells[0].to_string(),
                cells: header
                    .iter()
                    .zip(&cells)
                    .map(|(h, c)| (h.to_string(), c.to_string()))
                    .collect(),
            }
        })
        .collect()
}

fn rel_err(got: f64, want: f64) -> f64 {
    if want == 0.0 {
        got.abs()
    } else {
        ((got - want) / want).abs()
    }
}

struct Worst {
    name: &'static str,
    limit: f64,
    worst: f64,
    at: String,
    failures: Vec<String>,
}

impl Worst {
    fn new(name: &'static str, limit: f64) -> Self {
        Worst {
            name,
            limit,
            worst: 0.0,
            at: String::new(),
            failures: vec![],
        }
    }
    fn record(&mut self, label: &str, err: f64, got: f64, want: f64) {
        if err > self.worst || err.is_nan() {
            self.worst = err;
            self.at = label.to_string();
        }
        if err.is_nan() || err > self.limit {
            self.failures.push(format!(
                "{label}: {} = {got:e}, want {want:e} (err {err:e})",
                self.name
            ));
        }
    }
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
    let mut failures = vec![];
    for c in &checks {
        println!("{:>16}: worst {:.2e} at {}", c.name, c.worst, c.at);
        failures.extend(c.failures.iter().cloned());
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
