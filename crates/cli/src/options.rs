//! The options of one run, line or plane, parsed once: decimal values are kept as text and
//! parsed at the run's precision, so `--cfl 0.1` is 0.1 correctly rounded to 113 bits in an
//! mp113 run. What a checkpoint stores of them, to resume.

use crate::driver::{OutputPlan, SavedState};
use crate::error::CliError;
use crate::precision::Precision;
use crate::scheme::Scheme;
use crate::setup::CaseSource;
use crate::watch::WatchPlan;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use wbsph::kernels::KernelKind;
use wbsph::real::Real;
use wbsph::riemann::FluxKind;
use wbsph::sph::plane::{Lattice, PlanarVolumes};
use wbsph::sph::{VolumeKind, WeightKind};
use wbsph::swe::{Integrator, PaperCase, PlanarCase};

/// How a planar case lays out its particles: a lattice (counts, square or hexagonal, seeded
/// jitter) or a cloud file, with uniform or Voronoi volumes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlanarLayout {
    /// Particles along x and y; `None`: the case's.
    pub counts: Option<(usize, usize)>,
    /// Square or hexagonal lattice.
    pub lattice: Lattice,
    /// Jitter in spacings (decimal text).
    pub jitter: String,
    /// Seed of the jitter.
    pub seed: u64,
    /// A cloud file (`x,y,volume` rows with a header) instead of the lattice.
    pub cloud: Option<PathBuf>,
    /// A graded cloud's rule (the text of [`crate::grading`]) instead of the lattice; on a
    /// line case, the graded line's rule (the only field of the layout a line run reads).
    pub graded: Option<String>,
    /// Uniform (the lattice's Δx Δy, or the cloud file's) or Voronoi volumes.
    pub volumes: PlanarVolumes,
    /// A bottom from a grid file instead of the case's.
    pub terrain: Option<TerrainFile>,
    /// The initial free surface H = level (h = max(0, level − Z)) instead of the case's
    /// initial state (decimal text).
    pub level: Option<String>,
    /// Regions laid over the initial state, later ones winning (a planar case file's).
    pub regions: Vec<RegionSpec>,
    /// The initial state at rest from a grid file instead of the case's or the level (a
    /// planar case file's `[initial] level_file` or `depth_file`): `(true, file)` a grid of
    /// levels (h = max(0, L − Z)), `(false, file)` a grid of depths.
    pub initial_grid: Option<(bool, PathBuf)>,
    /// The initial state per particle from a file `x,y,h,u,v` (a planar case file's
    /// `[initial] particles`): the real particles in the cloud's order, at their positions.
    pub initial_particles: Option<PathBuf>,
    /// The rectangle `[lower, upper]` (decimal text) instead of the case's, walls on every
    /// side (`--domain`, a planar case file's `[domain]`).
    pub domain: Option<[[String; 2]; 2]>,
    /// Side kinds and conditions as given (`--side x=open`, `--side x-lower=level:wave.csv`,
    /// a planar case file's `[sides]`), applied in order (see [`crate::sides`]).
    pub sides: Vec<String>,
}

/// A bottom from a grid file: `--topography FILE` (an Esri ASCII grid, `.asc`), each value
/// v giving Z = scale · v + offset (decimal text, parsed at the run's precision).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TerrainFile {
    /// The grid file.
    pub path: PathBuf,
    /// `--topography-scale` (1 by default; −1 for depths positive down).
    pub scale: String,
    /// `--topography-offset` (0 by default).
    pub offset: String,
}

/// An initial region as given in a planar case file (`[[initial.regions]]`): its shape, level
/// or depth and velocity, every number as decimal text, and where it was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RegionSpec {
    /// The shape.
    pub shape: ShapeSpec,
    /// `level = L` (true) or `depth = d` (false), and the value.
    pub fill: (bool, String),
    /// (u, v).
    pub velocity: [String; 2],
    /// Where it was written (`FILE: region k, line n`), for errors.
    pub place: String,
}

