//! One generic test body per property, run for every implementation of [`Real`].

use crate::Real;
#[cfg(feature = "mpfr")]
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

/// A proptest runner with a fixed seed, so CI runs the same cases every time.
fn runner(cases: u32) -> TestRunner {
    let config = Config::with_cases(cases);
    let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
}

/// ε is the gap above 1: 1 + ε > 1, and 1 + ε/2 rounds (ties to even) back to 1.
fn epsilon_is_gap_above_one<T: Real>() {
    let one = T::one();
    let eps = T::epsilon();
    assert!(one.clone() + &eps > one, "1 + eps must exceed 1");
    let half_eps = eps.clone() / T::from_int(2);
    assert!(one.clone() + &half_eps == one, "1 + eps/2 must round to 1");
    // ε = 2^(1-p) exactly.
    let mut expected = T::one();
    for _ in 1..T::precision() {
        expected /= T::from_int(2);
    }
    assert_eq!(eps, expected);
}

/// Display then parse_decimal gives the same value back.
fn display_round_trips<T: Real>(num: i64, den: i64) {
    let x = T::from_ratio(num, den);
    let text = x.to_string();
    let back = T::parse_decimal(&text).unwrap();
    assert_eq!(back, x, "{text}");
}

/// from_ratio(n, d) is within half an ulp of n/d: |x·d − n| ≤ ε/2·|n| (plus the rounding of
/// the check's own product, another ε/2·|x d|).
fn ratio_is_correctly_rounded<T: Real>(num: i64, den: i64) {
    let x = T::from_ratio(num, den);
    let residual = (x.clone() * T::from_int(den) - T::from_int(num)).abs();
    let bound = T::epsilon() * T::from_int(num).abs();
    assert!(residual <= bound, "{num}/{den}: residual {residual}");
}

fn rejects_bad_text<T: Real>() {
    for bad in [
        "",
        "abc",
        "1.2.3",
        "inf",
        "-inf",
        "nan",
        "NaN",
        "1e99999999999",
    ] {
        assert!(T::parse_decimal(bad).is_err(), "{bad:?} must be rejected");
    }
    assert_eq!(T::parse_decimal(" 0.5 ").unwrap(), T::from_ratio(1, 2));
}

fn elementary_functions_agree_with_f64<T: Real>() {
    // Loose: f32 has ~1e-7, and libm is faithful only.
    let tol = 4.0 * f32::EPSILON as f64;
    let x = T::from_ratio(3, 7);
    let xf = 3.0f64 / 7.0;
    let close = |a: T, b: f64| (a.as_f64() - b).abs() <= tol * b.abs().max(1.0);
    assert!(close(x.sqrt(), xf.sqrt()));
    assert!(close(x.cbrt(), xf.cbrt()));
    assert!(close(x.exp(), xf.exp()));
    assert!(close(x.ln(), xf.ln()));
    assert!(close(x.sin(), xf.sin()));
    assert!(close(x.cos(), xf.cos()));
    assert!(close(x.acos(), xf.acos()));
    assert!(close(x.powi(5), xf.powi(5)));
    assert!(close(T::pi(), core::f64::consts::PI));
    assert!(close((-x.clone()).abs(), xf));
    assert!(close(x.clone().max(T::one()), 1.0));
    assert!(close(x.clone().min(T::one()), xf));
    assert!(!(T::one() / T::zero()).is_finite());
    assert!(x.is_finite());
}

/// The in-place forms compute the value forms' values, whatever the target held.
fn in_place_forms_equal_value_forms<T: Real>() {
    let values = [(1, 3), (-7, 11), (22, 7), (0, 1), (-1, 1000), (123_456, 1)];
    for &(an, ad) in &values {
        for &(bn, bd) in &values {
            let (a, b) = (T::from_ratio(an, ad), T::from_ratio(bn, bd));
            let mut target = T::from_ratio(5, 9);
            target.assign_add(&a, &b);
            assert!(target == a.clone() + &b);
            target.assign_sub(&a, &b);
            assert!(target == a.clone() - &b);
            target.assign_mul(&a, &b);
            assert!(target == a.clone() * &b);
            if b != T::zero() {
                target.assign_div(&a, &b);
                assert!(target == a.clone() / &b);
            }
        }
        let a = T::from_ratio(an, ad);
        for &(bn, bd) in &values {
            let b = T::from_ratio(-bn, bd);
            let mut target = T::from_ratio(5, 9);
            target.assign_max_abs(&a, &b);
            assert!(target == a.abs().max(b.abs()));
        }
        let mut x = a.abs();
        x.sqrt_assign();
        assert!(x == a.abs().sqrt());
        let mut x = a.clone();
        x.abs_assign();
        assert!(x == a.abs());
        let mut x = a.clone();
        x.negate();
        assert!(x == -a.clone());
        let mut slot = T::from_ratio(5, 9);
        assert!(*T::borrow_or_copy(&a, &mut slot) == a);
    }
}

