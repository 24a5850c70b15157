//! What a finished run leaves, line or plane: the solution rows, the summary, the profile or
//! the fields for maps, and the files they are written to. Built once per float type from
//! the run's [`Stepper`](crate::stepper::Stepper), the differences between the geometries
//! (columns, summary keys, error norms, maps) here at the edge.

use crate::columns::{solution_rows, PLANAR_SOLUTION_HEADER, SOLUTION_HEADER};
use crate::driver::{planar_fields, DriveReport};
use crate::error::CliError;
use crate::options::RunOptions;
use crate::output::{csv_bytes, write_atomically, write_csv_atomically};
use crate::precision::Precision;
use crate::stepper::{Diagnostics, Points, Stepper};
use crate::table::Table;
use crate::watch::{GaugeAt, SavedMaxima, MAXIMA_HEADER};
use serde::Serialize;
use std::path::Path;
use wbsph::real::Real;
use wbsph::riemann::HllDavis;
use wbsph::sph::plane::PlanarCorrection;
use wbsph::swe::{ExactCase, PaperCase, PlanarCase};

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
    /// Steps, times, threads, max|u|, max|H − H(0)| and mass: what every summary has.
    #[serde(flatten)]
    pub figures: Figures,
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

/// What every summary has, in this order.
#[derive(Debug, Clone, Serialize)]
pub struct Figures {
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
    /// Wall-clock seconds of the set-up alone: particles, pairs, weights, model and initial
    /// state (part of `wall_seconds`).
    pub setup_seconds: f64,
    /// Wall-clock seconds after the last step, part of `wall_seconds`: the final
    /// diagnostics, the error norms (with the radial dam break's 1D reference, solved
    /// then) and the solution's rows and fields.
    pub diagnostics_seconds: f64,
    /// Wall-clock seconds of the output after the run: `solution.csv`, maps and plots (not
    /// part of `wall_seconds`; absent where the runner writes the files itself, as
    /// `reproduce` does).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output_seconds: Option<f64>,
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
}

/// Conserved quantities as decimal text at the run's precision: the momentum `M` is one
/// value on the line, one per axis in the plane.
#[derive(Debug, Clone, Serialize)]
pub struct FullPrecision<M = String> {
    /// Σ ω_i h_i at t = 0.
    pub mass_initial: String,
    /// Σ ω_i h_i at t_end.
    pub mass_final: String,
    /// Σ ω_i q_i at t = 0.
    pub momentum_initial: M,
    /// Σ ω_i q_i at t_end.
    pub momentum_final: M,
    /// max_i |u_i| at t_end.
    pub max_abs_u: String,
}

/// [`FullPrecision`] of a planar run.
pub type PlanarFullPrecision = FullPrecision<[String; 2]>;

/// A finished run.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Rows x, z, h, u, q, H as text, one per real particle (and the maxima's columns when
    /// asked for).
    pub rows: Table,
    /// The header of `rows`.
    pub header: Vec<&'static str>,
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

