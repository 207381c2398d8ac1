//! The Weierstrass lattice of a state and the auxiliary constants `κ±`
//! (Sec. 4.1) and `d±` (Appendix B) of the Weierstrass and theta forms.

use super::jacobi::{sides, Modulus, Side};
use crate::elliptic::{complete_k, incomplete_f, EllipticError, Weierstrass};
use crate::solver::cubic::{Reduced, Roots};

/// Everything the Weierstrass (delphi1) and theta (delphi3) forms need, for a
/// reduced state with `0 < J < N` and `0 < P` (off the edge `h = h_max`, where
/// `K′ = ∞`).
#[derive(Debug, Clone, Copy)]
pub struct Lattice {
    /// The complete integral `K(m)`.
    pub k_complete: f64,
    /// The complementary complete integral `K′ = K(1 − m)`.
    pub k_complementary: f64,
    /// The Weierstrass functions, `ω1 = K/√(e1−e3)`, `ω3 = iK′/√(e1−e3)`.
    pub weierstrass: Weierstrass,
    /// `Im κ±`: `κ± = ω1 + i t±` on the segment from `ω1` to `ω1 + ω3`, `℘(κ±) = e±`.
    pub kappa_im: [f64; 2],
    /// `Im d±`: `d± = K + i s±` on the segment from `K` to `K + iK′`, `sn² d± = γ±²/k²`.
    pub d_im: [f64; 2],
    /// `λ±` of eq. (dphi).
    pub lambda: [f64; 2],
}

impl Lattice {
    /// `None` when the lattice degenerates: `m = 0` (`h = ±h_max`, `K′ = ∞`).
    pub fn new(
        state: &Reduced,
        roots: &Roots,
        modulus: &Modulus,
    ) -> Result<Option<Lattice>, EllipticError> {
        let Some(k_complete) = modulus.k_complete else {
            return Ok(None);
        };
        if modulus.m == 0.0 {
            return Ok(None);
        }
        let k_complementary = complete_k(modulus.m)?;
        let n = state.n;
        let e1_minus_e3 = roots.d13 / n;
        let nu = e1_minus_e3.sqrt();
        let weierstrass = Weierstrass::new(e1_minus_e3, k_complete, k_complementary);
        let sides: [Side; 2] = sides(state, roots);
        let mut kappa_im = [0.0; 2];
        let mut d_im = [0.0; 2];
        for (i, side) in sides.iter().enumerate() {
            // ℘(ω1 + it) = e3 + (e1−e3) dn²(νt | mc) = e±  ⇔
            // sn²(νt | mc) = (e1 − e±)/(e1 − e2) = (C1² − N±)/(C1² − C2²), whose
            // complement is (N± − C2²)/(C1² − C2²).
            kappa_im[i] = incomplete_f(side.gap1, side.sqrt_gap * side.sqrt_gap, modulus.m)? / nu;
            // sn²(K + is | m) = 1/dn²(s | mc) = γ²/m  ⇔
            // sn²(s | mc) = (γ² − m)/(γ² mc), with complement m (1 − γ²)/(γ² mc).
            d_im[i] = incomplete_f(
                side.gamma_sq_minus_m(roots),
                modulus.m * side.sqrt_nc() * side.sqrt_nc(),
                modulus.m,
            )?;
        }
        Ok(Some(Lattice {
            k_complete,
            k_complementary,
            weierstrass,
            kappa_im,
            d_im,
            lambda: [sides[0].lambda, sides[1].lambda],
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::cubic::roots;
    use crate::solver::h_max;
    use num_complex::Complex64;

    /// `℘(κ±) = e±` and `℘′(κ±) = +2iH/N^{3/2}`, the sign the paper derives
    /// from `κ±` lying on the segment from `ω1` to `ω1 + ω3`; and
    /// `sn²(d±) = γ±²/k²` through `sn(K + is) = 1/dn(s | mc)`.
    #[test]
    fn kappa_and_d_satisfy_their_definitions() {
        for &(j, f) in &[(0.1, 0.3), (0.5, 0.5), (0.8, 0.9), (0.3, 1e-4), (0.95, 0.2)] {
            let state = Reduced::new(
                &crate::solver::Invariants::new(1.0, j, f * h_max(1.0, j)).expect("valid"),
            );
            let r = roots(&state);
            let modulus = Modulus::new(&r).expect("K");
            let lattice = Lattice::new(&state, &r, &modulus)
                .expect("ok")
                .expect("lattice");
            let w = &lattice.weierstrass;
            let e_pm = [(1.0 + 3.0 * j) / 6.0, (1.0 - 3.0 * j) / 6.0];
            for (i, e) in e_pm.iter().enumerate() {
                let kappa = Complex64::new(w.omega1(), lattice.kappa_im[i]);
                let wp = w.wp(kappa);
                assert!((wp - e).norm() < 1e-13, "j={j} f={f}: ℘(κ) = {wp}, e = {e}");
                let wp_prime = w.wp_prime(kappa);
                let want = Complex64::new(0.0, 2.0 * state.h);
                assert!(
                    (wp_prime - want).norm() < 1e-12 * want.norm().max(1e-3),
                    "j={j} f={f}: ℘′ = {wp_prime}, want {want}"
                );
                let side = sides(&state, &r)[i];
                let f_mc = crate::elliptic::JacobiElliptic::new(modulus.mc).expect("mc");
                let dn = f_mc.eval(lattice.d_im[i]).dn;
                let sn2 = 1.0 / (dn * dn);
                assert!(
                    (sn2 - side.gamma_sq / modulus.m).abs() < 1e-10 * sn2,
                    "j={j} f={f}"
                );
            }
        }
    }
}
