//! The `wbsph` command line: its arguments (clap), and each command on the library.
//!
//! In the library rather than in `src/main.rs` so that it is compiled with the rest, in
//! parallel, and not after it: the binary is then only its link.

use crate::{case_file, driver, error, outcome, precision, reproduce, scheme, setup, simulate};

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use wbsph::kernels::KernelKind;
use wbsph::riemann::FluxKind;
use wbsph::swe::{Integrator, PaperCase};

#[derive(Parser)]
#[command(
    name = "wbsph",
    version,
    about = "Well-balanced hybrid SPH for the shallow-water equations (Berthon, de Leffe & Michel-Dansac 2014), in f32, f64, double-word and MPFR precision."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Runs one case and writes DIR/solution.csv and DIR/summary.json.
    Run(RunArgs),
    /// Writes the exact solution of a case at the particle positions to DIR/exact.csv.
    Exact(ExactArgs),
    /// Reproduces the paper's table and figures (and more) into DIR.
    Reproduce(ReproduceArgs),
    /// Validates a case (file) and its tables at the chosen precision without running it.
    Check(RunArgs),
    /// Continues an interrupted or checkpointed run from DIR/checkpoint.json.
    Resume(ResumeArgs),
    /// Times whole time steps: particle updates per second per configuration, the
    /// 113-bit/f64 ratio and the 2-thread speed-up, measured in one run.
    Bench(BenchArgs),
}

#[derive(clap::Args)]
struct BenchArgs {
    /// Seconds of timing per configuration.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    seconds: f64,
    /// Largest N of the N-scaling sweep (powers of ten from 100).
    #[arg(long, default_value_t = 1_000_000)]
    largest: usize,
    /// Rounds: every configuration is timed this many times, round-robin, and its best
    /// rate kept (the machine is shared: the best is the least disturbed). A disturbance of
    /// either core stalls a whole 2-thread step, so that rate needs more samples than the
    /// serial ones to meet an undisturbed one (see benches/README.md).
    #[arg(long, default_value_t = 6)]
    rounds: usize,
    /// First, one planar lattice of about N particles (10000000: the 10⁷ configuration),
    /// built and stepped once (at least 4 Euler steps), with its set-up time and the peak
    /// resident set per particle.
    #[arg(long, value_name = "N")]
    planar_largest: Option<usize>,
}

