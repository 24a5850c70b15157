//! The one-dimensional shallow-water model
//!
//! ∂_t h + ∂_x (h u) = 0,   ∂_t (h u) + ∂_x (h u² + g h²/2) = −g h ∂_x Z,
//!
//! discretized by the well-balanced hybrid SPH operator of `wbsph-sph` (Berthon, de Leffe &
//! Michel-Dansac, FVCA VII 2014): topography, boundary conditions by ghost particles that
//! fill the kernel support, CFL time steps, explicit Euler (the paper's scheme) or SSP
//! Runge–Kutta, and a [`Simulation`] driver with diagnostics. The plane's model is the
//! same on [`PlanarSpec`]; [`distributed`] shares a planar run by several processes (threads,
//! or MPI with the feature `mpi`) with the one-process run's bits.
//!
//! ```
//! use wbsph_kernels::CubicSpline;
//! use wbsph_real::Real;
//! use wbsph_riemann::HllDavis;
//! use wbsph_swe::{Boundary, Integrator, ModelSpec, Simulation, Topography};
//!
//! /// The paper's Figure 1 lake at rest, for a short time, in any float type.
//! fn lake<T: Real>() -> T {
//!     let spec = ModelSpec::uniform(T::zero(), T::from_int(25), 200)
//!         .with_boundaries(Boundary::Wall, Boundary::Wall);
//!     let topography = Topography::paper_sine_exponential();
//!     let model = spec.build(&topography, &CubicSpline, HllDavis).unwrap();
//!     let level = T::from_ratio(1, 2);
//!     let h = model.lake_at_rest_depth(&level).unwrap();
//!     let mut sim = Simulation::new(model, h, None, T::from_ratio(1, 2), Integrator::Euler).unwrap();
//!     sim.run_until(&T::from_int(1), |_| Ok(())).unwrap();
//!     sim.diagnostics().max_abs_velocity
//! }
//! assert!(lake::<f64>() < 1e-13);
//! ```

#![warn(missing_docs)]
// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Errors carry every value as full-precision text; they are built once, on the way out.
#![allow(clippy::result_large_err)]

mod boundary;
mod cases;
mod conical;
pub mod distributed;
mod error;
pub mod exact;
mod ghosts;
mod integrator;
mod model;
mod plane_case;
pub mod radial;
mod regions;
mod series;
mod simulation;
mod spec;
mod stepping;
mod terrain;
mod thacker2d;
mod topography;

pub use boundary::{Boundary, Side};
pub use cases::{ExactCase, PaperCase};
pub use conical::ConicalIsland;
pub use error::{ModelError, ShortSupport, SimulationError};
pub use integrator::Integrator;
pub use model::{PointOf, ShallowWater};
pub use plane_case::{PlanarCase, PlanarModel, PlanarSpec};
pub use regions::{lay_regions, Fill, Region, RegionError, Shape};
pub use series::{SeriesError, TimeSeries};
pub use simulation::{Diagnostics, Simulation, VectorOf};
pub use spec::ModelSpec;
pub use stepping::norm;
pub use terrain::{TerrainError, TerrainGrid};
pub use thacker2d::{PlanarThacker, RadialThacker, Thacker2d};
pub use topography::Topography;

#[cfg(test)]
mod tests;

#[cfg(test)]
mod exact_tests;

// The README's examples are compiled and run as doctests, so they cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

#[cfg(test)]
mod forcing_tests;
