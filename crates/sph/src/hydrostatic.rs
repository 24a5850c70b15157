//! `sph-hr`: the hybrid SPH scheme with a pairwise hydrostatic reconstruction (Audusse,
//! Bouchut, Bristeau, Klein & Perthame, SIAM J. Sci. Comput. 25, 2004, applied per pair):
//! positivity preserving, well balanced with dry particles and shorelines, conservative.

use crate::graph::PairGraph;
use crate::operator::{checked_graph, kernel_graph};
use crate::{Cloud, OperatorError, Pair, Rates, SpatialOperator};
use wbsph_kernels::Kernel;
use wbsph_real::Real;
use wbsph_riemann::{desingularized_velocity, thin_layer_depth, NumericalFlux, State};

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

/// Audusse's hydrostatic reconstruction of the pair (L, R), each side given as
/// (h, u, Z) with L the particle at smaller x:
///
/// Z* = max(Z_L, Z_R),   h_L* = max(0, h_L + Z_L − Z*),   h_R* = max(0, h_R + Z_R − Z*),
///
/// U_K* = (h_K*, h_K* u_K), F = f(U_L*, U_R*) with any numerical flux on (h, q), and the
/// momentum terms F_q + g/2 (h_K² − h_K*²) (`half_g` = g/2).
///
/// On a lake at rest (u = 0, h + Z = H where wet, h = 0 where dry) the two reconstructed
/// states are equal, so a consistent flux returns (0, g h*²/2) and each side's momentum term
/// is g h_K²/2: the pair only transmits the hydrostatic pressure of each particle's own
/// depth, which is 0 for a dry particle. A wet particle facing a dry bank above its level
/// (Z* ≥ H) sees h* = 0 on both sides, hence no mass flux at all: a wall.
///
/// If a reconstructed depth is 0 that side cannot give mass: exactly, a positivity
/// preserving flux gives f_h ≤ 0 when h_L* = 0 and f_h ≥ 0 when h_R* = 0, but its formula can
/// round the other way (HLL, written centrally, subtracts two terms of opposite signs). The
/// mass flux is therefore clamped to the sign the exact value has: both particles see the
/// same clamped value, so mass is still conserved, and only round-off is changed. With both
/// reconstructed depths positive nothing is clamped.
pub fn hydrostatic_pair<T: Real, F: NumericalFlux>(
    flux: &F,
    g: &T,
    half_g: &T,
    (h_l, u_l, z_l): (&T, &T, &T),
    (h_r, u_r, z_r): (&T, &T, &T),
) -> HydrostaticTerms<T> {
    let zero = T::zero();
    let z_star = z_l.clone().max(z_r.clone());
    let depth_l = (h_l.clone() + z_l - &z_star).max(zero.clone());
    let depth_r = (h_r.clone() + z_r - &z_star).max(zero.clone());
    let left = State::from_depth_velocity(depth_l, u_l.clone());
    let right = State::from_depth_velocity(depth_r, u_r.clone());
    let f = flux.flux(&left, &right, g);
    let mut mass = f.mass;
    if left.h == zero && mass > zero {
        mass = zero.clone();
    }
    if right.h == zero && mass < zero {
        mass = zero;
    }
    let pressure_l = half_g.clone() * (h_l.square() - left.h.square());
    let pressure_r = half_g.clone() * (h_r.square() - right.h.square());
    HydrostaticTerms {
        momentum_left: f.momentum.clone() + pressure_l,
        momentum_right: f.momentum + pressure_r,
        mass,
        max_speed: f.max_speed,
    }
}

/// Every pair weight a_LR ≥ 0, which the positivity proofs of `sph-hr` and `sph-hr2` need;
/// else the error names the first pair that is not.
pub(crate) fn check_nonnegative_weights<T: Real>(
    graph: &PairGraph<T>,
) -> Result<(), OperatorError> {
    match (graph.pairs.iter().enumerate()).find(|(_, p)| p.weight < T::zero()) {
        Some((pair, p)) => Err(OperatorError::NegativeWeight {
            pair,
            left: p.left,
            right: p.right,
            weight: p.weight.to_string(),
        }),
        None => Ok(()),
    }
}

