//! The hybrid SPH scheme in the plane (TWO-D.md): fixed particle clouds in a rectangle,
//! pairs with a scalar weight c_ij and a unit vector n_ij, the rotated fluxes of
//! `wbsph-riemann`, and corrected weights with zero vector row sums. The schemes are the
//! line's ([`Sph`](crate::Sph), [`SphHu`](crate::SphHu), [`SphHr`](crate::SphHr)) on the
//! [`Plane`] geometry;
//! generic over the float type like the line; the neighbour search alone runs on f64
//! positions.

mod cloud;
mod geometry;
mod grading;
pub(crate) mod hull;
mod pairs;
mod part;
mod slopes;
mod space;
mod voronoi;
mod weights;

pub use cloud::{PlanarCloud, PlanarImage};
pub use geometry::{AxisBoundary, GeometryError, Lattice, PlanarParticles, Rectangle};
pub use grading::{
    GradedCloud, GradingError, GradingRule, Refinement, RefinementRegion, SpacingField,
};
pub use pairs::{build_graded_planar_pairs, build_planar_pairs, planar_row_sums, PlanarPair};
pub use part::PartIndices;
pub use space::{PlanarLink, PlanarNodeState, Plane, PlaneAround};
pub use voronoi::{voronoi_volumes, PlanarVolumes};
pub use weights::{
    check_surrounded, correct_planar_weights, normalize_planar_moments, PlanarCorrection,
    PlanarNormalization, PlanarWeightError,
};

use crate::{OperatorError, PairOperator, PairScheme};
use wbsph_kernels::{Kernel, PlanarKernel};
use wbsph_real::Real;

/// A [`PairScheme`] in the plane.
pub type PlaneOperator<T, S> = PairOperator<T, Plane, S>;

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

impl<T: Real, S: PairScheme<T, Plane>> PairOperator<T, Plane, S> {
    /// Builds the pairs of `cloud` for `kernel` and ℓ = `ell` with the kernel weights
    /// c_LR = ω_L ω_R |∂W₂/∂r (r_LR)|, for `scheme` and gravity `gravity`.
    pub fn new<K: Kernel>(
        cloud: PlanarCloud<T>,
        kernel: &PlanarKernel<T, K>,
        ell: &T,
        scheme: S,
        gravity: T,
    ) -> Result<Self, PlanarOperatorError> {
        if !(ell.is_finite() && ell.gt_zero()) {
            return Err(OperatorError::SmoothingLength(ell.to_string()).into());
        }
        let pairs = build_planar_pairs(&cloud, kernel, ell)?;
        Ok(Self::with_pairs(cloud, pairs, scheme, gravity)?)
    }
}

#[cfg(test)]
mod dry_tests;
#[cfg(test)]
mod graded_tests;
#[cfg(test)]
mod tests;
