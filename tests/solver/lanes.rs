//! Every path of the vector batch kernel against the scalar path, bit for
//! bit: each path this CPU runs is forced in turn over the reference table's
//! states, a deterministic random sample of the whole domain, and the edges
//! where the kernel hands a lane to the scalar path or a branch changes arm
//! (`J = 0`, `J = N`, `H = 0`, tiny and subnormal `H`, `h = ±h_max`, `mc` at
//! the switch to Carlson's form, scales from `10⁻¹⁰⁰` to `10¹⁰⁰`), in
//! batches whose length is no multiple of a vector (the padded last group).

use crate::table::{parse, rel_err, report, Worst};
use crate::tolerances::{ABS_PRECESSION_RAD, REL_ENVELOPE};
use swinging_spring::solver::envelope::EnvelopeCore;
use swinging_spring::solver::lanes::{envelope_cores, rows_on_lanes, KernelPath};
use swinging_spring::solver::{h_max, Invariants};

/// A small deterministic generator (xorshift64*): the sample is the same on
/// every run, and a failure names its row.
struct Sample(u64);

impl Sample {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// States over the domain: every sign, scale, `J/N` and `h/h_max`, with the
/// fractions often drawn from the edges.
fn states() -> Vec<Invariants> {
    let mut sample = Sample(0x9e37_79b9_7f4a_7c15);
    let mut states = Vec::new();
    let edges_j = [0.0, 5e-324, 1e-300, 1e-30, 1e-8, 0.5, 1.0 - 1e-12, 1.0];
    let edges_u = [
        0.0,
        5e-324,
        1e-300,
        1e-160,
        1e-140,
        1e-60,
        1e-12,
        0.5,
        1.0 - 1e-15,
        1.0,
    ];
    let scales = [1.0, 3.999, 1e-100, 2e-5, 7.5e40, 1e100];
    for &scale in &scales {
        for &jf in &edges_j {
            for &u in &edges_u {
                for sign in [1.0, -1.0] {
                    let j = sign * jf * scale;
                    states.push(Invariants::new(scale, j, -sign * u * h_max(scale, j)));
                }
            }
        }
    }
    // The reference table's states.
    for row in parse(include_str!("../data/envelope_reference.csv")) {
        states.push(Invariants::new(row.num("n"), row.num("j"), row.num("h")));
    }
    for _ in 0..20_000 {
        let scale = 10f64.powf(sample.unit() * 40.0 - 20.0);
        let jf = match sample.unit() {
            x if x < 0.1 => sample.unit() * 1e-10,
            x if x < 0.2 => 1.0 - sample.unit() * 1e-10,
            _ => sample.unit(),
        };
        let u = match sample.unit() {
            x if x < 0.1 => sample.unit() * 1e-12,
            x if x < 0.2 => 1.0 - sample.unit() * 1e-12,
            _ => sample.unit(),
        };
        let (js, hs) = (
            if sample.unit() < 0.5 { 1.0 } else { -1.0 },
            if sample.unit() < 0.5 { 1.0 } else { -1.0 },
        );
        let j = js * jf * scale;
        states.push(Invariants::new(scale, j, hs * u * h_max(scale, j)));
    }
    let mut states: Vec<Invariants> = states.into_iter().filter_map(Result::ok).collect();
    // End off a vector's boundary: the last group a partial one.
    states.truncate((states.len() / 8 - 1) * 8 + 3);
    states
}

/// Debug output shows every field of a core with the shortest digits that
/// tell it from every other double (and `-0.0` from `0.0`): equal strings
/// are equal bits (a valid state's core holds no NaN).
fn bits(core: &Result<EnvelopeCore, swinging_spring::solver::SolverError>) -> String {
    format!("{core:?}")
}

#[test]
fn every_kernel_path_gives_the_scalar_cores_bit_for_bit() {
    let states = states();
    assert!(states.len() > 20_000, "{} states", states.len());
    assert_eq!(states.len() % 8, 3, "the last group must be a partial one");
    let scalar: Vec<_> = states.iter().map(EnvelopeCore::new).collect();
    let available = KernelPath::available();
    eprintln!(
        "kernel paths on this CPU: {:?} (fastest: {})",
        available.iter().map(|p| p.name()).collect::<Vec<_>>(),
        KernelPath::fastest().name()
    );
    for path in available {
        let cores = envelope_cores(path, &states).expect("available");
        assert_eq!(cores.len(), states.len());
        for (row, (core, want)) in cores.iter().zip(&scalar).enumerate() {
            assert_eq!(
                bits(core),
                bits(want),
                "{} row {row}: {:?}",
                path.name(),
                states[row]
            );
        }
        // The vector paths compute most rows themselves (the sample's edges
        // are a few percent of it), the scalar path none.
        let on_lanes = rows_on_lanes(path, &states).expect("available");
        eprintln!(
            "{}: {on_lanes} of {} rows on lanes",
            path.name(),
            states.len()
        );
        if path == KernelPath::Scalar {
            assert_eq!(on_lanes, 0);
        } else {
            assert!(
                on_lanes * 10 > states.len() * 8,
                "{}: {on_lanes}",
                path.name()
            );
        }
    }
}

/// `Δφ`, `P` and `T` of every path against the 120-digit table
/// (`tests/data/envelope_reference.csv`, mpmath): within the tolerances the
/// scalar path meets, with the rows on lanes counted.
#[test]
fn every_kernel_path_meets_the_reference_table() {
    let table = parse(include_str!("../data/envelope_reference.csv"));
    let states: Vec<Invariants> = table
        .iter()
        .map(|row| Invariants::new(row.num("n"), row.num("j"), row.num("h")).expect("valid"))
        .collect();
    for path in KernelPath::available() {
        let cores = envelope_cores(path, &states).expect("available");
        let mut precession = Worst::new("Δφ (rad, absolute)", ABS_PRECESSION_RAD);
        let mut pulsation = Worst::new("P (relative)", REL_ENVELOPE);
        let mut period = Worst::new("T (relative)", REL_ENVELOPE);
        for (row, core) in table.iter().zip(&cores) {
            let core = core.as_ref().expect("core");
            let want = row.num("precession_rad");
            let got = core.precession_rad();
            precession.record(&row.label, (got - want).abs(), got, want);
            pulsation.record(
                &row.label,
                rel_err(core.p(), row.num("p")),
                core.p(),
                row.num("p"),
            );
            if let (Some(got), Some(want)) = (core.period(), row.opt("period")) {
                period.record(&row.label, rel_err(got, want), got, want);
            }
        }
        eprintln!(
            "{}: {} of {} table rows on lanes",
            path.name(),
            rows_on_lanes(path, &states).expect("available"),
            states.len()
        );
        report(&[precession, pulsation, period]);
    }
}