#[derive(clap::Args, Clone)]
struct RunArgs {
    /// A built-in case (lake-at-rest: Figure 1; g1, g2, g3: Goutal–Maurel, Table 1;
    /// dam-break; with dry land, for hr, hr2, sph-hr and sph-hr2: ritter, stoker, thacker,
    /// lake-emerged;
    /// in the plane, for sph-hu, sph, sph-hr and sph-hr2: lake-at-rest-2d, perturbed-lake-2d,
    /// channel-g3-2d, radial-dam-break; with dry land, for sph-hr and sph-hr2:
    /// lake-islands-2d, thacker-2d, thacker-radial-2d, ritter-channel-2d, conical-island, and
    /// terrain-2d, a rectangle of one's own) or a case file (`*.toml`, see data/cases/).
    case: String,
    /// Space discretization: sph (the paper's), hr (hydrostatic reconstruction), hu
    /// (hydrostatic upwind), sph-hu (SPH with a division-free pairwise source), sph-fwb
    /// (SPH with a pairwise hydrodynamic reconstruction: moving steady states), sph-hr (SPH
    /// with a pairwise hydrostatic reconstruction: dry particles, shorelines), hr2 (hr at
    /// second order in space, MUSCL with minmod: use with --integrator ssp-rk2), sph-hr2
    /// (sph-hr at second order in space, minmod face states per pair: use with --integrator
    /// ssp-rk2); hr, hr2, sph-hr and sph-hr2 are the schemes that take dry particles,
    /// positivity preserving for CFL ≤ ½ [default: sph].
    #[arg(long)]
    scheme: Option<scheme::Scheme>,
    /// Float type: f32, f64, dd (double-word, 106 bits) or mpN (MPFR, N bits, 24 ≤ N ≤ 4096) [default: f64].
    #[arg(long)]
    precision: Option<precision::Precision>,
    /// Number of uniform particles (cells for hr and hu) [default: 200, or the case file's];
    /// for a planar case NXxNY (or N for N × N) [default: 48x48 for lake-at-rest-2d and
    /// lake-islands-2d, 200x100 for perturbed-lake-2d].
    #[arg(long)]
    particles: Option<String>,
    /// Planar cases: the lattice the cloud starts from, square or hex (rows shifted by half
    /// a spacing) [default: square].
    #[arg(long)]
    lattice: Option<wbsph::sph::plane::Lattice>,
    /// Planar cases: a cloud file with the header x,y,volume (one particle a row, inside the
    /// case's rectangle) instead of the lattice; ℓ = ratio · √(area/N).
    #[arg(long, value_name = "FILE")]
    cloud: Option<PathBuf>,
    /// A graded cloud instead of the lattice (on a line case: the rule
    /// `coarsest=S[,ratio=R];interval:LO,HI=S;…`, ℓ_i = ratio · ω_i, corrected weights by
    /// default). Planar cases: laid by the rule
    /// `coarsest=S[,ratio=R][,seed=N][,iterations=K];REGION=S;…` with REGION one of
    /// disc:CX,CY,R, rectangle:X0,Y0,X1,Y1, polygon:X1,Y1,X2,Y2,X3,Y3…, shore:DEPTH,HEIGHT[,LEVEL]
    /// (still water shallower than DEPTH or ground up to HEIGHT above the level) and S its
    /// spacing; the neighbours' spacing ratio at most R [default: 1.25]; Voronoi volumes and
    /// ℓ_i = ratio · s_i. The cloud is written to DIR/cloud.csv.
    #[arg(long, value_name = "RULE")]
    graded: Option<String>,
    /// Planar cases: the bottom from an Esri ASCII grid (`.asc`: ncols, nrows, xllcorner or
    /// xllcenter, yllcorner or yllcenter, cellsize or dx and dy, NODATA_value; rows from the
    /// north) or a GeoTIFF (`.tif`: one band, placed by ModelPixelScale and ModelTiepoint,
    /// GDAL_NODATA), bilinear between cell centres, instead of the case's; it must cover the
    /// case's rectangle.
    #[arg(long, value_name = "FILE")]
    topography: Option<PathBuf>,
    /// Z = scale · v for each grid value v (−1 for depths positive down) [default: 1].
    #[arg(
        long,
        value_name = "S",
        allow_negative_numbers = true,
        requires = "topography"
    )]
    topography_scale: Option<String>,
    /// Z = scale · v + offset [default: 0].
    #[arg(
        long,
        value_name = "O",
        allow_negative_numbers = true,
        requires = "topography"
    )]
    topography_offset: Option<String>,
    /// Planar cases: the rectangle [X0, X1] × [Y0, Y1] with walls instead of the case's
    /// (terrain-2d: by default its --topography grid's extent).
    #[arg(long, value_name = "X0,Y0,X1,Y1", allow_hyphen_values = true)]
    domain: Option<String>,
    /// Planar cases: a side kind AXIS=walls|open|periodic (x=open), or a condition on one side
    /// of an axis, which opens it: AXIS-SIDE=transmissive|inflow:Q|outflow:H|level:L, where
    /// Q and L may be a CSV file t,discharge or t,level (a hydrograph, a wave maker: linear
    /// between rows, at the run's precision). Repeat for more; the other side of an axis
    /// with one condition is transmissive.
    #[arg(long = "side", value_name = "SPEC")]
    sides: Vec<String>,
    /// Planar cases: start at rest with the free surface at this level, h = max(0, level − Z)
    /// (dry above it: sph-hr), instead of the case's initial state.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    level: Option<String>,
    /// End time in seconds [default: the case's, 600 (6 for dam-break)].
    #[arg(long, allow_negative_numbers = true)]
    t_end: Option<String>,
    /// Kernel: cubic, wendland-c2, wendland-c4, quintic [default: cubic].
    #[arg(long)]
    kernel: Option<KernelKind>,
    /// Pair weights of the particle schemes: kernel (the paper's 2 ω_i ω_j W'_ij),
    /// corrected (zero row sums, same signs; computed once by a Newton solve) or, in planar
    /// cases, normalized (the kernel's, scaled to a unit first moment) or consistent (the
    /// corrected weights of the normalized ones: zero row sums and about a unit moment on
    /// disordered clouds) [default: kernel on
    /// the line; in the plane normalized on a lattice, corrected on a disordered cloud
    /// (jittered, graded, or a cloud file)].
    #[arg(long)]
    weights: Option<wbsph::sph::WeightKind>,
    /// Perturb the particle positions by up to F·Δx, F in [0, 0.5) (uniform random).
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    jitter: Option<String>,
    /// Seed of the jitter (the same seed gives the same particles at every precision).
    #[arg(long, requires = "jitter")]
    seed: Option<u64>,
    /// Volumes. 1D jittered particles: voronoi (the cells of the positions) or random
    /// (Δx (1 ± F), independent of the positions) [default: voronoi]. Planar clouds: uniform
    /// (Δx Δy) or voronoi (the cells clipped to the rectangle) [default: uniform; a cloud
    /// file's own volumes with --cloud].
    #[arg(long)]
    volumes: Option<String>,
    /// Smoothing length over mean spacing, ℓ/Δx [default: 1; in the plane 1.3 on a
    /// disordered cloud and 0.7 in channel-g3-2d].
    #[arg(long, allow_negative_numbers = true)]
    smoothing_ratio: Option<String>,
    /// Flux: hll, hll-einfeldt, rusanov, roe, godunov [default: hll].
    #[arg(long)]
    flux: Option<FluxKind>,
    /// CFL number in (0, 1] [default: 0.5].
    #[arg(long, allow_negative_numbers = true)]
    cfl: Option<String>,
    /// Time integrator: euler (the paper's), ssp-rk2, ssp-rk3 [default: euler].
    #[arg(long)]
    integrator: Option<Integrator>,
    /// Initial state: case (the paper's: at rest) or exact (the exact steady solution,
    /// bump cases).
    #[arg(long, default_value = "case", value_parser = ["case", "exact"])]
    initial: String,
    /// Stop before the end time once max|dq/dt| ≤ TOL (checked every 200 steps).
    #[arg(long, value_name = "TOL")]
    until_steady: Option<f64>,
    /// Output directory [default: results/CASE-SCHEME-PRECISION].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write a snapshot CSV every T simulated seconds. Steps are shortened to land exactly on
    /// these times (as Clawpack's outputs do), so a run with snapshots takes other steps than
    /// one without; checkpoints and the series never change a step.
    #[arg(long, value_name = "T")]
    snapshot_every: Option<String>,
    /// Write a row of DIR/series.csv every K steps.
    #[arg(long, value_name = "K")]
    series_every: Option<u64>,
    /// Write DIR/checkpoint.json (every digit) at the first step at or past every multiple
    /// of T simulated seconds; no step is shortened for it, so the run is the same bits as
    /// without checkpoints, and `wbsph resume DIR` continues it bit for bit. Ctrl-C also
    /// writes one and stops.
    #[arg(long, value_name = "T")]
    checkpoint_every: Option<String>,
    /// Planar runs: a gauge NAME,X,Y (repeat for more): the state of the particle nearest to
    /// (X, Y) over time, every digit, in DIR/gauges.csv (t, gauge, h, u, v, H).
    #[arg(long = "gauge", value_name = "NAME,X,Y")]
    gauges: Vec<String>,
    /// Read the gauges every K steps [default: every step]; the end is always read.
    #[arg(long, value_name = "K")]
    gauge_every: Option<u64>,
    /// Track each particle's largest depth, largest speed and arrival time over the run, as
    /// the columns max_depth, max_speed, arrival_time of solution.csv (and, in the plane,
    /// map_max_depth.png and map_arrival_time.png).
    #[arg(long)]
    maxima: bool,
    /// With --maxima: a particle is reached when its depth first is at least D metres
    /// [default: 0.001].
    #[arg(long, value_name = "D", requires = "maxima")]
    arrival_depth: Option<String>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// A planar case file's initial regions (no command-line form).
    #[arg(skip)]
    regions: Vec<crate::options::RegionSpec>,
    /// A planar case file's initial grid of levels or depths (no command-line form).
    #[arg(skip)]
    initial_grid: Option<(bool, PathBuf)>,
    /// A planar case file's initial particle file (no command-line form).
    #[arg(skip)]
    initial_particles: Option<PathBuf>,
    /// Threads of the run (the SPH pair loop and, from 32768 particles, the state update; nothing else runs on more); the results are the same bits for any number.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Pairs from which the pair loop runs in parallel.
    #[arg(long, default_value_t = 4096, hide = true)]
    parallel_min_pairs: usize,
    /// Stop as Ctrl-C would, after N steps (to test interruption and resumption).
    #[arg(long, value_name = "N", hide = true)]
    interrupt_after_steps: Option<u64>,
}

