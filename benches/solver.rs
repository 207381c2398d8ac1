//! Cost of the solver: the full envelope of a state, the roots of the cubic,
//! and each exact form of the precession from given roots.
//! Run: `cargo bench --bench solver`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use swinging_spring::solver::batch::{envelopes, envelopes_on, Quantity, StateColumns};
use swinging_spring::solver::cubic::{roots, Reduced};
use swinging_spring::solver::envelope::EnvelopeCore;
use swinging_spring::solver::lanes::{for_each_core, KernelPath};
use swinging_spring::solver::precession::jacobi::{modulus_and_precession, Modulus};
use swinging_spring::solver::precession::lattice::Lattice;
use swinging_spring::solver::precession::theta::precession_theta;
use swinging_spring::solver::precession::weierstrass::precession_weierstrass;
use swinging_spring::solver::{h_max, Alpha, Envelope, ExactForms, Invariants};

fn bench(c: &mut Criterion) {
    let states: Vec<Invariants> = [(0.3, 0.4), (0.7, 0.9), (0.05, 0.1), (0.5, 0.01)]
        .iter()
        .map(|&(j, f)| Invariants::new(1.0, j, f * h_max(1.0, j)).expect("valid"))
        .collect();
    c.bench_function(
        "envelope (roots, P, T, dphi, approximations), per state",
        |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % states.len();
                black_box(Envelope::new(black_box(&states[i]), Alpha::default()))
            })
        },
    );
    // The 200 × 200 grid of the NumPy/SciPy peer (`benches/peer/envelope_peer.py`),
    // one core: j = (i+1)/201, h = k/199 · h_max(j).
    let grid: Vec<Invariants> = (0..200)
        .flat_map(|i| {
            let j = f64::from(i + 1) / 201.0;
            let edge = h_max(1.0, j);
            (0..200)
                .map(move |k| Invariants::new(1.0, j, f64::from(k) / 199.0 * edge).expect("valid"))
        })
        .collect();
    c.bench_function("envelope grid 200 x 200, one core", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for state in &grid {
                let envelope = Envelope::new(black_box(state), Alpha::default()).expect("envelope");
                sum += envelope.precession_rad;
            }
            black_box(sum)
        })
    });
    // The core fields of `POST /envelopes` (P, T, Δφ, regime) on the same grid,
    // the states validated in the loop as the batch does.
    let columns: Vec<(f64, f64, f64)> = grid.iter().map(|s| (s.n(), s.j(), s.h())).collect();
    c.bench_function("envelope core fields grid 200 x 200, one core", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for &(n, j, h) in &columns {
                let state = Invariants::new(black_box(n), j, h).expect("valid");
                let core = EnvelopeCore::new(&state).expect("envelope");
                sum += core.p() + core.period().unwrap_or(0.0) + core.precession_rad();
                sum += core.regime() as u8 as f64;
            }
            black_box(sum)
        })
    });
    // The batch on the same grid, one core, on each kernel path this CPU
    // runs: the core fields (P, T, Δφ, regime) and every field.
    let (gn, gj, gh): (Vec<f64>, Vec<f64>, Vec<f64>) = {
        let mut cols = (vec![], vec![], vec![]);
        for s in &grid {
            cols.0.push(s.n());
            cols.1.push(s.j());
            cols.2.push(s.h());
        }
        cols
    };
    let one_core = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let core_fields = [
        Quantity::P,
        Quantity::Period,
        Quantity::PrecessionRad,
        Quantity::Regime,
    ];
    // The kernel alone (validated states in, each core lent to a sum).
    for path in KernelPath::available() {
        let name = format!("kernel cores grid 200 x 200, one core, {}", path.name());
        c.bench_function(&name, |b| {
            b.iter(|| {
                let mut sum = 0.0;
                for_each_core(path, black_box(&grid), |_, core| {
                    sum += core.map_or(0.0, |c| c.precession_rad());
                });
                black_box(sum)
            })
        });
    }
    for path in KernelPath::available() {
        for (what, quantities) in [
            ("core fields", &core_fields[..]),
            ("every field", &Quantity::ALL[..]),
        ] {
            let name = format!("batch {what} grid 200 x 200, one core, {}", path.name());
            c.bench_function(&name, |b| {
                b.iter(|| {
                    let states = StateColumns::Invariants([&gn, &gj, &gh]);
                    one_core.install(|| {
                        black_box(envelopes_on(
                            path,
                            black_box(states),
                            quantities,
                            Alpha::default(),
                        ))
                    })
                })
            });
        }
    }
    // The batch kernel of `POST /envelopes` on the 400 × 250 grid of
    // `benches/peer/batch_peer.py`, core fields, rayon on every core.
    let (mut bn, mut bj, mut bh) = (vec![], vec![], vec![]);
    for i in 0..400 {
        let j = f64::from(i + 1) / 401.0;
        let edge = h_max(1.0, j);
        for k in 0..250 {
            bn.push(1.0);
            bj.push(j);
            bh.push(f64::from(k) / 249.0 * edge);
        }
    }
    let core = [
        Quantity::P,
        Quantity::Period,
        Quantity::PrecessionRad,
        Quantity::Regime,
    ];
    c.bench_function(
        "batch envelopes 100 000 states, core fields, all cores",
        |b| {
            b.iter(|| {
                let states = StateColumns::Invariants([&bn, &bj, &bh]);
                black_box(envelopes(black_box(states), &core, Alpha::default()))
            })
        },
    );
    let reduced: Vec<Reduced> = states.iter().map(Reduced::new).collect();
    c.bench_function("roots of the cubic", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % reduced.len();
            black_box(roots(black_box(&reduced[i])))
        })
    });
    let prepared: Vec<_> = reduced
        .iter()
        .map(|r| {
            let rs = roots(r);
            let modulus = Modulus::new(&rs).expect("K");
            let lattice = Lattice::new(r, &rs, &modulus)
                .expect("ok")
                .expect("lattice");
            (*r, rs, modulus, lattice)
        })
        .collect();
    c.bench_function("dphi Jacobi form from roots (K + 2 lambda*Pi)", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % prepared.len();
            let (r, rs, _, _) = &prepared[i];
            black_box(modulus_and_precession(r, rs))
        })
    });
    c.bench_function("lattice (K', kappa, d) from roots", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % prepared.len();
            let (r, rs, modulus, _) = &prepared[i];
            black_box(Lattice::new(r, rs, modulus))
        })
    });
    c.bench_function("delphi1 Weierstrass form from lattice", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % prepared.len();
            black_box(precession_weierstrass(&prepared[i].3))
        })
    });
    c.bench_function("delphi3 theta form from lattice", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % prepared.len();
            black_box(precession_theta(&prepared[i].3))
        })
    });
    c.bench_function(
        "map 200 x 200 (envelopes in parallel, errors, best alpha)",
        |b| {
            b.iter(|| {
                black_box(swinging_spring::solver::map::map(
                    swinging_spring::solver::Scale::ONE,
                    200,
                    200,
                    Alpha::default(),
                ))
            })
        },
    );
    c.bench_function("all three exact forms from invariants", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % states.len();
            black_box(ExactForms::new(black_box(&states[i])))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
