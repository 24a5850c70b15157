//! `sph-hr2`: the pairwise hydrostatic reconstruction of `sph-hr` at second order in space,
//! with MUSCL face states per pair (Audusse, Bouchut, Bristeau, Klein & Perthame, SIAM J.
//! Sci. Comput. 25, 2004, §3.2, carried over to particle pairs), on the line and in the
//! plane: the pair physics is written once here; the slopes are each geometry's
//! ([`SlopeGeometry`]: minmod here on the line, limited least squares in the plane).

use super::sided::{SidedPairs, SidedScheme, SidedTerms};
use super::sph_hr::{hydrostatic_terms, HydrostaticConstants};
use crate::scheme::NodeInput;
use crate::space::{Components, Geometry, Line, ParticleSet};
use crate::{Cloud, OperatorError, Pair};
use wbsph_real::Real;
use wbsph_riemann::{desingularized_velocity, NumericalFlux};

/// The hybrid SPH scheme with a second-order pairwise hydrostatic reconstruction, `sph-hr2`,
/// on the line and in the plane: dry particles, shorelines and emerged topography like
/// [`SphHr`](crate::SphHr), with MUSCL face states at the middle of every pair. Use it with
/// a second-order time integrator (SSP-RK2); with explicit Euler it is second order in space
/// only. What follows is the line; the plane's slopes, positivity condition and ghosts are
/// in [`Plane`'s `SlopeGeometry`](crate::plane::Plane#impl-SlopeGeometry-for-Plane), and
/// the face states, rates, lake at rest and mass are the same with a pair's offset
/// x_R − x_L for d, σ·d for a slope times d, and every momentum term along n_LR.
///
/// **Slopes** (on the line). At every particle i (ghosts included), for v = h, H = h + Z and u (u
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
/// **Rates.** With the [`hydrostatic_terms`] (on the line) terms of the face states (flux F on the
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
/// **Positivity** on the line (h ≥ 0 after every Euler step, hence after every SSP-RK step) holds under
///
/// Δt λ ≤ ½ δ₂,   δ₂ = min_i 2 ω_i / K_i,   K_i = Σ_j a_ij + max(A_i⁻, A_i⁺) / (2 d_i),
///
/// with A_i^± = Σ_{j right (left) of i} a_ij |x_j − x_i| and d_i the distance to the nearer of
/// the particles next to i: CFL ≤ ½ with this operator's CFL length δ₂ (0.8 times
/// `sph-hr`'s δ on uniform particles). *Proof.* minmod bounds the slope on the side where h
/// descends, |σ_i^h| ≤ h_i/d_i (the neighbour there has h ≥ 0); the clamp puts h_ij^f in
/// [0, h_i] on the pairs where h descends and at most h_i + |σ_i^h| d_ij/2 on those where it
/// rises, which all lie on one side. So Σ_j a_ij h_ij^f ≤ h_i K_i. A positivity preserving
/// flux takes at most a_ij λ h_ij* ≤ a_ij λ h_ij^f from i through a pair, hence
/// ω_i h_i^{n+1} ≥ h_i (ω_i − Δt λ K_i) ≥ 0. Nothing is clipped.
///
/// **Mass** is conserved: every pair gives to one particle what it takes from the other.
///
/// **Ghosts** (on the line). Every weight must be ≥ 0 (positivity needs it), and no particle of a pair may
/// be one of the cloud's two outermost (its slope needs a neighbour on each side; at a wall
/// the ghosts' slopes must mirror the real ones', so the ghosts should reach one particle
/// spacing past the pairs: `wbsph_swe::ModelSpec` lays them over 2κℓ).
pub type SphHr2<F> = SidedScheme<F, Hydrostatic2>;

/// The second-order pairwise hydrostatic reconstruction of [`SphHr2`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Hydrostatic2;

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

/// a·b over the axes (a·b on the line).
#[inline(always)]
pub(crate) fn dot<T: Real, V: Components<T>>(a: &V, b: &V) -> T {
    let (a, b) = (a.as_slice(), b.as_slice());
    let mut sum = a[0].clone() * &b[0];
    for (a, b) in a.iter().zip(b).skip(1) {
        sum += &(a.clone() * b);
    }
    sum
}

/// The face states of one variable on a pair: (v_L^f, v_R^f) from the values, the slopes
/// and half the pair's offset (see [`SphHr2`]).
#[inline(always)]
fn faces<T: Real, V: Components<T>>(
    (left, right): (&T, &T),
    (slope_l, slope_r): (&V, &V),
    half: &V,
) -> (T, T) {
    let mut middle = left.clone() + right;
    middle.halve();
    (
        face(left, dot(slope_l, half), &middle),
        face(right, -dot(slope_r, half), &middle),
    )
}

/// A position of the geometry `G`.
pub type PointOf<T, G> = <<G as Geometry>::Cloud<T> as ParticleSet<T>>::Point;

