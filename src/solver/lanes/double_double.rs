//! The double-double operations of [`crate::elliptic::double_double`] that
//! the shifted cubic of [`crate::solver::cubic`] uses, on lanes: the same
//! algorithms (Joldes, Muller & Popescu 2017), operation for operation, so
//! each lane holds the scalar `DoubleDouble`'s bits.

use super::value::Lanes;
use pulp::Simd;

/// `hi + lo` in each lane.
#[derive(Debug, Clone, Copy)]
pub(super) struct DdLanes<S: Simd> {
    pub(super) hi: Lanes<S>,
    pub(super) lo: Lanes<S>,
}

/// Knuth's TwoSum.
#[inline(always)]
fn two_sum<S: Simd>(a: Lanes<S>, b: Lanes<S>) -> DdLanes<S> {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    DdLanes { hi: s, lo: e }
}

/// Dekker's FastTwoSum.
#[inline(always)]
fn fast_two_sum<S: Simd>(a: Lanes<S>, b: Lanes<S>) -> DdLanes<S> {
    let s = a + b;
    DdLanes {
        hi: s,
        lo: b - (s - a),
    }
}

impl<S: Simd> DdLanes<S> {
    #[inline(always)]
    pub(super) fn from_lanes(x: Lanes<S>) -> Self {
        DdLanes {
            hi: x,
            lo: x.constant(0.0),
        }
    }

    #[inline(always)]
    pub(super) fn sum(a: Lanes<S>, b: Lanes<S>) -> Self {
        two_sum(a, b)
    }

    #[inline(always)]
    pub(super) fn diff(a: Lanes<S>, b: Lanes<S>) -> Self {
        two_sum(a, -b)
    }

    /// `a · b` exactly, with the fused multiply-add.
    #[inline(always)]
    pub(super) fn product(a: Lanes<S>, b: Lanes<S>) -> Self {
        let p = a * b;
        DdLanes {
            hi: p,
            lo: a.mul_add(b, -p),
        }
    }

    #[inline(always)]
    pub(super) fn to_lanes(self) -> Lanes<S> {
        self.hi + self.lo
    }

    /// DWTimesFP3.
    #[inline(always)]
    pub(super) fn mul_f64(self, x: Lanes<S>) -> Self {
        let c = Self::product(self.hi, x);
        fast_two_sum(c.hi, self.lo.mul_add(x, c.lo))
    }

    /// AccurateDWPlusDW.
    #[inline(always)]
    pub(super) fn add(self, other: Self) -> Self {
        let s = two_sum(self.hi, other.hi);
        let t = two_sum(self.lo, other.lo);
        let c = s.lo + t.hi;
        let v = fast_two_sum(s.hi, c);
        let w = t.lo + v.lo;
        fast_two_sum(v.hi, w)
    }

    #[inline(always)]
    pub(super) fn sub(self, other: Self) -> Self {
        self.add(DdLanes {
            hi: -other.hi,
            lo: -other.lo,
        })
    }

    /// DWTimesDW3.
    #[inline(always)]
    pub(super) fn mul(self, other: Self) -> Self {
        let c = Self::product(self.hi, other.hi);
        let t = self.hi.mul_add(other.lo, self.lo * other.hi);
        fast_two_sum(c.hi, c.lo + t)
    }
}
