//! Exact precession angle, Weierstrass form, eq. (delphi1):
//! `Δφ = −iω1 (ζ(κ+) − ζ(κ−)) + iζ(ω1)(κ+ − κ−)`.

use super::lattice::Lattice;
use num_complex::Complex64;

/// eq. (delphi1) for `J ≥ 0`, `H ≥ 0`, as a complex number: the real part is
/// `Δφ`, the imaginary part vanishes to rounding (tested).
///
/// # Special cases
/// `J = 0`: `κ+ = κ−`, `Δφ = 0`. `H = 0`: `κ+ = ω1`, `κ− = −ω2`, and Legendre's
/// relation (ozoz) gives `π/2` (eq. dphihalfpi). Both are covered by the
/// formula itself; the caller handles `J = 0`, `J = N` and `m = 0`, where the
/// lattice is degenerate or the sides coincide.
pub fn precession_weierstrass(lattice: &Lattice) -> Complex64 {
    let w = &lattice.weierstrass;
    let omega1 = Complex64::new(w.omega1(), 0.0);
    let kappa_plus = Complex64::new(w.omega1(), lattice.kappa_im[0]);
    let kappa_minus = Complex64::new(w.omega1(), lattice.kappa_im[1]);
    let i = Complex64::i();
    -i * omega1 * (w.zeta(kappa_plus) - w.zeta(kappa_minus))
        + i * w.eta1() * (kappa_plus - kappa_minus)
}
