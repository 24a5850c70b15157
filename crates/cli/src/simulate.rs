//! One run at one precision, scheme, flux and geometry: the engine behind `wbsph run`,
//! `wbsph check`, `wbsph resume` and `wbsph reproduce`, for line and planar cases alike.
//!
//! Only `start` and the scheme dispatch above it name an operator type: what the hot loop
//! needs (precision × scheme × flux) is compiled once per combination; the run itself (the
//! driver, the outputs, the summaries) sees a [`Stepper`](crate::stepper::Stepper) and is
//! compiled once per float type.

use crate::driver::{drive, Start};
use crate::error::CliError;
use crate::outcome::{line_outcome, planar_outcome, Ended, PlanarSetup};
use crate::precision::{FluxBody, Precision, RunFloat};
use crate::scheme::Scheme;
use crate::setup::{parse_at, planar_spec, prepare, CaseSource, Prepared};
use crate::stepper::{AsPoints, Stepper};
use std::time::Instant;
use wbsph::fv::{HydrostaticReconstruction, HydrostaticReconstruction2, HydrostaticUpwind};
use wbsph::real::Real;
use wbsph::riemann::NumericalFlux;
use wbsph::sph::plane::{PlanarCorrection, Plane};
use wbsph::sph::{
    Components, Geometry, PairOperator, PairScheme, ParticleSet, SpatialOperator, Sph, SphFwb,
    SphHr, SphHr2, SphHu,
};
use wbsph::swe::{
    ExactCase, Integrator, ModelError, PlanarCase, PlanarSpec, ShallowWater, ShortSupport,
    Simulation, TerrainGrid, VectorOf,
};

pub use crate::options::{Disorder, PlanarLayout, RunOptions, RunRecord, StoredRun};
pub use crate::outcome::{
    Figures, FullPrecision, Outcome, PlanarFullPrecision, PlanarOutcome, PlanarSummary, Profile,
    Summary,
};

/// A finished run: the line's outcome or the plane's.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum RunOutcome {
    /// A line run.
    Line(Outcome),
    /// A planar run.
    Plane(PlanarOutcome),
}

/// What a run knows of its case besides the simulation.
enum CaseInfo<T: Real> {
    /// A line case: its exact solution (if any) and its own end time.
    Line {
        exact: Option<ExactCase<T>>,
        case_end: Option<T>,
    },
    /// A planar case.
    Plane(PlanarSetup<T>),
}

/// A simulation at t = 0 (or at its checkpoint), behind its
/// [`Stepper`](crate::stepper::Stepper), and its case.
struct Built<T: Real> {
    sim: Box<dyn Stepper<T>>,
    info: CaseInfo<T>,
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

fn fv_error(e: wbsph::fv::FvError) -> ModelError {
    ModelError::Scheme(e.to_string())
}

/// The values of a saved state at precision `T`.
fn saved_values<T: Real>(field: &'static str, v: &[String]) -> Result<Vec<T>, CliError> {
    v.iter()
        .map(|t| {
            T::parse_decimal(t).map_err(|e| CliError::Case(format!("checkpoint {field}: {e}")))
        })
        .collect()
}

/// A checkpoint's state at precision `T`: h, q per axis, the initial free surface, the
/// time and the steps taken.
type Saved<T> = (Vec<T>, Vec<Vec<T>>, Vec<T>, T, u64);

/// Reads a checkpoint's state at precision `T` (once per type, not per operator).
fn read_saved<T: Real>(saved: &crate::driver::SavedState) -> Result<Saved<T>, CliError> {
    let q = (saved.q.iter())
        .map(|q| saved_values("q", q))
        .collect::<Result<Vec<_>, _>>()?;
    let time = T::parse_decimal(&saved.time)
        .map_err(|e| CliError::Case(format!("checkpoint time: {e}")))?;
    let h = saved_values("h", &saved.h)?;
    let initial = saved_values("initial_free_surface", &saved.initial_free_surface)?;
    Ok((h, q, initial, time, saved.steps))
}

/// The simulation of `model` from (h, q), or from the checkpoint `resume`: the one place a
/// run is made of an operator, and the vtable the rest of the run goes through.
fn start<T: Real, O: SpatialOperator<T> + 'static>(
    options: &RunOptions,
    model: ShallowWater<T, O>,
    state: (Vec<T>, Vec<Vec<T>>),
    cfl: T,
) -> Result<Box<dyn Stepper<T>>, CliError>
where
    <<O::Geometry as Geometry>::Cloud<T> as ParticleSet<T>>::Point: AsPoints<T>,
{
    Ok(Box::new(simulation(options, model, state, cfl)?))
}

