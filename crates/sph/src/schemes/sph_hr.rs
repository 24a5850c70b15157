//! `sph-hr`: the hybrid SPH scheme with a pairwise hydrostatic reconstruction (Audusse,
//! Bouchut, Bristeau, Klein & Perthame, SIAM J. Sci. Comput. 25, 2004, applied per pair):
//! positivity preserving, well balanced with dry particles and shorelines, conservative.

use super::sided::{SidedPairs, SidedScheme, SidedTerms};
use super::surface::GravityConstants;
use crate::scheme::NodeInput;
use crate::space::{Components, Geometry, Line};
use wbsph_real::Real;
use wbsph_riemann::{desingularized_velocity, thin_layer_depth, NumericalFlux};

/// What the hydrostatic reconstruction of one pair (L, R) contributes: the mass flux from L
/// to R and the momentum flux each side sees (the pressure correction included).
#[derive(Debug, Clone, PartialEq)]
pub struct HydrostaticTerms<T> {
    /// f_h(U_L*, U_R*), clamped so that a side whose reconstructed depth is 0 receives and
    /// never gives (see [`hydrostatic_pair`]).
    pub mass: T,
    /// f_q(U_L*, U_R*) + g/2 (h_L² − h_L*²): what the left particle loses.
    pub momentum_left: T,
    /// f_q(U_L*, U_R*) + g/2 (h_R² − h_R*²): what the right particle gains.
    pub momentum_right: T,
    /// The flux's wave speed on the reconstructed states, for the CFL condition.
    pub max_speed: T,
}

/// Audusse's hydrostatic reconstruction of the pair (L, R) on the line, each side given as
/// (h, u, Z) with L the particle at smaller x: [`hydrostatic_terms`] on the line (the pair
/// physics of [`SphHr`], here by itself for finite volumes: `wbsph-fv`'s `hr` and `hr2` call
/// it per interface).
pub fn hydrostatic_pair<T: Real, F: NumericalFlux>(
    flux: &F,
    g: &T,
    half_g: &T,
    (h_l, u_l, z_l): (&T, &T, &T),
    (h_r, u_r, z_r): (&T, &T, &T),
) -> HydrostaticTerms<T> {
    let left = (h_l, core::array::from_ref(u_l), z_l);
    let right = (h_r, core::array::from_ref(u_r), z_r);
    let SidedTerms {
        mass,
        momentum_left: [momentum_left],
        momentum_right: [momentum_right],
        speed,
    } = hydrostatic_terms::<T, Line, F>(flux, (g, half_g), left, right, &());
    HydrostaticTerms {
        mass,
        momentum_left,
        momentum_right,
        max_speed: speed,
    }
}

/// Audusse's hydrostatic reconstruction of the pair (L, R) in the pair's frame, each side
/// given as (h, u, Z) with u per axis, for any [`Geometry`] (unweighted: the pair loop
/// multiplies by 2c_LR):
///
/// Z* = max(Z_L, Z_R),   h_L* = max(0, h_L + Z_L − Z*),   h_R* = max(0, h_R + Z_R − Z*),
///
/// U_K* = (h_K*, h_K* u_K), F = F(U_L*, U_R*; n_LR) with any numerical flux on (h, q): on the
/// line the flux itself (n = +1), in the plane the flux on the normal components u·n with
/// the tangential velocity upwinded, rotated back ([`Geometry::depth_flux`]); and the
/// momentum terms F_q + g/2 (h_K² − h_K*²) n_LR (`half_g` = g/2).
///
/// On a lake at rest (u = 0, h + Z = H where wet, h = 0 where dry) the two reconstructed
/// states are equal, so a consistent flux returns (0, g h*²/2 n) and each side's momentum
/// term is g h_K²/2 n: the pair only transmits the hydrostatic pressure of each particle's
/// own depth, which is 0 for a dry particle. A wet particle facing a dry bank above its level
/// (Z* ≥ H) sees h* = 0 on both sides, hence no mass flux at all: a wall.
///
/// If a reconstructed depth is 0 that side cannot give mass: exactly, a positivity
/// preserving flux gives f_h ≤ 0 when h_L* = 0 and f_h ≥ 0 when h_R* = 0, but its formula can
/// round the other way (HLL, written centrally, subtracts two terms of opposite signs). The
/// mass flux is therefore clamped to the sign the exact value has: both particles see the
/// same clamped value, so mass is still conserved, and only round-off is changed. With both
/// reconstructed depths positive nothing is clamped.
pub fn hydrostatic_terms<T: Real, G: Geometry, F: NumericalFlux>(
    flux: &F,
    (g, half_g): (&T, &T),
    (h_l, u_l, z_l): (&T, &G::Vector<T>, &T),
    (h_r, u_r, z_r): (&T, &G::Vector<T>, &T),
    frame: &G::Frame<T>,
) -> SidedTerms<T, G> {
    let zero = T::zero();
    let z_star = z_l.clone().max(z_r.clone());
    let depth_l = (h_l.clone() + z_l - &z_star).max(zero.clone());
    let depth_r = (h_r.clone() + z_r - &z_star).max(zero.clone());
    let (dry_l, dry_r) = (depth_l == zero, depth_r == zero);
    let pressure_l = half_g.clone() * (h_l.square() - depth_l.square());
    let pressure_r = half_g.clone() * (h_r.square() - depth_r.square());
    let (mut mass, momentum, speed) = G::depth_flux(flux, (depth_l, u_l), (depth_r, u_r), frame, g);
    if dry_l && mass > zero {
        mass = zero.clone();
    }
    if dry_r && mass < zero {
        mass = zero;
    }
    let mut momentum_left = momentum.clone();
    G::add_along_normal(&mut momentum_left, &pressure_l, frame);
    let mut momentum_right = momentum;
    G::add_along_normal(&mut momentum_right, &pressure_r, frame);
    SidedTerms {
        mass,
        momentum_left,
        momentum_right,
        speed,
    }
}

