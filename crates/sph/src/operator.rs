use crate::graph::{Block, PairGraph};
use crate::{build_pairs, Cloud, Pair, Rates, SpatialOperator};
use thiserror::Error;
use wbsph_kernels::Kernel;
use wbsph_real::Real;
use wbsph_riemann::{Flux, FluxScratch, NumericalFlux, State, StateTerms};

/// Why a [`HybridSph`] operator could not be built.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum OperatorError {
    /// ℓ ≤ 0 or not finite.
    #[error("smoothing length ℓ = {0} must be positive and finite")]
    SmoothingLength(String),
    /// g ≤ 0 or not finite.
    #[error("gravity g = {0} must be positive and finite")]
    Gravity(String),
    /// A real particle has no neighbour: it would never evolve.
    #[error("particle {index} at x = {x} has no neighbour within the kernel support {reach}")]
    Isolated {
        /// Index in the cloud.
        index: usize,
        /// Its position.
        x: String,
        /// κℓ.
        reach: String,
    },
    /// A given pair names a particle the cloud does not have.
    #[error("pair {pair} names particle {index}, but the cloud has {len} particles")]
    PairIndex {
        /// Position of the pair in the list given.
        pair: usize,
        /// The index it names.
        index: usize,
        /// The cloud's particles, ghosts included.
        len: usize,
    },
    /// A pair weight a_LR < 0, which an operator that needs a_LR ≥ 0 (positivity) refuses.
    #[error("pair {pair} ({left}, {right}) has the weight a = {weight} < 0; sph-hr and sph-hr2 need a_LR ≥ 0 (a kernel decreasing in |x|, or corrected weights of such a kernel)")]
    NegativeWeight {
        /// Position of the pair in the list.
        pair: usize,
        /// Its left particle.
        left: usize,
        /// Its right particle.
        right: usize,
        /// The weight.
        weight: String,
    },
    /// A pair of a second-order operator names one of the cloud's two outermost particles,
    /// whose slope has no neighbour on one side.
    #[error("pair {pair} ({left}, {right}) reaches the end of the cloud of {len} particles; sph-hr2 needs ghosts one particle past the pairs (their slopes need a neighbour on each side): lay the ghosts over twice the kernel support")]
    GhostsTooShallow {
        /// Position of the pair in the list.
        pair: usize,
        /// Its left particle.
        left: usize,
        /// Its right particle.
        right: usize,
        /// The cloud's particles, ghosts included.
        len: usize,
    },
    /// More particles than the pair loop's 32-bit indices reach.
    #[error("the cloud has {0} particles; a pair operator takes at most 2^32")]
    TooManyParticles(usize),
}

/// The hybrid SPH operator: the right-hand side of the paper's (7) with the source (8) and
/// the corrected (9), for a fixed [`Cloud`], generic over the float `T` and the flux `F`
/// (statically dispatched in the pair loop). See the crate documentation for the formulas.
///
/// The source (8) is evaluated in the algebraically identical form
///
/// g/2 Σ_j a_ij X_ij H_ij Z_ij − g H̄_i X̄_i Σ_j a_ij (Z_ij − Z_i),
///
/// using H_ij (1 − X_ij) = Z_ij (the upwind particle's bottom) and H̄_i (1 − X̃_i) = Z_i. On a
/// flat bottom the X̄_i part is then exactly zero in floating point, whatever X̄_i is. Written
/// as printed, it is a difference of two rounded products times X̄_i; where X is nearly (not
/// exactly) constant on a stencil the denominator of (9) is round-off, X̄_i is huge, and the
/// product is O(1) garbage: a dam break over Z = 1 then reached negative depths in 4 steps.
///
/// ```
/// use wbsph_kernels::CubicSpline;
/// use wbsph_riemann::HllDavis;
/// use wbsph_sph::{Cloud, HybridSph, Particles};
///
/// // A lake at rest over a parabolic bottom, 8 particles, no ghosts: the interior particles
/// // (which have neighbours on both sides) are balanced.
/// let particles = Particles::<f64>::uniform(&0.0, &1.0, 8).unwrap();
/// let cloud = Cloud::without_ghosts(&particles);
/// let op = HybridSph::new(cloud, &CubicSpline, &0.125, HllDavis, 9.81).unwrap();
/// let z: Vec<f64> = particles.positions().iter().map(|x| 0.1 * x * x).collect();
/// let h: Vec<f64> = z.iter().map(|z| 0.5 - z).collect();
/// let mut eval = op.evaluation();
/// op.evaluate(&h, &vec![0.0; 8], &z, &mut eval);
/// // Interior particles: balanced to round-off.
/// assert!(eval.dq()[3].abs() < 1e-13 && eval.dh()[3] == 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct HybridSph<T, F> {
    graph: PairGraph<T>,
    /// Evaluate on rayon's current pool once there are at least this many pairs.
    parallel_from: Option<usize>,
    flux: F,
    gravity: T,
}

