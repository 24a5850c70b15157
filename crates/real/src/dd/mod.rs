//! [`Dd`]: a double-word float, the unevaluated sum of two f64 (106 significand bits, about
//! 32 decimal digits): a quadruple precision an order of magnitude cheaper than MPFR's,
//! for precision studies that need 10⁻³⁰ rather than 113 bits exactly.
//!
//! Arithmetic follows Joldes, Muller & Popescu, "Tight and rigorous error bounds for basic
//! building blocks of double-word arithmetic", ACM TOMS 44 (2017), with their proven bounds
//! in units of u² = 2⁻¹⁰⁶ (u = 2⁻⁵³, f64's unit roundoff):
//!
//! | operation | algorithm | relative error |
//! |---|---|---|
//! | x ± y | AccurateDWPlusDW (6) | ≤ 3u² + 13u³, cancellation included |
//! | x · y | DWTimesDW1 (10) | ≤ 7u² |
//! | x / y | DWDivDW2 (17) | ≤ 15u² + 56u³ |
//! | √x | one Newton step from RN(√xₕ) | ≤ 4u² (tested; measured 2.4u²) |
//! | eˣ (x ≥ −670), ln, sin, cos, acos, ∛ | reduction, Taylor series, Newton steps | ≤ 8u² (tested; measured ≤ 2.4u²), absolute for sin, cos, acos and ln near 1 |
//! | xⁿ, \|n\| ≤ 12 | binary powering | ≤ 80u² (tested; measured 16u²) |
//!
//! These are not correctly rounded: `Dd` is the one [`Real`] that is not. Each bound is
//! checked against MPFR at 256 bits by this module's tests, over exponents from 2⁻²⁴⁰ to
//! 2²⁴⁰ and across cancellation. The bounds assume no underflow of the low word (results
//! above 2⁻⁹⁶⁹ in magnitude) and |operands| < 2⁹⁹⁵ for products (Veltkamp's split).
//!
//! Decimal constants are built to the nearest double-word: [`Real::parse_decimal`]`("9.81")`
//! is xₕ = RN(9.81), xₗ = RN(9.81 − xₕ), from exact decimal arithmetic, not the f64 9.81
//! widened (which is 3.6·10⁻¹⁶ off).
//!
//! ```
//! use wbsph_real::{Dd, One, Real};
//! let g = Dd::parse_decimal("9.81").unwrap();
//! assert_eq!(g, Dd::from_ratio(981, 100));
//! assert!((g - Dd::from_f64_rounded(9.81)).abs() > Dd::from_ratio(1, 10i64.pow(16)));
//! let third = Dd::from_ratio(1, 3);
//! assert!((third * Dd::from_int(3) - Dd::one()).abs() <= Dd::epsilon());
//! ```

mod decimal;
mod eft;
mod elementary;
#[cfg(all(test, feature = "mpfr"))]
mod tests;

use crate::{ParseRealError, Real};
use core::fmt;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use decimal::Decimal;
use num_traits::{One, Zero};

/// A double-word float: the value `hi + lo`, with `hi = RN(hi + lo)` (so |lo| ≤ ulp(hi)/2).
///
/// Comparison is lexicographic on (hi, lo), which is the order of the values for such
/// normalized pairs; equality is equality of both words (one representation per value).
#[derive(Clone, Copy, Default, PartialEq, PartialOrd)]
pub struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    /// The double-word nearest to `hi + lo` (exact: the two words of their 2Sum).
    pub fn new(hi: f64, lo: f64) -> Self {
        let (hi, lo) = eft::two_sum(hi, lo);
        Self { hi, lo }
    }

    /// The high word, RN(x): the nearest f64.
    pub fn hi(self) -> f64 {
        self.hi
    }

    /// The low word, x − hi.
    pub fn lo(self) -> f64 {
        self.lo
    }

    #[inline(always)]
    fn from_pair((hi, lo): (f64, f64)) -> Self {
        Self { hi, lo }
    }

    /// x · y for an f64 y (DWTimesFP1, ≤ 3/2 u² + 4u³).
    #[inline]
    pub fn mul_f64(self, y: f64) -> Self {
        Self::from_pair(eft::mul_f64(self.hi, self.lo, y))
    }

    /// x + y for an f64 y (DWPlusFP, ≤ 2u²).
    #[inline]
    pub fn add_f64(self, y: f64) -> Self {
        Self::from_pair(eft::add_f64(self.hi, self.lo, y))
    }

    /// The double-word nearest to the decimal `x` whose nearest f64 is `hi`.
    fn nearest_to(x: &Decimal, hi: f64) -> Self {
        if hi == 0.0 {
            return Self { hi, lo: 0.0 };
        }
        let lo = x.add(&Decimal::from_f64(hi).negated()).to_f64();
        Self { hi, lo }
    }
}