/// `summary.json` of a planar run: the 1D keys (momentum as a vector, |u| the Euclidean
/// norm), plus the cloud's description and the weight correction's report.
#[derive(Debug, Clone, Serialize)]
pub struct PlanarSummary {
    /// Case name.
    pub case: String,
    /// 2.
    pub dimension: u32,
    /// Scheme name.
    pub scheme: String,
    /// Float type name.
    pub precision: String,
    /// Significand bits.
    pub precision_bits: u32,
    /// Real particles.
    pub particles: usize,
    /// The cloud in words: `48x48 square, jitter 0.3` or `from FILE`.
    pub cloud: String,
    /// [nx, ny] (of the lattice; unused with a cloud file).
    pub lattice_counts: [usize; 2],
    /// The rectangle [[x₀, y₀], [x₁, y₁]] of a run that gave its own (`--domain`,
    /// `terrain-2d`; absent otherwise: the case's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub domain: Option<[[f64; 2]; 2]>,
    /// `square` or `hex`.
    pub lattice: String,
    /// Jitter in spacings.
    pub jitter: f64,
    /// Seed of the jitter.
    pub seed: u64,
    /// `uniform` (the lattice's Δx Δy, or the cloud file's) or `voronoi`.
    pub volumes: String,
    /// The terrain grid the bottom came from (a planar case of one's own's), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub topography: Option<String>,
    /// The initial level (at rest, h = max(0, level − Z)), if given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub level: Option<String>,
    /// The file the initial state came from (`levels from FILE`, `depths from FILE`,
    /// `particles from FILE`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_file: Option<String>,
    /// Initial regions laid over the initial state, in order, with the particles each took.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub regions: Vec<RegionTaken>,
    /// The side kinds and conditions the run gave (`--side` words, `[sides]`), in order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub sides: Vec<String>,
    /// Where the gauges read (gauges.csv).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub gauges: Vec<GaugeAt>,
    /// `kernel` or `corrected`.
    pub weights: String,
    /// Pairs (ghost pairs included).
    pub pairs: usize,
    /// Kernel name.
    pub kernel: String,
    /// ℓ/Δx.
    pub smoothing_ratio: f64,
    /// Flux name.
    pub flux: String,
    /// Integrator name.
    pub integrator: String,
    /// CFL number.
    pub cfl: f64,
    /// Steps, times, threads, max|u|, max|H − H(0)| and mass, as on the line.
    #[serde(flatten)]
    pub figures: Figures,
    /// The processes the run was shared by (`mpirun -n R`, R > 1), and their halo traffic.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub processes: Option<Processes>,
    /// Σ ω_i q_i at t = 0.
    pub momentum_initial: [f64; 2],
    /// Σ ω_i q_i at t_end.
    pub momentum_final: [f64; 2],
    /// max_i |dq_i/dt| at t_end.
    pub steady_residual: f64,
    /// For `radial-dam-break`, the error against the radial reference (see
    /// `radial_errors`: ω-weighted norms over the plane). For a case that reproduces a 1D
    /// one across its width (`channel-g3-2d`), the 1D norms of the error against that case's
    /// exact solution, made width-independent:
    /// √(Σ_i (ω_i / (W Δx̄)) (q_x,i − q(x_i))²) with W the width and Δx̄ = √(area/N), which on
    /// a lattice of identical rows is the 1D √(Σ_i (q_i − q(x_i))²) of one row.
    pub discharge_l2: Option<f64>,
    /// max_i |q_x,i − q(x_i)|.
    pub discharge_linf: Option<f64>,
    /// Σ_i (ω_i / W) |h_i − h(x_i)|, the 1D Σ ω_i |h_i − h(x_i)| of one row.
    pub depth_l1: Option<f64>,
    /// max_i |h_i − h(x_i)|.
    pub depth_linf: Option<f64>,
    /// For a case with an exact planar solution (`thacker-2d`): Σ_i ω_i |h_i − h(x_i, t)| /
    /// Σ_i ω_i h(x_i, t), the relative depth error at the end.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_depth_l1: Option<f64>,
    /// Relative vector row sum max_i |S_i| / Σ_j c_ij before the correction (kernel weights).
    pub row_residual_kernel: Option<f64>,
    /// The same with the corrected weights.
    pub row_residual_corrected: Option<f64>,
    /// Newton iterations of the correction.
    pub newton_iterations: Option<usize>,
    /// Conjugate-gradient iterations of the correction.
    pub cg_iterations: Option<usize>,
    /// Smallest and largest c/c⁰.
    pub weight_ratio_range: Option<[f64; 2]>,
    /// Mass, momentum and max|u| with every digit.
    pub full_precision: PlanarFullPrecision,
}

/// A shared run's processes and what their halos cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Processes {
    /// R.
    pub count: usize,
    /// Halo particles over all processes (each received every stage).
    pub halo_particles: usize,
    /// Bytes all processes' halo exchanges send per stage.
    pub halo_bytes_per_stage: u64,
    /// Messages all processes send per stage.
    pub messages_per_stage: usize,
    /// Per process: owned and halo particles, bytes sent over the run.
    pub per_process: Vec<ProcessTraffic>,
}

/// One process's share of a shared run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProcessTraffic {
    /// Real particles it owns.
    pub owned: usize,
    /// Halo particles it receives every stage.
    pub halo: usize,
    /// Bytes its halo exchanges sent over the run.
    pub bytes_sent: u64,
    /// Halo exchanges (stages) over the run.
    pub exchanges: u64,
}

impl Processes {
    /// From every process's traffic (`None` alone).
    pub fn of(all: Option<Vec<wbsph::swe::distributed::HaloTraffic>>) -> Option<Self> {
        let all = all?;
        let per_stage = |t: &wbsph::swe::distributed::HaloTraffic| {
            t.bytes_sent.checked_div(t.exchanges).unwrap_or(0)
        };
        Some(Self {
            count: all.len(),
            halo_particles: all.iter().map(|t| t.halo).sum(),
            halo_bytes_per_stage: all.iter().map(per_stage).sum(),
            messages_per_stage: all.iter().map(|t| t.messages_per_stage).sum(),
            per_process: (all.iter())
                .map(|t| ProcessTraffic {
                    owned: t.owned,
                    halo: t.halo,
                    bytes_sent: t.bytes_sent,
                    exchanges: t.exchanges,
                })
                .collect(),
        })
    }
}