/// The hybrid SPH scheme with a pairwise hydrostatic reconstruction, `sph-hr`, on the line
/// and in the plane: the scheme that takes **dry particles** (h = 0), shorelines and emerged
/// topography. With the pair weights 2c_LR ≥ 0 (a_LR = 2 ω_L ω_R W'_LR on the line, or the
/// corrected weights, which keep the sign of W'; in the plane the kernel's or the corrected
/// c_LR, both ≥ 0), the pair's unit normal n_LR (+1 on the line) and, for every pair, the
/// [`hydrostatic_terms`] in the pair's frame:
///
/// ω_L dh_L/dt ∋ −2c_LR F_h,   ω_R dh_R/dt ∋ +2c_LR F_h,
///
/// ω_L dq_L/dt ∋ −2c_LR (F_q + g/2 (h_L² − h_L*²) n_LR),
/// ω_R dq_R/dt ∋ +2c_LR (F_q + g/2 (h_R² − h_R*²) n_LR).
///
/// On uniform particles with ℓ = Δx and the cubic spline (nearest neighbours, a = 1) this is
/// the finite-volume hydrostatic reconstruction of `wbsph-fv` (the same numbers up to the
/// round-off of a, which is 1 only to within an ε); both call [`hydrostatic_terms`].
///
/// **Velocity.** u_i = q_i/h_i per axis, desingularized below the thin-layer depth √ε of
/// the type ([`desingularized_velocity`]): no division by a vanishing depth, u = 0 where dry.
///
/// **Mass** is conserved to round-off: every pair gives to one particle what it takes from
/// the other.
///
/// **Positivity** (h ≥ 0 after every Euler step, hence after every SSP-RK step, which is a
/// convex combination of Euler steps) holds under the CFL condition
///
/// Δt λ ≤ ½ δ, δ = min_i ω_i / Σ_j c_ij (= min_i 2 ω_i / Σ_j |a_ij| on the line),
/// λ = max over pairs of the flux's wave speed,
///
/// i.e. CFL ≤ ½ with the time step of `wbsph-swe` (Δt = CFL δ / λ), for a positivity
/// preserving flux ([`NumericalFlux::positivity_preserving`]: HLL, Rusanov, Godunov).
/// *Proof.* Such a flux satisfies f_h(U_a, U_b) ≤ λ h_a and −f_h(U_a, U_b) ≤ λ h_b (for HLL:
/// f_h = s_R (u_a − s_L) h_a/(s_R − s_L) − s_L (s_R − u_b) h_b/(s_R − s_L) in the subsonic case,
/// whose second term is ≤ 0, and u_a − s_L ≤ s_R − s_L); in the plane this is the normal
/// problem's flux, whose speeds bound λ. Every pair therefore takes at most
/// 2c_ij λ h_i* ≤ 2c_ij λ h_i from particle i (h_i* ≤ h_i), so
/// h_i^{n+1} ≥ h_i (1 − 2 Δt λ Σ_j c_ij / ω_i) ≥ h_i (1 − 2 CFL) ≥ 0. Nothing is clipped; a
/// particle with h_i = 0 has h_i* = 0 in all its pairs and only receives. The clamp in
/// [`hydrostatic_terms`] makes the dry case hold in floating point too.
///
/// **Lake at rest**, wet or dry at each particle (u = 0, h_i = max(0, H − Z_i)): every pair's
/// mass flux is 0 (equal reconstructed states, no tangential velocity) and particle i's
/// momentum terms sum to −g h_i² S_i with S_i = Σ_j c_ij n_ij the vector row sum of the
/// weights (on the line −(g/2) h_i² times the signed row sum of the a_ij). It is zero on
/// uniform particles with mirror ghosts, on lattices, and to round-off with corrected
/// weights on any particles; dry particles get exactly zero (h_i = 0, and every flux with
/// them is between two dry reconstructed states), so they stay exactly dry.
///
/// Caveats: first order; a pair of wet particles whose kernel support spans a dry particle
/// between them (ℓ > Δx) exchanges water across it as long as both are above the higher of
/// their own two bottoms; at rest this is balanced all the same. In the plane the momentum
/// terms of a pair are each rounded on their own, so the lake at rest holds to round-off
/// (a multiple of ε g h² Σ_j c_ij per step), not to the last bit.
pub type SphHr<F> = SidedScheme<F, Hydrostatic>;