impl fmt::Display for Dd {
    /// The fewest significant digits (from 31) that [`Real::parse_decimal`] reads back to
    /// this value, in scientific notation; every digit of the exact value if need be (a
    /// double-word such as (0.1, 0) has a long exact expansion and no shorter text of its
    /// own).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.hi.is_finite() || self.hi == 0.0 {
            return fmt::Display::fmt(&self.hi, f);
        }
        // The exact high word once: a candidate reads back only if its nearest f64 is `hi`,
        // and then its low word is RN(candidate − hi).
        let hi = Decimal::from_f64(self.hi);
        let exact = hi.add(&Decimal::from_f64(self.lo));
        let minus_hi = hi.negated();
        for n in 31..exact.len() {
            let rounded = exact.rounded(n);
            if rounded.to_f64() == self.hi && rounded.add(&minus_hi).to_f64() == self.lo {
                return f.write_str(&rounded.to_scientific());
            }
        }
        f.write_str(&exact.to_scientific())
    }
}

impl fmt::Debug for Dd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self} ({:e} + {:e})", self.hi, self.lo)
    }
}

macro_rules! binary_op {
    ($Op:ident, $op:ident, $OpAssign:ident, $op_assign:ident, $word:path) => {
        impl $Op for Dd {
            type Output = Dd;
            #[inline(always)]
            fn $op(self, y: Dd) -> Dd {
                Dd::from_pair($word(self.hi, self.lo, y.hi, y.lo))
            }
        }
        impl<'a> $Op<&'a Dd> for Dd {
            type Output = Dd;
            #[inline(always)]
            fn $op(self, y: &'a Dd) -> Dd {
                Dd::from_pair($word(self.hi, self.lo, y.hi, y.lo))
            }
        }
        impl $OpAssign for Dd {
            #[inline(always)]
            fn $op_assign(&mut self, y: Dd) {
                *self = Dd::from_pair($word(self.hi, self.lo, y.hi, y.lo));
            }
        }
        impl<'a> $OpAssign<&'a Dd> for Dd {
            #[inline(always)]
            fn $op_assign(&mut self, y: &'a Dd) {
                *self = Dd::from_pair($word(self.hi, self.lo, y.hi, y.lo));
            }
        }
    };
}

#[inline(always)]
fn sub_words(xh: f64, xl: f64, yh: f64, yl: f64) -> (f64, f64) {
    eft::add(xh, xl, -yh, -yl)
}

binary_op!(Add, add, AddAssign, add_assign, eft::add);
binary_op!(Sub, sub, SubAssign, sub_assign, sub_words);
binary_op!(Mul, mul, MulAssign, mul_assign, eft::mul);
binary_op!(Div, div, DivAssign, div_assign, eft::div);

impl Neg for Dd {
    type Output = Dd;
    #[inline(always)]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Zero for Dd {
    fn zero() -> Self {
        Dd { hi: 0.0, lo: 0.0 }
    }
    fn is_zero(&self) -> bool {
        self.hi == 0.0
    }
}

impl One for Dd {
    fn one() -> Self {
        Dd { hi: 1.0, lo: 0.0 }
    }
}

impl Real for Dd {
    const CLONE_IS_CHEAP: bool = true;

    /// 106: two f64 significands. Operations are not correctly rounded at 106 bits; their
    /// errors are the small multiples of u² = 2⁻¹⁰⁶ of the module's table.
    fn precision() -> u32 {
        106
    }

