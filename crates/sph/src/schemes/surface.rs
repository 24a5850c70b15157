//! The schemes written on the free surface (`sph`, `sph-hu`): the paper's (7), the flux on
//! V = (H, H u) weighted by the upwind particle's X = h/H, with a topography source of their
//! own ([`SurfaceSource`]). The flux part is here once; each source is a file.

use crate::lanes::Term;
use crate::scheme::{signed, Accumulators, NodeInput, PairScheme, Particle, ParticleRates};
use crate::space::{Components, Geometry};
use core::fmt::Debug;
use wbsph_real::Real;
use wbsph_riemann::NumericalFlux;

/// What the pair loop of a free-surface scheme reads of one particle.
#[derive(Debug, Clone)]
pub struct SurfaceNode<T: Real, G: Geometry> {
    /// V_i = (H_i, u_i, H_i u_i) with what the flux needs of it once per particle.
    pub surface: G::State<T>,
    /// X̃_i = h_i/H_i.
    pub fraction: T,
    /// h_i (left as it was where the source does not read it:
    /// [`SurfaceSource::READS_DEPTH`]).
    pub depth: T,
    /// Z_i.
    pub bottom: T,
}

impl<T: Real, G: Geometry> SurfaceNode<T, G> {
    /// A node to be overwritten.
    pub fn zero() -> Self {
        Self {
            surface: G::zero_state(),
            fraction: T::zero(),
            depth: T::zero(),
            bottom: T::zero(),
        }
    }

    /// Fills the node from h_i, q_i and Z_i: H_i = h_i + Z_i, u_i = q_i/h_i (0 where
    /// h_i = 0), X̃_i = h_i/H_i, and h_i if `keep_depth` (`tmp` a temporary).
    #[inline(always)]
    pub fn prepare(
        &mut self,
        input: NodeInput<'_, T, G>,
        (g, zero): (&T, &T),
        tmp: &mut T,
        keep_depth: bool,
    ) {
        let NodeInput {
            depth,
            discharge,
            bottom,
            ..
        } = input;
        G::set_state(
            &mut self.surface,
            (depth, discharge, bottom),
            (g, zero),
            tmp,
        );
        self.fraction
            .assign_div(depth, G::state_depth(&self.surface));
        // Stored anyway where a clone is a copy: with a field left out the f64 node loop's
        // stores have a gap and it is no longer vectorized (12 % of a 200-particle run).
        if keep_depth || T::CLONE_IS_CHEAP {
            self.depth.clone_from(depth);
        }
        self.bottom.clone_from(bottom);
    }

    /// H_i.
    pub fn surface_height(&self) -> &T {
        G::state_depth(&self.surface)
    }
}

/// g, g/2 and a zero at the run's precision.
#[derive(Debug, Clone)]
pub struct GravityConstants<T> {
    /// g.
    pub g: T,
    /// g/2.
    pub half_g: T,
    /// 0.
    pub zero: T,
}

impl<T: Real> GravityConstants<T> {
    /// The constants of gravity `g`.
    pub fn new(g: &T) -> Self {
        let mut half_g = g.clone();
        half_g.halve();
        Self {
            g: g.clone(),
            half_g,
            zero: T::zero(),
        }
    }
}

/// The paper's (7) for one pair: 2c X_up F_H and 2c X_up F_Q (F the flux in the pair's
/// frame, X_up the upwind particle's X for the pair's mass flux, ties to the left).
#[derive(Debug, Clone)]
pub struct FluxTerms<T: Real, G: Geometry> {
    /// 2c X_up F_H.
    pub mass: T,
    /// 2c X_up F_Q.
    pub momentum: G::Vector<T>,
    /// Whether L is the upwind particle.
    pub left_upwind: bool,
}

impl<T: Real, G: Geometry> FluxTerms<T, G> {
    /// The mass and momentum lanes of a side: +terms for L, −terms for R.
    #[inline(always)]
    pub fn signed(&self, left: bool) -> (Term<'_, T>, G::Vector<Term<'_, T>>) {
        let momentum = self.momentum.as_slice();
        let signed_momentum = G::Vector::from_fn(|a| signed(&momentum[a], left));
        (signed(&self.mass, left), signed_momentum)
    }
}

