//! Exact precession angle, theta form of Appendix B, eq. (delphi3):
//! `Δφ = −K(λ+ − λ−) − iK(Z(d+) − Z(d−))`.

use super::lattice::Lattice;
use crate::elliptic::jacobi_zeta;
use num_complex::Complex64;

/// eq. (delphi3) for `J ≥ 0`, `H ≥ 0`, as a complex number: the real part is
/// `Δφ`, the imaginary part vanishes to rounding (tested).
///
/// # Special cases
/// `J = 0`: `d+ = d−`, `λ+ = λ−`, `Δφ = 0`. `H = 0`: `λ± = 0`, `d+ = K`,
/// `d− = K + iK′`, and `Z(u + iK′) = Z(u) − iπ/(2K) + cn u dn u/sn u` gives `π/2`.
pub fn precession_theta(lattice: &Lattice) -> Complex64 {
    let k = lattice.k_complete;
    let z = |s: f64| jacobi_zeta(Complex64::new(k, s), k, lattice.k_complementary);
    let [lambda_plus, lambda_minus] = lattice.lambda;
    let i = Complex64::i();
    Complex64::new(-k * (lambda_plus - lambda_minus), 0.0)
        - i * k * (z(lattice.d_im[0]) - z(lattice.d_im[1]))
}
