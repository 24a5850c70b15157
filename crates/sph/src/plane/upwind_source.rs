//! `sph-hu` in the plane: the hybrid SPH flux on the free surface through rotated fluxes, with
//! the division-free pairwise source (TWO-D.md).

use super::cloud::PlanarCloud;
use super::geometry::GeometryError;
use super::pairs::{build_planar_pairs, PlanarPair};
use super::spatial::{PlanarOperator, PlanarRates};
use crate::OperatorError;
use nalgebra::Vector2;
use rayon::prelude::*;
use wbsph_kernels::{Kernel, PlanarKernel};
use wbsph_real::Real;
use wbsph_riemann::{flux_rotated, NumericalFlux, PlanarState};

/// Pairs from which an evaluation runs on rayon's current pool (when it has several threads).
const PARALLEL_FROM_PAIRS: usize = 4096;

/// Why a planar operator could not be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanarOperatorError {
    /// ℓ, g, or a weight is invalid, or a particle has no neighbour.
    #[error(transparent)]
    Operator(#[from] OperatorError),
    /// The cloud's geometry (coincident particles).
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

/// The hybrid SPH scheme in the plane with the division-free pairwise source: with the
/// scalar pair weights c_ij (kernel: ω_i ω_j |∂W₂/∂r (r_ij)|, or corrected), unit vectors
/// n_ij, the free-surface states V = (H, H u), H = h + Z, X = h/H, the rotated flux
/// (F_H, F_Q)(V_i, V_j; n_ij) ([`flux_rotated`]) and the upwind particle's (h_ij, Z_ij, X_ij)
/// of the pair's mass flux (ties to the left particle of the pair):
///
/// ω_i dh_i/dt = −Σ_j 2 c_ij X_ij F_H,ij,
///
/// ω_i dq_i/dt = −Σ_j 2 c_ij X_ij F_Q,ij + g Σ_j c_ij (Z_i h_ij − Z_ij h_i) n_ij.
///
/// In 1D (n_ij = ±1, a_ij = 2 c_ij n_ij) this is [`SphHu`](crate::SphHu).
///
/// Where it is exact:
/// - **lake at rest** (u = 0, H constant): F_H = 0, F_Q = (g H²/2) n_ij, and the residual is
///   −g h_i H S_i / ω_i with the vector row sum S_i = Σ_j c_ij n_ij: zero to round-off where
///   S_i = 0, i.e. on a square lattice with mirror ghosts or periodic sides (by symmetry),
///   and on any cloud with [`correct_planar_weights`](super::correct_planar_weights). With
///   kernel weights on a disordered cloud S_i ≠ 0 and the lake moves.
/// - **mass** Σ_i ω_i h_i is conserved: each pair term is computed once and added to one
///   particle and subtracted from the other (a pair with a wall ghost has no partner: the
///   flux through a wall is zero at rest and mirror symmetric in motion).
/// - **momentum** Σ_i ω_i q_i is conserved on a flat bottom with periodic sides: the flux
///   terms cancel pairwise, and for Z ≡ c the source sums to
///   g c Σ_pairs c_ij n_ij (h_j − h_i) = −g c Σ_i h_i S_i, exactly zero for c = 0 and zero
///   to round-off wherever the row sums vanish.
/// - the same bits for any number of threads: each pair's terms are computed once into a
///   buffer, then every particle adds its pairs' terms in a fixed order;
/// - **rotation by 90°** gives the rotated result bit for bit (a cloud whose positions rotate
///   exactly, listed in the same order): the fluxes are quarter-turn invariant bit for bit
///   and so is the gather order (pairs grouped by their offset up to quarter turns).
#[derive(Debug, Clone)]
pub struct PlanarSphHu<T: Real, F> {
    cloud: PlanarCloud<T>,
    pairs: Vec<PlanarPair<T>>,
    /// For each real particle, its pairs grouped and ordered for the gather
    /// ([`GatherGroup`]).
    plan: Vec<Vec<GatherGroup>>,
    cfl_length: T,
    flux: F,
    gravity: T,
}

/// A pair seen from one of its particles: (pair index, whether the particle is its left one).
type Side = (u32, bool);

/// The pairs of one particle whose offsets d = x_j − x_i are the same vector up to quarter
/// turns: d = R^k d₀ with d₀ in the quadrant x > 0, y ≥ 0 and R the rotation by 90°. `even`
/// holds the k = 0, 2 members (d₀ and −d₀), `odd` the k = 1, 3 ones.
///
/// A particle adds its terms group by group, in the order of d₀ (lexicographic), each group
/// as (Σ even) + (Σ odd), every sum of at most two terms. Rotating the whole cloud by 90°
/// leaves every d₀ (so the group order) unchanged and swaps `even` and `odd`, and a sum of two
/// floats is commutative: the rotated run adds the same values in an equivalent order, and
/// gives the rotated result bit for bit. On a disordered cloud each group has one member and
/// the order is a fixed order of the offsets.
/// Each half holds at most two pairs (offsets d₀ and −d₀, or R d₀ and −R d₀: distinct
/// particles have distinct offsets), so the group is a fixed-size value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct GatherGroup {
    even: [Option<Side>; 2],
    odd: [Option<Side>; 2],
}

