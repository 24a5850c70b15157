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

/// The one sum of [`gather_sums`].
pub(crate) fn gather_sum<T: Real>(plan: &[GatherGroup], value: impl Fn(Side) -> T) -> T {
    let [sum] = gather_sums(plan, |side| [value(side)]);
    sum
}
