//! The hybrid SPH operator in the plane (TWO-D.md): the flux on the free surface through
//! rotated fluxes, upwinded by the pair's mass flux, with one of two topography sources
//! ([`PlanarSource`]): sph-hu's division-free pairwise source, or the paper's (8)–(9) with
//! one X̄ per axis.

use super::cloud::PlanarCloud;
use super::gather::{
    gather_plan, gather_sum, gather_terms, GatherGroup, GatherScratch, Side, Term,
};
use super::geometry::GeometryError;
use super::pairs::{build_planar_pairs, PlanarPair};
use super::spatial::{PlanarOperator, PlanarRates};
use crate::OperatorError;
use nalgebra::Vector2;
use rayon::prelude::*;
use wbsph_kernels::{Kernel, PlanarKernel};
use wbsph_real::Real;
use wbsph_riemann::{flux_rotated_into, NumericalFlux, PlanarFlux, PlanarState, RotatedScratch};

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

/// The topography source of a [`PlanarHybridSph`]: what distinguishes `sph-hu` from `sph`
/// in the plane. The mass and flux terms are the same.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlanarSource {
    /// `sph-hu`: the division-free pairwise source g Σ_j c_ij (Z_i h_ij − Z_ij h_i) n_ij
    /// (BEYOND.md part A in the plane). Lake at rest exact where the vector row sums
    /// S_i = Σ_j c_ij n_ij vanish; rotation invariant.
    Pairwise,
    /// `sph`: the paper's source (8) with the corrected (9) (NOTES.md §1) taken per axis:
    /// g/2 Σ_j 2c_ij X_ij H_ij Z_ij n_ij − g H_i X̄_i ⊙ Σ_j 2c_ij (Z_ij − Z_i) n_ij, with
    /// X̄_i^a = ½ Σ_j c_ij X_ij² n_ij^a / Σ_j c_ij (X_ij − X̃_i) n_ij^a for each axis a.
    /// Lake at rest exact wherever both denominators are non-zero; where one is exactly zero
    /// (X constant on the stencil, or a particle upwind of all its pairs) only where
    /// S_i^a = 0. Tied to the axes (not rotation invariant, except by quarter turns).
    PaperPerAxis,
}

impl PlanarSource {
    /// The scheme's name on the command line: `sph-hu` or `sph`.
    pub fn scheme_name(self) -> &'static str {
        match self {
            PlanarSource::Pairwise => "sph-hu",
            PlanarSource::PaperPerAxis => "sph",
        }
    }
}

impl core::fmt::Display for PlanarSource {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.scheme_name())
    }
}

impl core::str::FromStr for PlanarSource {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "sph-hu" => Ok(PlanarSource::Pairwise),
            "sph" => Ok(PlanarSource::PaperPerAxis),
            other => Err(format!(
                "`{other}` is not a planar scheme (planar cases run sph-hu or sph)"
            )),
        }
    }
}