/// Per-particle sums of one evaluation, each Σ_j over the particle's pairs with the signed
/// weight a_ij (= +a for the left particle of a pair, −a for the right one).
#[derive(Debug, Clone)]
struct Sums<T> {
    /// Σ a X_ij (Hu)_ij.
    mass_flux: T,
    /// Σ a X_ij (Hu² + gH²/2)_ij.
    momentum_flux: T,
    /// Σ a X_ij²: numerator of (9), up to the factor 2ω_i.
    fraction_squared: T,
    /// Σ a (X_ij − X̃_i): denominator of (9), up to 2ω_i; exactly 0 if X_ij = X̃_i for all j.
    fraction_excess: T,
    /// Σ a X_ij H_ij Z_ij: the centred part of (8).
    source_upwind: T,
    /// Σ a (Z_ij − Z_i): what multiplies X̄_i in (8); exactly 0 on a flat bottom.
    bottom_excess: T,
}

impl<T: Real> Sums<T> {
    /// All zero, built from a zero made on the calling thread.
    fn zero_like(zero: &T) -> Self {
        Self {
            mass_flux: zero.clone(),
            momentum_flux: zero.clone(),
            fraction_squared: zero.clone(),
            fraction_excess: zero.clone(),
            source_upwind: zero.clone(),
            bottom_excess: zero.clone(),
        }
    }

    /// Sets every sum to zero in place.
    fn reset(&mut self, zero: &T) {
        for v in [
            &mut self.mass_flux,
            &mut self.momentum_flux,
            &mut self.fraction_squared,
            &mut self.fraction_excess,
            &mut self.source_upwind,
            &mut self.bottom_excess,
        ] {
            v.clone_from(zero);
        }
    }

    /// Adds one pair's terms, seen from its left (`+a`) or right (`−a`) particle.
    ///
    /// The excess terms a (X_ij − X̃_k) and a (Z_ij − Z_k) go to the downwind particle k
    /// only: at the upwind one they are a (X̃_up − X̃_up) = ±0, and a sum that starts at +0
    /// never becomes −0, so adding them changes no bit. At the downwind one they are
    /// ±a (X̃_R − X̃_L) and ±a (Z_R − Z_L), one product each per pair (negating a product
    /// or a difference is exact). Four MPFR operations a pair fewer, same bits.
    fn add(&mut self, t: &PairTerms<T>, left: bool) {
        if left {
            self.mass_flux += &t.mass;
            self.momentum_flux += &t.momentum;
            self.fraction_squared += &t.fraction_squared;
            self.source_upwind += &t.source_upwind;
        } else {
            self.mass_flux -= &t.mass;
            self.momentum_flux -= &t.momentum;
            self.fraction_squared -= &t.fraction_squared;
            self.source_upwind -= &t.source_upwind;
        }
        // Left downwind: + a (X̃_R − X̃_L); right downwind: − a (X̃_L − X̃_R), the same.
        if left != t.left_upwind {
            self.fraction_excess += &t.fraction_jump;
            self.bottom_excess += &t.bottom_jump;
        }
    }
}

/// What one pair (L, R) adds: computed once per pair, gathered by both particles.
#[derive(Debug, Clone)]
struct PairTerms<T> {
    /// a X_ij (Hu)_ij.
    mass: T,
    /// a X_ij (Hu² + gH²/2)_ij.
    momentum: T,
    /// a X_ij².
    fraction_squared: T,
    /// a X_ij H_ij Z_ij.
    source_upwind: T,
    /// a (X̃_R − X̃_L), a (Z_R − Z_L): the excess terms of the downwind particle.
    fraction_jump: T,
    bottom_jump: T,
    /// Whether L is the upwind particle (X_ij = X̃_L, Z_ij = Z_L).
    left_upwind: bool,
}

