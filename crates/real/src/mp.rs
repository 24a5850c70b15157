//! [`Mp<BITS>`]: an MPFR float (through rug) whose precision is part of its type.
//!
//! rug gives an owned operation the precision of its owned left operand, so mixing a
//! 53-bit constant into a 113-bit computation silently yields 53 bits. Here every
//! constructor builds its value at `BITS` bits and every operation takes `Mp<BITS>`
//! operands only, so all values of one type share one precision.
//!
//! `BITS = 0` ([`MpDyn`]) takes the precision from the innermost [`with_precision`] scope of
//! the current thread: a run-time choice that computes exactly what `Mp<N>` computes.

use crate::{ParseRealError, PrecisionError, Real};
use core::cell::Cell;
use core::cmp::Ordering;
use core::fmt;
use core::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};
use num_traits::{FromPrimitive, Num, One, Signed, ToPrimitive, Zero};
use rug::float::Constant;
use rug::ops::{CompleteRound, Pow};
use rug::{Assign, Float};

/// MPFR's exponent field of a zero, `0 − MPFR_EXP_MAX` (mpfr.h; private in gmp-mpfr-sys).
const EXP_ZERO: gmp_mpfr_sys::mpfr::exp_t = -gmp_mpfr_sys::mpfr::exp_t::MAX;
/// MPFR's exponent field of an infinity, `2 − MPFR_EXP_MAX`; regular numbers have larger ones.
const EXP_INF: gmp_mpfr_sys::mpfr::exp_t = 2 - gmp_mpfr_sys::mpfr::exp_t::MAX;

/// An MPFR float with `BITS` significand bits (`BITS = 0`: see [`MpDyn`]).
///
/// Arithmetic is correctly rounded to nearest (ties to even), like IEEE 754, so `Mp<53>`
/// reproduces `f64` bit for bit wherever only `+ − × ÷ √` are involved (exponent range and
/// subnormals aside). Elementary functions are correctly rounded too, unlike libm's.
///
/// ```
/// use wbsph_real::{Quad, Real};
/// let g = Quad::parse_decimal("9.81").unwrap();
/// let g_via_f64 = Quad::from_f64_rounded(9.81);
/// assert!((g - g_via_f64).abs() > Quad::from_ratio(1, 10i64.pow(16)));
/// ```
pub struct Mp<const BITS: u32>(Float);

/// IEEE binary128's significand: the paper's "quadruple precision".
pub type Quad = Mp<113>;

/// An MPFR float whose precision is set at run time by [`with_precision`].
///
/// Values must not outlive the scope that made them, nor be mixed with values from a scope
/// of another precision: each value keeps the precision it was made with, and an operation
/// takes its left operand's. Constructors (`zero`, `from_int`, `parse_decimal`, ...) panic
/// outside any scope.
pub type MpDyn = Mp<0>;

/// Smallest precision [`with_precision`] accepts.
pub const MIN_DYNAMIC_PRECISION: u32 = 2;
/// Largest precision [`with_precision`] accepts (MPFR allows more; this bounds memory use).
pub const MAX_DYNAMIC_PRECISION: u32 = 1 << 20;

thread_local! {
    static DYNAMIC_PRECISION: Cell<u32> = const { Cell::new(0) };
}

/// Runs `body` with [`MpDyn`] values built at `bits` bits on this thread, then restores the
/// previous setting (also when `body` panics).
///
/// ```
/// use wbsph_real::{with_precision, Mp, MpDyn, Real};
/// let third = with_precision(113, || MpDyn::from_ratio(1, 3).to_string()).unwrap();
/// assert_eq!(third, Mp::<113>::from_ratio(1, 3).to_string());
/// ```
pub fn with_precision<R>(bits: u32, body: impl FnOnce() -> R) -> Result<R, PrecisionError> {
    if !(MIN_DYNAMIC_PRECISION..=MAX_DYNAMIC_PRECISION).contains(&bits) {
        return Err(PrecisionError {
            bits,
            min: MIN_DYNAMIC_PRECISION,
            max: MAX_DYNAMIC_PRECISION,
        });
    }
    struct Restore(u32);
    impl Drop for Restore {
        fn drop(&mut self) {
            DYNAMIC_PRECISION.with(|p| p.set(self.0));
        }
    }
    let _restore = Restore(DYNAMIC_PRECISION.with(|p| p.replace(bits)));
    Ok(body())
}

