//! The pair loop: one operator for every particle scheme, on the line and in the plane.

use crate::space::{Geometry, Line, PairOf, ParticleSet};
use crate::sweep::{Inputs, LineSweep, Sweep};
use crate::{build_pairs, Cloud, Pair, PairScheme, SpatialOperator};
use thiserror::Error;
use wbsph_kernels::Kernel;
use wbsph_real::Real;

/// Why a pair operator could not be built.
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
        /// κℓ, or what the pairs came from.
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
    /// A pair weight a_LR < 0, which an operator that needs a_LR ≥ 0 (positivity, or the
    /// plane's scalar weights) refuses, or a planar pair whose particles are not a real L
    /// and an R > L.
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
    /// More pairs than the sweeps' indices reach (the plane's gather packs a pair index
    /// and a side in 32 bits).
    #[error("the cloud has {0} pairs; a pair operator takes fewer than 2^31 - 1")]
    TooManyPairs(usize),
}

/// Pairs from which an evaluation runs on rayon's current pool, when it has more than one
/// thread, unless chosen ([`PairOperator::parallel_above`]).
pub const DEFAULT_PARALLEL_FROM_PAIRS: usize = 4096;

/// The hybrid SPH operator of a [`PairScheme`] `S` on a fixed cloud of the [`Geometry`] `G`:
/// the right-hand side
///
/// ω_i dU_i/dt = −Σ_j (the pair (i, j)'s share of i)
///
/// with every pair's terms computed once from its two particles' nodes and added to both,
/// in the geometry's order ([`Sweep`]): on the line every particle adds its pairs in
/// increasing pair order, in the plane in quarter-turn groups. Any number of threads gives
/// the same bits. `S` is statically dispatched in the pair loop, the flux inside it too.
///
/// ```
/// use wbsph_kernels::CubicSpline;
/// use wbsph_riemann::HllDavis;
/// use wbsph_sph::{Cloud, HybridSph, Particles, Sph};
///
/// // A lake at rest over a parabolic bottom, 8 particles, no ghosts: the interior particles
/// // (which have neighbours on both sides) are balanced.
/// let particles = Particles::<f64>::uniform(&0.0, &1.0, 8).unwrap();
/// let cloud = Cloud::without_ghosts(&particles);
/// let op = HybridSph::new(cloud, &CubicSpline, &0.125, Sph::new(HllDavis), 9.81).unwrap();
/// let z: Vec<f64> = particles.positions().iter().map(|x| 0.1 * x * x).collect();
/// let h: Vec<f64> = z.iter().map(|z| 0.5 - z).collect();
/// let mut eval = op.evaluation();
/// op.evaluate(&h, [&vec![0.0; 8]], &z, &mut eval);
/// // Interior particles: balanced to round-off.
/// assert!(eval.dq()[3].abs() < 1e-13 && eval.dh()[3] == 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct PairOperator<T: Real, G: Geometry, S: PairScheme<T, G>> {
    pub(crate) cloud: G::Cloud<T>,
    pub(crate) pairs: Vec<G::Pair<T>>,
    /// The pairs, compact, in the same order.
    pub(crate) links: Vec<G::Link<T>>,
    /// 1/ω_i for every cloud index.
    pub(crate) inverse_volumes: Vec<T>,
    pub(crate) cfl_length: T,
    pub(crate) sweep: G::Sweep<T>,
    /// Evaluate on rayon's current pool once there are at least this many pairs.
    pub(crate) parallel_from: Option<usize>,
    pub(crate) scheme: S,
    pub(crate) constants: S::Constants,
    pub(crate) gravity: T,
    /// The pairs whose wave speed counts in the evaluation's max λ (`None`: all): a part of
    /// a cloud counts the pairs of the particles it owns, whose speeds are the whole
    /// operator's (its halo's rim has incomplete slopes).
    pub(crate) counted: Option<Vec<bool>>,
}

/// The paper's operator on the line: the hybrid SPH scheme (7)–(9) with the corrected (9)
/// ([`Sph`](crate::Sph)).
pub type HybridSph<T, F> = PairOperator<T, Line, crate::Sph<F>>;

/// A [`PairScheme`] on the line.
pub type LineOperator<T, S> = PairOperator<T, Line, S>;

impl<T: Real, G: Geometry, S: PairScheme<T, G>> PairOperator<T, G, S> {
    /// The operator of `scheme` on given `pairs` of `cloud` (each with its weight: a_LR on
    /// the line, e.g. from [`build_pairs`] then [`correct_weights`](crate::correct_weights);
    /// c_LR in the plane), under gravity `gravity`.
    pub fn with_pairs(
        cloud: G::Cloud<T>,
        pairs: Vec<G::Pair<T>>,
        scheme: S,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        Self::checked(cloud, pairs, scheme, gravity, "of the pairs given")
    }

