//! The regime of a state (Fig. QED) at every scale of `n`: each equality of
//! `Regime::classify` holds to within `REGIME_REL_TOL` relative to its own
//! scale (`n` for `j`, `n^{3/2}/√54` for `h = 0`, `h_max` for `|h| = h_max`),
//! so a state just inside a tolerance is classified as on the special
//! solution, and one just outside is not, whatever `n`.

use swinging_spring::solver::tol::REGIME_REL_TOL;
use swinging_spring::solver::{h_max, Regime};

/// From tiny to huge: the tolerances scale with `n`, not only at `n = 1`.
const SCALES: [f64; 8] = [1e-80, 1e-6, 0.02, 0.37, 1.0, 37.0, 1e6, 1e80];

/// Just inside, and just outside, a tolerance.
const INSIDE: f64 = 0.5 * REGIME_REL_TOL;
const OUTSIDE: f64 = 2.0 * REGIME_REL_TOL;

/// `(j, h)` in units of `n` and of `h_max(n, j)`, with the expected regime.
fn cases() -> Vec<(f64, f64, Regime)> {
    use Regime::*;
    vec![
        // The homoclinic point, and within the tolerance of it.
        (0.0, 0.0, Homoclinic),
        (INSIDE, INSIDE, Homoclinic),
        (-INSIDE, -INSIDE, Homoclinic),
        // Just off it in h: planar; in j: pulsating.
        (0.0, OUTSIDE, Planar),
        (INSIDE, -OUTSIDE, Planar),
        (OUTSIDE, 0.0, Pulsating),
        (-OUTSIDE, INSIDE, Pulsating),
        // Conical: |j| = n, within the tolerance; not beyond it.
        (1.0, 0.0, Conical),
        (-1.0, 0.0, Conical),
        (1.0 - INSIDE, 0.0, Conical),
        (-(1.0 - INSIDE), 0.0, Conical),
        (1.0 - OUTSIDE, 0.0, Pulsating),
        (1.0 - OUTSIDE, 0.5, Pulsating),
        // Cup and cap: j = 0, h = ±h_max.
        (0.0, 1.0, Cup),
        (0.0, 1.0 - INSIDE, Cup),
        (INSIDE, 1.0, Cup),
        (0.0, -1.0, Cap),
        (-INSIDE, -(1.0 - INSIDE), Cap),
        (0.0, 1.0 - OUTSIDE, Planar),
        (0.0, -(1.0 - OUTSIDE), Planar),
        // Planar: j = 0, 0 < |h| < h_max.
        (0.0, 0.5, Planar),
        (0.0, -0.5, Planar),
        // Elliptic-parabolic: |h| = h_max, j ≠ 0.
        (0.4, 1.0, EllipticParabolic),
        (-0.4, -1.0, EllipticParabolic),
        (0.4, 1.0 - INSIDE, EllipticParabolic),
        (OUTSIDE, 1.0, EllipticParabolic),
        (OUTSIDE, -1.0, EllipticParabolic),
        (0.4, 1.0 - OUTSIDE, Pulsating),
        // Everything else.
        (0.3, 0.5, Pulsating),
        (-0.3, -0.5, Pulsating),
        (0.9, 0.0, Pulsating),
    ]
}

#[test]
fn each_regime_holds_to_within_its_tolerance_at_every_scale() {
    for n in SCALES {
        for (j_rel, h_rel, expected) in cases() {
            let j = j_rel * n;
            let h_max = h_max(n, j);
            // h_max(n, j) = n^{3/2}/√54 to within 1e-20 where j ≈ 0, so near
            // h = 0 this measures h on the scale of the h = 0 tolerance too.
            let h = h_rel * h_max;
            assert_eq!(
                Regime::classify(n, j, h, h_max),
                expected,
                "n = {n:e}, j = {j_rel} n = {j:e}, h = {h_rel} (h_max = {h_max:e}) = {h:e}"
            );
        }
    }
}

/// `h = 0` is measured on `n^{3/2}/√54` and `j = 0` on `n`: 10 % inside the
/// tolerance is the special solution, 10 % outside is not, at every scale.
#[test]
fn zero_h_and_zero_j_are_measured_on_their_own_scales() {
    for n in SCALES {
        let h00 = n * n.sqrt() / 54f64.sqrt();
        for (h, expected) in [
            (0.9 * REGIME_REL_TOL * h00, Regime::Homoclinic),
            (1.1 * REGIME_REL_TOL * h00, Regime::Planar),
        ] {
            assert_eq!(
                Regime::classify(n, 0.0, h, h_max(n, 0.0)),
                expected,
                "n = {n:e}, h = {h:e}"
            );
        }
        for (j, expected) in [
            (0.9 * REGIME_REL_TOL * n, Regime::Homoclinic),
            (1.1 * REGIME_REL_TOL * n, Regime::Pulsating),
        ] {
            assert_eq!(
                Regime::classify(n, j, 0.0, h_max(n, j)),
                expected,
                "n = {n:e}, j = {j:e}"
            );
        }
    }
}
