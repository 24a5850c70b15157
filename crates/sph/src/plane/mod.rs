//! The hybrid SPH scheme in the plane (TWO-D.md): fixed particle clouds in a rectangle,
//! pairs with a scalar weight c_ij and a unit vector n_ij, the rotated fluxes of
//! `wbsph-riemann`, the division-free pairwise source, and corrected weights with zero
//! vector row sums. Generic over the float type like the 1D operator; the neighbour search
//! alone runs on f64 positions.

mod cloud;
mod gather;
mod geometry;
mod operator;
mod pairs;
mod spatial;
mod voronoi;
mod weights;

pub use cloud::{PlanarCloud, PlanarImage};
pub use geometry::{AxisBoundary, GeometryError, Lattice, PlanarParticles, Rectangle};
pub use operator::{PlanarEvaluation, PlanarHybridSph, PlanarOperatorError, PlanarSource};
pub use pairs::{build_planar_pairs, planar_row_sums, PlanarPair};
pub use spatial::{PlanarOperator, PlanarRates};
pub use voronoi::{voronoi_volumes, PlanarVolumes};
pub use weights::{check_surrounded, correct_planar_weights, PlanarCorrection, PlanarWeightError};

#[cfg(test)]
mod tests;
