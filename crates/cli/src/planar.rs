//! `wbsph run lake-at-rest-2d ...`: planar runs at any precision, their files (solution.csv,
//! summary.json, VTU snapshots with a PVD series) and the CLI's view of their options.

use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use crate::precision::Precision;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;
use wbsph::kernels::KernelKind;
use wbsph::real::Real;
use crate::scheme::Scheme;
use wbsph::riemann::{FluxKind, HllDavis};
use wbsph::sph::plane::{Lattice, PlanarCorrection, PlanarVolumes, Plane};
use wbsph::sph::{PairOperator, PairScheme, SpatialOperator, Sph, SphHu, WeightKind};
use wbsph::swe::{Integrator, PlanarCase, PlanarSpec, Simulation};

/// The solution CSV's header for planar runs.
pub const PLANAR_SOLUTION_HEADER: [&str; 9] = ["x", "y", "z", "h", "u", "v", "qx", "qy", "H"];

/// Every option of a planar run, parsed once.
#[derive(Debug, Clone)]
pub struct PlanarOptions {
    /// The case.
    pub case: PlanarCase,
    /// Float type.
    pub precision: Precision,
    /// The scheme: sph-hu (the pairwise source) or sph (the paper's, per axis).
    pub scheme: Scheme,
    /// Particles along x and y.
    pub counts: (usize, usize),
    /// Square or hexagonal lattice.
    pub lattice: Lattice,
    /// Jitter in spacings, as given.
    pub jitter: String,
    /// Seed of the jitter.
    pub seed: u64,
    /// Kernel or corrected weights.
    pub weights: WeightKind,
    /// Kernel.
    pub kernel: KernelKind,
    /// ℓ/Δx, as given.
    pub smoothing_ratio: String,
    /// Flux.
    pub flux: FluxKind,
    /// CFL number, as given.
    pub cfl: String,
    /// Integrator.
    pub integrator: Integrator,
    /// End time, as given (default: the case's).
    pub t_end: Option<String>,
    /// Snapshot interval in simulated seconds (VTU files and a PVD series).
    pub snapshot_every: Option<String>,
    /// Threads.
    pub threads: usize,
    /// Output directory.
    pub out: PathBuf,
    /// A cloud file (`x,y,volume` rows with a header) instead of the lattice.
    pub cloud: Option<PathBuf>,
    /// Uniform (the lattice's Δx Δy, or the cloud file's) or Voronoi volumes.
    pub volumes: PlanarVolumes,
    /// Checkpoint interval in simulated seconds (DIR/checkpoint.json, every digit).
    pub checkpoint_every: Option<String>,
    /// Behave as if Ctrl-C came after this many steps (tests of the interrupt path).
    pub interrupt_after_steps: Option<u64>,
    /// The saved state to continue from (`wbsph resume`).
    pub resume: Option<PlanarSaved>,
}

/// A planar run's options as its checkpoint stores them: text, parsed again on resume.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanarRecord {
    /// 2 (tells a planar checkpoint from a 1D one).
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
    /// Threads.
    pub threads: usize,
    /// The cloud file (read again on resume).
    pub cloud: Option<PathBuf>,
    /// Volumes name.
    pub volumes: String,
}

/// The scheme of a checkpoint that names none.
fn sph_hu() -> String {
    Scheme::SphHu.name().to_owned()
}

/// A planar run's state at a checkpoint, every digit at the run's precision.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanarSaved {
    /// Time reached.
    pub time: String,
    /// Steps taken.
    pub steps: u64,
    /// h at the real particles.
    pub h: Vec<String>,
    /// q_x.
    pub qx: Vec<String>,
    /// q_y.
    pub qy: Vec<String>,
    /// H(0).
    pub initial_free_surface: Vec<String>,
    /// Σ ω h at t = 0.
    pub mass_initial: String,
    /// Σ ω q at t = 0.
    pub momentum_initial: [String; 2],
    /// Snapshots written so far: (t, file).
    pub snapshots: Vec<(f64, String)>,
}