/// A planar [`start`]: shared by the processes of `mpirun` when there are several.
fn start_planar<T: Real, S: PairScheme<T, Plane> + 'static>(
    options: &RunOptions,
    model: ShallowWater<T, wbsph::sph::PairOperator<T, Plane, S>>,
    state: (Vec<T>, Vec<Vec<T>>),
    cfl: T,
) -> Result<Box<dyn Stepper<T>>, CliError> {
    let sim = simulation(options, model, state, cfl)?;
    #[cfg(feature = "mpi")]
    if let Some(comm) = crate::processes::communicator() {
        let parted = wbsph::swe::distributed::PartedSimulation::new(sim, comm)
            .map_err(|e| CliError::Case(e.to_string()))?;
        return Ok(Box::new(parted));
    }
    Ok(Box::new(sim))
}

/// The simulation of `model` from (h, q), or from the checkpoint `resume`.
fn simulation<T: Real, O: SpatialOperator<T> + 'static>(
    options: &RunOptions,
    model: ShallowWater<T, O>,
    (h, q): (Vec<T>, Vec<Vec<T>>),
    cfl: T,
) -> Result<Simulation<T, O>, CliError> {
    let integrator: Integrator = options.integrator;
    let per_axis = |q: Vec<Vec<T>>| -> VectorOf<T, O, Vec<T>> {
        let mut q = q.into_iter();
        Components::from_fn(|_| q.next().unwrap_or_default())
    };
    let sim = match &options.resume {
        None => Simulation::new(model, h, Some(per_axis(q)), cfl, integrator)?,
        Some(saved) => {
            let (h, q, initial, time, steps) = read_saved(saved)?;
            let q = per_axis(q);
            Simulation::resume(model, h, q, initial, time, steps, cfl, integrator)?
        }
    };
    Ok(sim)
}

/// Builds a line case's model on the scheme of `options`, with `flux`, and starts it.
fn build_line<T: Real, F: NumericalFlux + 'static>(
    options: &RunOptions,
    prepared: Prepared<T>,
    flux: F,
    cfl: T,
) -> Result<Box<dyn Stepper<T>>, CliError> {
    let ratio: T = parse_at("smoothing-ratio", &options.smoothing_ratio)?;
    let spec = (prepared.spec.clone())
        .with_smoothing_ratio(ratio)
        .with_weights(options.weights);
    let state = (prepared.h, vec![prepared.q]);
    let bottom = prepared.bottom;
    let kernel = &options.kernel;
    let min_pairs = options.parallel_min_pairs;
    // An SPH scheme on its pairs (ghosts over `ghosts` κℓ), then started.
    macro_rules! particles {
        ($scheme:expr, $ghosts:expr) => {{
            let ghosts = wbsph::kernels::Kernel::support::<T>(kernel) * T::from_int($ghosts);
            let model = spec
                .build_pairwise_with_ghosts(bottom, kernel, &ghosts, |cloud, pairs, g| {
                    let op = PairOperator::with_pairs(cloud, pairs, $scheme, g)?;
                    Ok(op.parallel_above(min_pairs))
                })
                .map_err(|e| smoothing_option(options, e))?;
            start(options, model, state, cfl)
        }};
    }
    // A finite-volume scheme with `cells` ghost cells a side.
    macro_rules! cells {
        ($make:expr, $cells:expr) => {{
            let model = spec.build_operator(bottom, &T::from_int($cells), |cloud, _, g| {
                $make(cloud, flux, g).map_err(fv_error)
            })?;
            start(options, model, state, cfl)
        }};
    }
    match options.scheme {
        Scheme::Sph => particles!(Sph::new(flux), 1),
        Scheme::SphHu => particles!(SphHu::new(flux), 1),
        Scheme::SphFwb => particles!(SphFwb::<T, F>::new(flux), 1),
        Scheme::SphHr => particles!(SphHr::new(flux), 1),
        // Ghosts over 2κℓ: the slopes of the ghosts in pairs need their own neighbours.
        Scheme::SphHr2 => particles!(SphHr2::new(flux), 2),
        Scheme::Hr => cells!(HydrostaticReconstruction::new, 1),
        // Two ghost cells per side: the MUSCL stencil of the ghost next to the boundary.
        Scheme::Hr2 => cells!(HydrostaticReconstruction2::new, 2),
        Scheme::Hu => cells!(HydrostaticUpwind::new, 1),
    }
}

