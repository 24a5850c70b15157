//! The line's sweep: blocks of consecutive real particles, each pair's terms added to both
//! its particles as the pairs are met (every particle adds its pairs in increasing pair
//! order), in tasks of blocks on rayon's pool with the same bits for any number of threads.

use super::{put_rate, Evaluation, Inputs, Sweep};
use crate::scheme::{Accumulators, NodeInput, Particle, ParticleRates, Volume};
use crate::space::Line;
use crate::{Cloud, Pair, PairOperator, PairScheme};
use core::ops::Range;
use wbsph_real::Real;

/// Real particles per [`Block`] unless chosen: a block's nodes and sums (about 100 bytes a
/// particle in f64) stay in the core's L2 cache while its passes run.
pub(crate) const BLOCK_PARTICLES: usize = 2048;

/// Tasks per thread of a parallel evaluation: a thread slowed by the machine's other load
/// is helped by the others (work stealing), while few stores are touched.
const TASKS_PER_THREAD: usize = 2;

/// A pair as the line's loop reads it: 32-bit indices (16 bytes with an f64 weight, not
/// 24: the pairs are streamed from memory every evaluation).
#[derive(Debug, Clone, PartialEq)]
pub struct Link<T> {
    /// L.
    pub left: u32,
    /// R.
    pub right: u32,
    /// a_LR.
    pub weight: T,
}

/// A run of consecutive real particles evaluated together (serially, or within one task of
/// a parallel evaluation), with what their evaluation reads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Block {
    /// Its real particles: the sweep's `block_size` of them, from the first (the last block
    /// may have fewer).
    particles: Range<usize>,
    /// The pair indices from the first to the last pair incident to one of its particles.
    pairs: Range<usize>,
    /// The cloud indices of its particles, of both ends of those pairs, and of the scheme's
    /// halo around them.
    span: Range<usize>,
}

/// The blocks of a line cloud's pairs (see the module documentation).
#[derive(Debug, Clone)]
pub struct LineSweep {
    blocks: Vec<Block>,
    block_size: usize,
    halo: usize,
    /// The first and last pair of every cloud index (`usize::MAX` and 0 if it has none).
    first_pair: Vec<usize>,
    last_pair: Vec<usize>,
    /// (left, right) of every pair.
    ends: Vec<(usize, usize)>,
    /// Cloud particles and real particles.
    len: usize,
    real: Range<usize>,
}

impl LineSweep {
    /// The most particles a block's evaluation touches (its span): what a store holds.
    fn largest_span(&self) -> usize {
        self.blocks.iter().map(|b| b.span.len()).max().unwrap_or(0)
    }

    /// Splits the real particles into blocks of `size` (at least 1).
    pub(crate) fn set_block_size(&mut self, size: usize) {
        self.block_size = size.max(1);
        self.blocks = self.blocks_of(self.block_size);
    }

    /// The blocks of `size` real particles.
    fn blocks_of(&self, size: usize) -> Vec<Block> {
        let real = self.real.clone();
        real.clone()
            .step_by(size)
            .map(|start| {
                let particles = start..start.saturating_add(size).min(real.end);
                let first = particles.clone().map(|i| self.first_pair[i]).min();
                let last = particles.clone().map(|i| self.last_pair[i]).max();
                let (first, last) = (first.unwrap_or(0), last.unwrap_or(0));
                let pairs = if first <= last { first..last + 1 } else { 0..0 };
                let touched = &self.ends[pairs.clone()];
                let low = touched.iter().map(|p| p.0.min(p.1)).min();
                let high = touched.iter().map(|p| p.0.max(p.1)).max();
                let span_start = low.map_or(particles.start, |l| l.min(particles.start));
                let span_end = high.map_or(particles.end, |h| (h + 1).max(particles.end));
                Block {
                    pairs,
                    span: span_start.saturating_sub(self.halo)
                        ..(span_end + self.halo).min(self.len),
                    particles,
                }
            })
            .collect()
    }

    /// Tasks of a parallel evaluation on rayon's current pool: two per thread, never more
    /// than the blocks.
    fn tasks_wanted(&self) -> usize {
        (TASKS_PER_THREAD * rayon::current_num_threads()).min(self.blocks.len())
    }
}