#[derive(clap::Args)]
struct ResumeArgs {
    /// A directory holding checkpoint.json (the output directory of the interrupted run).
    dir: PathBuf,
    /// A new end time (default: the run's).
    #[arg(long, allow_negative_numbers = true)]
    t_end: Option<String>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Stop as Ctrl-C would, after N more steps.
    #[arg(long, value_name = "N", hide = true)]
    interrupt_after_steps: Option<u64>,
}

#[derive(clap::Args)]
struct ExactArgs {
    /// Case: lake-at-rest, g1, g2, g3, dam-break.
    case: PaperCase,
    /// Number of particles.
    #[arg(long, default_value_t = 200)]
    particles: usize,
    /// Float type of the evaluation.
    #[arg(long, default_value = "f64")]
    precision: precision::Precision,
    /// Output directory [default: results/exact-CASE].
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(clap::Args)]
struct ReproduceArgs {
    /// What: table1, fig1, fig2, precision, convergence, disorder, moving, wetdry, twod, wetdry2d, all.
    what: reproduce::Target,
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// Also the long sweeps, left out of the default to keep `reproduce all` within its
    /// budget: `moving` at N = 3200 (about 15 minutes more on 2 cores) and `wetdry2d`'s Thacker runs at 200² (about 5 minutes more).
    #[arg(long)]
    long: bool,
}

/// `wbsph`'s entry point: parses the arguments, runs the command, reports its error.
pub fn main() -> ExitCode {
    let _processes = crate::processes::start();
    // Ctrl-C: the time loop writes a checkpoint and stops cleanly.
    let _ =
        ctrlc::set_handler(|| driver::INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst));
    let command = Cli::parse().command;
    let shared = matches!(command, Command::Run(_) | Command::Resume(_));
    if crate::processes::size() > 1 && !shared {
        crate::processes::fail(
            &format!(
                "{} processes: only `run` and `resume` are shared by processes; run the others alone",
                crate::processes::size()
            ),
            true,
        );
        return ExitCode::FAILURE;
    }
    let result = match command {
        Command::Run(args) => run_command(args),
        Command::Exact(args) => {
            let out = args
                .out
                .unwrap_or_else(|| PathBuf::from(format!("results/exact-{}", args.case)));
            outcome::write_exact(args.case, args.particles, args.precision, &out)
                .map(|()| println!("wrote {}", out.join("exact.csv").display()))
        }
        Command::Reproduce(args) => {
            let sweep = if args.long {
                reproduce::Sweep::Long
            } else {
                reproduce::Sweep::Default
            };
            reproduce::reproduce(args.what, &args.out, sweep)
        }
        Command::Check(args) => check_command(args),
        Command::Resume(args) => resume_command(args),
        Command::Bench(args) => {
            if !(args.seconds.is_finite() && args.seconds > 0.0) {
                Err(error::CliError::option(
                    "seconds",
                    &args.seconds.to_string(),
                    "must be positive",
                ))
            } else if args.rounds == 0 {
                Err(error::CliError::option("rounds", "0", "must be at least 1"))
            } else {
                crate::bench::bench(
                    std::time::Duration::from_secs_f64(args.seconds),
                    args.largest,
                    args.rounds,
                    args.planar_largest,
                )
                .map(|_| ())
            }
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let agreed = matches!(
                e,
                error::CliError::Simulation(_) | error::CliError::Interrupted { .. }
            );
            crate::processes::fail(&e.to_string(), agreed);
            ExitCode::FAILURE
        }
    }
}

