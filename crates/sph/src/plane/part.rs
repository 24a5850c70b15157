//! A part of a planar operator: the same operator restricted to a subset of its real
//! particles (the ones a process owns and the halo they read), for running one cloud on
//! several processes.
//!
//! Every kept pair keeps its weight c_ij, offset and normal exactly, its particles renumbered
//! by a map that keeps their order (so pairs stay sorted by (L, R), R > L or a ghost), and a
//! particle's gather order depends only on its offsets ([`GroupedSweep`]'s plan): a particle
//! whose pairs are all kept gets the whole operator's rates bit for bit. The CFL length δ is
//! the whole cloud's, so every part steps with the same Δt.
//!
//! [`GroupedSweep`]: crate::sweep::GroupedSweep

use super::{PlanarCloud, PlanarPair, Plane};
use crate::space::Geometry;
use crate::sweep::Sweep;
use crate::{OperatorError, PairOperator, PairScheme};
use wbsph_real::Real;

/// Where a part's particles come from: `cloud[k]` is the whole cloud's index of the part's
/// cloud index `k` (its real particles first, then its ghosts, each in the whole cloud's
/// order).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PartIndices {
    /// The whole cloud's index of each of the part's cloud indices.
    pub cloud: Vec<usize>,
    /// How many of them are real particles.
    pub real: usize,
}

impl PartIndices {
    /// The map from the whole cloud's indices to the part's (`None`: not in the part).
    pub fn inverse(&self, whole_len: usize) -> Vec<Option<usize>> {
        let mut local = vec![None; whole_len];
        for (k, &g) in self.cloud.iter().enumerate() {
            local[g] = Some(k);
        }
        local
    }
}

impl<T: Real> PlanarCloud<T> {
    /// The part of this cloud made of the real particles `keep` (increasing whole-cloud
    /// indices) and of the ghosts `ghost_kept` accepts among those whose source is kept; a
    /// ghost's source is renumbered.
    pub fn part(
        &self,
        keep: &[usize],
        ghost_kept: impl Fn(usize) -> bool,
    ) -> (PlanarCloud<T>, PartIndices) {
        debug_assert!(
            keep.windows(2).all(|w| w[0] < w[1]) && keep.iter().all(|&i| self.is_real(i))
        );
        let mut local_real = vec![usize::MAX; self.real_len()];
        for (k, &i) in keep.iter().enumerate() {
            local_real[i] = k;
        }
        let mut cloud = keep.to_vec();
        let mut images = Vec::new();
        for (k, image) in self.images().iter().enumerate() {
            let ghost = self.real_len() + k;
            if local_real[image.source] != usize::MAX && ghost_kept(ghost) {
                cloud.push(ghost);
                images.push(super::PlanarImage {
                    source: local_real[image.source],
                    ..*image
                });
            }
        }
        let positions = cloud.iter().map(|&g| self.positions()[g].clone()).collect();
        let volumes = cloud.iter().map(|&g| self.volumes()[g].clone()).collect();
        let lengths =
            (self.smoothing_lengths()).map(|l| cloud.iter().map(|&g| l[g].clone()).collect());
        let part = PlanarCloud::from_parts(
            self.domain().clone(),
            positions,
            volumes,
            keep.len(),
            images,
            lengths,
        );
        (
            part,
            PartIndices {
                cloud,
                real: keep.len(),
            },
        )
    }
}

impl<T: Real, S: PairScheme<T, Plane>> PairOperator<T, Plane, S> {
    /// This operator on the part of its cloud made of the real particles `keep` (increasing
    /// indices) and the ghosts `ghost_kept` accepts (see [`PlanarCloud::part`]): the pairs
    /// whose two particles are kept, with their weights, and this operator's CFL length.
    /// A kept particle with every pair kept has this operator's rates bit for bit; the
    /// others (the halo's rim) have rates of their kept pairs only, which a caller ignores.
    ///
    /// `owned` marks, among the whole cloud's real particles, the part's own: only the pairs
    /// of an owned particle count in the part's max wave speed, so that the largest over
    /// the parts is the whole operator's.
    pub fn part(
        &self,
        keep: &[usize],
        owned: &[bool],
        ghost_kept: impl Fn(usize) -> bool,
    ) -> Result<(Self, PartIndices), OperatorError> {
        let (cloud, indices) = self.cloud.part(keep, ghost_kept);
        let local = indices.inverse(self.cloud.len());
        let pairs: Vec<PlanarPair<T>> = (self.pairs.iter())
            .filter_map(|p| match (local[p.left], local[p.right]) {
                (Some(left), Some(right)) => Some(PlanarPair {
                    left,
                    right,
                    ..p.clone()
                }),
                _ => None,
            })
            .collect();
        let whole_real = |i: usize| self.cloud.is_real(i) && owned[i];
        let counted = (self.pairs.iter())
            .filter(|p| local[p.left].is_some() && local[p.right].is_some())
            .map(|p| whole_real(p.left) || whole_real(p.right))
            .collect();
        Plane::check_pairs(&cloud, &pairs)?;
        let links = (pairs.iter())
            .map(Plane::link)
            .collect::<Option<Vec<_>>>()
            .ok_or(OperatorError::TooManyParticles(cloud.len()))?;
        let sweep =
            <<Plane as Geometry>::Sweep<T> as Sweep<T, Plane>>::new(&cloud, &pairs, S::HALO);
        let inverse_volumes = cloud.volumes().iter().map(|w| T::one() / w).collect();
        let operator = PairOperator {
            constants: self.scheme.constants(self.gravity(), &cloud),
            cloud,
            pairs,
            links,
            inverse_volumes,
            cfl_length: self.cfl_length.clone(),
            sweep,
            parallel_from: self.parallel_from,
            scheme: self.scheme.clone(),
            gravity: self.gravity().clone(),
            counted: Some(counted),
        };
        Ok((operator, indices))
    }
}