impl<T: Real> PairTerms<T> {
    /// All zero, built from a zero made on the calling thread.
    fn zero_like(zero: &T) -> Self {
        Self {
            mass: zero.clone(),
            momentum: zero.clone(),
            fraction_squared: zero.clone(),
            source_upwind: zero.clone(),
            fraction_jump: zero.clone(),
            bottom_jump: zero.clone(),
            left_upwind: true,
        }
    }
}

/// dh/dt, dq/dt and X̄ (if recorded) of consecutive real particles.
type Outputs<'a, T> = (&'a mut [T], &'a mut [T], Option<&'a mut [T]>);

/// Tasks per thread of a parallel evaluation.
const TASKS_PER_THREAD: usize = 2;

/// Constants of an evaluation, made once on the thread that made the workspace.
#[derive(Debug, Clone)]
struct Constants<T> {
    half_g: T,
    zero: T,
}

/// What the pair loop reads of one particle.
#[derive(Debug, Clone)]
struct Node<T> {
    /// V_i = (H_i, u_i, H_i u_i): the flux argument.
    surface: State<T>,
    /// X̃_i = h_i/H_i.
    fraction: T,
    /// √(g H_i) and the momentum flux (Hu)u + gH²/2 of V_i: what the flux needs of a
    /// state besides V_i, once per particle rather than twice per pair.
    terms: StateTerms<T>,
    /// Z_i.
    bottom: T,
}

/// Fills `nodes` from h, q and Z (slices of one length). A function of its own: its slice
/// arguments are known not to overlap, which f64 code needs to vectorize the loop (inlined
/// in the block's evaluation it was vectorized or not by the accidents of inlining).
fn prepare_nodes<T: Real>(
    nodes: &mut [Node<T>],
    (h, q, z): (&[T], &[T], &[T]),
    (g, zero): (&T, &T),
    tmp: &mut T,
) {
    for (node, ((h, q), z)) in nodes.iter_mut().zip(h.iter().zip(q).zip(z)) {
        prepare_node(node, (h, q, z), (g, zero), tmp);
    }
}

/// Fills `node` from h_i, q_i and Z_i: V_i = (H_i, u_i, H_i u_i) with H_i = h_i + Z_i and
/// u_i = q_i/h_i (0 where h_i = 0), X̃_i = h_i/H_i, and V_i's flux terms (`tmp` a
/// temporary).
#[inline(always)]
fn prepare_node<T: Real>(
    node: &mut Node<T>,
    (h, q, z): (&T, &T, &T),
    (g, zero): (&T, &T),
    tmp: &mut T,
) {
    let surface = &mut node.surface;
    surface.h.assign_add(h, z);
    node.fraction.assign_div(h, &surface.h);
    // Divide, then overwrite where dry: f64 code then vectorizes the loop over the nodes (a
    // division under a condition does not), and an MPFR 0/0 at a dry particle is discarded.
    surface.u.assign_div(q, h);
    if !(*h > *zero) {
        surface.u.clone_from(zero);
    }
    surface.q.assign_mul(&surface.h, &surface.u);
    node.terms.compute(surface, g, tmp);
    node.bottom.clone_from(z);
}

/// A block evaluation's temporaries: what the pair loop computes one pair at a time, the
/// largest wave speed so far, and the finish's three.
#[derive(Debug, Clone)]
struct Scratch<T> {
    terms: PairTerms<T>,
    flux: Flux<T>,
    flux_scratch: FluxScratch<T>,
    max_speed: T,
    /// The finish's: its two and X̄_i.
    temporaries: [T; 3],
}

/// The storage a [`Block`] is evaluated in: its nodes and sums (indexed from the block's
/// span start; room for the graph's largest span), its pair loop's temporaries and the
/// largest wave speed of the pairs it saw. One store serves every block of a task in turn,
/// so that an evaluation touches as many stores as it runs tasks: with a store per block,
/// the nodes and sums of all blocks (about 100 bytes a particle in f64) were streamed
/// through the caches every evaluation.
#[derive(Debug, Clone)]
struct BlockStore<T> {
    nodes: Vec<Node<T>>,
    sums: Vec<Sums<T>>,
    /// Reused so that an MPFR evaluation allocates nothing. A block evaluation borrows
    /// them as a local (moved out and back, no allocation), so that in f64 they stay in
    /// registers: as fields of the workspace every temporary (the wave speed maximum too)
    /// was stored to memory and reloaded, across failed store forwarding for some.
    scratch: Option<Scratch<T>>,
    /// The largest wave speed of the blocks evaluated since the task began.
    max_speed: T,
}

