//! The order in which a planar particle adds its pairs' terms: fixed, independent of the
//! threads, and the same (up to a commutation) for a cloud turned by a quarter turn, so that
//! the rotated run gives the rotated result bit for bit.

use super::cloud::PlanarCloud;
use super::pairs::PlanarPair;
use nalgebra::Vector2;
use wbsph_real::Real;

/// A pair seen from one of its particles: (pair index, whether the particle is its left one).
pub(crate) type Side = (u32, bool);

/// The pairs of one particle whose offsets d = x_j − x_i are the same vector up to quarter
/// turns: d = R^k d₀ with d₀ in the quadrant x > 0, y ≥ 0 and R the rotation by 90°. `even`
/// holds the k = 0, 2 members (d₀ and −d₀), `odd` the k = 1, 3 ones.
///
/// A particle adds its terms group by group, in the order of d₀ (lexicographic), each group
/// as (Σ even) + (Σ odd), every sum of at most two terms. Rotating the whole cloud by 90°
/// leaves every d₀ (so the group order) unchanged and swaps `even` and `odd`, and a sum of two
/// floats is commutative: the rotated run adds the same values in an equivalent order, and
/// gives the rotated result bit for bit. On a disordered cloud each group has one member and
/// the order is a fixed order of the offsets.
/// Each half holds at most two pairs (offsets d₀ and −d₀, or R d₀ and −R d₀: distinct
/// particles have distinct offsets), so the group is a fixed-size value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct GatherGroup {
    even: [Option<Side>; 2],
    odd: [Option<Side>; 2],
}

/// Puts `side` in the first free slot of `half`.
fn push_side(half: &mut [Option<Side>; 2], side: Side) {
    let slot = half
        .iter_mut()
        .find(|s| s.is_none())
        .expect("at most two pairs of one particle share an offset up to a half turn");
    *slot = Some(side);
}

/// d₀ and k of an offset d = R^k d₀ (see [`GatherGroup`]); exact: only negations and swaps.
fn quarter_turn_class<T: Real>(d: &Vector2<T>) -> ([T; 2], usize) {
    let (a, b) = (&d.x, &d.y);
    let zero = T::zero();
    if *a > zero && *b >= zero {
        ([a.clone(), b.clone()], 0)
    } else if *a <= zero && *b > zero {
        ([b.clone(), -a.clone()], 1)
    } else if *a < zero && *b <= zero {
        ([-a.clone(), -b.clone()], 2)
    } else {
        ([-b.clone(), a.clone()], 3)
    }
}

/// The gather plan of every real particle.
pub(crate) fn gather_plan<T: Real>(
    cloud: &PlanarCloud<T>,
    pairs: &[PlanarPair<T>],
) -> Vec<Vec<GatherGroup>> {
    let n = cloud.real_len();
    let mut classes: Vec<Vec<([T; 2], usize, Side)>> = vec![Vec::new(); n];
    for (k, p) in pairs.iter().enumerate() {
        let (d0, turn) = quarter_turn_class(&p.offset);
        classes[p.left].push((d0, turn, (k as u32, true)));
        if cloud.is_real(p.right) {
            // Seen from R the offset is −d: the same d₀, two quarter turns further.
            let (d0, turn) = quarter_turn_class(&(-p.offset.clone()));
            classes[p.right].push((d0, turn, (k as u32, false)));
        }
    }
    classes
        .into_iter()
        .map(|mut list| {
            list.sort_by(|a, b| {
                (a.0[0].partial_cmp(&b.0[0]))
                    .unwrap_or(core::cmp::Ordering::Equal)
                    .then(
                        a.0[1]
                            .partial_cmp(&b.0[1])
                            .unwrap_or(core::cmp::Ordering::Equal),
                    )
                    .then(a.1.cmp(&b.1))
            });
            let mut groups: Vec<GatherGroup> = Vec::new();
            let mut last: Option<[T; 2]> = None;
            for (d0, turn, side) in list {
                if last.as_ref() != Some(&d0) {
                    groups.push(GatherGroup {
                        even: [None, None],
                        odd: [None, None],
                    });
                    last = Some(d0);
                }
                let group = groups.last_mut().expect("pushed above");
                if turn % 2 == 0 {
                    push_side(&mut group.even, side);
                } else {
                    push_side(&mut group.odd, side);
                }
            }
            groups.shrink_to_fit();
            groups
        })
        .collect()
}

