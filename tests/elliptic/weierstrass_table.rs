//! Weierstrass `ζ`, `℘`, `℘′`, `η1` and Jacobi's `Z` of complex argument against
//! `tests/data/weierstrass_reference.csv` (mpmath), evaluated at the table's
//! own `κ±` and `d±`, so this checks the functions, not the solver.

use crate::table::{parse, report, Worst};
use crate::tolerances::REL_LATTICE;
use num_complex::Complex64;
use swinging_spring::elliptic::{jacobi_zeta, Weierstrass};

fn rel(got: Complex64, want: Complex64) -> f64 {
    (got - want).norm() / want.norm().max(1.0)
}

#[test]
fn lattice_functions_match_the_reference_table() {
    let rows = parse(include_str!("../data/weierstrass_reference.csv"));
    let mut checks = [
        Worst::new("omega1", REL_LATTICE),
        Worst::new("omega3", REL_LATTICE),
        Worst::new("eta1", REL_LATTICE),
        Worst::new("zeta(kappa+)", REL_LATTICE),
        Worst::new("zeta(kappa-)", REL_LATTICE),
        Worst::new("Z(d+)", REL_LATTICE),
        Worst::new("Z(d-)", REL_LATTICE),
        Worst::new("wp(kappa+) = e+", REL_LATTICE),
        Worst::new("wp(kappa-) = e-", REL_LATTICE),
        Worst::new("wp'(kappa+) = 2iH/N^1.5", REL_LATTICE),
        Worst::new("wp'(kappa-) = 2iH/N^1.5", REL_LATTICE),
    ];
    for row in &rows {
        let l = &row.label;
        let (k, kp) = (row.num("k_complete"), row.num("k_prime"));
        let w = Weierstrass::new(row.num("e1") - row.num("e3"), k, kp);
        let c = |re: f64, im: f64| Complex64::new(re, im);
        let r = |got: f64, want: f64| (got - want).abs() / want.abs().max(1.0);
        checks[0].record(
            l,
            r(w.omega1(), row.num("omega1")),
            w.omega1(),
            row.num("omega1"),
        );
        checks[1].record(
            l,
            r(w.omega3().im, row.num("omega3_im")),
            w.omega3().im,
            row.num("omega3_im"),
        );
        checks[2].record(l, r(w.eta1(), row.num("eta1")), w.eta1(), row.num("eta1"));
        for (i, sign) in [(3, "plus"), (4, "minus")] {
            let kappa = c(row.num("omega1"), row.num(&format!("kappa_{sign}_im")));
            let want = c(
                row.num(&format!("zeta_kappa_{sign}_re")),
                row.num(&format!("zeta_kappa_{sign}_im")),
            );
            let got = w.zeta(kappa);
            checks[i].record(l, rel(got, want), got.norm(), want.norm());
            let d = c(k, row.num(&format!("d_{sign}_im")));
            let want = c(
                row.num(&format!("zjac_d_{sign}_re")),
                row.num(&format!("zjac_d_{sign}_im")),
            );
            let got = jacobi_zeta(d, k, kp);
            checks[i + 2].record(l, rel(got, want), got.norm(), want.norm());
            // ℘(κ±) = e± = (N ± 3J)/(6N) and ℘′(κ±) = +2iH/N^{3/2}, the
            // definitions of κ± (eq. Weier and Sec. 4.1).
            let (n, j, h) = (row.num("n"), row.num("j"), row.num("h"));
            let e_pm = if sign == "plus" {
                n + 3.0 * j
            } else {
                n - 3.0 * j
            } / (6.0 * n);
            let got = w.wp(kappa);
            checks[i + 4].record(l, rel(got, c(e_pm, 0.0)), got.norm(), e_pm);
            let want = c(0.0, 2.0 * h / n.powf(1.5));
            let got = w.wp_prime(kappa);
            checks[i + 6].record(l, rel(got, want), got.norm(), want.norm());
        }
    }
    report(&checks);
}