/// `gt_zero`, `ge_zero`, `le_zero` are the comparisons with zero, on special values too; a
/// copy keeps the sign of a zero; `Zero::set_zero` (which `Mp` overrides) makes +0 from
/// anything, and the value computes as a zero made new.
fn zero_shortcuts_equal_comparisons<T: Real>() {
    let zero = T::zero();
    let nan = T::zero() / T::zero();
    let inf = T::one() / T::zero();
    let minus_zero = -T::zero();
    let mut values = vec![zero.clone(), minus_zero, nan, inf.clone(), -inf];
    for (n, d) in [(1, 3), (-7, 11), (1, 1_000_000_007), (-123_456, 1)] {
        values.push(T::from_ratio(n, d));
    }
    let tiny = T::epsilon() * T::epsilon() * T::epsilon();
    values.extend([tiny.clone(), -tiny]);
    for v in &values {
        let signs = (v.gt_zero(), v.ge_zero(), v.le_zero());
        assert_eq!(signs, (*v > zero, *v >= zero, *v <= zero), "signs of {v}");
        // A copy (`Mp` copies zeros by hand) keeps the value and a zero's sign.
        let mut copy = T::from_ratio(2, 3);
        copy.clone_from(v);
        let same_sign =
            |a: &T, b: &T| (T::one() / a.clone() > zero) == (T::one() / b.clone() > zero);
        let is_nan = |x: &T| x.partial_cmp(x).is_none();
        assert!(if is_nan(v) {
            is_nan(&copy)
        } else {
            copy == *v && same_sign(&copy, v)
        });
        let mut x = v.clone();
        x.set_zero();
        assert!(x == zero && x.ge_zero() && x.le_zero());
        // +0, not −0: 1/x is +∞.
        assert!(T::one() / x.clone() > zero, "set_zero({v}) is -0");
        let third = T::from_ratio(1, 3);
        x += &third;
        assert!(x == third, "arithmetic after set_zero({v})");
    }
}

macro_rules! generic_tests {
    ($($module:ident: $t:ty,)*) => {$(
        mod $module {
            use super::*;
            type T = $t;
            #[test]
            fn epsilon() { run(epsilon_is_gap_above_one::<T>); }
            #[test]
            fn parse() { run(rejects_bad_text::<T>); }
            #[test]
            fn functions() { run(elementary_functions_agree_with_f64::<T>); }
            #[test]
            fn in_place_forms() { run(in_place_forms_equal_value_forms::<T>); }
            #[test]
            fn zero_shortcuts() { run(zero_shortcuts_equal_comparisons::<T>); }
            #[test]
            fn round_trip_and_rounding() {
                let mut runner = runner(256);
                runner
                    .run(&(-1_000_000i64..1_000_000, 1i64..100_000), |(n, d)| {
                        run(|| {
                            display_round_trips::<T>(n, d);
                            ratio_is_correctly_rounded::<T>(n, d);
                        });
                        Ok(())
                    })
                    .unwrap();
            }
        }
    )*};
}

/// Runs a test body, inside a 113-bit scope so that `MpDyn` has a precision.
fn run(body: impl FnOnce()) {
    #[cfg(feature = "mpfr")]
    crate::with_precision(113, body).unwrap();
    #[cfg(not(feature = "mpfr"))]
    body();
}

generic_tests! {
    for_f32: f32,
    for_f64: f64,
}

#[cfg(feature = "mpfr")]
generic_tests! {
    for_mp24: crate::Mp<24>,
    for_mp53: crate::Mp<53>,
    for_quad: crate::Quad,
    for_mp_dyn_113: crate::MpDyn,
    for_mp1000: crate::Mp<1000>,
}

#[cfg(feature = "mpfr")]
mod mpfr {
    use super::*;
    use crate::{with_precision, Mp, MpDyn, Quad};

