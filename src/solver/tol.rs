//! Named tolerances of the solver, in one place, each with the reason for its value.

/// Relative tolerance for classifying a state's regime (Fig. QED): `j` counts as
/// 0 when `|j| ≤ REGIME_REL_TOL · n`, as `±n` when `n − |j| ≤ REGIME_REL_TOL · n`,
/// `h` as 0 when `|h| ≤ REGIME_REL_TOL · h00 · n^{3/2}` and as `±h_max` when
/// `h_max − |h| ≤ REGIME_REL_TOL · h_max`. States built from amplitudes carry
/// rounding of about 10⁻¹⁶ in `j` and `h`; 10⁻¹⁰ is far above that and far
/// below any physically distinguishable difference.
pub const REGIME_REL_TOL: f64 = 1e-10;

/// `|h|` is accepted up to `h_max · (1 + H_MAX_ACCEPT_REL)`: `h_max` itself is
/// computed to within about 2 ulps, so a value the service reported as
/// `h_max` (or `h` computed from amplitudes of an elliptic-parabolic mode) must
/// not be refused. A state beyond the true edge by less than this is treated
/// as lying on it (`P = 0`); a double just inside the edge keeps its true, small
/// `P ∝ √(h_max² − h²)` (about 1e-8 for `h` one ulp inside).
pub const H_MAX_ACCEPT_REL: f64 = 4.0 * f64::EPSILON;

/// Below this value of `1 − γ²` the term `λ Π(γ², m)` of eq. (dphi) is
/// evaluated in Heuman's form, which stays finite as `h → 0` (`1 − γ² → 0`,
/// where `Π` diverges and, at `h = 0`, is undefined); above it, by
/// `elliptic::lambda_pi`: Bulirsch's `cel` form, or Carlson's where the
/// modulus is within `BULIRSCH_MIN_MC` (1e-60) of the homoclinic limit and
/// `cel` no longer converges. The switch sits far below every physically
/// meaningful state (it needs `|h|/n^{3/2} ≲ 1e-100`), so the production path
/// is Bulirsch's; the tests check the three forms (Bulirsch, Carlson, Heuman)
/// agree.
pub const HEUMAN_SWITCH_NC: f64 = 1e-200;

/// Smallest accepted nonzero `|j|/n`. Below it `j/n` is subnormal once `n`
/// is reduced to `[1, 4)`: `1 − m` and `1 − γ²` keep only a few bits (Δφ was
/// off by 5e-4 rad at `h = 0`) or underflow to zero (no `K`). `j = 0` itself
/// is exact and accepted.
pub const J_MIN_REL: f64 = 1e-300;

/// Smallest and largest accepted `n`. Every derived quantity (`h_max ∝ n^{3/2}`,
/// the period `∝ n^{-1/2}`, and the squares used internally) then stays a
/// normal, finite double. The physics is scale invariant (amplitudes × s,
/// time ÷ s), so any state can be rescaled into this range.
pub const N_MIN: f64 = 1e-100;
/// See [`N_MIN`].
pub const N_MAX: f64 = 1e100;

/// Default `α` of the optimal formula (Optform) and of `Z0` in (Papprox): the
/// value the paper found by experiment.
pub const ALPHA_DEFAULT: f64 = 0.458;

/// Iteration cap of the Newton solve for the largest root `C1²`. The iteration
/// map has slope in `[1, 1.25]`, so convergence is quadratic from the first
/// step; 3–5 iterations are typical and the cap is never reached in practice.
pub const ROOT_MAX_ITER: usize = 40;