/// The hybrid SPH scheme in the plane: with the scalar pair weights c_ij (kernel:
/// ω_i ω_j |∂W₂/∂r (r_ij)|, or corrected), unit vectors n_ij, the free-surface states
/// V = (H, H u), H = h + Z, X = h/H, the rotated flux (F_H, F_Q)(V_i, V_j; n_ij)
/// ([`flux_rotated`](wbsph_riemann::flux_rotated)) and the upwind particle's (h_ij, H_ij, Z_ij, X_ij) of the pair's mass
/// flux (ties to the left particle of the pair):
///
/// ω_i dh_i/dt = −Σ_j 2 c_ij X_ij F_H,ij,
///
/// ω_i dq_i/dt = −Σ_j 2 c_ij X_ij F_Q,ij + source_i,
///
/// with one of two sources ([`PlanarSource`]):
///
/// - **`sph-hu`** (`Pairwise`): source_i = g Σ_j c_ij (Z_i h_ij − Z_ij h_i) n_ij. In 1D
///   (n_ij = ±1, a_ij = 2 c_ij n_ij) this is [`SphHu`](crate::SphHu).
/// - **`sph`** (`PaperPerAxis`): the paper's (8) in the plane, component by component,
///
///   source_i^a = g/2 Σ_j 2c_ij X_ij H_ij Z_ij n_ij^a − g H_i X̄_i^a Σ_j 2c_ij (Z_ij − Z_i) n_ij^a,
///
///   with the corrected (9) per axis a ∈ {x, y}:
///
///   X̄_i^a = ½ Σ_j c_ij X_ij² n_ij^a / Σ_j c_ij (X_ij − X̃_i) n_ij^a,
///
///   and X̄_i^a = X̃_i where that denominator is exactly zero (NOTES.md §2). In 1D this is
///   [`HybridSph`](crate::HybridSph).
///
/// Where it is exact:
/// - **lake at rest** (u = 0, H constant): F_H = 0, F_Q = (g H²/2) n_ij.
///   - `sph-hu`: the residual is −g h_i H S_i / ω_i with the vector row sum
///     S_i = Σ_j c_ij n_ij: zero to round-off where S_i = 0, i.e. on a square lattice with
///     mirror ghosts or periodic sides (by symmetry), and on any cloud with
///     [`correct_planar_weights`](super::correct_planar_weights). With kernel weights on a
///     disordered cloud S_i ≠ 0 and the lake moves.
///   - `sph`: with Z_ij = H (1 − X_ij) the residual's component a is
///     g H² [−Σ_j 2c_ij X_ij² n_ij^a + 2 X̄_i^a Σ_j 2c_ij (X_ij − X̃_i) n_ij^a] / ω_i, which
///     X̄_i^a cancels wherever its denominator is not zero, on any cloud. A scalar X̄_i
///     cannot cancel both components (TWO-D.md); one per axis does, at the price of tying
///     the scheme to the axes. Where a denominator is exactly zero the residual is
///     −g H² X̃_i² 2 S_i^a / ω_i: zero where S_i = 0 (lattices, corrected weights). That
///     happens where X is constant on the stencil (a flat bottom), and at a particle upwind
///     of all its pairs, which at rest (mass fluxes of round-off, or ties to the left) some
///     particles are: so on a disordered cloud with kernel weights the lake is not kept
///     (measured: relative residual 0.1–0.2 at ±30 % jitter), with corrected weights it is.
///     Where a denominator is nearly zero, X̄_i^a is large: balanced at rest, but in 1D
///     that made the scheme unstable in motion on jittered particles (NOTES.md §6).
/// - **mass** Σ_i ω_i h_i is conserved: each pair term is computed once and added to one
///   particle and subtracted from the other (a pair with a wall ghost has no partner: the
///   flux through a wall is zero at rest and mirror symmetric in motion).
/// - **momentum** Σ_i ω_i q_i is conserved on a flat bottom with periodic sides: the flux
///   terms cancel pairwise.
///   - `sph-hu`: for Z ≡ c the source sums to
///     g c Σ_pairs c_ij n_ij (h_j − h_i) = −g c Σ_i h_i S_i, exactly zero for c = 0 and
///     zero to round-off wherever the row sums vanish.
///   - `sph`: for Z ≡ c the X̄ part is exactly zero (Z_ij − Z_i = 0) and the other part is
///     a pair term added to one particle and subtracted from the other: zero to round-off
///     on any cloud.
/// - the same bits for any number of threads: each pair's terms are computed once into a
///   buffer, then every particle adds its pairs' terms in a fixed order;
/// - **rotation by 90°** gives the rotated result bit for bit (a cloud whose positions rotate
///   exactly, listed in the same order): the fluxes are quarter-turn invariant bit for bit
///   and so is the gather order (pairs grouped by their offset up to quarter turns). For
///   `sph` a quarter turn swaps the axes, and X̄^x with X̄^y, exactly; other rotations are
///   not symmetries of `sph` (X̄ is defined per axis), and its invariance is not claimed.
#[derive(Debug, Clone)]
pub struct PlanarHybridSph<T: Real, F> {
    cloud: PlanarCloud<T>,
    pairs: Vec<PlanarPair<T>>,
    /// For each real particle, its pairs grouped and ordered for the gather
    /// ([`GatherGroup`]).
    plan: Vec<Vec<GatherGroup>>,
    cfl_length: T,
    flux: F,
    gravity: T,
    source: PlanarSource,
}