/// The hybrid SPH scheme with a pairwise hydrostatic reconstruction, `sph-hr`: the scheme
/// that takes **dry particles** (h = 0), shorelines and emerged topography. With the pair
/// weights a_LR ≥ 0 (the paper's 2 ω_L ω_R W'_LR, or the corrected weights, which keep the
/// sign of W') and, for every pair, the [`hydrostatic_pair`] terms:
///
/// ω_L dh_L/dt ∋ −a_LR F_h,   ω_R dh_R/dt ∋ +a_LR F_h,
///
/// ω_L dq_L/dt ∋ −a_LR (F_q + g/2 (h_L² − h_L*²)),   ω_R dq_R/dt ∋ +a_LR (F_q + g/2 (h_R² − h_R*²)).
///
/// On uniform particles with ℓ = Δx and the cubic spline (nearest neighbours, a = 1) this is
/// the finite-volume hydrostatic reconstruction of `wbsph-fv` (the same numbers up to the
/// round-off of a, which is 1 only to within an ε); both call [`hydrostatic_pair`].
///
/// **Velocity.** u_i = q_i/h_i, desingularized below the thin-layer depth √ε of the type
/// ([`desingularized_velocity`]): no division by a vanishing depth, u = 0 where dry.
///
/// **Mass** is conserved to round-off: every pair gives to one particle what it takes from
/// the other.
///
/// **Positivity** (h ≥ 0 after every Euler step, hence after every SSP-RK step, which is a
/// convex combination of Euler steps) holds under the CFL condition
///
/// Δt λ ≤ ½ δ, δ = min_i 2 ω_i / Σ_j |a_ij|, λ = max over pairs of the flux's wave speed,
///
/// i.e. CFL ≤ ½ with the time step of `wbsph-swe` (Δt = CFL δ / λ), for a positivity
/// preserving flux ([`NumericalFlux::positivity_preserving`]: HLL, Rusanov, Godunov).
/// *Proof.* Such a flux satisfies f_h(U_a, U_b) ≤ λ h_a and −f_h(U_a, U_b) ≤ λ h_b (for HLL:
/// f_h = s_R (u_a − s_L) h_a/(s_R − s_L) − s_L (s_R − u_b) h_b/(s_R − s_L) in the subsonic case,
/// whose second term is ≤ 0, and u_a − s_L ≤ s_R − s_L). Every pair therefore takes at most
/// a_ij λ h_i* ≤ a_ij λ h_i from particle i (h_i* ≤ h_i), so
/// h_i^{n+1} ≥ h_i (1 − Δt λ Σ_j a_ij / ω_i) ≥ h_i (1 − 2 CFL) ≥ 0. Nothing is clipped; a
/// particle with h_i = 0 has h_i* = 0 in all its pairs and only receives. The clamp in
/// [`hydrostatic_pair`] makes the dry case hold in floating point too.
///
/// **Lake at rest**, wet or dry at each particle (u = 0, h_i = max(0, H − Z_i)): every pair's
/// mass flux is 0 and particle i's momentum terms sum to −(g/2) h_i² S_i with
/// S_i = Σ_{j: i = L} a_ij − Σ_{j: i = R} a_ji the signed row sum of the weights. It is zero
/// on uniform particles with mirror ghosts and, to round-off, with corrected weights on any
/// particles; dry particles get exactly zero (h_i = 0, and every flux with them is between
/// two dry reconstructed states), so they stay exactly dry.
///
/// Caveats: first order; a pair of wet particles whose kernel support spans a dry particle
/// between them (ℓ > Δx) exchanges water across it as long as both are above the higher of
/// their own two bottoms; at rest this is balanced all the same.
#[derive(Debug, Clone)]
pub struct SphHr<T, F> {
    graph: PairGraph<T>,
    flux: F,
    gravity: T,
    half_gravity: T,
    thin: T,
}

#[derive(Debug, Clone)]
struct Sums<T> {
    mass: T,
    momentum: T,
}

/// Storage and results of [`SphHr::evaluate`].
#[derive(Debug, Clone)]
pub struct HydrostaticEvaluation<T> {
    velocity: Vec<T>,
    sums: Vec<Sums<T>>,
    dh: Vec<T>,
    dq: Vec<T>,
    max_speed: T,
}

impl<T: Real> Rates<T> for HydrostaticEvaluation<T> {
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

impl<T: Real, F: NumericalFlux> SphHr<T, F> {
    /// Builds the pairs of `cloud` for `kernel` and ℓ = `ell` with the paper's weights.
    pub fn new<K: Kernel>(
        cloud: Cloud<T>,
        kernel: &K,
        ell: &T,
        flux: F,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        Self::on_graph(kernel_graph(cloud, kernel, ell, &gravity)?, flux, gravity)
    }

