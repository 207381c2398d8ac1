//! `sn, cn, dn, am`, `K` and `F` against `tests/data/jacobi_reference.csv`
//! (mpmath at 50 digits).

use crate::table::{parse, report, Row, Worst};
use crate::tolerances::{ULPS_AM, ULPS_F, ULPS_K, ULPS_K_AGM, ULPS_SN_CN_DN};
use swinging_spring::elliptic::{
    complete_k, complete_k_and_lambda_pi, incomplete_f, JacobiElliptic,
};

/// Error in units of ε relative to `want` (with a floor of ε for values at a zero).
fn ulps(got: f64, want: f64) -> f64 {
    (got - want).abs() / (f64::EPSILON * want.abs().max(f64::EPSILON))
}

fn table() -> Vec<Row> {
    parse(include_str!("../data/jacobi_reference.csv"))
}

/// Each method (the AGM descent for `m ≤ 1/2`, the complementary theta
/// series for `m > 1/2`) reported on its own.
#[test]
fn sn_cn_dn_am_match_the_reference_table() {
    let rows = table();
    assert!(rows.len() >= 300);
    let mut checks = [
        Worst::new("sn, m ≤ 1/2 (ulps)", ULPS_SN_CN_DN),
        Worst::new("cn, m ≤ 1/2 (ulps)", ULPS_SN_CN_DN),
        Worst::new("dn, m ≤ 1/2 (ulps)", ULPS_SN_CN_DN),
        Worst::new("am, m ≤ 1/2 (ulps of max(1,|am|))", ULPS_AM),
        Worst::new("sn, m > 1/2 (ulps)", ULPS_SN_CN_DN),
        Worst::new("cn, m > 1/2 (ulps)", ULPS_SN_CN_DN),
        Worst::new("dn, m > 1/2 (ulps)", ULPS_SN_CN_DN),
        Worst::new("am, m > 1/2 (ulps of max(1,|am|))", ULPS_AM),
    ];
    for row in &rows {
        let (u, m) = (row.num("u"), row.num("m"));
        let f = JacobiElliptic::new(m).expect("m in [0, 1)");
        let v = f.eval(u);
        let label = format!("u={u} m={m}");
        let branch = if m > 0.5 { 4 } else { 0 };
        let [sn, cn, dn, am] = &mut checks[branch..branch + 4] else {
            unreachable!()
        };
        for (check, (got, want)) in [sn, cn, dn].into_iter().zip([
            (v.sn, row.num("sn")),
            (v.cn, row.num("cn")),
            (v.dn, row.num("dn")),
        ]) {
            check.record(&label, ulps(got, want), got, want);
        }
        let want = row.num("am");
        let err = (v.am - want).abs() / (f64::EPSILON * want.abs().max(1.0));
        am.record(&label, err, v.am, want);
    }
    report(&checks);
}

/// The table's rows at `u = K(m)` hold the double nearest the 50-digit `K`
/// (one for each of its 11 parameters, `m = 0` to `1 − 2⁻⁴⁰`, all with `1 − m`
/// exact for `m ≥ 1/2`).
#[test]
fn complete_k_and_the_quarter_period_match_the_reference_table() {
    let mut checks = [
        Worst::new("complete_k (ulps)", ULPS_K),
        Worst::new("quarter_period (ulps)", ULPS_K),
        Worst::new("complete_k_and_lambda_pi K (ulps)", ULPS_K_AGM),
    ];
    let mut found = 0;
    for row in &table() {
        let (u, m) = (row.num("u"), row.num("m"));
        let f = JacobiElliptic::new(m).expect("m in [0, 1)");
        if (u - f.quarter_period()).abs() > 1e-14 * u {
            continue;
        }
        found += 1;
        let label = format!("m={m}");
        let k = complete_k(1.0 - m).expect("K");
        checks[0].record(&label, ulps(k, u), k, u);
        checks[1].record(&label, ulps(f.quarter_period(), u), f.quarter_period(), u);
        let (k_agm, []) = complete_k_and_lambda_pi(1.0 - m, [], []).expect("K");
        checks[2].record(&label, ulps(k_agm, u), k_agm, u);
    }
    assert_eq!(found, 11, "one row at u = K(m) for each parameter");
    report(&checks);
}

/// `F(am u | m) = u` for `0 < u ≤ K`, with the amplitude given to
/// [`incomplete_f`] as `tan²φ = sn²/cn²` from the table's `sn`, `cn` (so the
/// error includes the rounding of their squares).
#[test]
fn incomplete_f_inverts_the_amplitude_of_the_reference_table() {
    let mut check = Worst::new("incomplete_f (ulps)", ULPS_F);
    let mut rows_checked = 0;
    for row in &table() {
        let (u, m) = (row.num("u"), row.num("m"));
        let k = JacobiElliptic::new(m).expect("m").quarter_period();
        if !(u > 0.0 && u <= k) {
            continue;
        }
        rows_checked += 1;
        let (sn, cn) = (row.num("sn"), row.num("cn"));
        let got = incomplete_f(sn * sn, cn * cn, 1.0 - m).expect("F");
        check.record(&format!("u={u} m={m}"), ulps(got, u), got, u);
    }
    assert!(rows_checked >= 80, "{rows_checked} rows");
    report(&[check]);
}
