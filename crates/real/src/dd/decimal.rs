//! Exact decimal arithmetic, just enough to read decimal text to the nearest double-word
//! and to print a double-word so that it reads back: a value is ±(digits) · 10^exp, the
//! digits an integer of any length. f64 values have finite decimal expansions (at most 767
//! significant digits), formed here from the bits in base-10⁹ limbs.

use core::cmp::Ordering;

/// ±d · 10^exp, d the integer of `digits` (most significant first, no leading zeros; empty
/// for zero).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Decimal {
    negative: bool,
    digits: Vec<u8>,
    exp: i64,
}

impl Decimal {
    fn new(negative: bool, mut digits: Vec<u8>, mut exp: i64) -> Self {
        let lead = digits.iter().take_while(|&&d| d == 0).count();
        digits.drain(..lead);
        while digits.last() == Some(&0) {
            digits.pop();
            exp += 1;
        }
        if digits.is_empty() {
            exp = 0;
        }
        Self {
            negative: negative && !digits.is_empty(),
            digits,
            exp,
        }
    }

    /// The exact value of a finite f64: x = m 2^e is m 2^e (e ≥ 0) or m 5^−e · 10^e
    /// (e < 0), an integer times a power of ten, formed in base-10⁹ limbs.
    pub fn from_f64(x: f64) -> Self {
        debug_assert!(x.is_finite());
        let bits = x.to_bits();
        let biased = ((bits >> 52) & 0x7ff) as i64;
        let fraction = bits & ((1u64 << 52) - 1);
        let m = if biased == 0 {
            fraction
        } else {
            fraction | (1 << 52)
        };
        let e = biased.max(1) - 1075;
        const BASE: u64 = 1_000_000_000;
        // Little-endian limbs of the integer.
        let mut limbs = vec![m % BASE, (m / BASE) % BASE, m / (BASE * BASE)];
        let mut times = |factor: u64, count: i64| {
            for _ in 0..count {
                let mut carry = 0u64;
                for limb in limbs.iter_mut() {
                    let v = *limb * factor + carry;
                    *limb = v % BASE;
                    carry = v / BASE;
                }
                while carry > 0 {
                    limbs.push(carry % BASE);
                    carry /= BASE;
                }
            }
        };
        // Powers below 10⁹, so that limb · factor + carry < 2⁶⁴.
        let (factor, chunk, step) = if e >= 0 {
            (2u64, 29, 1u64 << 29)
        } else {
            (5u64, 12, 244_140_625)
        };
        let k = e.abs();
        times(step, k / chunk);
        times(factor.pow((k % chunk) as u32), 1);
        let mut digits = Vec::with_capacity(limbs.len() * 9);
        for limb in limbs.iter().rev() {
            let mut d = [0u8; 9];
            let mut v = *limb;
            for slot in d.iter_mut().rev() {
                *slot = (v % 10) as u8;
                v /= 10;
            }
            digits.extend_from_slice(&d);
        }
        Self::new(x < 0.0, digits, if e >= 0 { 0 } else { e })
    }

    /// Decimal text `[+-]digits[.digits][(e|E)[+-]digits]` (either digit run may be empty,
    /// not both), as std's float parser reads it; `None` for anything else.
    pub fn parse(text: &str) -> Option<Self> {
        let text = text.trim();
        let (negative, body) = match text.as_bytes().first()? {
            b'-' => (true, &text[1..]),
            b'+' => (false, &text[1..]),
            _ => (false, text),
        };
        let (mantissa, exponent) = match body.find(['e', 'E']) {
            Some(k) => (&body[..k], Some(&body[k + 1..])),
            None => (body, None),
        };
        let (int, frac) = match mantissa.find('.') {
            Some(k) => (&mantissa[..k], &mantissa[k + 1..]),
            None => (mantissa, ""),
        };
        let is_digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
        if (int.is_empty() && frac.is_empty()) || !is_digits(int) || !is_digits(frac) {
            return None;
        }
        let mut exp: i64 = match exponent {
            None => 0,
            Some(e) => {
                let (sign, digits) = match e.as_bytes().first()? {
                    b'-' => (-1, &e[1..]),
                    b'+' => (1, &e[1..]),
                    _ => (1, e),
                };
                if digits.is_empty() || !is_digits(digits) {
                    return None;
                }
                // Saturate: beyond ±10^15 every finite f64 is long rounded to 0 or ∞.
                let value = digits.bytes().fold(0i64, |v, b| {
                    (v * 10 + i64::from(b - b'0')).min(1_000_000_000_000_000)
                });
                sign * value
            }
        };
        exp -= frac.len() as i64;
        let digits = (int.bytes().chain(frac.bytes()))
            .map(|b| b - b'0')
            .collect();
        Some(Self::new(negative, digits, exp))
    }

    /// The negated value.
    pub fn negated(mut self) -> Self {
        self.negative = !self.negative && !self.digits.is_empty();
        self
    }

    /// The exact sum.
    pub fn add(&self, other: &Self) -> Self {
        if self.digits.is_empty() {
            return other.clone();
        }
        if other.digits.is_empty() {
            return self.clone();
        }
        let exp = self.exp.min(other.exp);
        let a = self.aligned(exp);
        let b = other.aligned(exp);
        if self.negative == other.negative {
            return Self::new(self.negative, add_magnitudes(&a, &b), exp);
        }
        match compare_magnitudes(&a, &b) {
            Ordering::Equal => Self::new(false, Vec::new(), 0),
            Ordering::Greater => Self::new(self.negative, sub_magnitudes(&a, &b), exp),
            Ordering::Less => Self::new(other.negative, sub_magnitudes(&b, &a), exp),
        }
    }