/// A region's shape, as given.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ShapeSpec {
    /// `lower`, `upper`.
    Rectangle([String; 2], [String; 2]),
    /// `centre`, `radius`.
    Disc([String; 2], String),
    /// `vertices`.
    Polygon(Vec<[String; 2]>),
}

impl ShapeSpec {
    /// `rectangle`, `disc` or `polygon`.
    pub fn name(&self) -> &'static str {
        match self {
            ShapeSpec::Rectangle(..) => "rectangle",
            ShapeSpec::Disc(..) => "disc",
            ShapeSpec::Polygon(_) => "polygon",
        }
    }
}

impl RegionSpec {
    /// The region at precision `T`, or an error naming where it was written, the field and
    /// the value.
    pub fn at<T: Real>(&self) -> Result<wbsph::swe::Region<T>, CliError> {
        use wbsph::swe::{Fill, Region, Shape};
        let fail = |e: wbsph::swe::RegionError| CliError::Case(format!("{}: {e}", self.place));
        let number = |field: &str, text: &str| {
            T::parse_decimal(text)
                .map_err(|e| CliError::Case(format!("{}: {field} = {text}: {e}", self.place)))
        };
        let point = |field: &str, p: &[String; 2]| -> Result<nalgebra::Vector2<T>, CliError> {
            Ok(nalgebra::Vector2::new(
                number(field, &p[0])?,
                number(field, &p[1])?,
            ))
        };
        let shape = match &self.shape {
            ShapeSpec::Rectangle(lower, upper) => {
                Shape::rectangle(point("lower", lower)?, point("upper", upper)?)
            }
            ShapeSpec::Disc(centre, radius) => {
                Shape::disc(point("centre", centre)?, number("radius", radius)?)
            }
            ShapeSpec::Polygon(vertices) => Shape::polygon(
                (vertices.iter())
                    .map(|v| point("vertices", v))
                    .collect::<Result<_, _>>()?,
            ),
        }
        .map_err(fail)?;
        let fill = match &self.fill {
            (true, level) => Fill::Level(number("level", level)?),
            (false, depth) => Fill::Depth(number("depth", depth)?),
        };
        let velocity = [
            number("u", &self.velocity[0])?,
            number("v", &self.velocity[1])?,
        ];
        Region::new(shape, fill, velocity).map_err(fail)
    }
}

impl Default for PlanarLayout {
    fn default() -> Self {
        Self {
            counts: None,
            lattice: Lattice::Square,
            jitter: "0".to_owned(),
            seed: 1,
            cloud: None,
            graded: None,
            volumes: PlanarVolumes::Uniform,
            terrain: None,
            level: None,
            regions: Vec::new(),
            initial_grid: None,
            initial_particles: None,
            domain: None,
            sides: Vec::new(),
        }
    }
}

/// The options of one run on the line or in the plane.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Case: a built-in line or planar case, or a line case file.
    pub case: CaseSource,
    /// Space discretization.
    pub scheme: Scheme,
    /// Float type.
    pub precision: Precision,
    /// Number of uniform real particles (cells) of a line case; `None`: the case's (200
    /// for built-ins).
    pub particles: Option<usize>,
    /// The particles of a planar case.
    pub layout: PlanarLayout,
    /// End time (decimal text); `None`: the case's.
    pub t_end: Option<String>,
    /// Kernel (SPH only).
    pub kernel: KernelKind,
    /// Pair weights (SPH schemes only).
    pub weights: WeightKind,
    /// Jittered particles instead of uniform ones (line SPH schemes only).
    pub disorder: Option<Disorder>,
    /// ℓ/Δx (decimal text, SPH only).
    pub smoothing_ratio: String,
    /// Flux.
    pub flux: FluxKind,
    /// CFL number (decimal text).
    pub cfl: String,
    /// Time integrator.
    pub integrator: Integrator,
    /// Start from the exact steady solution sampled at the particles instead of the case's
    /// initial state (bump cases only).
    pub initial_exact: bool,
    /// Stop early once the steady residual max|dq/dt| is at most this (checked every 200
    /// steps).
    pub steady_tolerance: Option<f64>,
    /// Threads of the run: the SPH pair loop and, from 32768 particles, the state update
    /// (results are the same bits for any number).
    pub threads: usize,
    /// Pairs from which the SPH evaluation runs in parallel (when `threads > 1`).
    pub parallel_min_pairs: usize,
    /// Snapshots, time series, checkpoints, progress.
    pub plan: OutputPlan,
    /// Continue from this checkpointed state instead of the initial state.
    pub resume: Option<SavedState>,
}

