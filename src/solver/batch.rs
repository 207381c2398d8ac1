//! The envelopes of many states at once: columns of states in, one column per
//! requested quantity out, in the same row order. A state that fails (out of
//! the domain, not finite) fails alone: its row carries the error and no
//! values, and every other row is computed as if it were alone.
//!
//! Each value is the one [`Envelope::new`](super::Envelope::new) gives for the
//! same state, bit for bit: both call the same methods of
//! [`EnvelopeCore`]. Only the quantities asked for are computed (the
//! approximations cost about as much again as the exact envelope).
//!
//! The cores (roots, modulus, `Δφ`) come from the vector kernel of
//! [`super::lanes`] on the CPU's fastest path, bit for bit the scalar ones.
//!
//! Rows are split into chunks that run in parallel on rayon's pool of the
//! calling thread (the HTTP layer calls this on its blocking pool, behind its
//! admission).

use super::alpha::Alpha;
use super::envelope::EnvelopeCore;
use super::error::{InvalidInput, SolverError};
use super::lanes::{for_each_core, KernelPath};
use super::precession::Approximations;
use super::regime::Regime;
use super::state::{Amplitudes, Invariants};
use num_complex::Complex64;
use rayon::prelude::*;

/// A quantity of a state's envelope that a batch can return.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// `N`, `J`, `H` of the state (from amplitudes: the computed invariants).
    N,
    /// See [`Quantity::N`].
    J,
    /// See [`Quantity::N`].
    H,
    /// `h_max(n, j)`.
    HMax,
    /// The roots `C1² ≥ C2² ≥ C3²` of `Φ`.
    C1Sq,
    /// See [`Quantity::C1Sq`].
    C2Sq,
    /// See [`Quantity::C1Sq`].
    C3Sq,
    /// `P`, eq. (Pana).
    P,
    /// `P` of eq. (Papprox).
    PApprox,
    /// `T`, eq. (Period-T); none at the homoclinic point.
    Period,
    /// `2π/T`.
    Frequency,
    /// `ω_P`, eq. (pulsefreq).
    EpFrequency,
    /// `Δφ`, eq. (dphi), radians.
    PrecessionRad,
    /// `Δφ/T`.
    PrecessionRate,
    /// `m = k²`.
    M,
    /// `K(k)`; none at the homoclinic point.
    KComplete,
    /// The regime (Fig. QED).
    Regime,
    /// eq. (DulCush).
    Dgc,
    /// eq. (Altform).
    Alternative,
    /// eq. (Optform) with the batch's `α`.
    Optimal,
    /// eq. (delphiEP); none at `h = 0`.
    EllipticParabolic,
    /// Appendix C.
    AppendixC,
}

impl Quantity {
    /// Every quantity, in the enum's order.
    pub const ALL: [Quantity; 22] = [
        Quantity::N,
        Quantity::J,
        Quantity::H,
        Quantity::HMax,
        Quantity::C1Sq,
        Quantity::C2Sq,
        Quantity::C3Sq,
        Quantity::P,
        Quantity::PApprox,
        Quantity::Period,
        Quantity::Frequency,
        Quantity::EpFrequency,
        Quantity::PrecessionRad,
        Quantity::PrecessionRate,
        Quantity::M,
        Quantity::KComplete,
        Quantity::Regime,
        Quantity::Dgc,
        Quantity::Alternative,
        Quantity::Optimal,
        Quantity::EllipticParabolic,
        Quantity::AppendixC,
    ];

    /// Whether the quantity is one of the approximate precession angles.
    fn is_approximation(self) -> bool {
        matches!(
            self,
            Quantity::Dgc
                | Quantity::Alternative
                | Quantity::Optimal
                | Quantity::EllipticParabolic
                | Quantity::AppendixC
        )
    }
}

