//! What a particle gathers from its pairs: a fixed set of scalar and vector accumulators
//! ([`Lanes`]), and what one side of a pair adds to them ([`Share`]).
//!
//! A scheme names its lanes once (`Lanes<T, G, S, W>`: S scalars, W vectors of the
//! geometry's dimension); the pair loop adds shares to them in its gather order, lane by
//! lane, with exactly the additions the scheme would write by hand.

use crate::space::{Components, Geometry};
use core::fmt::Debug;
use wbsph_real::Real;

/// One lane of one side's share: the value and whether the particle adds its negative
/// (`None`: the lane gets nothing from this pair, e.g. a jump term that goes to the downwind
/// particle only).
pub type Term<'a, T> = Option<(&'a T, bool)>;

/// S scalar and W vector lanes of values `E` (a vector lane has one component per axis of
/// the geometry `G`).
#[derive(Debug, Clone, PartialEq)]
pub struct Lanes<E: Clone + Debug + Send + Sync, G: Geometry, const S: usize, const W: usize> {
    /// The scalar lanes (mass first, by convention).
    pub scalars: [E; S],
    /// The vector lanes.
    pub vectors: [G::Vector<E>; W],
}

/// What one side of a pair adds to its particle's [`Lanes`].
pub type Share<'a, T, G, const S: usize, const W: usize> = Lanes<Term<'a, T>, G, S, W>;

impl<E: Clone + Debug + Send + Sync, G: Geometry, const S: usize, const W: usize>
    Lanes<E, G, S, W>
{
    /// Lanes made by `f` (called scalars first, then each vector's components).
    pub fn from_fn(mut f: impl FnMut() -> E) -> Self {
        Self {
            scalars: core::array::from_fn(|_| f()),
            vectors: core::array::from_fn(|_| G::Vector::from_fn(|_| f())),
        }
    }
}

/// `sum += ±value` for one lane's term.
#[inline(always)]
fn add_term<T: Real>(sum: &mut T, term: &Term<'_, T>) {
    match term {
        Some((v, false)) => *sum += *v,
        Some((v, true)) => *sum -= *v,
        None => {}
    }
}

/// `out ← ±value` (+0 for an empty term).
#[inline(always)]
fn set_term<T: Real>(out: &mut T, term: &Term<'_, T>, zero: &T) {
    match term {
        Some((v, negate)) => {
            out.clone_from(v);
            if *negate {
                out.negate();
            }
        }
        None => out.clone_from(zero),
    }
}

/// (±a) + (±b) into `out`, without cloning: the sum of the signed values but for the sign
/// of an exact zero (−(a + b) for (−a) + (−b)), which cannot reach a total: totals start at
/// +0, and in round-to-nearest x + (±0) = x for x ≠ 0 and +0 + (±0) = +0.
#[inline(always)]
fn add_signed<T: Real>(out: &mut T, (a, negate_a): (&T, bool), (b, negate_b): (&T, bool)) {
    match (negate_a, negate_b) {
        (false, false) => out.assign_add(a, b),
        (false, true) => out.assign_sub(a, b),
        (true, false) => out.assign_sub(b, a),
        (true, true) => {
            out.assign_add(a, b);
            out.negate();
        }
    }
}