/// A finished planar run.
#[derive(Debug, Clone)]
pub struct PlanarOutcome {
    /// Rows of solution.csv.
    pub rows: Table,
    /// Their header.
    pub header: Vec<&'static str>,
    /// The per-particle maxima, if tracked.
    pub maxima: Option<SavedMaxima>,
    /// Rows of `gauges.csv` (t, gauge, h, u, v, H).
    pub gauge_rows: Vec<Vec<String>>,
    /// The run's rectangle [[x₀, y₀], [x₁, y₁]], for maps.
    pub extent: [[f64; 2]; 2],
    /// The summary.
    pub summary: PlanarSummary,
    /// (x, y, H − H(0), |u|) per particle in f64, for maps.
    pub fields: Vec<[f64; 4]>,
    /// (t, fields) at every snapshot (`snapshot_every`), t = 0 included.
    pub snapshot_fields: Vec<(f64, Vec<[f64; 4]>)>,
    /// Rows of the diagnostics series (`--series-every`), as in `series.csv`.
    pub series: Vec<Vec<String>>,
    /// A graded cloud's rows, for `cloud.csv`.
    pub cloud_rows: Option<CloudRows>,
    /// A graded cloud's particle spacings √ω_i, for maps (`None`: one spacing serves).
    pub spacings: Option<Vec<f64>>,
}

/// What every finished run reports, line or plane, at its precision.
pub(crate) struct Ended<'a, T: Real> {
    /// The options.
    pub options: &'a RunOptions,
    /// The simulation at its end.
    pub sim: &'a mut dyn crate::stepper::Stepper<T>,
    /// What the loop did.
    pub report: DriveReport,
    /// Mass and momentum at t = 0 (a resumed run's are the original run's), as text.
    pub start: crate::driver::Start,
    /// The same at the run's precision.
    pub start_values: (T, Vec<T>),
    /// When the run began, for `wall_seconds`.
    pub started: std::time::Instant,
    /// Seconds of the set-up.
    pub setup_seconds: f64,
    /// The radial dam break's reference, solved beside the time loop at the run's end time
    /// (`None` for the other cases): (that time, the solution).
    pub radial_reference: Option<RadialReference>,
}

/// A radial reference solved ahead: (its time, the solution or the error of solving it).
pub type RadialReference = (
    f64,
    Result<wbsph::swe::radial::RadialSolution<f64>, CliError>,
);

/// A decimal option as f64, for the summary (NaN if not a number).
fn decimal(text: &str) -> f64 {
    f64::parse_decimal(text).unwrap_or(f64::NAN)
}

/// The line run's outcome: rows, profile against the exact solution (if any), summary.
pub(crate) fn line_outcome<T: Real>(
    run: Ended<'_, T>,
    exact: Option<&ExactCase<T>>,
) -> Result<Outcome, CliError> {
    let Ended {
        options,
        sim,
        report,
        start,
        start_values: (mass0_t, momentum0_t),
        started,
        setup_seconds,
        radial_reference: _,
    } = run;
    let diagnostics = std::time::Instant::now();
    let last = sim.diagnostics();
    let (_, steady_residual) = sim.residual();
    let mut rows = solution_rows(&*sim);
    let state = sim.state();
    let Points::Line(x) = state.points else {
        unreachable!("a line run has line points")
    };
    let (w, z, h, q) = (state.volumes, state.bottom, state.depth, state.discharge[0]);
    let u = &sim.velocity()[0];
    let (mut q_sq, mut q_max, mut h_l1, mut h_max) = (T::zero(), T::zero(), T::zero(), T::zero());
    let mut profile = Profile::default();
    for i in 0..x.len() {
        let (h_ex, q_ex) = match exact {
            Some(e) => e.at(&x[i], &z[i], sim.time()),
            None => (h[i].clone(), q[i].clone()),
        };
        let dq = (q[i].clone() - &q_ex).abs();
        let dh = (h[i].clone() - &h_ex).abs();
        q_sq += dq.square();
        q_max = q_max.max(dq);
        h_l1 += w[i].clone() * &dh;
        h_max = h_max.max(dh.clone());
        profile.x.push(x[i].as_f64());
        profile.z.push(z[i].as_f64());
        profile.h.push(h[i].as_f64());
        profile.q.push(q[i].as_f64());
        profile.u.push(u[i].as_f64());
        profile.h_exact.push(h_ex.as_f64());
        profile.q_exact.push(q_ex.as_f64());
        profile.h_error.push(dh.as_f64());
    }
    let (wall_seconds, diagnostics_seconds) = (
        started.elapsed().as_secs_f64(),
        diagnostics.elapsed().as_secs_f64(),
    );
    let measured = |v: T| exact.map(|_| v.as_f64());
    let momentum0_t = momentum0_t.into_iter().next().unwrap_or_else(T::zero);
    let Diagnostics {
        mass,
        momentum,
        max_abs_velocity,
        max_free_surface_deviation,
    } = last;
    let momentum = momentum.into_iter().next().unwrap_or_else(T::zero);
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
        figures: Figures {
            steps: sim.steps(),
            t_end: sim.time().as_f64(),
            wall_seconds,
            loop_seconds: report.step_seconds,
            setup_seconds,
            diagnostics_seconds,
            output_seconds: None,
            threads: rayon::current_num_threads(),
            max_abs_u: max_abs_velocity.as_f64(),
            max_abs_free_surface_deviation: max_free_surface_deviation.as_f64(),
            mass_initial: mass0_t.as_f64(),
            mass_final: mass.as_f64(),
            relative_mass_change: ((mass.clone() - &mass0_t) / &mass0_t).abs().as_f64(),
        },
        momentum_initial: momentum0_t.as_f64(),
        momentum_final: momentum.as_f64(),
        discharge_l2: measured(q_sq.sqrt()),
        discharge_linf: measured(q_max),
        depth_l1: measured(h_l1),
        depth_linf: measured(h_max),
        steady_residual: steady_residual.as_f64(),
        full_precision: FullPrecision {
            mass_initial: start.mass.clone(),
            mass_final: mass.to_string(),
            momentum_initial: start.momentum.into_iter().next().unwrap_or_default(),
            momentum_final: momentum.to_string(),
            max_abs_u: max_abs_velocity.to_string(),
        },
    };
    let header = with_maxima(&SOLUTION_HEADER, &mut rows, &report);
    Ok(Outcome {
        rows,
        header,
        profile,
        summary,
        series: report.series,
    })
}

