//! The plane's sweep: every pair's terms computed once into a buffer, then each real
//! particle adds its pairs' terms in a fixed order that is independent of the threads and
//! the same (up to a commutation) for a cloud turned by a quarter turn, so that the rotated
//! run gives the rotated result bit for bit.

use super::{put_rate, Evaluation, Inputs, Sweep};
use crate::plane::hull::strictly_surrounded;
use crate::plane::{PlanarCloud, PlanarPair, Plane, PlaneAround};
use crate::scheme::{Accumulators, NodeInput, Particle, ParticleRates, Volume};
use crate::{PairOperator, PairScheme};
use nalgebra::Vector2;
use rayon::prelude::*;
use wbsph_real::Real;

/// A pair seen from one of its particles: (pair index, whether the particle is its left one).
pub(crate) type Side = (u32, bool);

/// A [`Side`] packed in 32 bits: the pair index below bit 31, bit 31 set for the left
/// particle, and `u32::MAX` for an empty slot (pair indices stay below 2³¹ − 1, checked
/// by [`GroupedSweep`]'s builder), so that a group is 16 bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Slot(u32);

const LEFT_BIT: u32 = 1 << 31;

impl Slot {
    const EMPTY: Slot = Slot(u32::MAX);

    fn new((k, left): Side) -> Slot {
        debug_assert!(k < LEFT_BIT - 1, "pair index fits 31 bits");
        Slot(if left { k | LEFT_BIT } else { k })
    }

    /// The side of a filled slot.
    #[inline(always)]
    fn side(self) -> Side {
        (self.0 & !LEFT_BIT, self.0 & LEFT_BIT != 0)
    }
}

/// The members of one half of a [`GatherGroup`]: none, one or two (slots fill first to
/// last, so these are all the cases).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Half {
    Empty,
    One(Side),
    Two(Side, Side),
}

impl Half {
    #[inline(always)]
    fn of([a, b]: [Slot; 2]) -> Half {
        if a == Slot::EMPTY {
            debug_assert!(b == Slot::EMPTY, "slots fill first to last");
            Half::Empty
        } else if b == Slot::EMPTY {
            Half::One(a.side())
        } else {
            Half::Two(a.side(), b.side())
        }
    }

    /// As two optional sides, the first filled first.
    #[inline(always)]
    pub(crate) fn sides(self) -> [Option<Side>; 2] {
        match self {
            Half::Empty => [None, None],
            Half::One(a) => [Some(a), None],
            Half::Two(a, b) => [Some(a), Some(b)],
        }
    }

    /// Σ value over the members, (a) or (a + b); `None` if empty.
    #[inline(always)]
    fn sum<X>(self, value: &mut impl FnMut(Side) -> X, add: &impl Fn(X, X) -> X) -> Option<X> {
        match self {
            Half::Empty => None,
            Half::One(a) => Some(value(a)),
            Half::Two(a, b) => {
                let a = value(a);
                Some(add(a, value(b)))
            }
        }
    }
}

/// The pairs of one particle whose offsets d = x_j − x_i are the same vector up to quarter
/// turns: d = R^k d₀ with d₀ in the quadrant x > 0, y ≥ 0 and R the rotation by 90°. `even`
/// holds the k = 0, 2 members (d₀ and −d₀), `odd` the k = 1, 3 ones.
///
/// A particle adds its terms group by group, in the order of d₀ (lexicographic), each group
/// as (Σ even) + (Σ odd), every sum of at most two terms. Rotating the whole cloud by 90°
/// leaves every d₀ (so the group order) unchanged and swaps `even` and `odd`, and a sum of two
/// floats is commutative: the rotated run adds the same values in an equivalent order, and
/// gives the rotated result bit for bit. On a disordered cloud each group has one member and
/// the order is a fixed order of the offsets. Each half holds at most two pairs (offsets d₀
/// and −d₀, or R d₀ and −R d₀: distinct particles have distinct offsets), so the group is a
/// fixed-size value, its first slots filled first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct GatherGroup {
    even: [Slot; 2],
    odd: [Slot; 2],
}

impl GatherGroup {
    const EMPTY: GatherGroup = GatherGroup {
        even: [Slot::EMPTY; 2],
        odd: [Slot::EMPTY; 2],
    };

    /// The k = 0, 2 members.
    #[inline(always)]
    pub(crate) fn even(&self) -> Half {
        Half::of(self.even)
    }