    /// An in-place result written into a value of another precision is what
    /// `clone_from(a)` then `∘= b` gives: `a`'s precision, so the trait default's value.
    #[test]
    fn in_place_forms_follow_the_left_operand_precision() {
        let (a, b) =
            with_precision(113, || (MpDyn::from_ratio(1, 3), MpDyn::from_ratio(2, 7))).unwrap();
        let mut target = with_precision(53, || MpDyn::from_ratio(5, 9)).unwrap();
        target.assign_mul(&a, &b);
        let mut expected = with_precision(53, || MpDyn::from_ratio(5, 9)).unwrap();
        expected.clone_from(&a);
        expected *= &b;
        assert!(target == expected && target.clone().into_float().prec() == 113);
    }

    /// Every comparison (decided by the sign and exponent fields where they can) is what
    /// MPFR's comparison of the same values says, on special values, values of one
    /// exponent and sign (where the significands decide) and equal values; so are the sign
    /// tests, and a copy is the value (MPFR's total order: a zero's sign too). The generic
    /// zero test compares these with `Mp`'s own operators; here the reference is rug's.
    #[test]
    fn comparisons_agree_with_mpfr() {
        use core::cmp::Ordering;
        use num_traits::{One, Zero};
        use rug::Float;
        fn value(kind: u8, num: i64, den: i64) -> Quad {
            match kind {
                0 => Quad::zero(),
                1 => -Quad::zero(),
                2 => Quad::zero() / Quad::zero(),
                3 => Quad::one() / Quad::zero(),
                4 => -Quad::one() / Quad::zero(),
                _ => Quad::from_ratio(num, den),
            }
        }
        let kinds = 0u8..12;
        // Numerators near one another, so that many pairs share sign and exponent.
        let ratio = (-40i64..40, 1i64..9);
        let mut runner = TestRunner::deterministic();
        runner
            .run(
                &((kinds.clone(), ratio.clone()), (kinds, ratio)),
                |((ka, (na, da)), (kb, (nb, db)))| {
                    let (a, b) = (value(ka, na, da), value(kb, nb, db));
                    for (a, b) in [(&a, &b), (&a, &a), (&b, &a)] {
                        let (x, y): (&Float, &Float) = (a.as_float(), b.as_float());
                        let ours = (a < b, a <= b, a > b, a >= b, a == b, a.partial_cmp(b));
                        let mpfr = (x < y, x <= y, x > y, x >= y, x == y, x.partial_cmp(y));
                        prop_assert_eq!(ours, mpfr, "{} vs {}", a, b);
                        // The sign tests against rug's comparison with the integer 0.
                        let signs = (a.gt_zero(), a.ge_zero(), a.le_zero());
                        prop_assert_eq!(signs, (*x > 0, *x >= 0, *x <= 0), "signs of {}", a);
                        // A copy (zeros copied by hand) is the value, a zero's sign too.
                        let mut copy = Quad::from_ratio(2, 3);
                        copy.clone_from(a);
                        if !x.is_nan() {
                            prop_assert_eq!(copy.as_float().total_cmp(x), Ordering::Equal);
                        }
                    }
                    Ok(())
                },
            )
            .unwrap();
    }

    /// `set_zero` writes the exponent field MPFR gives a zero it makes.
    #[test]
    fn set_zero_writes_mpfr_zero_fields() {
        let made = rug::Float::new(113);
        let mut x = Quad::from_ratio(-1, 3);
        num_traits::Zero::set_zero(&mut x);
        let (made, set) = unsafe { (*made.as_raw(), *x.as_float().as_raw()) };
        assert_eq!(
            (set.exp, set.sign, set.prec),
            (made.exp, made.sign, made.prec)
        );
    }

    /// With the same operations in the same order, Mp<53> and f64 give the same bits:
    /// both round +, −, ×, ÷, √ correctly to nearest at 53 bits.
    #[test]
    fn mp53_matches_f64_bitwise() {
        let mut runner = TestRunner::deterministic();
        runner
            .run(
                &prop::collection::vec((-1e3f64..1e3, 0usize..5), 1..40),
                |program| {
                    let (mut a, mut b) = (1.25f64, Mp::<53>::from_f64_rounded(1.25));
                    for (v, op) in program {
                        let w = Mp::<53>::from_f64_rounded(v);
                        match op {
                            0 => (a += v, b += &w),
                            1 => (a -= v, b -= &w),
                            2 => (a *= v, b *= &w),
                            3 if v != 0.0 => (a /= v, b /= &w),
                            _ => (a = a.abs().sqrt(), b = b.abs().sqrt()),
                        };
                        prop_assert_eq!(a.to_bits(), b.as_f64().to_bits());
                    }
                    Ok(())
                },
            )
            .unwrap();
    }