/// Jittered particles: `--jitter F --seed S --volumes voronoi|random`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Disorder {
    /// F: positions perturbed by up to F·Δx (decimal text, parsed at the run's precision).
    pub jitter: String,
    /// Seed of the perturbations.
    pub seed: u64,
    /// Volumes: Voronoi cells or independent random ones.
    #[serde(with = "as_text")]
    pub volumes: VolumeKind,
}

/// (De)serializes a value through its `Display` and `FromStr` (its command-line name).
mod as_text {
    use serde::{de::Error, Deserialize, Deserializer, Serializer};
    use std::fmt::Display;
    use std::str::FromStr;

    pub fn serialize<V: Display, S: Serializer>(value: &V, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(value)
    }

    pub fn deserialize<'de, V, D>(d: D) -> Result<V, D::Error>
    where
        V: FromStr,
        V::Err: Display,
        D: Deserializer<'de>,
    {
        String::deserialize(d)?.parse().map_err(D::Error::custom)
    }
}

/// The options of a run as stored in a checkpoint, to resume it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Built-in case name, or the case file's path.
    pub case: String,
    /// Scheme name.
    pub scheme: String,
    /// Precision name.
    pub precision: String,
    /// Uniform particle count, if overridden.
    pub particles: Option<usize>,
    /// End time as given.
    pub t_end: Option<String>,
    /// Kernel name.
    pub kernel: String,
    /// Weights name.
    #[serde(default)]
    pub weights: Option<String>,
    /// Jitter, if any.
    #[serde(default)]
    pub disorder: Option<Disorder>,
    /// A graded line's rule, if any (laid again on resume: the same particles).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub graded: Option<String>,
    /// ℓ/Δx.
    pub smoothing_ratio: String,
    /// Flux name.
    pub flux: String,
    /// CFL number.
    pub cfl: String,
    /// Integrator name.
    pub integrator: String,
    /// Exact initial state.
    pub initial_exact: bool,
    /// Steady tolerance.
    pub steady_tolerance: Option<f64>,
    /// Side outputs.
    pub plan: OutputPlan,
}

