//! The reconstruction schemes (`sph-fwb`, `sph-hr`, `sph-hr2`): a pair gives the mass
//! 2c_LR F_h to R and takes it from L (a_LR F_h on the line, a_LR = 2c_LR), and each side has
//! its own momentum term; the rates are −Σ/ω_i. What they share is here once, for the line
//! and the plane ([`SidedScheme`]); what is each one's own, its reconstruction of a pair, is
//! a [`SidedPairs`] in its file, for the geometries it has a form in.

use crate::lanes::{Lanes, Share};
use crate::operator::check_nonnegative_weights;
use crate::scheme::{minus, plus, NodeInput, PairScheme, Particle, ParticleRates};
use crate::space::{Components, Geometry, Line};
use crate::OperatorError;
use core::fmt::Debug;
use wbsph_real::Real;
use wbsph_riemann::NumericalFlux;

/// One pair's terms: 2c F_h (a_LR F_h on the line), what L loses and R gains of momentum
/// (per axis), and the wave speed.
#[derive(Debug, Clone)]
pub struct SidedTerms<T: Real, G: Geometry> {
    /// 2c_LR F_h.
    pub mass: T,
    /// 2c_LR (F_q + L's own terms): what the left particle loses.
    pub momentum_left: G::Vector<T>,
    /// 2c_LR (F_q + R's own terms): what the right particle gains.
    pub momentum_right: G::Vector<T>,
    /// The flux's wave speed.
    pub speed: T,
}

/// A line pair's [`SidedTerms`] (one momentum component per side).
pub type LineTerms<T> = SidedTerms<T, Line>;

impl<T: Real, G: Geometry> SidedTerms<T, G> {
    /// Terms to be overwritten.
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            momentum_left: G::Vector::from_fn(|_| T::zero()),
            momentum_right: G::Vector::from_fn(|_| T::zero()),
            speed: T::zero(),
        }
    }

    /// Every term but the speed times `weight` (2c_LR; a_LR on the line), in place.
    #[inline(always)]
    pub fn weigh(&mut self, weight: &T) {
        self.mass *= weight;
        for side in [&mut self.momentum_left, &mut self.momentum_right] {
            for m in side.as_mut_slice() {
                *m *= weight;
            }
        }
    }
}

/// The reconstruction of one pair of a scheme in the [`SidedScheme`] family, in the geometry
/// `G` (the line by default): the node a particle offers its pairs, and the pair's
/// [`SidedTerms`] on a flux.
pub trait SidedPairs<T: Real, G: Geometry = Line>: Clone + Debug + Send + Sync {
    /// The scheme's name.
    const NAME: &'static str;
    /// Whether the scheme takes dry particles with a positivity preserving flux, and so
    /// needs every pair weight a_LR ≥ 0 (its positivity proof does).
    const DRY_CAPABLE: bool;
    /// Neighbours on each side [`complete`](Self::complete) reads.
    const HALO: usize = 0;
    /// What the pair loop reads of a particle.
    type Node: Clone + Debug + Send + Sync;
    /// Values derived from g once.
    type Constants: Clone + Debug + Send + Sync;
    /// The constants for gravity `g` on `cloud`.
    fn constants(&self, g: &T, cloud: &G::Cloud<T>) -> Self::Constants;
    /// Checks past the weights' signs.
    fn check(&self, cloud: &G::Cloud<T>, pairs: &[G::Pair<T>]) -> Result<(), OperatorError> {
        let _ = (cloud, pairs);
        Ok(())
    }
    /// The scheme's own CFL length, if not δ of the weights.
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
    /// Prepares particle i's node.
    fn prepare(&self, c: &Self::Constants, node: &mut Self::Node, input: NodeInput<'_, T, G>);
    /// Completes nodes from their neighbours (see [`PairScheme::complete`]).
    fn complete(&self, nodes: &mut [Self::Node], around: G::Around<'_, T>) {
        let _ = (nodes, around);
    }
    /// The pair's terms on the flux `flux` into `out` (`tmp` a temporary: for 2c_LR in the
    /// plane, [`Geometry::doubled_weight`]).
    fn pair<F: NumericalFlux>(
        &self,
        flux: &F,
        c: &Self::Constants,
        link: &G::Link<T>,
        nodes: (&Self::Node, &Self::Node),
        tmp: &mut T,
        out: &mut SidedTerms<T, G>,
    );
}

/// A scheme of the reconstruction `P` on the flux `F`: [`SphFwb`](crate::SphFwb),
/// [`SphHr`](crate::SphHr) (line and plane) and [`SphHr2`](crate::SphHr2). It runs in every
/// geometry `P` has a form in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SidedScheme<F, P> {
    flux: F,
    pairs: P,
}

