//! The conservative, well-balanced hybrid SPH operator of Berthon, de Leffe & Michel-Dansac,
//! "A conservative well-balanced hybrid SPH scheme for the shallow-water model", FVCA VII
//! (2014), hal-00960982, generic over the float type, the kernel and the numerical flux.
//!
//! Fixed (Eulerian) particles x_i with volumes ω_i interact through an SPH kernel W; between
//! every pair of neighbours a finite-volume flux f^Δx is solved on the free-surface variables
//! V = (H, H u), H = h + Z. With X = h/H, a_ij = 2 ω_i ω_j W'_ij and W'_ij = W'(x_i − x_j, ℓ),
//! the semi-discrete scheme (7)–(8) reads
//!
//! ω_i dh_i/dt = −Σ_j a_ij X_ij (Hu)_ij,
//!
//! ω_i dq_i/dt = −Σ_j a_ij X_ij (Hu² + gH²/2)_ij
//!             + g/2 Σ_j a_ij (X_ij H_ij − 2 H̄_i X̄_i) H_ij (1 − X_ij)
//!             + g H̄_i² X̄_i (1 − X̃_i) Σ_j a_ij,
//!
//! with the upwind averages of the paper (X_ij, H_ij: the upwind particle's X and H for the
//! pair's mass flux, ties to the left), H̄_i = H_i, X̃_i = h_i/H_i, and X̄_i from eq. (9) **as
//! corrected** in `shared/paper/NOTES.md` §1:
//!
//! X̄_i = ½ Σ_j ω_j X_ij² W'_ij / Σ_j ω_j (X_ij − X̃_i) W'_ij.
//!
//! (The printed (9) has (X̃_i − 1) Σ_j ω_j W'_ij in its denominator; with it the lake at rest
//! is kept only where Σ_j ω_j W'_ij = 0.) Where the denominator is exactly zero (X constant on
//! the stencil: flat bottom, or a particle upwind of all its pairs) any X̄_i gives the same
//! update; X̄_i = X̃_i is used (NOTES.md §2).
//!
//! (8) is evaluated as g/2 Σ_j a_ij X_ij H_ij Z_ij − g H̄_i X̄_i Σ_j a_ij (Z_ij − Z_i), which
//! is the same expression (H_ij(1 − X_ij) = Z_ij, H̄_i(1 − X̃_i) = Z_i) but exactly free of
//! X̄_i on a flat bottom; see [`Sph`] for why that matters.
//!
//! Properties, each tested in this crate:
//! - **lake at rest**: u = 0, H = const is a fixed point to round-off on any particle set
//!   where the denominator of (9) is non-zero; where it is zero, the residual is
//!   −g H² ω_i X_i² S_i with S_i = Σ_j ω_j W'_ij, zero on uniform particles with symmetric
//!   ghosts;
//! - **mass** Σ_i ω_i h_i is conserved to round-off: every pair term is antisymmetric;
//! - **momentum** Σ_i ω_i q_i is conserved on a flat bottom with periodic particles.
//!
//! On particles jittered far from uniform, the denominator of (9) gets close to zero and
//! X̄_i large: the scheme stays balanced for one step but is unstable (NOTES.md §6).
//!
//! # Past the paper (`shared/paper/BEYOND.md`)
//!
//! Everything hinges on S_i = Σ_j ω_j W'_ij: where it is not zero, (9) must absorb an
//! X̃_i S_i term, its denominator nearly vanishes and X̄_i blows up.
//!
//! - [`correct_weights`] replaces a_ij by 2 C_ij, the antisymmetric weights closest to
//!   ω_i ω_j W'_ij (Kullback–Leibler) with Σ_j C_ij = 0 at every particle and one global
//!   first-moment condition; every weight keeps the sign of W'. Computed once per particle
//!   set by Newton's method on a convex dual, in the float type (it converges at 113 bits).
//!   With them the paper's scheme and the two below keep the lake at rest on disordered
//!   particles ([`Particles::jittered`]). Caveat: prescribed volumes that do not match the
//!   positions cannot be made *locally* first-order consistent with sign-preserving weights;
//!   only the global moment is imposed.
//! - [`SphHu`]: the same mass flux with a division-free pairwise source
//!   g Σ_j A_ij (Z_i h_ij − Z_ij h_i): lake at rest exact wherever S_i = 0, no X̄_i; on
//!   uniform particles with ℓ = Δx it is the finite-volume hydrostatic-upwind scheme.
//! - [`SphFwb`]: a pairwise hydrodynamic reconstruction exact at every steady state, moving
//!   or at rest, where S_i = 0; clip and cut-offs in [`FwbParameters`]. Caveats: no entropy
//!   proof, the discharge error alone cannot see a state on the wrong branch (check the
//!   Bernoulli head and the depth too), and G1's discrete state differs from the sampled
//!   exact one near the crest.
//!
//! # Dry land
//!
//! [`SphHr`] (`sph-hr`) takes dry particles (h = 0), shorelines and emerged topography: a
//! pairwise hydrostatic reconstruction (Audusse et al. 2004) that keeps h ≥ 0 under CFL ≤ ½
//! with a positivity preserving flux, conserves mass, and keeps a lake at rest, wet or dry
//! at each particle, wherever the signed row sums S_i vanish. The paper's operator, [`SphHu`]
//! and [`SphFwb`] refuse dry particles ([`SpatialOperator::dry_states`]): the paper's
//! reformulation works with X = h/H and needs H = h + Z > 0, and none of them has a
//! positivity proof (sph-fwb divides by h_L² h_R²).
//!
//! [`SphHr2`] (`sph-hr2`) is the same reconstruction at second order in space: minmod
//! slopes of h, H and u at every particle, face states at the middle of each pair (clamped
//! between the particle's value and the pair's middle), and a centred source between each
//! particle and its face. It keeps the same three properties, positivity under CFL ≤ ½ of
//! its own CFL length δ₂. On uniform particles its face states are those of the
//! finite-volume `hr2` (the source is split per pair instead of per cell), and on Thacker's
//! bowl it is as accurate (h L1 2.45e-3 after one period, against 2.37e-3).

