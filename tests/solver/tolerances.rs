//! Named tolerances of the solver tests, with the reason for each.

/// Roots, `P`, `T`, `h_max`, `m`, `K`: relative error against the 120-digit
/// table. The service promises 1e-12; the solver reaches a few ε (≤ 5e-16
/// measured), so the test holds it to about 45 ε to catch any regression.
pub const REL_ENVELOPE: f64 = 1e-14;
/// Exact `Δφ`: absolute error in radians against the 120-digit table
/// (promised: 1e-11; measured: 8.9e-16, about 4 ε of π/2, before and after the
/// kernel of the batch issue). Held at 1e-15: a faster kernel must not cost a
/// digit.
pub const ABS_PRECESSION_RAD: f64 = 1e-15;
/// Elementary approximations: absolute error in radians (closed forms with a
/// handful of operations; limited only by rounding).
pub const ABS_APPROX_RAD: f64 = 1e-13;
/// `rtol = atol` of the DOP853 reference integration: near the smallest
/// tolerance at which an 8th-order method in double precision still behaves.
pub const DOP853_TOL: f64 = 1e-12;
/// Exact `Δφ` against DOP853 over one period, in radians: a loose bound for
/// an independent check, set by `DOP853_TOL` (measured: ≤ 6.5e-15 rad over the
/// grid, at (1, −0.1, −0.05·h_max), with one 8th-order step per segment).
pub const ABS_DOP853_PRECESSION_RAD: f64 = 1e-9;
/// `||C(T)|² − |C(0)|²|` after one solver period `T` of the DOP853
/// trajectory: checks `T` to first order, since the start is no turning point
/// (measured: ≤ 3.7e-15).
pub const ABS_DOP853_PERIODICITY: f64 = 1e-9;
/// Drift of `N`, `J`, `H` along the DOP853 trajectory (`N = 1`): the
/// integrator is not symplectic, but at `DOP853_TOL` it conserves them closely
/// (measured: ≤ 5.7e-15).
pub const ABS_DOP853_INVARIANT_DRIFT: f64 = 1e-10;
/// Largest change of `arg(A conj B)` between two samples for the phase
/// unwrapping to be trustworthy (an ambiguity needs a step of π; measured:
/// ≤ 0.122 rad with 1000 samples per period).
pub const MAX_PHASE_STEP_RAD: f64 = std::f64::consts::FRAC_PI_2;
/// Invariants of the amplitudes built for a state `(N = 1, J, H)`, absolute:
/// a few ulps of rounding in the square roots and the complex product.
pub const ABS_SETUP_INVARIANT: f64 = 1e-15;
/// `|Δφ| ≤ π/2 + this`: `π/2` itself is attained (h → 0, conical) and may be
/// reported an ulp high.
pub const ABS_PRECESSION_BOUND_RAD: f64 = 1e-15;
/// The same next to the homoclinic corner, `m` within 1e-120 of 1 (`J/N` and
/// `H/h_max` below ~1e-200): eq. (dphi) is there the difference of two `λΠ`
/// each of size ~`K(m) ≈ ln(4/k')`, up to ~700, so rounding leaves `|Δφ|` up
/// to a few hundred ulps above the true value (which is below `π/2`).
/// Measured: at most 1.79e-13 on a 3000 × 3300 log grid of `j/n ∈ [1e-300, 1]`,
/// `h/h_max ∈ [1e-330, 1]` (n = 1); proptest found 1.78e-13 at
/// `(1, 1.33e-238, 3.15e-319)`, over the earlier bound of 1e-13.
pub const ABS_PRECESSION_BOUND_CORNER_RAD: f64 = 3e-13;
/// `Δφ(−j, h) = Δφ(j, −h) = −Δφ(j, h)`: the solver evaluates every sign at
/// `(|j|, |h|)`, so the symmetry is exact up to rounding of `Δφ ≤ π/2`.
pub const ABS_SIGN_SYMMETRY_RAD: f64 = 1e-15;
/// Scale invariance `(n, j, h) → (s²n, s²j, s³h)` for a generic `s`: the
/// scaled inputs are rounded (≈ 2 ε relative), which the envelope amplifies
/// only mildly away from the domain's edges (measured over 2·10⁵ random
/// states: P 1.5e-14, Δφ 2.2e-15, T 6.5e-16 relative).
pub const REL_SCALE_INVARIANCE: f64 = 1e-13;

/// Weierstrass and theta forms against the table and each other: promised
/// 1e-10 rad; measured ≤ 4.5e-15 (about 20 ε of π/2), held to 1e-13.
pub const ABS_FORMS_RAD: f64 = 1e-13;
/// Imaginary part left by eqs. (delphi1), (delphi3), zero in exact arithmetic.
pub const ABS_FORMS_IMAG: f64 = 1e-12;

/// Trajectories (analytic and DOP853) against the mpmath reference over
/// t ∈ [0, 20], absolute in the amplitudes (the target: 1e-8).
pub const ABS_TRAJECTORY: f64 = 1e-8;
/// N, J, H along a trajectory (the target: 1e-10).
pub const ABS_INVARIANT_DRIFT: f64 = 1e-10;

/// Relative drift of the energy (`energy_full` / `energy_cubic`) and of `L_z`
/// along the DOP853 pendulum over 100 pendular periods, sampled 2000 times
/// (each interval integrated afresh at `DOP853_TOL`; measured ≤ 7.2e-11 for
/// the energy, ≤ 2.7e-12 for `L_z`).
pub const REL_PENDULUM_DRIFT: f64 = 1e-8;
/// The measuring procedure of the pendulum precession (period-averaged
/// demodulated amplitudes, least-squares peaks) applied to the exact envelope:
/// it must return the envelope's `Δφ` (measured: ≤ 4.9e-7 rad, from the
/// averaging and the fits).
pub const ABS_PRECESSION_PROCEDURE_RAD: f64 = 1e-5;
/// Error of the pendulum's precession against the envelope at the smallest
/// amplitude `ε = 0.005` (measured: 3.5e-4 rad full, 1.4e-3 rad cubic); the
/// error is O(ε) (second-order frequency shifts accumulated over a pulsation
/// period of O(1/ε) pendular periods).
pub const ABS_PENDULUM_PRECESSION_RAD: f64 = 5e-3;
/// Largest ratio of the precession errors at `ε/2` and `ε`: first-order
/// convergence gives 0.5 (measured: 0.47–0.50).
pub const MAX_PRECESSION_ERROR_RATIO: f64 = 0.6;
/// Positions of the bob reconstructed by the three-wave model at `t = 0`,
/// absolute in metres for excursions of a few cm (rounding of `κ` and the
/// complex map; measured: 3.5e-18, and 2.8e-17 m/s for the velocities, which
/// the map reproduces exactly at `t = 0`).
pub const ABS_RECONSTRUCTION: f64 = 1e-12;

/// The approximate inverse (InverseJH), `J` and `H` against the mpmath table:
/// a closed form of a few roundings (`sin`, `cos`, `√`), so a few ε relative
/// (or of `N` where `J` or `H` is zero).
pub const REL_INVERSE_APPROXIMATE: f64 = 1e-15;
