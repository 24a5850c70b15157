//! `sph-hu`: the hybrid SPH flux with a division-free pairwise source (BEYOND.md §A).

use crate::graph::PairGraph;
use crate::operator::{checked_graph, kernel_graph};
use crate::{Cloud, OperatorError, Pair, Rates, SpatialOperator};
use wbsph_kernels::Kernel;
use wbsph_real::Real;
use wbsph_riemann::{NumericalFlux, State};

/// The hybrid SPH scheme with a division-free pairwise source, "hydrostatic upwind" on
/// particles. With A_ij = C_ij/ω_i (C_ij = a_ij/2: the paper's ω_i ω_j W'_ij or the
/// corrected weights) and the upwind particle's (h_ij, Z_ij, X_ij) of the pair's mass flux
/// (ties to the left, as in the paper):
///
/// dh_i/dt = −Σ_j 2 A_ij X_ij FH_ij,
///
/// dq_i/dt = −Σ_j 2 A_ij X_ij FQ_ij + g Σ_j A_ij (Z_i h_ij − Z_ij h_i),
///
/// (FH, FQ) the numerical flux on V = (H, Hu). The mass equation is the paper's (7).
///
/// Where it is exact:
/// - **lake at rest**: the residual is −g H h_i S_i/ω_i with S_i = Σ_j C_ij, for any upwind
///   choice and without the X̄_i of (9): zero to round-off wherever S_i = 0 (uniform
///   particles with mirror ghosts, or any particles with corrected weights);
/// - a flat-bottom constant state is kept; mass is conserved; on a closed set with Z ≡ c,
///   Σ_i ω_i (source)_i = 0 when every S_i = 0;
/// - on uniform particles with ℓ = Δx and the cubic spline (nearest neighbours only) it is
///   the finite-volume hydrostatic-upwind scheme.
///
/// Caveat: with the paper's weights on disordered particles S_i ≠ 0 and the lake at rest is
/// not kept (but nothing divides by a vanishing denominator either).
#[derive(Debug, Clone)]
pub struct SphHu<T, F> {
    graph: PairGraph<T>,
    flux: F,
    gravity: T,
}

#[derive(Debug, Clone)]
struct Node<T> {
    surface: State<T>,
    fraction: T,
    depth: T,
    bottom: T,
}

#[derive(Debug, Clone)]
struct Sums<T> {
    mass: T,
    momentum: T,
    source: T,
}

/// Storage and results of [`SphHu::evaluate`].
#[derive(Debug, Clone)]
pub struct UpwindEvaluation<T> {
    nodes: Vec<Node<T>>,
    sums: Vec<Sums<T>>,
    dh: Vec<T>,
    dq: Vec<T>,
    max_speed: T,
}

impl<T: Real> Rates<T> for UpwindEvaluation<T> {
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

impl<T: Real, F: NumericalFlux> SphHu<T, F> {
    /// Builds the pairs of `cloud` for `kernel` and ℓ = `ell` with the paper's weights.
    pub fn new<K: Kernel>(
        cloud: Cloud<T>,
        kernel: &K,
        ell: &T,
        flux: F,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        Ok(Self {
            graph: kernel_graph(cloud, kernel, ell, &gravity)?,
            flux,
            gravity,
        })
    }

    /// The operator on given pairs (e.g. with [`correct_weights`](crate::correct_weights)).
    pub fn with_pairs(
        cloud: Cloud<T>,
        pairs: Vec<Pair<T>>,
        flux: F,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        Ok(Self {
            graph: checked_graph(cloud, pairs, &gravity, "the pairs given".to_owned())?,
            flux,
            gravity,
        })
    }

    /// The pairs and their weights a_LR = 2 C_LR.
    pub fn pairs(&self) -> &[Pair<T>] {
        &self.graph.pairs
    }

    /// Evaluates dh/dt and dq/dt at every real particle (0 at ghosts).
    ///
    /// # Panics
    /// If a slice length differs from the cloud's.
    pub fn evaluate(&self, h: &[T], q: &[T], z: &[T], eval: &mut UpwindEvaluation<T>) {
        let cloud = &self.graph.cloud;
        let n = cloud.len();
        assert!(
            h.len() == n && q.len() == n && z.len() == n && eval.nodes.len() == n,
            "state length != cloud length"
        );
        let zero = T::zero();
        for (i, node) in eval.nodes.iter_mut().enumerate() {
            let free_surface = h[i].clone() + &z[i];
            node.fraction = h[i].clone() / &free_surface;
            let velocity = if h[i] > zero {
                q[i].clone() / &h[i]
            } else {
                zero.clone()
            };
            node.surface = State::from_depth_velocity(free_surface, velocity);
            node.depth.clone_from(&h[i]);
            node.bottom.clone_from(&z[i]);
        }
        for s in eval.sums.iter_mut() {
            s.mass = zero.clone();
            s.momentum = zero.clone();
            s.source = zero.clone();
        }
        let mut speed = zero.clone();
        for pair in &self.graph.pairs {
            let (l, r) = (&eval.nodes[pair.left], &eval.nodes[pair.right]);
            let flux = self.flux.flux(&l.surface, &r.surface, &self.gravity);
            let up = if flux.mass >= zero { l } else { r };
            let a = &pair.weight;
            let ax = a.clone() * &up.fraction;
            let mass = ax.clone() * &flux.mass;
            let momentum = ax * &flux.momentum;
            let source = |i: &Node<T>| {
                a.clone() * (i.bottom.clone() * &up.depth - up.bottom.clone() * &i.depth)
            };
            if cloud.is_real(pair.left) {
                let s = source(l);
                let sums = &mut eval.sums[pair.left];
                sums.mass += &mass;
                sums.momentum += &momentum;
                sums.source += &s;
            }
            if cloud.is_real(pair.right) {
                let s = source(r);
                let sums = &mut eval.sums[pair.right];
                sums.mass -= &mass;
                sums.momentum -= &momentum;
                sums.source -= &s;
            }
            if flux.max_speed > speed {
                speed = flux.max_speed;
            }
        }
        eval.max_speed = speed;
        let half_g = self.gravity.clone() / T::from_int(2);
        for i in 0..n {
            if !cloud.is_real(i) {
                eval.dh[i] = zero.clone();
                eval.dq[i] = zero.clone();
                continue;
            }
            let s = &eval.sums[i];
            let volume = &cloud.volumes()[i];
            eval.dh[i] = -(s.mass.clone() / volume);
            eval.dq[i] = (half_g.clone() * &s.source - &s.momentum) / volume;
        }
    }
}

impl<T: Real, F: NumericalFlux> SpatialOperator<T> for SphHu<T, F> {
    type Workspace = UpwindEvaluation<T>;
    fn name(&self) -> &'static str {
        "sph-hu"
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
    fn workspace(&self) -> UpwindEvaluation<T> {
        let n = self.graph.cloud.len();
        let z = T::zero();
        UpwindEvaluation {
            nodes: vec![
                Node {
                    surface: State::from_depth_velocity(z.clone(), z.clone()),
                    fraction: z.clone(),
                    depth: z.clone(),
                    bottom: z.clone(),
                };
                n
            ],
            sums: vec![
                Sums {
                    mass: z.clone(),
                    momentum: z.clone(),
                    source: z.clone(),
                };
                n
            ],
            dh: vec![z.clone(); n],
            dq: vec![z.clone(); n],
            max_speed: z,
        }
    }
    fn evaluate(&self, h: &[T], q: &[T], z: &[T], workspace: &mut UpwindEvaluation<T>) {
        SphHu::evaluate(self, h, q, z, workspace)
    }
}
