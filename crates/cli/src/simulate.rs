//! One simulation at one precision, scheme, kernel and flux: the engine behind `wbsph run`
//! and `wbsph reproduce`. Generic in the float type; results leave as text (every digit) and
//! as f64 (for tables and plots).

use crate::driver::{drive, OutputPlan, SavedState};
use crate::error::CliError;
use crate::precision::Precision;
use crate::scheme::Scheme;
use crate::setup::{prepare, CaseSource, Prepared};
use serde::{Deserialize, Serialize};
use std::time::Instant;
use wbsph::fv::{HydrostaticReconstruction, HydrostaticReconstruction2, HydrostaticUpwind};
use wbsph::kernels::KernelKind;
use wbsph::real::Real;
use wbsph::riemann::{FluxKind, NumericalFlux};
use wbsph::sph::{
    Line, PairOperator, SpatialOperator, Sph, SphFwb, SphHr, SphHr2, SphHu, VolumeKind, WeightKind,
};
use wbsph::swe::{Integrator, ModelError, PaperCase, ShallowWater, ShortSupport, Simulation};

/// The options of one run, parsed once; decimal values are kept as text and parsed at the
/// run's precision, so `--cfl 0.1` is 0.1 correctly rounded to 113 bits in an mp113 run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Case.
    pub case: CaseSource,
    /// Space discretization.
    pub scheme: Scheme,
    /// Float type.
    pub precision: Precision,
    /// Number of uniform real particles (cells); `None`: the case's (200 for built-ins).
    pub particles: Option<usize>,
    /// End time (decimal text); `None`: the case's.
    pub t_end: Option<String>,
    /// Kernel (SPH only).
    pub kernel: KernelKind,
    /// Pair weights (SPH schemes only).
    pub weights: WeightKind,
    /// Jittered particles instead of uniform ones (SPH schemes only).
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
    /// Threads for the SPH pair loop (results are the same bits for any number).
    pub threads: usize,
    /// Pairs from which the SPH evaluation runs in parallel, in tasks of blocks (when
    /// `threads > 1`).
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

impl RunOptions {
    /// The record stored with checkpoints.
    pub fn record(&self) -> RunRecord {
        RunRecord {
            case: match &self.case {
                CaseSource::Paper(case) => case.to_string(),
                CaseSource::File(file) => std::fs::canonicalize(&file.path)
                    .unwrap_or_else(|_| file.path.clone())
                    .display()
                    .to_string(),
            },
            scheme: self.scheme.to_string(),
            precision: self.precision.to_string(),
            particles: self.particles,
            t_end: self.t_end.clone(),
            kernel: self.kernel.to_string(),
            weights: Some(self.weights.to_string()),
            disorder: self.disorder.clone(),
            smoothing_ratio: self.smoothing_ratio.clone(),
            flux: self.flux.to_string(),
            cfl: self.cfl.clone(),
            integrator: self.integrator.to_string(),
            initial_exact: self.initial_exact,
            steady_tolerance: self.steady_tolerance,
            plan: self.plan.clone(),
        }
    }
}

