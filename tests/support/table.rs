//! Reading the committed reference tables (`tests/data/*.csv`, written by the
//! mpmath scripts beside them). Shared by the test binaries with `#[path]`.

// Shared by several test binaries, each using a different subset.
#![allow(dead_code)]

use std::collections::HashMap;

/// One row: its cells by column name.
pub struct Row {
    /// The first cell (a label, or the first input).
    pub label: String,
    cells: HashMap<String, String>,
}

impl Row {
    /// A number; panics if the cell is empty.
    pub fn num(&self, column: &str) -> f64 {
        self.opt(column)
            .unwrap_or_else(|| panic!("{}: column {column} is empty", self.label))
    }

    /// A number, or `None` for an empty cell (undefined in the table).
    pub fn opt(&self, column: &str) -> Option<f64> {
        let cell = self
            .cells
            .get(column)
            .unwrap_or_else(|| panic!("no column {column}"));
        (!cell.is_empty()).then(|| {
            cell.parse()
                .unwrap_or_else(|_| panic!("{}: {column} = {cell:?} is not a number", self.label))
        })
    }
}

/// Parse a CSV table with a header row (no quoting: the tables have none).
pub fn parse(text: &str) -> Vec<Row> {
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

/// `|got − want| / |want|`, or `|got|` when `want = 0`.
pub fn rel_err(got: f64, want: f64) -> f64 {
    if want == 0.0 {
        got.abs()
    } else {
        ((got - want) / want).abs()
    }
}

/// The worst error of one checked quantity over a table, and every failure.
pub struct Worst {
    /// Name of the quantity.
    pub name: &'static str,
    /// Largest accepted error.
    pub limit: f64,
    /// Largest error seen.
    pub worst: f64,
    /// Where.
    pub at: String,
    /// Rows beyond the limit.
    pub failures: Vec<String>,
}

impl Worst {
    /// A new check with `limit`.
    pub fn new(name: &'static str, limit: f64) -> Self {
        Worst {
            name,
            limit,
            worst: 0.0,
            at: String::new(),
            failures: vec![],
        }
    }

    /// Record one comparison.
    pub fn record(&mut self, label: &str, err: f64, got: f64, want: f64) {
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

/// Print every check's worst error and fail with all failures listed.
pub fn report(checks: &[Worst]) {
    let mut failures = vec![];
    for c in checks {
        println!("{:>22}: worst {:.2e} at {}", c.name, c.worst, c.at);
        failures.extend(c.failures.iter().cloned());
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
