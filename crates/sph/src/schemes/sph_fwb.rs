//! `sph-fwb`: a pairwise hydrodynamic reconstruction that keeps moving steady states
//! (BEYOND.md §B, after Berthon & Michel-Dansac, arXiv 2501.03975, re-derived per pair).

use super::sided::{LineTerms, SidedPairs, SidedScheme};
use crate::scheme::NodeInput;
use crate::space::Line;
use crate::sweep::Link;
use crate::Cloud;
use wbsph_real::Real;
use wbsph_riemann::{NumericalFlux, State};

/// The clip and cut-offs of [`SphFwb`]. They matter (BEYOND.md §B, "Caveats"): without the
/// clip D blew up in G2's transient, one cut-off cannot serve both G1 and G2, and a cut-off
/// too wide let Rusanov settle on a steady state on the wrong branch (q exact, h off by 0.1).
#[derive(Debug, Clone, PartialEq)]
pub struct FwbParameters<T> {
    /// w = `clip_width` · (|ΔZ| + |h_L − h_R|) widens the interval \[m − w, M + w\] that D is
    /// clipped to (m, M: min and max of ΔZ and h_L − h_R). Default ½.
    pub clip_width: T,
    /// Reconstructed depths are at least `depth_floor` · min(h_L, h_R). Default ¼.
    pub depth_floor: T,
    /// For expansive pairs (q̄ \[h\] ≤ 0), \[h\] in the pair source is clipped to
    /// ± `expansive_limit` · max(|ΔZ|, √(|ΔZ| h̄)). Default 2.
    pub expansive_limit: T,
    /// For compressive, shock-like pairs (q̄ \[h\] > 0), to ± `compressive_limit` · |ΔZ|.
    /// Default 2.
    pub compressive_limit: T,
}

impl<T: Real> Default for FwbParameters<T> {
    /// The prototype's values (BEYOND.md §B): ½, ¼, 2, 2.
    fn default() -> Self {
        Self {
            clip_width: T::from_ratio(1, 2),
            depth_floor: T::from_ratio(1, 4),
            expansive_limit: T::from_int(2),
            compressive_limit: T::from_int(2),
        }
    }
}

/// One pair's reconstructed states and source, as [`SphFwb`] computes them.
#[derive(Debug, Clone, PartialEq)]
pub struct ReconstructedPair<T> {
    /// D after the clip.
    pub shift: T,
    /// U_L* = (h_L*, q_L).
    pub left: State<T>,
    /// U_R* = (h_R*, q_R).
    pub right: State<T>,
    /// c_L: the source added to the left particle's momentum flux (−S̄ or 0).
    pub source_left: T,
    /// c_R: the source added to the right particle's momentum flux (+S̄ or 0).
    pub source_right: T,
}

impl<T: Real> FwbParameters<T> {
    /// Steps 1–4 of [`SphFwb`] for the pair (L, R): depths, discharges and bottoms.
    pub fn reconstruct(
        &self,
        (h_l, q_l, z_l): (&T, &T, &T),
        (h_r, q_r, z_r): (&T, &T, &T),
        g: &T,
    ) -> ReconstructedPair<T> {
        let zero = T::zero();
        let two = T::from_int(2);
        let dz = z_r.clone() - z_l;
        let drop = h_l.clone() - h_r;
        let sum = h_l.clone() + h_r;
        let mean_q = (q_l.clone() + q_r) / &two;
        let shift = if dz == zero {
            zero.clone()
        } else {
            let wet = *h_l > zero && *h_r > zero;
            let froude_like = if wet {
                mean_q.clone() * &mean_q * &sum / (two.clone() * g * h_l * h_l * h_r * h_r)
            } else {
                zero.clone()
            };
            let lower = dz.clone().min(drop.clone());
            let upper = dz.clone().max(drop.clone());
            let width = self.clip_width.clone() * (dz.abs() + drop.abs());
            let (lower, upper) = (lower - &width, upper + &width);
            let denominator = T::one() - froude_like;
            let d = if denominator == zero {
                if dz > zero {
                    upper.clone()
                } else {
                    lower.clone()
                }
            } else {
                dz.clone() / denominator
            };
            d.max(lower).min(upper)
        };
        let floor = self.depth_floor.clone() * h_l.clone().min(h_r.clone());
        let left_depth = (h_l.clone() - shift.clone().max(zero.clone())).max(floor.clone());
        let right_depth = (h_r.clone() + shift.clone().min(zero.clone())).max(floor);
        let (mut source_left, mut source_right) = (zero.clone(), zero.clone());
        if shift != zero && sum > zero {
            let jump = -drop;
            let magnitude = dz.abs();
            let limit = if !(mean_q.clone() * &jump > zero) {
                let mean_h = sum.clone() / &two;
                self.expansive_limit.clone() * magnitude.clone().max((magnitude * mean_h).sqrt())
            } else {
                self.compressive_limit.clone() * magnitude
            };
            let clipped = jump.max(-limit.clone()).min(limit);
            let cube = clipped.clone() * &clipped * &clipped;
            let source = (-(two.clone() * g * &dz * h_l * h_r) + g.clone() * cube / &two) / &sum;
            if shift > zero {
                source_left = -source;
            } else {
                source_right = source;
            }
        }
        ReconstructedPair {
            shift,
            left: State::from_depth_discharge(left_depth, q_l.clone()),
            right: State::from_depth_discharge(right_depth, q_r.clone()),
            source_left,
            source_right,
        }
    }
}