/// A planar run's options as its checkpoint stores them: text, parsed again on resume.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanarRecord {
    /// 2 (tells a planar checkpoint from a line one).
    pub dimension: u32,
    /// Case name.
    pub case: String,
    /// Precision name.
    pub precision: String,
    /// Scheme name (checkpoints from before `sph` in the plane have none: sph-hu).
    #[serde(default = "sph_hu")]
    pub scheme: String,
    /// [nx, ny].
    pub counts: [usize; 2],
    /// Lattice name.
    pub lattice: String,
    /// Jitter, as given.
    pub jitter: String,
    /// Seed.
    pub seed: u64,
    /// Weights name.
    pub weights: String,
    /// Kernel name.
    pub kernel: String,
    /// ℓ/Δx, as given.
    pub smoothing_ratio: String,
    /// Flux name.
    pub flux: String,
    /// CFL, as given.
    pub cfl: String,
    /// Integrator name.
    pub integrator: String,
    /// End time, as given.
    pub t_end: Option<String>,
    /// Snapshot interval, as given.
    pub snapshot_every: Option<String>,
    /// Checkpoint interval, as given.
    pub checkpoint_every: Option<String>,
    /// Steps between rows of the series (checkpoints from before the planar series have
    /// none).
    #[serde(default)]
    pub series_every: Option<u64>,
    /// Steady tolerance.
    #[serde(default)]
    pub steady_tolerance: Option<f64>,
    /// Threads.
    pub threads: usize,
    /// The cloud file (read again on resume).
    pub cloud: Option<PathBuf>,
    /// The graded cloud's rule (the cloud is laid again on resume: the same cloud).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub graded: Option<String>,
    /// Volumes name.
    pub volumes: String,
    /// The terrain file and its scale and offset (read again on resume; none before #23).
    #[serde(default)]
    pub topography: Option<(PathBuf, String, String)>,
    /// The initial level, as given.
    #[serde(default)]
    pub level: Option<String>,
    /// Gauges and maxima (none in checkpoints from before them).
    #[serde(flatten)]
    pub watch: WatchPlan,
    /// The rectangle, if the run gave its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<[[String; 2]; 2]>,
    /// Side kinds and conditions, as given (`--side`); the series files are read again on
    /// resume.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sides: Vec<String>,
}

/// The scheme of a planar checkpoint that names none.
fn sph_hu() -> String {
    Scheme::SphHu.name().to_owned()
}

/// The options a checkpoint stores: a planar record (it has `dimension = 2`) or a line one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
// Read once per resume: the size of the planar record does not matter.
#[allow(clippy::large_enum_variant)]
pub enum StoredRun {
    /// A planar run's.
    Plane(PlanarRecord),
    /// A line run's.
    Line(RunRecord),
}

impl StoredRun {
    /// The `wbsph run` words that give these options again (the side outputs aside: see
    /// [`plan`](Self::plan)), with the end time `t_end` if given.
    pub fn words(&self, t_end: Option<&str>) -> Vec<String> {
        let mut words: Vec<String> = vec!["run".to_owned()];
        let mut push = |option: &str, value: &str| {
            words.push(format!("--{option}"));
            words.push(value.to_owned());
        };
        match self {
            StoredRun::Line(r) => {
                push("scheme", &r.scheme);
                push("precision", &r.precision);
                push("flux", &r.flux);
                push("cfl", &r.cfl);
                push("integrator", &r.integrator);
                if r.scheme.parse::<Scheme>().map_or(true, |s| s.is_particle()) {
                    push("kernel", &r.kernel);
                    push("smoothing-ratio", &r.smoothing_ratio);
                }
                if let Some(n) = r.particles {
                    push("particles", &n.to_string());
                }
                if let Some(t) = t_end.map(str::to_owned).or(r.t_end.clone()) {
                    push("t-end", &t);
                }
                if r.initial_exact {
                    push("initial", "exact");
                }
                if let Some(weights) = &r.weights {
                    push("weights", weights);
                }
                if let Some(d) = &r.disorder {
                    push("jitter", &d.jitter);
                    push("seed", &d.seed.to_string());
                    push("volumes", &d.volumes.to_string());
                }
                if let Some(graded) = &r.graded {
                    push("graded", graded);
                }
                words.insert(1, r.case.clone());
            }
            StoredRun::Plane(r) => {
                push("scheme", &r.scheme);
                push("precision", &r.precision);
                push("weights", &r.weights);
                push("kernel", &r.kernel);
                push("smoothing-ratio", &r.smoothing_ratio);
                push("flux", &r.flux);
                push("cfl", &r.cfl);
                push("integrator", &r.integrator);
                push("threads", &r.threads.to_string());
                match (&r.cloud, &r.graded) {
                    (_, Some(graded)) => push("graded", graded),
                    (Some(cloud), None) => {
                        push("cloud", &cloud.display().to_string());
                        if r.volumes != PlanarVolumes::Uniform.name() {
                            push("volumes", &r.volumes);
                        }
                    }
                    (None, None) => {
                        push("particles", &format!("{}x{}", r.counts[0], r.counts[1]));
                        push("lattice", &r.lattice);
                        push("jitter", &r.jitter);
                        push("seed", &r.seed.to_string());
                        push("volumes", &r.volumes);
                    }
                }
                if let Some((path, scale, offset)) = &r.topography {
                    push("topography", &path.display().to_string());
                    push("topography-scale", scale);
                    push("topography-offset", offset);
                }
                if let Some(level) = &r.level {
                    push("level", level);
                }
                if let Some([lower, upper]) = &r.domain {
                    push(
                        "domain",
                        &format!("{},{},{},{}", lower[0], lower[1], upper[0], upper[1]),
                    );
                }
                for side in &r.sides {
                    push("side", side);
                }
                if let Some(t) = t_end.map(str::to_owned).or(r.t_end.clone()) {
                    push("t-end", &t);
                }
                words.insert(1, r.case.clone());
            }
        }
        words
    }