/// Resolves a case argument: a built-in name, or a case file.
fn case_source(text: &str) -> Result<setup::CaseSource, error::CliError> {
    if let Ok(case) = text.parse::<PaperCase>() {
        return Ok(setup::CaseSource::Paper(case));
    }
    let path = PathBuf::from(text);
    if text.ends_with(".toml") || path.exists() {
        let file =
            case_file::read_case_file(&path).map_err(|e| error::CliError::Case(e.to_string()))?;
        return Ok(setup::CaseSource::File(std::sync::Arc::new(file)));
    }
    Err(error::CliError::option(
        "case",
        text,
        "neither a built-in case (lake-at-rest, g1, g2, g3, dam-break) nor a case file",
    ))
}

/// The gauges (`--gauge`, `--gauge-every`) and maxima (`--maxima`, `--arrival-depth`) of
/// `args`.
fn watched(args: &RunArgs) -> Result<crate::watch::WatchPlan, error::CliError> {
    let gauges = (args.gauges.iter())
        .map(|g| crate::watch::GaugeSpec::parse(g))
        .collect::<Result<Vec<_>, _>>()?;
    let maxima = args.maxima.then(|| crate::watch::MaximaPlan {
        arrival_depth: (args.arrival_depth.clone())
            .unwrap_or_else(|| crate::watch::DEFAULT_ARRIVAL_DEPTH.to_owned()),
    });
    Ok(crate::watch::WatchPlan {
        gauges,
        gauge_every: args.gauge_every,
        maxima,
    })
}

