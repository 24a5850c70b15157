//! [`Dd`] against MPFR at 256 bits (2⁻²⁵⁶ relative: exact at the scale of u² = 2⁻¹⁰⁶):
//! every operation's relative error within its stated bound over wide exponent ranges and
//! across cancellation; decimal constants, ratios and integers the nearest double-word;
//! `Display` reading back.

use super::Dd;
use crate::Real;
use core::cell::Cell;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use rug::ops::{CompleteRound, Pow};
use rug::Float;

const BITS: u32 = 256;

/// u² = 2⁻¹⁰⁶.
fn u2() -> Float {
    Float::with_val(BITS, Float::i_exp(1, -106))
}

fn runner(cases: u32) -> TestRunner {
    let config = Config::with_cases(cases);
    let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
}

/// The exact value hi + lo (at most 53 + 107 bits apart for normalized pairs in range).
fn exact(x: Dd) -> Float {
    Float::with_val(BITS, x.hi()) + x.lo()
}

/// |x − e| / |e| in units of u² (0 if both are 0).
fn relative_error(x: Dd, e: &Float) -> f64 {
    let diff = (exact(x) - e).abs();
    if e.is_zero() {
        return if diff.is_zero() { 0.0 } else { f64::INFINITY };
    }
    (diff / e.clone().abs() / u2()).to_f64()
}

/// |x − e| in units of u².
fn absolute_error(x: Dd, e: &Float) -> f64 {
    ((exact(x) - e).abs() / u2()).to_f64()
}

/// Normalized double-words of magnitude 2^e, e in `exponents`, the low word anywhere in
/// its half-ulp (or zero, a tenth of the time).
fn dd(exponents: core::ops::RangeInclusive<i32>) -> impl Strategy<Value = Dd> {
    (1.0f64..2.0, any::<bool>(), exponents, -1.0f64..1.0, 0u8..10).prop_map(
        |(m, negative, e, l, zero_lo)| {
            let hi = if negative { -m } else { m } * 2f64.powi(e);
            let lo = if zero_lo == 0 {
                0.0
            } else {
                l * hi.abs() * 2f64.powi(-53)
            };
            Dd::new(hi, lo)
        },
    )
}

/// Pairs (x, y) with y ≈ −x: the high words equal but for a few ulps, or the same high word
/// and another low word, or y = −x exactly; the sums cancel 40 to 106 bits.
fn cancelling() -> impl Strategy<Value = (Dd, Dd)> {
    (dd(-240..=240), -4i64..=4, -1.0f64..1.0, 0u8..3).prop_map(|(x, ulps, l, kind)| {
        let ulp = x.hi().abs() * 2f64.powi(-52);
        let y = match kind {
            0 => Dd::new(-x.hi() + ulps as f64 * ulp, l * ulp / 2.0),
            1 => Dd::new(-x.hi(), l * ulp / 2.0),
            _ => -x,
        };
        (x, y)
    })
}

/// The largest error of `op` over `cases` cases of `inputs`, asserted ≤ `bound` (in u²).
fn check<S: Strategy>(
    name: &str,
    cases: u32,
    inputs: S,
    bound: f64,
    error: impl Fn(&S::Value) -> f64,
) where
    S::Value: core::fmt::Debug,
{
    let worst = Cell::new(0.0f64);
    runner(cases)
        .run(&inputs, |v| {
            let e = error(&v);
            worst.set(worst.get().max(e));
            prop_assert!(e <= bound, "{name}{v:?}: error {e} u² > {bound} u²");
            Ok(())
        })
        .unwrap();
    eprintln!(
        "{name}: largest error {:.3} u² over {cases} cases (bound {bound})",
        worst.get()
    );
}

