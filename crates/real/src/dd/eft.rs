//! Error-free transformations of f64 and the double-word algorithms built on them, after
//! Joldes, Muller & Popescu, "Tight and rigorous error bounds for basic building blocks of
//! double-word arithmetic", ACM Trans. Math. Softw. 44 (2017), their algorithm numbers.
//!
//! u = 2⁻⁵³ is f64's unit roundoff; a double-word x = xₕ + xₗ has xₕ = RN(xₕ + xₗ). The
//! bounds hold without underflow or overflow; [`two_prod`]'s split needs |a|, |b| < 2⁹⁹⁵.
//! Infinities and NaN: where the f64 operation on the high words gives one, the result is
//! that value with a zero low word (the transformations alone would turn ∞ into NaN), so a
//! double-word overflows, divides by zero and propagates NaN as f64 does.
//!
//! FMA only where the target has it ([`two_prod`]): the transformations are exact either
//! way, so both give the same bits, and on the default x86-64 target, which has none,
//! `mul_add` would be a call into libm.

/// Fast2Sum (Dekker): s + t = a + b exactly, s = RN(a + b), provided |a| ≥ |b| (or a = 0).
#[inline(always)]
pub fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let z = s - a;
    (s, b - z)
}

/// 2Sum (Knuth, Møller): s + t = a + b exactly, s = RN(a + b), whatever their magnitudes.
#[inline(always)]
pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let a1 = s - b;
    let b1 = s - a1;
    (s, (a - a1) + (b - b1))
}

/// Veltkamp's split: a = h + l exactly, h and l of at most 26 significant bits each.
#[inline(always)]
fn split(a: f64) -> (f64, f64) {
    const C: f64 = 134_217_729.0; // 2^27 + 1
    let g = C * a;
    let h = g - (g - a);
    (h, a - h)
}

/// 2Prod: p + e = a · b exactly, p = RN(a · b); by a fused multiply-add where the target
/// has one (`-C target-feature=+fma`: 1.45 × faster double-word runs, measured), by
/// Dekker's product otherwise. Both are exact, so they give the same bits (tested).
#[inline(always)]
pub fn two_prod(a: f64, b: f64) -> (f64, f64) {
    #[cfg(target_feature = "fma")]
    {
        let p = a * b;
        (p, a.mul_add(b, -p))
    }
    #[cfg(not(target_feature = "fma"))]
    {
        two_prod_dekker(a, b)
    }
}

/// Dekker's 2Prod from Veltkamp's splits: 17 flops, no FMA.
#[inline(always)]
pub fn two_prod_dekker(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    (p, e)
}

/// x + y, algorithm 4 (DWPlusFP): relative error ≤ 2u².
#[inline(always)]
pub fn add_f64(xh: f64, xl: f64, y: f64) -> (f64, f64) {
    let (sh, sl) = two_sum(xh, y);
    let v = xl + sl;
    special_or(sh, fast_two_sum(sh, v))
}

/// x + y, algorithm 6 (AccurateDWPlusDW): relative error ≤ 3u² / (1 − 4u), cancellation
/// included (the sloppy sum without the second 2Sum has no relative bound there).
#[inline(always)]
pub fn add(xh: f64, xl: f64, yh: f64, yl: f64) -> (f64, f64) {
    let (sh, sl) = two_sum(xh, yh);
    let (th, tl) = two_sum(xl, yl);
    let c = sl + th;
    let (vh, vl) = fast_two_sum(sh, c);
    let w = tl + vl;
    special_or(xh + yh, fast_two_sum(vh, w))
}

/// `words`, or (`plain`, 0) where the f64 result `plain` of the high words is ∞ or NaN.
#[inline(always)]
fn special_or(plain: f64, words: (f64, f64)) -> (f64, f64) {
    if plain.is_finite() {
        words
    } else {
        (plain, 0.0)
    }
}

/// x · y for a double-word x and an f64 y, algorithm 7 (DWTimesFP1): relative error
/// ≤ 3/2 u² + 4u³.
#[inline(always)]
pub fn mul_f64(xh: f64, xl: f64, y: f64) -> (f64, f64) {
    let (ch, cl1) = two_prod(xh, y);
    let cl2 = xl * y;
    let (th, tl1) = fast_two_sum(ch, cl2);
    let tl2 = tl1 + cl1;
    special_or(ch, fast_two_sum(th, tl2))
}

/// x · y, algorithm 10 (DWTimesDW1): relative error ≤ 7u².
#[inline(always)]
pub fn mul(xh: f64, xl: f64, yh: f64, yl: f64) -> (f64, f64) {
    let (ch, cl1) = two_prod(xh, yh);
    let tl = xh * yl;
    let tl2 = xl * yh;
    let cl2 = tl + tl2;
    let cl3 = cl1 + cl2;
    special_or(ch, fast_two_sum(ch, cl3))
}

/// x / y, algorithm 17 (DWDivDW2): relative error ≤ 15u² + 56u³.
#[inline(always)]
pub fn div(xh: f64, xl: f64, yh: f64, yl: f64) -> (f64, f64) {
    let th = xh / yh;
    let (rh, rl) = mul_f64(yh, yl, th);
    let pih = xh - rh; // exact (Sterbenz): rₕ is within a few ulps of xₕ
    let dl = xl - rl;
    let d = pih + dl;
    let tl = d / yh;
    special_or(th, fast_two_sum(th, tl))
}

/// √x by one Newton (Karp–Markstein) step from the f64 root s = RN(√xₕ):
/// s + (xₕ − s² + xₗ) / (2s), with xₕ − s² formed as RN of its exact value (2Prod, then
/// Sterbenz). Tested to ≤ 4u² (`dd::tests`).
#[inline(always)]
pub fn sqrt(xh: f64, xl: f64) -> (f64, f64) {
    let s = xh.sqrt();
    if !(s > 0.0) || !s.is_finite() {
        return (s, 0.0);
    }
    let (p, e) = two_prod(s, s);
    let r1 = (xh - p) - e;
    let r2 = xl + r1;
    let l = r2 / (2.0 * s);
    fast_two_sum(s, l)
}