impl<T: Real> BlockStore<T> {
    /// Room for blocks whose spans have at most `len` particles.
    fn new(len: usize) -> Self {
        let node = Node {
            surface: State::from_depth_velocity(T::zero(), T::zero()),
            fraction: T::zero(),
            terms: StateTerms::new(),
            bottom: T::zero(),
        };
        let zero = T::zero();
        Self {
            nodes: vec![node; len],
            sums: vec![Sums::zero_like(&zero); len],
            scratch: Some(Scratch {
                terms: PairTerms::zero_like(&zero),
                flux: Flux::zero(),
                flux_scratch: FluxScratch::new(),
                max_speed: zero.clone(),
                temporaries: [zero.clone(), zero.clone(), zero.clone()],
            }),
            max_speed: zero,
        }
    }
}

/// Reusable storage for [`HybridSph::evaluate`] and its results, sized for one cloud. All of
/// it is made with the workspace, on the calling thread (so with its precision, for
/// `MpDyn`): an evaluation, serial or parallel, creates no value.
#[derive(Debug, Clone)]
pub struct Evaluation<T> {
    /// One per task (a task uses one for all its blocks): one for a serial operator, two
    /// per thread of the pool the workspace was made in for a parallel one.
    stores: Vec<BlockStore<T>>,
    constants: Constants<T>,
    dh: Vec<T>,
    dq: Vec<T>,
    /// Recorded only when asked for: writing it cost 2–7 % of a run at 20 000 particles.
    x_bar: Option<Vec<T>>,
    max_speed: T,
}

impl<T: Real> Evaluation<T> {
    /// Storage for a cloud of `len` particles, `stores` tasks (at least 1) and blocks of at
    /// most `largest_span` particles, recording X̄ if `x_bar`.
    fn new(len: usize, (stores, largest_span): (usize, usize), gravity: &T, x_bar: bool) -> Self {
        Self {
            stores: (0..stores.max(1))
                .map(|_| BlockStore::new(largest_span))
                .collect(),
            dh: vec![T::zero(); len],
            dq: vec![T::zero(); len],
            x_bar: x_bar.then(|| vec![T::zero(); len]),
            max_speed: T::zero(),
            constants: Constants {
                half_g: gravity.clone() / T::from_int(2),
                zero: T::zero(),
            },
        }
    }

    /// dh_i/dt for every cloud index (0 at ghosts).
    pub fn dh(&self) -> &[T] {
        &self.dh
    }

    /// dq_i/dt for every cloud index (0 at ghosts).
    pub fn dq(&self) -> &[T] {
        &self.dq
    }

    /// X̄_i of (9) as used (X̃_i where the denominator vanished; 0 at ghosts), for every
    /// cloud index, if this workspace records it
    /// ([`HybridSph::evaluation_with_x_bar`]).
    pub fn x_bar(&self) -> Option<&[T]> {
        self.x_bar.as_deref()
    }

    /// The largest wave speed any pair's flux reported: the CFL speed.
    pub fn max_speed(&self) -> &T {
        &self.max_speed
    }
}

impl<T: Real> Rates<T> for Evaluation<T> {
    fn dh(&self) -> &[T] {
        &self.dh
    }
    fn dq(&self) -> &[T] {
        &self.dq
    }
    fn max_speed(&self) -> &T {
        &self.max_speed
    }
}

impl<T: Real, F: NumericalFlux> SpatialOperator<T> for HybridSph<T, F> {
    type Workspace = Evaluation<T>;
    fn name(&self) -> &'static str {
        "sph"
    }
    fn cloud(&self) -> &Cloud<T> {
        &self.graph.cloud
    }
    fn gravity(&self) -> &T {
        &self.gravity
    }
    fn cfl_length(&self) -> &T {
        &self.graph.cfl_length
    }
    fn workspace(&self) -> Evaluation<T> {
        self.evaluation()
    }
    fn evaluate(&self, h: &[T], q: &[T], z: &[T], workspace: &mut Evaluation<T>) {
        HybridSph::evaluate(self, h, q, z, workspace)
    }
}