/// One pair's terms: computed once, gathered by both particles.
#[derive(Debug, Clone)]
struct PairTerms<T: Real> {
    /// 2 c X_up F_H.
    mass: T,
    /// 2 c X_up F_Q.
    momentum: [T; 2],
    /// The source's terms.
    source: SourceTerms<T>,
    speed: T,
}

/// One pair's source terms, for its [`PlanarSource`].
#[derive(Debug, Clone)]
enum SourceTerms<T: Real> {
    /// c (Z_L h_up − Z_up h_L) n and c (Z_R h_up − Z_up h_R) n (R's source is minus it).
    Pairwise { left: [T; 2], right: [T; 2] },
    /// What the paper's source and (9) sum, per axis; the jumps go to the downwind particle
    /// only (at the upwind one they are a difference of equal values, zero).
    PaperPerAxis {
        /// 2c X_up H_up Z_up n: L adds it, R subtracts it.
        upwind: [T; 2],
        /// 2c X_up² n: (9)'s numerator, up to the factor ½; L adds, R subtracts.
        fraction_squared: [T; 2],
        /// 2c (X̃_R − X̃_L) n: the downwind particle's 2c (X_ij − X̃_i) n_ij, from L
        /// (n_LR) and from R (n_RL = −n_LR, X̃_L − X̃_R) alike.
        fraction_jump: [T; 2],
        /// 2c (Z_R − Z_L) n: the downwind particle's 2c (Z_ij − Z_i) n_ij, likewise.
        bottom_jump: [T; 2],
        /// Whether L is the upwind particle.
        left_upwind: bool,
    },
}

#[derive(Debug, Clone)]
struct Node<T: Real> {
    surface: PlanarState<T>,
    fraction: T,
    depth: T,
    bottom: T,
}

/// Storage and results of [`PlanarHybridSph::evaluate`].
#[derive(Debug, Clone)]
pub struct PlanarEvaluation<T: Real> {
    nodes: Vec<Node<T>>,
    terms: Vec<PairTerms<T>>,
    dh: Vec<T>,
    dqx: Vec<T>,
    dqy: Vec<T>,
    max_speed: T,
    /// The serial loops' temporaries (a parallel evaluation makes one per task).
    pair_scratch: PairScratch<T>,
    gather_work: GatherWork<T>,
}

/// The pair loop's temporaries: the rotated flux's, the flux, 2c and 2c X_up, two more,
/// and a zero (made on the thread that made the scratch, so at its precision).
#[derive(Debug, Clone)]
struct PairScratch<T: Real> {
    rotated: RotatedScratch<T>,
    flux: PlanarFlux<T>,
    double: T,
    wx: T,
    tmp: [T; 2],
    zero: T,
}

/// The gather's temporaries: group sums and totals for each source, three for the finish,
/// and g/2.
#[derive(Debug, Clone)]
struct GatherWork<T: Real> {
    pairwise: (GatherScratch<T, 5>, [T; 5]),
    paper: (GatherScratch<T, 11>, [T; 11]),
    tmp: [T; 3],
    half_g: T,
}

