//! The particle schemes: each one file with its pair physics ([`PairScheme`](crate::PairScheme)).
//!
//! | scheme | file | family | geometries | takes dry particles |
//! |---|---|---|---|---|
//! | `sph` (the paper's) | `sph.rs` | free surface (`surface.rs`) | line, plane | no |
//! | `sph-hu` | `sph_hu.rs` | free surface | line, plane | no |
//! | `sph-fwb` | `sph_fwb.rs` | sided pairs (`sided.rs`) | line | no |
//! | `sph-hr` | `sph_hr.rs` | sided pairs | line, plane | yes |
//! | `sph-hr2` | `sph_hr2.rs` (plane's slopes: `plane/slopes.rs`) | sided pairs | line, plane | yes |
//!
//! A family is what its schemes share, written once: the free-surface schemes the paper's
//! flux (7) on V = (H, H u) upwinded by X = h/H, each with its own topography source; the
//! sided-pair schemes a reconstructed pair that gives the mass to one side and has a
//! momentum term for each.

mod sided;
mod sph;
mod sph_fwb;
mod sph_hr;
mod sph_hr2;
mod sph_hu;
mod surface;

pub use sided::{LineTerms, SidedPairs, SidedScheme, SidedTerms};
pub use sph::{PaperScratch, PaperSource, PaperTerms, Sph};
pub use sph_fwb::{FwbParameters, PointNode, ReconstructedPair, SphFwb};
pub use sph_hr::{
    hydrostatic_pair, hydrostatic_terms, Hydrostatic, HydrostaticConstants, HydrostaticNode,
    HydrostaticTerms, SphHr,
};
pub use sph_hr2::{
    minmod, Hydrostatic2, PointOf, SlopeConstants, SlopeGeometry, SlopeNode, Slopes, SphHr2,
};
pub use sph_hu::{PairwiseSource, PairwiseTerms, SphHu};
pub use surface::{
    FluxTerms, GravityConstants, SurfaceNode, SurfaceScheme, SurfaceScratch, SurfaceSource,
    SurfaceTerms, UpwindPair,
};
