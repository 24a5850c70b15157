//! Elementary functions of [`Dd`]: argument reduction by constants split in three words
//! (so that k · c₁ is exact), Taylor series in double-word Horner form, and Newton steps
//! from the f64 function. Errors are measured against MPFR in `dd::tests` and stated there.

use super::{eft, Dd};
use crate::Real;
use num_traits::One;
use std::sync::OnceLock;

/// π to the nearest double-word.
pub const PI: Dd = Dd {
    hi: core::f64::consts::PI,
    lo: 1.2246467991473532e-16,
};

/// A constant c = c₁ + c₂ + c₃, c₁ with its 12 low bits clear so that k · c₁ is exact for
/// |k| < 2¹²; c₂ + c₃ the rest to 2⁻¹⁵⁰ relative.
struct Split3(f64, f64, f64);

/// ln 2.
const LN2: Split3 = Split3(
    0.693147180559663,
    2.8235290563031577e-13,
    1.94704509238075e-31,
);
/// π/2.
const HALF_PI: Split3 = Split3(
    1.5707963267941523,
    7.443547480486623e-13,
    -1.2536990206932499e-29,
);
/// ln 2 to the nearest double-word.
const LN2_DD: Dd = Dd {
    hi: core::f64::consts::LN_2,
    lo: 2.3190468138462996e-17,
};

/// x − k c, for an integer k with |k| < 2¹²: x − k c₁ exactly in one 2Sum's worth, then
/// the exact product k c₂, then k c₃ rounded (its error is below 2⁻¹⁴⁰ |x − k c|'s scale).
fn reduce(x: Dd, k: f64, c: &Split3) -> Dd {
    let r = x.add_f64(-(k * c.0));
    let (p, e) = eft::two_prod(k, c.1);
    let r = r - Dd::from_pair((p, e));
    r.add_f64(-(k * c.2))
}

/// 1/k! for k = 0..28: the nearest double-words up to 18! (< 2⁵³), then each the previous
/// divided by k.
fn inverse_factorials() -> &'static [Dd; 28] {
    static TABLE: OnceLock<[Dd; 28]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = [Dd::one(); 28];
        let mut factorial: i64 = 1;
        for k in 1..28 {
            t[k] = if k <= 18 {
                factorial *= k as i64;
                Dd::from_ratio(1, factorial)
            } else {
                t[k - 1] / Dd::from_int(k as i64)
            };
        }
        t
    })
}

/// eˣ: x = k ln 2 + r with |r| ≤ ln 2 / 2, s = r / 16, eˢ − 1 by its Taylor series to s¹⁵
/// (|s|¹⁶/16! < 2⁻¹³⁰), four squarings in the form p ← p (2 + p) of eˢ − 1 (so that no
/// 1 + tiny is rounded), then the exact scaling by 2ᵏ. Results below 2⁻⁹⁶⁹ (x < −671) lose
/// digits as the low word becomes subnormal.
pub fn exp(x: Dd) -> Dd {
    if x.hi.is_nan() {
        return x;
    }
    if x.hi > 709.782712893384 {
        return Dd::from_f64_rounded(f64::INFINITY);
    }
    if x.hi < -745.1332191019411 {
        return Dd::default();
    }
    let k = (x.hi / LN2_DD.hi).round();
    let r = reduce(x, k, &LN2);
    let s = r.mul_f64(1.0 / 16.0);
    let c = inverse_factorials();
    let mut p = c[15];
    for coefficient in c[1..15].iter().rev() {
        p = p * s + coefficient;
    }
    let mut p = p * s; // eˢ − 1
    for _ in 0..4 {
        p = p * p.add_f64(2.0);
    }
    let e = p.add_f64(1.0);
    scale(e, k as i32)
}