/// The slopes of a particle's h, H = h + Z and u (per axis), each per axis.
#[derive(Debug, Clone)]
pub struct Slopes<T: Real, G: Geometry> {
    /// ∇h.
    pub depth: G::Vector<T>,
    /// ∇H.
    pub surface: G::Vector<T>,
    /// ∇u_a for each velocity component a.
    pub velocity: G::Vector<G::Vector<T>>,
}

impl<T: Real, G: Geometry> Slopes<T, G> {
    /// Zero slopes.
    pub fn zero() -> Self {
        let zeros = || G::Vector::from_fn(|_| T::zero());
        Self {
            depth: zeros(),
            surface: zeros(),
            velocity: G::Vector::from_fn(|_| zeros()),
        }
    }
}

/// A particle's h, H, desingularized u (per axis), Z, position and [`Slopes`].
#[derive(Debug, Clone)]
pub struct SlopeNode<T: Real, G: Geometry = Line> {
    pub(crate) depth: T,
    pub(crate) surface: T,
    pub(crate) velocity: G::Vector<T>,
    pub(crate) bottom: T,
    pub(crate) position: PointOf<T, G>,
    pub(crate) slopes: Slopes<T, G>,
}

impl<T: Real, G: Geometry> SlopeNode<T, G> {
    /// v_k of the node: h (k = 0), H (k = 1), u_a (k = 2 + a).
    pub(crate) fn value(&self, k: usize) -> &T {
        match k {
            0 => &self.depth,
            1 => &self.surface,
            _ => &self.velocity.as_slice()[k - 2],
        }
    }
}

/// What a geometry gives [`SphHr2`]: the limited slopes, the checks they need, and the
/// CFL length under which the face states keep h ≥ 0.
pub trait SlopeGeometry: Geometry {
    /// Every node's slopes from its neighbours' values.
    fn limited_slopes<T: Real>(nodes: &mut [SlopeNode<T, Self>], around: Self::Around<'_, T>);
    /// What the slopes need of the cloud and its pairs.
    fn check_slopes<T: Real>(
        cloud: &Self::Cloud<T>,
        pairs: &[Self::Pair<T>],
    ) -> Result<(), OperatorError>;
    /// δ₂, the CFL length of the positivity condition Δt λ ≤ ½ δ₂.
    fn positivity_length<T: Real>(
        cloud: &Self::Cloud<T>,
        pairs: &[Self::Pair<T>],
        sweep: &Self::Sweep<T>,
    ) -> T;
}

/// [`HydrostaticConstants`] and what turns two positions into a pair's offset.
#[derive(Debug, Clone)]
pub struct SlopeConstants<T: Real, G: Geometry> {
    /// g, g/2, √ε.
    pub hydrostatic: HydrostaticConstants<T>,
    /// The periods in the plane (nothing on the line).
    pub wrap: G::Wrap<T>,
}

impl<T: Real, G: SlopeGeometry> SidedPairs<T, G> for Hydrostatic2 {
    const NAME: &'static str = "sph-hr2";
    const DRY_CAPABLE: bool = true;
    /// The slopes read the neighbours.
    const HALO: usize = 1;
    type Node = SlopeNode<T, G>;
    type Constants = SlopeConstants<T, G>;

    fn constants(&self, g: &T, cloud: &G::Cloud<T>) -> SlopeConstants<T, G> {
        SlopeConstants {
            hydrostatic: HydrostaticConstants::new(g),
            wrap: G::wrap(cloud),
        }
    }

    fn check(&self, cloud: &G::Cloud<T>, pairs: &[G::Pair<T>]) -> Result<(), OperatorError> {
        G::check_slopes(cloud, pairs)
    }

    /// δ₂ (see [`SphHr2`] and the geometry's [`SlopeGeometry`]).
    fn cfl_length(
        &self,
        cloud: &G::Cloud<T>,
        pairs: &[G::Pair<T>],
        sweep: &G::Sweep<T>,
    ) -> Option<T> {
        Some(G::positivity_length(cloud, pairs, sweep))
    }

    fn node(&self) -> SlopeNode<T, G> {
        let zero = || T::zero();
        SlopeNode {
            depth: zero(),
            surface: zero(),
            velocity: G::Vector::from_fn(|_| zero()),
            bottom: zero(),
            position: G::origin(),
            slopes: Slopes::zero(),
        }
    }

    #[inline]
    fn prepare(
        &self,
        c: &SlopeConstants<T, G>,
        node: &mut SlopeNode<T, G>,
        input: NodeInput<'_, T, G>,
    ) {
        let discharge = input.discharge.as_slice();
        for (u, q) in node.velocity.as_mut_slice().iter_mut().zip(discharge) {
            *u = desingularized_velocity(input.depth, q, &c.hydrostatic.thin);
        }
        node.surface = input.depth.clone() + input.bottom;
        node.depth.clone_from(input.depth);
        node.bottom.clone_from(input.bottom);
        node.position.clone_from(input.position);
    }

