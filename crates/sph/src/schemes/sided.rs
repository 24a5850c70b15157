//! The line's reconstruction schemes (`sph-fwb`, `sph-hr`, `sph-hr2`): a pair gives the mass
//! a_LR F_h to R and takes it from L, and each side has its own momentum term; the rates
//! are −Σ/ω_i. What they share is here once ([`SidedScheme`]); what is each one's own, its
//! reconstruction of a pair, is a [`SidedPairs`] in its file.

use crate::lanes::{Lanes, Share};
use crate::operator::check_nonnegative_weights;
use crate::scheme::{minus, plus, NodeInput, PairScheme, Particle, ParticleRates};
use crate::space::Line;
use crate::sweep::Link;
use crate::{Cloud, OperatorError, Pair};
use core::fmt::Debug;
use wbsph_real::Real;
use wbsph_riemann::NumericalFlux;

/// One pair's terms: a_LR F_h, what L loses and R gains of momentum, and the wave speed.
#[derive(Debug, Clone)]
pub struct LineTerms<T> {
    /// a_LR F_h.
    pub mass: T,
    /// a_LR (F_q + L's own terms): what the left particle loses.
    pub momentum_left: T,
    /// a_LR (F_q + R's own terms): what the right particle gains.
    pub momentum_right: T,
    /// The flux's wave speed.
    pub speed: T,
}

impl<T: Real> LineTerms<T> {
    /// Terms to be overwritten.
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            momentum_left: T::zero(),
            momentum_right: T::zero(),
            speed: T::zero(),
        }
    }
}

/// The reconstruction of one pair of a line scheme in the [`SidedScheme`] family: the node
/// a particle offers its pairs, and the pair's [`LineTerms`] on a flux.
pub trait SidedPairs<T: Real>: Clone + Debug + Send + Sync {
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
    /// The constants for gravity `g`.
    fn constants(&self, g: &T) -> Self::Constants;
    /// Checks past the weights' signs.
    fn check(&self, cloud: &Cloud<T>, pairs: &[Pair<T>]) -> Result<(), OperatorError> {
        let _ = (cloud, pairs);
        Ok(())
    }
    /// The scheme's own CFL length, if not δ of the weights.
    fn cfl_length(&self, cloud: &Cloud<T>, pairs: &[Pair<T>]) -> Option<T> {
        let _ = (cloud, pairs);
        None
    }
    /// A node to be overwritten.
    fn node(&self) -> Self::Node;
    /// Prepares particle i's node.
    fn prepare(&self, c: &Self::Constants, node: &mut Self::Node, input: NodeInput<'_, T, Line>);
    /// Completes consecutive nodes from their neighbours (see [`PairScheme::complete`]).
    fn complete(&self, nodes: &mut [Self::Node]) {
        let _ = nodes;
    }
    /// The pair's terms on the flux `flux`.
    fn pair<F: NumericalFlux>(
        &self,
        flux: &F,
        c: &Self::Constants,
        link: &Link<T>,
        nodes: (&Self::Node, &Self::Node),
        out: &mut LineTerms<T>,
    );
}

/// A line scheme of the reconstruction `P` on the flux `F`: [`SphFwb`](crate::SphFwb),
/// [`SphHr`](crate::SphHr) and [`SphHr2`](crate::SphHr2).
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

impl<T: Real, F: NumericalFlux, P: SidedPairs<T>> PairScheme<T, Line> for SidedScheme<F, P> {
    type Node = P::Node;
    type Terms = LineTerms<T>;
    /// Σ a F_h; Σ a (F_q + own terms).
    type Sums = Lanes<T, Line, 1, 1>;
    type Scratch = ();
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

    fn constants(&self, g: &T) -> P::Constants {
        self.pairs.constants(g)
    }

    fn check(&self, cloud: &Cloud<T>, pairs: &[Pair<T>]) -> Result<(), OperatorError> {
        if P::DRY_CAPABLE {
            check_nonnegative_weights(pairs)?;
        }
        self.pairs.check(cloud, pairs)
    }

    fn cfl_length(&self, cloud: &Cloud<T>, pairs: &[Pair<T>]) -> Option<T> {
        self.pairs.cfl_length(cloud, pairs)
    }

    fn node(&self) -> P::Node {
        self.pairs.node()
    }

    fn terms(&self) -> LineTerms<T> {
        LineTerms::zero()
    }

    fn scratch(&self) {}

    #[inline(always)]
    fn prepare(
        &self,
        c: &P::Constants,
        node: &mut P::Node,
        input: NodeInput<'_, T, Line>,
        _: &mut (),
    ) {
        self.pairs.prepare(c, node, input);
    }

    fn complete(&self, nodes: &mut [P::Node], _at_ends: (bool, bool)) {
        self.pairs.complete(nodes);
    }

    #[inline(always)]
    fn pair<'a>(
        &self,
        c: &P::Constants,
        link: &Link<T>,
        nodes: (&P::Node, &P::Node),
        _scratch: &'a mut (),
        out: &'a mut LineTerms<T>,
    ) -> &'a T {
        self.pairs.pair(&self.flux, c, link, nodes, out);
        &out.speed
    }

    /// L adds +mass and +its momentum; R adds −mass and −its momentum.
    #[inline(always)]
    fn share<'a>(&self, terms: &'a LineTerms<T>, left: bool) -> Share<'a, T, Line, 1, 1> {
        if left {
            Lanes {
                scalars: [plus(&terms.mass)],
                vectors: [[plus(&terms.momentum_left)]],
            }
        } else {
            Lanes {
                scalars: [minus(&terms.mass)],
                vectors: [[minus(&terms.momentum_right)]],
            }
        }
    }

    /// dh_i/dt = −Σ mass/ω_i, dq_i/dt = −Σ momentum/ω_i.
    #[inline(always)]
    fn finish(
        &self,
        _c: &P::Constants,
        particle: Particle<'_, T, P::Node, Self::Sums>,
        _scratch: &mut (),
        out: &mut ParticleRates<T, Line>,
    ) {
        let (sums, volume) = (particle.sums, particle.volume.volume);
        let ([mass], [[momentum]]) = (&sums.scalars, &sums.vectors);
        out.dh.assign_div(mass, volume);
        out.dh.negate();
        out.dq[0].assign_div(momentum, volume);
        out.dq[0].negate();
    }
}