/// Puts `side` in the first free slot of `half`.
fn push_side(half: &mut [Option<Side>; 2], side: Side) {
    let slot = half
        .iter_mut()
        .find(|s| s.is_none())
        .expect("at most two pairs of one particle share an offset up to a half turn");
    *slot = Some(side);
}

/// d₀ and k of an offset d = R^k d₀ (see [`GatherGroup`]); exact: only negations and swaps.
fn quarter_turn_class<T: Real>(d: &Vector2<T>) -> ([T; 2], usize) {
    let (a, b) = (&d.x, &d.y);
    let zero = T::zero();
    if *a > zero && *b >= zero {
        ([a.clone(), b.clone()], 0)
    } else if *a <= zero && *b > zero {
        ([b.clone(), -a.clone()], 1)
    } else if *a < zero && *b <= zero {
        ([-a.clone(), -b.clone()], 2)
    } else {
        ([-b.clone(), a.clone()], 3)
    }
}

/// The gather plan of every real particle.
fn gather_plan<T: Real>(cloud: &PlanarCloud<T>, pairs: &[PlanarPair<T>]) -> Vec<Vec<GatherGroup>> {
    let n = cloud.real_len();
    let mut classes: Vec<Vec<([T; 2], usize, Side)>> = vec![Vec::new(); n];
    for (k, p) in pairs.iter().enumerate() {
        let (d0, turn) = quarter_turn_class(&p.offset);
        classes[p.left].push((d0, turn, (k as u32, true)));
        if cloud.is_real(p.right) {
            // Seen from R the offset is −d: the same d₀, two quarter turns further.
            let (d0, turn) = quarter_turn_class(&(-p.offset.clone()));
            classes[p.right].push((d0, turn, (k as u32, false)));
        }
    }
    classes
        .into_iter()
        .map(|mut list| {
            list.sort_by(|a, b| {
                (a.0[0].partial_cmp(&b.0[0]))
                    .unwrap_or(core::cmp::Ordering::Equal)
                    .then(
                        a.0[1]
                            .partial_cmp(&b.0[1])
                            .unwrap_or(core::cmp::Ordering::Equal),
                    )
                    .then(a.1.cmp(&b.1))
            });
            let mut groups: Vec<GatherGroup> = Vec::new();
            let mut last: Option<[T; 2]> = None;
            for (d0, turn, side) in list {
                if last.as_ref() != Some(&d0) {
                    groups.push(GatherGroup {
                        even: [None, None],
                        odd: [None, None],
                    });
                    last = Some(d0);
                }
                let group = groups.last_mut().expect("pushed above");
                if turn % 2 == 0 {
                    push_side(&mut group.even, side);
                } else {
                    push_side(&mut group.odd, side);
                }
            }
            groups.shrink_to_fit();
            groups
        })
        .collect()
}