impl PlanarOptions {
    /// What a checkpoint stores of these options.
    pub fn record(&self) -> PlanarRecord {
        PlanarRecord {
            dimension: 2,
            case: self.case.name().to_owned(),
            precision: self.precision.to_string(),
            scheme: self.scheme.name().to_owned(),
            counts: [self.counts.0, self.counts.1],
            lattice: self.lattice.name().to_owned(),
            jitter: self.jitter.clone(),
            seed: self.seed,
            weights: self.weights.name().to_owned(),
            kernel: self.kernel.to_string(),
            smoothing_ratio: self.smoothing_ratio.clone(),
            flux: self.flux.to_string(),
            cfl: self.cfl.clone(),
            integrator: self.integrator.to_string(),
            t_end: self.t_end.clone(),
            snapshot_every: self.snapshot_every.clone(),
            checkpoint_every: self.checkpoint_every.clone(),
            threads: self.threads,
            cloud: self.cloud.clone(),
            volumes: self.volumes.name().to_owned(),
        }
    }

    /// The options of a stored record, to continue in `out` from `saved`.
    pub fn from_record(
        record: &PlanarRecord,
        out: PathBuf,
        saved: PlanarSaved,
    ) -> Result<Self, CliError> {
        fn parse<V: std::str::FromStr>(field: &'static str, text: &str) -> Result<V, CliError>
        where
            V::Err: std::fmt::Display,
        {
            text.parse::<V>()
                .map_err(|e| CliError::Case(format!("checkpoint: {field} = `{text}`: {e}")))
        }
        let case = PlanarCase::parse(&record.case).ok_or_else(|| {
            CliError::Case(format!("checkpoint: unknown planar case `{}`", record.case))
        })?;
        Ok(Self {
            case,
            precision: parse("precision", &record.precision)?,
            scheme: parse("scheme", &record.scheme)?,
            counts: (record.counts[0], record.counts[1]),
            lattice: parse("lattice", &record.lattice)?,
            jitter: record.jitter.clone(),
            seed: record.seed,
            weights: parse("weights", &record.weights)?,
            kernel: parse("kernel", &record.kernel)?,
            smoothing_ratio: record.smoothing_ratio.clone(),
            flux: parse("flux", &record.flux)?,
            cfl: record.cfl.clone(),
            integrator: parse("integrator", &record.integrator)?,
            t_end: record.t_end.clone(),
            snapshot_every: record.snapshot_every.clone(),
            threads: record.threads,
            out,
            cloud: record.cloud.clone(),
            volumes: parse("volumes", &record.volumes)?,
            checkpoint_every: record.checkpoint_every.clone(),
            interrupt_after_steps: None,
            resume: Some(saved),
        })
    }
}

/// A checkpoint's decimal value at the run's precision.
fn decimal_field<T: Real>(field: &str, text: &str) -> Result<T, CliError> {
    T::parse_decimal(text)
        .map_err(|e| CliError::Case(format!("checkpoint: {field} = `{text}`: {e}")))
}

/// Reads a cloud file: a CSV with the header `x,y,volume` and one row per particle, the
/// values parsed at the run's precision. Errors name the file, the line and the value.
pub fn read_cloud<T: Real>(path: &Path) -> Result<(Vec<nalgebra::Vector2<T>>, Vec<T>), CliError> {
    let fail = |what: String| CliError::Case(format!("{}: {what}", path.display()));
    let text = std::fs::read_to_string(path)
        .map_err(|e| fail(format!("cannot read the cloud file: {e}")))?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| fail(e.to_string()))?.clone();
    let columns: Vec<&str> = header.iter().collect();
    if columns != ["x", "y", "volume"] {
        return Err(fail(format!(
            "the header must be x,y,volume, not {}",
            columns.join(",")
        )));
    }
    let (mut positions, mut volumes) = (Vec::new(), Vec::new());
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record = record.map_err(|e| fail(format!("line {line}: {e}")))?;
        let value = |i: usize| -> Result<T, CliError> {
            let text = record.get(i).unwrap_or("");
            T::parse_decimal(text)
                .map_err(|e| fail(format!("line {line}: {} = `{text}`: {e}", columns[i])))
        };
        positions.push(nalgebra::Vector2::new(value(0)?, value(1)?));
        volumes.push(value(2)?);
    }
    if positions.is_empty() {
        return Err(fail("no particles".to_owned()));
    }
    Ok((positions, volumes))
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