    /// The side outputs the run had (its directory, progress bar and interruption are the
    /// resuming command's).
    pub fn plan(&self) -> OutputPlan {
        match self {
            StoredRun::Line(r) => r.plan.clone(),
            StoredRun::Plane(r) => OutputPlan {
                snapshot_every: r.snapshot_every.clone(),
                checkpoint_every: r.checkpoint_every.clone(),
                series_every: r.series_every,
                watch: r.watch.clone(),
                ..OutputPlan::default()
            },
        }
    }

    /// The steady tolerance the run had.
    pub fn steady_tolerance(&self) -> Option<f64> {
        match self {
            StoredRun::Line(r) => r.steady_tolerance,
            StoredRun::Plane(r) => r.steady_tolerance,
        }
    }
}

impl RunOptions {
    /// The record stored with checkpoints.
    pub fn record(&self) -> StoredRun {
        if let CaseSource::Planar(case) = &self.case {
            let l = &self.layout;
            let (nx, ny) = l.counts.unwrap_or(case.default_counts());
            return StoredRun::Plane(PlanarRecord {
                dimension: 2,
                case: case.name().to_owned(),
                precision: self.precision.to_string(),
                scheme: self.scheme.name().to_owned(),
                counts: [nx, ny],
                lattice: l.lattice.name().to_owned(),
                jitter: l.jitter.clone(),
                seed: l.seed,
                weights: self.weights.name().to_owned(),
                kernel: self.kernel.to_string(),
                smoothing_ratio: self.smoothing_ratio.clone(),
                flux: self.flux.to_string(),
                cfl: self.cfl.clone(),
                integrator: self.integrator.to_string(),
                t_end: self.t_end.clone(),
                snapshot_every: self.plan.snapshot_every.clone(),
                checkpoint_every: self.plan.checkpoint_every.clone(),
                series_every: self.plan.series_every,
                steady_tolerance: self.steady_tolerance,
                threads: self.threads,
                cloud: l.cloud.clone(),
                graded: l.graded.clone(),
                volumes: l.volumes.name().to_owned(),
                topography: (l.terrain.as_ref())
                    .map(|t| (t.path.clone(), t.scale.clone(), t.offset.clone())),
                level: l.level.clone(),
                watch: self.plan.watch.clone(),
                domain: l.domain.clone(),
                sides: l.sides.clone(),
            });
        }
        StoredRun::Line(RunRecord {
            case: match &self.case {
                CaseSource::File(file) => std::fs::canonicalize(&file.path)
                    .unwrap_or_else(|_| file.path.clone())
                    .display()
                    .to_string(),
                other => other.name(),
            },
            scheme: self.scheme.to_string(),
            precision: self.precision.to_string(),
            particles: self.particles,
            t_end: self.t_end.clone(),
            kernel: self.kernel.to_string(),
            weights: Some(self.weights.to_string()),
            disorder: self.disorder.clone(),
            graded: self.layout.graded.clone(),
            smoothing_ratio: self.smoothing_ratio.clone(),
            flux: self.flux.to_string(),
            cfl: self.cfl.clone(),
            integrator: self.integrator.to_string(),
            initial_exact: self.initial_exact,
            steady_tolerance: self.steady_tolerance,
            plan: self.plan.clone(),
        })
    }
}