/// The storage a [`Block`] is evaluated in: its nodes and sums (indexed from the block's
/// span start; room for the largest span), the pair loop's temporaries and the largest wave
/// speed of the pairs it saw. One store serves every block of a task in turn, so that an
/// evaluation touches as many stores as it runs tasks: with a store per block, the nodes
/// and sums of all blocks (about 100 bytes a particle in f64) were streamed through the
/// caches every evaluation.
#[derive(Debug, Clone)]
struct BlockStore<T: Real, S: PairScheme<T, Line>> {
    nodes: Vec<S::Node>,
    sums: Vec<S::Sums>,
    /// Reused so that an MPFR evaluation allocates nothing. A block evaluation borrows them
    /// as a local (moved out and back, no allocation), so that in f64 they stay in
    /// registers: as fields of the workspace every temporary (the wave speed maximum too)
    /// was stored to memory and reloaded, across failed store forwarding for some.
    local: Option<Local<T, S>>,
    /// The largest wave speed of the blocks evaluated since the task began.
    max_speed: T,
}

/// A block evaluation's temporaries.
#[derive(Debug, Clone)]
struct Local<T: Real, S: PairScheme<T, Line>> {
    terms: S::Terms,
    scratch: S::Scratch,
    rates: ParticleRates<T, Line>,
    max_speed: T,
}

/// The line sweep's storage: one `BlockStore` per task (a task uses one for all its
/// blocks): one for a serial operator, two per thread of the pool the workspace was made in
/// for a parallel one; and a zero made on the calling thread.
#[derive(Debug, Clone)]
pub struct LineWork<T: Real, S: PairScheme<T, Line>> {
    stores: Vec<BlockStore<T, S>>,
    zero: T,
}

/// Storage and results of [`PairOperator::evaluate`] on the line.
pub type LineEvaluation<T, S> = Evaluation<T, 1, LineWork<T, S>>;

/// dh/dt, dq/dt and the record (if kept) of consecutive real particles.
type Outputs<'a, T> = (&'a mut [T], &'a mut [T], Option<&'a mut [T]>);

impl<T: Real> Sweep<T, Line> for LineSweep {
    type Workspace<S: PairScheme<T, Line>> = LineEvaluation<T, S>;

    fn new(cloud: &Cloud<T>, pairs: &[Pair<T>], halo: usize) -> Self {
        let mut first_pair = vec![usize::MAX; cloud.len()];
        let mut last_pair = vec![0; cloud.len()];
        for (k, p) in pairs.iter().enumerate() {
            for i in [p.left, p.right] {
                first_pair[i] = first_pair[i].min(k);
                last_pair[i] = last_pair[i].max(k);
            }
        }
        let mut sweep = Self {
            blocks: Vec::new(),
            block_size: BLOCK_PARTICLES,
            halo,
            first_pair,
            last_pair,
            ends: pairs.iter().map(|p| (p.left, p.right)).collect(),
            len: cloud.len(),
            real: cloud.real(),
        };
        sweep.set_block_size(BLOCK_PARTICLES);
        sweep
    }

    fn workspace<S: PairScheme<T, Line>>(
        op: &PairOperator<T, Line, S>,
        record: bool,
    ) -> LineEvaluation<T, S> {
        let sweep = &op.sweep;
        // Room for parallel tasks only where the evaluation can run in parallel (this also
        // leaves rayon's global pool unstarted for a small serial operator).
        let stores = match op.parallel_from {
            Some(min) if op.links.len() >= min => sweep.tasks_wanted(),
            _ => 1,
        };
        let largest_span = sweep.largest_span();
        let len = op.cloud.len();
        let zero = T::zero();
        let store = || BlockStore {
            nodes: vec![op.scheme.node(); largest_span],
            sums: vec![S::Sums::zeroed(); largest_span],
            local: Some(Local {
                terms: op.scheme.terms(),
                scratch: op.scheme.scratch(),
                rates: ParticleRates::zero(),
                max_speed: zero.clone(),
            }),
            max_speed: zero.clone(),
        };
        let work = LineWork {
            stores: (0..stores.max(1)).map(|_| store()).collect(),
            zero,
        };
        Evaluation::new(len, record, work)
    }