/// A planar simulation at its start, its pair count, its weight correction's report, the
/// particles each initial region took and, on a graded cloud, its rows.
type PlanarStart<T> = (
    Box<dyn Stepper<T>>,
    usize,
    Option<PlanarCorrection<T>>,
    Vec<usize>,
    Option<crate::outcome::CloudRows>,
);

/// A planar case's model on `scheme` over `spec` (and the terrain grid, if any), started.
fn build_planar<T: Real, S: PairScheme<T, Plane> + 'static>(
    options: &RunOptions,
    (case, spec, terrain): (PlanarCase, &PlanarSpec<T>, Option<&TerrainGrid<T>>),
    scheme: S,
    cfl: T,
) -> Result<PlanarStart<T>, CliError> {
    let domain = spec.domain.clone().unwrap_or_else(|| case.domain());
    check_gauges(options, &domain)?;
    let layout = &options.layout;
    let model = match (terrain, &layout.terrain) {
        (Some(grid), Some(file)) => {
            let bottom = |p: &nalgebra::Vector2<T>| grid.elevation(p);
            (spec.build_over(case, options.kernel, scheme, bottom)).map_err(|e| {
                CliError::Case(format!("topography file {}: {e}", file.path.display()))
            })?
        }
        _ => spec.build(case, options.kernel, scheme)?,
    };
    let pairs = model.operator().pairs().len();
    let correction = model.correction.clone();
    let cloud = model.operator().cloud();
    let graded = cloud.smoothing_lengths().map(|lengths| {
        (0..cloud.real_len())
            .map(|i| {
                let p = &cloud.positions()[i];
                [&p.x, &p.y, &cloud.volumes()[i], &lengths[i]].map(|v| v.to_string())
            })
            .collect()
    });
    let at_rest = |h: Vec<T>| {
        let n = h.len();
        (h, [vec![T::zero(); n], vec![T::zero(); n]])
    };
    let (mut h, mut q) = if let Some(path) = &layout.initial_particles {
        initial_from_particles(&model, path)?
    } else if let Some((is_level, path)) = &layout.initial_grid {
        let file = crate::options::TerrainFile {
            path: path.clone(),
            scale: "1".to_owned(),
            offset: "0".to_owned(),
        };
        let label = if *is_level {
            "initial level file"
        } else {
            "initial depth file"
        };
        let grid = crate::setup::read_grid::<T>(&file, label)?;
        crate::setup::check_covers(&grid, &domain, label, path)?;
        let h = initial_from_grid(&model, &grid, *is_level)
            .map_err(|e| CliError::Case(format!("{label} {}: {e}", path.display())))?;
        at_rest(h)
    } else if let Some(text) = &layout.level {
        let level: T = parse_at("level", text)?;
        at_rest(model.initial_depth_under(|_| level.clone())?)
    } else {
        let h = model.initial_depth(case)?;
        let q = model.initial_discharge(case, &h);
        (h, q)
    };
    let regions = (layout.regions.iter())
        .map(|r| r.at::<T>())
        .collect::<Result<Vec<_>, _>>()?;
    let taken = model.lay_regions(&regions, &mut h, &mut q)?;
    let sim = start_planar(options, model.model, (h, q.to_vec()), cfl)?;
    Ok((sim, pairs, correction, taken, graded))
}

