//! `sn, cn, dn, am` against `tests/data/jacobi_reference.csv` (mpmath at 50 digits).

use crate::table::{parse, report, Worst};
use crate::tolerances::{ULPS_AM, ULPS_SN_CN_DN};
use swinging_spring::elliptic::JacobiElliptic;

/// Error in units of ε relative to `want` (with a floor of ε for values at a zero).
fn ulps(got: f64, want: f64) -> f64 {
    (got - want).abs() / (f64::EPSILON * want.abs().max(f64::EPSILON))
}

#[test]
fn sn_cn_dn_am_match_the_reference_table() {
    let rows = parse(include_str!("../data/jacobi_reference.csv"));
    assert!(rows.len() >= 300);
    let mut checks = [
        Worst::new("sn (ulps)", ULPS_SN_CN_DN),
        Worst::new("cn (ulps)", ULPS_SN_CN_DN),
        Worst::new("dn (ulps)", ULPS_SN_CN_DN),
        Worst::new("am (ulps of max(1,|am|))", ULPS_AM),
    ];
    for row in &rows {
        let (u, m) = (row.num("u"), row.num("m"));
        let f = JacobiElliptic::new(m).expect("m in [0, 1)");
        let v = f.eval(u);
        let label = format!("u={u} m={m}");
        for (check, (got, want)) in checks.iter_mut().zip([
            (v.sn, row.num("sn")),
            (v.cn, row.num("cn")),
            (v.dn, row.num("dn")),
        ]) {
            check.record(&label, ulps(got, want), got, want);
        }
        let am = row.num("am");
        let err = (v.am - am).abs() / (f64::EPSILON * am.abs().max(1.0));
        checks[3].record(&label, err, v.am, am);
    }
    report(&checks);
}