/// One lane of a half group (at most two sides' terms) into `out`; whether it has a term.
#[inline(always)]
fn half_into<T: Real>(sides: [&Term<'_, T>; 2], out: &mut T) -> bool {
    match sides {
        [Some(a), Some(b)] => add_signed(out, (a.0, a.1), (b.0, b.1)),
        [Some((a, negate)), None] | [None, Some((a, negate))] => {
            out.clone_from(a);
            if *negate {
                out.negate();
            }
        }
        [None, None] => return false,
    }
    true
}

impl<T: Real, G: Geometry, const S: usize, const W: usize> Lanes<T, G, S, W> {
    /// Every lane ← `zero` (a zero made by the caller: for MPFR types, at its precision).
    #[inline(always)]
    pub fn reset(&mut self, zero: &T) {
        self.each_mut(|v| v.clone_from(zero));
    }

    /// Calls `f` on every lane, scalars first.
    #[inline(always)]
    pub fn each_mut(&mut self, mut f: impl FnMut(&mut T)) {
        for v in &mut self.scalars {
            f(v);
        }
        for vector in &mut self.vectors {
            for v in vector.as_mut_slice() {
                f(v);
            }
        }
    }

    /// Lane by lane `self ← self ± term`: what a particle adds of one pair, in the order of
    /// its pairs (the scatter gather of the line).
    #[inline(always)]
    pub fn add_share(&mut self, share: &Share<'_, T, G, S, W>) {
        for (sum, term) in self.scalars.iter_mut().zip(&share.scalars) {
            add_term(sum, term);
        }
        for (sums, terms) in self.vectors.iter_mut().zip(&share.vectors) {
            for (sum, term) in sums.as_mut_slice().iter_mut().zip(terms.as_slice()) {
                add_term(sum, term);
            }
        }
    }

    /// Lane by lane `self ← ±term` (+0 for an empty term).
    #[inline(always)]
    pub fn set_share(&mut self, share: &Share<'_, T, G, S, W>, zero: &T) {
        for (out, term) in self.scalars.iter_mut().zip(&share.scalars) {
            set_term(out, term, zero);
        }
        for (outs, terms) in self.vectors.iter_mut().zip(&share.vectors) {
            for (out, term) in outs.as_mut_slice().iter_mut().zip(terms.as_slice()) {
                set_term(out, term, zero);
            }
        }
    }

    /// Lane by lane `self ← self + other`.
    #[inline(always)]
    pub fn add(&mut self, other: &Self) {
        for (a, b) in self.scalars.iter_mut().zip(&other.scalars) {
            *a += b;
        }
        for (a, b) in self.vectors.iter_mut().zip(&other.vectors) {
            for (a, b) in a.as_mut_slice().iter_mut().zip(b.as_slice()) {
                *a += b;
            }
        }
    }

    /// Adds one group of at most 2 + 2 sides, `(even₀ + even₁) + (odd₀ + odd₁)`, to `self`
    /// lane by lane, by reference: `even` and `odd` hold the half sums (no value is cloned
    /// or made, for MPFR types). A lane with no term in a half leaves that half out; the
    /// bits are those of the by-value sum with +0 for empty terms (signs of zero aside,
    /// which no total can see: see `add_signed`).
    pub fn add_group_by_reference(
        &mut self,
        [even, odd]: [&mut Self; 2],
        even_shares: [Option<&Share<'_, T, G, S, W>>; 2],
        odd_shares: [Option<&Share<'_, T, G, S, W>>; 2],
    ) {
        let term = lane_term::<T, G, S, W>;
        let combine = |total: &mut T, even: &mut T, odd: &mut T, lane: Lane| {
            let e = [&term(even_shares[0], lane), &term(even_shares[1], lane)];
            let o = [&term(odd_shares[0], lane), &term(odd_shares[1], lane)];
            let has_even = half_into(e, even);
            let has_odd = half_into(o, odd);
            match (has_even, has_odd) {
                (true, true) => {
                    *even += &*odd;
                    *total += &*even;
                }
                (true, false) => *total += &*even,
                (false, true) => *total += &*odd,
                (false, false) => {}
            }
        };
        for k in 0..S {
            combine(
                &mut self.scalars[k],
                &mut even.scalars[k],
                &mut odd.scalars[k],
                Lane::Scalar(k),
            );
        }
        for k in 0..W {
            let (t, e, o) = (
                self.vectors[k].as_mut_slice(),
                even.vectors[k].as_mut_slice(),
                odd.vectors[k].as_mut_slice(),
            );
            for c in 0..t.len() {
                combine(&mut t[c], &mut e[c], &mut o[c], Lane::Vector(k, c));
            }
        }
    }
}

impl<T: Real, G: Geometry, const S: usize, const W: usize> Share<'_, T, G, S, W> {
    /// The share's values by value: ±v per lane, +0 for an empty term (the form a
    /// by-value gather adds, for types whose clone is a copy).
    #[inline(always)]
    pub fn values(&self) -> Lanes<T, G, S, W> {
        let value = |term: &Term<'_, T>| match term {
            Some((v, false)) => (*v).clone(),
            Some((v, true)) => -(*v).clone(),
            None => T::zero(),
        };
        Lanes {
            scalars: core::array::from_fn(|k| value(&self.scalars[k])),
            vectors: core::array::from_fn(|k| {
                let terms = self.vectors[k].as_slice();
                G::Vector::from_fn(|c| value(&terms[c]))
            }),
        }
    }
}

/// The term of `share` (if any) at `lane`.
#[inline(always)]
fn lane_term<'a, T: Real, G: Geometry, const S: usize, const W: usize>(
    share: Option<&Share<'a, T, G, S, W>>,
    lane: Lane,
) -> Term<'a, T> {
    share.and_then(|s| match lane {
        Lane::Scalar(k) => s.scalars[k],
        Lane::Vector(k, c) => s.vectors[k].as_slice()[c],
    })
}

/// A lane's place: scalar k, or component c of vector k.
#[derive(Debug, Clone, Copy)]
enum Lane {
    Scalar(usize),
    Vector(usize, usize),
}