/// The depths at rest read off `grid` at the real particles: h = max(0, L − Z) from a grid
/// of levels, h = d from a grid of depths (finite and not negative, or an error naming the
/// particle). Dry particles are checked by the scheme afterwards (`lay_regions`).
fn initial_from_grid<T: Real, S: PairScheme<T, Plane>>(
    model: &wbsph::swe::PlanarModel<T, S>,
    grid: &wbsph::swe::TerrainGrid<T>,
    is_level: bool,
) -> Result<Vec<T>, String> {
    let cloud = model.operator().cloud();
    let positions = &cloud.positions()[..cloud.real_len()];
    (positions.iter().zip(model.model.bottom()).enumerate())
        .map(|(i, (p, z))| {
            let v = grid
                .elevation(p)
                .map_err(|e| format!("particle {i} at ({}, {}): {e}", p.x, p.y))?;
            if is_level {
                Ok((v - z).max(T::zero()))
            } else if v.is_finite() && v >= T::zero() {
                Ok(v)
            } else {
                Err(format!(
                    "particle {i} at ({}, {}): depth {v}: must be finite and not negative",
                    p.x, p.y
                ))
            }
        })
        .collect()
}

/// Every gauge inside the run's rectangle, at the run's precision, or an error naming it.
fn check_gauges<T: Real>(
    options: &RunOptions,
    domain: &wbsph::sph::plane::Rectangle<T>,
) -> Result<(), CliError> {
    for g in &options.plan.watch.gauges {
        let (x, y): (T, T) = (parse_at("gauge", &g.x)?, parse_at("gauge", &g.y)?);
        let inside = (domain.lower[0] <= x && x <= domain.upper[0])
            && (domain.lower[1] <= y && y <= domain.upper[1]);
        if !inside {
            return Err(CliError::option(
                "gauge",
                &format!("{},{},{}", g.name, g.x, g.y),
                &format!(
                    "({}, {}) lies outside the run's rectangle [{}, {}] × [{}, {}]",
                    g.x, g.y, domain.lower[0], domain.upper[0], domain.lower[1], domain.upper[1]
                ),
            ));
        }
    }
    Ok(())
}

/// The initial state per particle from the file `x,y,h,u,v` at `path`: one row per real
/// particle, in the cloud's order and at its position (the same numbers at the run's
/// precision), h finite and not negative, q = h u.
fn initial_from_particles<T: Real, S: PairScheme<T, Plane>>(
    model: &wbsph::swe::PlanarModel<T, S>,
    path: &std::path::Path,
) -> Result<(Vec<T>, [Vec<T>; 2]), CliError> {
    let fail = |message: String| CliError::Case(format!("{}: {message}", path.display()));
    let rows = crate::setup::read_particle_rows::<T>(
        path,
        &["x", "y", "h", "u", "v"],
        "the initial particle file",
    )?;
    let cloud = model.operator().cloud();
    let positions = &cloud.positions()[..cloud.real_len()];
    if rows.len() != positions.len() {
        return Err(fail(format!(
            "{} rows for {} particles: one row per particle, in the cloud's order",
            rows.len(),
            positions.len()
        )));
    }
    let mut h = Vec::with_capacity(rows.len());
    let (mut qx, mut qy) = (
        Vec::with_capacity(rows.len()),
        Vec::with_capacity(rows.len()),
    );
    for (k, (row, p)) in rows.into_iter().zip(positions).enumerate() {
        let mut row = row.into_iter();
        let mut next = || row.next().expect("five columns");
        let (x, y, depth, u, v) = (next(), next(), next(), next(), next());
        if !(x == p.x && y == p.y) {
            return Err(fail(format!(
                "line {}: ({x}, {y}) is not particle {k}'s position ({}, {}): the rows list the cloud's particles in its order",
                k + 2,
                p.x,
                p.y
            )));
        }
        if !(depth.is_finite() && depth >= T::zero()) {
            return Err(fail(format!(
                "line {}: h = {depth}: must be finite and not negative",
                k + 2
            )));
        }
        if !(u.is_finite() && v.is_finite()) {
            return Err(fail(format!(
                "line {}: (u, v) = ({u}, {v}): must be finite",
                k + 2
            )));
        }
        qx.push(depth.clone() * &u);
        qy.push(depth.clone() * &v);
        h.push(depth);
    }
    Ok((h, [qx, qy]))
}

/// A line case on the flux [`RunFloat::with_line_flux`] gives.
struct LineBody<'a, T> {
    options: &'a RunOptions,
    prepared: Prepared<T>,
    cfl: T,
}

impl<T: Real> FluxBody<T> for LineBody<'_, T> {
    type Output = Result<Box<dyn Stepper<T>>, CliError>;
    fn run<F: NumericalFlux + 'static>(self, flux: F) -> Self::Output {
        build_line(self.options, self.prepared, flux, self.cfl)
    }
}

