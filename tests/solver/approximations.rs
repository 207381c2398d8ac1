//! The approximations at the far ends of their formulas. Appendix C's closed
//! form has a branch for `J → 0` (where `g² = (H/c)²` overflows) beside the
//! general one, and a removable singularity at `J³ = H²` (`w = 0`); each must
//! give what the general formula tends to.

use std::f64::consts::SQRT_2;
use swinging_spring::solver::{h_max, Alpha, Envelope, Invariants};

fn appendix_c(n: f64, j: f64, h: f64) -> f64 {
    let inv = Invariants::new(n, j, h).expect("a valid state");
    Envelope::new(&inv, Alpha::default())
        .expect("envelope")
        .approximations
        .appendix_c
}

/// As `J → 0+` at fixed `H > 0` both terms of Appendix C tend to `π/4`, and
/// their difference to 0 like `J` (the precession of a planar swing): within
/// rounding of 0 for `J/N` from 1e-140 (the general branch) through 1e-200
/// (`g²` overflows) to the smallest doubles at `N = 1e-100`.
#[test]
fn appendix_c_vanishes_as_j_vanishes_on_every_branch() {
    for (n, j) in [
        (1.0, 1e-140),
        (1.0, 1e-200),
        (1e-100, 5e-324),
        (1e-100, 1e-310),
    ] {
        let h = 0.5 * h_max(n, j);
        let value = appendix_c(n, j, h);
        assert!(value.abs() <= 1e-15, "n = {n}, j = {j}: {value}");
    }
    // And it grows with J from there: the branches meet the general formula.
    assert!(appendix_c(1.0, 1e-3, 0.5 * h_max(1.0, 1e-3)) > 1e-4);
}

/// At `J³ = H²` the second term's `S(w)` has `w = 0` exactly for some `H`
/// (found by stepping `H` one double at a time; `w` as the closed form
/// computes it), where `S(0) = 1` is its limit: the value there lies between
/// its neighbours' and is finite.
#[test]
fn appendix_c_is_continuous_where_w_is_zero() {
    let (n, mut found) = (1.0_f64, 0);
    for j in [0.1_f64, 0.05, 0.02, 0.15, 0.2, 0.07, 0.12, 0.03, 0.09, 0.11] {
        let root = (n + 3.0 * j).sqrt();
        let c = j * (5.0 * j + n) / (2.0 * SQRT_2 * root);
        let w = |h: f64| {
            let g = h / c;
            8.0 * j * (n + 3.0 * j) / ((5.0 * j + n) * (5.0 * j + n)) - g * g
        };
        let mut h = j.powf(1.5);
        assert!(h < h_max(n, j), "J³ = H² lies inside the domain at j = {j}");
        for _ in 0..64 {
            if w(h) == 0.0 {
                break;
            }
            h = if w(h) > 0.0 {
                h.next_up()
            } else {
                h.next_down()
            };
        }
        if w(h) != 0.0 {
            continue; // the crossing falls between two doubles here
        }
        found += 1;
        let (below, at, above) = (
            appendix_c(n, j, h.next_down()),
            appendix_c(n, j, h),
            appendix_c(n, j, h.next_up()),
        );
        assert!(at.is_finite(), "j = {j}, h = {h}: {at}");
        assert!(
            (at - below).abs() <= 1e-14 && (above - at).abs() <= 1e-14,
            "j = {j}: {below}, {at}, {above}"
        );
    }
    assert!(found > 0, "no j gave w = 0 exactly");
}
