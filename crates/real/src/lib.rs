//! One float trait, [`Real`], for numerics that must run unchanged in `f32`, `f64` and
//! MPFR floats of any precision.
//!
//! `num_traits::Float` cannot serve: it requires `Copy`, and an MPFR value owns heap limbs.
//! [`Real`] asks for `Clone` instead and for arithmetic with a borrowed right operand
//! (`a * &b`, `acc += &t`), so generic hot code does not clone MPFR values it only reads.
//!
//! Implementations:
//! - `f32`, `f64` (IEEE 754 binary32 / binary64, 24 / 53 significand bits);
//! - [`Mp<BITS>`](Mp) (feature `mpfr`): an MPFR float whose precision is part of the type, so
//!   every value of one type has the same precision and rug's rule "the result takes the
//!   precision of the owned left operand" can never silently downgrade a computation;
//!   [`Quad`] = `Mp<113>` has the significand of IEEE binary128;
//! - [`MpDyn`] = `Mp<0>` (feature `mpfr`): precision chosen at run time for a scope, see
//!   [`with_precision`]; it computes exactly what `Mp<N>` computes;
//! - [`Dd`]: a double-word (two f64, 106 bits), the cheap quadruple precision: not correctly
//!   rounded, each operation within a proven small multiple of 2⁻¹⁰⁶ (see its module).
//!
//! Decimal constants must be built at the target precision, never through `f64`:
//! `Mp::<113>::from_f64_rounded(9.81)` is the double nearest to 9.81 (5e-16 off), while
//! [`Real::parse_decimal`]`("9.81")` and [`Real::from_ratio`]`(981, 100)` are 9.81 correctly
//! rounded to 113 bits.
//!
//! ```
//! use wbsph_real::Real;
//!
//! /// Celerity √(g h), generic over the float type.
//! fn celerity<T: Real>(g: &T, h: &T) -> T {
//!     (g.clone() * h).sqrt()
//! }
//! let g = f64::from_ratio(981, 100);
//! assert_eq!(celerity(&g, &1.0), 9.81f64.sqrt());
//! ```

#![warn(missing_docs)]
// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod dd;
mod error;
#[cfg(feature = "mpfr")]
mod mp;
mod primitive;

pub use dd::Dd;
pub use error::{ParseRealError, PrecisionError};
#[cfg(feature = "mpfr")]
pub use mp::{
    set_thread_precision, with_precision, Mp, MpDyn, Quad, MAX_DYNAMIC_PRECISION,
    MIN_DYNAMIC_PRECISION,
};

use core::fmt::{Debug, Display};
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};
pub use num_traits::{One, Zero};

