//! The one thing a particle scheme writes: the physics of one pair ([`PairScheme`]). The
//! pair loop ([`PairOperator`](crate::PairOperator)) does the rest, on the line and in the
//! plane: the per-particle passes, the pair sweep on any number of threads with the same
//! bits, the gather, the finish and the CFL speed.

use crate::lanes::{Lanes, Share, Term};
use crate::space::{Components, Geometry, ParticleSet};
use crate::OperatorError;
use core::fmt::Debug;
use wbsph_real::Real;

/// The accumulators a particle gathers its pairs' terms into, and what a pair's side adds
/// ([`Accumulators::Share`]): implemented by [`Lanes`], which is what schemes use.
pub trait Accumulators<T: Real, G: Geometry>: Clone + Debug + Send + Sync {
    /// What one side of a pair adds.
    type Share<'a>;
    /// All zero.
    fn zeroed() -> Self;
    /// Every accumulator ← `zero`.
    fn reset(&mut self, zero: &T);
    /// self ← self ± share, lane by lane.
    fn add_share(&mut self, share: &Self::Share<'_>);
    /// self ← ±share (+0 for empty terms).
    fn set_share(&mut self, share: &Self::Share<'_>, zero: &T);
    /// self ← self + other.
    fn add(&mut self, other: &Self);
    /// The share by value (±v, +0 for empty terms).
    fn values(share: &Self::Share<'_>) -> Self;
    /// self ← self + ((even₀ + even₁) + (odd₀ + odd₁)), by reference (see
    /// [`Lanes::add_group_by_reference`]).
    fn add_group_by_reference(
        &mut self,
        scratch: [&mut Self; 2],
        even: [Option<&Self::Share<'_>>; 2],
        odd: [Option<&Self::Share<'_>>; 2],
    );
}

impl<T: Real, G: Geometry, const S: usize, const W: usize> Accumulators<T, G>
    for Lanes<T, G, S, W>
{
    type Share<'a> = Share<'a, T, G, S, W>;
    fn zeroed() -> Self {
        Lanes::from_fn(T::zero)
    }
    #[inline(always)]
    fn reset(&mut self, zero: &T) {
        Lanes::reset(self, zero);
    }
    #[inline(always)]
    fn add_share(&mut self, share: &Self::Share<'_>) {
        Lanes::add_share(self, share);
    }
    #[inline(always)]
    fn set_share(&mut self, share: &Self::Share<'_>, zero: &T) {
        Lanes::set_share(self, share, zero);
    }
    #[inline(always)]
    fn add(&mut self, other: &Self) {
        Lanes::add(self, other);
    }
    #[inline(always)]
    fn values(share: &Self::Share<'_>) -> Self {
        share.values()
    }
    #[inline(always)]
    fn add_group_by_reference(
        &mut self,
        scratch: [&mut Self; 2],
        even: [Option<&Self::Share<'_>>; 2],
        odd: [Option<&Self::Share<'_>>; 2],
    ) {
        Lanes::add_group_by_reference(self, scratch, even, odd);
    }
}

/// What a particle's node is prepared from: its depth h_i, discharge q_i (per axis) and
/// bottom Z_i, and its position.
pub struct NodeInput<'a, T: Real, G: Geometry> {
    /// h_i.
    pub depth: &'a T,
    /// q_i, per axis.
    pub discharge: G::Vector<&'a T>,
    /// Z_i.
    pub bottom: &'a T,
    /// x_i.
    pub position: &'a <G::Cloud<T> as ParticleSet<T>>::Point,
}

/// The rates of one real particle, as a scheme's finish writes them: dh_i/dt, dq_i/dt per
/// axis, and a value the scheme records if asked ([`PairScheme::finish`]).
#[derive(Debug, Clone)]
pub struct ParticleRates<T: Real, G: Geometry> {
    /// dh_i/dt.
    pub dh: T,
    /// dq_i/dt.
    pub dq: G::Vector<T>,
    /// The scheme's recorded value (X̄_i of (9) for the paper's scheme).
    pub record: T,
}

impl<T: Real, G: Geometry> ParticleRates<T, G> {
    /// Zero rates.
    pub fn zero() -> Self {
        Self {
            dh: T::zero(),
            dq: G::Vector::from_fn(|_| T::zero()),
            record: T::zero(),
        }
    }
}

/// ω_i and 1/ω_i (rounded once, when the operator was built) of the particle being finished.
#[derive(Debug, Clone, Copy)]
pub struct Volume<'a, T> {
    /// ω_i.
    pub volume: &'a T,
    /// 1/ω_i.
    pub inverse: &'a T,
}

/// A real particle as its finish sees it: its node, its gathered sums, its volume, and
/// whether the scheme's per-particle value is to be recorded.
#[derive(Debug, Clone, Copy)]
pub struct Particle<'a, T, N, S> {
    /// The node the pair loop read.
    pub node: &'a N,
    /// The sums of its pairs' shares.
    pub sums: &'a S,
    /// ω_i and 1/ω_i.
    pub volume: Volume<'a, T>,
    /// Fill [`ParticleRates::record`] too.
    pub record: bool,
}

/// The physics of one pair of a particle scheme: the only part of a scheme that is its own.
///
/// For every evaluation the pair loop
/// 1. prepares a [`Node`](Self::Node) per particle from (h_i, q_i, Z_i)
///    ([`prepare`](Self::prepare)), then lets the scheme complete them with its neighbours
///    ([`complete`](Self::complete), for schemes with [`HALO`](Self::HALO) > 0: slopes);
/// 2. computes every pair's [`Terms`](Self::Terms) once from its two nodes
///    ([`pair`](Self::pair)), which also gives the pair's wave speed for the CFL condition;
/// 3. adds each side's [`share`](Self::share) to its particle's [`Sums`](Self::Sums), in the
///    geometry's order (on the line: the pair order; in the plane: the quarter-turn groups),
///    the same for any number of threads;
/// 4. turns every real particle's sums into its rates ([`finish`](Self::finish)).
///
/// Writing a scheme is writing these, generic over the geometry where the scheme has a
/// form in both (`sph`, `sph-hu`), or for [`Line`](crate::Line) alone; a geometry a scheme
/// does not implement is refused at compile time.
pub trait PairScheme<T: Real, G: Geometry>: Clone + Debug + Send + Sync {
    /// What the pair loop reads of a particle.
    type Node: Clone + Debug + Send + Sync;
    /// One pair's terms, computed once and read by both sides.
    type Terms: Clone + Debug + Send + Sync;
    /// What a particle gathers ([`Lanes`]).
    type Sums: Accumulators<T, G>;
    /// The pair loop's temporaries (per task).
    type Scratch: Clone + Debug + Send;
    /// Values derived from g once, at the run's precision.
    type Constants: Clone + Debug + Send + Sync;

    /// Neighbours on each side that [`complete`](Self::complete) reads: 0, or 1 for slopes
    /// from the nearest particles.
    const HALO: usize = 0;

    /// The scheme's name on the command line (`sph`, `sph-hu`, ...).
    fn name(&self) -> &'static str;
    /// Whether the scheme takes dry states now (its flux permitting).
    fn dry_states(&self) -> bool {
        false
    }
    /// Whether the scheme takes dry states with a positivity preserving flux.
    fn dry_capable(&self) -> bool {
        false
    }
    /// The constants for gravity `g` on `cloud`.
    fn constants(&self, g: &T, cloud: &G::Cloud<T>) -> Self::Constants;
    /// Checks the cloud and pairs the scheme is built on (e.g. weights ≥ 0 for positivity).
    fn check(&self, cloud: &G::Cloud<T>, pairs: &[G::Pair<T>]) -> Result<(), OperatorError> {
        let _ = (cloud, pairs);
        Ok(())
    }
    /// The scheme's own CFL length, if not the geometry's δ of the weights (`sweep` says in
    /// which order a particle's pairs are summed).
    fn cfl_length(
        &self,
        cloud: &G::Cloud<T>,
        pairs: &[G::Pair<T>],
        sweep: &G::Sweep<T>,
    ) -> Option<T> {
        let _ = (cloud, pairs, sweep);
        None
    }

    /// A node to be overwritten.
    fn node(&self) -> Self::Node;
    /// Terms to be overwritten.
    fn terms(&self) -> Self::Terms;
    /// Fresh temporaries.
    fn scratch(&self) -> Self::Scratch;

    /// Prepares particle i's node.
    fn prepare(
        &self,
        constants: &Self::Constants,
        node: &mut Self::Node,
        input: NodeInput<'_, T, G>,
        scratch: &mut Self::Scratch,
    );
    /// Completes nodes from their neighbours, `around` saying who they are
    /// ([`Geometry::Around`]). On the line `nodes` is a run of consecutive cloud indices and
    /// every node but the first and last [`HALO`](Self::HALO) ones is completed, `around`
    /// telling whether the run's first and last nodes are the cloud's outermost particles;
    /// in the plane `nodes` is every cloud index and `around` gives each real particle's
    /// pairs (ghost nodes are completed from their images).
    fn complete(&self, nodes: &mut [Self::Node], around: G::Around<'_, T>) {
        let _ = (nodes, around);
    }
    /// The pair's terms into `out`; returns its wave speed.
    fn pair<'a>(
        &self,
        constants: &Self::Constants,
        link: &G::Link<T>,
        nodes: (&Self::Node, &Self::Node),
        scratch: &'a mut Self::Scratch,
        out: &'a mut Self::Terms,
    ) -> &'a T;
    /// What the pair's left (`left`) or right particle adds.
    fn share<'a>(
        &self,
        terms: &'a Self::Terms,
        left: bool,
    ) -> <Self::Sums as Accumulators<T, G>>::Share<'a>;
    /// A real particle's rates from its sums, into `out`.
    fn finish(
        &self,
        constants: &Self::Constants,
        particle: Particle<'_, T, Self::Node, Self::Sums>,
        scratch: &mut Self::Scratch,
        out: &mut ParticleRates<T, G>,
    );
}

/// `Some((v, false))`: a term the particle adds.
#[inline(always)]
pub fn plus<T>(v: &T) -> Term<'_, T> {
    Some((v, false))
}

/// `Some((v, true))`: a term the particle subtracts.
#[inline(always)]
pub fn minus<T>(v: &T) -> Term<'_, T> {
    Some((v, true))
}

/// `+v` for the left particle of a pair, `−v` for the right one: a term that one side
/// gives and the other takes.
#[inline(always)]
pub fn signed<T>(v: &T, left: bool) -> Term<'_, T> {
    Some((v, !left))
}