/// Σ over `plan` of value(side), in the plan's order and grouping; value(side) is the term
/// as the particle sees it (signed).
fn gather_sum<T: Real>(plan: &[GatherGroup], value: impl Fn(Side) -> T) -> T {
    let half = |sides: &[Option<Side>; 2]| -> Option<T> {
        match sides {
            [Some(a), Some(b)] => Some(value(*a) + &value(*b)),
            [Some(a), None] | [None, Some(a)] => Some(value(*a)),
            [None, None] => None,
        }
    };
    let mut total = T::zero();
    for g in plan {
        let group = match (half(&g.even), half(&g.odd)) {
            (Some(a), Some(b)) => a + &b,
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => continue,
        };
        total += &group;
    }
    total
}

/// One pair's terms: computed once, gathered by both particles.
#[derive(Debug, Clone)]
struct PairTerms<T: Real> {
    /// 2 c X_up F_H.
    mass: T,
    /// 2 c X_up F_Q.
    momentum: [T; 2],
    /// c (Z_L h_up − Z_up h_L) n and c (Z_R h_up − Z_up h_R) n (R's source is minus it).
    source_left: [T; 2],
    source_right: [T; 2],
    speed: T,
}

#[derive(Debug, Clone)]
struct Node<T: Real> {
    surface: PlanarState<T>,
    fraction: T,
    depth: T,
    bottom: T,
}

/// Storage and results of [`PlanarSphHu::evaluate`].
#[derive(Debug, Clone)]
pub struct PlanarUpwindEvaluation<T: Real> {
    nodes: Vec<Node<T>>,
    terms: Vec<PairTerms<T>>,
    dh: Vec<T>,
    dqx: Vec<T>,
    dqy: Vec<T>,
    max_speed: T,
}

impl<T: Real> PlanarRates<T> for PlanarUpwindEvaluation<T> {
    fn dh(&self) -> &[T] {
        &self.dh
    }
    fn dqx(&self) -> &[T] {
        &self.dqx
    }
    fn dqy(&self) -> &[T] {
        &self.dqy
    }
    fn max_speed(&self) -> &T {
        &self.max_speed
    }
}

impl<T: Real, F: NumericalFlux> PlanarSphHu<T, F> {
    /// Builds the pairs of `cloud` for `kernel` and ℓ = `ell` with the kernel weights.
    pub fn new<K: Kernel>(
        cloud: PlanarCloud<T>,
        kernel: &PlanarKernel<T, K>,
        ell: &T,
        flux: F,
        gravity: T,
    ) -> Result<Self, PlanarOperatorError> {
        if !(ell.is_finite() && ell.gt_zero()) {
            return Err(OperatorError::SmoothingLength(ell.to_string()).into());
        }
        let pairs = build_planar_pairs(&cloud, kernel, ell)?;
        Self::with_pairs(cloud, pairs, flux, gravity)
    }