/// Options from the command line, then from the case file, then the paper's defaults.
fn run_options(args: &RunArgs) -> Result<simulate::RunOptions, error::CliError> {
    let case = case_source(&args.case)?;
    let watched = watched(args)?;
    if let Some(g) = args.gauges.first() {
        return Err(error::CliError::option(
            "gauge",
            g,
            "gauges apply to the planar cases; on the line, read a particle's row in the snapshots",
        ));
    }
    let file = match &case {
        setup::CaseSource::File(f) => Some(f.clone()),
        _ => None,
    };
    let from_file = |key: &str| {
        let f = file.as_ref()?;
        (f.options.iter())
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.clone())
    };
    fn parse<V: std::str::FromStr>(
        option: &'static str,
        text: Option<String>,
    ) -> Result<Option<V>, error::CliError>
    where
        V::Err: std::fmt::Display,
    {
        text.map(|t| {
            t.parse::<V>()
                .map_err(|e| error::CliError::option(option, &t, &e.to_string()))
        })
        .transpose()
    }
    let defaults = simulate::RunOptions::paper(PaperCase::LakeAtRest);
    let volumes = args.volumes.clone().or(from_file("volumes"));
    if let (Some(v), None) = (&volumes, args.jitter.clone().or(from_file("jitter"))) {
        return Err(error::CliError::option(
            "volumes",
            v,
            "applies to jittered particles (1D): add --jitter F",
        ));
    }
    if let Some(graded) = &args.graded {
        // A graded line: the rule's particles in place of the case's uniform ones.
        let refuse = |option: &'static str, value: String, reason: &str| {
            Err(error::CliError::option(option, &value, reason))
        };
        if file.is_some() {
            return refuse(
                "graded",
                graded.clone(),
                "a case file gives its own particles: write the rule as its [particles.graded]",
            );
        }
        let laid_out = [
            ("particles", args.particles.clone()),
            ("jitter", args.jitter.clone()),
        ];
        if let Some((option, Some(value))) = laid_out.into_iter().find(|(_, v)| v.is_some()) {
            return refuse(
                option,
                value,
                &format!("lays out uniform particles, but --graded {graded} gives them"),
            );
        }
    }
    let options = simulate::RunOptions {
        scheme: args
            .scheme
            .or(parse("scheme", from_file("scheme"))?)
            .unwrap_or(defaults.scheme),
        precision: args
            .precision
            .or(parse("precision", from_file("precision"))?)
            .unwrap_or(defaults.precision),
        particles: args
            .particles
            .as_deref()
            .map(|t| {
                t.parse::<usize>().map_err(|_| {
                    error::CliError::option(
                        "particles",
                        t,
                        "must be a whole number of particles (NXxNY is for planar cases)",
                    )
                })
            })
            .transpose()?,
        t_end: args.t_end.clone().or(from_file("t-end")),
        kernel: args
            .kernel
            .or(parse("kernel", from_file("kernel"))?)
            .unwrap_or(defaults.kernel),
        smoothing_ratio: args
            .smoothing_ratio
            .clone()
            .or(from_file("smoothing-ratio"))
            .unwrap_or(defaults.smoothing_ratio),
        flux: args
            .flux
            .or(parse("flux", from_file("flux"))?)
            .unwrap_or(defaults.flux),
        cfl: args
            .cfl
            .clone()
            .or(from_file("cfl"))
            .unwrap_or(defaults.cfl),
        integrator: args
            .integrator
            .or(parse("integrator", from_file("integrator"))?)
            .unwrap_or(defaults.integrator),
        // A graded line's default: corrected (its kernel row sums do not vanish).
        weights: args
            .weights
            .or(parse("weights", from_file("weights"))?)
            .unwrap_or(match &file {
                Some(f) if matches!(f.particles, case_file::ParticleSource::Graded { .. }) => {
                    wbsph::sph::WeightKind::Corrected
                }
                None if args.graded.is_some() => wbsph::sph::WeightKind::Corrected,
                _ => defaults.weights,
            }),
        disorder: match args.jitter.clone().or(from_file("jitter")) {
            Some(jitter) => Some(simulate::Disorder {
                jitter,
                seed: match args.seed {
                    Some(seed) => seed,
                    None => parse("seed", from_file("seed"))?.unwrap_or(1),
                },
                volumes: parse::<wbsph::sph::VolumeKind>("volumes", volumes)?.unwrap_or_default(),
            }),
            None => None,
        },
        initial_exact: args.initial == "exact",
        steady_tolerance: args.until_steady,
        threads: args.threads,
        parallel_min_pairs: args.parallel_min_pairs,
        plan: driver::OutputPlan {
            dir: None,
            snapshot_every: args.snapshot_every.clone().or(file
                .as_ref()
                .and_then(|f| f.snapshot_every.as_ref().map(|d| d.text.clone()))),
            series_every: args
                .series_every
                .or(file.as_ref().and_then(|f| f.series_every)),
            checkpoint_every: args.checkpoint_every.clone(),
            progress: !args.quiet,
            interrupt_after_steps: args.interrupt_after_steps,
            watch: watched.clone(),
        },
        resume: None,
        layout: simulate::PlanarLayout {
            graded: args.graded.clone(),
            ..Default::default()
        },
        case,
    };
    // A kernel option given to a finite-volume scheme would be ignored: say so instead.
    if !options.scheme.is_particle() {
        let ignored = [
            ("graded", args.graded.clone()),
            ("kernel", args.kernel.map(|k| k.to_string())),
            ("smoothing-ratio", args.smoothing_ratio.clone()),
        ];
        if let Some((option, Some(value))) = ignored.into_iter().find(|(_, v)| v.is_some()) {
            return Err(error::CliError::option(
                option,
                &value,
                &format!(
                    "applies to the particle schemes, not to {} (finite volumes have no kernel); drop it, or pick a particle scheme (sph, sph-hu, sph-fwb, sph-hr, sph-hr2)",
                    options.scheme
                ),
            ));
        }
    }
    Ok(options)
}

fn check_command(args: RunArgs) -> Result<(), error::CliError> {
    let options = options_of(&args)?;
    let report = simulate::check(&options)?;
    println!("{}: ok ({report})", args.case);
    Ok(())
}

/// The options of `args`: a planar case's (built in, or a planar case file) or a line
/// case's.
fn options_of(args: &RunArgs) -> Result<simulate::RunOptions, error::CliError> {
    if let Some((case, args)) = planar_case(args)? {
        return planar_options(case, &args);
    }
    let planar_only = [
        (
            "cloud",
            args.cloud.as_ref().map(|c| c.display().to_string()),
        ),
        (
            "topography",
            args.topography.as_ref().map(|c| c.display().to_string()),
        ),
        ("level", args.level.clone()),
        ("domain", args.domain.clone()),
        ("side", args.sides.first().cloned()),
    ];
    if let Some((option, Some(value))) = planar_only.into_iter().find(|(_, v)| v.is_some()) {
        let reason = format!(
            "applies to the planar cases ({}); a 1D particle set, bottom or initial state goes in a case file",
            wbsph::swe::PlanarCase::names()
        );
        return Err(error::CliError::option(option, &value, &reason));
    }
    run_options(args)
}

/// Whether a planar run's cloud is disordered: jittered (a jitter other than 0), graded, or
/// read from a file.
fn disordered_cloud(args: &RunArgs) -> Result<bool, error::CliError> {
    let jittered = match &args.jitter {
        Some(text) => {
            <f64 as wbsph::real::Real>::parse_decimal(text)
                .map_err(|e| error::CliError::option("jitter", text, &e.to_string()))?
                != 0.0
        }
        None => false,
    };
    Ok(jittered || args.graded.is_some() || args.cloud.is_some())
}