impl<F: NumericalFlux, P: Default> SidedScheme<F, P> {
    /// The scheme on the flux `flux` (with its default parameters).
    pub fn new(flux: F) -> Self {
        Self::with(flux, P::default())
    }
}

impl<F: NumericalFlux, P> SidedScheme<F, P> {
    /// The scheme on the flux `flux` with the reconstruction `pairs`.
    pub fn with(flux: F, pairs: P) -> Self {
        Self { flux, pairs }
    }

    /// The flux.
    pub fn flux(&self) -> &F {
        &self.flux
    }

    /// The reconstruction (its parameters).
    pub fn reconstruction(&self) -> &P {
        &self.pairs
    }
}

impl<T: Real, G: Geometry, F: NumericalFlux, P: SidedPairs<T, G>> PairScheme<T, G>
    for SidedScheme<F, P>
{
    type Node = P::Node;
    type Terms = SidedTerms<T, G>;
    /// Σ 2c F_h; Σ 2c (F_q + own terms).
    type Sums = Lanes<T, G, 1, 1>;
    /// A temporary for the pair.
    type Scratch = T;
    type Constants = P::Constants;
    const HALO: usize = P::HALO;

    fn name(&self) -> &'static str {
        P::NAME
    }

    fn dry_states(&self) -> bool {
        P::DRY_CAPABLE && self.flux.positivity_preserving()
    }

    fn dry_capable(&self) -> bool {
        P::DRY_CAPABLE
    }

    fn constants(&self, g: &T, cloud: &G::Cloud<T>) -> P::Constants {
        self.pairs.constants(g, cloud)
    }

    fn check(&self, cloud: &G::Cloud<T>, pairs: &[G::Pair<T>]) -> Result<(), OperatorError> {
        if P::DRY_CAPABLE {
            check_nonnegative_weights(pairs)?;
        }
        self.pairs.check(cloud, pairs)
    }

    fn cfl_length(
        &self,
        cloud: &G::Cloud<T>,
        pairs: &[G::Pair<T>],
        sweep: &G::Sweep<T>,
    ) -> Option<T> {
        self.pairs.cfl_length(cloud, pairs, sweep)
    }

    fn node(&self) -> P::Node {
        self.pairs.node()
    }

    fn terms(&self) -> SidedTerms<T, G> {
        SidedTerms::zero()
    }

    fn scratch(&self) -> T {
        T::zero()
    }

    #[inline(always)]
    fn prepare(&self, c: &P::Constants, node: &mut P::Node, input: NodeInput<'_, T, G>, _: &mut T) {
        self.pairs.prepare(c, node, input);
    }

    fn complete(&self, nodes: &mut [P::Node], around: G::Around<'_, T>) {
        self.pairs.complete(nodes, around);
    }

    #[inline(always)]
    fn pair<'a>(
        &self,
        c: &P::Constants,
        link: &G::Link<T>,
        nodes: (&P::Node, &P::Node),
        tmp: &'a mut T,
        out: &'a mut SidedTerms<T, G>,
    ) -> &'a T {
        self.pairs.pair(&self.flux, c, link, nodes, tmp, out);
        &out.speed
    }

    /// L adds +mass and +its momentum; R adds −mass and −its momentum.
    #[inline(always)]
    fn share<'a>(&self, terms: &'a SidedTerms<T, G>, left: bool) -> Share<'a, T, G, 1, 1> {
        if left {
            let m = terms.momentum_left.as_slice();
            Lanes {
                scalars: [plus(&terms.mass)],
                vectors: [G::Vector::from_fn(|a| plus(&m[a]))],
            }
        } else {
            let m = terms.momentum_right.as_slice();
            Lanes {
                scalars: [minus(&terms.mass)],
                vectors: [G::Vector::from_fn(|a| minus(&m[a]))],
            }
        }
    }

    /// dh_i/dt = −Σ mass/ω_i, dq_i/dt = −Σ momentum/ω_i.
    #[inline(always)]
    fn finish(
        &self,
        _c: &P::Constants,
        particle: Particle<'_, T, P::Node, Self::Sums>,
        _tmp: &mut T,
        out: &mut ParticleRates<T, G>,
    ) {
        let (sums, volume) = (particle.sums, particle.volume.volume);
        let ([mass], [momentum]) = (&sums.scalars, &sums.vectors);
        out.dh.assign_div(mass, volume);
        out.dh.negate();
        let axes = out.dq.as_mut_slice().iter_mut().zip(momentum.as_slice());
        for (dq, momentum) in axes {
            dq.assign_div(momentum, volume);
            dq.negate();
        }
    }
}