impl RunOptions {
    /// The defaults of the planar case `case`: its lattice, ℓ/Δx and end time, sph-hu, HLL,
    /// CFL 0.5, explicit Euler, f64.
    pub fn planar(case: PlanarCase) -> Self {
        Self {
            case: CaseSource::Planar(case),
            scheme: Scheme::SphHu,
            smoothing_ratio: case.default_smoothing_ratio(false).to_owned(),
            ..Self::paper(PaperCase::LakeAtRest)
        }
    }

    /// The planar case, if the run is planar.
    pub fn planar_case(&self) -> Option<PlanarCase> {
        match self.case {
            CaseSource::Planar(case) => Some(case),
            _ => None,
        }
    }

    /// The paper's settings for `case`: 200 particles, its end time, cubic kernel, ℓ = Δx,
    /// HLL, CFL 0.5, explicit Euler, f64, SPH.
    pub fn paper(case: PaperCase) -> Self {
        Self {
            case: CaseSource::Paper(case),
            scheme: Scheme::Sph,
            precision: Precision::F64,
            particles: None,
            layout: PlanarLayout::default(),
            t_end: None,
            kernel: KernelKind::Cubic,
            weights: WeightKind::Kernel,
            disorder: None,
            smoothing_ratio: "1".to_owned(),
            flux: FluxKind::Hll,
            cfl: "0.5".to_owned(),
            integrator: Integrator::Euler,
            initial_exact: false,
            steady_tolerance: None,
            threads: 1,
            parallel_min_pairs: 4096,
            plan: OutputPlan::default(),
            resume: None,
        }
    }