impl RunOptions {
    /// The paper's settings for `case`: 200 particles, its end time, cubic kernel, ℓ = Δx,
    /// HLL, CFL 0.5, explicit Euler, f64, SPH.
    pub fn paper(case: PaperCase) -> Self {
        Self {
            case: CaseSource::Paper(case),
            scheme: Scheme::Sph,
            precision: Precision::F64,
            particles: None,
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

/// What `summary.json` holds. Numbers are rounded to f64; `full_precision` repeats the
/// conserved quantities with every digit of the run's precision.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Case name.
    pub case: String,
    /// Scheme name.
    pub scheme: String,
    /// Float type name (`f64`, `mp113`, ...).
    pub precision: String,
    /// Significand bits.
    pub precision_bits: u32,
    /// Real particles.
    pub particles: usize,
    /// Kernel name (SPH).
    pub kernel: String,
    /// ℓ/Δx (SPH).
    pub smoothing_ratio: f64,
    /// Flux name.
    pub flux: String,
    /// Integrator name.
    pub integrator: String,
    /// CFL number.
    pub cfl: f64,
    /// Time steps taken.
    pub steps: u64,
    /// End time.
    pub t_end: f64,
    /// Wall-clock seconds of the whole run: the particles, pairs and weights, the initial
    /// state, the time loop with its side outputs (snapshots, series, checkpoints) and the
    /// final diagnostics; not the writing of `solution.csv` and this file.
    pub wall_seconds: f64,
    /// Wall-clock seconds of the time steps alone, without the side outputs, the progress
    /// bar and the set-up: the figure to compare between runs.
    pub loop_seconds: f64,
    /// Threads the run used (`--threads`: the pair loop of `sph` and the state update of
    /// runs with 32768 particles or more run in parallel; the others on one).
    pub threads: usize,
    /// max_i |u_i| at t_end.
    pub max_abs_u: f64,
    /// max_i |H_i − H_i(0)| at t_end.
    pub max_abs_free_surface_deviation: f64,
    /// Σ ω_i h_i at t = 0.
    pub mass_initial: f64,
    /// Σ ω_i h_i at t_end.
    pub mass_final: f64,
    /// |Σ ω_i h_i(t_end) − Σ ω_i h_i(0)| / Σ ω_i h_i(0), computed at the run's precision.
    pub relative_mass_change: f64,
    /// Σ ω_i q_i at t = 0.
    pub momentum_initial: f64,
    /// Σ ω_i q_i at t_end.
    pub momentum_final: f64,
    /// √(Σ_i (q_i − q_exact)²): the paper's Table 1 "L2" (no cell width).
    pub discharge_l2: Option<f64>,
    /// max_i |q_i − q_exact|.
    pub discharge_linf: Option<f64>,
    /// Σ_i ω_i |h_i − h_exact|.
    pub depth_l1: Option<f64>,
    /// max_i |h_i − h_exact|.
    pub depth_linf: Option<f64>,
    /// max_i |dq_i/dt| at t_end: 0 at a discrete steady state.
    pub steady_residual: f64,
    /// Mass and momentum with every digit.
    pub full_precision: FullPrecision,
}

/// Conserved quantities as decimal text at the run's precision.
#[derive(Debug, Clone, Serialize)]
pub struct FullPrecision {
    /// Σ ω_i h_i at t = 0.
    pub mass_initial: String,
    /// Σ ω_i h_i at t_end.
    pub mass_final: String,
    /// Σ ω_i q_i at t = 0.
    pub momentum_initial: String,
    /// Σ ω_i q_i at t_end.
    pub momentum_final: String,
    /// max_i |u_i| at t_end.
    pub max_abs_u: String,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Rows x, z, h, u, q, H as text, one per real particle.
    pub rows: Vec<Vec<String>>,
    /// Per-particle f64 values for tables and plots.
    pub profile: Profile,
    /// Summary.
    pub summary: Summary,
    /// Rows of the diagnostics series (`--series-every`), as in `series.csv`.
    pub series: Vec<Vec<String>>,
}

/// Per-particle values rounded to f64.
#[derive(Debug, Clone, Default)]
pub struct Profile {
    /// Positions.
    pub x: Vec<f64>,
    /// Bottom.
    pub z: Vec<f64>,
    /// Depth.
    pub h: Vec<f64>,
    /// Discharge.
    pub q: Vec<f64>,
    /// Velocity.
    pub u: Vec<f64>,
    /// Exact depth at t_end.
    pub h_exact: Vec<f64>,
    /// Exact discharge at t_end.
    pub q_exact: Vec<f64>,
    /// |h_i − h_exact| computed at the run's precision (at a lake at rest: |H_i − H0|).
    pub h_error: Vec<f64>,
}

/// Parses a decimal option at the run's precision.
fn parse_at<T: Real>(option: &'static str, text: &str) -> Result<T, CliError> {
    T::parse_decimal(text).map_err(|e| CliError::option(option, text, &e.to_string()))
}

fn fv_error(e: wbsph::fv::FvError) -> ModelError {
    ModelError::Scheme(e.to_string())
}

/// What to do with a built model: the visitor [`build_model`] hands the model to, whatever
/// its operator type (SPH, HR or HU).
trait ModelJob<T: Real> {
    type Output;
    fn with<O: SpatialOperator<T, Geometry = Line>>(
        self,
        options: &RunOptions,
        model: ShallowWater<T, O>,
        prepared: Prepared<T>,
    ) -> Result<Self::Output, CliError>;
}

/// A kernel support too short for some particle is the `--smoothing-ratio` option's fault
/// when the case is built in (a case file's error names the file and its `smoothing_ratio`).
fn smoothing_option(options: &RunOptions, error: ModelError) -> CliError {
    match (&options.case, error) {
        (CaseSource::Paper(_), ModelError::SmoothingTooShort(short)) => {
            let ShortSupport {
                ratio,
                index,
                x,
                reach,
                gap,
                smallest,
            } = *short;
            CliError::option(
                "smoothing-ratio",
                &ratio,
                &format!("too small: particle {index} at x = {x} has no neighbour within the kernel support κℓ = {reach}. Give --smoothing-ratio above {smallest}: κℓ must exceed {gap}, the widest gap between a particle and its nearest neighbour"),
            )
        }
        (_, error) => error.into(),
    }
}

/// Prepares the case and builds the model of `options` in `T` with `flux`, on the chosen
/// scheme, then hands it to `job`: `wbsph run` and `wbsph check` build alike.
fn build_model<T: Real, F: NumericalFlux, J: ModelJob<T>>(
    options: &RunOptions,
    flux: F,
    job: J,
) -> Result<J::Output, CliError> {
    let ratio: T = parse_at("smoothing-ratio", &options.smoothing_ratio)?;
    let disorder = match &options.disorder {
        Some(d) => Some((parse_at::<T>("jitter", &d.jitter)?, d.seed, d.volumes)),
        None => None,
    };
    let prepared = prepare::<T>(
        &options.case,
        options.particles,
        options.initial_exact,
        disorder,
    )?;
    let spec = prepared
        .spec
        .clone()
        .with_smoothing_ratio(ratio)
        .with_weights(options.weights);
    let bottom = prepared.bottom.clone();
    let kernel = &options.kernel;
    match options.scheme {
        Scheme::Sph => {
            let model = spec
                .build_pairwise(bottom, kernel, |cloud, pairs, g| {
                    let op = PairOperator::with_pairs(cloud, pairs, Sph::new(flux), g)?;
                    Ok(op.parallel_above(options.parallel_min_pairs))
                })
                .map_err(|e| smoothing_option(options, e))?;
            job.with(options, model, prepared)
        }
        Scheme::SphHu => {
            let model = spec
                .build_pairwise(bottom, kernel, |cloud, pairs, g| {
                    let op = PairOperator::with_pairs(cloud, pairs, SphHu::new(flux), g)?;
                    Ok(op.parallel_above(options.parallel_min_pairs))
                })
                .map_err(|e| smoothing_option(options, e))?;
            job.with(options, model, prepared)
        }
        Scheme::SphFwb => {
            let model = spec
                .build_pairwise(bottom, kernel, |cloud, pairs, g| {
                    let scheme = SphFwb::<T, _>::new(flux);
                    let op = PairOperator::with_pairs(cloud, pairs, scheme, g)?;
                    Ok(op.parallel_above(options.parallel_min_pairs))
                })
                .map_err(|e| smoothing_option(options, e))?;
            job.with(options, model, prepared)
        }
        Scheme::SphHr => {
            let model = spec
                .build_pairwise(bottom, kernel, |cloud, pairs, g| {
                    let op = PairOperator::with_pairs(cloud, pairs, SphHr::new(flux), g)?;
                    Ok(op.parallel_above(options.parallel_min_pairs))
                })
                .map_err(|e| smoothing_option(options, e))?;
            job.with(options, model, prepared)
        }
        Scheme::SphHr2 => {
            // Ghosts over 2κℓ: the slopes of the ghosts in pairs need their own neighbours.
            let ghosts = wbsph::kernels::Kernel::support::<T>(kernel) * T::from_int(2);
            let model = spec
                .build_pairwise_with_ghosts(bottom, kernel, &ghosts, |cloud, pairs, g| {
                    let op = PairOperator::with_pairs(cloud, pairs, SphHr2::new(flux), g)?;
                    Ok(op.parallel_above(options.parallel_min_pairs))
                })
                .map_err(|e| smoothing_option(options, e))?;
            job.with(options, model, prepared)
        }
        Scheme::Hr => {
            let model = spec.build_operator(bottom, &T::one(), |cloud, _, g| {
                HydrostaticReconstruction::new(cloud, flux, g).map_err(fv_error)
            })?;
            job.with(options, model, prepared)
        }
        Scheme::Hr2 => {
            // Two ghost cells per side: the MUSCL stencil of the ghost next to the boundary.
            let model = spec.build_operator(bottom, &T::from_int(2), |cloud, _, g| {
                HydrostaticReconstruction2::new(cloud, flux, g).map_err(fv_error)
            })?;
            job.with(options, model, prepared)
        }
        Scheme::Hu => {
            let model = spec.build_operator(bottom, &T::one(), |cloud, _, g| {
                HydrostaticUpwind::new(cloud, flux, g).map_err(fv_error)
            })?;
            job.with(options, model, prepared)
        }
    }
}

/// The end time: `--t-end`/`t_end` if given, else the case's own.
fn end_time<T: Real>(options: &RunOptions, case_end: Option<T>) -> Result<T, CliError> {
    match (&options.t_end, case_end) {
        (Some(text), _) => parse_at("t-end", text),
        (None, Some(t)) => Ok(t),
        (None, None) => Err(CliError::option(
            "t-end",
            "",
            "the case file sets no end time: give t_end or --t-end",
        )),
    }
}

/// Runs the model: [`finish`].
struct RunJob {
    /// When the run started (before the particles were built), for `wall_seconds`.
    started: Instant,
}

impl<T: Real> ModelJob<T> for RunJob {
    type Output = Outcome;
    fn with<O: SpatialOperator<T, Geometry = Line>>(
        self,
        options: &RunOptions,
        model: ShallowWater<T, O>,
        prepared: Prepared<T>,
    ) -> Result<Outcome, CliError> {
        finish(options, model, prepared, self.started)
    }
}

/// Validates the model and its initial state without running: what `wbsph check` reports.
struct CheckJob;

impl<T: Real> ModelJob<T> for CheckJob {
    type Output = String;
    fn with<O: SpatialOperator<T, Geometry = Line>>(
        self,
        options: &RunOptions,
        model: ShallowWater<T, O>,
        prepared: Prepared<T>,
    ) -> Result<String, CliError> {
        let cfl: T = parse_at("cfl", &options.cfl)?;
        let t_end = end_time(options, prepared.t_end)?;
        let cloud = model.operator().cloud();
        let (n, ghosts) = (model.positions().len(), cloud.len() - model.positions().len());
        let sim = Simulation::new(model, prepared.h, Some([prepared.q]), cfl, options.integrator)?;
        Ok(format!(
            "{n} particles + {ghosts} ghosts, scheme {}, t_end = {t_end}, mass {}, {} bits",
            options.scheme,
            sim.diagnostics().mass,
            T::precision()
        ))
    }
}

/// Runs `options` in the float type `T` with the flux `flux`, on the chosen scheme.
pub fn simulate_in<T: Real, F: NumericalFlux>(
    options: &RunOptions,
    flux: F,
) -> Result<Outcome, CliError> {
    let started = Instant::now();
    build_model::<T, F, _>(options, flux, RunJob { started })
}

/// Runs a built model to the end time and measures it against the exact solution, if any.
fn finish<T: Real, O: SpatialOperator<T, Geometry = Line>>(
    options: &RunOptions,
    model: ShallowWater<T, O>,
    prepared: Prepared<T>,
    started: Instant,
) -> Result<Outcome, CliError> {
    let cfl: T = parse_at("cfl", &options.cfl)?;
    let t_end: T = end_time(options, prepared.t_end)?;
    let exact = prepared.exact;
    let mut sim = match &options.resume {
        None => Simulation::new(model, prepared.h, Some([prepared.q]), cfl, options.integrator)?,
        Some(saved) => {
            let parse = |field: &'static str, v: &[String]| -> Result<Vec<T>, CliError> {
                v.iter()
                    .map(|t| {
                        T::parse_decimal(t)
                            .map_err(|e| CliError::Case(format!("checkpoint {field}: {e}")))
                    })
                    .collect()
            };
            let time = T::parse_decimal(&saved.time)
                .map_err(|e| CliError::Case(format!("checkpoint time: {e}")))?;
            Simulation::resume(
                model,
                parse("h", &saved.h)?,
                [parse("q", &saved.q)?],
                parse("initial_free_surface", &saved.initial_free_surface)?,
                time,
                saved.steps,
                cfl,
                options.integrator,
            )?
        }
    };
    if !(*sim.time() < t_end) {
        if options.resume.is_some() && *sim.time() == t_end {
            let dir = options
                .plan
                .dir
                .as_deref()
                .unwrap_or(std::path::Path::new("DIR"));
            return Err(CliError::Case(format!(
                "the run in {} is complete: it reached t = {}, its end time {}. To extend it, give a later end time: `wbsph resume {} --t-end T` with T > {}. The extension starts from the saved state, whose last step was shortened to land on t = {}, so it equals a longer run from the start only up to the step before that one",
                dir.display(),
                sim.time(),
                t_end,
                dir.display(),
                sim.time(),
                sim.time()
            )));
        }
        return Err(CliError::option(
            "t-end",
            &t_end.to_string(),
            &format!("must be after the time reached, t = {}", sim.time()),
        ));
    }
    let initial = sim.diagnostics();
    let (mass0, momentum0) = match &options.resume {
        Some(saved) => (saved.mass_initial.clone(), saved.momentum_initial.clone()),
        None => (initial.mass.to_string(), initial.momentum[0].to_string()),
    };
    let [initial_momentum] = initial.momentum;
    let (mass0_t, momentum0_t): (T, T) = (
        T::parse_decimal(&mass0).unwrap_or(initial.mass),
        T::parse_decimal(&momentum0).unwrap_or(initial_momentum),
    );
    let header = serde_json::to_value(options.record()).expect("serializable");
    let report = drive(
        &mut sim,
        &t_end,
        options.steady_tolerance,
        &options.plan,
        &header,
        &mass0,
        &momentum0,
        options.resume.as_ref(),
    )?;
    let last = sim.diagnostics();
    let (_, steady_residual) = sim.residual();

    let model = sim.model();
    let x = model.positions();
    let w = model.volumes();
    let z = model.bottom();
    let [u] = sim.velocity();
    let (h, [q]) = (sim.depth(), sim.discharge());
    let (mut q_sq, mut q_max, mut h_l1, mut h_max) = (T::zero(), T::zero(), T::zero(), T::zero());
    let mut rows = Vec::with_capacity(x.len());
    let mut profile = Profile::default();
    for i in 0..x.len() {
        let (h_ex, q_ex) = match &exact {
            Some(e) => e.at(&x[i], &z[i], sim.time()),
            None => (h[i].clone(), q[i].clone()),
        };
        let dq = (q[i].clone() - &q_ex).abs();
        let dh = (h[i].clone() - &h_ex).abs();
        q_sq += dq.square();
        q_max = q_max.max(dq);
        h_l1 += w[i].clone() * &dh;
        h_max = h_max.max(dh.clone());
        let free_surface = h[i].clone() + &z[i];
        rows.push(vec![
            x[i].to_string(),
            z[i].to_string(),
            h[i].to_string(),
            u[i].to_string(),
            q[i].to_string(),
            free_surface.to_string(),
        ]);
        profile.x.push(x[i].as_f64());
        profile.z.push(z[i].as_f64());
        profile.h.push(h[i].as_f64());
        profile.q.push(q[i].as_f64());
        profile.u.push(u[i].as_f64());
        profile.h_exact.push(h_ex.as_f64());
        profile.q_exact.push(q_ex.as_f64());
        profile.h_error.push(dh.as_f64());
    }
    let wall_seconds = started.elapsed().as_secs_f64();
    let measured = |v: T| exact.as_ref().map(|_| v.as_f64());
    let decimal = |text: &str| f64::parse_decimal(text).unwrap_or(f64::NAN);
    let summary = Summary {
        case: options.case.name(),
        scheme: options.scheme.to_string(),
        precision: options.precision.to_string(),
        precision_bits: T::precision(),
        particles: x.len(),
        kernel: options.kernel.to_string(),
        smoothing_ratio: decimal(&options.smoothing_ratio),
        flux: options.flux.to_string(),
        integrator: options.integrator.to_string(),
        cfl: decimal(&options.cfl),
        steps: sim.steps(),
        t_end: sim.time().as_f64(),
        wall_seconds,
        loop_seconds: report.step_seconds,
        threads: rayon::current_num_threads(),
        max_abs_u: last.max_abs_velocity.as_f64(),
        max_abs_free_surface_deviation: last.max_free_surface_deviation.as_f64(),
        mass_initial: mass0_t.as_f64(),
        mass_final: last.mass.as_f64(),
        relative_mass_change: ((last.mass.clone() - &mass0_t) / &mass0_t).abs().as_f64(),
        momentum_initial: momentum0_t.as_f64(),
        momentum_final: last.momentum[0].as_f64(),
        discharge_l2: measured(q_sq.sqrt()),
        discharge_linf: measured(q_max),
        depth_l1: measured(h_l1),
        depth_linf: measured(h_max),
        steady_residual: steady_residual.as_f64(),
        full_precision: FullPrecision {
            mass_initial: mass0.clone(),
            mass_final: last.mass.to_string(),
            momentum_initial: momentum0.clone(),
            momentum_final: last.momentum[0].to_string(),
            max_abs_u: last.max_abs_velocity.to_string(),
        },
    };
    Ok(Outcome {
        rows,
        profile,
        summary,
        series: report.series,
    })
}

/// Checks `options` at its precision.
pub fn check(options: &RunOptions) -> Result<String, CliError> {
    options.validate()?;
    let result = crate::with_precision_type!(options.precision, T => {
        wbsph::riemann::with_flux!(options.flux, f => build_model::<T, _, _>(options, f, CheckJob))
    });
    in_file(options, result)
}

/// Runs `options` at its precision and flux.
pub fn simulate(options: &RunOptions) -> Result<Outcome, CliError> {
    options.validate()?;
    let run = || {
        crate::with_precision_type!(options.precision, T => {
            wbsph::riemann::with_flux!(options.flux, f => simulate_in::<T, _>(options, f))
        })
    };
    // The run goes in a pool of exactly `--threads` threads (one included), so that no part
    // of it (the state update of large runs) spreads over rayon's global pool unasked, and
    // `threads` in the summary is what it used. Workers get the run's MPFR precision when
    // they start.
    let bits = match options.precision {
        Precision::Mp(bits) => Some(bits),
        _ => None,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .start_handler(move |_| {
            if let Some(bits) = bits {
                wbsph::real::set_thread_precision(bits).expect("validated precision");
            }
        })
        .build()
        .map_err(|e| CliError::option("threads", &options.threads.to_string(), &e.to_string()))?;
    in_file(options, pool.install(run))
}

/// Errors of a case-file run name the file (model errors name the field, index and value).
fn in_file<R>(options: &RunOptions, result: Result<R, CliError>) -> Result<R, CliError> {
    match (&options.case, result) {
        (CaseSource::File(file), Err(CliError::Model(e))) => {
            Err(CliError::Case(format!("{}: {e}", file.path.display())))
        }
        (_, result) => result,
    }
}