/// N sums over `plan` at once, of value(side) (the terms as the particle sees them,
/// signed), each in the plan's order and grouping: component by component the same
/// additions, so the same bits, as N passes of one sum each.
pub(crate) fn gather_sums<T: Real, const N: usize>(
    plan: &[GatherGroup],
    value: impl Fn(Side) -> [T; N],
) -> [T; N] {
    let half = |sides: &[Option<Side>; 2]| -> Option<[T; N]> {
        match sides {
            [Some(a), Some(b)] => {
                let (mut a, b) = (value(*a), value(*b));
                a.iter_mut().zip(&b).for_each(|(a, b)| *a += b);
                Some(a)
            }
            [Some(a), None] | [None, Some(a)] => Some(value(*a)),
            [None, None] => None,
        }
    };
    let mut total: [T; N] = core::array::from_fn(|_| T::zero());
    for g in plan {
        let group = match (half(&g.even), half(&g.odd)) {
            (Some(mut a), Some(b)) => {
                a.iter_mut().zip(&b).for_each(|(a, b)| *a += b);
                a
            }
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => continue,
        };
        total.iter_mut().zip(&group).for_each(|(t, g)| *t += g);
    }
    total
}

/// One side's term of one component, as [`gather_into`] adds it: the value and whether the
/// particle adds its negative (`None`: nothing to add).
pub(crate) type Term<'a, T> = Option<(&'a T, bool)>;

/// The temporaries of [`gather_into`]: each group's two half sums.
#[derive(Debug, Clone)]
pub(crate) struct GatherScratch<T, const N: usize> {
    even: [T; N],
    odd: [T; N],
}

impl<T: Real, const N: usize> GatherScratch<T, N> {
    pub(crate) fn new() -> Self {
        Self {
            even: core::array::from_fn(|_| T::zero()),
            odd: core::array::from_fn(|_| T::zero()),
        }
    }
}

/// (±a) + (±b) into `out`, without cloning: the sum of the signed values, but for the sign
/// of an exact zero (−(a + b) for (−a) + (−b)), which cannot reach a total: totals start at
/// +0, and in round-to-nearest x + (±0) = x for x ≠ 0 and +0 + (±0) = +0.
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