/// What a source reads of a pair besides the two nodes: the pair, its upwind node, 2c and
/// 2c X_up.
#[derive(Debug, Clone, Copy)]
pub struct UpwindPair<'a, T: Real, G: Geometry> {
    /// The pair, with its frame.
    pub link: &'a G::Link<T>,
    /// L and R.
    pub nodes: (&'a SurfaceNode<T, G>, &'a SurfaceNode<T, G>),
    /// Whether L is upwind.
    pub left_upwind: bool,
    /// 2 c_LR (a_LR on the line).
    pub weight: &'a T,
    /// 2 c_LR X_up.
    pub weighted: &'a T,
}

impl<'a, T: Real, G: Geometry> UpwindPair<'a, T, G> {
    /// The upwind particle's node.
    pub fn up(&self) -> &'a SurfaceNode<T, G> {
        if self.left_upwind {
            self.nodes.0
        } else {
            self.nodes.1
        }
    }
}

/// The topography source of a free-surface scheme: its pair terms, what each side adds
/// (with the flux's mass and momentum lanes) and the finish.
pub trait SurfaceSource<T: Real, G: Geometry>:
    Copy + Clone + Debug + Default + Send + Sync
{
    /// The scheme's name.
    const NAME: &'static str;
    /// Whether the source reads the nodes' depths ([`SurfaceNode::depth`]); where not,
    /// MPFR nodes do not copy them (an assignment a particle per evaluation).
    const READS_DEPTH: bool = true;
    /// One pair's source terms.
    type Terms: Clone + Debug + Send + Sync;
    /// What a particle gathers: the flux's mass and momentum lanes first, then the
    /// source's.
    type Sums: Accumulators<T, G>;
    /// The source's temporaries.
    type Scratch: Clone + Debug + Send;
    /// Terms to be overwritten.
    fn terms() -> Self::Terms;
    /// Fresh temporaries.
    fn scratch() -> Self::Scratch;
    /// The pair's source terms into `out`.
    fn pair(pair: UpwindPair<'_, T, G>, scratch: &mut Self::Scratch, out: &mut Self::Terms);
    /// What L (`left`) or R adds, the flux terms included.
    fn share<'a>(
        flux: &'a FluxTerms<T, G>,
        terms: &'a Self::Terms,
        left: bool,
    ) -> <Self::Sums as Accumulators<T, G>>::Share<'a>;
    /// A real particle's rates.
    fn finish(
        c: &GravityConstants<T>,
        particle: Particle<'_, T, SurfaceNode<T, G>, Self::Sums>,
        scratch: &mut Self::Scratch,
        out: &mut ParticleRates<T, G>,
    );
}

/// A free-surface scheme: the flux `F` on V = (H, H u) upwinded by X, with the source `S`.
/// [`Sph`](crate::Sph) and [`SphHu`](crate::SphHu) are the two.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SurfaceScheme<F, S> {
    flux: F,
    source: S,
}

impl<F: NumericalFlux, S: Default> SurfaceScheme<F, S> {
    /// The scheme on the flux `flux`.
    pub fn new(flux: F) -> Self {
        Self {
            flux,
            source: S::default(),
        }
    }

    /// The flux.
    pub fn flux(&self) -> &F {
        &self.flux
    }
}

/// One pair's terms: the flux's, then the source's.
#[derive(Debug, Clone)]
pub struct SurfaceTerms<T: Real, G: Geometry, S> {
    /// 2c X_up (F_H, F_Q).
    pub flux: FluxTerms<T, G>,
    /// The source's.
    pub source: S,
}

/// The pair loop's temporaries: the flux's, 2c, 2c X_up, the node's temporary and the
/// source's.
#[derive(Debug, Clone)]
pub struct SurfaceScratch<T: Real, G: Geometry, S> {
    flux: G::Flux<T>,
    flux_scratch: G::FluxScratch<T>,
    double: T,
    weighted: T,
    tmp: T,
    source: S,
}

