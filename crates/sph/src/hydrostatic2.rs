//! `sph-hr2`: the pairwise hydrostatic reconstruction of `sph-hr` at second order in space,
//! with MUSCL face states per pair (Audusse, Bouchut, Bristeau, Klein & Perthame, SIAM J.
//! Sci. Comput. 25, 2004, §3.2, carried over to particle pairs).

use crate::graph::PairGraph;
use crate::hydrostatic::check_nonnegative_weights;
use crate::operator::{checked_graph, kernel_graph};
use crate::{hydrostatic_pair, Cloud, OperatorError, Pair, Rates, SpatialOperator};
use wbsph_kernels::Kernel;
use wbsph_real::Real;
use wbsph_riemann::{desingularized_velocity, thin_layer_depth, NumericalFlux};

/// The hybrid SPH scheme with a second-order pairwise hydrostatic reconstruction, `sph-hr2`:
/// dry particles, shorelines and emerged topography like [`SphHr`](crate::SphHr), with
/// MUSCL face states at the middle of every pair. Use it with a second-order time
/// integrator (SSP-RK2); with explicit Euler it is second order in space only.
///
/// **Slopes.** At every particle i (ghosts included), for v = h, H = h + Z and u (u
/// desingularized below √ε), the minmod slope over the nearest particles on each side,
///
/// σ_i^v = minmod((v_{i+1} − v_i)/(x_{i+1} − x_i), (v_i − v_{i−1})/(x_i − x_{i−1})),
///
/// 0 at the two outermost particles of the cloud (the ghost layer is deeper than the pairs
/// reach, so no particle in a pair is outermost: checked when the operator is built).
///
/// **Face states.** For a pair (L, R), x_L < x_R, d = x_R − x_L and the pair's midpoint value
/// m^v = (v_L + v_R)/2 (one rounded value, shared by both sides),
///
/// v_L^f = v_L + σ_L^v d/2 clamped to the interval between v_L and m^v,
/// v_R^f = v_R − σ_R^v d/2 clamped to the interval between m^v and v_R,
///
/// and Z^f = H^f − h^f. On uniform particles with nearest-neighbour pairs the clamp never
/// binds (minmod is already at most the one-sided slopes) and the face states are those of
/// the finite-volume `hr2`. With longer pairs (ℓ > Δx, jittered particles) the clamp keeps
/// every face value between the particle's and the pair's middle.
///
/// **Rates.** With the [`hydrostatic_pair`] terms of the face states (flux F on the
/// reconstructed U*, pressure terms g/2 (h^f² − h*²)) and the pair weight a_LR ≥ 0,
///
/// ω_L dh_L/dt ∋ −a_LR F_h,   ω_R dh_R/dt ∋ +a_LR F_h,
///
/// ω_L dq_L/dt ∋ −a_LR (F_q + g/2 (h_L^f² − h_L*²) + g/2 (h_L + h_L^f) (Z_L^f − Z_L)),
///
/// ω_R dq_R/dt ∋ +a_LR (F_q + g/2 (h_R^f² − h_R*²) + g/2 (h_R + h_R^f) (Z_R^f − Z_R)).
///
/// The last term is the centred source of the bottom between the particle and its face,
/// the pair-by-pair form of `hr2`'s g/2 (h_{i−½+} + h_{i+½−}) (Z_{i+½−} − Z_{i−½+}).
///
/// **Lake at rest**, wet or dry at each particle (u = 0, h_i = max(0, H − Z_i)): wet
/// particles whose neighbours are all wet have σ^H = 0, and a wet particle next to a dry
/// one too (minmod of a zero and a positive difference), so H^f = H and Z^f − Z = h − h^f
/// (in floating point: H = h + Z to an ulp, so σ^H and the balance below to round-off);
/// the momentum term of each side is then g/2 (h^f² + (h + h^f)(h − h^f)) = g/2 h², that of
/// `sph-hr`, and the sum over pairs is −(g/2) h_i² S_i with the signed row sum S_i: zero on
/// uniform particles with mirror ghosts and, to round-off, with corrected weights. A dry
/// particle has σ^h = 0 (its one-sided differences in h have opposite signs or vanish), so
/// h^f = 0 on all its pairs; its H face lies between its own H = Z, above the water, and
/// the pair's middle, and the wet side's face at or below that middle, so Z* ≥ m^H ≥ H_wet^f
/// and both reconstructed depths are 0: no mass moves, and a dry particle stays exactly dry.
///
/// **Positivity** (h ≥ 0 after every Euler step, hence after every SSP-RK step) holds under
///
/// Δt λ ≤ ½ δ₂,   δ₂ = min_i 2 ω_i / K_i,   K_i = Σ_j a_ij + max(A_i⁻, A_i⁺) / (2 d_i),
///
/// with A_i^± = Σ_{j right (left) of i} a_ij |x_j − x_i| and d_i the distance to the nearer of
/// the particles next to i: CFL ≤ ½ with this operator's [`cfl_length`](SpatialOperator::cfl_length)
/// δ₂ (0.8 times `sph-hr`'s δ on uniform particles). *Proof.* minmod bounds the slope on the
/// side where h descends, |σ_i^h| ≤ h_i/d_i (the neighbour there has h ≥ 0); the clamp puts
/// h_ij^f in [0, h_i] on the pairs where h descends and at most h_i + |σ_i^h| d_ij/2 on those
/// where it rises, which all lie on one side. So Σ_j a_ij h_ij^f ≤ h_i K_i. A positivity
/// preserving flux takes at most a_ij λ h_ij* ≤ a_ij λ h_ij^f from i through a pair, hence
/// ω_i h_i^{n+1} ≥ h_i (ω_i − Δt λ K_i) ≥ 0. Nothing is clipped.
///
/// **Mass** is conserved: every pair gives to one particle what it takes from the other.
#[derive(Debug, Clone)]
pub struct SphHr2<T, F> {
    graph: PairGraph<T>,
    flux: F,
    gravity: T,
    half_gravity: T,
    thin: T,
    /// δ₂ (see the type's doc).
    cfl_length: T,
}