/// One half of a group for one component into `out`, from its (at most two) sides' terms;
/// whether it has a term.
fn half_into<T: Real>(sides: [Term<'_, T>; 2], out: &mut T) -> bool {
    match sides {
        [Some(a), Some(b)] => add_signed(out, a, b),
        [Some((a, negate)), None] | [None, Some((a, negate))] => {
            out.clone_from(a);
            if negate {
                out.negate();
            }
        }
        [None, None] => return false,
    }
    true
}

/// [`gather_sums`] into `totals` by reference, with `scratch` for the group sums: for MPFR
/// types no value is cloned or allocated. `term(side)` gives the side's N terms; a term
/// `None` adds nothing. The bits are those of [`gather_sums`] with value(side)[c] = ±term,
/// or +0 for `None` (the same additions; signs of zero aside, which no total can see, see
/// [`add_signed`]).
pub(crate) fn gather_into<'a, T: Real + 'a, const N: usize>(
    plan: &[GatherGroup],
    term: impl Fn(Side) -> [Term<'a, T>; N],
    scratch: &mut GatherScratch<T, N>,
    totals: &mut [T; N],
) {
    let zero = T::zero();
    for t in totals.iter_mut() {
        t.clone_from(&zero);
    }
    let terms = |half: &[Option<Side>; 2]| half.map(|side| side.map(&term));
    let at = |half: &[Option<[Term<'a, T>; N]>; 2], c: usize| half.map(|t| t.and_then(|t| t[c]));
    for g in plan {
        let (even_terms, odd_terms) = (terms(&g.even), terms(&g.odd));
        let slots = totals
            .iter_mut()
            .zip(&mut scratch.even)
            .zip(&mut scratch.odd);
        for (c, ((total, even), odd)) in slots.enumerate() {
            let has_even = half_into(at(&even_terms, c), even);
            let has_odd = half_into(at(&odd_terms, c), odd);
            match (has_even, has_odd) {
                (true, true) => {
                    *even += &*odd;
                    *total += &*even;
                }
                (true, false) => *total += &*even,
                (false, true) => *total += &*odd,
                (false, false) => {}
            }
        }
    }
}

/// The N sums of a particle's terms into `totals`: by value ([`gather_sums`]) where a clone
/// is cheap (f64: the compiler keeps the terms in registers), by reference
/// ([`gather_into`]) otherwise (MPFR: nothing cloned). The same bits either way.
pub(crate) fn gather_terms<'a, T: Real + 'a, const N: usize>(
    plan: &[GatherGroup],
    term: impl Fn(Side) -> [Term<'a, T>; N],
    scratch: &mut GatherScratch<T, N>,
    totals: &mut [T; N],
) {
    if T::CLONE_IS_CHEAP {
        let value = |side| {
            term(side).map(|t| match t {
                Some((v, false)) => v.clone(),
                Some((v, true)) => -v.clone(),
                None => T::zero(),
            })
        };
        *totals = gather_sums(plan, value);
    } else {
        gather_into(plan, term, scratch, totals);
    }
}

/// The one sum of [`gather_sums`].
pub(crate) fn gather_sum<T: Real>(plan: &[GatherGroup], value: impl Fn(Side) -> T) -> T {
    let [sum] = gather_sums(plan, |side| [value(side)]);
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// gather_into equals gather_sums bit for bit on signed terms, zeros of both signs and
    /// opposite pairs included, on groups of every shape.
    #[test]
    fn by_reference_is_the_cloning_sum() {
        // Consecutive pairs k, k + 1 read values 3 places apart: 1.5 and −1.5 meet.
        let values = [
            1.5,
            0.0,
            -0.0,
            -1.5,
            1e-17,
            3.0,
            -2.25,
            1.0 / 3.0,
            7e5,
            -7e5,
        ];
        let sides = |k: u32| -> [Option<Side>; 2] {
            match k % 6 {
                0 => [Some((k, true)), Some((k + 1, false))],
                1 => [Some((k, false)), None],
                2 => [None, None],
                3 => [Some((k, false)), Some((k + 1, false))],
                4 => [Some((k, true)), Some((k + 1, true))],
                _ => [Some((k, false)), Some((k + 1, true))],
            }
        };
        let plan: Vec<GatherGroup> = (0..60)
            .map(|k| GatherGroup {
                even: sides(k),
                odd: sides(k / 3 + 1),
            })
            .collect();
        // A missing term (k a multiple of 7, component 2) counts as +0.
        let value = |(k, left): Side, c: usize| {
            if k % 7 == 0 && c == 2 {
                0.0
            } else {
                values[(k as usize * 3 + c * 7) % values.len()] * if left { 1.0 } else { -1.0 }
            }
        };
        let mut scratch = GatherScratch::<f64, 3>::new();
        let stored: Vec<[f64; 3]> = (0..64u32)
            .map(|k| core::array::from_fn(|c| values[(k as usize * 3 + c * 7) % values.len()]))
            .collect();
        let mut totals = [0.0; 3];
        gather_into(
            &plan,
            |(k, left)| {
                core::array::from_fn(|c| {
                    (k % 7 != 0 || c != 2).then(|| (&stored[k as usize][c], !left))
                })
            },
            &mut scratch,
            &mut totals,
        );
        let expected: [f64; 3] =
            gather_sums(&plan, |side| core::array::from_fn(|c| value(side, c)));
        for c in 0..3 {
            assert_eq!(totals[c].to_bits(), expected[c].to_bits(), "component {c}");
        }
    }
}