/// The states of a batch, as columns of equal length.
#[derive(Debug, Clone, Copy)]
pub enum StateColumns<'a> {
    /// Invariants `n`, `j`, `h`.
    Invariants([&'a [f64]; 3]),
    /// Amplitudes `a_re, a_im, b_re, b_im, c_re, c_im`.
    Amplitudes([&'a [f64]; 6]),
}

impl StateColumns<'_> {
    /// Rows of the batch (the columns' common length; the caller checks that
    /// they agree).
    pub fn rows(&self) -> usize {
        match self {
            StateColumns::Invariants(c) => c[0].len(),
            StateColumns::Amplitudes(c) => c[0].len(),
        }
    }

    /// The validated state of row `i`.
    fn state(&self, i: usize) -> Result<Invariants, InvalidInput> {
        match self {
            StateColumns::Invariants([n, j, h]) => Invariants::new(n[i], j[i], h[i]),
            StateColumns::Amplitudes([a_re, a_im, b_re, b_im, c_re, c_im]) => Amplitudes::new(
                Complex64::new(a_re[i], a_im[i]),
                Complex64::new(b_re[i], b_im[i]),
                Complex64::new(c_re[i], c_im[i]),
            )?
            .invariants(),
        }
    }
}

/// One output column.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Numbers; a row without a value (a failed row, `T` at the homoclinic
    /// point, eq. (delphiEP) at `h = 0`) holds NaN, which no value of a valid
    /// state is.
    Numbers(Vec<f64>),
    /// Regimes; `None` for a failed row.
    Regimes(Vec<Option<Regime>>),
}

impl Column {
    fn with_capacity(quantity: Quantity, rows: usize) -> Column {
        match quantity {
            Quantity::Regime => Column::Regimes(Vec::with_capacity(rows)),
            _ => Column::Numbers(Vec::with_capacity(rows)),
        }
    }

    fn push_missing(&mut self) {
        match self {
            Column::Numbers(v) => v.push(f64::NAN),
            Column::Regimes(v) => v.push(None),
        }
    }

    fn append(&mut self, other: Column) {
        match (self, other) {
            (Column::Numbers(v), Column::Numbers(mut w)) => v.append(&mut w),
            (Column::Regimes(v), Column::Regimes(mut w)) => v.append(&mut w),
            _ => unreachable!("chunks are built with the same quantities"),
        }
    }
}

/// The answer to a batch: one column per requested quantity, in the order
/// asked, and the rows that failed with their errors.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    /// Rows of the batch.
    pub rows: usize,
    /// The requested columns.
    pub columns: Vec<Column>,
    /// The failed rows, in increasing order, and why each has no values
    /// (kept apart: most batches have few).
    pub failures: Vec<(usize, SolverError)>,
}

/// Rows a parallel task computes at a time: large enough that rayon's
/// scheduling costs nothing beside ~0.3 ms of work, small enough to share
/// a few thousand rows between cores.
const CHUNK_ROWS: usize = 1024;

/// The envelopes of every row of `states`, the `quantities` asked for.
///
/// # Examples
/// ```
/// use swinging_spring::solver::batch::{envelopes, Column, Quantity, StateColumns};
/// use swinging_spring::solver::{Alpha, Envelope, Invariants};
/// let (n, j, h) = ([1.0, 1.0], [0.3, 0.5], [0.05, 9.0]);
/// let batch = envelopes(StateColumns::Invariants([&n, &j, &h]), &[Quantity::P], Alpha::default());
/// let single = Envelope::new(&Invariants::new(1.0, 0.3, 0.05).unwrap(), Alpha::default()).unwrap();
/// let Column::Numbers(p) = &batch.columns[0] else { panic!() };
/// assert_eq!(p[0], single.p);
/// assert!(p[1].is_nan() && batch.failures[0].0 == 1); // h beyond h_max
/// ```
pub fn envelopes(states: StateColumns<'_>, quantities: &[Quantity], alpha: Alpha) -> Batch {
    envelopes_on(KernelPath::fastest(), states, quantities, alpha)
}

/// [`envelopes`] with the kernel's `path` chosen (for tests and
/// benchmarks); a path this CPU does not run is replaced by the scalar path.
pub fn envelopes_on(
    path: KernelPath,
    states: StateColumns<'_>,
    quantities: &[Quantity],
    alpha: Alpha,
) -> Batch {
    envelopes_admitting(path, states, quantities, alpha, &|_| true, &|_, _| {})
        .unwrap_or_else(|| unreachable!("every chunk is admitted"))
}

/// [`envelopes_on`], asking `admit` before each chunk of rows with its
/// number of rows (each row that fails holds its message until the answer is
/// written, and any row may fail), and telling `settle` after it how many of
/// those failed: the batch stops, `None`, at the first chunk `admit`
/// refuses. A caller's memory budget covers the failures this way, for the
/// chunks being computed and those done.
pub fn envelopes_admitting(
    path: KernelPath,
    states: StateColumns<'_>,
    quantities: &[Quantity],
    alpha: Alpha,
    admit: &(dyn Fn(usize) -> bool + Sync),
    settle: &(dyn Fn(usize, usize) + Sync),
) -> Option<Batch> {
    let path = if path.is_available() {
        path
    } else {
        KernelPath::Scalar
    };
    let rows = states.rows();
    let chunks: Vec<Batch> = (0..rows.div_ceil(CHUNK_ROWS))
        .into_par_iter()
        .map(|c| {
            let range = c * CHUNK_ROWS..rows.min((c + 1) * CHUNK_ROWS);
            if !admit(range.len()) {
                return None;
            }
            let rows = range.len();
            let part = chunk(path, &states, range, quantities, alpha);
            settle(rows, part.failures.len());
            Some(part)
        })
        .collect::<Option<_>>()?;
    let mut batch = Batch {
        rows,
        columns: quantities
            .iter()
            .map(|&q| Column::with_capacity(q, rows))
            .collect(),
        failures: Vec::new(),
    };
    for part in chunks {
        for (column, part_column) in batch.columns.iter_mut().zip(part.columns) {
            column.append(part_column);
        }
        batch.failures.extend(part.failures);
    }
    Some(batch)
}