    /// Checks and builds; an isolated particle's error names `reach`, the neighbourhood the
    /// pairs came from.
    pub(crate) fn checked(
        cloud: G::Cloud<T>,
        pairs: Vec<G::Pair<T>>,
        scheme: S,
        gravity: T,
        reach: &str,
    ) -> Result<Self, OperatorError> {
        let (links, sweep, length) = connect::<T, G>(&cloud, &pairs, &gravity, reach, S::HALO)?;
        scheme.check(&cloud, &pairs)?;
        let cfl_length = (scheme.cfl_length(&cloud, &pairs, &sweep)).unwrap_or(length);
        let inverse_volumes = inverse_volumes(cloud.volumes());
        Ok(Self {
            constants: scheme.constants(&gravity, &cloud),
            cloud,
            pairs,
            links,
            inverse_volumes,
            cfl_length,
            sweep,
            parallel_from: Some(DEFAULT_PARALLEL_FROM_PAIRS),
            scheme,
            gravity,
            counted: None,
        })
    }

    /// Evaluates on rayon's current thread pool once there are at least `min_pairs` pairs
    /// (run inside `pool.install(..)` to choose the threads; 4096 unless set). The results
    /// are the same bits with any number of threads.
    pub fn parallel_above(mut self, min_pairs: usize) -> Self {
        self.parallel_from = Some(min_pairs);
        self
    }

    /// Evaluates serially whatever the pool.
    pub fn serial(mut self) -> Self {
        self.parallel_from = None;
        self
    }

    /// The particles, ghosts included.
    pub fn cloud(&self) -> &G::Cloud<T> {
        &self.cloud
    }

    /// The interacting pairs, built once.
    pub fn pairs(&self) -> &[G::Pair<T>] {
        &self.pairs
    }

    /// The scheme (its flux and parameters).
    pub fn scheme(&self) -> &S {
        &self.scheme
    }

    /// Gravity g.
    pub fn gravity(&self) -> &T {
        &self.gravity
    }

    /// The CFL length δ (the geometry's δ of the weights, or the scheme's own): a step
    /// Δt = CFL · δ / max λ keeps the explicit update within the CFL condition. On the line,
    /// δ = min_i 2ω_i / Σ_j |a_ij| over real particles (Δx on uniform particles with ℓ = Δx
    /// and the cubic spline, where the scheme is a finite-volume scheme); in the plane
    /// min_i ω_i / Σ_j c_ij.
    pub fn cfl_length(&self) -> &T {
        &self.cfl_length
    }

    /// Storage for [`evaluate`](Self::evaluate), sized for this cloud: the rates and the
    /// CFL speed. A parallel operator's workspace has room for two tasks per thread of
    /// rayon's current pool: make it inside the `pool.install(..)` it will evaluate in. In a
    /// pool of more threads it evaluates in as many tasks as it has room for (the same
    /// bits).
    pub fn evaluation(&self) -> <G::Sweep<T> as Sweep<T, G>>::Workspace<S> {
        G::Sweep::workspace(self, false)
    }

    /// [`evaluation`](Self::evaluation) that also records the scheme's per-particle value
    /// (X̄_i of (9) for the paper's scheme): for studies of the source's conditioning.
    pub fn evaluation_recording(&self) -> <G::Sweep<T> as Sweep<T, G>>::Workspace<S> {
        G::Sweep::workspace(self, true)
    }

    /// Evaluates dh/dt and dq/dt at every real particle from depths `h`, discharges `q`
    /// (per axis) and bottom `z` given at every cloud index (ghost states set by the caller).
    ///
    /// # Panics
    /// If a slice length differs from the cloud's, or `eval` was made for another cloud or
    /// block size.
    pub fn evaluate<'a>(
        &self,
        h: &'a [T],
        q: G::Vector<&'a [T]>,
        z: &'a [T],
        eval: &mut <G::Sweep<T> as Sweep<T, G>>::Workspace<S>,
    ) {
        let inputs: Inputs<'_, T, G> = (h, q, z);
        G::Sweep::evaluate(self, inputs, eval);
    }
}

impl<T: Real, S: PairScheme<T, Line>> PairOperator<T, Line, S> {
    /// Builds the pairs of `cloud` for `kernel` with smoothing length `ell` (W is evaluated
    /// here, once: a_LR = 2 ω_L ω_R W'_LR) for `scheme` and gravity `gravity`.
    pub fn new<K: Kernel>(
        cloud: Cloud<T>,
        kernel: &K,
        ell: &T,
        scheme: S,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        if !(ell.is_finite() && ell.gt_zero()) {
            return Err(OperatorError::SmoothingLength(ell.to_string()));
        }
        let pairs = build_pairs(&cloud, kernel, ell);
        let reach = (kernel.support::<T>() * ell).to_string();
        Self::checked(cloud, pairs, scheme, gravity, &reach)
    }