/// A real number type the numerics core is generic over.
///
/// Contract, checked by this crate's tests for every implementation:
/// - `+ − × ÷` and [`sqrt`](Real::sqrt) are correctly rounded to nearest at
///   [`precision`](Real::precision) bits (IEEE 754 for `f32`/`f64`, MPFR for [`Mp`]), but
///   for [`Dd`], whose operations are within the proven bounds its module lists (at most
///   15 · 2⁻¹⁰⁶ relative);
/// - every constructor ([`from_int`](Real::from_int), [`from_ratio`](Real::from_ratio),
///   [`parse_decimal`](Real::parse_decimal), [`Zero::zero`], [`One::one`]) returns a value at
///   the type's precision, correctly rounded;
/// - `Display` prints enough decimal digits to read the same value back with
///   [`parse_decimal`](Real::parse_decimal).
///
/// Elementary functions (`exp`, `sin`, ...) are correctly rounded for [`Mp`] and only
/// faithful (libm) for `f32`/`f64`.
///
/// Bounds on `&Self` operators cannot be put in a supertrait usefully (rust-lang/rust#20671),
/// so the by-reference forms offered here are `owned ∘ &borrowed` and `owned ∘= &borrowed`.
pub trait Real:
    Clone
    + Debug
    + Display
    + PartialEq
    + PartialOrd
    + Send
    + Sync
    + 'static
    + Zero
    + One
    + Neg<Output = Self>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + for<'a> Add<&'a Self, Output = Self>
    + for<'a> Sub<&'a Self, Output = Self>
    + for<'a> Mul<&'a Self, Output = Self>
    + for<'a> Div<&'a Self, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + for<'a> AddAssign<&'a Self>
    + for<'a> SubAssign<&'a Self>
    + for<'a> MulAssign<&'a Self>
    + for<'a> DivAssign<&'a Self>
{
    /// Significand bits p (24 for `f32`, 53 for `f64`, `BITS` for `Mp<BITS>`).
    fn precision() -> u32;

    /// Machine epsilon ε = 2^(1−p): the gap between 1 and the next larger value.
    fn epsilon() -> Self;

    /// A bound on the relative error of one `+ − × ÷` or [`sqrt`](Real::sqrt): ε/2 (the
    /// unit roundoff) for the correctly rounded types, 2⁻¹⁰² = 16u² for [`Dd`] (its
    /// division's proven 15u² + 56u³, u = 2⁻⁵³). Round-off tolerances are multiples of it.
    fn operation_error() -> Self {
        let mut e = Self::epsilon();
        e.halve();
        e
    }

    /// The integer `v`, rounded to the type's precision if it does not fit.
    fn from_int(v: i64) -> Self;

    /// `num / den` correctly rounded at the type's precision (for `f32`: rounded through
    /// `f64` first, which can differ from correct rounding in rare double-rounding cases).
    ///
    /// # Panics
    /// If `den == 0`.
    fn from_ratio(num: i64, den: i64) -> Self;

    /// Parses decimal text (`"9.81"`, `"-1.5e-3"`) correctly rounded at the type's precision.
    /// Surrounding white space is ignored; non-finite values (`inf`, `nan`) are rejected.
    fn parse_decimal(text: &str) -> Result<Self, ParseRealError>;

    /// The `f64` value `v` rounded to the type's precision (exact for `f64` and `Mp` with
    /// p ≥ 53). Not a way to write decimal constants: see [`parse_decimal`](Real::parse_decimal).
    fn from_f64_rounded(v: f64) -> Self;

    /// The nearest `f64` (for I/O and plotting at the edge of the numerics).
    fn as_f64(&self) -> f64;

    /// Square root √x, correctly rounded.
    fn sqrt(&self) -> Self;
    /// Cube root ∛x.
    fn cbrt(&self) -> Self;
    /// Absolute value |x|.
    fn abs(&self) -> Self;
    /// Exponential eˣ.
    fn exp(&self) -> Self;
    /// Natural logarithm ln x.
    fn ln(&self) -> Self;
    /// Sine.
    fn sin(&self) -> Self;
    /// Cosine.
    fn cos(&self) -> Self;
    /// Arc cosine, in [0, π].
    fn acos(&self) -> Self;
    /// xⁿ for an integer n.
    fn powi(&self, n: i32) -> Self;
    /// π at the type's precision.
    fn pi() -> Self;

    /// Neither infinite nor NaN.
    fn is_finite(&self) -> bool;

    /// The larger of `self` and `other` (`self` if they compare equal or unordered).
    fn max(self, other: Self) -> Self {
        if other > self {
            other
        } else {
            self
        }
    }

    /// The smaller of `self` and `other` (`self` if they compare equal or unordered).
    fn min(self, other: Self) -> Self {
        if other < self {
            other
        } else {
            self
        }
    }

    /// x·x.
    fn square(&self) -> Self {
        self.clone() * self
    }

    /// x ← √x in place (no allocation for [`Mp`]); the same value as [`sqrt`](Real::sqrt).
    fn sqrt_assign(&mut self) {
        *self = self.sqrt();
    }

    /// x ← eˣ in place (no allocation of its own for [`Mp`]); the same value as
    /// [`exp`](Real::exp).
    fn exp_assign(&mut self) {
        *self = self.exp();
    }

    /// x ← |x| in place (no allocation for [`Mp`]).
    fn abs_assign(&mut self) {
        *self = self.abs();
    }

    /// x ← −x in place (no allocation for [`Mp`]; exact).
    fn negate(&mut self) {
        *self = -self.clone();
    }

    /// x ← x/2, exact (barring underflow): the value of `x * ½` (for [`Mp`] an exponent
    /// change, no multiplication).
    fn halve(&mut self) {
        *self *= Self::from_ratio(1, 2);
    }

    /// x ← 2x, exact (barring overflow): the value of `x * 2` (see [`halve`](Real::halve)).
    fn double(&mut self) {
        *self *= Self::from_int(2);
    }

    /// x > 0 (false for NaN): `*self > Self::zero()` without a zero to compare with (for
    /// [`Mp`] making one allocates, so generic code would have to carry one). For `Mp` a
    /// look at the sign and exponent fields, no MPFR call; for primitive floats the
    /// comparison itself.
    #[inline]
    fn gt_zero(&self) -> bool {
        *self > Self::zero()
    }

    /// x ≥ 0 (false for NaN, true for −0): see [`gt_zero`](Real::gt_zero).
    #[inline]
    fn ge_zero(&self) -> bool {
        *self >= Self::zero()
    }

    /// x ≤ 0 (false for NaN, true for −0): see [`gt_zero`](Real::gt_zero).
    #[inline]
    fn le_zero(&self) -> bool {
        *self <= Self::zero()
    }

    /// Whether a clone costs what a copy does (a primitive float). Generic hot loops may then
    /// take by-value forms, which the compiler keeps in registers and vectorizes, over the
    /// by-reference forms written so that MPFR values are not cloned; both must give the
    /// same bits. `false` unless a type says otherwise.
    const CLONE_IS_CHEAP: bool = false;

    /// `value`, to be read: copied into `slot` and `slot` returned, or `value` itself where
    /// a copy costs. Either way the same value; for code that picks one of several values
    /// at run time. A primitive float is copied (a reference picked at run time would
    /// force the candidates out of registers into memory); [`Mp`] is borrowed (its copy is
    /// an MPFR call and a limb copy).
    #[inline]
    fn borrow_or_copy<'a>(value: &'a Self, slot: &'a mut Self) -> &'a Self {
        slot.clone_from(value);
        slot
    }

    /// x ← max(|a|, |b|), |a| on ties and where a comparison fails (NaN): what
    /// `a.abs().max(b.abs())` gives (for [`Mp`] two MPFR calls and no copies).
    fn assign_max_abs(&mut self, a: &Self, b: &Self) {
        let (a, b) = (a.abs(), b.abs());
        self.clone_from(if b > a { &b } else { &a });
    }

    /// x ← a + b, rounded once: the value of `a.clone() + b`, written into `self` (for
    /// [`Mp`], one MPFR call into `self`'s limbs, no copy of `a` first).
    fn assign_add(&mut self, a: &Self, b: &Self) {
        self.clone_from(a);
        *self += b;
    }

    /// x ← a − b, rounded once: the value of `a.clone() - b` (see
    /// [`assign_add`](Real::assign_add)).
    fn assign_sub(&mut self, a: &Self, b: &Self) {
        self.clone_from(a);
        *self -= b;
    }

    /// x ← a · b, rounded once: the value of `a.clone() * b` (see
    /// [`assign_add`](Real::assign_add)).
    fn assign_mul(&mut self, a: &Self, b: &Self) {
        self.clone_from(a);
        *self *= b;
    }

    /// x ← a / b, rounded once: the value of `a.clone() / b` (see
    /// [`assign_add`](Real::assign_add)).
    fn assign_div(&mut self, a: &Self, b: &Self) {
        self.clone_from(a);
        *self /= b;
    }
}

#[cfg(test)]
mod tests;

// The README's examples are compiled and run as doctests, so they cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