/// An initial region in the summary: its shape and the particles it took.
#[derive(Debug, Clone, Serialize)]
pub struct RegionTaken {
    /// `rectangle`, `disc` or `polygon`.
    pub shape: &'static str,
    /// Particles whose initial state it set (0: probably misplaced).
    pub particles: usize,
}

/// What a planar run knows of its set-up, for the summary: the case, the pair count, the
/// spec's jitter and ℓ/Δx, and the weight correction's report.
pub(crate) struct PlanarSetup<T: Real> {
    /// The case.
    pub case: PlanarCase,
    /// The run's rectangle (the case's, or one's own).
    pub domain: wbsph::sph::plane::Rectangle<T>,
    /// The lattice's counts.
    pub counts: (usize, usize),
    /// Pairs (ghost pairs included).
    pub pairs: usize,
    /// Jitter (spacings) and ℓ/Δx of the spec.
    pub jitter: T,
    pub smoothing_ratio: T,
    /// g.
    pub gravity: T,
    /// What the correction reported.
    pub correction: Option<PlanarCorrection<T>>,
    /// The particles each initial region took.
    pub regions_taken: Vec<usize>,
    /// A graded cloud's rows (x, y, volume, smoothing_length).
    pub graded: Option<CloudRows>,
}

/// A graded cloud as `cloud.csv` holds it: x, y, volume, smoothing_length per real
/// particle, every digit.
pub type CloudRows = Vec<[String; 4]>;

/// The header of `cloud.csv` (which `--cloud` reads back).
pub const CLOUD_HEADER: [&str; 4] = ["x", "y", "volume", "smoothing_length"];