/// `X0,Y0,X1,Y1` as [[X0, Y0], [X1, Y1]] (decimal text, checked to be four finite numbers;
/// the rectangle itself is checked at the run's precision).
fn parse_domain(text: &str) -> Result<[[String; 2]; 2], error::CliError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let numbers = parts.len() == 4
        && parts
            .iter()
            .all(|p| <f64 as wbsph::real::Real>::parse_decimal(p).is_ok_and(f64::is_finite));
    if !numbers {
        return Err(error::CliError::option(
            "domain",
            text,
            "expected X0,Y0,X1,Y1: four finite decimal numbers",
        ));
    }
    let t = |k: usize| parts[k].to_owned();
    Ok([[t(0), t(1)], [t(2), t(3)]])
}

/// The options of a planar case, or an error naming an option that does not apply to it.
fn planar_options(
    case: wbsph::swe::PlanarCase,
    args: &RunArgs,
) -> Result<simulate::RunOptions, error::CliError> {
    let not_planar = |option: &'static str, value: String, reason: &str| {
        Err(error::CliError::option(option, &value, reason))
    };
    let mut watched = watched(args)?;
    if watched.gauges.is_empty() {
        // The case's own gauges (Briggs et al.'s on the conical island), unless given.
        watched.gauges = crate::watch::GaugeSpec::of_case(case);
    }
    let planar_scheme = match args.scheme {
        // A terrain of one's own has dry land: the scheme that takes it.
        None if matches!(
            case,
            wbsph::swe::PlanarCase::Terrain | wbsph::swe::PlanarCase::ConicalIsland
        ) =>
        {
            scheme::Scheme::SphHr
        }
        None => scheme::Scheme::SphHu,
        Some(scheme) if scheme.has_planar_form() => scheme,
        Some(other) => return not_planar("scheme", other.to_string(), scheme::PLANAR_SCHEMES),
    };
    let volumes = match &args.volumes {
        Some(text) => text
            .parse::<wbsph::sph::plane::PlanarVolumes>()
            .map_err(|e| error::CliError::option("volumes", text, &e))?,
        None => wbsph::sph::plane::PlanarVolumes::Uniform,
    };
    if args.cloud.is_some() && args.volumes.as_deref() == Some("uniform") {
        return not_planar(
            "volumes",
            "uniform".to_owned(),
            "a cloud file gives its own volumes; --volumes voronoi replaces them by the Voronoi cells",
        );
    }
    if args.initial != "case" {
        return not_planar(
            "initial",
            args.initial.clone(),
            "planar cases start from their own initial state",
        );
    }
    let given = (args
        .cloud
        .as_ref()
        .map(|c| format!("--cloud {}", c.display())))
    .or(args.graded.as_ref().map(|g| format!("--graded {g}")));
    if let (Some(_), Some(graded)) = (&args.cloud, &args.graded) {
        return not_planar(
            "graded",
            graded.clone(),
            "lays a graded cloud, but --cloud gives the particles: give one of them",
        );
    }
    if args.graded.is_some() && args.volumes.is_some() {
        return not_planar(
            "volumes",
            args.volumes.clone().unwrap_or_default(),
            "a graded cloud has its Voronoi volumes",
        );
    }
    if let Some(given) = &given {
        let laid_out = [
            ("particles", args.particles.clone()),
            ("jitter", args.jitter.clone()),
            ("lattice", args.lattice.map(|l| l.name().to_owned())),
        ];
        if let Some((option, Some(value))) = laid_out.into_iter().find(|(_, v)| v.is_some()) {
            let reason = format!("lays out a lattice, but {given} gives the particles");
            return not_planar(option, value, &reason);
        }
    }
    let defaults = simulate::RunOptions::planar(case);
    let disordered = disordered_cloud(args)?;
    let layout = simulate::PlanarLayout {
        counts: match &args.particles {
            Some(text) => Some(crate::options::parse_counts(text)?),
            None => None,
        },
        lattice: args.lattice.unwrap_or_default(),
        jitter: args.jitter.clone().unwrap_or_else(|| "0".to_owned()),
        seed: args.seed.unwrap_or(1),
        cloud: args.cloud.clone(),
        graded: args.graded.clone(),
        volumes,
        terrain: args
            .topography
            .as_ref()
            .map(|path| crate::options::TerrainFile {
                path: path.clone(),
                scale: args
                    .topography_scale
                    .clone()
                    .unwrap_or_else(|| "1".to_owned()),
                offset: args
                    .topography_offset
                    .clone()
                    .unwrap_or_else(|| "0".to_owned()),
            }),
        level: args.level.clone(),
        regions: args.regions.clone(),
        initial_grid: args.initial_grid.clone(),
        initial_particles: args.initial_particles.clone(),
        domain: match &args.domain {
            Some(text) => Some(parse_domain(text)?),
            None => None,
        },
        sides: args.sides.clone(),
    };
    Ok(simulate::RunOptions {
        precision: args.precision.unwrap_or(defaults.precision),
        scheme: planar_scheme,
        layout,
        // Unless named: normalized weights at ℓ = Δx on a lattice, corrected at 1.3 Δx on a
        // disordered cloud (jittered, graded, or a file's), where only zero row sums keep
        // the lake at rest (measured: PlanarCase::default_smoothing_ratio).
        weights: args.weights.unwrap_or(case.default_weights(disordered)),
        kernel: args.kernel.unwrap_or(defaults.kernel),
        smoothing_ratio: args
            .smoothing_ratio
            .clone()
            .unwrap_or_else(|| case.default_smoothing_ratio(disordered).to_owned()),
        flux: args.flux.unwrap_or(defaults.flux),
        cfl: args.cfl.clone().unwrap_or(defaults.cfl.clone()),
        integrator: args.integrator.unwrap_or(defaults.integrator),
        t_end: args.t_end.clone(),
        steady_tolerance: args.until_steady,
        threads: args.threads,
        parallel_min_pairs: args.parallel_min_pairs,
        plan: driver::OutputPlan {
            dir: None,
            snapshot_every: args.snapshot_every.clone(),
            series_every: args.series_every,
            checkpoint_every: args.checkpoint_every.clone(),
            progress: !args.quiet,
            interrupt_after_steps: args.interrupt_after_steps,
            watch: watched.clone(),
        },
        ..defaults
    })
}