/// Conserved quantities and the largest speed with every digit.
#[derive(Debug, Clone, Serialize)]
pub struct PlanarFullPrecision {
    /// Σ ω_i h_i at t = 0.
    pub mass_initial: String,
    /// Σ ω_i h_i at t_end.
    pub mass_final: String,
    /// Σ ω_i q_i at t = 0.
    pub momentum_initial: [String; 2],
    /// Σ ω_i q_i at t_end.
    pub momentum_final: [String; 2],
    /// max_i |u_i| at t_end.
    pub max_abs_u: String,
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
    /// `square` or `hex`.
    pub lattice: String,
    /// Jitter in spacings.
    pub jitter: f64,
    /// Seed of the jitter.
    pub seed: u64,
    /// `uniform` (the lattice's Δx Δy, or the cloud file's) or `voronoi`.
    pub volumes: String,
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
    /// Steps taken.
    pub steps: u64,
    /// End time.
    pub t_end: f64,
    /// Seconds of the whole run (cloud, pairs, weights, steps, diagnostics).
    pub wall_seconds: f64,
    /// Seconds of the time steps alone.
    pub loop_seconds: f64,
    /// Threads of the run.
    pub threads: usize,
    /// max_i |u_i| at t_end.
    pub max_abs_u: f64,
    /// max_i |H_i − H_i(0)| at t_end.
    pub max_abs_free_surface_deviation: f64,
    /// Σ ω_i h_i at t = 0.
    pub mass_initial: f64,
    /// Σ ω_i h_i at t_end.
    pub mass_final: f64,
    /// |Δ mass| / mass, at the run's precision.
    pub relative_mass_change: f64,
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

/// A finished planar run.
#[derive(Debug, Clone)]
pub struct PlanarOutcome {
    /// Rows of solution.csv.
    pub rows: Vec<Vec<String>>,
    /// The summary.
    pub summary: PlanarSummary,
    /// (x, y, H − H(0), |u|) per particle in f64, for maps.
    pub fields: Vec<[f64; 4]>,
    /// (t, fields) at every snapshot (`snapshot_every`), t = 0 included.
    pub snapshot_fields: Vec<(f64, Vec<[f64; 4]>)>,
}

/// (x, y, H − H(0), |u|) per real particle, in f64.
fn fields_of<T: Real, O: SpatialOperator<T, Geometry = Plane>>(
    sim: &Simulation<T, O>,
) -> Vec<[f64; 4]> {
    let cloud = sim.operator().cloud();
    let [u, v] = sim.velocity();
    let bottom = sim.model().bottom();
    (0..cloud.real_len())
        .map(|i| {
            let p = &cloud.positions()[i];
            let dev = sim.depth()[i].clone() + &bottom[i] - &sim.initial_free_surface()[i];
            let speed = (u[i].square() + v[i].square()).sqrt();
            [p.x.as_f64(), p.y.as_f64(), dev.as_f64(), speed.as_f64()]
        })
        .collect()
}

fn decimal<T: Real>(option: &'static str, text: &str) -> Result<T, CliError> {
    T::parse_decimal(text).map_err(|e| CliError::option(option, text, &e.to_string()))
}

/// One VTU file (ASCII, points as vertices) of the real particles' state.
fn vtu_bytes(rows: &[Vec<String>]) -> Vec<u8> {
    let n = rows.len();
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n");
    s.push_str(&format!("<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n<PointData Scalars=\"h\" Vectors=\"velocity\">\n"));
    let column = |name: &str, k: usize| {
        let values: Vec<&str> = rows.iter().map(|r| r[k].as_str()).collect();
        format!(
            "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">{}</DataArray>\n",
            values.join(" ")
        )
    };
    for (name, k) in [("z", 2), ("h", 3), ("H", 8)] {
        s.push_str(&column(name, k));
    }
    for (name, a, b) in [("velocity", 4, 5), ("discharge", 6, 7)] {
        let values: Vec<String> = rows
            .iter()
            .map(|r| format!("{} {} 0", r[a], r[b]))
            .collect();
        s.push_str(&format!("<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">{}</DataArray>\n", values.join(" ")));
    }
    s.push_str("</PointData>\n<Points>\n");
    let points: Vec<String> = rows
        .iter()
        .map(|r| format!("{} {} 0", r[0], r[1]))
        .collect();
    s.push_str(&format!("<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">{}</DataArray>\n</Points>\n<Cells>\n", points.join(" ")));
    let ids: Vec<String> = (0..n).map(|i| i.to_string()).collect();
    let offsets: Vec<String> = (1..=n).map(|i| i.to_string()).collect();
    s.push_str(&format!(
        "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">{}</DataArray>\n",
        ids.join(" ")
    ));
    s.push_str(&format!(
        "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">{}</DataArray>\n",
        offsets.join(" ")
    ));
    s.push_str(&format!(
        "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">{}</DataArray>\n",
        vec!["1"; n].join(" ")
    ));
    s.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s.into_bytes()
}

fn state_rows<T: Real, O: SpatialOperator<T, Geometry = Plane>>(
    sim: &Simulation<T, O>,
) -> Vec<Vec<String>> {
    let cloud = sim.operator().cloud();
    let [u, v] = sim.velocity();
    let [qx, qy] = sim.discharge();
    let (h, z) = (sim.depth(), sim.model().bottom());
    (0..cloud.real_len())
        .map(|i| {
            let p = &cloud.positions()[i];
            vec![
                p.x.to_string(),
                p.y.to_string(),
                z[i].to_string(),
                h[i].to_string(),
                u[i].to_string(),
                v[i].to_string(),
                qx[i].to_string(),
                qy[i].to_string(),
                (h[i].clone() + &z[i]).to_string(),
            ]
        })
        .collect()
}

fn simulate_in<T: Real, S: PairScheme<T, Plane>>(
    options: &PlanarOptions,
    scheme: S,
) -> Result<PlanarOutcome, CliError> {
    let started = Instant::now();
    let case = options.case;
    let cfl: T = decimal("cfl", &options.cfl)?;
    let t_end: T = match &options.t_end {
        Some(t) => decimal("t-end", t)?,
        None => case.t_end::<T>(),
    };
    if !(t_end.is_finite() && t_end.gt_zero()) {
        return Err(CliError::option(
            "t-end",
            &t_end.to_string(),
            "must be positive and finite",
        ));
    }
    let snapshot_every: Option<T> = match &options.snapshot_every {
        Some(t) => {
            let v: T = decimal("snapshot-every", t)?;
            if !(v.is_finite() && v.gt_zero()) {
                return Err(CliError::option(
                    "snapshot-every",
                    t,
                    "must be positive and finite",
                ));
            }
            Some(v)
        }
        None => None,
    };
    let Started {
        mut sim,
        spec,
        pairs,
        correction,
    } = start::<T, S>(options, scheme, cfl)?;
    let mut d0 = sim.diagnostics();
    let mut snapshots: Vec<(f64, String)> = Vec::new();
    if let Some(saved) = &options.resume {
        let values = |field: &str, v: &[String]| -> Result<Vec<T>, CliError> {
            v.iter().map(|t| decimal_field(field, t)).collect()
        };
        sim.restore(
            decimal_field("time", &saved.time)?,
            saved.steps,
            values("h", &saved.h)?,
            [values("qx", &saved.qx)?, values("qy", &saved.qy)?],
            values("initial_free_surface", &saved.initial_free_surface)?,
        )?;
        d0.mass = decimal_field("mass_initial", &saved.mass_initial)?;
        d0.momentum = [
            decimal_field("momentum_initial", &saved.momentum_initial[0])?,
            decimal_field("momentum_initial", &saved.momentum_initial[1])?,
        ];
        snapshots = saved.snapshots.clone();
        if *sim.time() >= t_end {
            return Err(CliError::Case(format!(
                "the run in {} is complete: it reached t = {}, its end time. To extend it, give a later end time: `wbsph resume {} --t-end T`",
                options.out.display(),
                sim.time(),
                options.out.display()
            )));
        }
    }
    let checkpoint_every: Option<T> =
        crate::driver::parse_interval("checkpoint-every", &options.checkpoint_every)?;
    let mut next_checkpoint = crate::driver::next_mark(sim.time(), &checkpoint_every);
    let write_checkpoint = |sim: &Simulation<T, PairOperator<T, Plane, S>>,
                            snapshots: &[(f64, String)]|
     -> Result<PathBuf, CliError> {
        let text = |v: &[T]| v.iter().map(|x| x.to_string()).collect();
        let [qx, qy] = sim.discharge();
        let state = PlanarSaved {
            time: sim.time().to_string(),
            steps: sim.steps(),
            h: text(sim.depth()),
            qx: text(qx),
            qy: text(qy),
            initial_free_surface: text(sim.initial_free_surface()),
            mass_initial: d0.mass.to_string(),
            momentum_initial: [d0.momentum[0].to_string(), d0.momentum[1].to_string()],
            snapshots: snapshots.to_vec(),
        };
        let document = serde_json::json!({ "version": 1, "run": options.record(), "state": state });
        let path = options.out.join("checkpoint.json");
        write_atomically(
            &path,
            &serde_json::to_vec_pretty(&document).expect("serializable"),
        )?;
        Ok(path)
    };
    let mut loop_seconds = 0.0;
    let mut snapshot_fields = Vec::new();
    let write_snapshot = |sim: &Simulation<T, PairOperator<T, Plane, S>>,
                          k: usize,
                          snapshots: &mut Vec<(f64, String)>,
                          fields: &mut Vec<(f64, Vec<[f64; 4]>)>|
     -> Result<(), CliError> {
        let name = format!("snapshot-{k:05}.vtu");
        write_atomically(&options.out.join(&name), &vtu_bytes(&state_rows(sim)))?;
        snapshots.push((sim.time().as_f64(), name));
        fields.push((sim.time().as_f64(), fields_of(sim)));
        Ok(())
    };
    if snapshot_every.is_some() && options.resume.is_none() {
        write_snapshot(&sim, 0, &mut snapshots, &mut snapshot_fields)?;
    }
    // The next snapshot's index: a resumed run continues the series.
    let mut k = snapshots.len().max(1);
    let steps_at_start = sim.steps();
    while *sim.time() < t_end {
        let target = match &snapshot_every {
            Some(every) => {
                let next = every.clone() * T::from_int(k as i64);
                if next < t_end {
                    next
                } else {
                    t_end.clone()
                }
            }
            None => t_end.clone(),
        };
        while *sim.time() < target {
            let start = Instant::now();
            sim.advance(&target)?;
            loop_seconds += start.elapsed().as_secs_f64();
            // Checkpoints never shorten a step: taken at the first step at or past each
            // multiple, so that a run with them is the run without them, bit for bit.
            if next_checkpoint.as_ref().is_some_and(|m| *sim.time() >= *m) {
                write_checkpoint(&sim, &snapshots)?;
                next_checkpoint = crate::driver::next_mark(sim.time(), &checkpoint_every);
            }
            let asked = options
                .interrupt_after_steps
                .is_some_and(|n| sim.steps() - steps_at_start >= n);
            if crate::driver::INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst) || asked {
                let checkpoint = write_checkpoint(&sim, &snapshots)?;
                return Err(CliError::Interrupted {
                    time: sim.time().to_string(),
                    steps: sim.steps(),
                    checkpoint,
                });
            }
        }
        if snapshot_every.is_some() {
            write_snapshot(&sim, k, &mut snapshots, &mut snapshot_fields)?;
        }
        k += 1;
    }
    if checkpoint_every.is_some() {
        write_checkpoint(&sim, &snapshots)?;
    }
    if !snapshots.is_empty() {
        let mut pvd = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
        for (t, name) in &snapshots {
            pvd.push_str(&format!("<DataSet timestep=\"{t}\" file=\"{name}\"/>\n"));
        }
        pvd.push_str("</Collection>\n</VTKFile>\n");
        write_atomically(&options.out.join("snapshots.pvd"), pvd.as_bytes())?;
    }
    let d = sim.diagnostics();
    let (_, steady) = sim.residual();
    let line_errors = match case.radial_dam(&9.81) {
        Some(dam) => Some(radial_errors(&sim, &dam)?),
        None => line_case_errors(&sim, case, &spec.gravity),
    };
    let rows = state_rows(&sim);
    let cloud = sim.operator().cloud();
    let fields = fields_of(&sim);
    let summary = PlanarSummary {
        case: case.name().to_owned(),
        dimension: 2,
        scheme: options.scheme.name().to_owned(),
        precision: options.precision.to_string(),
        precision_bits: T::precision(),
        particles: cloud.real_len(),
        cloud: match &options.cloud {
            Some(path) => format!("from {}", path.display()),
            None => format!(
                "{}x{} {}, jitter {}",
                options.counts.0,
                options.counts.1,
                options.lattice.name(),
                options.jitter
            ),
        },
        lattice_counts: [options.counts.0, options.counts.1],
        lattice: options.lattice.name().to_owned(),
        jitter: spec.jitter.as_f64(),
        seed: options.seed,
        volumes: options.volumes.name().to_owned(),
        weights: options.weights.name().to_owned(),
        pairs,
        kernel: options.kernel.to_string(),
        smoothing_ratio: spec.smoothing_ratio.as_f64(),
        flux: options.flux.to_string(),
        integrator: options.integrator.to_string(),
        cfl: f64::parse_decimal(&options.cfl).unwrap_or(f64::NAN),
        steps: sim.steps(),
        t_end: sim.time().as_f64(),
        wall_seconds: started.elapsed().as_secs_f64(),
        loop_seconds,
        threads: rayon::current_num_threads(),
        max_abs_u: d.max_abs_velocity.as_f64(),
        max_abs_free_surface_deviation: d.max_free_surface_deviation.as_f64(),
        mass_initial: d0.mass.as_f64(),
        mass_final: d.mass.as_f64(),
        relative_mass_change: ((d.mass.clone() - &d0.mass) / &d0.mass).abs().as_f64(),
        momentum_initial: [d0.momentum[0].as_f64(), d0.momentum[1].as_f64()],
        momentum_final: [d.momentum[0].as_f64(), d.momentum[1].as_f64()],
        steady_residual: steady.as_f64(),
        discharge_l2: line_errors.as_ref().map(|e| e[0]),
        discharge_linf: line_errors.as_ref().map(|e| e[1]),
        depth_l1: line_errors.as_ref().map(|e| e[2]),
        depth_linf: line_errors.as_ref().map(|e| e[3]),
        row_residual_kernel: correction.as_ref().map(|c| c.initial_residual.as_f64()),
        row_residual_corrected: correction.as_ref().map(|c| c.row_residual.as_f64()),
        newton_iterations: correction.as_ref().map(|c| c.iterations),
        cg_iterations: correction.as_ref().map(|c| c.linear_iterations),
        weight_ratio_range: correction
            .as_ref()
            .map(|c| [c.ratio_range.0.as_f64(), c.ratio_range.1.as_f64()]),
        full_precision: PlanarFullPrecision {
            mass_initial: d0.mass.to_string(),
            mass_final: d.mass.to_string(),
            momentum_initial: [d0.momentum[0].to_string(), d0.momentum[1].to_string()],
            momentum_final: [d.momentum[0].to_string(), d.momentum[1].to_string()],
            max_abs_u: d.max_abs_velocity.to_string(),
        },
    };
    Ok(PlanarOutcome {
        rows,
        summary,
        fields,
        snapshot_fields,
    })
}

/// [discharge L2, discharge L∞, depth L1, depth L∞] of a case that reproduces a 1D one across
/// its width, against that case's exact solution (see [`PlanarSummary::discharge_l2`]).
fn line_case_errors<T: Real, O: SpatialOperator<T, Geometry = Plane>>(
    sim: &Simulation<T, O>,
    case: PlanarCase,
    gravity: &T,
) -> Option<[f64; 4]> {
    let exact = case.line_case()?.exact::<T>(gravity);
    let cloud = sim.operator().cloud();
    let domain = cloud.domain();
    let n = cloud.real_len();
    let width = domain.length(1);
    let spacing = (domain.area() / T::from_int(n as i64)).sqrt();
    let (h, [qx, _], z) = (sim.depth(), sim.discharge(), sim.model().bottom());
    let (mut q_sq, mut q_max, mut h_l1, mut h_max) = (T::zero(), T::zero(), T::zero(), T::zero());
    for i in 0..n {
        let share = cloud.volumes()[i].clone() / &width;
        let (h_ex, q_ex) = exact.at(&cloud.positions()[i].x, &z[i], sim.time());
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

/// [discharge L2, discharge L∞, depth L1, depth L∞] of the radial dam break against its
/// radial reference: √(Σ_i ω_i |q_i − q(r_i) r̂_i|²), max_i |q_i − q(r_i) r̂_i|,
/// Σ_i ω_i |h_i − h(r_i)|, max_i |h_i − h(r_i)|, in f64.
fn radial_errors<T: Real, O: SpatialOperator<T, Geometry = Plane>>(
    sim: &Simulation<T, O>,
    dam: &wbsph::swe::radial::RadialDamBreak<f64>,
) -> Result<[f64; 4], CliError> {
    let reference = radial_reference(dam, sim.time().as_f64())?;
    let cloud = sim.operator().cloud();
    let (h, [qx, qy]) = (sim.depth(), sim.discharge());
    let (mut q_sq, mut q_max, mut h_l1, mut h_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for i in 0..cloud.real_len() {
        let p = &cloud.positions()[i];
        let (x, y) = (p.x.as_f64(), p.y.as_f64());
        let r = x.hypot(y);
        let (h_ref, q_ref) = reference.at(&r);
        let (ex, ey) = if r > 0.0 { (x / r, y / r) } else { (0.0, 0.0) };
        let w = cloud.volumes()[i].as_f64();
        let dq = (qx[i].as_f64() - q_ref * ex).hypot(qy[i].as_f64() - q_ref * ey);
        let dh = (h[i].as_f64() - h_ref).abs();
        q_sq += w * dq * dq;
        q_max = q_max.max(dq);
        h_l1 += w * dh;
        h_max = h_max.max(dh);
    }
    Ok([q_sq.sqrt(), q_max, h_l1, h_max])
}

/// The cloud of `--cloud FILE`, checked against the case's rectangle.
fn given_cloud<T: Real>(
    options: &PlanarOptions,
) -> Result<Option<wbsph::sph::plane::PlanarParticles<T>>, CliError> {
    let Some(path) = &options.cloud else {
        return Ok(None);
    };
    let (positions, volumes) = read_cloud::<T>(path)?;
    let domain = options.case.domain::<T>();
    wbsph::sph::plane::PlanarParticles::new(positions, volumes, &domain)
        .map(Some)
        .map_err(|e| CliError::Case(format!("{}: {e}", path.display())))
}

/// A planar run set up: the simulation at t = 0, the spec it was built from, its pair count
/// and the weight correction's report.
struct Started<T: Real, S: PairScheme<T, Plane>> {
    sim: Simulation<T, PairOperator<T, Plane, S>>,
    spec: PlanarSpec<T>,
    pairs: usize,
    correction: Option<PlanarCorrection<T>>,
}

/// Parses the options at the run's precision and builds the case's model and simulation.
fn start<T: Real, S: PairScheme<T, Plane>>(
    options: &PlanarOptions,
    scheme: S,
    cfl: T,
) -> Result<Started<T, S>, CliError> {
    let spec = PlanarSpec {
        lattice: options.lattice,
        jitter: decimal("jitter", &options.jitter)?,
        seed: options.seed,
        given: given_cloud::<T>(options)?,
        volumes: options.volumes,
        ..PlanarSpec::lattice(
            options.counts,
            decimal("smoothing-ratio", &options.smoothing_ratio)?,
            options.weights,
        )
    };
    let model = spec.build::<_, S>(options.case, options.kernel, scheme)?;
    let pairs = model.operator().pairs().len();
    let correction = model.correction.clone();
    let sim = model.into_simulation(options.case, cfl, options.integrator)?;
    Ok(Started {
        sim,
        spec,
        pairs,
        correction,
    })
}

/// Builds a planar case's cloud, pairs, weights and initial state at its precision without
/// running it; returns a one-line report.
pub fn check_planar(options: &PlanarOptions) -> Result<String, CliError> {
    crate::with_precision_type!(options.precision, T => {
        wbsph::riemann::with_flux!(options.flux, f => match options.scheme {
            Scheme::Sph => check_in::<T, _>(options, Sph::new(f)),
            _ => check_in::<T, _>(options, SphHu::new(f)),
        })
    })
}

fn check_in<T: Real, S: PairScheme<T, Plane>>(
    options: &PlanarOptions,
    scheme: S,
) -> Result<String, CliError> {
    let cfl: T = decimal("cfl", &options.cfl)?;
    let started = start::<T, S>(options, scheme, cfl)?;
    let (particles, pairs) = (started.sim.depth().len(), started.pairs);
    Ok(format!(
        "{particles} particles, {pairs} pairs, {} weights",
        options.weights.name()
    ))
}

/// Runs a planar case at its precision and flux, in a pool of exactly `threads` threads.
pub fn simulate_planar(options: &PlanarOptions) -> Result<PlanarOutcome, CliError> {
    if options.threads == 0 {
        return Err(CliError::option("threads", "0", "must be at least 1"));
    }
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
    pool.install(|| {
        crate::with_precision_type!(options.precision, T => {
            wbsph::riemann::with_flux!(options.flux, f => match options.scheme {
                Scheme::Sph => simulate_in::<T, _>(options, Sph::new(f)),
                _ => simulate_in::<T, _>(options, SphHu::new(f)),
            })
        })
    })
}

/// Maps of H − H(0) (diverging scale) and |u| at the end, one square per particle, into
/// `out/map_free_surface.png` and `out/map_speed.png` (each whole or not at all): what a
/// planar `wbsph run` draws beside its solution.
pub fn draw_end_maps(
    outcome: &PlanarOutcome,
    case: PlanarCase,
    out: &Path,
) -> Result<(), CliError> {
    use crate::reproduce::map::{draw_maps, MapPanel};
    let domain = case.domain::<f64>();
    let extent = (domain.lower, domain.upper);
    let spacing = (domain.area() / outcome.fields.len().max(1) as f64).sqrt();
    let t = outcome.summary.t_end;
    for (stem, title, k, diverging) in [
        ("map_free_surface", "H − H(0)", 2, true),
        ("map_speed", "|u|", 3, false),
    ] {
        let panel = MapPanel {
            title: format!("{title} at t = {t} s"),
            points: outcome.fields.iter().map(|f| [f[0], f[1], f[k]]).collect(),
        };
        draw_maps(&out.join(stem), &[panel], extent, spacing, diverging)?;
    }
    Ok(())
}

/// Writes solution.csv and summary.json into `out`, each whole or not at all.
pub fn write_planar_outcome(outcome: &PlanarOutcome, out: &Path) -> Result<(), CliError> {
    let csv = csv_bytes(&PLANAR_SOLUTION_HEADER, &outcome.rows);
    write_atomically(&out.join("solution.csv"), &csv)?;
    let json = serde_json::to_vec_pretty(&outcome.summary).expect("serializable summary");
    write_atomically(&out.join("summary.json"), &json)
}