/// The planar run's outcome: rows, fields for maps, summary with its error norms.
pub(crate) fn planar_outcome<T: Real>(
    run: Ended<'_, T>,
    setup: &PlanarSetup<T>,
) -> Result<PlanarOutcome, CliError> {
    let Ended {
        options,
        sim,
        report,
        start: _,
        start_values: (mass0, momentum0),
        started,
        setup_seconds,
        radial_reference,
    } = run;
    let diagnostics = std::time::Instant::now();
    let case = setup.case;
    let d = sim.diagnostics();
    let (_, steady) = sim.residual();
    let thacker = (case.thacker(&setup.gravity)).map(|th| thacker_errors(&*sim, &th));
    let line_errors = match (case.radial_dam(&9.81), &thacker) {
        (Some(dam), _) => Some(radial_errors(&*sim, &dam, radial_reference)?),
        (None, Some(e)) => Some([e[0], e[1], e[2], e[3]]),
        (None, None) => line_case_errors(&*sim, case, &setup.gravity),
    };
    let mut rows = solution_rows(&*sim);
    let fields = planar_fields(&*sim);
    let layout = &options.layout;
    let counts = setup.counts;
    let domain = &setup.domain;
    let extent = [
        [domain.lower[0].as_f64(), domain.lower[1].as_f64()],
        [domain.upper[0].as_f64(), domain.upper[1].as_f64()],
    ];
    let correction = setup.correction.as_ref();
    let (wall_seconds, diagnostics_seconds) = (
        started.elapsed().as_secs_f64(),
        diagnostics.elapsed().as_secs_f64(),
    );
    let processes = Processes::of(sim.halo_traffic());
    let summary = PlanarSummary {
        processes,
        case: case.name().to_owned(),
        dimension: 2,
        scheme: options.scheme.name().to_owned(),
        precision: options.precision.to_string(),
        precision_bits: T::precision(),
        particles: rows.len(),
        cloud: match (&layout.cloud, &layout.graded) {
            (Some(path), _) => format!("from {}", path.display()),
            (None, Some(rule)) => format!("graded: {rule}"),
            (None, None) => format!(
                "{}x{} {}, jitter {}",
                counts.0,
                counts.1,
                layout.lattice.name(),
                layout.jitter
            ),
        },
        lattice_counts: [counts.0, counts.1],
        domain: (layout.domain.is_some() || case == PlanarCase::Terrain).then_some(extent),
        lattice: layout.lattice.name().to_owned(),
        jitter: setup.jitter.as_f64(),
        seed: layout.seed,
        volumes: layout.volumes.name().to_owned(),
        topography: (layout.terrain.as_ref()).map(|t| t.path.display().to_string()),
        level: layout.level.clone(),
        initial_file: match (&layout.initial_particles, &layout.initial_grid) {
            (Some(path), _) => Some(format!("particles from {}", path.display())),
            (None, Some((is_level, path))) => {
                let kind = if *is_level { "levels" } else { "depths" };
                Some(format!("{kind} from {}", path.display()))
            }
            (None, None) => None,
        },
        sides: layout.sides.clone(),
        regions: (layout.regions.iter().zip(&setup.regions_taken))
            .map(|(r, &particles)| RegionTaken {
                shape: r.shape.name(),
                particles,
            })
            .collect(),
        gauges: report.gauges.clone(),
        weights: options.weights.name().to_owned(),
        pairs: setup.pairs,
        kernel: options.kernel.to_string(),
        smoothing_ratio: setup.smoothing_ratio.as_f64(),
        flux: options.flux.to_string(),
        integrator: options.integrator.to_string(),
        cfl: decimal(&options.cfl),
        figures: Figures {
            steps: sim.steps(),
            t_end: sim.time().as_f64(),
            wall_seconds,
            loop_seconds: report.step_seconds,
            setup_seconds,
            diagnostics_seconds,
            output_seconds: None,
            threads: rayon::current_num_threads(),
            max_abs_u: d.max_abs_velocity.as_f64(),
            max_abs_free_surface_deviation: d.max_free_surface_deviation.as_f64(),
            mass_initial: mass0.as_f64(),
            mass_final: d.mass.as_f64(),
            relative_mass_change: ((d.mass.clone() - &mass0) / &mass0).abs().as_f64(),
        },
        momentum_initial: [momentum0[0].as_f64(), momentum0[1].as_f64()],
        momentum_final: [d.momentum[0].as_f64(), d.momentum[1].as_f64()],
        steady_residual: steady.as_f64(),
        discharge_l2: line_errors.as_ref().map(|e| e[0]),
        discharge_linf: line_errors.as_ref().map(|e| e[1]),
        depth_l1: line_errors.as_ref().map(|e| e[2]),
        depth_linf: line_errors.as_ref().map(|e| e[3]),
        relative_depth_l1: thacker.map(|e| e[4]),
        row_residual_kernel: correction.map(|c| c.initial_residual.as_f64()),
        row_residual_corrected: correction.map(|c| c.row_residual.as_f64()),
        newton_iterations: correction.map(|c| c.iterations),
        cg_iterations: correction.map(|c| c.linear_iterations),
        weight_ratio_range: correction
            .map(|c| [c.ratio_range.0.as_f64(), c.ratio_range.1.as_f64()]),
        full_precision: FullPrecision {
            mass_initial: mass0.to_string(),
            mass_final: d.mass.to_string(),
            momentum_initial: [momentum0[0].to_string(), momentum0[1].to_string()],
            momentum_final: [d.momentum[0].to_string(), d.momentum[1].to_string()],
            max_abs_u: d.max_abs_velocity.to_string(),
        },
    };
    let header = with_maxima(&PLANAR_SOLUTION_HEADER, &mut rows, &report);
    Ok(PlanarOutcome {
        rows,
        header,
        summary,
        fields,
        snapshot_fields: report.snapshot_fields,
        series: report.series,
        maxima: report.maxima,
        gauge_rows: report.gauge_rows,
        extent,
        spacings: (setup.graded.as_ref()).map(|rows| {
            rows.iter()
                .map(|r| r[2].parse::<f64>().unwrap_or(0.0).sqrt())
                .collect()
        }),
        cloud_rows: setup.graded.clone(),
    })
}