    /// Range checks on the decimal options, in f64, with errors naming the option.
    pub fn validate(&self) -> Result<(), CliError> {
        let check = |option: &'static str, text: &str, ok: fn(f64) -> bool, reason: &str| {
            match f64::parse_decimal(text) {
                Ok(v) if ok(v) => Ok(()),
                Ok(_) => Err(CliError::option(option, text, reason)),
                Err(_) => Err(CliError::option(
                    option,
                    text,
                    "not a finite decimal number",
                )),
            }
        };
        if let Some(t) = &self.t_end {
            check("t-end", t, |v| v > 0.0, "must be positive")?;
        }
        check(
            "cfl",
            &self.cfl,
            |v| v > 0.0 && v <= 1.0,
            "must lie in (0, 1]",
        )?;
        check(
            "smoothing-ratio",
            &self.smoothing_ratio,
            |v| v > 0.0,
            "must be positive",
        )?;
        if let Some(d) = &self.disorder {
            check(
                "jitter",
                &d.jitter,
                |v| (0.0..0.5).contains(&v),
                "must lie in [0, 0.5)",
            )?;
        }
        if self.planar_case().is_some() && !self.scheme.has_planar_form() {
            return Err(CliError::option(
                "scheme",
                self.scheme.name(),
                crate::scheme::PLANAR_SCHEMES,
            ));
        }
        if !self.scheme.is_particle() {
            if self.weights != WeightKind::Kernel {
                return Err(CliError::option(
                    "weights",
                    self.weights.name(),
                    &format!("applies to the particle schemes, not to {}", self.scheme),
                ));
            }
            if let Some(d) = &self.disorder {
                return Err(CliError::option(
                    "jitter",
                    &d.jitter,
                    &format!("applies to the particle schemes, not to {}", self.scheme),
                ));
            }
        }
        if let Some(tol) = self.steady_tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return Err(CliError::option(
                    "until-steady",
                    &tol.to_string(),
                    "must be positive",
                ));
            }
        }
        if self.threads == 0 {
            return Err(CliError::option(
                "threads",
                "0",
                "at least 1 thread is needed",
            ));
        }
        if let Some(m) = &self.plan.watch.maxima {
            check(
                "arrival-depth",
                &m.arrival_depth,
                |v| v > 0.0,
                "must be positive",
            )?;
        }
        if self.plan.watch.gauge_every == Some(0) {
            return Err(CliError::option("gauge-every", "0", "must be at least 1"));
        }
        if self.plan.series_every == Some(0) {
            return Err(CliError::option(
                "series-every",
                "0",
                "must be at least 1 (a row every K steps)",
            ));
        }
        if let Some(n) = self.particles {
            if n < 2 {
                return Err(CliError::option(
                    "particles",
                    &n.to_string(),
                    "at least 2 particles are needed",
                ));
            }
            if n > u32::MAX as usize {
                return Err(CliError::option(
                    "particles",
                    &n.to_string(),
                    &format!("at most {} (the pair loop's 32-bit indices)", u32::MAX),
                ));
            }
            if let Some(reason) = self.too_large_for_memory(n) {
                return Err(CliError::option("particles", &n.to_string(), &reason));
            }
        }
        Ok(())
    }

    /// Why `n` particles cannot fit in this machine's memory, if they cannot: a run holds
    /// at least 12 values per particle (x, ω, z, h, q, the next h and q, the rates dh and
    /// dq, H(0), −z and a pair weight), so it needs at least 12 n times a value's size; an
    /// allocation that large would abort the process instead of giving an error. `None`
    /// where the memory cannot be read (not Linux).
    fn too_large_for_memory(&self, n: usize) -> Option<String> {
        let meminfo = std::fs::read_to_string("/proc/meminfo").ok()?;
        let total_kib: f64 = meminfo
            .lines()
            .find_map(|l| l.strip_prefix("MemTotal:"))?
            .trim()
            .trim_end_matches("kB")
            .trim()
            .parse()
            .ok()?;
        let value_bytes = match self.precision {
            Precision::F32 => 4.0,
            Precision::F64 => 8.0,
            Precision::Dd => 16.0,
            // An MPFR value: its 32-byte header and its limbs.
            Precision::Mp(bits) => 32.0 + 8.0 * f64::from(bits.div_ceil(64)),
        };
        const VALUES_PER_PARTICLE: f64 = 12.0;
        let needed = VALUES_PER_PARTICLE * n as f64 * value_bytes;
        let total = total_kib * 1024.0;
        (needed > total).then(|| {
            format!(
                "a run needs at least {:.1} GiB ({} values of {} bytes per particle), and this machine has {:.1} GiB",
                needed / f64::from(1u32 << 30),
                VALUES_PER_PARTICLE,
                value_bytes,
                total / f64::from(1u32 << 30)
            )
        })
    }
}

/// `--particles` for a planar case: `NXxNY` or `N` (N × N).
pub fn parse_counts(text: &str) -> Result<(usize, usize), CliError> {
    let bad = |reason: &str| CliError::option("particles", text, reason);
    let parse = |t: &str| {
        t.trim()
            .parse::<usize>()
            .map_err(|_| bad("expected NXxNY (e.g. 48x48) or N for N × N particles"))
    };
    let (nx, ny) = match text.split_once(['x', '×']) {
        Some((a, b)) => (parse(a)?, parse(b)?),
        None => {
            let n = parse(text)?;
            (n, n)
        }
    };
    if nx < 2 || ny < 2 {
        return Err(bad(
            "a planar cloud needs at least 2 particles along each axis",
        ));
    }
    match nx.checked_mul(ny) {
        Some(total) if total <= u32::MAX as usize => Ok((nx, ny)),
        _ => Err(bad(
            "more particles than the pair loop's 32-bit indices reach",
        )),
    }
}