/// Sets the [`MpDyn`] precision of the calling thread for good (until changed again): for the
/// start handler of worker threads (e.g. rayon's `ThreadPoolBuilder::start_handler`), where a
/// scope cannot enclose the work. Elsewhere prefer [`with_precision`].
pub fn set_thread_precision(bits: u32) -> Result<(), PrecisionError> {
    if !(MIN_DYNAMIC_PRECISION..=MAX_DYNAMIC_PRECISION).contains(&bits) {
        return Err(PrecisionError {
            bits,
            min: MIN_DYNAMIC_PRECISION,
            max: MAX_DYNAMIC_PRECISION,
        });
    }
    DYNAMIC_PRECISION.with(|p| p.set(bits));
    Ok(())
}

impl<const BITS: u32> Mp<BITS> {
    const VALID: () = assert!(BITS == 0 || BITS >= 2, "Mp<BITS> needs BITS >= 2");
    /// Whether two values of the type can differ in precision: only for [`MpDyn`]. Every
    /// `Mp<N>` (N > 0) is made at N bits and every operation keeps its target's precision,
    /// so the precision tests of in-place operations are compiled out.
    const MIXED_PRECISIONS: bool = BITS == 0;

    /// The precision new values of this type get.
    #[inline]
    pub fn bits() -> u32 {
        let () = Self::VALID;
        if BITS != 0 {
            return BITS;
        }
        let bits = DYNAMIC_PRECISION.with(Cell::get);
        assert!(
            bits != 0,
            "MpDyn value constructed outside wbsph_real::with_precision"
        );
        bits
    }

    /// Wraps a rug value, rounding it to this type's precision.
    pub fn from_float(mut value: Float) -> Self {
        let bits = Self::bits();
        if value.prec() != bits {
            value.set_prec(bits);
        }
        Self(value)
    }

    /// Builds a value from anything rug can assign (`i32`, an incomplete computation, ...),
    /// rounded once to this type's precision.
    pub fn with_val<V>(value: V) -> Self
    where
        Float: Assign<V>,
    {
        Self(Float::with_val(Self::bits(), value))
    }

    /// ±0 in place (−0 if `negative`), at this value's precision: two field writes.
    #[inline]
    fn set_signed_zero(&mut self, negative: bool) {
        let raw = self.0.as_raw_mut();
        // SAFETY: `raw` points to this initialized value. A zero is MPFR's singular value
        // with exponent field EXP_ZERO and sign ±1; its limbs are not read, and the
        // precision and limb pointer stay as they are (MPFR's MPFR_SET_ZERO does the same).
        unsafe {
            (*raw).sign = if negative { -1 } else { 1 };
            (*raw).exp = EXP_ZERO;
        }
    }

    /// The underlying rug value.
    pub fn as_float(&self) -> &Float {
        &self.0
    }

    /// Unwraps the rug value.
    pub fn into_float(self) -> Float {
        self.0
    }

    /// Copies `other` into `self` without allocating (both have the same precision).
    #[inline]
    pub fn assign_from(&mut self, other: &Self) {
        self.0.assign(&other.0);
    }

    /// `self ← a ∘ b` by `op` (one MPFR call rounding into `self`) when `self` has `a`'s
    /// precision; otherwise as `clone_from(a)` then `∘= b` would do it (at `a`'s precision),
    /// so that the value is the trait default's in every case.
    #[inline]
    fn assign_binary(&mut self, a: &Self, b: &Self, op: impl FnOnce(&mut Float, &Float, &Float)) {
        if Self::MIXED_PRECISIONS && self.0.prec() != a.0.prec() {
            self.0.set_prec(a.0.prec());
        }
        op(&mut self.0, &a.0, &b.0);
    }
}

impl<const BITS: u32> Clone for Mp<BITS> {
    fn clone(&self) -> Self {
        Self(self.0.clone())
    }
    #[inline]
    fn clone_from(&mut self, source: &Self) {
        // Same precision by construction: assign reuses the limbs. A zero (the hot loops
        // reset their sums from one) is two field writes where mpfr_set is a call.
        if Self::MIXED_PRECISIONS && self.0.prec() != source.0.prec() {
            self.0.clone_from(&source.0);
        } else if source.0.is_zero() {
            self.set_signed_zero(source.0.is_sign_negative());
        } else {
            self.0.assign(&source.0);
        }
    }
}