/// The hybrid SPH scheme with a pairwise hydrodynamic reconstruction on the line: "fully
/// well-balanced" pairs that are exact at every steady state, moving or at rest, where
/// S_i = Σ_j C_ij = 0. For a pair (L, R) (L at smaller x), \[a\] = a_R − a_L, ΔZ = \[Z\]:
///
/// 1. q̄ = (q_L + q_R)/2, Φ = q̄² (h_L + h_R) / (2 g h_L² h_R²); when q_L = q_R, exactly,
///    \[q²/(2gh²) + h + Z\] = \[h\] (1 − Φ) + ΔZ, so a Bernoulli steady pair has
///    h_L − h_R = ΔZ/(1 − Φ), with no Bernoulli solve.
/// 2. D = ΔZ/(1 − Φ), clipped to \[m − w, M + w\] ([`FwbParameters::clip_width`]); D = 0 on a
///    flat pair. At a steady state D = h_L − h_R, strictly inside.
/// 3. h_L* = h_L − max(D, 0), h_R* = h_R + min(D, 0), each ≥ [`FwbParameters::depth_floor`]
///    · min(h_L, h_R); q* = q on both sides; F = f(U_L*, U_R*), any numerical flux on (h, q).
/// 4. S̄ = (−2g ΔZ h_L h_R + (g/2) \[h\]_c³)/(h_L + h_R), equal to \[q²/h + gh²/2\] at every
///    steady state; \[h\]_c is \[h\] clipped (expansive/compressive limits). The pair source
///    goes to the side that was cut: c_L = −S̄ if D > 0, c_R = +S̄ if D < 0.
/// 5. dh_i/dt = −Σ_j A_ij F1_ij, dq_i/dt = −Σ_j A_ij (F2_ij + c_i,ij), with
///    A_ij = a_ij/ω_i = 2 ω_j W'_ij (or 2 C_ij/ω_i with corrected weights).
///
/// Where it is exact: q = 0 gives D = ΔZ, Audusse's hydrostatic reconstruction (lake at
/// rest); a flat pair is the plain hybrid SPH pair on (h, q), so mass is always conserved,
/// momentum too on a flat bottom, and a flat-bottom run is the paper's scheme with Z = 0.
/// At a steady state each particle's pair terms sum to (q, q²/h_i + g h_i²/2) · 2 S_i/ω_i:
/// exactness needs S_i = 0 (uniform particles with mirror ghosts, or corrected weights).
///
/// Caveats (BEYOND.md §B): no entropy proof; G1's exactness is in q, and near the crest the
/// discrete steady state differs from the sampled exact one; the discharge error cannot see
/// a state on the wrong branch, so check the depth error and the Bernoulli head's spread.
/// No planar form yet.
pub type SphFwb<T, F> = SidedScheme<F, FwbParameters<T>>;

/// A particle's (h_i, q_i, Z_i) as given.
#[derive(Debug, Clone)]
pub struct PointNode<T> {
    depth: T,
    discharge: T,
    bottom: T,
}

impl<T: Real> SidedPairs<T> for FwbParameters<T> {
    const NAME: &'static str = "sph-fwb";
    const DRY_CAPABLE: bool = false;
    type Node = PointNode<T>;
    /// g.
    type Constants = T;

    fn constants(&self, g: &T, _cloud: &Cloud<T>) -> T {
        g.clone()
    }

    fn node(&self) -> PointNode<T> {
        PointNode {
            depth: T::zero(),
            discharge: T::zero(),
            bottom: T::zero(),
        }
    }

    #[inline]
    fn prepare(&self, _g: &T, node: &mut PointNode<T>, input: NodeInput<'_, T, Line>) {
        node.depth.clone_from(input.depth);
        node.discharge.clone_from(input.discharge[0]);
        node.bottom.clone_from(input.bottom);
    }

    fn pair<F: NumericalFlux>(
        &self,
        flux: &F,
        g: &T,
        link: &Link<T>,
        (l, r): (&PointNode<T>, &PointNode<T>),
        _tmp: &mut T,
        out: &mut LineTerms<T>,
    ) {
        let rec = self.reconstruct(
            (&l.depth, &l.discharge, &l.bottom),
            (&r.depth, &r.discharge, &r.bottom),
            g,
        );
        let f = flux.flux(&rec.left, &rec.right, g);
        let a = &link.weight;
        out.mass = a.clone() * &f.mass;
        out.momentum_left[0] = a.clone() * (f.momentum.clone() + &rec.source_left);
        out.momentum_right[0] = a.clone() * (f.momentum + &rec.source_right);
        out.speed = f.max_speed;
    }
}