/// The case of `options` set up at precision `T` on its scheme and flux.
fn build<T: RunFloat>(options: &RunOptions) -> Result<Built<T>, CliError> {
    let cfl: T = parse_at("cfl", &options.cfl)?;
    if let CaseSource::Planar(case) = options.case {
        // The terrain grid and the cloud file are read once, at the run's precision.
        let terrain = match &options.layout.terrain {
            Some(file) => Some(crate::setup::read_terrain::<T>(file)?),
            None => None,
        };
        let spec = planar_spec::<T>(options, case, terrain.as_ref())?;
        let on = (case, &spec, terrain.as_ref());
        // The flux is `FluxKind` itself, matched per pair, at every precision: a planar pair
        // costs far more than the match (no difference in `wbsph bench`'s 2D figures), and
        // one planar loop per scheme and precision is compiled instead of five.
        let flux = options.flux;
        let (sim, pairs, correction, regions_taken, graded) = match options.scheme {
            Scheme::Sph => build_planar(options, on, Sph::new(flux), cfl)?,
            Scheme::SphHr => build_planar(options, on, SphHr::new(flux), cfl)?,
            Scheme::SphHr2 => build_planar(options, on, SphHr2::new(flux), cfl)?,
            // `RunOptions::check` refuses the schemes without a planar form.
            _ => build_planar(options, on, SphHu::new(flux), cfl)?,
        };
        let setup = PlanarSetup {
            case,
            domain: spec.domain.clone().unwrap_or_else(|| case.domain()),
            counts: spec.counts,
            pairs,
            jitter: spec.jitter,
            smoothing_ratio: spec.smoothing_ratio,
            gravity: spec.gravity,
            correction,
            regions_taken,
            graded,
        };
        return Ok(Built {
            sim,
            info: CaseInfo::Plane(setup),
        });
    }
    let disorder = match &options.disorder {
        Some(d) => Some((parse_at::<T>("jitter", &d.jitter)?, d.seed, d.volumes)),
        None => None,
    };
    let grading = match &options.layout.graded {
        Some(text) => Some(crate::grading::parse_line_grading(text)?),
        None => None,
    };
    let mut prepared = prepare::<T>(
        &options.case,
        options.particles,
        options.initial_exact,
        disorder,
        grading.as_ref(),
    )?;
    let info = CaseInfo::Line {
        exact: prepared.exact.take(),
        case_end: prepared.t_end.take(),
    };
    let body = LineBody {
        options,
        prepared,
        cfl,
    };
    let sim = T::with_line_flux(options.flux, body)?;
    Ok(Built { sim, info })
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

/// The run of `options` at precision `T`: set-up, time loop, outcome.
fn execute<T: RunFloat>(options: &RunOptions) -> Result<RunOutcome, CliError> {
    let started = Instant::now();
    let Built { mut sim, info } = build::<T>(options)?;
    let setup_seconds = started.elapsed().as_secs_f64();
    let case_end = match &info {
        CaseInfo::Line { case_end, .. } => case_end.clone(),
        CaseInfo::Plane(setup) => Some(setup.case.t_end::<T>()),
    };
    let t_end: T = end_time(options, case_end)?;
    if !(t_end.is_finite() && t_end.gt_zero()) {
        return Err(CliError::option(
            "t-end",
            &t_end.to_string(),
            "must be positive and finite",
        ));
    }
    if !(*sim.time() < t_end) {
        return Err(already_there(options, sim.time(), &t_end));
    }
    let initial = sim.diagnostics();
    let text = |v: &[T]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let start = match &options.resume {
        Some(saved) => Start {
            mass: saved.mass_initial.clone(),
            momentum: saved.momentum_initial.clone(),
        },
        None => Start {
            mass: initial.mass.to_string(),
            momentum: text(&initial.momentum),
        },
    };
    let mass0 = T::parse_decimal(&start.mass).unwrap_or(initial.mass);
    let momentum0 = (start.momentum.iter().zip(initial.momentum))
        .map(|(text, value)| T::parse_decimal(text).unwrap_or(value))
        .collect();
    let record = serde_json::to_value(options.record()).expect("serializable");
    // The radial dam break's reference at the end time is solved on a thread of its own
    // beside the time loop (0.3 to 0.55 s of a 2.7 s run at 200² when solved after it).
    let radial = match &info {
        CaseInfo::Plane(setup) => setup.case.radial_dam(&9.81),
        CaseInfo::Line { .. } => None,
    };
    let end = t_end.as_f64();
    let (report, radial_reference) = std::thread::scope(|scope| {
        let ahead = (radial.as_ref())
            .map(|dam| scope.spawn(move || (end, crate::outcome::radial_reference(dam, end))));
        let report = drive(
            &mut *sim,
            &t_end,
            options.steady_tolerance,
            &options.plan,
            &record,
            &start,
            options.resume.as_ref(),
        );
        let reference = ahead.map(|thread| thread.join().expect("the reference's thread"));
        (report, reference)
    });
    let report = report?;
    let ended = Ended {
        options,
        sim: &mut *sim,
        report,
        start,
        start_values: (mass0, momentum0),
        started,
        setup_seconds,
        radial_reference,
    };
    Ok(match &info {
        CaseInfo::Line { exact, .. } => RunOutcome::Line(line_outcome(ended, exact.as_ref())?),
        CaseInfo::Plane(setup) => RunOutcome::Plane(planar_outcome(ended, setup)?),
    })
}

/// The error of a run that starts at or past its end time: a finished checkpoint says how
/// to extend it.
fn already_there<T: Real>(options: &RunOptions, time: &T, t_end: &T) -> CliError {
    if options.resume.is_some() && *time == *t_end {
        let dir = options
            .plan
            .dir
            .as_deref()
            .unwrap_or(std::path::Path::new("DIR"));
        return CliError::Case(format!(
            "the run in {} is complete: it reached t = {time}, its end time {t_end}. To extend it, give a later end time: `wbsph resume {} --t-end T` with T > {time}. The extension starts from the saved state, whose last step was shortened to land on t = {time}, so it equals a longer run from the start only up to the step before that one",
            dir.display(),
            dir.display(),
        ));
    }
    CliError::option(
        "t-end",
        &t_end.to_string(),
        &format!("must be after the time reached, t = {time}"),
    )
}

/// Validates the model and its initial state at the run's precision without running:
/// what `wbsph check` reports.
fn check_in<T: RunFloat>(options: &RunOptions) -> Result<String, CliError> {
    let Built { sim, info } = build::<T>(options)?;
    let (n, ghosts) = sim.counts();
    Ok(match info {
        CaseInfo::Line { case_end, .. } => {
            let t_end = end_time(options, case_end)?;
            format!(
                "{n} particles + {ghosts} ghosts, scheme {}, t_end = {t_end}, mass {}, {} bits",
                options.scheme,
                sim.diagnostics().mass,
                T::precision()
            )
        }
        CaseInfo::Plane(setup) => format!(
            "{n} particles, {} pairs, {} weights",
            setup.pairs,
            options.weights.name()
        ),
    })
}

/// Checks `options` at its precision.
pub fn check(options: &RunOptions) -> Result<String, CliError> {
    options.validate()?;
    let result = crate::with_precision_type!(options.precision, T => check_in::<T>(options));
    in_file(options, result)
}

/// Runs `options` at its precision, flux and scheme, line or plane.
pub fn run(options: &RunOptions) -> Result<RunOutcome, CliError> {
    options.validate()?;
    // The run goes in a pool of exactly `--threads` threads (one included), so that no part
    // of it spreads over rayon's global pool unasked, and `threads` in the summary is what
    // it used. Workers get the run's MPFR precision when they start.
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
    let result =
        pool.install(|| crate::with_precision_type!(options.precision, T => execute::<T>(options)));
    in_file(options, result)
}

/// Runs a line case.
pub fn simulate(options: &RunOptions) -> Result<Outcome, CliError> {
    match run(options)? {
        RunOutcome::Line(outcome) => Ok(outcome),
        RunOutcome::Plane(_) => Err(CliError::Case(format!(
            "{} is a planar case: its outcome is a planar one",
            options.case.name()
        ))),
    }
}

/// Runs a planar case.
pub fn simulate_planar(options: &RunOptions) -> Result<PlanarOutcome, CliError> {
    match run(options)? {
        RunOutcome::Plane(outcome) => Ok(outcome),
        RunOutcome::Line(_) => Err(CliError::Case(format!(
            "{} is a line case: its outcome is a line one",
            options.case.name()
        ))),
    }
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