/// The order of `a` and `b` where their sign and exponent fields decide it, with no MPFR
/// call: `Some(None)` if unordered (a NaN against a zero), `None` where the significands
/// must be compared (two regular numbers of one sign and exponent, or a NaN or infinity
/// against a non-zero). Against a zero the order is the other value's sign (mpfr_sgn,
/// inline); two regular numbers (normalized significands, value ±0.1…₂ × 2^exp) of
/// different signs or exponents are ordered by those. The hot loops compare with zero or
/// with values of another sign or magnitude most of the time.
#[inline]
fn order_by_fields(a: &Float, b: &Float) -> Option<Option<Ordering>> {
    // SAFETY: both point to initialized values; only the sign and exponent are read.
    let (x, y) = unsafe { (&*a.as_raw(), &*b.as_raw()) };
    if y.exp == EXP_ZERO {
        return Some(a.cmp0());
    }
    if x.exp == EXP_ZERO {
        return Some(b.cmp0().map(Ordering::reverse));
    }
    if x.exp > EXP_INF && y.exp > EXP_INF {
        if x.sign != y.sign {
            return Some(Some(x.sign.cmp(&y.sign)));
        }
        if x.exp != y.exp {
            let by_magnitude = x.exp.cmp(&y.exp);
            return Some(Some(if x.sign > 0 {
                by_magnitude
            } else {
                by_magnitude.reverse()
            }));
        }
    }
    None
}

impl<const BITS: u32> PartialEq for Mp<BITS> {
    #[inline]
    fn eq(&self, other: &Self) -> bool {
        match order_by_fields(&self.0, &other.0) {
            Some(order) => order == Some(Ordering::Equal),
            None => self.0 == other.0,
        }
    }
}

impl<const BITS: u32> PartialOrd for Mp<BITS> {
    #[inline]
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        order_by_fields(&self.0, &other.0).unwrap_or_else(|| self.0.partial_cmp(&other.0))
    }
    // Decided by the fields where they can (see `order_by_fields`), else one MPFR
    // predicate each (false with a NaN, as the defaults), where the defaults through
    // `partial_cmp` make two calls.
    #[inline]
    fn lt(&self, other: &Self) -> bool {
        match order_by_fields(&self.0, &other.0) {
            Some(order) => order == Some(Ordering::Less),
            None => self.0 < other.0,
        }
    }
    #[inline]
    fn le(&self, other: &Self) -> bool {
        match order_by_fields(&self.0, &other.0) {
            Some(order) => order.is_some_and(Ordering::is_le),
            None => self.0 <= other.0,
        }
    }
    #[inline]
    fn gt(&self, other: &Self) -> bool {
        match order_by_fields(&self.0, &other.0) {
            Some(order) => order == Some(Ordering::Greater),
            None => self.0 > other.0,
        }
    }
    #[inline]
    fn ge(&self, other: &Self) -> bool {
        match order_by_fields(&self.0, &other.0) {
            Some(order) => order.is_some_and(Ordering::is_ge),
            None => self.0 >= other.0,
        }
    }
}

impl<const BITS: u32> fmt::Display for Mp<BITS> {
    /// Enough decimal digits to read the same value back at this precision.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

impl<const BITS: u32> fmt::Debug for Mp<BITS> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Mp<{}>({})", self.0.prec(), self.0)
    }
}

/// `a ∘ b`, `a ∘ &b`, `&a ∘ &b`, `a ∘= b`, `a ∘= &b` for one operator.
macro_rules! impl_binary_op {
    ($Op:ident, $op:ident, $OpAssign:ident, $op_assign:ident) => {
        impl<const BITS: u32> $Op for Mp<BITS> {
            type Output = Self;
            #[inline]
            fn $op(mut self, rhs: Self) -> Self {
                self.0.$op_assign(&rhs.0);
                self
            }
        }
        impl<'a, const BITS: u32> $Op<&'a Mp<BITS>> for Mp<BITS> {
            type Output = Self;
            #[inline]
            fn $op(mut self, rhs: &'a Self) -> Self {
                self.0.$op_assign(&rhs.0);
                self
            }
        }
        impl<'a, const BITS: u32> $Op<&'a Mp<BITS>> for &'a Mp<BITS> {
            type Output = Mp<BITS>;
            #[inline]
            fn $op(self, rhs: &'a Mp<BITS>) -> Mp<BITS> {
                Mp(Float::with_val(self.0.prec(), (&self.0).$op(&rhs.0)))
            }
        }
        impl<const BITS: u32> $OpAssign for Mp<BITS> {
            #[inline]
            fn $op_assign(&mut self, rhs: Self) {
                self.0.$op_assign(&rhs.0);
            }
        }
        impl<'a, const BITS: u32> $OpAssign<&'a Mp<BITS>> for Mp<BITS> {
            #[inline]
            fn $op_assign(&mut self, rhs: &'a Self) {
                self.0.$op_assign(&rhs.0);
            }
        }
    };
}