impl<T: Real> PlanarRates<T> for PlanarEvaluation<T> {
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

impl<T: Real, F: NumericalFlux> PlanarHybridSph<T, F> {
    /// Builds the pairs of `cloud` for `kernel` and ℓ = `ell` with the kernel weights, for
    /// `sph-hu` ([`with_source`](Self::with_source) chooses the other source).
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
    /// [`correct_planar_weights`](super::correct_planar_weights)), for `sph-hu`.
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
            source: PlanarSource::Pairwise,
        })
    }

    /// The same operator with the topography source `source`.
    pub fn with_source(mut self, source: PlanarSource) -> Self {
        self.source = source;
        self
    }

    /// The topography source.
    pub fn source(&self) -> PlanarSource {
        self.source
    }

    /// The pairs and their weights c_LR.
    pub fn pairs(&self) -> &[PlanarPair<T>] {
        &self.pairs
    }

    /// The numerical flux.
    pub fn flux(&self) -> &F {
        &self.flux
    }

    /// One pair's terms into `out`, in place (`scratch` for the temporaries).
    fn pair_terms(
        &self,
        p: &PlanarPair<T>,
        nodes: &[Node<T>],
        scratch: &mut PairScratch<T>,
        out: &mut PairTerms<T>,
    ) {
        let (l, r) = (&nodes[p.left], &nodes[p.right]);
        let PairScratch {
            rotated,
            flux: f,
            double,
            wx,
            tmp,
            zero,
        } = scratch;
        let states = (&l.surface, &r.surface);
        flux_rotated_into(&self.flux, states, &p.normal, &self.gravity, rotated, f);
        let left_upwind = f.mass.ge_zero();
        let up = if left_upwind { l } else { r };
        // 2c, and 2c X_up.
        double.clone_from(&p.weight);
        double.double();
        wx.assign_mul(double, &up.fraction);
        out.mass.assign_mul(wx, &f.mass);
        out.momentum[0].assign_mul(wx, &f.momentum.x);
        out.momentum[1].assign_mul(wx, &f.momentum.y);
        let along = |out: &mut [T; 2], s: &T| {
            out[0].assign_mul(s, &p.normal.x);
            out[1].assign_mul(s, &p.normal.y);
        };
        match &mut out.source {
            SourceTerms::Pairwise { left, right } => {
                // c (Z_i h_up − Z_up h_i) n.
                let source = |i: &Node<T>, out: &mut [T; 2], [s, t]: &mut [T; 2]| {
                    s.assign_mul(&i.bottom, &up.depth);
                    t.assign_mul(&up.bottom, &i.depth);
                    *s -= &*t;
                    *s *= &p.weight;
                    along(out, s);
                };
                source(l, left, tmp);
                if self.cloud.is_real(p.right) {
                    source(r, right, tmp);
                } else {
                    right[0].clone_from(zero);
                    right[1].clone_from(zero);
                }
            }
            SourceTerms::PaperPerAxis {
                upwind,
                fraction_squared,
                fraction_jump,
                bottom_jump,
                left_upwind: upwind_is_left,
            } => {
                let s = &mut tmp[0];
                s.assign_mul(wx, &up.surface.h);
                *s *= &up.bottom;
                along(upwind, s);
                s.assign_mul(wx, &up.fraction);
                along(fraction_squared, s);
                s.assign_sub(&r.fraction, &l.fraction);
                *s *= &*double;
                along(fraction_jump, s);
                s.assign_sub(&r.bottom, &l.bottom);
                *s *= &*double;
                along(bottom_jump, s);
                *upwind_is_left = left_upwind;
            }
        }
        out.speed.clone_from(&f.max_speed);
    }

    /// Temporaries of one task's pair loop.
    fn pair_scratch(&self) -> PairScratch<T> {
        PairScratch {
            rotated: RotatedScratch::new(),
            flux: PlanarFlux::zero(),
            double: T::zero(),
            wx: T::zero(),
            tmp: [T::zero(), T::zero()],
            zero: T::zero(),
        }
    }

    /// Temporaries of one task's gather.
    fn gather_work(&self) -> GatherWork<T> {
        GatherWork {
            pairwise: (GatherScratch::new(), core::array::from_fn(|_| T::zero())),
            paper: (GatherScratch::new(), core::array::from_fn(|_| T::zero())),
            tmp: [T::zero(), T::zero(), T::zero()],
            half_g: self.gravity.clone() / T::from_int(2),
        }
    }

    /// dh_i/dt, dq_i/dt of a real particle `i` from its pairs' terms, into `out`, in place.
    fn gather(
        &self,
        i: usize,
        (nodes, terms): (&[Node<T>], &[PairTerms<T>]),
        work: &mut GatherWork<T>,
        (dh, dqx, dqy): (&mut T, &mut T, &mut T),
    ) {
        let plan = &self.plan[i];
        let g = &self.gravity;
        let w = &self.cloud.volumes()[i];
        let GatherWork {
            pairwise,
            paper,
            tmp: [source, centred, quotient],
            half_g,
        } = work;
        match self.source {
            PlanarSource::Pairwise => {
                let (scratch, sums) = pairwise;
                let term = |(k, left): Side| -> [Term<'_, T>; 5] {
                    let t = &terms[k as usize];
                    let SourceTerms::Pairwise {
                        left: sl,
                        right: sr,
                    } = &t.source
                    else {
                        unreachable!("the workspace holds the operator's source")
                    };
                    let s = if left { sl } else { sr };
                    let negate = !left;
                    [&t.mass, &t.momentum[0], &t.momentum[1], &s[0], &s[1]]
                        .map(|v| Some((v, negate)))
                };
                gather_terms(plan, term, scratch, sums);
                let [mass, mx, my, sx, sy] = &*sums;
                dh.assign_div(mass, w);
                dh.negate();
                for (out, s, m) in [(dqx, sx, mx), (dqy, sy, my)] {
                    source.assign_mul(g, s);
                    *source -= m;
                    out.assign_div(source, w);
                }
            }
            PlanarSource::PaperPerAxis => {
                let (scratch, sums) = paper;
                let term = |(k, left): Side| -> [Term<'_, T>; 11] {
                    let t = &terms[k as usize];
                    let SourceTerms::PaperPerAxis {
                        upwind,
                        fraction_squared,
                        fraction_jump,
                        bottom_jump,
                        left_upwind,
                    } = &t.source
                    else {
                        unreachable!("the workspace holds the operator's source")
                    };
                    let negate = !left;
                    let signed = |v| Some((v, negate));
                    // The jumps go to the downwind particle only.
                    let downwind = left != *left_upwind;
                    let jump = |v| downwind.then_some((v, false));
                    [
                        signed(&t.mass),
                        signed(&t.momentum[0]),
                        signed(&t.momentum[1]),
                        signed(&upwind[0]),
                        signed(&upwind[1]),
                        signed(&fraction_squared[0]),
                        signed(&fraction_squared[1]),
                        jump(&fraction_jump[0]),
                        jump(&fraction_jump[1]),
                        jump(&bottom_jump[0]),
                        jump(&bottom_jump[1]),
                    ]
                };
                gather_terms(plan, term, scratch, sums);
                let node = &nodes[i];
                dh.assign_div(&sums[0], w);
                dh.negate();
                for (a, out) in [dqx, dqy].into_iter().enumerate() {
                    let (momentum, upwind) = (&sums[1 + a], &sums[3 + a]);
                    let (squared, excess, bottom) = (&sums[5 + a], &sums[7 + a], &sums[9 + a]);
                    source.assign_mul(half_g, upwind);
                    // Where Σ 2c (Z_ij − Z_i) n^a = 0 the X̄ part is ±0: skipped, as in 1D.
                    if !bottom.is_zero() {
                        // Corrected (9) on axis a; a zero denominator leaves X̄ free: X̃_i.
                        let x_bar: &T = if excess.is_zero() {
                            &node.fraction
                        } else {
                            quotient.assign_div(squared, excess);
                            quotient.halve();
                            quotient
                        };
                        centred.assign_mul(g, &node.surface.h);
                        *centred *= x_bar;
                        *centred *= bottom;
                        *source -= &*centred;
                    }
                    *source -= momentum;
                    out.assign_div(source, w);
                }
            }
        }
    }

    /// Evaluates dh/dt and dq/dt at every real particle (0 at ghosts).
    ///
    /// # Panics
    /// If a slice length differs from the cloud's, or `eval` was made for another operator.
    pub fn evaluate(&self, h: &[T], qx: &[T], qy: &[T], z: &[T], eval: &mut PlanarEvaluation<T>) {
        let n = self.cloud.len();
        assert!(
            h.len() == n && qx.len() == n && qy.len() == n && z.len() == n,
            "state length != cloud length"
        );
        assert!(
            eval.terms.len() == self.pairs.len()
                && eval.terms.first().is_none_or(|t| {
                    matches!(
                        (&t.source, self.source),
                        (SourceTerms::Pairwise { .. }, PlanarSource::Pairwise)
                            | (SourceTerms::PaperPerAxis { .. }, PlanarSource::PaperPerAxis)
                    )
                }),
            "evaluation made for another operator"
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
        let PlanarEvaluation {
            nodes,
            terms,
            dh,
            dqx,
            dqy,
            max_speed,
            pair_scratch,
            gather_work,
        } = eval;
        let real = self.cloud.real_len();
        if parallel {
            nodes
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, node)| set_node(i, node));
            let nodes = &*nodes;
            (terms.par_iter_mut().zip(&self.pairs)).for_each_init(
                || self.pair_scratch(),
                |scratch, (t, p)| self.pair_terms(p, nodes, scratch, t),
            );
            let read = (&nodes[..], &terms[..]);
            (dh[..real].par_iter_mut())
                .zip(dqx[..real].par_iter_mut())
                .zip(dqy[..real].par_iter_mut())
                .enumerate()
                .for_each_init(
                    || self.gather_work(),
                    |work, (i, ((dh, dqx), dqy))| self.gather(i, read, work, (dh, dqx, dqy)),
                );
        } else {
            nodes
                .iter_mut()
                .enumerate()
                .for_each(|(i, node)| set_node(i, node));
            let nodes = &*nodes;
            for (t, p) in terms.iter_mut().zip(&self.pairs) {
                self.pair_terms(p, nodes, pair_scratch, t);
            }
            let read = (&nodes[..], &terms[..]);
            let outputs = (dh[..real].iter_mut())
                .zip(dqx[..real].iter_mut())
                .zip(dqy[..real].iter_mut());
            for (i, ((dh, dqx), dqy)) in outputs.enumerate() {
                self.gather(i, read, gather_work, (dh, dqx, dqy));
            }
        }
        // max is exact: any order gives the same value.
        max_speed.clone_from(&pair_scratch.zero);
        for t in terms.iter() {
            if t.speed > *max_speed {
                max_speed.clone_from(&t.speed);
            }
        }
    }
}