impl<T: Real, F: NumericalFlux> HybridSph<T, F> {
    /// Builds the pair list of `cloud` for `kernel` with smoothing length `ell` (W is
    /// evaluated here, once), for the flux `flux` and gravity `gravity`.
    pub fn new<K: Kernel>(
        cloud: Cloud<T>,
        kernel: &K,
        ell: &T,
        flux: F,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        Ok(Self {
            graph: kernel_graph(cloud, kernel, ell, &gravity)?,
            parallel_from: None,
            flux,
            gravity,
        })
    }

    /// The operator on given `pairs` of `cloud` (each with its weight a_LR, e.g. from
    /// [`build_pairs`] then [`correct_weights`](crate::correct_weights)).
    pub fn with_pairs(
        cloud: Cloud<T>,
        pairs: Vec<Pair<T>>,
        flux: F,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        Ok(Self {
            graph: checked_graph(cloud, pairs, &gravity, "the pairs given".to_owned())?,
            parallel_from: None,
            flux,
            gravity,
        })
    }

    /// The particles, ghosts included.
    pub fn cloud(&self) -> &Cloud<T> {
        &self.graph.cloud
    }

    /// The interacting pairs, built once.
    pub fn pairs(&self) -> &[Pair<T>] {
        &self.graph.pairs
    }

    /// The flux.
    pub fn flux(&self) -> &F {
        &self.flux
    }

    /// Gravity g.
    pub fn gravity(&self) -> &T {
        &self.gravity
    }

    /// The CFL length δ = min_i 2ω_i / Σ_j |a_ij| over real particles (Δx on uniform particles
    /// with ℓ = Δx and the cubic spline, where the scheme is a finite-volume scheme): a step
    /// Δt = CFL · δ / max λ keeps the explicit update within the CFL condition.
    pub fn cfl_length(&self) -> &T {
        &self.graph.cfl_length
    }

    /// Storage for [`evaluate`](Self::evaluate), sized for this cloud: the rates and the
    /// CFL speed ([`Evaluation::x_bar`] is `None`).
    ///
    /// A parallel operator's workspace has room for two tasks per thread of rayon's
    /// current pool: make it inside the `pool.install(..)` it will evaluate in. In a pool
    /// of more threads it evaluates in as many tasks as it has room for (the same bits).
    pub fn evaluation(&self) -> Evaluation<T> {
        self.workspace_recording(false)
    }

    /// [`evaluation`](Self::evaluation) that also records X̄_i of (9) at every particle
    /// ([`Evaluation::x_bar`]): for studies of the source's conditioning.
    pub fn evaluation_with_x_bar(&self) -> Evaluation<T> {
        self.workspace_recording(true)
    }

    fn workspace_recording(&self, x_bar: bool) -> Evaluation<T> {
        let stores = match self.parallel_from {
            Some(_) => self.tasks_wanted(),
            None => 1,
        };
        let room = (stores, self.graph.largest_span());
        Evaluation::new(self.graph.cloud.len(), room, &self.gravity, x_bar)
    }

    /// Tasks of a parallel evaluation on rayon's current pool: two per thread, so that a
    /// thread slowed by the machine's other load is helped by the others (work stealing),
    /// while few stores are touched; never more than the blocks.
    fn tasks_wanted(&self) -> usize {
        (TASKS_PER_THREAD * rayon::current_num_threads()).min(self.graph.blocks.len())
    }

    /// Evaluates on rayon's current thread pool once there are at least `min_pairs` pairs
    /// (run inside `pool.install(..)` to choose the threads), in two tasks per thread of
    /// consecutive blocks (see [`with_block_size`](Self::with_block_size)). The results
    /// are the same bits with any number of threads: a block recomputes the few pairs and
    /// nodes it shares with its neighbours, so that every particle adds its pairs in
    /// increasing pair order, as the serial loop does.
    pub fn parallel_above(mut self, min_pairs: usize) -> Self {
        self.parallel_from = Some(min_pairs);
        self
    }

    /// Evaluates in blocks of `particles` consecutive real particles (at least 1; 2048 by
    /// default): the unit of cache locality; a parallel evaluation's tasks are runs of
    /// blocks. The
    /// results are the same bits for any block size: a block recomputes the pairs and nodes
    /// it shares with its neighbours, and every particle adds its pairs in increasing pair
    /// order. (Pairs sorted by their left particle, as [`build_pairs`] makes them, keep a
    /// block's pair range and halo small; any order is right.)
    pub fn with_block_size(mut self, particles: usize) -> Self {
        self.graph.set_block_size(particles);
        self
    }

