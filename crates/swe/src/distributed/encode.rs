//! Values as bytes between processes, exactly: a float of at most f64's precision as its
//! f64 bits, any other (MPFR, double-word) as the decimal text that reads back to it (the
//! checkpoints' form).

use wbsph_real::Real;

/// Whether `T`'s values are exactly f64 values (the fast form).
fn as_f64_exact<T: Real>() -> bool {
    T::CLONE_IS_CHEAP && T::precision() <= f64::MANTISSA_DIGITS
}

/// Appends `v` to `out`.
pub(crate) fn put<T: Real>(out: &mut Vec<u8>, v: &T) {
    if as_f64_exact::<T>() {
        out.extend_from_slice(&v.as_f64().to_le_bytes());
    } else {
        let text = v.to_string();
        out.extend_from_slice(&(text.len() as u32).to_le_bytes());
        out.extend_from_slice(text.as_bytes());
    }
}

/// Appends a count.
pub(crate) fn put_u64(out: &mut Vec<u8>, v: u64) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// Reads bytes put by [`put`] and [`put_u64`] in order.
pub(crate) struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    pub(crate) fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    fn take(&mut self, n: usize) -> &'a [u8] {
        let part = &self.bytes[self.at..self.at + n];
        self.at += n;
        part
    }

    pub(crate) fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take(8).try_into().expect("8 bytes"))
    }

    /// The next value, into `slot` (reusing its storage).
    pub(crate) fn value_into<T: Real>(&mut self, slot: &mut T) {
        if as_f64_exact::<T>() {
            let v = f64::from_le_bytes(self.take(8).try_into().expect("8 bytes"));
            *slot = T::from_f64_rounded(v);
        } else {
            let n = u32::from_le_bytes(self.take(4).try_into().expect("4 bytes")) as usize;
            let text = core::str::from_utf8(self.take(n)).expect("put wrote text");
            *slot = T::parse_decimal(text).expect("put wrote a value that reads back");
        }
    }

    pub(crate) fn value<T: Real>(&mut self) -> T {
        let mut v = T::zero();
        self.value_into(&mut v);
        v
    }

    /// A text put by [`put_text`].
    pub(crate) fn text(&mut self) -> String {
        let n = self.u64() as usize;
        String::from_utf8_lossy(self.take(n)).into_owned()
    }
}

/// Appends a text.
pub(crate) fn put_text(out: &mut Vec<u8>, text: &str) {
    put_u64(out, text.len() as u64);
    out.extend_from_slice(text.as_bytes());
}