    /// The digits with zeros appended down to the power 10^exp (exp ≤ self.exp).
    fn aligned(&self, exp: i64) -> Vec<u8> {
        let mut d = self.digits.clone();
        d.resize(d.len() + (self.exp - exp) as usize, 0);
        d
    }

    /// The number of significant digits.
    pub fn len(&self) -> usize {
        self.digits.len()
    }

    /// Rounded to `n ≥ 1` significant digits, ties to even.
    pub fn rounded(&self, n: usize) -> Self {
        if self.digits.len() <= n {
            return self.clone();
        }
        let dropped = self.digits.len() - n;
        let mut kept = self.digits[..n].to_vec();
        let first = self.digits[n];
        let rest_nonzero = self.digits[n + 1..].iter().any(|&d| d != 0);
        let up = first > 5 || (first == 5 && (rest_nonzero || kept[n - 1] % 2 == 1));
        if up {
            kept = add_magnitudes(&kept, &[1]);
        }
        Self::new(self.negative, kept, self.exp + dropped as i64)
    }

    /// Scientific notation `±d.ddde±N`, every digit.
    pub fn to_scientific(&self) -> String {
        if self.digits.is_empty() {
            return "0".to_owned();
        }
        let mut s = String::with_capacity(self.digits.len() + 8);
        if self.negative {
            s.push('-');
        }
        s.push(char::from(b'0' + self.digits[0]));
        if self.digits.len() > 1 {
            s.push('.');
            s.extend(self.digits[1..].iter().map(|&d| char::from(b'0' + d)));
        }
        let power = self.exp + self.digits.len() as i64 - 1;
        s.push_str(&format!("e{power}"));
        s
    }

    /// The nearest f64 (std's parser rounds correctly at any length).
    pub fn to_f64(&self) -> f64 {
        self.to_scientific().parse().expect("a decimal number")
    }
}

fn compare_magnitudes(a: &[u8], b: &[u8]) -> Ordering {
    // Equal lengths after alignment but for leading zeros, which `new` strips, so compare
    // lengths first.
    a.len().cmp(&b.len()).then_with(|| a.cmp(b))
}

fn add_magnitudes(a: &[u8], b: &[u8]) -> Vec<u8> {
    let n = a.len().max(b.len());
    let mut out = vec![0u8; n + 1];
    let mut carry = 0u8;
    for k in 0..n {
        let da = if k < a.len() { a[a.len() - 1 - k] } else { 0 };
        let db = if k < b.len() { b[b.len() - 1 - k] } else { 0 };
        let s = da + db + carry;
        out[n - k] = s % 10;
        carry = s / 10;
    }
    out[0] = carry;
    out
}

/// a − b for magnitudes a ≥ b.
fn sub_magnitudes(a: &[u8], b: &[u8]) -> Vec<u8> {
    let mut out = a.to_vec();
    let mut borrow = 0i8;
    for k in 0..a.len() {
        let db = if k < b.len() {
            b[b.len() - 1 - k] as i8
        } else {
            0
        };
        let i = a.len() - 1 - k;
        let mut d = a[i] as i8 - db - borrow;
        borrow = 0;
        if d < 0 {
            d += 10;
            borrow = 1;
        }
        out[i] = d as u8;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::Decimal;

    /// The limb expansion against std's exact printing (767 significant digits: every digit
    /// of any f64), over 20 000 bit patterns spread over every exponent, subnormals included.
    #[test]
    fn expansions_agree_with_std() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..20_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = f64::from_bits(state);
            if !x.is_finite() {
                continue;
            }
            let reference = Decimal::parse(&format!("{x:.766e}")).unwrap();
            assert_eq!(Decimal::from_f64(x), reference, "{x:e}");
        }
        assert_eq!(Decimal::from_f64(-0.0), Decimal::parse("0").unwrap());
    }

    #[test]
    fn exact_expansions_and_sums() {
        assert_eq!(Decimal::from_f64(0.5).to_scientific(), "5e-1");
        // The longest expansions: the smallest subnormal, and the largest finite f64.
        let tiny = Decimal::from_f64(f64::from_bits(1)).to_scientific();
        assert!(tiny.starts_with("4.940656458412465441765687928682213723650598026143247644255856825006755072702087518652998363616359923797965646954457177") && tiny.ends_with("e-324") && tiny.len() == 751 + 6, "{tiny}");
        assert_eq!(Decimal::from_f64(f64::MAX).len(), 309);
        assert_eq!(Decimal::from_f64(f64::MAX).to_f64(), f64::MAX);
        assert_eq!(
            Decimal::from_f64(0.1).to_scientific(),
            "1.000000000000000055511151231257827021181583404541015625e-1"
        );
        let d = Decimal::parse("0.1")
            .unwrap()
            .add(&Decimal::from_f64(0.1).negated());
        assert_eq!(
            d.to_scientific(),
            "-5.5511151231257827021181583404541015625e-18"
        );
        assert_eq!(
            Decimal::parse("-12.50e+1").unwrap().to_scientific(),
            "-1.25e2"
        );
        assert_eq!(Decimal::parse("0.000").unwrap().to_scientific(), "0");
        assert_eq!(
            Decimal::parse("9.95").unwrap().rounded(2).to_scientific(),
            "1e1"
        );
        assert_eq!(
            Decimal::parse("0.125").unwrap().rounded(2).to_scientific(),
            "1.2e-1"
        );
        assert_eq!(
            Decimal::parse("0.135").unwrap().rounded(2).to_scientific(),
            "1.4e-1"
        );
        for bad in ["", "e5", ".", "1e", "1.2.3", "--1", "1e+", "abc", "inf"] {
            assert!(Decimal::parse(bad).is_none(), "{bad:?}");
        }
    }
}