    /// 2⁻¹⁰⁵ = 2u², by the formula 2^(1−p). Not the gap above 1: a double-word holds
    /// 1 + 2⁻²⁰⁰ exactly.
    fn epsilon() -> Self {
        Dd {
            hi: f64::from_bits((1023 - 105) << 52),
            lo: 0.0,
        }
    }

    /// 2⁻¹⁰² = 16u²: above the division's 15u² + 56u³, the largest of the five bounds.
    fn operation_error() -> Self {
        Dd {
            hi: f64::from_bits((1023 - 102) << 52),
            lo: 0.0,
        }
    }

    /// Exact for every i64 (two words hold 64 bits).
    fn from_int(v: i64) -> Self {
        let hi = v as f64;
        let lo = (i128::from(v) - hi as i128) as f64;
        Dd { hi, lo }
    }

    /// The nearest double-word to num/den when |num|, |den| < 2⁵³: xₕ = RN(num/den) and
    /// xₗ = RN(r/den) with the remainder r = num − xₕ·den, which is an f64 and formed
    /// exactly (2Prod, Sterbenz). Otherwise the double-word quotient (≤ 15u² + 56u³).
    fn from_ratio(num: i64, den: i64) -> Self {
        assert!(den != 0, "from_ratio: zero denominator");
        const EXACT: u64 = 1 << 53;
        if num.unsigned_abs() < EXACT && den.unsigned_abs() < EXACT {
            let (n, d) = (num as f64, den as f64);
            let hi = n / d;
            let (p, e) = eft::two_prod(hi, d);
            let r = (n - p) - e;
            let (hi, lo) = eft::fast_two_sum(hi, r / d);
            return Dd { hi, lo };
        }
        Self::from_int(num) / Self::from_int(den)
    }

    /// The nearest double-word: xₕ = RN(x) by std's correctly rounded parser, then
    /// xₗ = RN(x − xₕ) with x − xₕ formed in exact decimal arithmetic.
    fn parse_decimal(text: &str) -> Result<Self, ParseRealError> {
        let hi = match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => v,
            _ => return Err(ParseRealError::new(text)),
        };
        let exact = Decimal::parse(text).ok_or_else(|| ParseRealError::new(text))?;
        Ok(Self::nearest_to(&exact, hi))
    }

    fn from_f64_rounded(v: f64) -> Self {
        Dd { hi: v, lo: 0.0 }
    }

    /// xₕ, the nearest f64.
    fn as_f64(&self) -> f64 {
        self.hi
    }

    fn sqrt(&self) -> Self {
        Self::from_pair(eft::sqrt(self.hi, self.lo))
    }

    fn cbrt(&self) -> Self {
        elementary::cbrt(*self)
    }

    fn abs(&self) -> Self {
        if self.hi.is_sign_negative() {
            -*self
        } else {
            *self
        }
    }

    fn exp(&self) -> Self {
        elementary::exp(*self)
    }

    fn ln(&self) -> Self {
        elementary::ln(*self)
    }

    fn sin(&self) -> Self {
        elementary::sin_cos(*self).0
    }

    fn cos(&self) -> Self {
        elementary::sin_cos(*self).1
    }

    fn acos(&self) -> Self {
        elementary::acos(*self)
    }

    fn powi(&self, n: i32) -> Self {
        elementary::powi(*self, n)
    }

    fn pi() -> Self {
        elementary::PI
    }

    fn is_finite(&self) -> bool {
        self.hi.is_finite()
    }

    #[inline]
    fn halve(&mut self) {
        self.hi *= 0.5;
        self.lo *= 0.5;
    }

    #[inline]
    fn double(&mut self) {
        self.hi *= 2.0;
        self.lo *= 2.0;
    }

    #[inline]
    fn gt_zero(&self) -> bool {
        self.hi > 0.0
    }

    #[inline]
    fn ge_zero(&self) -> bool {
        self.hi >= 0.0
    }

    #[inline]
    fn le_zero(&self) -> bool {
        self.hi <= 0.0
    }
}