impl<T: Real, G: Geometry, F: NumericalFlux, S: SurfaceSource<T, G>> PairScheme<T, G>
    for SurfaceScheme<F, S>
{
    type Node = SurfaceNode<T, G>;
    type Terms = SurfaceTerms<T, G, S::Terms>;
    type Sums = S::Sums;
    type Scratch = SurfaceScratch<T, G, S::Scratch>;
    type Constants = GravityConstants<T>;

    fn name(&self) -> &'static str {
        S::NAME
    }

    fn constants(&self, g: &T, _cloud: &G::Cloud<T>) -> GravityConstants<T> {
        GravityConstants::new(g)
    }

    fn node(&self) -> Self::Node {
        SurfaceNode::zero()
    }

    fn terms(&self) -> Self::Terms {
        SurfaceTerms {
            flux: FluxTerms {
                mass: T::zero(),
                momentum: G::Vector::from_fn(|_| T::zero()),
                left_upwind: true,
            },
            source: S::terms(),
        }
    }

    fn scratch(&self) -> Self::Scratch {
        SurfaceScratch {
            flux: G::zero_flux(),
            flux_scratch: G::flux_scratch(),
            double: T::zero(),
            weighted: T::zero(),
            tmp: T::zero(),
            source: S::scratch(),
        }
    }

    #[inline(always)]
    fn prepare(
        &self,
        c: &GravityConstants<T>,
        node: &mut Self::Node,
        input: NodeInput<'_, T, G>,
        scratch: &mut Self::Scratch,
    ) {
        node.prepare(input, (&c.g, &c.zero), &mut scratch.tmp, S::READS_DEPTH);
    }

    #[inline(always)]
    fn pair<'a>(
        &self,
        c: &GravityConstants<T>,
        link: &G::Link<T>,
        (l, r): (&Self::Node, &Self::Node),
        scratch: &'a mut Self::Scratch,
        out: &'a mut Self::Terms,
    ) -> &'a T {
        let SurfaceScratch {
            flux,
            flux_scratch,
            double,
            weighted,
            source,
            ..
        } = scratch;
        G::flux_into(
            &self.flux,
            (&l.surface, &r.surface),
            link,
            &c.g,
            flux_scratch,
            flux,
        );
        let terms = &mut out.flux;
        // Upwind particle for the pair's mass flux; a tie (lake at rest) goes left.
        terms.left_upwind = G::flux_mass(flux).ge_zero();
        let up = if terms.left_upwind { l } else { r };
        let weight = G::doubled_weight(link, double);
        weighted.assign_mul(weight, &up.fraction);
        terms.mass.assign_mul(weighted, G::flux_mass(flux));
        for (axis, m) in terms.momentum.as_mut_slice().iter_mut().enumerate() {
            m.assign_mul(weighted, G::flux_momentum(flux, axis));
        }
        let pair = UpwindPair {
            link,
            nodes: (l, r),
            left_upwind: terms.left_upwind,
            weight,
            weighted,
        };
        S::pair(pair, source, &mut out.source);
        G::flux_speed(flux)
    }

    #[inline(always)]
    fn share<'a>(
        &self,
        terms: &'a Self::Terms,
        left: bool,
    ) -> <Self::Sums as Accumulators<T, G>>::Share<'a> {
        S::share(&terms.flux, &terms.source, left)
    }

    #[inline(always)]
    fn finish(
        &self,
        c: &GravityConstants<T>,
        particle: Particle<'_, T, Self::Node, Self::Sums>,
        scratch: &mut Self::Scratch,
        out: &mut ParticleRates<T, G>,
    ) {
        S::finish(c, particle, &mut scratch.source, out);
    }
}

/// What a free-surface source file (`sph.rs`, `sph_hu.rs`, a new one) works with, in one
/// import: `use super::surface::source_kit::*;`.
pub(super) mod source_kit {
    pub(crate) use super::{
        FluxTerms, GravityConstants, SurfaceNode, SurfaceScheme, SurfaceSource, UpwindPair,
    };
    pub(crate) use crate::lanes::{Lanes, Share};
    pub(crate) use crate::scheme::{signed, Particle, ParticleRates};
    pub(crate) use crate::space::{Components, Geometry};
    pub(crate) use wbsph_real::Real;
}
