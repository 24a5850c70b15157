// A document's fields are its table's keys, of the same names (see the crate's
// documentation): documented where the name does not say it all.
#![allow(missing_docs)]

use crate::{BoundaryDoc, Raw};
use serde::Deserialize;
use toml::Spanned;

/// A planar case file (`dimension = 2`): its top-level keys and tables.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarDoc {
    /// 2 (checked on the table before this document is read).
    pub dimension: Spanned<i64>,
    pub case: Option<Spanned<String>>,
    pub domain: Option<PlanarDomainDoc>,
    /// A label for the reader of the file; the run does not use it.
    pub name: Option<String>,
    pub precision: Option<Spanned<String>>,
    pub scheme: Option<Spanned<String>>,
    pub kernel: Option<Spanned<String>>,
    pub weights: Option<Spanned<String>>,
    pub smoothing_ratio: Option<Raw>,
    pub flux: Option<Spanned<String>>,
    pub integrator: Option<Spanned<String>>,
    pub cfl: Option<Raw>,
    pub t_end: Option<Raw>,
    #[serde(default)]
    pub particles: PlanarParticlesDoc,
    #[serde(default)]
    pub output: PlanarOutputDoc,
    pub topography: Option<GridDoc>,
    pub initial: Option<PlanarInitialDoc>,
    #[serde(default)]
    pub gauges: Vec<GaugeDoc>,
    pub sides: Option<SidesDoc>,
}

/// A planar file's `[sides]`: axis kinds and side conditions.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SidesDoc {
    pub x: Option<Spanned<String>>,
    pub y: Option<Spanned<String>>,
    pub x_lower: Option<BoundaryDoc>,
    pub x_upper: Option<BoundaryDoc>,
    pub y_lower: Option<BoundaryDoc>,
    pub y_upper: Option<BoundaryDoc>,
}

/// A planar file's `[domain]`: its rectangle.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarDomainDoc {
    pub lower: [Raw; 2],
    pub upper: [Raw; 2],
}

/// A planar file's `[topography]`: a grid file and its scale and offset.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridDoc {
    pub file: Spanned<String>,
    pub scale: Option<Raw>,
    pub offset: Option<Raw>,
}

/// A planar file's `[initial]`: a level, a grid file of levels or depths, a particle
/// file, and regions laid over it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarInitialDoc {
    pub level: Option<Raw>,
    pub level_file: Option<Spanned<String>>,
    pub depth_file: Option<Spanned<String>>,
    pub particles: Option<Spanned<String>>,
    #[serde(default)]
    pub regions: Vec<RegionDoc>,
}

/// One `[[initial.regions]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionDoc {
    pub shape: Spanned<String>,
    pub lower: Option<[Raw; 2]>,
    pub upper: Option<[Raw; 2]>,
    pub centre: Option<[Raw; 2]>,
    pub radius: Option<Raw>,
    pub vertices: Option<Vec<[Raw; 2]>>,
    pub level: Option<Raw>,
    pub depth: Option<Raw>,
    pub u: Option<Raw>,
    pub v: Option<Raw>,
}

/// One `[[gauges]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugeDoc {
    pub name: Spanned<String>,
    pub x: Raw,
    pub y: Raw,
}

/// A planar file's `[particles]`: lattice counts and kind, jitter, volumes, or a cloud file.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarParticlesDoc {
    pub counts: Option<Spanned<[i64; 2]>>,
    pub lattice: Option<Spanned<String>>,
    pub jitter: Option<Raw>,
    pub seed: Option<Spanned<i64>>,
    pub volumes: Option<Spanned<String>>,
    pub file: Option<Spanned<String>>,
    pub graded: Option<GradedDoc>,
}

/// A planar file's `[particles.graded]`: a graded cloud's rule.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradedDoc {
    pub coarsest: Raw,
    pub ratio: Option<Raw>,
    pub seed: Option<Spanned<i64>>,
    pub iterations: Option<Spanned<i64>>,
    #[serde(default)]
    pub regions: Vec<RefineDoc>,
}

/// One `[[particles.graded.regions]]`: a shape (disc: centre, radius; rectangle: lower,
/// upper; polygon: vertices; shore: depth, height, level) and its spacing.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefineDoc {
    pub shape: Spanned<String>,
    pub spacing: Raw,
    pub centre: Option<[Raw; 2]>,
    pub radius: Option<Raw>,
    pub lower: Option<[Raw; 2]>,
    pub upper: Option<[Raw; 2]>,
    pub vertices: Option<Vec<[Raw; 2]>>,
    pub depth: Option<Raw>,
    pub height: Option<Raw>,
    pub level: Option<Raw>,
}

/// A planar file's `[output]`: snapshots, checkpoints, gauges and maxima.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarOutputDoc {
    pub snapshot_every: Option<Raw>,
    pub checkpoint_every: Option<Raw>,
    pub gauge_every: Option<Spanned<i64>>,
    pub maxima: Option<bool>,
    pub arrival_depth: Option<Raw>,
}