/// The first-order pairwise hydrostatic reconstruction of [`SphHr`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Hydrostatic;

/// g, g/2 and the thin-layer depth √ε at the run's precision.
#[derive(Debug, Clone)]
pub struct HydrostaticConstants<T> {
    /// g and g/2.
    pub gravity: GravityConstants<T>,
    /// h_ε = √ε.
    pub thin: T,
}

impl<T: Real> HydrostaticConstants<T> {
    /// The constants of gravity `g`.
    pub fn new(g: &T) -> Self {
        Self {
            gravity: GravityConstants::new(g),
            thin: thin_layer_depth(),
        }
    }
}

/// A particle's h_i, its desingularized velocity u_i (per axis) and Z_i.
#[derive(Debug, Clone)]
pub struct HydrostaticNode<T: Real, G: Geometry = Line> {
    depth: T,
    velocity: G::Vector<T>,
    bottom: T,
}

impl<T: Real, G: Geometry> SidedPairs<T, G> for Hydrostatic {
    const NAME: &'static str = "sph-hr";
    const DRY_CAPABLE: bool = true;
    type Node = HydrostaticNode<T, G>;
    type Constants = HydrostaticConstants<T>;

    fn constants(&self, g: &T, _cloud: &G::Cloud<T>) -> HydrostaticConstants<T> {
        HydrostaticConstants::new(g)
    }

    fn node(&self) -> HydrostaticNode<T, G> {
        HydrostaticNode {
            depth: T::zero(),
            velocity: G::Vector::from_fn(|_| T::zero()),
            bottom: T::zero(),
        }
    }

    #[inline]
    fn prepare(
        &self,
        c: &HydrostaticConstants<T>,
        node: &mut HydrostaticNode<T, G>,
        input: NodeInput<'_, T, G>,
    ) {
        let discharge = input.discharge.as_slice();
        for (u, q) in node.velocity.as_mut_slice().iter_mut().zip(discharge) {
            *u = desingularized_velocity(input.depth, q, &c.thin);
        }
        node.depth.clone_from(input.depth);
        node.bottom.clone_from(input.bottom);
    }

    fn pair<F: NumericalFlux>(
        &self,
        flux: &F,
        c: &HydrostaticConstants<T>,
        link: &G::Link<T>,
        (l, r): (&HydrostaticNode<T, G>, &HydrostaticNode<T, G>),
        tmp: &mut T,
        out: &mut SidedTerms<T, G>,
    ) {
        *out = hydrostatic_terms::<T, G, F>(
            flux,
            (&c.gravity.g, &c.gravity.half_g),
            (&l.depth, &l.velocity, &l.bottom),
            (&r.depth, &r.velocity, &r.bottom),
            G::frame(link),
        );
        out.weigh(G::doubled_weight(link, tmp));
    }
}