    /// Evaluates in blocks of `particles` consecutive real particles (at least 1; 2048 by
    /// default): the unit of cache locality; a parallel evaluation's tasks are runs of
    /// blocks. The results are the same bits for any block size: a block recomputes the
    /// pairs and nodes it shares with its neighbours, and every particle adds its pairs in
    /// increasing pair order. (Pairs sorted by their left particle, as [`build_pairs`]
    /// makes them, keep a block's pair range and halo small; any order is right.)
    pub fn with_block_size(mut self, particles: usize) -> Self {
        LineSweep::set_block_size(&mut self.sweep, particles);
        self
    }
}

impl<T: Real, G: Geometry, S: PairScheme<T, G>> SpatialOperator<T> for PairOperator<T, G, S> {
    type Geometry = G;
    type Workspace = <G::Sweep<T> as Sweep<T, G>>::Workspace<S>;
    fn name(&self) -> &'static str {
        self.scheme.name()
    }
    fn cloud(&self) -> &G::Cloud<T> {
        &self.cloud
    }
    fn gravity(&self) -> &T {
        &self.gravity
    }
    fn cfl_length(&self) -> &T {
        &self.cfl_length
    }
    fn dry_states(&self) -> bool {
        self.scheme.dry_states()
    }
    fn dry_capable(&self) -> bool {
        self.scheme.dry_capable()
    }
    fn workspace(&self) -> Self::Workspace {
        self.evaluation()
    }
    fn evaluate<'a>(
        &self,
        h: &'a [T],
        q: G::Vector<&'a [T]>,
        z: &'a [T],
        workspace: &mut Self::Workspace,
    ) {
        PairOperator::evaluate(self, h, q, z, workspace)
    }
}

/// Every pair of a line cloud names particles it has.
pub(crate) fn check_line_pairs<T: Real>(
    cloud: &Cloud<T>,
    pairs: &[Pair<T>],
) -> Result<(), OperatorError> {
    let len = cloud.len();
    for (k, pair) in pairs.iter().enumerate() {
        if let Some(&index) = [pair.left, pair.right].iter().find(|&&i| i >= len) {
            return Err(OperatorError::PairIndex {
                pair: k,
                index,
                len,
            });
        }
    }
    Ok(())
}

/// Every pair weight ≥ 0 (the positivity proofs of `sph-hr` and `sph-hr2` need it); else the
/// error names the first pair that is not.
pub(crate) fn check_nonnegative_weights<T: Real, P: PairOf<T>>(
    pairs: &[P],
) -> Result<(), OperatorError> {
    match (pairs.iter().enumerate()).find(|(_, p)| *p.weight() < T::zero()) {
        Some((pair, p)) => Err(OperatorError::NegativeWeight {
            pair,
            left: p.left(),
            right: p.right(),
            weight: p.weight().to_string(),
        }),
        None => Ok(()),
    }
}

/// 1/ω_i for every volume ω_i.
fn inverse_volumes<T: Real>(volumes: &[T]) -> Vec<T> {
    volumes.iter().map(|w| T::one() / w).collect()
}

/// The checks and the layout that depend on the geometry only (compiled once per float
/// type and geometry, not per scheme): g > 0, indices that fit u32, the pairs' links, the
/// sweep over a halo of `halo` and the geometry's CFL length.
#[allow(clippy::type_complexity)]
fn connect<T: Real, G: Geometry>(
    cloud: &G::Cloud<T>,
    pairs: &[G::Pair<T>],
    gravity: &T,
    reach: &str,
    halo: usize,
) -> Result<(Vec<G::Link<T>>, G::Sweep<T>, T), OperatorError> {
    if !(gravity.is_finite() && gravity.gt_zero()) {
        return Err(OperatorError::Gravity(gravity.to_string()));
    }
    let len = cloud.len();
    if u32::try_from(len.saturating_sub(1)).is_err() {
        return Err(OperatorError::TooManyParticles(len));
    }
    if pairs.len() >= (1 << 31) - 1 {
        return Err(OperatorError::TooManyPairs(pairs.len()));
    }
    G::check_pairs(cloud, pairs)?;
    let links = pairs
        .iter()
        .map(G::link)
        .collect::<Option<Vec<_>>>()
        .ok_or(OperatorError::TooManyParticles(len))?;
    let sweep = G::Sweep::new(cloud, pairs, halo);
    let length = G::cfl_length(cloud, pairs, &sweep).map_err(|index| OperatorError::Isolated {
        index,
        x: cloud.position_text(index),
        reach: reach.to_owned(),
    })?;
    Ok((links, sweep, length))
}