    /// The operator on given pairs (e.g. after
    /// [`correct_planar_weights`](super::correct_planar_weights)).
    pub fn with_pairs(
        cloud: PlanarCloud<T>,
        pairs: Vec<PlanarPair<T>>,
        flux: F,
        gravity: T,
    ) -> Result<Self, PlanarOperatorError> {
        if !(gravity.is_finite() && gravity.gt_zero()) {
            return Err(OperatorError::Gravity(gravity.to_string()).into());
        }
        if cloud.len() > u32::MAX as usize || pairs.len() > u32::MAX as usize {
            return Err(OperatorError::TooManyParticles(cloud.len()).into());
        }
        let n = cloud.real_len();
        for (k, p) in pairs.iter().enumerate() {
            let bad = p.left >= n || p.right >= cloud.len() || p.left >= p.right;
            if bad || !(p.weight.is_finite() && p.weight.ge_zero()) {
                return Err(OperatorError::NegativeWeight {
                    pair: k,
                    left: p.left,
                    right: p.right,
                    weight: p.weight.to_string(),
                }
                .into());
            }
        }
        let plan = gather_plan(&cloud, &pairs);
        // Σ_j c_ij in the gather order, so that δ (and Δt) are rotation invariant too.
        let reach_sum: Vec<T> = plan
            .iter()
            .map(|groups| gather_sum(groups, |(k, _)| pairs[k as usize].weight.clone()))
            .collect();
        let mut cfl_length: Option<T> = None;
        for (i, sum) in reach_sum.iter().enumerate() {
            if !sum.gt_zero() {
                let p = &cloud.positions()[i];
                return Err(OperatorError::Isolated {
                    index: i,
                    x: format!("({}, {})", p.x, p.y),
                    reach: "of the kernel".to_owned(),
                }
                .into());
            }
            let length = cloud.volumes()[i].clone() / sum;
            cfl_length = Some(match cfl_length {
                Some(c) => c.min(length),
                None => length,
            });
        }
        Ok(Self {
            cfl_length: cfl_length.expect("a cloud has real particles"),
            cloud,
            pairs,
            plan,
            flux,
            gravity,
        })
    }

    /// The pairs and their weights c_LR.
    pub fn pairs(&self) -> &[PlanarPair<T>] {
        &self.pairs
    }

    /// The numerical flux.
    pub fn flux(&self) -> &F {
        &self.flux
    }

    fn pair_terms(&self, p: &PlanarPair<T>, nodes: &[Node<T>], out: &mut PairTerms<T>) {
        let (l, r) = (&nodes[p.left], &nodes[p.right]);
        let f = flux_rotated(&self.flux, &l.surface, &r.surface, &p.normal, &self.gravity);
        let up = if f.mass.ge_zero() { l } else { r };
        let mut weight = p.weight.clone();
        weight.double();
        let wx = weight * &up.fraction;
        out.mass = wx.clone() * &f.mass;
        out.momentum = [wx.clone() * &f.momentum.x, wx * &f.momentum.y];
        let source = |i: &Node<T>| {
            let s =
                p.weight.clone() * (i.bottom.clone() * &up.depth - up.bottom.clone() * &i.depth);
            [s.clone() * &p.normal.x, s * &p.normal.y]
        };
        out.source_left = source(l);
        out.source_right = if self.cloud.is_real(p.right) {
            source(r)
        } else {
            [T::zero(), T::zero()]
        };
        out.speed = f.max_speed;
    }