    /// Evaluates dh/dt and dq/dt at every real particle from depths `h`, discharges `q`
    /// and bottom `z` given at every cloud index (ghost states set by the caller).
    ///
    /// # Panics
    /// If a slice length differs from the cloud's, or `eval` was made for another cloud or
    /// block size.
    pub fn evaluate(&self, h: &[T], q: &[T], z: &[T], eval: &mut Evaluation<T>) {
        let n = self.graph.cloud.len();
        assert!(
            h.len() == n && q.len() == n && z.len() == n,
            "state length != cloud length"
        );
        let parallel = self
            .parallel_from
            .is_some_and(|min| self.graph.pairs.len() >= min)
            && rayon::current_num_threads() > 1;
        let blocks = &self.graph.blocks;
        // Tasks of consecutive blocks, each evaluated in one store.
        let tasks = if parallel {
            self.tasks_wanted().min(eval.stores.len())
        } else {
            1
        };
        let largest_span = self.graph.largest_span();
        let fits = eval.stores.iter().all(|s| s.nodes.len() >= largest_span);
        assert!(
            eval.dh.len() == n && fits,
            "evaluation made for another cloud or block size"
        );
        let Evaluation {
            stores,
            constants,
            dh,
            dq,
            x_bar,
            max_speed,
        } = eval;
        // Ghost entries of the outputs stay 0 from the workspace's creation: blocks cover
        // the real particles, in order.
        let real = self.graph.cloud.real();
        let x_bar = x_bar.as_mut().map(|x| &mut x[real.clone()]);
        let outputs = (&mut dh[real.clone()], &mut dq[real], x_bar);
        let used = &mut stores[..tasks];
        self.evaluate_tasks(blocks, used, (h, q, z), constants, outputs);
        // max is exact: the tasks' maxima in any order give the serial loop's.
        max_speed.clone_from(&constants.zero);
        for store in used.iter() {
            if store.max_speed > *max_speed {
                max_speed.clone_from(&store.max_speed);
            }
        }
    }

    /// Evaluates `blocks` (at least as many as `stores`) in one task per store, of as
    /// equal block counts as can be: halves the stores and the blocks and evaluates the
    /// halves with `rayon::join`, down to one store (no allocation, and a thread that is
    /// done steals the other half's work). The outputs start at the first block's first
    /// particle.
    fn evaluate_tasks(
        &self,
        blocks: &[Block],
        stores: &mut [BlockStore<T>],
        inputs: (&[T], &[T], &[T]),
        constants: &Constants<T>,
        (dh, dq, x_bar): Outputs<'_, T>,
    ) {
        if let [store] = stores {
            return self.evaluate_task(blocks, store, inputs, constants, (dh, dq, x_bar));
        }
        let left_tasks = stores.len() / 2;
        // ≥ left_tasks blocks on the left, ≥ the rest of the tasks on the right.
        let (left, right) = blocks.split_at(blocks.len() * left_tasks / stores.len());
        let (left_stores, right_stores) = stores.split_at_mut(left_tasks);
        let at = right[0].particles.start - left[0].particles.start;
        let (dh_left, dh_right) = dh.split_at_mut(at);
        let (dq_left, dq_right) = dq.split_at_mut(at);
        let (x_bar_left, x_bar_right) = match x_bar.map(|x| x.split_at_mut(at)) {
            Some((left, right)) => (Some(left), Some(right)),
            None => (None, None),
        };
        rayon::join(
            || {
                let outputs = (dh_left, dq_left, x_bar_left);
                self.evaluate_tasks(left, left_stores, inputs, constants, outputs)
            },
            || {
                let outputs = (dh_right, dq_right, x_bar_right);
                self.evaluate_tasks(right, right_stores, inputs, constants, outputs)
            },
        );
    }

