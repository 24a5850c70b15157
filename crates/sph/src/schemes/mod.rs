//! The particle schemes: each one file with its pair physics ([`PairScheme`](crate::PairScheme)).
//!
//! | scheme | file | geometries | takes dry particles |
//! |---|---|---|---|
//! | `sph` (the paper's) | `sph.rs` | line, plane | no |
//! | `sph-hu` | `sph_hu.rs` | line, plane | no |
//! | `sph-fwb` | `sph_fwb.rs` | line | no |
//! | `sph-hr` | `sph_hr.rs` | line | yes |
//! | `sph-hr2` | `sph_hr2.rs` | line | yes |

mod line_terms;
mod sph;
mod sph_fwb;
mod sph_hr;
mod sph_hr2;
mod sph_hu;
mod surface;

pub use line_terms::{LineTerms, PointNode};
pub use sph::{GravityConstants, Sph, SphScratch, SphTerms};
pub use sph_fwb::{FwbParameters, ReconstructedPair, SphFwb};
pub use sph_hr::{hydrostatic_pair, HydrostaticConstants, HydrostaticNode, HydrostaticTerms, SphHr};
pub use sph_hr2::{minmod, SlopeNode, SphHr2};
pub use sph_hu::{SphHu, SphHuScratch, SphHuTerms};
pub use surface::SurfaceNode;