//!
//! # One pair loop, on the line and in the plane
//!
//! A scheme is its pair physics alone ([`PairScheme`]: the node a particle offers its
//! pairs, one pair's terms, each side's share, the finish); [`PairOperator`] runs any of
//! them on a fixed cloud of a [`Geometry`]: the [`Line`] or the [`Plane`](plane::Plane),
//! with the pair sweep on any number of threads giving the same bits. A pair carries its
//! weight and its frame: a_LR and n = +1 on the line, c_LR and the unit normal n_LR in the
//! plane, where the flux is any 1D flux by rotation ([`wbsph_riemann::flux_rotated`]). The
//! schemes with a planar form are written once for both:
//! - [`SphHu`] (`sph-hu`): the lake at rest is exact where the **vector** row sums
//!   Σ_j c_ij n_ij vanish, which holds on a square lattice with mirror ghosts or periodic
//!   sides, and on any cloud with [`plane::correct_planar_weights`];
//! - [`Sph`] (`sph`): the paper's (8)–(9), in the plane with one X̄ per axis. A scalar X̄_i
//!   cannot cancel the two components of its residual (TWO-D.md); one per axis does,
//!   wherever (9)'s two denominators are not zero, but ties the scheme to the axes
//!   (invariant under quarter turns only);
//! - [`SphHr`] (`sph-hr`): the pairwise hydrostatic reconstruction in each pair's frame
//!   ([`hydrostatic_terms`]): dry particles and shorelines, positivity under CFL ≤ ½, the
//!   lake at rest with emerged ground where the vector row sums vanish;
//! - [`SphHr2`] (`sph-hr2`): the same pair physics as on the line at second order, on the
//!   plane's limited least-squares slopes ([`SlopeGeometry`]).
//!
//! [`SphFwb`] has no planar form yet: `PairOperator<T, Plane, _>` of it does not compile.

#![warn(missing_docs)]
// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod cloud;
mod jitter;
mod lanes;
mod line_grading;
mod operator;
mod pairs;
mod particles;
pub mod plane;
mod scale;
mod scheme;
mod schemes;
mod space;
mod spatial;
pub mod sweep;
mod weights;

pub use cloud::{Cloud, CloudError, GhostImage};
pub use jitter::VolumeKind;
pub use lanes::{Lanes, Share, Term};
pub use line_grading::LineGrading;
pub use operator::{
    HybridSph, LineOperator, OperatorError, PairOperator, DEFAULT_PARALLEL_FROM_PAIRS,
};
pub use pairs::{build_graded_pairs, build_pairs, Pair};
pub use particles::{ParticleError, Particles};
pub use scale::RoundoffScale;
pub use scheme::{
    minus, plus, signed, Accumulators, NodeInput, PairScheme, Particle, ParticleRates, Volume,
};
pub use schemes::{
    hydrostatic_pair, hydrostatic_terms, minmod, FluxTerms, FwbParameters, GravityConstants,
    Hydrostatic, Hydrostatic2, HydrostaticConstants, HydrostaticNode, HydrostaticTerms, LineTerms,
    PairwiseSource, PairwiseTerms, PaperScratch, PaperSource, PaperTerms, PointNode, PointOf,
    ReconstructedPair, SidedPairs, SidedScheme, SidedTerms, SlopeConstants, SlopeGeometry,
    SlopeNode, Slopes, Sph, SphFwb, SphHr, SphHr2, SphHu, SurfaceNode, SurfaceScheme,
    SurfaceScratch, SurfaceSource, SurfaceTerms, UpwindPair,
};
pub use space::{Components, Geometry, Line, LineState, PairOf, ParticleSet};
pub use spatial::{Rates, SpatialOperator};
pub use weights::{correct_weights, residuals, row_sums, Correction, WeightError, WeightKind};

#[cfg(test)]
mod tests;

// The README's examples are compiled and run as doctests, so they cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
