//! First-order finite-volume schemes for the shallow-water equations with topography, the
//! two baselines of Table 1 in Berthon, de Leffe & Michel-Dansac (FVCA VII 2014):
//!
//! - [`HydrostaticReconstruction`] (HR): Audusse, Bouchut, Bristeau, Klein & Perthame,
//!   "A fast and stable well-balanced scheme with hydrostatic reconstruction for shallow
//!   water flows", SIAM J. Sci. Comput. 25 (2004). At interface i+½, Z* = max(Z_i, Z_{i+1}),
//!   h_{i+½−} = max(0, h_i + Z_i − Z*), h_{i+½+} = max(0, h_{i+1} + Z_{i+1} − Z*), velocities
//!   kept; with F* = f(U_{i+½−}, U_{i+½+}),
//!   dU_i/dt = −(F*_{i+½} + (0, g/2 (h_i² − h_{i+½−}²)) − F*_{i−½} − (0, g/2 (h_i² − h_{i−½+}²)))/Δx_i.
//! - [`HydrostaticUpwind`] (HU): after Berthon & Foucher, "Efficient well-balanced
//!   hydrostatic upwind schemes for shallow-water equations", JCP 231 (2012): the flux on
//!   V = (H, Hu), H = h + Z, weighted by the upwind X = h/H, and the source of the
//!   reformulated system (6), g/2 ∂_x(hZ) − g h ∂_x Z = g/2 (Z ∂_x h − h ∂_x Z), as
//!   g/(2Δx_i) [Z_i (h_{i+½} − h_{i−½}) − h_i (Z_{i+½} − Z_{i−½})] with upwind interface
//!   values. Derived here (the paper is not at hand): at a lake at rest the source equals
//!   g H²/(2Δx) (X_{i+½} − X_{i−½}) for *any* upwind choice and cancels the flux difference
//!   exactly; on a flat bottom it telescopes, so momentum is conserved. It is the hybrid SPH
//!   scheme's division-free source (shared/paper/BEYOND.md §A) on uniform cells.
//!
//! Both are [`SpatialOperator`](wbsph_sph::SpatialOperator)s on a cloud whose real
//! particles are the cell centres, volumes the cell widths, and which has at least one ghost
//! cell on each side (set by the `wbsph-swe` boundary conditions).

#![warn(missing_docs)]
// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod finite_volume;
mod hr;
mod hu;
mod muscl;
mod workspace;

pub use finite_volume::{FiniteVolume, InterfaceRule, InterfaceTerms};
pub use hr::{HydrostaticReconstruction, Reconstruction};
pub use hu::{HydrostaticUpwind, Upwind};
pub use muscl::{HydrostaticReconstruction2, MusclWorkspace};
pub use workspace::{FvError, FvWorkspace};

#[cfg(test)]
mod tests;

// The README's examples are compiled and run as doctests, so they cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