impl_binary_op!(Add, add, AddAssign, add_assign);
impl_binary_op!(Sub, sub, SubAssign, sub_assign);
impl_binary_op!(Mul, mul, MulAssign, mul_assign);
impl_binary_op!(Div, div, DivAssign, div_assign);
impl_binary_op!(Rem, rem, RemAssign, rem_assign);

impl<const BITS: u32> Neg for Mp<BITS> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        self.0 = -self.0;
        self
    }
}

impl<const BITS: u32> Neg for &Mp<BITS> {
    type Output = Mp<BITS>;
    #[inline]
    fn neg(self) -> Mp<BITS> {
        Mp(Float::with_val(self.0.prec(), -&self.0))
    }
}

impl<const BITS: u32> Zero for Mp<BITS> {
    fn zero() -> Self {
        Self(Float::new(Self::bits()))
    }
    #[inline]
    fn is_zero(&self) -> bool {
        self.0.is_zero()
    }
    /// +0 in place: two field writes, no MPFR call.
    #[inline]
    fn set_zero(&mut self) {
        self.set_signed_zero(false);
    }
}

impl<const BITS: u32> One for Mp<BITS> {
    fn one() -> Self {
        Self::with_val(1)
    }
}

impl<const BITS: u32> Num for Mp<BITS> {
    type FromStrRadixErr = ParseRealError;
    fn from_str_radix(text: &str, radix: u32) -> Result<Self, ParseRealError> {
        if !(2..=36).contains(&radix) {
            return Err(ParseRealError::new(text));
        }
        Float::parse_radix(text.trim(), radix as i32)
            .map(|parsed| Self(parsed.complete(Self::bits())))
            .map_err(|_| ParseRealError::new(text))
    }
}

impl<const BITS: u32> Signed for Mp<BITS> {
    fn abs(&self) -> Self {
        Real::abs(self)
    }
    fn abs_sub(&self, other: &Self) -> Self {
        if self <= other {
            Self::zero()
        } else {
            self.clone() - other
        }
    }
    fn signum(&self) -> Self {
        if self.0.is_nan() {
            self.clone()
        } else {
            Self::with_val(self.0.cmp0().map_or(0, |o| o as i32))
        }
    }
    fn is_positive(&self) -> bool {
        self.0.is_sign_positive() && !self.0.is_zero() && !self.0.is_nan()
    }
    fn is_negative(&self) -> bool {
        self.0.is_sign_negative() && !self.0.is_zero() && !self.0.is_nan()
    }
}

impl<const BITS: u32> FromPrimitive for Mp<BITS> {
    fn from_i64(n: i64) -> Option<Self> {
        Some(Self::with_val(n))
    }
    fn from_u64(n: u64) -> Option<Self> {
        Some(Self::with_val(n))
    }
    fn from_f64(n: f64) -> Option<Self> {
        Some(Self::with_val(n))
    }
}

impl<const BITS: u32> ToPrimitive for Mp<BITS> {
    fn to_i64(&self) -> Option<i64> {
        self.0.to_integer().and_then(|i| i.to_i64())
    }
    fn to_u64(&self) -> Option<u64> {
        self.0.to_integer().and_then(|i| i.to_u64())
    }
    fn to_f64(&self) -> Option<f64> {
        Some(self.0.to_f64())
    }
}

