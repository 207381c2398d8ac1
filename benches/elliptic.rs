//! Cost of the elliptic core: `sn, cn, dn` per evaluation, and the two
//! `ellippi` calls that the Jacobi form of the precession replaces.
//! Run: `cargo bench --bench elliptic`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use num_complex::Complex64;
use swinging_spring::elliptic::{complete_k, jacobi_zeta, JacobiElliptic, Weierstrass};

fn bench(c: &mut Criterion) {
    for m in [0.3, 0.9, 0.999_999] {
        let f = JacobiElliptic::new(m).expect("m");
        let k = f.quarter_period();
        c.bench_function(&format!("sn_cn_dn m={m}"), |b| {
            let mut u = 0.1;
            b.iter(|| {
                u += 0.37;
                if u > 40.0 * k {
                    u = 0.1;
                }
                black_box(f.eval(black_box(u)))
            })
        });
    }
    c.bench_function("JacobiElliptic::new m=0.9", |b| {
        b.iter(|| black_box(JacobiElliptic::new(black_box(0.9))))
    });
    c.bench_function("two ellip::ellippi calls", |b| {
        b.iter(|| {
            let m = black_box(0.48);
            black_box(ellip::ellippi(black_box(0.55), m).unwrap_or(0.0))
                + black_box(ellip::ellippi(black_box(0.83), m).unwrap_or(0.0))
        })
    });
    let (k, kp) = (complete_k(0.52).expect("K"), complete_k(0.48).expect("K'"));
    let w = Weierstrass::new(0.9, k, kp);
    c.bench_function("weierstrass zeta", |b| {
        b.iter(|| black_box(w.zeta(black_box(Complex64::new(w.omega1(), 0.3)))))
    });
    c.bench_function("jacobi zeta (complex)", |b| {
        b.iter(|| black_box(jacobi_zeta(black_box(Complex64::new(k, 0.4)), k, kp)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
