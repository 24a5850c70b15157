// A document's fields are its table's keys, of the same names (see the crate's
// documentation): documented where the name does not say it all.
#![allow(missing_docs)]

use crate::Raw;
use serde::Deserialize;
use toml::Spanned;

/// A line case file (`dimension` absent or 1): its top-level keys and tables.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileDoc {
    /// 1 if given (planar files have 2: [`PlanarDoc`](crate::PlanarDoc)).
    pub dimension: Option<Spanned<i64>>,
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
    pub gravity: Option<Raw>,
    pub domain: DomainDoc,
    pub particles: ParticlesDoc,
    pub topography: TopographyDoc,
    pub initial: InitialDoc,
    pub boundary: BoundaryPairDoc,
    #[serde(default)]
    pub output: OutputDoc,
}

/// `[domain]`: the interval [a, b].
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainDoc {
    pub a: Raw,
    pub b: Raw,
}

/// `[particles]`: a uniform count (optionally jittered) or a file `x,volume`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesDoc {
    pub count: Option<Spanned<i64>>,
    pub file: Option<Spanned<String>>,
    pub graded: Option<LineGradedDoc>,
    pub jitter: Option<Raw>,
    pub seed: Option<Spanned<i64>>,
    pub volumes: Option<Spanned<String>>,
}

/// `[topography]`: a profile by name and its parameters, or a table file `x,z`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TopographyDoc {
    pub profile: Spanned<String>,
    pub level: Option<Raw>,
    pub amplitude: Option<Raw>,
    pub height: Option<Raw>,
    pub curvature: Option<Raw>,
    pub centre: Option<Raw>,
    pub position: Option<Raw>,
    pub left: Option<Raw>,
    pub right: Option<Raw>,
    pub file: Option<Spanned<String>>,
    pub depth: Option<Raw>,
    pub half_width: Option<Raw>,
}

/// `[initial]`: the initial state by kind and its parameters, or a table file `x,h,u`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialDoc {
    pub kind: Spanned<String>,
    pub level: Option<Raw>,
    pub slope: Option<Raw>,
    pub h: Option<Raw>,
    pub u: Option<Raw>,
    pub left: Option<Raw>,
    pub right: Option<Raw>,
    pub position: Option<Raw>,
    pub file: Option<Spanned<String>>,
}

/// `[boundary]`: the two ends.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundaryPairDoc {
    pub left: BoundaryDoc,
    pub right: BoundaryDoc,
}

/// One side's condition: its kind and parameters (a line end, or a planar side).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundaryDoc {
    pub kind: Spanned<String>,
    pub discharge: Option<Raw>,
    pub depth: Option<Raw>,
    pub level: Option<Raw>,
    pub file: Option<Spanned<String>>,
}

/// `[output]`: snapshots, series and plots.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputDoc {
    pub snapshot_every: Option<Raw>,
    pub series_every: Option<Spanned<i64>>,
    pub plots: Option<Vec<Spanned<String>>>,
}

/// `[particles.graded]`: a graded line's rule (the coarsest spacing, the ratio, and each
/// refined interval `[[particles.graded.regions]]` with `lower`, `upper`, `spacing`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineGradedDoc {
    pub coarsest: Raw,
    pub ratio: Option<Raw>,
    #[serde(default)]
    pub regions: Vec<LineRefineDoc>,
}

/// One `[[particles.graded.regions]]` of a line.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineRefineDoc {
    pub lower: Raw,
    pub upper: Raw,
    pub spacing: Raw,
}
