//! One group of states (a vector's lanes) through the production path of
//! [`EnvelopeCore::new`](crate::solver::envelope::EnvelopeCore::new): the
//! roots of [`crate::solver::cubic::roots`], the two sides of eq. (dphi) of
//! [`crate::solver::precession::jacobi`] and the Gauss transformation of
//! [`crate::elliptic::complete_k_and_lambda_pi`], each line the scalar
//! line's operations in its order. Where the scalar code branches, both
//! arms are computed and the lane takes its own; where it iterates to a
//! tolerance, each lane keeps the values of the step at which *it* stopped
//! (later steps run on but are not taken). A lane the production path does
//! not cover (the iterations not converging, `mc` or a `1 − γ²` below the
//! switches to Carlson's and Heuman's forms) comes back not `ok`, and the
//! caller computes it with the scalar path.
//!
//! Preconditions, checked by the caller: each lane a reduced state
//! ([`crate::solver::cubic::Reduced`]) with `0 < J < N` and
//! `H ≥ H_SQUARE_MIN` (so `H²` is a normal double).

use super::double_double::DdLanes;
use super::value::{Lanes, Mask};
use crate::elliptic::gauss::{CA, MAX_STEPS};
use crate::elliptic::BULIRSCH_MIN_MC;
use crate::solver::cubic::NEWTON_LAST_STEP;
use crate::solver::tol::{HEUMAN_SWITCH_NC, ROOT_MAX_ITER};
use pulp::Simd;
use std::f64::consts::FRAC_PI_2;

/// What [`group`] finds for each lane: the fields of
/// [`crate::solver::cubic::Roots`], `m`, `mc`, `K` and both `λ Π`.
#[derive(Debug, Clone, Copy)]
pub(super) struct GroupOut<S: Simd> {
    pub(super) c1_sq: Lanes<S>,
    pub(super) c2_sq: Lanes<S>,
    pub(super) c3_sq: Lanes<S>,
    pub(super) d21: Lanes<S>,
    pub(super) d13: Lanes<S>,
    pub(super) d12: Lanes<S>,
    pub(super) y1: Lanes<S>,
    pub(super) y2: Lanes<S>,
    pub(super) m: Lanes<S>,
    pub(super) mc: Lanes<S>,
    pub(super) k: Lanes<S>,
    pub(super) pi_plus: Lanes<S>,
    pub(super) pi_minus: Lanes<S>,
    /// The lanes the production path covers.
    pub(super) ok: Mask<S>,
}

/// Roots, modulus and both `λ Π` of the reduced states `(n, j, h)`.
#[inline(always)]
pub(super) fn group<S: Simd>(simd: S, n: Lanes<S>, j: Lanes<S>, h: Lanes<S>) -> GroupOut<S> {
    // cubic::roots, with Squares::of(0.5 j, h) where H² is normal.
    let half_j = 0.5 * j;
    let quarter_j_sq = half_j * half_j;
    let h_sq = h * h;
    let distance_to_half_n = |z: Lanes<S>| (quarter_j_sq + h_sq / z).sqrt();
    // cubic::z_max
    let s = (n * n + 3.0 * j * j).sqrt();
    let z = 0.5 * (n - j) * (n + j) / (2.0 * n + s);
    // cubic::shifted_coefficients
    let n_plus = DdLanes::sum(n, j).mul_f64(n.constant(0.5));
    let n_minus = DdLanes::diff(n, j).mul_f64(n.constant(0.5));
    let zz = DdLanes::from_lanes(z);
    let phi0 = zz
        .mul(zz.sub(n_plus))
        .mul(zz.sub(n_minus))
        .sub(DdLanes::product(h, h))
        .to_lanes();
    let phi1 = DdLanes::product(3.0 * z, z)
        .sub(DdLanes::product(2.0 * n, z))
        .add(n_plus.mul(n_minus))
        .to_lanes();
    let (c1_sq, y1, newton_converged) = largest_root(simd, n, j, h_sq, distance_to_half_n);
    let w1 = c1_sq - z;
    let (w2_deflated, w3_deflated) = deflate(phi0, phi1, w1);
    let on_edge = phi0.le(phi0.constant(0.0));
    let zero = z.constant(0.0);
    let w2 = on_edge.select(zero, w2_deflated);
    let w3 = on_edge.select(zero, w3_deflated);
    let d12_estimate = y1 + distance_to_half_n(z + w2);
    let c2_sq = d12_estimate
        .le(0.5 * c1_sq)
        .select(c1_sq - d12_estimate, z + w2);
    let y2 = distance_to_half_n(c2_sq);
    let d12 = y1 + y2;
    let near_double_root = (w2 - w3).le(0.5 * c2_sq);
    let c3_vieta = h_sq / (c1_sq * c2_sq);
    let c3_sq = near_double_root.select(c2_sq - (w2 - w3), c3_vieta);
    let d21 = near_double_root.select(w2 - w3, c2_sq - c3_vieta);
    let d13 = d12 + d21;

    // jacobi::sides (H > 0) and Side::new: λ and 1 − γ² of each side.
    let sqrt_gap_plus = (half_j + y2).sqrt();
    let sqrt_gap_minus = (h / c2_sq.sqrt()) / (half_j + y2).sqrt();
    let side = |sqrt_gap: Lanes<S>| {
        let gap = sqrt_gap * sqrt_gap;
        let to_c3 = gap + d21;
        (h / (d13.sqrt() * to_c3), gap / to_c3)
    };
    let (lambda_plus, nc_plus) = side(sqrt_gap_plus);
    let (lambda_minus, nc_minus) = side(sqrt_gap_minus);

    // jacobi::modulus_and_precession: Bulirsch's form for both sides.
    let mc = d12 / d13;
    let m = d21 / d13;
    let switch = n.constant(HEUMAN_SWITCH_NC);
    let finite_positive = |x: Lanes<S>| x.gt(zero).and(x.le(x.constant(f64::MAX)));
    let bulirsch = mc
        .ge(mc.constant(BULIRSCH_MIN_MC))
        .and(mc.le(mc.constant(1.0)))
        .and(nc_plus.ge(switch))
        .and(nc_minus.ge(switch))
        .and(finite_positive(nc_plus))
        .and(finite_positive(nc_minus));
    let (k, [pi_plus, pi_minus], gauss_converged) =
        complete_k_and_lambda_pi(simd, mc, [lambda_plus, lambda_minus], [nc_plus, nc_minus]);
    GroupOut {
        c1_sq,
        c2_sq,
        c3_sq,
        d21,
        d13,
        d12,
        y1,
        y2,
        m,
        mc,
        k,
        pi_plus,
        pi_minus,
        ok: bulirsch.and(newton_converged).and(gauss_converged),
    }
}

