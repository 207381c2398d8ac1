//! The batch kernel against the single-state envelope: the same numbers bit
//! for bit in every row, across the chunks that run in parallel (the last row
//! of the last chunk included), with failed rows in place.

use swinging_spring::solver::batch::{envelopes, envelopes_on, Column, Quantity, StateColumns};
use swinging_spring::solver::lanes::KernelPath;
use swinging_spring::solver::{h_max, Alpha, Envelope, Invariants, Regime};

/// Every quantity, in an order unlike the enum's.
const ALL: [Quantity; 22] = [
    Quantity::Regime,
    Quantity::PrecessionRad,
    Quantity::P,
    Quantity::Period,
    Quantity::N,
    Quantity::J,
    Quantity::H,
    Quantity::HMax,
    Quantity::C1Sq,
    Quantity::C2Sq,
    Quantity::C3Sq,
    Quantity::PApprox,
    Quantity::Frequency,
    Quantity::EpFrequency,
    Quantity::PrecessionRate,
    Quantity::M,
    Quantity::KComplete,
    Quantity::Dgc,
    Quantity::Alternative,
    Quantity::Optimal,
    Quantity::EllipticParabolic,
    Quantity::AppendixC,
];

fn expected(env: &Envelope, quantity: Quantity) -> Option<f64> {
    let a = &env.approximations;
    let i = &env.invariants;
    match quantity {
        Quantity::N => Some(i.n()),
        Quantity::J => Some(i.j()),
        Quantity::H => Some(i.h()),
        Quantity::HMax => Some(env.h_max),
        Quantity::C1Sq => Some(env.c1_sq),
        Quantity::C2Sq => Some(env.c2_sq),
        Quantity::C3Sq => Some(env.c3_sq),
        Quantity::P => Some(env.p),
        Quantity::PApprox => Some(env.p_approx),
        Quantity::Period => env.period,
        Quantity::Frequency => Some(env.frequency),
        Quantity::EpFrequency => Some(env.ep_frequency),
        Quantity::PrecessionRad => Some(env.precession_rad),
        Quantity::PrecessionRate => Some(env.precession_rate),
        Quantity::M => Some(env.m),
        Quantity::KComplete => env.k_complete,
        Quantity::Dgc => Some(a.dgc),
        Quantity::Alternative => Some(a.alternative),
        Quantity::Optimal => Some(a.optimal),
        Quantity::EllipticParabolic => a.elliptic_parabolic,
        Quantity::AppendixC => Some(a.appendix_c),
        Quantity::Regime => None,
    }
}

#[test]
fn every_row_of_a_multi_chunk_batch_is_the_single_state_envelope() {
    let (mut n, mut j, mut h) = (vec![], vec![], vec![]);
    let mut k = 0u32;
    while n.len() < 5000 {
        k += 1;
        let scale = [1.0, 3.7, 2e-5, 8e40][k as usize % 4];
        let jf = ((f64::from(k) * 0.618_033_988_749_895).fract() * 2.0 - 1.0)
            * [1.0, 0.0, 1.0, 0.999][k as usize % 4];
        let u = (f64::from(k) * 0.414_213_562_373_095).fract() * 2.0 - 1.0;
        n.push(scale);
        j.push(jf * scale);
        h.push(u * h_max(scale, jf * scale));
    }
    // Bad rows: one per chunk boundary region, and the very last row.
    let bad = [0usize, 1023, 1024, 2500, 4999];
    for &row in &bad {
        h[row] = 2.0 * h_max(n[row], j[row]) + 1.0;
    }
    let alpha = Alpha::new(0.3).expect("alpha");
    // On every kernel path this CPU runs, each forced in turn.
    for path in KernelPath::available() {
        let batch = envelopes_on(path, StateColumns::Invariants([&n, &j, &h]), &ALL, alpha);
        check_batch(&batch, path, (&n, &j, &h), &bad, alpha);
    }
}

fn check_batch(
    batch: &swinging_spring::solver::batch::Batch,
    path: KernelPath,
    (n, j, h): (&[f64], &[f64], &[f64]),
    bad: &[usize],
    alpha: Alpha,
) {
    let path = path.name();
    assert_eq!(batch.rows, n.len());
    let failed: Vec<usize> = batch.failures.iter().map(|(row, _)| *row).collect();
    assert_eq!(failed, bad);
    for row in 0..n.len() {
        let single = Invariants::new(n[row], j[row], h[row]).map(|s| Envelope::new(&s, alpha));
        for (column, &quantity) in batch.columns.iter().zip(&ALL) {
            match (column, &single) {
                (Column::Regimes(v), Ok(Ok(env))) => {
                    assert_eq!(v[row], Some(env.regime), "{path} row {row}")
                }
                (Column::Regimes(v), _) => assert_eq!(v[row], None::<Regime>, "{path} row {row}"),
                (Column::Numbers(v), Ok(Ok(env))) => match expected(env, quantity) {
                    Some(want) => {
                        assert_eq!(
                            v[row].to_bits(),
                            want.to_bits(),
                            "{path} row {row} {quantity:?}"
                        )
                    }
                    None => assert!(v[row].is_nan(), "{path} row {row} {quantity:?}"),
                },
                (Column::Numbers(v), _) => {
                    assert!(v[row].is_nan(), "{path} row {row} {quantity:?}")
                }
            }
        }
    }
}

#[test]
fn amplitude_columns_give_the_invariants_envelope() {
    let a_re = [0.6, 0.0, 1e-3];
    let a_im = [0.0, 0.0, 2e-3];
    let b_re = [0.3, 0.0, -1e-3];
    let b_im = [0.1, 0.0, 0.0];
    let c_re = [0.2, 0.0, 5e-4];
    let c_im = [-0.1, f64::NAN, 0.0];
    let batch = envelopes(
        StateColumns::Amplitudes([&a_re, &a_im, &b_re, &b_im, &c_re, &c_im]),
        &[Quantity::N, Quantity::P],
        Alpha::default(),
    );
    assert_eq!(batch.failures.len(), 1);
    assert_eq!(batch.failures[0].0, 1);
    let Column::Numbers(p) = &batch.columns[1] else {
        panic!("P is a number column")
    };
    let amplitudes = swinging_spring::solver::Amplitudes::new(
        num_complex::Complex64::new(1e-3, 2e-3),
        num_complex::Complex64::new(-1e-3, 0.0),
        num_complex::Complex64::new(5e-4, 0.0),
    )
    .expect("valid");
    let env = Envelope::new(&amplitudes.invariants().expect("valid"), Alpha::default())
        .expect("envelope");
    assert_eq!(p[2].to_bits(), env.p.to_bits());
}
