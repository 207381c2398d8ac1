//! A vector of `f64` lanes with the scalar path's arithmetic: `+ − × ÷ √`
//! and the fused `mul_add` (each correctly rounded, so a lane given the
//! scalar path's operations in the scalar path's order holds its bits), a
//! comparison giving a [`Mask`], and a mask choosing between two vectors.
//!
//! Hand-written as a thin layer over `pulp`'s [`Simd`] token, whose methods
//! (`simd.add_f64s(a, b)`) would make the mirrored formulas unreadable beside
//! the scalar ones; the operators here call nothing else. Every method is
//! `#[inline(always)]`: the kernel is one function compiled once for each
//! instruction set, and a call left out of line would run without it.

use pulp::Simd;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// `S::F64_LANES` doubles.
#[derive(Debug, Clone, Copy)]
pub(super) struct Lanes<S: Simd> {
    simd: S,
    v: S::f64s,
}

/// One boolean a lane, from a comparison of [`Lanes`].
#[derive(Debug, Clone, Copy)]
pub(super) struct Mask<S: Simd> {
    simd: S,
    m: S::m64s,
}

impl<S: Simd> Lanes<S> {
    #[inline(always)]
    pub(super) fn new(simd: S, v: S::f64s) -> Self {
        Lanes { simd, v }
    }

    /// `x` in every lane.
    #[inline(always)]
    pub(super) fn splat(simd: S, x: f64) -> Self {
        Lanes::new(simd, simd.splat_f64s(x))
    }

    /// The lanes, for storing.
    #[inline(always)]
    pub(super) fn get(self) -> S::f64s {
        self.v
    }

    /// `x` in every lane, with this vector's instruction set.
    #[inline(always)]
    pub(super) fn constant(self, x: f64) -> Self {
        Lanes::splat(self.simd, x)
    }

    /// `√x`, correctly rounded (as `f64::sqrt`).
    #[inline(always)]
    pub(super) fn sqrt(self) -> Self {
        Lanes::new(self.simd, self.simd.sqrt_f64s(self.v))
    }

    /// `|x|` (as `f64::abs`: the sign bit cleared).
    #[inline(always)]
    pub(super) fn abs(self) -> Self {
        Lanes::new(self.simd, self.simd.abs_f64s(self.v))
    }

    /// `self · b + c` with one rounding (as `f64::mul_add`).
    #[inline(always)]
    pub(super) fn mul_add(self, b: Self, c: Self) -> Self {
        Lanes::new(self.simd, self.simd.mul_add_f64s(self.v, b.v, c.v))
    }

    #[inline(always)]
    pub(super) fn lt(self, other: Self) -> Mask<S> {
        Mask::new(self.simd, self.simd.less_than_f64s(self.v, other.v))
    }

    #[inline(always)]
    pub(super) fn le(self, other: Self) -> Mask<S> {
        Mask::new(
            self.simd,
            self.simd.less_than_or_equal_f64s(self.v, other.v),
        )
    }

    #[inline(always)]
    pub(super) fn ge(self, other: Self) -> Mask<S> {
        Mask::new(
            self.simd,
            self.simd.greater_than_or_equal_f64s(self.v, other.v),
        )
    }

    #[inline(always)]
    pub(super) fn gt(self, other: Self) -> Mask<S> {
        Mask::new(self.simd, self.simd.greater_than_f64s(self.v, other.v))
    }
}

impl<S: Simd> Mask<S> {
    #[inline(always)]
    fn new(simd: S, m: S::m64s) -> Self {
        Mask { simd, m }
    }

    /// Every lane `value`.
    #[inline(always)]
    pub(super) fn all(simd: S, value: bool) -> Self {
        let lanes = Lanes::splat(simd, 0.0);
        if value {
            lanes.le(lanes)
        } else {
            lanes.lt(lanes)
        }
    }

    /// `if_true` where the mask holds, `if_false` elsewhere.
    #[inline(always)]
    pub(super) fn select(self, if_true: Lanes<S>, if_false: Lanes<S>) -> Lanes<S> {
        Lanes::new(
            self.simd,
            self.simd.select_f64s(self.m, if_true.v, if_false.v),
        )
    }

    #[inline(always)]
    pub(super) fn and(self, other: Self) -> Self {
        Mask::new(self.simd, self.simd.and_m64s(self.m, other.m))
    }

    #[inline(always)]
    pub(super) fn and_not(self, other: Self) -> Self {
        let not_other = self.simd.not_m64s(other.m);
        Mask::new(self.simd, self.simd.and_m64s(self.m, not_other))
    }

    /// Whether any lane holds.
    #[inline(always)]
    pub(super) fn any(self) -> bool {
        self.simd.first_true_m64s(self.m) < S::F64_LANES
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident, $op:ident) => {
        impl<S: Simd> $trait for Lanes<S> {
            type Output = Lanes<S>;
            #[inline(always)]
            fn $method(self, other: Lanes<S>) -> Lanes<S> {
                Lanes::new(self.simd, self.simd.$op(self.v, other.v))
            }
        }
        /// A constant on the right, as the scalar formulas write it.
        impl<S: Simd> $trait<f64> for Lanes<S> {
            type Output = Lanes<S>;
            #[inline(always)]
            fn $method(self, other: f64) -> Lanes<S> {
                self.$method(self.constant(other))
            }
        }
        /// A constant on the left, as the scalar formulas write it.
        impl<S: Simd> $trait<Lanes<S>> for f64 {
            type Output = Lanes<S>;
            #[inline(always)]
            fn $method(self, other: Lanes<S>) -> Lanes<S> {
                other.constant(self).$method(other)
            }
        }
    };
}

binary!(Add, add, add_f64s);
binary!(Sub, sub, sub_f64s);
binary!(Mul, mul, mul_f64s);
binary!(Div, div, div_f64s);

impl<S: Simd> Neg for Lanes<S> {
    type Output = Lanes<S>;
    /// The sign bit flipped (as `-x` on `f64`).
    #[inline(always)]
    fn neg(self) -> Lanes<S> {
        Lanes::new(
            self.simd,
            self.simd.xor_f64s(self.v, self.simd.splat_f64s(-0.0)),
        )
    }
}