/// `cubic::largest_root_and_steps` where `H²` is normal: `C1²`, `C1² − N/2`,
/// and the lanes whose iteration reached its last step.
#[inline(always)]
fn largest_root<S: Simd>(
    simd: S,
    n: Lanes<S>,
    j: Lanes<S>,
    h_sq: Lanes<S>,
    distance_to_half_n: impl Fn(Lanes<S>) -> Lanes<S>,
) -> (Lanes<S>, Lanes<S>, Mask<S>) {
    let half_n = 0.5 * n;
    let half_j = 0.5 * j;
    let mut z = half_n + half_j;
    let mut c1_sq = z;
    let mut y1 = z;
    let mut active = Mask::all(simd, true);
    for _ in 0..ROOT_MAX_ITER {
        let y = distance_to_half_n(z);
        let g = (z - half_n) - y;
        let w = 2.0 * z * z * y;
        let d = g / (w + h_sq);
        let (step, y_next) = (w * d, y + h_sq * d);
        let next = z - step;
        let last = step.abs().le(NEWTON_LAST_STEP * z);
        let stops_now = active.and(last);
        c1_sq = stops_now.select(next, c1_sq);
        y1 = stops_now.select(y_next, y1);
        active = active.and_not(last);
        if !active.any() {
            break;
        }
        z = active.select(next, z);
    }
    (c1_sq, y1, Mask::all(simd, true).and_not(active))
}

/// `cubic::deflate`, both signs of the sum computed and each lane taking its own.
#[inline(always)]
fn deflate<S: Simd>(phi0: Lanes<S>, phi1: Lanes<S>, w1: Lanes<S>) -> (Lanes<S>, Lanes<S>) {
    let inverse = 1.0 / w1;
    let prod = phi0 * inverse;
    let sum = (phi1 + prod) * inverse;
    let r = (sum * sum + 4.0 * prod).sqrt();
    let w2_plus = 0.5 * (sum + r);
    let w3_minus = 0.5 * (sum - r);
    let non_negative = sum.ge(sum.constant(0.0));
    (
        non_negative.select(w2_plus, -prod / w3_minus),
        non_negative.select(-prod / w2_plus, w3_minus),
    )
}

/// `elliptic::complete_k_and_lambda_pi` for two characteristics: `K`, both
/// `λ Π`, and the lanes whose mean converged within `MAX_STEPS`.
#[inline(always)]
fn complete_k_and_lambda_pi<S: Simd>(
    simd: S,
    mc: Lanes<S>,
    lambda: [Lanes<S>; 2],
    nc: [Lanes<S>; 2],
) -> (Lanes<S>, [Lanes<S>; 2], Mask<S>) {
    let mut kc = mc.sqrt();
    let mut e = kc;
    let mut m = mc.constant(1.0);
    let mut scale = mc.constant(1.0);
    let mut pp = nc.map(Lanes::sqrt);
    let mut aa = lambda;
    let mut bb = [lambda[0] / pp[0], lambda[1] / pp[1]];
    let mut k = mc;
    let mut values = lambda;
    let mut active = Mask::all(simd, true);
    for _ in 0..MAX_STEPS {
        for i in 0..2 {
            let f = aa[i];
            let inv_pp = 1.0 / pp[i];
            aa[i] = aa[i] + bb[i] * inv_pp;
            let g = e * inv_pp;
            bb[i] = 2.0 * (f * g + bb[i]);
            pp[i] = pp[i] + g;
        }
        let g = m;
        m = m + kc;
        scale = scale * 2.0;
        let converged = (g - kc).abs().le(g * CA);
        let stops_now = active.and(converged);
        if stops_now.any() {
            k = stops_now.select(FRAC_PI_2 * scale / m, k);
            for i in 0..2 {
                let value = FRAC_PI_2 * (aa[i] * m + bb[i]) / (m * (m + pp[i]));
                values[i] = stops_now.select(value, values[i]);
            }
        }
        active = active.and_not(converged);
        if !active.any() {
            break;
        }
        kc = 2.0 * e.sqrt();
        e = kc * m;
    }
    (k, values, Mask::all(simd, true).and_not(active))
}