impl<T: Real, F: NumericalFlux> PlanarOperator<T> for PlanarHybridSph<T, F> {
    type Workspace = PlanarEvaluation<T>;
    fn name(&self) -> &'static str {
        self.source.scheme_name()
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
    fn workspace(&self) -> PlanarEvaluation<T> {
        let n = self.cloud.len();
        let z = || T::zero();
        let node = Node {
            surface: PlanarState::from_depth_velocity(z(), Vector2::new(z(), z())),
            fraction: z(),
            depth: z(),
            bottom: z(),
        };
        let pair = || [z(), z()];
        let source = match self.source {
            PlanarSource::Pairwise => SourceTerms::Pairwise {
                left: pair(),
                right: pair(),
            },
            PlanarSource::PaperPerAxis => SourceTerms::PaperPerAxis {
                upwind: pair(),
                fraction_squared: pair(),
                fraction_jump: pair(),
                bottom_jump: pair(),
                left_upwind: true,
            },
        };
        let terms = PairTerms {
            mass: z(),
            momentum: pair(),
            source,
            speed: z(),
        };
        PlanarEvaluation {
            nodes: vec![node; n],
            terms: vec![terms; self.pairs.len()],
            dh: vec![z(); n],
            dqx: vec![z(); n],
            dqy: vec![z(); n],
            max_speed: z(),
            pair_scratch: self.pair_scratch(),
            gather_work: self.gather_work(),
        }
    }
    fn evaluate(&self, h: &[T], qx: &[T], qy: &[T], z: &[T], workspace: &mut Self::Workspace) {
        PlanarHybridSph::evaluate(self, h, qx, qy, z, workspace)
    }
}