    /// Evaluates dh/dt and dq/dt at every real particle (0 at ghosts).
    ///
    /// # Panics
    /// If a slice length differs from the cloud's.
    pub fn evaluate(
        &self,
        h: &[T],
        qx: &[T],
        qy: &[T],
        z: &[T],
        eval: &mut PlanarUpwindEvaluation<T>,
    ) {
        let n = self.cloud.len();
        assert!(
            h.len() == n && qx.len() == n && qy.len() == n && z.len() == n,
            "state length != cloud length"
        );
        let parallel = self.pairs.len() >= PARALLEL_FROM_PAIRS && rayon::current_num_threads() > 1;
        let set_node = |i: usize, node: &mut Node<T>| {
            let free_surface = h[i].clone() + &z[i];
            node.fraction = h[i].clone() / &free_surface;
            let velocity = if h[i].gt_zero() {
                Vector2::new(qx[i].clone() / &h[i], qy[i].clone() / &h[i])
            } else {
                Vector2::new(T::zero(), T::zero())
            };
            node.surface = PlanarState::from_depth_velocity(free_surface, velocity);
            node.depth.clone_from(&h[i]);
            node.bottom.clone_from(&z[i]);
        };
        if parallel {
            eval.nodes
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, node)| set_node(i, node));
            let nodes = &eval.nodes;
            (eval.terms.par_iter_mut().zip(&self.pairs))
                .for_each(|(t, p)| self.pair_terms(p, nodes, t));
        } else {
            eval.nodes
                .iter_mut()
                .enumerate()
                .for_each(|(i, node)| set_node(i, node));
            let nodes = &eval.nodes;
            (eval.terms.iter_mut().zip(&self.pairs))
                .for_each(|(t, p)| self.pair_terms(p, nodes, t));
        }
        let terms = &eval.terms;
        let g = &self.gravity;
        let volumes = self.cloud.volumes();
        let gather = |i: usize, dh: &mut T, dqx: &mut T, dqy: &mut T| {
            let plan = &self.plan[i];
            let signed = |value: &T, left: bool| if left { value.clone() } else { -value.clone() };
            let mass = gather_sum(plan, |(k, left)| signed(&terms[k as usize].mass, left));
            let momentum: [T; 2] = core::array::from_fn(|a| {
                gather_sum(plan, |(k, left)| {
                    signed(&terms[k as usize].momentum[a], left)
                })
            });
            let source: [T; 2] = core::array::from_fn(|a| {
                gather_sum(plan, |(k, left)| {
                    let t = &terms[k as usize];
                    if left {
                        t.source_left[a].clone()
                    } else {
                        -t.source_right[a].clone()
                    }
                })
            });
            let [mx, my] = momentum;
            let [sx, sy] = source;
            let w = &volumes[i];
            *dh = -(mass / w);
            *dqx = (g.clone() * sx - mx) / w;
            *dqy = (g.clone() * sy - my) / w;
        };
        let real = self.cloud.real_len();
        if parallel {
            (eval.dh[..real].par_iter_mut())
                .zip(eval.dqx[..real].par_iter_mut())
                .zip(eval.dqy[..real].par_iter_mut())
                .enumerate()
                .for_each(|(i, ((dh, dqx), dqy))| gather(i, dh, dqx, dqy));
        } else {
            for i in 0..real {
                gather(i, &mut eval.dh[i], &mut eval.dqx[i], &mut eval.dqy[i]);
            }
        }
        let speed = terms.iter().fold(
            T::zero(),
            |m, t| {
                if t.speed > m {
                    t.speed.clone()
                } else {
                    m
                }
            },
        );
        eval.max_speed = speed;
    }
}

impl<T: Real, F: NumericalFlux> PlanarOperator<T> for PlanarSphHu<T, F> {
    type Workspace = PlanarUpwindEvaluation<T>;
    fn name(&self) -> &'static str {
        "sph-hu"
    }
    fn cloud(&self) -> &PlanarCloud<T> {
        &self.cloud
    }
    fn gravity(&self) -> &T {
        &self.gravity
    }
    fn cfl_length(&self) -> &T {
        &self.cfl_length
    }
    fn workspace(&self) -> PlanarUpwindEvaluation<T> {
        let n = self.cloud.len();
        let z = || T::zero();
        let node = Node {
            surface: PlanarState::from_depth_velocity(z(), Vector2::new(z(), z())),
            fraction: z(),
            depth: z(),
            bottom: z(),
        };
        let terms = PairTerms {
            mass: z(),
            momentum: [z(), z()],
            source_left: [z(), z()],
            source_right: [z(), z()],
            speed: z(),
        };
        PlanarUpwindEvaluation {
            nodes: vec![node; n],
            terms: vec![terms; self.pairs.len()],
            dh: vec![z(); n],
            dqx: vec![z(); n],
            dqy: vec![z(); n],
            max_speed: z(),
        }
    }
    fn evaluate(&self, h: &[T], qx: &[T], qy: &[T], z: &[T], workspace: &mut Self::Workspace) {
        PlanarSphHu::evaluate(self, h, qx, qy, z, workspace)
    }
}