    fn evaluate<S: PairScheme<T, Line>>(
        op: &PairOperator<T, Line, S>,
        (h, [q], z): Inputs<'_, T, Line>,
        eval: &mut LineEvaluation<T, S>,
    ) {
        let sweep = &op.sweep;
        let n = op.cloud.len();
        assert!(
            h.len() == n && q.len() == n && z.len() == n,
            "state length != cloud length"
        );
        let parallel = op.parallel_from.is_some_and(|min| op.links.len() >= min)
            && rayon::current_num_threads() > 1;
        // Tasks of consecutive blocks, each evaluated in one store.
        let tasks = if parallel {
            sweep.tasks_wanted().min(eval.work.stores.len())
        } else {
            1
        };
        let largest_span = sweep.largest_span();
        let fits = eval
            .work
            .stores
            .iter()
            .all(|s| s.nodes.len() >= largest_span);
        assert!(
            eval.dh.len() == n && fits,
            "evaluation made for another cloud or block size"
        );
        let Evaluation {
            dh,
            dq: [dq],
            record,
            max_speed,
            work: LineWork { stores, zero },
        } = eval;
        // Ghost entries of the outputs stay 0 from the workspace's creation: blocks cover
        // the real particles, in order.
        let real = op.cloud.real();
        let record = record.as_mut().map(|x| &mut x[real.clone()]);
        let outputs = (&mut dh[real.clone()], &mut dq[real], record);
        let used = &mut stores[..tasks];
        let task = Task { op, zero };
        task.evaluate_tasks(&sweep.blocks, used, (h, q, z), outputs);
        // max is exact: the tasks' maxima in any order give the serial loop's.
        max_speed.clone_from(zero);
        for store in used.iter() {
            if store.max_speed > *max_speed {
                max_speed.clone_from(&store.max_speed);
            }
        }
    }
}

/// What every task of one evaluation reads.
struct Task<'a, T: Real, S: PairScheme<T, Line>> {
    op: &'a PairOperator<T, Line, S>,
    zero: &'a T,
}