/// x · 2ᵏ, exact, in two steps so that neither factor overflows.
fn scale(x: Dd, k: i32) -> Dd {
    let half = k / 2;
    let f1 = 2f64.powi(half);
    let f2 = 2f64.powi(k - half);
    Dd {
        hi: x.hi * f1 * f2,
        lo: x.lo * f1 * f2,
    }
}

/// ln x from y₀ = ln xₕ: with d = x e^(−y₀) − 1 (|d| ≲ 10⁻¹⁴ |y₀|),
/// y = y₀ + ln(1 + d) = y₀ + d − d²/2 (the Newton step y₀ + d alone leaves d²/2, which is
/// 8u² relative at x = 10²⁴).
pub fn ln(x: Dd) -> Dd {
    if !(x.hi > 0.0) || !x.hi.is_finite() {
        return Dd::from_f64_rounded(x.hi.ln());
    }
    let y0 = Dd::from_f64_rounded(x.hi.ln());
    let d = (x * exp(-y0)).add_f64(-1.0);
    let mut d2 = d * d;
    d2.halve();
    y0 + (d - d2)
}

/// (sin x, cos x): x = q π/2 + r with |r| ≤ π/4, the Taylor series of sin r and cos r to
/// r²⁷ and r²⁶, then the quadrant q mod 4. For |x| < 6000 (beyond, the reduction loses
/// digits: k c₁ is no longer exact).
pub fn sin_cos(x: Dd) -> (Dd, Dd) {
    if !x.hi.is_finite() {
        let nan = Dd::from_f64_rounded(f64::NAN);
        return (nan, nan);
    }
    let q = (x.hi / (HALF_PI.0 + HALF_PI.1)).round();
    let r = reduce(x, q, &HALF_PI);
    let r2 = r * r;
    let c = inverse_factorials();
    // sin r = r (1 − r²/3! + r⁴/5! − …), cos r = 1 − r²/2! + r⁴/4! − …
    let signed = |k: usize| if (k / 2) % 2 == 0 { c[k] } else { -c[k] };
    let mut s = signed(27);
    for k in (1..26).rev().step_by(2) {
        s = s * r2 + signed(k);
    }
    let s = s * r;
    let mut co = signed(26);
    for k in (0..25).rev().step_by(2) {
        co = co * r2 + signed(k);
    }
    match (q as i64).rem_euclid(4) {
        0 => (s, co),
        1 => (co, -s),
        2 => (-s, -co),
        _ => (-co, s),
    }
}

/// arccos x in [0, π]: two Newton steps on cos y = x from y₀ = acos xₕ.
pub fn acos(x: Dd) -> Dd {
    let y0 = x.hi.acos();
    if !y0.is_finite() || x.hi.abs() == 1.0 && x.lo == 0.0 {
        return Dd::from_f64_rounded(y0);
    }
    let mut y = Dd::from_f64_rounded(y0);
    for _ in 0..2 {
        let (s, c) = sin_cos(y);
        y += (c - x) / s;
    }
    y
}

/// ∛x: two Newton steps y ← y − (y³ − x) / (3y²) from y₀ = ∛xₕ.
pub fn cbrt(x: Dd) -> Dd {
    let y0 = x.hi.cbrt();
    if y0 == 0.0 || !y0.is_finite() {
        return Dd::from_f64_rounded(y0);
    }
    let mut y = Dd::from_f64_rounded(y0);
    for _ in 0..2 {
        let y2 = y * y;
        y -= (y2 * y - x) / y2.mul_f64(3.0);
    }
    y
}

/// xⁿ by binary powering (|n| − 1 products at most); x⁻ⁿ = 1 / xⁿ.
pub fn powi(x: Dd, n: i32) -> Dd {
    let mut result = Dd::one();
    let mut base = x;
    let mut m = n.unsigned_abs();
    while m > 0 {
        if m & 1 == 1 {
            result *= base;
        }
        m >>= 1;
        if m > 0 {
            base *= base;
        }
    }
    if n < 0 {
        Dd::one() / result
    } else {
        result
    }
}