    /// Consecutive blocks in one store, with their outputs (from the first block's first
    /// particle); the store's `max_speed` ends as the largest of their pairs'.
    fn evaluate_task(
        &self,
        blocks: &[Block],
        store: &mut BlockStore<T>,
        inputs: (&[T], &[T], &[T]),
        constants: &Constants<T>,
        (dh, dq, x_bar): Outputs<'_, T>,
    ) {
        store.max_speed.clone_from(&constants.zero);
        let size = self.graph.block_size;
        let mut x_bar = x_bar.map(|x| x.chunks_mut(size));
        let outputs = dh.chunks_mut(size).zip(dq.chunks_mut(size));
        for (block, (dh, dq)) in blocks.iter().zip(outputs) {
            let x_bar = x_bar.as_mut().and_then(Iterator::next);
            self.evaluate_block(block, store, inputs, constants, (dh, dq, x_bar));
        }
    }

    /// One block: its nodes, then its pairs in increasing order (each added to the sums of
    /// both its particles), then its particles' rates. A pair or node shared with another
    /// block is computed by both, with the same operations on the same inputs.
    fn evaluate_block(
        &self,
        block: &Block,
        store: &mut BlockStore<T>,
        (h, q, z): (&[T], &[T], &[T]),
        constants: &Constants<T>,
        (dh, dq, x_bar): Outputs<'_, T>,
    ) {
        let zero = &constants.zero;
        let base = block.span.start;
        let BlockStore {
            nodes,
            sums,
            scratch,
            max_speed: store_max_speed,
        } = store;
        let mut local = scratch.take().expect("the scratch is always returned");
        let Scratch {
            terms,
            flux,
            flux_scratch,
            max_speed,
            temporaries,
        } = &mut local;
        let span = block.span.clone();
        let (nodes, sums) = (&mut nodes[..span.len()], &mut sums[..span.len()]);
        let inputs = (&h[span.clone()], &q[span.clone()], &z[span]);
        prepare_nodes(nodes, inputs, (&self.gravity, zero), &mut temporaries[0]);
        for s in sums.iter_mut() {
            s.reset(zero);
        }
        max_speed.clone_from(zero);
        for link in &self.graph.links[block.pairs.clone()] {
            let (left, right) = (link.left as usize - base, link.right as usize - base);
            let (l, r) = (&nodes[left], &nodes[right]);
            self.flux.flux_into_with_terms(
                &l.surface,
                &r.surface,
                (&l.terms, &r.terms),
                &self.gravity,
                flux_scratch,
                flux,
            );
            if flux.max_speed > *max_speed {
                max_speed.clone_from(&flux.max_speed);
            }
            self.pair_terms(&link.weight, l, r, flux, terms);
            // Particles outside the block (and ghosts) are added to as well, cheaper than a
            // test per pair; their sums are never read.
            sums[left].add(terms, true);
            sums[right].add(terms, false);
        }
        if *max_speed > *store_max_speed {
            store_max_speed.clone_from(max_speed);
        }
        let inverse_volumes = &self.graph.inverse_volumes[block.particles.clone()];
        let first = block.particles.start - base;
        let particles = nodes[first..]
            .iter()
            .zip(&sums[first..])
            .zip(inverse_volumes);
        let mut x_bar = x_bar.map(|x| x.iter_mut());
        let outputs = dh.iter_mut().zip(dq.iter_mut());
        for (((node, sums), inverse_volume), (dh, dq)) in particles.zip(outputs) {
            let used = self.finish(node, sums, inverse_volume, constants, temporaries, (dh, dq));
            if let Some(out) = x_bar.as_mut().and_then(Iterator::next) {
                out.clone_from(used);
            }
        }
        *scratch = Some(local);
    }

    /// What one pair, of weight `a` = a_LR, adds to its two particles, from its flux (in
    /// place).
    fn pair_terms(
        &self,
        a: &T,
        node_l: &Node<T>,
        node_r: &Node<T>,
        flux: &Flux<T>,
        out: &mut PairTerms<T>,
    ) {
        // Upwind particle for the pair's mass flux; a tie (lake at rest) goes left.
        out.left_upwind = flux.mass.ge_zero();
        let up = if out.left_upwind { node_l } else { node_r };
        let (x_up, z_up) = (&up.fraction, &up.bottom);
        // a X_ij, held in `fraction_squared` until the last use.
        let ax = &mut out.fraction_squared;
        ax.assign_mul(a, x_up);
        out.mass.assign_mul(ax, &flux.mass);
        out.momentum.assign_mul(ax, &flux.momentum);
        out.source_upwind.assign_mul(ax, &up.surface.h);
        out.source_upwind *= z_up;
        *ax *= x_up;
        for (target, right, left) in [
            (&mut out.fraction_jump, &node_r.fraction, &node_l.fraction),
            (&mut out.bottom_jump, &node_r.bottom, &node_l.bottom),
        ] {
            // a (v_R − v_L)
            target.assign_sub(right, left);
            *target *= a;
        }
    }

