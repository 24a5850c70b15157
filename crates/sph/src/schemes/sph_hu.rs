//! `sph-hu`: the hybrid SPH flux with a division-free pairwise source (BEYOND.md §A), on
//! the line and in the plane: the free-surface flux of [`SurfaceScheme`] with the source
//! g Σ_j c_ij (Z_i h_ij − Z_ij h_i) n_ij.

use super::surface::source_kit::*;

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
pub type SphHu<F> = SurfaceScheme<F, PairwiseSource>;

/// The division-free pairwise source of [`SphHu`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PairwiseSource;

/// One pair's source terms: 2c (Z_L h_up − Z_up h_L) n and 2c (Z_R h_up − Z_up h_R) n (R
/// subtracts its own).
#[derive(Debug, Clone)]
pub struct PairwiseTerms<T: Real, G: Geometry> {
    left: G::Vector<T>,
    right: G::Vector<T>,
}

impl<T: Real, G: Geometry> SurfaceSource<T, G> for PairwiseSource {
    const NAME: &'static str = "sph-hu";
    type Terms = PairwiseTerms<T, G>;
    /// Σ 2c X F_H; Σ 2c X F_Q and Σ 2c (Z_i h_ij − Z_ij h_i) n.
    type Sums = Lanes<T, G, 1, 2>;
    /// A product, and the finish's source.
    type Scratch = [T; 2];

    fn terms() -> Self::Terms {
        let vector = || G::Vector::from_fn(|_| T::zero());
        PairwiseTerms {
            left: vector(),
            right: vector(),
        }
    }

    fn scratch() -> [T; 2] {
        [T::zero(), T::zero()]
    }

    #[inline(always)]
    fn pair(pair: UpwindPair<'_, T, G>, [product, _]: &mut [T; 2], out: &mut Self::Terms) {
        let (up, (l, r)) = (pair.up(), pair.nodes);
        // 2c (Z_i h_up − Z_up h_i) n for both sides (a ghost's is never read).
        for (node, target) in [(l, &mut out.left), (r, &mut out.right)] {
            let s = &mut target.as_mut_slice()[0];
            s.assign_mul(&node.bottom, &up.depth);
            product.assign_mul(&up.bottom, &node.depth);
            *s -= &*product;
            *s *= pair.weight;
            G::orient(target, pair.link);
        }
    }

    #[inline(always)]
    fn share<'a>(
        flux: &'a FluxTerms<T, G>,
        t: &'a Self::Terms,
        left: bool,
    ) -> Share<'a, T, G, 1, 2> {
        let source = if left { &t.left } else { &t.right };
        let source = source.as_slice();
        let (mass, momentum) = flux.signed(left);
        Lanes {
            scalars: [mass],
            vectors: [momentum, G::Vector::from_fn(|a| signed(&source[a], left))],
        }
    }

    #[inline(always)]
    fn finish(
        c: &GravityConstants<T>,
        particle: Particle<'_, T, SurfaceNode<T, G>, Self::Sums>,
        [_, s]: &mut [T; 2],
        out: &mut ParticleRates<T, G>,
    ) {
        let (sums, volume) = (particle.sums, particle.volume.volume);
        let [mass] = &sums.scalars;
        let [momentum, source] = &sums.vectors;
        out.dh.assign_div(mass, volume);
        out.dh.negate();
        let axes = momentum.as_slice().iter().zip(source.as_slice());
        for ((momentum, source), dq) in axes.zip(out.dq.as_mut_slice()) {
            // (g/2) Σ 2c (...) n: the value of g Σ c (...) n (doubling is exact).
            s.assign_mul(&c.half_g, source);
            *s -= momentum;
            dq.assign_div(s, volume);
        }
    }
}
