//! `sph-hu`: the hybrid SPH flux with a division-free pairwise source (BEYOND.md §A), on
//! the line and in the plane.

use super::sph::GravityConstants;
use super::surface::SurfaceNode;
use crate::lanes::{Lanes, Share};
use crate::scheme::{signed, NodeInput, PairScheme, ParticleRates, Volume};
use crate::space::{Components, Geometry};
use wbsph_real::Real;
use wbsph_riemann::NumericalFlux;

/// The hybrid SPH scheme with a division-free pairwise source, "hydrostatic upwind" on
/// particles, for any [`Geometry`]. With the pair weight 2 c_ij n_ij (a_ij on the line:
/// the paper's 2 ω_i ω_j W'_ij or the corrected weights), the flux F on V = (H, H u) in the
/// pair's frame and the upwind particle's (h_ij, Z_ij, X_ij) of the pair's mass flux (ties
/// to the left, as in the paper):
///
/// ω_i dh_i/dt = −Σ_j 2c_ij X_ij F_H,ij,
///
/// ω_i dq_i/dt = −Σ_j 2c_ij X_ij F_Q,ij + g Σ_j c_ij (Z_i h_ij − Z_ij h_i) n_ij.
///
/// The mass equation is the paper's (7). In 1D (n = ±1, a_ij = 2 c_ij n_ij) the source is
/// g/2 Σ_j a_ij (Z_i h_ij − Z_ij h_i).
///
/// Where it is exact:
/// - **lake at rest**: the residual is −g H h_i S_i/ω_i with the (vector) row sum
///   S_i = Σ_j c_ij n_ij, for any upwind choice and without the X̄_i of (9): zero to
///   round-off wherever S_i = 0 (uniform particles with mirror ghosts, square lattices, or
///   any particles with corrected weights);
/// - a flat-bottom constant state is kept; mass is conserved; for Z ≡ c the source sums to
///   −g c Σ_i h_i S_i, exactly zero for c = 0 and zero to round-off where the row sums
///   vanish;
/// - on uniform line particles with ℓ = Δx and the cubic spline (nearest neighbours only)
///   it is the finite-volume hydrostatic-upwind scheme.
///
/// Caveat: with the paper's weights on disordered particles S_i ≠ 0 and the lake at rest is
/// not kept (but nothing divides by a vanishing denominator either).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SphHu<F> {
    flux: F,
}

impl<F: NumericalFlux> SphHu<F> {
    /// The scheme on the flux `flux`.
    pub fn new(flux: F) -> Self {
        Self { flux }
    }

    /// The flux.
    pub fn flux(&self) -> &F {
        &self.flux
    }
}

impl<F: NumericalFlux> From<F> for SphHu<F> {
    fn from(flux: F) -> Self {
        Self::new(flux)
    }
}

/// One pair's terms.
#[derive(Debug, Clone)]
pub struct SphHuTerms<T: Real, G: Geometry> {
    /// 2c X_up F_H.
    mass: T,
    /// 2c X_up F_Q.
    momentum: G::Vector<T>,
    /// 2c (Z_L h_up − Z_up h_L) n and 2c (Z_R h_up − Z_up h_R) n (R subtracts its own).
    source_left: G::Vector<T>,
    source_right: G::Vector<T>,
}

/// The pair loop's temporaries.
#[derive(Debug, Clone)]
pub struct SphHuScratch<T: Real, G: Geometry> {
    flux: G::Flux<T>,
    flux_scratch: G::FluxScratch<T>,
    double: T,
    weighted: T,
    product: T,
    tmp: T,
}

impl<T: Real, G: Geometry, F: NumericalFlux> PairScheme<T, G> for SphHu<F> {
    type Node = SurfaceNode<T, G>;
    type Terms = SphHuTerms<T, G>;
    /// Σ 2c X F_H; Σ 2c X F_Q and Σ 2c (Z_i h_ij − Z_ij h_i) n.
    type Sums = Lanes<T, G, 1, 2>;
    type Scratch = SphHuScratch<T, G>;
    type Constants = GravityConstants<T>;

    fn name(&self) -> &'static str {
        "sph-hu"
    }

    fn constants(&self, g: &T) -> GravityConstants<T> {
        GravityConstants::new(g)
    }

    fn node(&self) -> Self::Node {
        SurfaceNode::zero()
    }

    fn terms(&self) -> Self::Terms {
        let vector = || G::Vector::from_fn(|_| T::zero());
        SphHuTerms {
            mass: T::zero(),
            momentum: vector(),
            source_left: vector(),
            source_right: vector(),
        }
    }

    fn scratch(&self) -> Self::Scratch {
        SphHuScratch {
            flux: G::zero_flux(),
            flux_scratch: G::flux_scratch(),
            double: T::zero(),
            weighted: T::zero(),
            product: T::zero(),
            tmp: T::zero(),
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
        node.prepare(input, (&c.g, &c.zero), &mut scratch.tmp);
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
        let SphHuScratch {
            flux,
            flux_scratch,
            double,
            weighted,
            product,
            ..
        } = scratch;
        G::flux_into(&self.flux, (&l.surface, &r.surface), link, &c.g, flux_scratch, flux);
        let up = if G::flux_mass(flux).ge_zero() { l } else { r };
        let a = G::doubled_weight(link, double);
        weighted.assign_mul(a, &up.fraction);
        out.mass.assign_mul(weighted, G::flux_mass(flux));
        for (axis, m) in out.momentum.as_mut_slice().iter_mut().enumerate() {
            m.assign_mul(weighted, G::flux_momentum(flux, axis));
        }
        // 2c (Z_i h_up − Z_up h_i) n for both sides (a ghost's is never read).
        for (node, target) in [(l, &mut out.source_left), (r, &mut out.source_right)] {
            let s = &mut target.as_mut_slice()[0];
            s.assign_mul(&node.bottom, &up.depth);
            product.assign_mul(&up.bottom, &node.depth);
            *s -= &*product;
            *s *= a;
            G::orient(target, link);
        }
        G::flux_speed(flux)
    }

    #[inline(always)]
    fn share<'a>(&self, t: &'a Self::Terms, left: bool) -> Share<'a, T, G, 1, 2> {
        let signed_vector = |v: &'a G::Vector<T>| {
            let v = v.as_slice();
            G::Vector::from_fn(|a| signed(&v[a], left))
        };
        let source = if left { &t.source_left } else { &t.source_right };
        Lanes {
            scalars: [signed(&t.mass, left)],
            vectors: [signed_vector(&t.momentum), signed_vector(source)],
        }
    }

    #[inline(always)]
    fn finish(
        &self,
        c: &GravityConstants<T>,
        _node: &Self::Node,
        sums: &Self::Sums,
        volume: Volume<'_, T>,
        scratch: &mut Self::Scratch,
        _record: bool,
        out: &mut ParticleRates<T, G>,
    ) {
        let [mass] = &sums.scalars;
        let [momentum, source] = &sums.vectors;
        out.dh.assign_div(mass, volume.volume);
        out.dh.negate();
        let axes = momentum.as_slice().iter().zip(source.as_slice());
        for ((momentum, source), dq) in axes.zip(out.dq.as_mut_slice()) {
            // (g/2) Σ 2c (...) n: the value of g Σ c (...) n (doubling is exact).
            let s = &mut scratch.tmp;
            s.assign_mul(&c.half_g, source);
            *s -= momentum;
            dq.assign_div(s, volume.volume);
        }
    }
}