/// The solution's header, and its rows with the maxima's columns appended if the run
/// tracked them.
fn with_maxima(base: &[&'static str], rows: &mut Table, report: &DriveReport) -> Vec<&'static str> {
    let mut header = base.to_vec();
    if let Some(m) = &report.maxima {
        header.extend(MAXIMA_HEADER);
        *rows = rows.with_columns(&[&m.depth, &m.speed, &m.arrival]);
    }
    header
}

/// [discharge L2, discharge L∞, depth L1, depth L∞] of a case that reproduces a 1D one across
/// its width, against that case's exact solution (see [`PlanarSummary::discharge_l2`]).
fn line_case_errors<T: Real>(
    sim: &dyn Stepper<T>,
    case: PlanarCase,
    gravity: &T,
) -> Option<[f64; 4]> {
    let exact = case.line_case()?.exact::<T>(gravity);
    let domain = case.domain::<T>();
    let state = sim.state();
    let Points::Plane(points) = state.points else {
        unreachable!("a planar run has planar points")
    };
    let n = points.len();
    let width = domain.length(1);
    let spacing = (domain.area() / T::from_int(n as i64)).sqrt();
    let (h, qx, z) = (state.depth, state.discharge[0], state.bottom);
    let (mut q_sq, mut q_max, mut h_l1, mut h_max) = (T::zero(), T::zero(), T::zero(), T::zero());
    for i in 0..n {
        let share = state.volumes[i].clone() / &width;
        let (h_ex, q_ex) = exact.at(&points[i].x, &z[i], sim.time());
        let dq = (qx[i].clone() - &q_ex).abs();
        let dh = (h[i].clone() - &h_ex).abs();
        q_sq += dq.square() * &share / &spacing;
        h_l1 += dh.clone() * &share;
        q_max = q_max.max(dq);
        h_max = h_max.max(dh);
    }
    Some([
        q_sq.sqrt().as_f64(),
        q_max.as_f64(),
        h_l1.as_f64(),
        h_max.as_f64(),
    ])
}

/// Cells of the 1D radial reference on [0, 3 m] (Δr = 0.75 mm, 1/27 of the 200 × 200
/// cloud's spacing; its L1 distance to an 8000-cell solution is 2e-3 m³ where the planar
/// errors are 0.28 … 0.64 m³: `wbsph_swe::radial`'s tests).
pub const RADIAL_REFERENCE_CELLS: usize = 4000;

/// The radial dam break's reference in f64 at `time`: RADIAL_REFERENCE_CELLS cells, HLL,
/// CFL ½ (an f64 reference for every precision: the error norms are reported in f64).
pub fn radial_reference(
    dam: &wbsph::swe::radial::RadialDamBreak<f64>,
    time: f64,
) -> Result<wbsph::swe::radial::RadialSolution<f64>, CliError> {
    Ok(dam.solve(&3.0, RADIAL_REFERENCE_CELLS, &time, &0.5, HllDavis)?)
}

/// [discharge L2, discharge L∞, depth L1, depth L∞, relative depth L1] of a run against
/// Thacker's solution (planar or radial) at its time, computed in the run's type:
/// √(Σ_i ω_i |q_i − q(x_i, t)|²), max_i |q_i − q(x_i, t)|, Σ_i ω_i |h_i − h(x_i, t)|,
/// max_i |h_i − h(x_i, t)| and Σ_i ω_i |h_i − h(x_i, t)| / Σ_i ω_i h(x_i, t).
fn thacker_errors<T: Real>(sim: &dyn Stepper<T>, exact: &wbsph::swe::Thacker2d<T>) -> [f64; 5] {
    let state = sim.state();
    let Points::Plane(points) = state.points else {
        unreachable!("a planar run has planar points")
    };
    let t = sim.time();
    let (h, q) = (state.depth, state.discharge);
    let zero = T::zero();
    let (mut q_sq, mut q_max, mut h_l1, mut h_max, mut total) =
        (zero.clone(), zero.clone(), zero.clone(), zero.clone(), zero);
    for (i, p) in points.iter().enumerate() {
        let (h_ex, u_ex) = exact.state(p, t);
        let w = &state.volumes[i];
        let dq = (0..2)
            .map(|a| (q[a][i].clone() - h_ex.clone() * &u_ex[a]).square())
            .fold(T::zero(), |s, v| s + v)
            .sqrt();
        let dh = (h[i].clone() - &h_ex).abs();
        q_sq += &(dq.square() * w);
        q_max = q_max.max(dq);
        h_l1 += &(dh.clone() * w);
        h_max = h_max.max(dh);
        total += &(h_ex * w);
    }
    let relative = h_l1.clone() / &total;
    [q_sq.sqrt(), q_max, h_l1, h_max, relative].map(|v| v.as_f64())
}

/// [discharge L2, discharge L∞, depth L1, depth L∞] of the radial dam break against its
/// radial reference: √(Σ_i ω_i |q_i − q(r_i) r̂_i|²), max_i |q_i − q(r_i) r̂_i|,
/// Σ_i ω_i |h_i − h(r_i)|, max_i |h_i − h(r_i)|, in f64. The reference solved ahead serves
/// if the run ended at its time (the same solution: the same function of the same f64
/// time); otherwise (a steady stop) it is solved now.
fn radial_errors<T: Real>(
    sim: &dyn Stepper<T>,
    dam: &wbsph::swe::radial::RadialDamBreak<f64>,
    ahead: Option<RadialReference>,
) -> Result<[f64; 4], CliError> {
    let time = sim.time().as_f64();
    let reference = match ahead {
        Some((t, solved)) if t == time => solved?,
        _ => radial_reference(dam, time)?,
    };
    let state = sim.state();
    let Points::Plane(points) = state.points else {
        unreachable!("a planar run has planar points")
    };
    let (h, qx, qy) = (state.depth, state.discharge[0], state.discharge[1]);
    let (mut q_sq, mut q_max, mut h_l1, mut h_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for i in 0..points.len() {
        let p = &points[i];
        let (x, y) = (p.x.as_f64(), p.y.as_f64());
        let r = x.hypot(y);
        let (h_ref, q_ref) = reference.at(&r);
        let (ex, ey) = if r > 0.0 { (x / r, y / r) } else { (0.0, 0.0) };
        let w = state.volumes[i].as_f64();
        let dq = (qx[i].as_f64() - q_ref * ex).hypot(qy[i].as_f64() - q_ref * ey);
        let dh = (h[i].as_f64() - h_ref).abs();
        q_sq += w * dq * dq;
        q_max = q_max.max(dq);
        h_l1 += w * dh;
        h_max = h_max.max(dh);
    }
    Ok([q_sq.sqrt(), q_max, h_l1, h_max])
}

/// Writes `DIR/solution.csv` and `DIR/summary.json`, each whole or not at all.
pub fn write_outcome(outcome: &Outcome, out: &Path) -> Result<(), CliError> {
    write_solution(&outcome.header, &outcome.rows, out)?;
    write_summary(&outcome.summary, out)
}

/// Writes `DIR/solution.csv`, whole or not at all.
pub fn write_solution(header: &[&str], rows: &Table, out: &Path) -> Result<(), CliError> {
    write_csv_atomically(&out.join("solution.csv"), header, rows)
}

/// Writes `DIR/summary.json`, whole or not at all.
pub fn write_summary(summary: &impl Serialize, out: &Path) -> Result<(), CliError> {
    let json = serde_json::to_vec_pretty(summary).expect("serializable summary");
    write_atomically(&out.join("summary.json"), &json)
}

/// Rows x, z, h, u, q, H of the exact solution at the case's end time, at `particles`
/// uniform particles, in the float type `T`.
pub fn exact_rows<T: Real>(
    case: PaperCase,
    particles: usize,
) -> Result<Vec<Vec<String>>, CliError> {
    let spec = case.spec::<T>(particles);
    let bottom = spec.bottom_at_particles(&case.topography())?;
    let x = spec.particles()?;
    let exact = case.exact::<T>(spec.gravity());
    let t = case.end_time::<T>();
    Ok(x.positions()
        .iter()
        .zip(&bottom)
        .map(|(x, z)| {
            let (h, q) = exact.at(x, z, &t);
            let u = if h > T::zero() {
                q.clone() / &h
            } else {
                T::zero()
            };
            let free_surface = h.clone() + z;
            vec![
                x.to_string(),
                z.to_string(),
                h.to_string(),
                u.to_string(),
                q.to_string(),
                free_surface.to_string(),
            ]
        })
        .collect())
}

/// `wbsph exact`: writes `DIR/exact.csv`.
pub fn write_exact(
    case: PaperCase,
    particles: usize,
    precision: Precision,
    out: &Path,
) -> Result<(), CliError> {
    if particles < 2 {
        return Err(CliError::option(
            "particles",
            &particles.to_string(),
            "at least 2 particles are needed",
        ));
    }
    let rows = crate::with_precision_type!(precision, T => exact_rows::<T>(case, particles))?;
    write_atomically(&out.join("exact.csv"), &csv_bytes(&SOLUTION_HEADER, &rows))
}

/// The plots a case file asks for: `profile` (free surface and bottom at the end) and
/// `series` (max |u| and the steady residual against t, from series.csv).
pub fn draw_case_plots(plots: &[String], outcome: &Outcome, out: &Path) -> Result<(), CliError> {
    use crate::reproduce::plot::{draw, Mark, Panel, Series};
    let p = &outcome.profile;
    for plot in plots {
        let panel = match plot.as_str() {
            "profile" => {
                let surface: Vec<f64> = p.h.iter().zip(&p.z).map(|(h, z)| h + z).collect();
                Panel {
                    title: format!(
                        "{}: t = {} s",
                        outcome.summary.case, outcome.summary.figures.t_end
                    ),
                    x_label: "x".into(),
                    y_label: "elevation".into(),
                    log_x: false,
                    log_y: false,
                    series: vec![
                        Series::new("H = h + Z", &p.x, &surface, Mark::Line),
                        Series::new("Z", &p.x, &p.z, Mark::Line),
                    ],
                }
            }
            _ => {
                let text = std::fs::read_to_string(out.join("series.csv")).unwrap_or_default();
                let rows: Vec<Vec<f64>> = text
                    .lines()
                    .skip(1)
                    .map(|l| l.split(',').filter_map(|v| v.parse().ok()).collect())
                    .filter(|r: &Vec<f64>| r.len() == 6)
                    .collect();
                let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
                Panel {
                    title: format!("{}: diagnostics", outcome.summary.case),
                    x_label: "t".into(),
                    y_label: "max abs u, steady residual".into(),
                    log_x: false,
                    log_y: true,
                    series: vec![
                        Series::new(
                            "max |u|",
                            &t,
                            &rows.iter().map(|r| r[4]).collect::<Vec<_>>(),
                            Mark::Line,
                        ),
                        Series::new(
                            "max |dq/dt|",
                            &t,
                            &rows.iter().map(|r| r[5]).collect::<Vec<_>>(),
                            Mark::Line,
                        ),
                    ],
                }
            }
        };
        draw(&out.join(plot), &[panel])?;
    }
    Ok(())
}

/// The cell a map draws per particle: (Δx, Δy) of a lattice run (so that a lattice whose
/// spacings differ leaves no seams), else the mean spacing √(area/N) on both axes.
pub fn map_cell(outcome: &PlanarOutcome) -> [f64; 2] {
    let [lower, upper] = outcome.extent;
    let (width, height) = (upper[0] - lower[0], upper[1] - lower[1]);
    let n = outcome.fields.len().max(1);
    let spacing = (width * height / n as f64).sqrt();
    let [nx, ny] = outcome.summary.lattice_counts;
    let lattice = outcome.summary.cloud.contains("square") && nx * ny == n;
    if lattice && width / nx as f64 != height / ny as f64 {
        [width / nx as f64, height / ny as f64]
    } else {
        [spacing; 2]
    }
}

/// Maps of `outcome`'s particles: a cell of [`map_cell`] each, or on a graded cloud of √ω_i.
fn draw_outcome_maps(
    outcome: &PlanarOutcome,
    stem: &Path,
    panels: &[crate::reproduce::map::MapPanel],
    diverging: bool,
) -> Result<(), CliError> {
    let [lower, upper] = outcome.extent;
    let extent = (lower, upper);
    match &outcome.spacings {
        Some(s) => crate::reproduce::map::draw_maps_by_cell(
            stem,
            panels,
            extent,
            &|k| [s[k]; 2],
            diverging,
        )?,
        None => {
            crate::reproduce::map::draw_maps(stem, panels, extent, map_cell(outcome), diverging)?
        }
    }
    Ok(())
}

/// With maxima, the maps `PREFIXmax_depth.png` (the largest depth over the run) and
/// `PREFIXarrival_time.png` (blank where never reached) in `out`; nothing without.
pub fn draw_maxima_maps(outcome: &PlanarOutcome, out: &Path, prefix: &str) -> Result<(), CliError> {
    use crate::reproduce::map::MapPanel;
    let Some(m) = &outcome.maxima else {
        return Ok(());
    };
    let t = outcome.summary.figures.t_end;
    let value = |text: &String| text.parse::<f64>().unwrap_or(f64::NAN);
    for (name, title, column) in [
        ("max_depth", "largest depth h", &m.depth),
        ("arrival_time", "arrival time (blank: never)", &m.arrival),
    ] {
        let panel = MapPanel {
            title: format!("{title} over [0, {t}] s"),
            points: (outcome.fields.iter().zip(column))
                .map(|(f, v)| [f[0], f[1], value(v)])
                .collect(),
        };
        let stem = out.join(format!("{prefix}{name}"));
        draw_outcome_maps(outcome, &stem, &[panel], false)?;
    }
    Ok(())
}

/// Maps of H − H(0) (diverging scale) and |u| at the end, one square per particle, into
/// `out/map_free_surface.png` and `out/map_speed.png` (each whole or not at all): what a
/// planar `wbsph run` draws beside its solution; with maxima also `map_max_depth.png` and
/// `map_arrival_time.png`.
pub fn draw_end_maps(outcome: &PlanarOutcome, out: &Path) -> Result<(), CliError> {
    use crate::reproduce::map::MapPanel;
    let t = outcome.summary.figures.t_end;
    for (stem, title, k, diverging) in [
        ("map_free_surface", "H − H(0)", 2, true),
        ("map_speed", "|u|", 3, false),
    ] {
        let panel = MapPanel {
            title: format!("{title} at t = {t} s"),
            points: outcome.fields.iter().map(|f| [f[0], f[1], f[k]]).collect(),
        };
        draw_outcome_maps(outcome, &out.join(stem), &[panel], diverging)?;
    }
    draw_maxima_maps(outcome, out, "map_")?;
    Ok(())
}

/// Writes solution.csv, cloud.csv (a graded cloud's) and summary.json into `out`, each whole
/// or not at all.
pub fn write_planar_outcome(outcome: &PlanarOutcome, out: &Path) -> Result<(), CliError> {
    write_solution(&outcome.header, &outcome.rows, out)?;
    write_cloud(outcome, out)?;
    write_summary(&outcome.summary, out)
}

/// A graded run's `DIR/cloud.csv` (x, y, volume, smoothing_length, every digit: `--cloud`
/// reads it back as the same cloud), whole or not at all; nothing for other clouds.
pub fn write_cloud(outcome: &PlanarOutcome, out: &Path) -> Result<(), CliError> {
    match &outcome.cloud_rows {
        Some(rows) => write_csv_atomically(&out.join("cloud.csv"), &CLOUD_HEADER, rows),
        None => Ok(()),
    }
}