/// The rows `range` of a batch.
fn chunk(
    path: KernelPath,
    states: &StateColumns<'_>,
    range: std::ops::Range<usize>,
    quantities: &[Quantity],
    alpha: Alpha,
) -> Batch {
    let mut part = Batch {
        rows: range.len(),
        columns: quantities
            .iter()
            .map(|&q| Column::with_capacity(q, range.len()))
            .collect(),
        failures: Vec::new(),
    };
    // Validated first, so that the kernel sees whole vectors of valid
    // states; a row that fails validation is written where it lies.
    let mut valid = Vec::with_capacity(range.len());
    let mut valid_rows = Vec::with_capacity(range.len());
    let mut invalid = Vec::new();
    for i in range.clone() {
        match states.state(i) {
            Ok(state) => {
                valid.push(state);
                valid_rows.push(i);
            }
            Err(error) => invalid.push((i, SolverError::from(error))),
        }
    }
    let mut invalid = invalid.into_iter().peekable();
    let approximations_needed = quantities.iter().any(|q| q.is_approximation());
    let write = |part: &mut Batch, i: usize, core: Result<&EnvelopeCore, SolverError>| match core {
        Ok(core) => {
            let approximations = approximations_needed.then(|| core.approximations(alpha));
            for (column, &quantity) in part.columns.iter_mut().zip(quantities) {
                match column {
                    Column::Numbers(v) => {
                        v.push(number(core, approximations.as_ref(), quantity, alpha))
                    }
                    Column::Regimes(v) => v.push(Some(core.regime())),
                }
            }
        }
        Err(error) => {
            for column in &mut part.columns {
                column.push_missing();
            }
            part.failures.push((i, error));
        }
    };
    let mut write_invalid_before = |part: &mut Batch, row: usize| {
        while let Some((i, error)) = invalid.next_if(|(i, _)| *i < row) {
            write(part, i, Err(error));
        }
    };
    let mut each = |k: usize, core: Result<&EnvelopeCore, SolverError>| {
        let row = valid_rows[k];
        write_invalid_before(&mut part, row);
        write(&mut part, row, core);
    };
    // `envelopes_on` chose a path this CPU runs; the scalar path runs on all.
    if for_each_core(path, &valid, &mut each).is_none() {
        for_each_core(KernelPath::Scalar, &valid, &mut each);
    }
    write_invalid_before(&mut part, range.end);
    part
}

/// One number of a row (NaN where the quantity has no value at the state).
fn number(
    core: &EnvelopeCore,
    approximations: Option<&Approximations>,
    quantity: Quantity,
    alpha: Alpha,
) -> f64 {
    let invariants = core.invariants();
    let approximation =
        |f: fn(&Approximations) -> Option<f64>| approximations.and_then(f).unwrap_or(f64::NAN);
    match quantity {
        Quantity::N => invariants.n(),
        Quantity::J => invariants.j(),
        Quantity::H => invariants.h(),
        Quantity::HMax => core.h_max(),
        Quantity::C1Sq => core.roots()[0],
        Quantity::C2Sq => core.roots()[1],
        Quantity::C3Sq => core.roots()[2],
        Quantity::P => core.p(),
        Quantity::PApprox => core.p_approx(alpha),
        Quantity::Period => core.period().unwrap_or(f64::NAN),
        Quantity::Frequency => core.frequency(),
        Quantity::EpFrequency => core.ep_frequency(),
        Quantity::PrecessionRad => core.precession_rad(),
        Quantity::PrecessionRate => core.precession_rate(),
        Quantity::M => core.m(),
        Quantity::KComplete => core.k_complete().unwrap_or(f64::NAN),
        // A regime is not a number; its column is `Column::Regimes`.
        Quantity::Regime => f64::NAN,
        Quantity::Dgc => approximation(|a| Some(a.dgc)),
        Quantity::Alternative => approximation(|a| Some(a.alternative)),
        Quantity::Optimal => approximation(|a| Some(a.optimal)),
        Quantity::EllipticParabolic => approximation(|a| a.elliptic_parabolic),
        Quantity::AppendixC => approximation(|a| Some(a.appendix_c)),
    }
}