#[test]
fn sum_within_3u2_with_cancellation() {
    // Joldes, Muller & Popescu (2017), theorem 3.8: 3u²/(1 − 4u).
    let bound = 3.0 / (1.0 - 4.0 * f64::EPSILON / 2.0);
    let pair = (dd(-480..=480), dd(-480..=480));
    check("x + y", 20_000, pair, bound, |&(x, y)| {
        relative_error(x + y, &(exact(x) + exact(y)))
    });
    check(
        "x − y",
        5_000,
        (dd(-60..=60), dd(-60..=60)),
        bound,
        |&(x, y)| relative_error(x - y, &(exact(x) - exact(y))),
    );
    check("x + (≈ −x)", 20_000, cancelling(), bound, |&(x, y)| {
        relative_error(x + y, &(exact(x) + exact(y)))
    });
}

#[test]
fn product_within_7u2() {
    // Theorem 5.1 of the same paper: DWTimesDW1's relative error ≤ 7u².
    let pair = (dd(-240..=240), dd(-240..=240));
    check("x · y", 20_000, pair, 7.0, |&(x, y)| {
        relative_error(x * y, &(exact(x) * exact(y)))
    });
    check(
        "x · f64",
        5_000,
        (dd(-240..=240), dd(-240..=240)),
        1.5 + 1e-15,
        |&(x, y)| {
            let y = y.hi();
            relative_error(x.mul_f64(y), &(exact(x) * y))
        },
    );
}

#[test]
fn quotient_within_15u2() {
    // Theorem 6.3: DWDivDW2's relative error ≤ 15u² + 56u³.
    let pair = (dd(-240..=240), dd(-240..=240));
    check("x / y", 20_000, pair, 15.0 + 1e-14, |&(x, y)| {
        relative_error(x / y, &(exact(x) / exact(y)))
    });
}

#[test]
fn square_root_within_4u2() {
    check("√x", 20_000, dd(-480..=480), 4.0, |&x| {
        let x = x.abs();
        relative_error(x.sqrt(), &exact(x).sqrt())
    });
}

#[test]
fn exponential_and_logarithm() {
    // Down to e⁻⁶⁷⁰ > 2⁻⁹⁶⁶: below, the low word is subnormal and the bound fails.
    check(
        "exp x, −670 ≤ x ≤ 700",
        5_000,
        -670.0f64..700.0,
        8.0,
        |&x| {
            let x = Dd::new(x, x * 1e-17);
            relative_error(x.exp(), &exact(x).exp())
        },
    );
    check("exp x, |x| ≤ 1", 5_000, dd(-60..=-1), 8.0, |&x| {
        relative_error(x.exp(), &exact(x).exp())
    });
    // ln: relative where |ln x| ≥ 1/2, absolute near x = 1 (where ln x → 0).
    check("ln x", 5_000, dd(-400..=400), 8.0, |&x| {
        let x = x.abs();
        let e = exact(x).ln();
        if e.clone().abs() >= 0.5 {
            relative_error(x.ln(), &e)
        } else {
            absolute_error(x.ln(), &e)
        }
    });
}

#[test]
fn trigonometric_functions_cube_root_and_powers() {
    // Absolute errors for sin and cos (relative near their zeros is not the reduction's).
    check("sin x", 5_000, dd(-30..=6), 8.0, |&x| {
        absolute_error(x.sin(), &exact(x).sin())
    });
    check("cos x", 5_000, dd(-30..=6), 8.0, |&x| {
        absolute_error(x.cos(), &exact(x).cos())
    });
    check("acos x", 5_000, -0.999f64..0.999, 8.0, |&x| {
        let x = Dd::new(x, x * 1e-17);
        absolute_error(x.acos(), &exact(x).acos())
    });
    check("∛x", 5_000, dd(-300..=300), 8.0, |&x| {
        relative_error(x.cbrt(), &exact(x).cbrt())
    });
    check(
        "x^n",
        5_000,
        (dd(-20..=20), -12i32..=12),
        80.0,
        |&(x, n)| relative_error(x.powi(n), &exact(x).pow(n)),
    );
}

/// The double-word nearest to the real `v` (held to `BITS` bits): hi = RN(v), lo = RN(v − hi).
fn nearest(v: &Float) -> (f64, f64) {
    let hi = v.to_f64();
    let lo = (v.clone() - hi).to_f64();
    (hi, lo)
}