    #[test]
    fn decimal_constants_are_built_at_full_precision() {
        let from_text = Quad::parse_decimal("9.81").unwrap();
        assert_eq!(from_text, Quad::from_ratio(981, 100));
        // The widened double is off by |9.81_f64 - 9.81| ≈ 3.6e-16, far above ε(113) ≈ 1.9e-34.
        let widened = Quad::from_f64_rounded(9.81);
        let gap = (from_text.clone() - &widened).abs().as_f64();
        assert!(gap > 1e-16 && gap < 1e-15, "gap {gap}");
        assert_eq!(from_text.as_float().prec(), 113);
    }

    #[test]
    fn results_keep_the_type_precision() {
        let a = Quad::from_ratio(1, 3);
        let b = Quad::from_int(7);
        for value in [
            a.clone() + &b,
            a.clone() * b.clone(),
            &a / &b,
            -&a,
            a.sqrt(),
            a.exp(),
            Quad::epsilon(),
            Quad::pi(),
        ] {
            assert_eq!(value.as_float().prec(), 113);
        }
    }

    /// MpDyn at N bits computes exactly what Mp<N> computes.
    #[test]
    fn dynamic_precision_matches_static() {
        fn sample<T: Real>() -> Vec<T> {
            let x = T::from_ratio(22, 7);
            vec![
                x.sqrt(),
                x.exp(),
                x.clone() * T::from_ratio(1, 3),
                T::epsilon(),
            ]
        }
        let static_113: Vec<String> = sample::<Quad>().iter().map(|v| v.to_string()).collect();
        let dynamic_113: Vec<String> = with_precision(113, || {
            sample::<MpDyn>().iter().map(|v| v.to_string()).collect()
        })
        .unwrap();
        assert_eq!(static_113, dynamic_113);
        let dynamic_77 = with_precision(77, || MpDyn::epsilon().to_string()).unwrap();
        assert_eq!(dynamic_77, Mp::<77>::epsilon().to_string());
    }

    #[test]
    fn precision_scope_is_validated_and_restored() {
        assert!(with_precision(1, || ()).is_err());
        with_precision(64, || {
            with_precision(200, || assert_eq!(MpDyn::precision(), 200)).unwrap();
            assert_eq!(MpDyn::precision(), 64);
        })
        .unwrap();
    }

    #[test]
    fn num_traits_agree_with_real() {
        use num_traits::{FromPrimitive, Num, Signed, ToPrimitive};
        let x = Quad::from_str_radix("-2.5", 10).unwrap();
        assert_eq!(x, -Quad::from_ratio(5, 2));
        assert_eq!(Signed::abs(&x), Quad::from_ratio(5, 2));
        assert_eq!(x.signum(), -Quad::from_int(1));
        assert!(x.is_negative() && !x.is_positive());
        assert_eq!(Quad::from_i64(-3).unwrap().to_i64(), Some(-3));
        assert_eq!(ToPrimitive::to_f64(&x), Some(-2.5));
        assert!(Quad::from_str_radix("zz", 10).is_err());
    }
}

/// The double-word: every generic property but the two that say "correctly rounded" (ε as
/// the gap above 1, from_ratio within ε/2), which `dd::tests` replace by its bounds
/// against MPFR.
mod for_dd {
    use super::*;
    type T = crate::Dd;
    #[test]
    fn parse() {
        rejects_bad_text::<T>();
    }
    #[test]
    fn functions() {
        elementary_functions_agree_with_f64::<T>();
    }
    #[test]
    fn in_place_forms() {
        in_place_forms_equal_value_forms::<T>();
    }
    #[test]
    fn zero_shortcuts() {
        zero_shortcuts_equal_comparisons::<T>();
    }
    #[test]
    fn round_trip() {
        runner(256)
            .run(&(-1_000_000i64..1_000_000, 1i64..100_000), |(n, d)| {
                display_round_trips::<T>(n, d);
                Ok(())
            })
            .unwrap();
    }
}