    /// The k = 1, 3 members.
    #[inline(always)]
    pub(crate) fn odd(&self) -> Half {
        Half::of(self.odd)
    }
}

/// Puts `side` in the first free slot of `half`.
fn push_side(half: &mut [Slot; 2], side: Side) {
    let slot = half
        .iter_mut()
        .find(|s| **s == Slot::EMPTY)
        .expect("at most two pairs of one particle share an offset up to a half turn");
    *slot = Slot::new(side);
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

/// Every real particle's gather groups, stored one after the other (16 bytes a group, no
/// allocation per particle).
#[derive(Debug, Clone, Default)]
pub(crate) struct GatherPlan {
    groups: Vec<GatherGroup>,
    /// Real particle i's groups are `groups[starts[i]..starts[i + 1]]`.
    starts: Vec<usize>,
}

impl GatherPlan {
    /// Real particle `i`'s groups, in the gather's order.
    #[inline(always)]
    pub(crate) fn of(&self, i: usize) -> &[GatherGroup] {
        &self.groups[self.starts[i]..self.starts[i + 1]]
    }
}

/// The gather plan of every real particle: its sides (its pairs, in increasing pair
/// index) sorted stably by (d₀, k), then grouped by d₀. The sides are first laid out per
/// particle in one array (a transpose of the pairs, 4 bytes a side), so that the plan is
/// built with no per-particle allocation.
pub(crate) fn gather_plan<T: Real>(cloud: &PlanarCloud<T>, pairs: &[PlanarPair<T>]) -> GatherPlan {
    let n = cloud.real_len();
    assert!(
        pairs.len() < (LEFT_BIT - 1) as usize,
        "pair indices fit 31 bits (checked by the operator)"
    );
    // Counting sort of the sides by particle, each particle's in increasing pair index.
    let mut starts = vec![0usize; n + 1];
    for p in pairs {
        starts[p.left + 1] += 1;
        if cloud.is_real(p.right) {
            starts[p.right + 1] += 1;
        }
    }
    for i in 0..n {
        starts[i + 1] += starts[i];
    }
    let mut fill = starts.clone();
    let mut sides = vec![Slot::EMPTY; starts[n]];
    for (k, p) in pairs.iter().enumerate() {
        let k = k as u32;
        sides[fill[p.left]] = Slot::new((k, true));
        fill[p.left] += 1;
        if cloud.is_real(p.right) {
            sides[fill[p.right]] = Slot::new((k, false));
            fill[p.right] += 1;
        }
    }
    drop(fill);
    let mut groups = Vec::with_capacity(starts[n] / 2);
    let mut group_starts = Vec::with_capacity(n + 1);
    let mut list: Vec<([T; 2], usize, Side)> = Vec::new();
    for i in 0..n {
        group_starts.push(groups.len());
        list.clear();
        list.extend(sides[starts[i]..starts[i + 1]].iter().map(|slot| {
            let (k, left) = slot.side(); // every slot filled above
            let offset = &pairs[k as usize].offset;
            // Seen from R the offset is −d: the same d₀, two quarter turns further.
            let (d0, turn) = if left {
                quarter_turn_class(offset)
            } else {
                quarter_turn_class(&(-offset.clone()))
            };
            (d0, turn, (k, left))
        }));
        sort_sides(&mut list);
        for (index, (d0, turn, side)) in list.iter().enumerate() {
            if index == 0 || list[index - 1].0 != *d0 {
                groups.push(GatherGroup::EMPTY);
            }
            let group = groups.last_mut().expect("pushed above");
            if turn % 2 == 0 {
                push_side(&mut group.even, *side);
            } else {
                push_side(&mut group.odd, *side);
            }
        }
    }
    group_starts.push(groups.len());
    groups.shrink_to_fit();
    GatherPlan {
        groups,
        starts: group_starts,
    }
}

/// A particle's sides, listed in increasing pair index, sorted by (d₀, quarter turn),
/// stably: equal keys keep the pair order.
fn sort_sides<T: Real>(list: &mut [([T; 2], usize, Side)]) {
    if T::CLONE_IS_CHEAP && T::precision() <= f64::MANTISSA_DIGITS {
        // A primitive float of at most f64's precision: `as_f64` is exact for every value
        // (an MPFR value of 53 bits may lie outside f64's exponents), so integer keys give the
        // same order, the pair index breaking ties as the stable sort kept them: a fraction
        // of the comparator's cost, and a 10⁶-particle plan sorts 2·10⁷ sides.
        list.sort_unstable_by_key(|(d0, turn, (k, _))| {
            (ordered(d0[0].as_f64()), ordered(d0[1].as_f64()), *turn, *k)
        });
    } else {
        list.sort_by(side_order);
    }
}

/// The plan's order of two sides: d₀ by components, then the quarter turn.
fn side_order<T: Real>(
    a: &([T; 2], usize, Side),
    b: &([T; 2], usize, Side),
) -> core::cmp::Ordering {
    (a.0[0].partial_cmp(&b.0[0]))
        .unwrap_or(core::cmp::Ordering::Equal)
        .then(
            a.0[1]
                .partial_cmp(&b.0[1])
                .unwrap_or(core::cmp::Ordering::Equal),
        )
        .then(a.1.cmp(&b.1))
}

/// A key whose unsigned order is the order of finite (and infinite) f64 values, −0 and +0
/// the same key (they compare equal).
fn ordered(x: f64) -> u64 {
    let bits = (x + 0.0).to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

/// A particle's sides in its plan's order.
pub(crate) fn plan_sides(plan: &[GatherGroup]) -> impl Iterator<Item = (usize, bool)> + '_ {
    plan.iter().flat_map(|g| {
        (g.even().sides().into_iter().chain(g.odd().sides()))
            .filter_map(|side| side.map(|(k, left)| (k as usize, left)))
    })
}

/// The one grouping every gather uses: `total` plus, group after group, (Σ even) + (Σ odd)
/// of `value` over the plan's sides (an empty half adds nothing), each sum made by `add`.
/// The values are taken in [`plan_sides`]' order.
#[inline(always)]
fn fold_groups<X>(
    plan: &[GatherGroup],
    mut total: X,
    mut value: impl FnMut(Side) -> X,
    add: impl Fn(X, X) -> X,
) -> X {
    for g in plan {
        let even = g.even().sum(&mut value, &add);
        let group = match (even, g.odd().sum(&mut value, &add)) {
            (Some(a), Some(b)) => add(a, b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => continue,
        };
        total = add(total, group);
    }
    total
}

/// The sum over a particle's plan of one value per side, in the plan's order and grouping.
pub(crate) fn gather_sum<T: Real>(plan: &[GatherGroup], value: impl Fn(Side) -> T) -> T {
    fold_groups(plan, T::zero(), value, |a, b| a + b)
}

/// [`gather_sum`] of `K` values per side at once, lane by lane (the same sums, in one pass
/// over the plan); `value` also gets the side's position in [`plan_sides`]' order.
pub(crate) fn gather_sums<T: Real, const K: usize>(
    plan: &[GatherGroup],
    value: impl Fn(usize, Side) -> [T; K],
) -> [T; K] {
    let mut position = 0;
    let next = |side: Side| {
        position += 1;
        value(position - 1, side)
    };
    let add = |mut a: [T; K], b: [T; K]| {
        for (a, b) in a.iter_mut().zip(&b) {
            *a += b;
        }
        a
    };
    fold_groups(plan, core::array::from_fn(|_| T::zero()), next, add)
}

/// The plane's sweep: each real particle's pairs in quarter-turn groups (see the module
/// documentation).
#[derive(Debug, Clone)]
pub struct GroupedSweep {
    /// For each real particle, its pairs grouped and ordered for the gather.
    plan: GatherPlan,
    /// For a scheme that reads neighbours: whether each real particle is strictly
    /// surrounded by its neighbours (empty otherwise).
    surrounded: Vec<bool>,
    /// Real particle i's pairs lie in `first_pair[i]..end_pair[i]` (`usize::MAX..0` if it
    /// has none): the pairs to have computed before its gather.
    first_pair: Vec<usize>,
    end_pair: Vec<usize>,
    /// The terms ring's length, a power of two: enough for every particle's pairs to be in
    /// it when the pairs are computed in order up to the particle's last
    /// ([`ring_length`]).
    pub(crate) ring: usize,
}

/// Each real particle's range of pair indices over its plan (`usize::MAX..0` if empty).
fn pair_ranges(plan: &GatherPlan, real: usize) -> (Vec<usize>, Vec<usize>) {
    (0..real)
        .map(|i| {
            plan_sides(plan.of(i)).fold((usize::MAX, 0), |(first, end), (k, _)| {
                (first.min(k), end.max(k + 1))
            })
        })
        .unzip()
}

/// The shortest power-of-two ring that holds every particle's pairs when the pairs are
/// computed in increasing index up to each particle's last, particle after particle, from
/// any particle on: max_i (E_i − first_i), E_i the largest end of the particles up to i
/// (a task starting later has computed no further, so needs no more). The pairs of a
/// lattice or cloud sorted by L lie within about 2κℓ/Δx rows of pairs, so the ring is a
/// few rows' terms, not all of them.
fn ring_length(first_pair: &[usize], end_pair: &[usize]) -> usize {
    let mut computed = 0;
    let mut needed = 1;
    for (&first, &end) in first_pair.iter().zip(end_pair) {
        computed = computed.max(end);
        if first < end {
            needed = needed.max(computed - first);
        }
    }
    needed.next_power_of_two()
}

impl GroupedSweep {
    /// The gather plan of real particle `i`.
    pub(crate) fn plan(&self, i: usize) -> &[GatherGroup] {
        self.plan.of(i)
    }

    /// Whether real particle `i` is strictly surrounded (see [`PlaneAround::surrounded`]).
    pub(crate) fn surrounded(&self, i: usize) -> bool {
        self.surrounded.get(i).copied().unwrap_or(false)
    }
}

/// Real particle `i`'s offsets x_j − x_i over its pairs (minimum image), in its plan's order.
pub(crate) fn offsets_around<T: Real>(
    plan: &[GatherGroup],
    pairs: &[PlanarPair<T>],
) -> Vec<Vector2<T>> {
    plan_sides(plan)
        .map(|(k, left)| {
            let d = &pairs[k].offset;
            if left {
                d.clone()
            } else {
                Vector2::new(-d.x.clone(), -d.y.clone())
            }
        })
        .collect()
}

/// The gather's temporaries of one task: the sums, two half-group sums, the rates, the
/// scheme's temporaries.
#[derive(Debug, Clone)]
struct GatherWork<T: Real, S: PairScheme<T, Plane>> {
    sums: S::Sums,
    halves: [S::Sums; 2],
    rates: ParticleRates<T, Plane>,
    scratch: S::Scratch,
    zero: T,
}

/// One task's part of an evaluation: a ring of pair terms (a pair's terms live from its
/// computation to the gather of its second particle, never in a buffer of every pair's:
/// they stay in cache), the pair loop's and the gather's temporaries, and the largest
/// pair speed it met.
#[derive(Debug, Clone)]
struct SweepTask<T: Real, S: PairScheme<T, Plane>> {
    ring: Vec<S::Terms>,
    scratch: S::Scratch,
    gather: GatherWork<T, S>,
    fastest: T,
}

/// The plane sweep's storage: every node, and each task's ring and temporaries (one task
/// per thread of the pool the workspace was made in; an evaluation uses no more tasks).
/// The pairs' wave speeds are not kept: each task keeps its running maximum (a maximum is
/// exact in any order).
#[derive(Debug, Clone)]
pub struct GroupedWork<T: Real, S: PairScheme<T, Plane>> {
    nodes: Vec<S::Node>,
    tasks: Vec<SweepTask<T, S>>,
    scratch: S::Scratch,
    zero: T,
}

/// Storage and results of [`PairOperator::evaluate`] in the plane.
pub type GroupedEvaluation<T, S> = Evaluation<T, 2, GroupedWork<T, S>>;

impl<T: Real, W> Evaluation<T, 2, W> {
    /// d(q_x)_i/dt.
    pub fn dqx(&self) -> &[T] {
        &self.dq[0]
    }
    /// d(q_y)_i/dt.
    pub fn dqy(&self) -> &[T] {
        &self.dq[1]
    }
}

fn gather_work<T: Real, S: PairScheme<T, Plane>>(scheme: &S) -> GatherWork<T, S> {
    GatherWork {
        sums: S::Sums::zeroed(),
        halves: [S::Sums::zeroed(), S::Sums::zeroed()],
        rates: ParticleRates::zero(),
        scratch: scheme.scratch(),
        zero: T::zero(),
    }
}

impl<T: Real> Sweep<T, Plane> for GroupedSweep {
    type Workspace<S: PairScheme<T, Plane>> = GroupedEvaluation<T, S>;

    fn new(cloud: &PlanarCloud<T>, pairs: &[PlanarPair<T>], halo: usize) -> Self {
        let plan = gather_plan(cloud, pairs);
        let surrounded = if halo > 0 {
            (0..cloud.real_len())
                .map(|i| strictly_surrounded(&offsets_around(plan.of(i), pairs)))
                .collect()
        } else {
            Vec::new()
        };
        let (first_pair, end_pair) = pair_ranges(&plan, cloud.real_len());
        let ring = ring_length(&first_pair, &end_pair);
        Self {
            plan,
            surrounded,
            first_pair,
            end_pair,
            ring,
        }
    }

    fn workspace<S: PairScheme<T, Plane>>(
        op: &PairOperator<T, Plane, S>,
        record: bool,
    ) -> GroupedEvaluation<T, S> {
        let n = op.cloud.len();
        let task = || SweepTask {
            ring: vec![op.scheme.terms(); op.sweep.ring],
            scratch: op.scheme.scratch(),
            gather: gather_work(&op.scheme),
            fastest: T::zero(),
        };
        let work = GroupedWork {
            nodes: vec![op.scheme.node(); n],
            tasks: (0..rayon::current_num_threads().max(1))
                .map(|_| task())
                .collect(),
            scratch: op.scheme.scratch(),
            zero: T::zero(),
        };
        Evaluation::new(n, record, work)
    }

    fn evaluate<S: PairScheme<T, Plane>>(
        op: &PairOperator<T, Plane, S>,
        (h, q, z): Inputs<'_, T, Plane>,
        eval: &mut GroupedEvaluation<T, S>,
    ) {
        let n = op.cloud.len();
        assert!(
            h.len() == n && q.iter().all(|q| q.len() == n) && z.len() == n,
            "state length != cloud length"
        );
        assert!(
            eval.work.nodes.len() == n
                && eval
                    .work
                    .tasks
                    .iter()
                    .all(|t| t.ring.len() == op.sweep.ring),
            "evaluation made for another operator"
        );
        let parallel = op.parallel_from.is_some_and(|min| op.links.len() >= min)
            && rayon::current_num_threads() > 1
            && eval.work.tasks.len() > 1;
        let (scheme, constants) = (&op.scheme, &op.constants);
        let positions = op.cloud.positions();
        let input = |i: usize| NodeInput {
            depth: &h[i],
            discharge: [&q[0][i], &q[1][i]],
            bottom: &z[i],
            position: &positions[i],
        };
        let Evaluation {
            dh,
            dq: [dqx, dqy],
            record,
            max_speed,
            work:
                GroupedWork {
                    nodes,
                    tasks,
                    scratch,
                    zero,
                },
        } = eval;
        let real = op.cloud.real_len();
        let around = PlaneAround {
            cloud: &op.cloud,
            pairs: &op.pairs,
            sweep: &op.sweep,
        };
        let keep = record.is_some();
        if parallel {
            (nodes.par_iter_mut().enumerate()).for_each_init(
                || scheme.scratch(),
                |scratch, (i, node)| scheme.prepare(constants, node, input(i), scratch),
            );
        } else {
            for (i, node) in nodes.iter_mut().enumerate() {
                scheme.prepare(constants, node, input(i), scratch);
            }
        }
        if S::HALO > 0 {
            scheme.complete(nodes, around);
        }
        let nodes = &*nodes;
        // Runs of consecutive particles, one per task (one run when serial); a run
        // recomputes the pairs it shares with the run before it, so every run gives its
        // particles the same terms, and the same bits, whatever the runs are.
        let runs = if parallel { tasks.len() } else { 1 };
        let run = real.div_ceil(runs).max(1);
        let mut records: Vec<Option<&mut [T]>> = match record.as_mut() {
            Some(r) => r[..real].chunks_mut(run).map(Some).collect(),
            None => (0..real.div_ceil(run)).map(|_| None).collect(),
        };
        let chunks = (dh[..real].chunks_mut(run))
            .zip(dqx[..real].chunks_mut(run))
            .zip(dqy[..real].chunks_mut(run))
            .zip(records.iter_mut())
            .zip(tasks.iter_mut())
            .enumerate();
        let stream_run = |(c, ((((dh, dqx), dqy), record), task)): (usize, _)| {
            let outputs = (dh, dqx, dqy, record);
            stream(op, nodes, c * run, outputs, task, keep);
        };
        if parallel {
            chunks
                .collect::<Vec<_>>()
                .into_par_iter()
                .for_each(stream_run);
        } else {
            chunks.for_each(stream_run);
        }
        // max is exact: any order gives the same value.
        max_speed.clone_from(zero);
        for task in &tasks[..real.div_ceil(run).min(tasks.len())] {
            keep_faster(max_speed, &task.fastest);
        }
    }
}

/// The pairs and gathers of one run of particles from `first`: each particle's pairs
/// computed in increasing index into the task's ring up to its last (from the run's
/// first particle's first pair), then its gather, then its rates. Where a clone is cheap
/// (f64), the pair loop's temporaries and running maximum are copied into locals first,
/// so that the compiler keeps them in registers instead of storing every flux temporary
/// to the task's memory and reloading it.
#[allow(clippy::type_complexity)]
fn stream<T: Real, S: PairScheme<T, Plane>>(
    op: &PairOperator<T, Plane, S>,
    nodes: &[S::Node],
    first: usize,
    outputs: (&mut [T], &mut [T], &mut [T], &mut Option<&mut [T]>),
    task: &mut SweepTask<T, S>,
    keep: bool,
) {
    let SweepTask {
        ring,
        scratch,
        gather,
        fastest,
    } = task;
    fastest.clone_from(&gather.zero);
    if T::CLONE_IS_CHEAP {
        let (mut scratch, mut fast) = (scratch.clone(), fastest.clone());
        let temporaries = (&mut ring[..], &mut scratch, gather);
        if op.counted.is_some() {
            stream_with::<T, S, true>(op, nodes, first, outputs, temporaries, &mut fast, keep);
        } else {
            stream_with::<T, S, false>(op, nodes, first, outputs, temporaries, &mut fast, keep);
        }
        fastest.clone_from(&fast);
    } else {
        let temporaries = (&mut ring[..], scratch, gather);
        if op.counted.is_some() {
            stream_with::<T, S, true>(op, nodes, first, outputs, temporaries, fastest, keep);
        } else {
            stream_with::<T, S, false>(op, nodes, first, outputs, temporaries, fastest, keep);
        }
    }
}

/// [`stream`]'s loop, with the temporaries where the caller put them; `COUNTED`: only the
/// pairs the operator marks count in the max speed (a part of a shared run).
#[allow(clippy::type_complexity)]
#[inline(always)]
fn stream_with<T: Real, S: PairScheme<T, Plane>, const COUNTED: bool>(
    op: &PairOperator<T, Plane, S>,
    nodes: &[S::Node],
    first: usize,
    (dh, dqx, dqy, record): (&mut [T], &mut [T], &mut [T], &mut Option<&mut [T]>),
    (ring, scratch, gather): (&mut [S::Terms], &mut S::Scratch, &mut GatherWork<T, S>),
    fastest: &mut T,
    keep: bool,
) {
    let (scheme, constants, sweep) = (&op.scheme, &op.constants, &op.sweep);
    let counted = op.counted.as_deref().unwrap_or(&[]);
    let mask = ring.len() - 1;
    let particles = first..first + dh.len();
    let mut next = (sweep.first_pair[particles.clone()].iter().copied())
        .min()
        .unwrap_or(usize::MAX);
    let outputs = (dh.iter_mut()).zip(dqx.iter_mut()).zip(dqy.iter_mut());
    for (offset, ((dh, dqx), dqy)) in outputs.enumerate() {
        let i = first + offset;
        let end = sweep.end_pair[i];
        while next < end {
            let link = &op.links[next];
            let (l, r) = (link.left as usize, link.right as usize);
            let terms = &mut ring[next & mask];
            let speed = scheme.pair(constants, link, (&nodes[l], &nodes[r]), scratch, terms);
            if !COUNTED || counted[next] {
                keep_faster(fastest, speed);
            }
            next += 1;
        }
        gather_particle(op, i, (nodes, ring, mask), gather, keep);
        let record = record.as_mut().map(|r| &mut r[offset]);
        store_rates(&mut gather.rates, (dh, dqx, dqy), record);
    }
}

/// `fastest` ← `speed` where `speed` > `fastest`: from 0, the maximum of the pairs' speeds,
/// the same value in any order and grouping (speeds are ≥ 0, and a NaN is never kept).
#[inline(always)]
fn keep_faster<T: Real>(fastest: &mut T, speed: &T) {
    if *speed > *fastest {
        fastest.clone_from(speed);
    }
}

/// Moves a particle's finished rates into the outputs ([`put_rate`]).
fn store_rates<T: Real>(
    rates: &mut ParticleRates<T, Plane>,
    (dh, dqx, dqy): (&mut T, &mut T, &mut T),
    record: Option<&mut T>,
) {
    put_rate(dh, &mut rates.dh);
    let [rx, ry] = &mut rates.dq;
    put_rate(dqx, rx);
    put_rate(dqy, ry);
    if let Some(record) = record {
        put_rate(record, &mut rates.record);
    }
}

/// Real particle `i`'s sums from its pairs' terms in its plan's order, then its rates into
/// `work.rates`: by value where a clone is cheap (f64: the compiler keeps the terms in
/// registers), by reference otherwise (MPFR: nothing cloned). The same bits either way.
fn gather_particle<T: Real, S: PairScheme<T, Plane>>(
    op: &PairOperator<T, Plane, S>,
    i: usize,
    (nodes, ring, mask): (&[S::Node], &[S::Terms], usize),
    work: &mut GatherWork<T, S>,
    record: bool,
) {
    let scheme = &op.scheme;
    let plan = op.sweep.plan(i);
    let share = |(k, left): Side| scheme.share(&ring[k as usize & mask], left);
    let GatherWork {
        sums,
        halves: [even, odd],
        rates,
        scratch,
        zero,
    } = work;
    if T::CLONE_IS_CHEAP {
        let add = |mut a: S::Sums, b: S::Sums| {
            a.add(&b);
            a
        };
        let values = |side| S::Sums::values(&share(side));
        *sums = fold_groups(plan, S::Sums::zeroed(), values, add);
    } else {
        sums.reset(zero);
        for g in plan {
            let shares = |half: &[Option<Side>; 2]| half.map(|side| side.map(share));
            let (even_shares, odd_shares) = (shares(&g.even().sides()), shares(&g.odd().sides()));
            sums.add_group_by_reference(
                [&mut *even, &mut *odd],
                [even_shares[0].as_ref(), even_shares[1].as_ref()],
                [odd_shares[0].as_ref(), odd_shares[1].as_ref()],
            );
        }
    }
    let volume = Volume {
        volume: &op.cloud.volumes()[i],
        inverse: &op.inverse_volumes[i],
    };
    let particle = Particle {
        node: &nodes[i],
        sums,
        volume,
        record,
    };
    scheme.finish(&op.constants, particle, scratch, rates);
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]
        /// The f64 path's integer keys sort a particle's sides as the stable comparator sort
        /// does: ties (repeated values, −0 against +0) in pair order.
        #[test]
        fn keyed_sides_sort_as_the_stable_comparator(
            raw in proptest::collection::vec((0usize..4, 0usize..4, 0usize..4, any::<bool>()), 0..40)
        ) {
            // Few distinct values, so that keys tie often; ±0 among them.
            let values = [-0.0, 0.0, 0.25, 1.5];
            let list: Vec<([f64; 2], usize, Side)> = (raw.iter().enumerate())
                .map(|(k, &(a, b, turn, left))| ([values[a], values[b]], turn, (k as u32, left)))
                .collect();
            let mut stable = list.clone();
            stable.sort_by(side_order);
            let mut keyed = list;
            sort_sides(&mut keyed);
            let bits = |l: &[([f64; 2], usize, Side)]| -> Vec<(u64, u64, usize, Side)> {
                l.iter().map(|(d, t, s)| (d[0].to_bits(), d[1].to_bits(), *t, *s)).collect()
            };
            prop_assert_eq!(bits(&keyed), bits(&stable));
        }
    }

    #[test]
    fn ordered_keys_follow_the_values() {
        let increasing = [
            f64::NEG_INFINITY,
            -1e300,
            -1.0,
            -1e-300,
            0.0,
            1e-300,
            1.0,
            1e300,
            f64::INFINITY,
        ];
        for pair in increasing.windows(2) {
            assert!(
                ordered(pair[0]) < ordered(pair[1]),
                "{} {}",
                pair[0],
                pair[1]
            );
        }
        assert_eq!(ordered(-0.0), ordered(0.0));
    }
}