#[test]
fn constants_are_the_nearest_double_words() {
    let pi = nearest(&Float::with_val(BITS, rug::float::Constant::Pi));
    assert_eq!((Dd::pi().hi(), Dd::pi().lo()), pi);
    let g = Dd::parse_decimal("9.81").unwrap();
    assert_eq!(
        (g.hi(), g.lo()),
        nearest(&Float::parse("9.81").unwrap().complete(BITS))
    );
    assert_eq!(g, Dd::from_ratio(981, 100));
    assert_ne!(g, Dd::from_f64_rounded(9.81));
    // Past 2⁵³ (i64::MIN too) a ratio is the double-word quotient, within its 15u².
    for (num, den) in [(i64::MIN, 3), (i64::MAX, -7), (3, i64::MIN)] {
        let e = Float::with_val(BITS, num) / den;
        let error = relative_error(Dd::from_ratio(num, den), &e);
        assert!(error <= 15.0 + 1e-14, "{num}/{den}: {error} u²");
    }
    // Integers exactly, past 2⁵³ too.
    for v in [i64::MAX, i64::MIN, (1 << 53) + 1, -12345678901234567] {
        assert_eq!(exact(Dd::from_int(v)), Float::with_val(BITS, v), "{v}");
    }
}

#[test]
fn decimal_text_and_ratios_round_to_nearest() {
    let text = (
        any::<bool>(),
        proptest::collection::vec(0u8..10, 1..45),
        -280i32..260, // with 44 digits, 10⁻²⁸⁰ to 10³⁰⁴: in range
    )
        .prop_map(|(negative, digits, e)| {
            let digits: String = digits.iter().map(|d| char::from(b'0' + d)).collect();
            format!("{}{digits}e{e}", if negative { "-" } else { "" })
        });
    runner(5_000)
        .run(&text, |text| {
            let x = Dd::parse_decimal(&text).unwrap();
            let v = Float::parse(&text).unwrap().complete(2000);
            prop_assert_eq!((x.hi(), x.lo()), nearest(&v), "{}", text);
            Ok(())
        })
        .unwrap();
    let ratio = (-(1i64 << 52)..(1i64 << 52), 1i64..(1i64 << 52));
    runner(5_000)
        .run(&ratio, |(num, den)| {
            let x = Dd::from_ratio(num, den);
            let v = Float::with_val(2000, num) / den;
            prop_assert_eq!((x.hi(), x.lo()), nearest(&v), "{}/{}", num, den);
            Ok(())
        })
        .unwrap();
    for bad in [
        "",
        "abc",
        "1.2.3",
        "inf",
        "nan",
        "1e99999999999",
        "--1",
        "1e",
    ] {
        assert!(Dd::parse_decimal(bad).is_err(), "{bad:?}");
    }
}

#[test]
fn display_reads_back_and_order_is_the_values() {
    runner(5_000)
        .run(&(dd(-300..=300), dd(-300..=300)), |(x, y)| {
            let text = x.to_string();
            prop_assert_eq!(Dd::parse_decimal(&text).unwrap(), x, "{}", text);
            let order = exact(x).partial_cmp(&exact(y));
            prop_assert_eq!(x.partial_cmp(&y), order);
            Ok(())
        })
        .unwrap();
    assert_eq!(Dd::from_ratio(1, 2).to_string(), "5e-1");
    let third = Dd::from_ratio(1, 3).to_string();
    assert!(third.len() <= 40, "{third}");
}

/// Dekker's product and the FMA's give the same exact pair (so a build with FMA gives the
/// same bits), over the exponents the bounds cover.
#[test]
fn dekker_product_is_the_fma_product() {
    runner(20_000)
        .run(&(dd(-240..=240), dd(-240..=240)), |(x, y)| {
            let (a, b) = (x.hi(), y.hi());
            let p = a * b;
            prop_assert_eq!(super::eft::two_prod_dekker(a, b), (p, a.mul_add(b, -p)));
            Ok(())
        })
        .unwrap();
}