/// The planar case named by `args.case`, built in or a case file with `dimension = 2`, and the
/// arguments with the file's options filled in where the command line has none.
fn planar_case(
    args: &RunArgs,
) -> Result<Option<(wbsph::swe::PlanarCase, RunArgs)>, error::CliError> {
    if let Some(case) = wbsph::swe::PlanarCase::parse(&args.case) {
        return Ok(Some((case, args.clone())));
    }
    let path = PathBuf::from(&args.case);
    if !(args.case.ends_with(".toml") && path.exists()) {
        return Ok(None);
    }
    let Some(file) =
        case_file::read_planar_file(&path).map_err(|e| error::CliError::Case(e.to_string()))?
    else {
        return Ok(None);
    };
    let in_file =
        |message: String| error::CliError::Case(format!("{}: {message}", file.path.display()));
    let case = wbsph::swe::PlanarCase::parse(&file.case).ok_or_else(|| {
        in_file(format!(
            "case = `{}`: not a built-in planar case ({})",
            file.case,
            wbsph::swe::PlanarCase::names()
        ))
    })?;
    fn parse<V: std::str::FromStr>(
        key: &str,
        text: &str,
        in_file: impl Fn(String) -> error::CliError,
    ) -> Result<V, error::CliError>
    where
        V::Err: std::fmt::Display,
    {
        text.parse::<V>()
            .map_err(|e| in_file(format!("{key} = `{text}`: {e}")))
    }
    let mut merged = args.clone();
    for (key, value) in &file.options {
        let value = value.clone();
        match *key {
            "precision" if merged.precision.is_none() => {
                merged.precision = Some(parse(key, &value, in_file)?)
            }
            "kernel" if merged.kernel.is_none() => {
                merged.kernel = Some(parse(key, &value, in_file)?)
            }
            "weights" if merged.weights.is_none() => {
                merged.weights = Some(parse(key, &value, in_file)?)
            }
            "flux" if merged.flux.is_none() => merged.flux = Some(parse(key, &value, in_file)?),
            "scheme" if merged.scheme.is_none() => {
                merged.scheme = Some(parse(key, &value, in_file)?)
            }
            "integrator" if merged.integrator.is_none() => {
                merged.integrator = Some(parse(key, &value, in_file)?)
            }
            "lattice" if merged.lattice.is_none() => {
                merged.lattice = Some(parse(key, &value, in_file)?)
            }
            "seed" if merged.seed.is_none() => merged.seed = Some(parse(key, &value, in_file)?),
            "volumes" => {
                merged.volumes.get_or_insert(value);
            }
            "smoothing-ratio" => {
                merged.smoothing_ratio.get_or_insert(value);
            }
            "cfl" => {
                merged.cfl.get_or_insert(value);
            }
            "t-end" => {
                merged.t_end.get_or_insert(value);
            }
            "jitter" => {
                merged.jitter.get_or_insert(value);
            }
            "snapshot-every" => {
                merged.snapshot_every.get_or_insert(value);
            }
            "checkpoint-every" => {
                merged.checkpoint_every.get_or_insert(value);
            }
            "particles" => {
                merged.particles.get_or_insert(value);
            }
            "topography-scale" => {
                merged.topography_scale.get_or_insert(value);
            }
            "topography-offset" => {
                merged.topography_offset.get_or_insert(value);
            }
            "level" => {
                merged.level.get_or_insert(value);
            }
            "graded" if merged.cloud.is_none() => {
                merged.graded.get_or_insert(value);
            }
            "gauge-every" if merged.gauge_every.is_none() => {
                merged.gauge_every = Some(parse(key, &value, in_file)?)
            }
            "maxima" => merged.maxima = true,
            "arrival-depth" => {
                merged.arrival_depth.get_or_insert(value);
            }
            _ => {}
        }
    }
    if merged.cloud.is_none() && merged.graded.is_none() {
        merged.cloud = file.cloud.clone();
    }
    if merged.topography.is_none() {
        merged.topography = file.topography.clone();
    }
    if merged.gauges.is_empty() {
        merged.gauges = file.gauges.clone();
    }
    if merged.domain.is_none() {
        merged.domain =
            (file.domain.as_ref()).map(|[l, u]| format!("{},{},{},{}", l[0], l[1], u[0], u[1]));
    }
    // The file's sides first, so that the command line's win (a later word wins).
    merged.sides = [file.sides.clone(), merged.sides].concat();
    merged.regions = file.regions.clone();
    // A --level on the command line wins over the file's initial state, whatever its form.
    if args.level.is_none() {
        merged.initial_grid = file.initial_grid.clone();
        merged.initial_particles = file.initial_particles.clone();
    }
    Ok(Some((case, merged)))
}

