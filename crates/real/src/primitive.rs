//! [`Real`] for the IEEE types `f32` and `f64`: thin wrappers over `std`.

use crate::{ParseRealError, Real};

macro_rules! impl_real_for_primitive {
    ($t:ty, $bits:expr) => {
        impl Real for $t {
            const CLONE_IS_CHEAP: bool = true;

            fn precision() -> u32 {
                $bits
            }
            fn epsilon() -> Self {
                <$t>::EPSILON
            }
            fn from_int(v: i64) -> Self {
                v as $t
            }
            #[inline]
            fn halve(&mut self) {
                *self *= 0.5;
            }
            #[inline]
            fn double(&mut self) {
                *self *= 2.0;
            }
            // Not a leaf (its assertion can panic), so not inlined across crates unless
            // asked: the by-value fluxes build their ½ with it at every face or pair, and
            // the call cost more than the division.
            #[inline]
            fn from_ratio(num: i64, den: i64) -> Self {
                assert!(den != 0, "from_ratio: zero denominator");
                // For f64 with |num|, |den| < 2^53 this is one correctly rounded division.
                ((num as f64) / (den as f64)) as $t
            }
            fn parse_decimal(text: &str) -> Result<Self, ParseRealError> {
                // std's parser is correctly rounded.
                match text.trim().parse::<$t>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(ParseRealError::new(text)),
                }
            }
            fn from_f64_rounded(v: f64) -> Self {
                v as $t
            }
            fn as_f64(&self) -> f64 {
                *self as f64
            }
            fn sqrt(&self) -> Self {
                <$t>::sqrt(*self)
            }
            fn cbrt(&self) -> Self {
                <$t>::cbrt(*self)
            }
            fn abs(&self) -> Self {
                <$t>::abs(*self)
            }
            fn exp(&self) -> Self {
                <$t>::exp(*self)
            }
            fn ln(&self) -> Self {
                <$t>::ln(*self)
            }
            fn sin(&self) -> Self {
                <$t>::sin(*self)
            }
            fn cos(&self) -> Self {
                <$t>::cos(*self)
            }
            fn acos(&self) -> Self {
                <$t>::acos(*self)
            }
            fn powi(&self, n: i32) -> Self {
                <$t>::powi(*self, n)
            }
            fn pi() -> Self {
                core::f64::consts::PI as $t
            }
            fn is_finite(&self) -> bool {
                <$t>::is_finite(*self)
            }
            fn square(&self) -> Self {
                *self * *self
            }
        }
    };
}

impl_real_for_primitive!(f32, 24);
impl_real_for_primitive!(f64, 53);
