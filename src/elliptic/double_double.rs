//! Double-double arithmetic: an unevaluated sum `hi + lo` of two doubles,
//! about 106 bits. Only the operations the library needs.
//!
//! Hand-written: the `twofloat` crate (0.8) was tried and measured here to lose
//! accuracy in its addition and square root (relative errors around 1e-20
//! instead of 1e-32), too coarse for the argument reduction of `sn` over
//! thousands of periods. The algorithms are the "accurate" ones of Joldes,
//! Muller & Popescu, *Tight and rigorous error bounds for basic building
//! blocks of double-word arithmetic*, ACM TOMS 44 (2017): relative error
//! below `3u²` for addition and `5u²` for multiplication (`u = 2⁻⁵³`).

/// `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoubleDouble {
    /// Leading part.
    pub hi: f64,
    /// Trailing part.
    pub lo: f64,
}

/// `a + b = s + e` exactly (Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> DoubleDouble {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    DoubleDouble { hi: s, lo: e }
}

/// `a + b = s + e` exactly when `|a| ≥ |b|` (Dekker's FastTwoSum).
fn fast_two_sum(a: f64, b: f64) -> DoubleDouble {
    let s = a + b;
    DoubleDouble {
        hi: s,
        lo: b - (s - a),
    }
}

impl DoubleDouble {
    /// The double `x`.
    pub const fn from_f64(x: f64) -> Self {
        DoubleDouble { hi: x, lo: 0.0 }
    }

    /// `π/2` to double-double precision.
    pub const FRAC_PI_2: DoubleDouble = DoubleDouble {
        hi: std::f64::consts::FRAC_PI_2,
        lo: 6.123_233_995_736_766e-17,
    };

    /// `a + b` of two doubles, exactly.
    pub fn sum(a: f64, b: f64) -> Self {
        two_sum(a, b)
    }

    /// `a − b` of two doubles, exactly.
    pub fn diff(a: f64, b: f64) -> Self {
        two_sum(a, -b)
    }

    /// `a · b` of two doubles, exactly (with FMA).
    pub fn product(a: f64, b: f64) -> Self {
        let p = a * b;
        DoubleDouble {
            hi: p,
            lo: a.mul_add(b, -p),
        }
    }

    /// Rounded to the nearest double.
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    /// `self · x` for a double `x` (DWTimesFP3).
    pub fn mul_f64(self, x: f64) -> Self {
        let c = Self::product(self.hi, x);
        fast_two_sum(c.hi, self.lo.mul_add(x, c.lo))
    }

    /// `√self` for `self ≥ 0` (one Newton correction of the double root).
    pub fn sqrt(self) -> Self {
        if self.hi <= 0.0 {
            return Self::from_f64(0.0);
        }
        let s = self.hi.sqrt();
        let r = self - Self::product(s, s);
        fast_two_sum(s, r.hi / (2.0 * s))
    }
}

impl std::ops::Add for DoubleDouble {
    type Output = DoubleDouble;
    /// AccurateDWPlusDW.
    fn add(self, other: Self) -> Self {
        let s = two_sum(self.hi, other.hi);
        let t = two_sum(self.lo, other.lo);
        let c = s.lo + t.hi;
        let v = fast_two_sum(s.hi, c);
        let w = t.lo + v.lo;
        fast_two_sum(v.hi, w)
    }
}

impl std::ops::Sub for DoubleDouble {
    type Output = DoubleDouble;
    fn sub(self, other: Self) -> Self {
        self + (-other)
    }
}

impl std::ops::Neg for DoubleDouble {
    type Output = DoubleDouble;
    fn neg(self) -> Self {
        DoubleDouble {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl std::ops::Mul for DoubleDouble {
    type Output = DoubleDouble;
    /// DWTimesDW3.
    fn mul(self, other: Self) -> Self {
        let c = Self::product(self.hi, other.hi);
        let t = self.hi.mul_add(other.lo, self.lo * other.hi);
        fast_two_sum(c.hi, c.lo + t)
    }
}

impl std::ops::Div for DoubleDouble {
    type Output = DoubleDouble;
    /// Long division, three quotient digits.
    fn div(self, other: Self) -> Self {
        let q1 = self.hi / other.hi;
        let r = self - other.mul_f64(q1);
        let q2 = r.hi / other.hi;
        let r = r - other.mul_f64(q2);
        let q3 = r.hi / other.hi;
        fast_two_sum(q1, q2) + Self::from_f64(q3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqrt_and_division_reach_double_double_precision() {
        // √2 = 1.41421356237309504880168872420969807856967...
        let r = DoubleDouble::from_f64(2.0).sqrt();
        assert_eq!(r.hi, std::f64::consts::SQRT_2);
        assert!((r.lo - (-9.667_293_313_452_913e-17)).abs() < 1e-31);
        // (1/3)·3 = 1 to 1e-32.
        let third = DoubleDouble::from_f64(1.0) / DoubleDouble::from_f64(3.0);
        let one = third.mul_f64(3.0) - DoubleDouble::from_f64(1.0);
        assert!(one.to_f64().abs() < 1e-31);
    }
}