fn run_command(args: RunArgs) -> Result<(), error::CliError> {
    let mut options = options_of(&args)?;
    let out = args.out.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "results/{}-{}-{}",
            options.case.name(),
            options.scheme,
            options.precision
        ))
    });
    options.plan.dir = Some(out.clone());
    if !crate::processes::writes() {
        options.plan.dir = None;
        options.plan.progress = false;
    }
    finish_run(&options, &out)
}

fn resume_command(args: ResumeArgs) -> Result<(), error::CliError> {
    let checkpoint = args.dir.join("checkpoint.json");
    let (run, state) = driver::read_checkpoint(&args.dir)?;
    let stored: simulate::StoredRun = serde_json::from_value(run).map_err(|e| {
        error::CliError::Case(format!("{}: bad run record: {e}", checkpoint.display()))
    })?;
    let words = stored.words(args.t_end.as_deref());
    let run = RunCommand::try_parse_from(words)
        .map_err(|e| error::CliError::Case(format!("{}: run record: {e}", checkpoint.display())))?;
    let mut options = options_of(&run.args)?;
    options.steady_tolerance = stored.steady_tolerance();
    options.plan = driver::OutputPlan {
        dir: Some(args.dir.clone()),
        progress: !args.quiet,
        interrupt_after_steps: args.interrupt_after_steps,
        ..stored.plan()
    };
    options.resume = Some(state);
    if !crate::processes::writes() {
        options.plan.dir = None;
        options.plan.progress = false;
    }
    finish_run(&options, &args.dir)
}

/// Parses a stored run's options as `wbsph run` would.
#[derive(Parser)]
struct RunCommand {
    #[command(flatten)]
    args: RunArgs,
}

/// Runs `options`, writes the solution, the summary and, on the line, the case file's
/// plots, in the plane the maps, into `out`; prints the run line.
fn finish_run(
    options: &simulate::RunOptions,
    out: &std::path::Path,
) -> Result<(), error::CliError> {
    let outcome = simulate::run(options)?;
    if !crate::processes::writes() {
        // Process 0 writes the outputs and prints.
        return Ok(());
    }
    match outcome {
        simulate::RunOutcome::Line(mut outcome) => {
            let clock = std::time::Instant::now();
            outcome::write_solution(&outcome.header, &outcome.rows, out)?;
            if let setup::CaseSource::File(file) = &options.case {
                outcome::draw_case_plots(&file.plots, &outcome, out)?;
            }
            outcome.summary.figures.output_seconds = Some(clock.elapsed().as_secs_f64());
            outcome::write_summary(&outcome.summary, out)?;
            let s = &outcome.summary;
            let norm = |v: Option<f64>| v.map_or("n/a".to_owned(), |v| format!("{v:.3e}"));
            println!(
                "{} {} {} ({} bits): {} steps to t = {} in {:.2} s ({:.2} s in the steps, {} thread(s)); max|u| = {:.3e}, max|H - H(0)| = {:.3e}, \
                 discharge L2 = {}, Linf = {}, steady residual {:.2e}; wrote {}",
                s.case, s.scheme, s.precision, s.precision_bits, s.figures.steps, s.figures.t_end, s.figures.wall_seconds, s.figures.loop_seconds, s.figures.threads, s.figures.max_abs_u,
                s.figures.max_abs_free_surface_deviation, norm(s.discharge_l2), norm(s.discharge_linf), s.steady_residual, out.display()
            );
        }
        simulate::RunOutcome::Plane(mut outcome) => {
            let clock = std::time::Instant::now();
            outcome::write_solution(&outcome.header, &outcome.rows, out)?;
            outcome::write_cloud(&outcome, out)?;
            outcome::draw_end_maps(&outcome, out)?;
            outcome.summary.figures.output_seconds = Some(clock.elapsed().as_secs_f64());
            outcome::write_summary(&outcome.summary, out)?;
            let s = &outcome.summary;
            let f = &s.figures;
            println!(
                "{} {} {} ({} bits), {} particles ({}, {} weights), {} pairs: {} steps to t = {} in {:.2} s ({:.2} s set-up, {:.2} s in the steps, {:.2} s of final diagnostics, {} thread(s); then {:.2} s of output); max|u| = {:.3e}, max|H - H(0)| = {:.3e}, relative mass change {:.2e}, steady residual {:.2e}; wrote {}",
                s.case, s.scheme, s.precision, s.precision_bits, s.particles, s.cloud, s.weights, s.pairs,
                f.steps, f.t_end, f.wall_seconds, f.setup_seconds, f.loop_seconds, f.diagnostics_seconds, f.threads, f.output_seconds.unwrap_or(0.0), f.max_abs_u, f.max_abs_free_surface_deviation,
                f.relative_mass_change, s.steady_residual, out.display()
            );
        }
    }
    Ok(())
}