    /// The operator on given pairs (e.g. with [`correct_weights`](crate::correct_weights)).
    /// Every weight must be ≥ 0 (positivity needs it): a negative one is an error naming
    /// the pair.
    pub fn with_pairs(
        cloud: Cloud<T>,
        pairs: Vec<Pair<T>>,
        flux: F,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        let graph = checked_graph(cloud, pairs, &gravity, "the pairs given".to_owned())?;
        Self::on_graph(graph, flux, gravity)
    }

    fn on_graph(graph: PairGraph<T>, flux: F, gravity: T) -> Result<Self, OperatorError> {
        check_nonnegative_weights(&graph)?;
        let mut half_gravity = gravity.clone();
        half_gravity.halve();
        Ok(Self {
            graph,
            flux,
            half_gravity,
            gravity,
            thin: thin_layer_depth(),
        })
    }

    /// The pairs and their weights a_LR.
    pub fn pairs(&self) -> &[Pair<T>] {
        &self.graph.pairs
    }

    /// Evaluates dh/dt and dq/dt at every real particle (0 at ghosts).
    ///
    /// # Panics
    /// If a slice length differs from the cloud's.
    pub fn evaluate(&self, h: &[T], q: &[T], z: &[T], eval: &mut HydrostaticEvaluation<T>) {
        let cloud = &self.graph.cloud;
        let n = cloud.len();
        assert!(
            h.len() == n && q.len() == n && z.len() == n && eval.sums.len() == n,
            "state length != cloud length"
        );
        let zero = T::zero();
        for (i, (u, s)) in eval.velocity.iter_mut().zip(&mut eval.sums).enumerate() {
            *u = desingularized_velocity(&h[i], &q[i], &self.thin);
            s.mass.clone_from(&zero);
            s.momentum.clone_from(&zero);
        }
        let mut speed = zero.clone();
        let u = &eval.velocity;
        for pair in &self.graph.pairs {
            let (l, r) = (pair.left, pair.right);
            let terms = hydrostatic_pair(
                &self.flux,
                &self.gravity,
                &self.half_gravity,
                (&h[l], &u[l], &z[l]),
                (&h[r], &u[r], &z[r]),
            );
            let a = &pair.weight;
            let mass = a.clone() * &terms.mass;
            if cloud.is_real(l) {
                let sums = &mut eval.sums[l];
                sums.mass += &mass;
                sums.momentum += &(a.clone() * &terms.momentum_left);
            }
            if cloud.is_real(r) {
                let sums = &mut eval.sums[r];
                sums.mass -= &mass;
                sums.momentum -= &(a.clone() * &terms.momentum_right);
            }
            if terms.max_speed > speed {
                speed = terms.max_speed;
            }
        }
        eval.max_speed = speed;
        for i in 0..n {
            if !cloud.is_real(i) {
                eval.dh[i].clone_from(&zero);
                eval.dq[i].clone_from(&zero);
                continue;
            }
            let s = &eval.sums[i];
            let volume = &cloud.volumes()[i];
            eval.dh[i] = -(s.mass.clone() / volume);
            eval.dq[i] = -(s.momentum.clone() / volume);
        }
    }
}

impl<T: Real, F: NumericalFlux> SpatialOperator<T> for SphHr<T, F> {
    type Workspace = HydrostaticEvaluation<T>;
    fn name(&self) -> &'static str {
        "sph-hr"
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
    fn dry_states(&self) -> bool {
        self.flux.positivity_preserving()
    }
    fn dry_capable(&self) -> bool {
        true
    }
    fn workspace(&self) -> HydrostaticEvaluation<T> {
        let n = self.graph.cloud.len();
        let z = T::zero();
        HydrostaticEvaluation {
            velocity: vec![z.clone(); n],
            sums: vec![
                Sums {
                    mass: z.clone(),
                    momentum: z.clone(),
                };
                n
            ],
            dh: vec![z.clone(); n],
            dq: vec![z.clone(); n],
            max_speed: z,
        }
    }
    fn evaluate(&self, h: &[T], q: &[T], z: &[T], workspace: &mut HydrostaticEvaluation<T>) {
        SphHr::evaluate(self, h, q, z, workspace)
    }
}