impl<T: Real, S: PairScheme<T, Line>> Task<'_, T, S> {
    /// Evaluates `blocks` (at least as many as `stores`) in one task per store, of as
    /// equal block counts as can be: halves the stores and the blocks and evaluates the
    /// halves with `rayon::join`, down to one store (no allocation, and a thread that is
    /// done steals the other half's work). The outputs start at the first block's first
    /// particle.
    fn evaluate_tasks(
        &self,
        blocks: &[Block],
        stores: &mut [BlockStore<T, S>],
        inputs: (&[T], &[T], &[T]),
        (dh, dq, record): Outputs<'_, T>,
    ) {
        if let [store] = stores {
            return self.evaluate_task(blocks, store, inputs, (dh, dq, record));
        }
        let left_tasks = stores.len() / 2;
        // ≥ left_tasks blocks on the left, ≥ the rest of the tasks on the right.
        let (left, right) = blocks.split_at(blocks.len() * left_tasks / stores.len());
        let (left_stores, right_stores) = stores.split_at_mut(left_tasks);
        let at = right[0].particles.start - left[0].particles.start;
        let (dh_left, dh_right) = dh.split_at_mut(at);
        let (dq_left, dq_right) = dq.split_at_mut(at);
        let (record_left, record_right) = match record.map(|x| x.split_at_mut(at)) {
            Some((left, right)) => (Some(left), Some(right)),
            None => (None, None),
        };
        rayon::join(
            || {
                let outputs = (dh_left, dq_left, record_left);
                self.evaluate_tasks(left, left_stores, inputs, outputs)
            },
            || {
                let outputs = (dh_right, dq_right, record_right);
                self.evaluate_tasks(right, right_stores, inputs, outputs)
            },
        );
    }

    /// Consecutive blocks in one store, with their outputs (from the first block's first
    /// particle); the store's `max_speed` ends as the largest of their pairs'.
    fn evaluate_task(
        &self,
        blocks: &[Block],
        store: &mut BlockStore<T, S>,
        inputs: (&[T], &[T], &[T]),
        (dh, dq, record): Outputs<'_, T>,
    ) {
        store.max_speed.clone_from(self.zero);
        let size = self.op.sweep.block_size;
        let mut record = record.map(|x| x.chunks_mut(size));
        let outputs = dh.chunks_mut(size).zip(dq.chunks_mut(size));
        for (block, (dh, dq)) in blocks.iter().zip(outputs) {
            let record = record.as_mut().and_then(Iterator::next);
            self.evaluate_block(block, store, inputs, (dh, dq, record));
        }
    }

    /// One block: its nodes, then its pairs in increasing order (each added to the sums of
    /// both its particles), then its particles' rates. A pair or node shared with another
    /// block is computed by both, with the same operations on the same inputs.
    fn evaluate_block(
        &self,
        block: &Block,
        store: &mut BlockStore<T, S>,
        (h, q, z): (&[T], &[T], &[T]),
        (dh, dq, record): Outputs<'_, T>,
    ) {
        let op = self.op;
        let (scheme, constants, zero) = (&op.scheme, &op.constants, self.zero);
        let base = block.span.start;
        let BlockStore {
            nodes,
            sums,
            local,
            max_speed: store_max_speed,
        } = store;
        // Moved out field by field into locals of their own: borrowed through one `&mut`
        // of the whole struct, f64 terms and the running maximum went through the stack
        // every pair (stored, then reloaded by the shares).
        let Local {
            terms: mut own_terms,
            scratch: mut own_scratch,
            rates: mut own_rates,
            max_speed: mut own_max_speed,
        } = local.take().expect("the temporaries are always returned");
        let (terms, scratch, rates, max_speed) = (
            &mut own_terms,
            &mut own_scratch,
            &mut own_rates,
            &mut own_max_speed,
        );
        let span = block.span.clone();
        let (nodes, sums) = (&mut nodes[..span.len()], &mut sums[..span.len()]);
        let positions = &op.cloud.positions()[span.clone()];
        let inputs = (
            &h[span.clone()],
            &q[span.clone()],
            &z[span.clone()],
            positions,
        );
        prepare_nodes::<T, S>(scheme, constants, nodes, inputs, scratch);
        if S::HALO > 0 {
            scheme.complete(nodes, (span.start == 0, span.end == op.cloud.len()));
        }
        for s in sums.iter_mut() {
            s.reset(zero);
        }
        max_speed.clone_from(zero);
        for link in &op.links[block.pairs.clone()] {
            let (left, right) = (link.left as usize - base, link.right as usize - base);
            let speed = scheme.pair(
                constants,
                link,
                (&nodes[left], &nodes[right]),
                scratch,
                terms,
            );
            if *speed > *max_speed {
                max_speed.clone_from(speed);
            }
            // Particles outside the block (and ghosts) are added to as well, cheaper than a
            // test per pair; their sums are never read.
            sums[left].add_share(&scheme.share(terms, true));
            sums[right].add_share(&scheme.share(terms, false));
        }
        if *max_speed > *store_max_speed {
            store_max_speed.clone_from(max_speed);
        }
        let inverse_volumes = &op.inverse_volumes[block.particles.clone()];
        let volumes = &op.cloud.volumes()[block.particles.clone()];
        let first = block.particles.start - base;
        let particles =
            (nodes[first..].iter().zip(&sums[first..])).zip(volumes.iter().zip(inverse_volumes));
        let keep = record.is_some();
        let mut record = record.map(|x| x.iter_mut());
        let outputs = dh.iter_mut().zip(dq.iter_mut());
        for (((node, sums), (volume, inverse)), (dh, dq)) in particles.zip(outputs) {
            let volume = Volume { volume, inverse };
            let particle = Particle {
                node,
                sums,
                volume,
                record: keep,
            };
            scheme.finish(constants, particle, scratch, rates);
            put_rate(dh, &mut rates.dh);
            put_rate(dq, &mut rates.dq[0]);
            if let Some(out) = record.as_mut().and_then(Iterator::next) {
                put_rate(out, &mut rates.record);
            }
        }
        *local = Some(Local {
            terms: own_terms,
            scratch: own_scratch,
            rates: own_rates,
            max_speed: own_max_speed,
        });
    }
}

/// Prepares the nodes of a span from its slices (h, q, Z and positions, of one length). A
/// function of its own, never inlined: its slice arguments are then known not to overlap,
/// which f64 code needs to vectorize the loop (inlined in the block's evaluation it was
/// vectorized or not by the accidents of inlining: the `sph` loop at 200 particles lost 12 %
/// to a scalar one). One call per block.
#[inline(never)]
fn prepare_nodes<T: Real, S: PairScheme<T, Line>>(
    scheme: &S,
    constants: &S::Constants,
    nodes: &mut [S::Node],
    (h, q, z, x): (&[T], &[T], &[T], &[T]),
    scratch: &mut S::Scratch,
) {
    let inputs = h.iter().zip(q).zip(z).zip(x);
    for (node, (((depth, q), bottom), position)) in nodes.iter_mut().zip(inputs) {
        let input = NodeInput {
            depth,
            discharge: [q],
            bottom,
            position,
        };
        scheme.prepare(constants, node, input, scratch);
    }
}
