//! Named tolerances of the solver tests, with the reason for each.

/// Roots, `P`, `T`, `h_max`, `m`, `K`: relative error against the 120-digit
/// table. The service promises 1e-12; the solver reaches a few ε (≤ 5e-16
/// measured), so the test holds it to about 45 ε to catch any regression.
pub const REL_ENVELOPE: f64 = 1e-14;
/// Exact `Δφ`: absolute error in radians against the table (promised: 1e-11;
/// measured: ≤ 1.2e-15, i.e. about 5 ε of π/2).
pub const ABS_PRECESSION_RAD: f64 = 1e-14;
/// Elementary approximations: absolute error in radians (closed forms with a
/// handful of operations; limited only by rounding).
pub const ABS_APPROX_RAD: f64 = 1e-13;