impl<const BITS: u32> Real for Mp<BITS> {
    fn precision() -> u32 {
        Self::bits()
    }
    fn epsilon() -> Self {
        let bits = Self::bits();
        Self::with_val(Float::i_exp(1, 1 - bits as i32))
    }
    fn from_int(v: i64) -> Self {
        Self::with_val(v)
    }
    fn from_ratio(num: i64, den: i64) -> Self {
        assert!(den != 0, "from_ratio: zero denominator");
        // num is exact at 64 bits, so the quotient is rounded once, at BITS.
        let num = Float::with_val(64, num);
        Self::with_val(&num / den)
    }
    fn parse_decimal(text: &str) -> Result<Self, ParseRealError> {
        let parsed = Float::parse(text.trim()).map_err(|_| ParseRealError::new(text))?;
        let value = parsed.complete(Self::bits());
        if value.is_finite() {
            Ok(Self(value))
        } else {
            Err(ParseRealError::new(text))
        }
    }
    fn from_f64_rounded(v: f64) -> Self {
        Self::with_val(v)
    }
    fn as_f64(&self) -> f64 {
        self.0.to_f64()
    }
    fn sqrt(&self) -> Self {
        Self(self.0.clone().sqrt())
    }
    fn sqrt_assign(&mut self) {
        self.0.sqrt_mut();
    }
    fn abs_assign(&mut self) {
        self.0.abs_mut();
    }
    fn exp_assign(&mut self) {
        self.0.exp_mut();
    }
    fn negate(&mut self) {
        rug::ops::NegAssign::neg_assign(&mut self.0);
    }
    fn halve(&mut self) {
        // mpfr_div_2ui: exact, the value of a multiplication by ½ (MPFR rounds overflow
        // and underflow alike in both).
        self.0 >>= 1u32;
    }
    fn double(&mut self) {
        self.0 <<= 1u32;
    }
    // rug's cmp0 is mpfr_sgn, a macro in C and inline in gmp-mpfr-sys: no call.
    #[inline]
    fn gt_zero(&self) -> bool {
        self.0.cmp0() == Some(Ordering::Greater)
    }
    #[inline]
    fn ge_zero(&self) -> bool {
        self.0.cmp0().is_some_and(Ordering::is_ge)
    }
    #[inline]
    fn le_zero(&self) -> bool {
        self.0.cmp0().is_some_and(Ordering::is_le)
    }
    #[inline]
    fn borrow_or_copy<'a>(value: &'a Self, _slot: &'a mut Self) -> &'a Self {
        value
    }
    fn assign_max_abs(&mut self, a: &Self, b: &Self) {
        // mpfr_cmpabs (None with a NaN: |a|, as the default), then mpfr_abs into self at
        // the chosen value's precision, as clone_from would take it.
        let larger = if b.0.cmp_abs(&a.0) == Some(Ordering::Greater) {
            b
        } else {
            a
        };
        if Self::MIXED_PRECISIONS && self.0.prec() != larger.0.prec() {
            self.0.set_prec(larger.0.prec());
        }
        self.0.assign(larger.0.abs_ref());
    }
    fn assign_add(&mut self, a: &Self, b: &Self) {
        self.assign_binary(a, b, |x, a, b| x.assign(a + b));
    }
    fn assign_sub(&mut self, a: &Self, b: &Self) {
        self.assign_binary(a, b, |x, a, b| x.assign(a - b));
    }
    fn assign_mul(&mut self, a: &Self, b: &Self) {
        self.assign_binary(a, b, |x, a, b| x.assign(a * b));
    }
    fn assign_div(&mut self, a: &Self, b: &Self) {
        self.assign_binary(a, b, |x, a, b| x.assign(a / b));
    }
    fn cbrt(&self) -> Self {
        Self(self.0.clone().cbrt())
    }
    fn abs(&self) -> Self {
        Self(self.0.clone().abs())
    }
    fn exp(&self) -> Self {
        Self(self.0.clone().exp())
    }
    fn ln(&self) -> Self {
        Self(self.0.clone().ln())
    }
    fn sin(&self) -> Self {
        Self(self.0.clone().sin())
    }
    fn cos(&self) -> Self {
        Self(self.0.clone().cos())
    }
    fn acos(&self) -> Self {
        Self(self.0.clone().acos())
    }
    fn powi(&self, n: i32) -> Self {
        Self(self.0.clone().pow(n))
    }
    fn pi() -> Self {
        Self::with_val(Constant::Pi)
    }
    fn is_finite(&self) -> bool {
        self.0.is_finite()
    }
    fn square(&self) -> Self {
        Self(self.0.clone().square())
    }
}
