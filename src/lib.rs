//! **wbsph**: the conservative, well-balanced hybrid SPH scheme for the shallow-water
//! equations of Berthon, de Leffe & Michel-Dansac (FVCA VII, 2014), as float-generic,
//! reusable components. This crate re-exports the workspace's crates:
//!
//! - [`real`]: the [`Real`](real::Real) float trait, for `f32`, `f64` and MPFR
//!   [`Mp<BITS>`](real::Mp) (feature `mpfr`, on by default);
//! - [`kernels`]: SPH kernels W (cubic B-spline, Wendland C2/C4, quintic);
//! - [`riemann`]: shallow-water numerical fluxes (Rusanov, HLL, Roe, exact Godunov);
//! - [`sph`]: particles, pairs and the hybrid SPH operator (7)–(9);
//! - [`swe`]: topography, ghost-particle boundaries, time stepping, the simulation driver;
//! - [`fv`]: the finite-volume baselines of Table 1 (hydrostatic reconstruction and upwind).
//!
//! ```
//! use wbsph::prelude::*;
//!
//! /// The paper's lake at rest (Figure 1) for one simulated second, in any precision.
//! fn lake_at_rest<T: Real>() -> T {
//!     let spec = ModelSpec::uniform(T::zero(), T::from_int(25), 200);
//!     let model = spec.build(&Topography::paper_sine_exponential(), &CubicSpline, HllDavis).unwrap();
//!     let h = model.lake_at_rest_depth(&T::from_ratio(1, 2)).unwrap();
//!     let mut sim = Simulation::new(model, h, None, T::from_ratio(1, 2), Integrator::Euler).unwrap();
//!     sim.run_until(&T::one(), |_| Ok(())).unwrap();
//!     sim.diagnostics().max_abs_velocity
//! }
//! assert!(lake_at_rest::<f64>() < 1e-13);
//! # #[cfg(feature = "mpfr")]
//! assert!(lake_at_rest::<wbsph::real::Quad>() < wbsph::real::Quad::from_ratio(1, 1_000_000_000_000_000_000));
//! ```

#![warn(missing_docs)]

pub use wbsph_fv as fv;
pub use wbsph_kernels as kernels;
pub use wbsph_real as real;
pub use wbsph_riemann as riemann;
pub use wbsph_sph as sph;
pub use wbsph_swe as swe;

/// The names most programs need.
pub mod prelude {
    pub use wbsph_kernels::{
        CubicSpline, Kernel, KernelKind, QuinticSpline, WendlandC2, WendlandC4,
    };
    pub use wbsph_real::{Dd, One, Real, Zero};
    #[cfg(feature = "mpfr")]
    pub use wbsph_real::{Mp, MpDyn, Quad};
    pub use wbsph_riemann::{
        FluxKind, Godunov, HllDavis, HllEinfeldt, NumericalFlux, Roe, Rusanov, State,
    };
    pub use wbsph_sph::plane::Plane;
    pub use wbsph_sph::{
        Cloud, FwbParameters, Geometry, HybridSph, Line, PairOperator, PairScheme, Particles,
        SpatialOperator, Sph, SphFwb, SphHr, SphHr2, SphHu, VolumeKind, WeightKind,
    };
    pub use wbsph_swe::{
        Boundary, Diagnostics, Integrator, ModelSpec, ShallowWater, Simulation, Topography,
    };
}

/// The README's code blocks, compiled as doctests so the README stays true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