/// Storage and results of [`SphHr2::evaluate`].
#[derive(Debug, Clone)]
pub struct Hydrostatic2Evaluation<T> {
    velocity: Vec<T>,
    surface: Vec<T>,
    /// (σ^h, σ^H, σ^u) at every cloud index.
    slopes: Vec<[T; 3]>,
    mass: Vec<T>,
    momentum: Vec<T>,
    dh: Vec<T>,
    dq: Vec<T>,
    max_speed: T,
}

impl<T: Real> Rates<T> for Hydrostatic2Evaluation<T> {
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

/// minmod(a, b): the argument of smaller magnitude if both have the same sign, else 0 (the
/// slope limiter of `sph-hr2` and of the finite-volume `hr2`).
pub fn minmod<T: Real>(a: T, b: T) -> T {
    let zero = T::zero();
    if a > zero && b > zero {
        a.min(b)
    } else if a < zero && b < zero {
        a.max(b)
    } else {
        zero
    }
}

/// v + offset, clamped to the closed interval between `v` and `middle`.
fn face<T: Real>(v: &T, offset: T, middle: &T) -> T {
    let value = offset + v;
    let (low, high) = if v <= middle {
        (v, middle)
    } else {
        (middle, v)
    };
    value.max(low.clone()).min(high.clone())
}

impl<T: Real, F: NumericalFlux> SphHr2<T, F> {
    /// Builds the pairs of `cloud` for `kernel` and ℓ = `ell` with the paper's weights. The
    /// cloud's ghosts must reach past the pairs (see [`with_pairs`](Self::with_pairs)).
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
    /// Every weight must be ≥ 0 (positivity needs it), and no particle of a pair may be one
    /// of the cloud's two outermost (its slope needs a neighbour on each side; at a wall
    /// the ghosts' slopes must mirror the real ones', so the ghosts should reach one
    /// particle spacing past the pairs: `wbsph_swe::ModelSpec` lays them over 2κℓ).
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
        let n = graph.cloud.len();
        if let Some((pair, p)) =
            (graph.pairs.iter().enumerate()).find(|(_, p)| p.left == 0 || p.right + 1 == n)
        {
            return Err(OperatorError::GhostsTooShallow {
                pair,
                left: p.left,
                right: p.right,
                len: n,
            });
        }
        let cfl_length = positivity_length(&graph);
        let mut half_gravity = gravity.clone();
        half_gravity.halve();
        Ok(Self {
            graph,
            flux,
            half_gravity,
            gravity,
            thin: thin_layer_depth(),
            cfl_length,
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
    pub fn evaluate(&self, h: &[T], q: &[T], z: &[T], eval: &mut Hydrostatic2Evaluation<T>) {
        let cloud = &self.graph.cloud;
        let n = cloud.len();
        assert!(
            h.len() == n && q.len() == n && z.len() == n && eval.mass.len() == n,
            "state length != cloud length"
        );
        let zero = T::zero();
        for i in 0..n {
            eval.velocity[i] = desingularized_velocity(&h[i], &q[i], &self.thin);
            eval.surface[i] = h[i].clone() + &z[i];
            eval.mass[i].clone_from(&zero);
            eval.momentum[i].clone_from(&zero);
        }
        let x = cloud.positions();
        for i in 0..n {
            eval.slopes[i] = if i == 0 || i + 1 == n {
                [zero.clone(), zero.clone(), zero.clone()]
            } else {
                let (right, left) = (x[i + 1].clone() - &x[i], x[i].clone() - &x[i - 1]);
                let slope = |v: &[T]| {
                    minmod(
                        (v[i + 1].clone() - &v[i]) / &right,
                        (v[i].clone() - &v[i - 1]) / &left,
                    )
                };
                [slope(h), slope(&eval.surface), slope(&eval.velocity)]
            };
        }
        let mut speed = zero.clone();
        let (u, surface, slopes) = (&eval.velocity, &eval.surface, &eval.slopes);
        for pair in &self.graph.pairs {
            let (l, r) = (pair.left, pair.right);
            let mut half = x[r].clone() - &x[l];
            half.halve();
            // Face states: [h, H, u] of each side at the pair's middle.
            let values = |k: usize| [&h[k], &surface[k], &u[k]];
            let (vl, vr) = (values(l), values(r));
            let faces: [(T, T); 3] = core::array::from_fn(|c| {
                let mut middle = vl[c].clone() + vr[c];
                middle.halve();
                (
                    face(vl[c], slopes[l][c].clone() * &half, &middle),
                    face(vr[c], -(slopes[r][c].clone() * &half), &middle),
                )
            });
            let [(hl, hr), (surface_l, surface_r), (ul, ur)] = faces;
            let zl = surface_l - &hl;
            let zr = surface_r - &hr;
            let terms = hydrostatic_pair(
                &self.flux,
                &self.gravity,
                &self.half_gravity,
                (&hl, &ul, &zl),
                (&hr, &ur, &zr),
            );
            // The centred source between each particle and its face.
            let source_l = self.half_gravity.clone() * (hl + &h[l]) * (zl - &z[l]);
            let source_r = self.half_gravity.clone() * (hr + &h[r]) * (zr - &z[r]);
            let a = &pair.weight;
            let mass = a.clone() * &terms.mass;
            if cloud.is_real(l) {
                eval.mass[l] += &mass;
                eval.momentum[l] += &(a.clone() * (terms.momentum_left + source_l));
            }
            if cloud.is_real(r) {
                eval.mass[r] -= &mass;
                eval.momentum[r] -= &(a.clone() * (terms.momentum_right + source_r));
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
            let volume = &cloud.volumes()[i];
            eval.dh[i] = -(eval.mass[i].clone() / volume);
            eval.dq[i] = -(eval.momentum[i].clone() / volume);
        }
    }
}

/// δ₂ = min over real i of 2 ω_i / K_i, K_i = Σ_j a_ij + max(A_i⁻, A_i⁺)/(2 d_i) (see
/// [`SphHr2`]).
fn positivity_length<T: Real>(graph: &PairGraph<T>) -> T {
    let cloud = &graph.cloud;
    let (x, n) = (cloud.positions(), cloud.len());
    let zero = T::zero();
    // Per cloud index: Σ_j a_ij, A⁻ (pairs to the left), A⁺ (pairs to the right).
    let mut sums = vec![[zero.clone(), zero.clone(), zero.clone()]; n];
    for p in &graph.pairs {
        let reach = p.weight.clone() * (x[p.right].clone() - &x[p.left]);
        sums[p.left][0] += &p.weight;
        sums[p.left][2] += &reach;
        sums[p.right][0] += &p.weight;
        sums[p.right][1] += &reach;
    }
    let two = T::from_int(2);
    cloud
        .real()
        .map(|i| {
            // A real particle has a neighbour on each side (the ghosts reach past the pairs).
            let nearest = (x[i + 1].clone() - &x[i]).min(x[i].clone() - &x[i - 1]);
            let [total, left, right] = &sums[i];
            let k = left.clone().max(right.clone()) / (two.clone() * nearest) + total;
            two.clone() * &cloud.volumes()[i] / k
        })
        .reduce(|a, b| a.min(b))
        .expect("a cloud has real particles")
}

impl<T: Real, F: NumericalFlux> SpatialOperator<T> for SphHr2<T, F> {
    type Workspace = Hydrostatic2Evaluation<T>;
    fn name(&self) -> &'static str {
        "sph-hr2"
    }
    fn cloud(&self) -> &Cloud<T> {
        &self.graph.cloud
    }
    fn gravity(&self) -> &T {
        &self.gravity
    }
    fn cfl_length(&self) -> &T {
        &self.cfl_length
    }
    fn dry_states(&self) -> bool {
        self.flux.positivity_preserving()
    }
    fn dry_capable(&self) -> bool {
        true
    }
    fn workspace(&self) -> Hydrostatic2Evaluation<T> {
        let n = self.graph.cloud.len();
        let z = T::zero();
        Hydrostatic2Evaluation {
            velocity: vec![z.clone(); n],
            surface: vec![z.clone(); n],
            slopes: vec![[z.clone(), z.clone(), z.clone()]; n],
            mass: vec![z.clone(); n],
            momentum: vec![z.clone(); n],
            dh: vec![z.clone(); n],
            dq: vec![z.clone(); n],
            max_speed: z,
        }
    }
    fn evaluate(&self, h: &[T], q: &[T], z: &[T], workspace: &mut Hydrostatic2Evaluation<T>) {
        SphHr2::evaluate(self, h, q, z, workspace)
    }
}