    /// Turns a real particle's sums into dh_i/dt and dq_i/dt, in place; returns X̄_i.
    fn finish<'a>(
        &self,
        node: &'a Node<T>,
        s: &Sums<T>,
        inverse_volume: &T,
        c: &Constants<T>,
        [source, centred, quotient]: &'a mut [T; 3],
        (dh, dq): (&mut T, &mut T),
    ) -> &'a T {
        let h_bar = &node.surface.h;
        // Corrected (9); a zero denominator leaves X̄ free (NOTES.md §2): take X̃_i.
        let x_bar: &T = if s.fraction_excess.is_zero() {
            T::borrow_or_copy(&node.fraction, quotient)
        } else {
            quotient.assign_div(&s.fraction_squared, &s.fraction_excess);
            // The value of a division by 2, cheaper.
            quotient.halve();
            quotient
        };
        // (8) as g/2 Σ a X H Z − g H̄ X̄ Σ a (Z_ij − Z_i): see the type's documentation.
        source.assign_mul(&c.half_g, &s.source_upwind);
        // Where Σ a (Z_ij − Z_i) = 0 (a flat stencil) the centred part is ±0 and `source`
        // (a product of g/2 > 0 and a sum started at +0) is not −0 (barring an underflow
        // of that product): subtracting it would change no bit. Skipped: four MPFR
        // operations fewer on flat ground.
        if !s.bottom_excess.is_zero() {
            centred.assign_mul(&self.gravity, h_bar);
            *centred *= x_bar;
            *centred *= &s.bottom_excess;
            *source -= &*centred;
        }
        *source -= &s.momentum_flux;
        // × 1/ω_i (rounded once, when the graph was built) rather than ÷ ω_i: within an
        // ulp of it, and two divisions fewer per particle (a fifth of MPFR's time was
        // divisions). Where ω_i is a power of 2, as on the paper's uniform particles, the
        // bits are the division's.
        dh.assign_mul(&s.mass_flux, inverse_volume);
        dq.assign_mul(source, inverse_volume);
        dh.negate();
        x_bar
    }
}

/// The pairs of `cloud` with the paper's weights for `kernel` and ℓ = `ell`, checked as
/// [`checked_graph`] does: what every pair operator's `new` builds.
pub(crate) fn kernel_graph<T: Real, K: Kernel>(
    cloud: Cloud<T>,
    kernel: &K,
    ell: &T,
    gravity: &T,
) -> Result<PairGraph<T>, OperatorError> {
    if !(ell.is_finite() && *ell > T::zero()) {
        return Err(OperatorError::SmoothingLength(ell.to_string()));
    }
    let pairs = build_pairs(&cloud, kernel, ell);
    let reach = (kernel.support::<T>() * ell).to_string();
    checked_graph(cloud, pairs, gravity, reach)
}

/// Checks g and builds the pair graph; an isolated particle's error names `reach`, the
/// neighbourhood the pairs came from.
pub(crate) fn checked_graph<T: Real>(
    cloud: Cloud<T>,
    pairs: Vec<Pair<T>>,
    gravity: &T,
    reach: String,
) -> Result<PairGraph<T>, OperatorError> {
    if !(gravity.is_finite() && *gravity > T::zero()) {
        return Err(OperatorError::Gravity(gravity.to_string()));
    }
    let len = cloud.len();
    if u32::try_from(len.saturating_sub(1)).is_err() {
        return Err(OperatorError::TooManyParticles(len));
    }
    for (k, pair) in pairs.iter().enumerate() {
        if let Some(&index) = [pair.left, pair.right].iter().find(|&&i| i >= len) {
            return Err(OperatorError::PairIndex {
                pair: k,
                index,
                len,
            });
        }
    }
    let positions = cloud.positions().to_vec();
    PairGraph::new(cloud, pairs).map_err(|index| OperatorError::Isolated {
        index,
        x: positions[index].to_string(),
        reach,
    })
}