    fn complete(&self, nodes: &mut [SlopeNode<T, G>], around: G::Around<'_, T>) {
        G::limited_slopes(nodes, around);
    }

    fn pair<F: NumericalFlux>(
        &self,
        flux: &F,
        c: &SlopeConstants<T, G>,
        link: &G::Link<T>,
        (l, r): (&SlopeNode<T, G>, &SlopeNode<T, G>),
        tmp: &mut T,
        out: &mut SidedTerms<T, G>,
    ) {
        let (g, half_g) = (&c.hydrostatic.gravity.g, &c.hydrostatic.gravity.half_g);
        let half = G::half_offset(&l.position, &r.position, &c.wrap);
        // Face states: h, H and u of each side at the pair's middle.
        let (hl, hr) = faces(
            (&l.depth, &r.depth),
            (&l.slopes.depth, &r.slopes.depth),
            &half,
        );
        let (surface_l, surface_r) = faces(
            (&l.surface, &r.surface),
            (&l.slopes.surface, &r.slopes.surface),
            &half,
        );
        let (mut ul, mut ur) = (l.velocity.clone(), r.velocity.clone());
        let axes = (ul.as_mut_slice().iter_mut()).zip(ur.as_mut_slice().iter_mut());
        for (a, (ul, ur)) in axes.enumerate() {
            let slopes = (
                &l.slopes.velocity.as_slice()[a],
                &r.slopes.velocity.as_slice()[a],
            );
            let values = (&l.velocity.as_slice()[a], &r.velocity.as_slice()[a]);
            (*ul, *ur) = faces(values, slopes, &half);
        }
        let zl = surface_l - &hl;
        let zr = surface_r - &hr;
        let frame = G::frame(link);
        *out = hydrostatic_terms::<T, G, F>(
            flux,
            (g, half_g),
            (&hl, &ul, &zl),
            (&hr, &ur, &zr),
            frame,
        );
        // The centred source between each particle and its face, along n_LR.
        let source_l = half_g.clone() * (hl + &l.depth) * (zl - &l.bottom);
        let source_r = half_g.clone() * (hr + &r.depth) * (zr - &r.bottom);
        G::add_along_normal(&mut out.momentum_left, &source_l, frame);
        G::add_along_normal(&mut out.momentum_right, &source_r, frame);
        out.weigh(G::doubled_weight(link, tmp));
    }
}

impl SlopeGeometry for Line {
    /// The minmod slopes of every node from its two neighbours; 0 at the run's ends (the
    /// cloud's outermost particles, or nodes read only as neighbours).
    fn limited_slopes<T: Real>(nodes: &mut [SlopeNode<T, Line>], _at_ends: (bool, bool)) {
        let n = nodes.len();
        for k in 0..n {
            if k == 0 || k + 1 == n {
                nodes[k].slopes = Slopes::zero();
                continue;
            }
            let (before, here, after) = (&nodes[k - 1], &nodes[k], &nodes[k + 1]);
            let right = after.position.clone() - &here.position;
            let left = here.position.clone() - &before.position;
            let slope = |v: usize| {
                [minmod(
                    (after.value(v).clone() - here.value(v)) / &right,
                    (here.value(v).clone() - before.value(v)) / &left,
                )]
            };
            let slopes = Slopes {
                depth: slope(0),
                surface: slope(1),
                velocity: [slope(2)],
            };
            nodes[k].slopes = slopes;
        }
    }

    /// No pair names one of the cloud's two outermost particles.
    fn check_slopes<T: Real>(cloud: &Cloud<T>, pairs: &[Pair<T>]) -> Result<(), OperatorError> {
        let n = cloud.len();
        match (pairs.iter().enumerate()).find(|(_, p)| p.left == 0 || p.right + 1 == n) {
            Some((pair, p)) => Err(OperatorError::GhostsTooShallow {
                pair,
                left: p.left,
                right: p.right,
                len: n,
            }),
            None => Ok(()),
        }
    }

    /// δ₂ = min over real i of 2 ω_i / K_i, K_i = Σ_j a_ij + max(A_i⁻, A_i⁺)/(2 d_i) (see
    /// [`SphHr2`]).
    fn positivity_length<T: Real>(
        cloud: &Cloud<T>,
        pairs: &[Pair<T>],
        _sweep: &crate::sweep::LineSweep,
    ) -> T {
        let (x, n) = (cloud.positions(), cloud.len());
        let zero = T::zero();
        // Per cloud index: Σ_j a_ij, A⁻ (pairs to the left), A⁺ (pairs to the right).
        let mut sums = vec![[zero.clone(), zero.clone(), zero.clone()]; n];
        for p in pairs {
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
}
