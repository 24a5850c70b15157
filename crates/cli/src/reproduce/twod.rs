//! `reproduce twod`: the planar scheme (#15). The lake at rest over a hump and a step on
//! square and hexagonal lattices, plain and jittered by ±30 %, with kernel and corrected
//! weights, in f64 and at 113 bits; LeVeque's perturbed lake with maps of the free surface.

use super::map::{draw_maps, MapPanel};
use super::markdown::{sci, table};
use super::par_map;
use super::plot::{draw, Mark, Panel, Series};
use crate::error::CliError;
use crate::outcome::{radial_reference, write_planar_outcome, RADIAL_REFERENCE_CELLS};
use crate::output::{csv_bytes, write_atomically};
use crate::precision::Precision;
use crate::scheme::Scheme;
use crate::simulate::{simulate, RunOptions};
use crate::simulate::{simulate_planar, PlanarLayout, PlanarOutcome};
use crate::table::Row;
use std::path::Path;
use std::path::PathBuf;
use wbsph::kernels::KernelKind;
use wbsph::riemann::FluxKind;
use wbsph::sph::plane::{Lattice, PlanarVolumes};
use wbsph::sph::WeightKind;
use wbsph::swe::{Integrator, PaperCase, PlanarCase};

const SEED: u64 = 7;

#[allow(clippy::too_many_arguments)]
pub(super) fn options(
    dir: &Path,
    case: PlanarCase,
    counts: (usize, usize),
    lattice: Lattice,
    jitter: &str,
    weights: WeightKind,
    precision: Precision,
    integrator: Integrator,
    snapshot_every: Option<&str>,
) -> RunOptions {
    let name = format!(
        "{}-{}x{}-{}-jitter{}-{}-{}",
        case.name(),
        counts.0,
        counts.1,
        lattice.name(),
        jitter,
        weights.name(),
        precision
    );
    let mut o = RunOptions {
        precision,
        scheme: Scheme::SphHu,
        layout: PlanarLayout {
            counts: Some(counts),
            lattice,
            jitter: jitter.to_owned(),
            seed: SEED,
            cloud: None,
            volumes: PlanarVolumes::Uniform,
            ..PlanarLayout::default()
        },
        weights,
        kernel: KernelKind::Cubic,
        flux: FluxKind::Hll,
        cfl: "0.5".to_owned(),
        integrator,
        // The studies' ℓ = 1.3 Δx (0.7 Δx in the channel), named: the tool's default
        // became 1 in #37.
        smoothing_ratio: match case {
            PlanarCase::ChannelG3 => "0.7",
            _ => "1.3",
        }
        .to_owned(),
        ..RunOptions::planar(case)
    };
    o.plan.snapshot_every = snapshot_every.map(str::to_owned);
    o.plan.dir = Some(dir.join("runs").join(name));
    o
}

/// A study run's planar case, lattice counts and directory.
pub(super) trait PlanarJob {
    fn case(&self) -> PlanarCase;
    fn counts(&self) -> (usize, usize);
    fn out(&self) -> PathBuf;
    /// The same run in the directory named with `suffix`.
    fn renamed(self, suffix: &str) -> Self;
}

impl PlanarJob for RunOptions {
    fn case(&self) -> PlanarCase {
        self.planar_case().expect("a planar study run")
    }
    fn counts(&self) -> (usize, usize) {
        self.layout.counts.expect("the study lays out lattices")
    }
    fn out(&self) -> PathBuf {
        self.plan
            .dir
            .clone()
            .expect("every study run has a directory")
    }
    fn renamed(mut self, suffix: &str) -> Self {
        let out = self.out();
        let name = format!(
            "{}-{suffix}",
            out.file_name().and_then(|n| n.to_str()).unwrap_or("run")
        );
        self.plan.dir = Some(out.with_file_name(name));
        self
    }
}

/// The same run with Voronoi volumes (its own directory).
fn with_voronoi(mut o: RunOptions) -> RunOptions {
    o.layout.volumes = PlanarVolumes::Voronoi;
    o.renamed("voronoi")
}

/// The same run with the paper's source per axis, `sph` (its own directory).
fn with_paper(mut o: RunOptions) -> RunOptions {
    o.scheme = Scheme::Sph;
    o.renamed("sph")
}

fn cloud_label(o: &RunOptions) -> String {
    let jitter = if o.layout.jitter == "0" {
        "lattice".to_owned()
    } else {
        format!("±{} jitter", o.layout.jitter)
    };
    let volumes = match o.layout.volumes {
        PlanarVolumes::Uniform => "",
        PlanarVolumes::Voronoi => ", Voronoi volumes",
    };
    format!(
        "{} {}, {}{volumes}",
        o.layout.lattice.name(),
        jitter,
        o.counts().0
    )
}

pub(super) fn run_all(jobs: &[RunOptions]) -> Result<Vec<PlanarOutcome>, CliError> {
    let outcomes = par_map(jobs, |o| {
        let outcome = simulate_planar(o)?;
        write_planar_outcome(&outcome, &o.out())?;
        Ok::<_, CliError>(outcome)
    });
    outcomes.into_iter().collect()
}

/// Runs the study.
pub fn reproduce(dir: &Path) -> Result<String, CliError> {
    let mut md = String::from("## The plane: the hybrid SPH scheme on particle clouds\n\n");
    md.push_str("sph-hu (the division-free pairwise source) on rotated HLL fluxes, cubic spline with its 2D normalisation 15/(7π), ℓ = 1.3 Δx, CFL 0.5; uniform volumes Δx Δy; jitter ±30 % of the spacing per axis, seed 7. Corrected weights: the positive weights closest to the kernel's (Kullback–Leibler) with zero vector row sums Σ_j c_ij n_ij (TWO-D.md), by Newton with a block-Jacobi CG in the run's type. Every run is also in `runs/` (solution.csv, summary.json; the perturbed lake's VTU snapshots with a PVD series for ParaView).\n\n");

    // 1. The lake at rest.
    let lake = PlanarCase::LakeAtRest;
    let mut jobs = Vec::new();
    let f64_ = Precision::F64;
    let quad = Precision::Mp(113);
    let euler = Integrator::Euler;
    for lattice in [Lattice::Square, Lattice::Hexagonal] {
        for jitter in ["0", "0.3"] {
            for weights in WeightKind::ALL {
                jobs.push(options(
                    dir,
                    lake,
                    (48, 48),
                    lattice,
                    jitter,
                    weights,
                    f64_,
                    euler,
                    None,
                ));
            }
        }
    }
    // Voronoi volumes on the jittered square lattice.
    for weights in WeightKind::ALL {
        jobs.push(with_voronoi(options(
            dir,
            lake,
            (48, 48),
            Lattice::Square,
            "0.3",
            weights,
            f64_,
            euler,
            None,
        )));
    }
    // At 113 bits: the issue's 48 × 48 jittered cloud with corrected weights, 24 × 24
    // lattice and jittered clouds with kernel weights (cheaper: 8× fewer particle-steps), and
    // the jittered 24 × 24 cloud on Voronoi volumes with both weights.
    jobs.push(options(
        dir,
        lake,
        (48, 48),
        Lattice::Square,
        "0.3",
        WeightKind::Corrected,
        quad,
        euler,
        None,
    ));
    jobs.push(options(
        dir,
        lake,
        (24, 24),
        Lattice::Square,
        "0",
        WeightKind::Kernel,
        quad,
        euler,
        None,
    ));
    jobs.push(options(
        dir,
        lake,
        (24, 24),
        Lattice::Square,
        "0.3",
        WeightKind::Kernel,
        quad,
        euler,
        None,
    ));
    for weights in WeightKind::ALL {
        jobs.push(with_voronoi(options(
            dir,
            lake,
            (24, 24),
            Lattice::Square,
            "0.3",
            weights,
            quad,
            euler,
            None,
        )));
    }
    // LeVeque's perturbed lake, in the same pool: the 113-bit lake takes one core for most
    // of the study, the other runs everything else.
    let perturbed = PlanarCase::PerturbedLake;
    let rk2 = Integrator::SspRk2;
    let counts = perturbed.default_counts();
    let lake_jobs = jobs.len();
    jobs.push(options(
        dir,
        perturbed,
        counts,
        Lattice::Square,
        "0",
        WeightKind::Kernel,
        f64_,
        rk2,
        Some("0.12"),
    ));
    jobs.push(options(
        dir,
        perturbed,
        counts,
        Lattice::Square,
        "0.3",
        WeightKind::Corrected,
        f64_,
        rk2,
        Some("0.12"),
    ));
    // The channel and the radial dam break at three resolutions.
    let perturbed_end = jobs.len();
    let channel = PlanarCase::ChannelG3;
    jobs.push(options(
        dir,
        channel,
        channel.default_counts(),
        Lattice::Square,
        "0",
        WeightKind::Kernel,
        f64_,
        euler,
        None,
    ));
    let radial = PlanarCase::RadialDamBreak;
    for n in RADIAL_COUNTS {
        jobs.push(options(
            dir,
            radial,
            (n, n),
            Lattice::Square,
            "0",
            WeightKind::Kernel,
            f64_,
            rk2,
            None,
        ));
    }
    // The paper's (8)–(9) per axis (`sph`): the lake on the lattice (f64 and 113 bits) and
    // on the jittered cloud with both weights, and the channel.
    let paper_start = jobs.len();
    for (counts, jitter, weights, precision) in [
        ((48, 48), "0", WeightKind::Kernel, f64_),
        ((48, 48), "0.3", WeightKind::Kernel, f64_),
        ((48, 48), "0.3", WeightKind::Corrected, f64_),
        ((24, 24), "0", WeightKind::Kernel, quad),
    ] {
        jobs.push(with_paper(options(
            dir,
            lake,
            counts,
            Lattice::Square,
            jitter,
            weights,
            precision,
            euler,
            None,
        )));
    }
    jobs.push(with_paper(options(
        dir,
        channel,
        channel.default_counts(),
        Lattice::Square,
        "0",
        WeightKind::Kernel,
        f64_,
        euler,
        None,
    )));
    // The longest runs first, so that they start at once: the 113-bit 48 × 48 lake, then the
    // finest radial dam break and the channels.
    let first: Vec<usize> = (0..jobs.len())
        .filter(|&k| {
            let o = &jobs[k];
            (o.precision == quad && o.counts() == (48, 48) && o.case() == lake)
                || (o.case() == radial && o.counts().0 == RADIAL_COUNTS[2])
                || o.case() == channel
                || (o.precision == quad && o.scheme == Scheme::Sph)
        })
        .collect();
    let order: Vec<usize> = first
        .iter()
        .copied()
        .chain((0..jobs.len()).filter(|k| !first.contains(k)))
        .collect();
    let ordered: Vec<RunOptions> = order.iter().map(|&k| jobs[k].clone()).collect();
    let mut slots: Vec<Option<PlanarOutcome>> = vec![None; jobs.len()];
    for (k, outcome) in order.into_iter().zip(run_all(&ordered)?) {
        slots[k] = Some(outcome);
    }
    let mut all: Vec<PlanarOutcome> = slots
        .into_iter()
        .map(|o| o.expect("every job ran"))
        .collect();
    let paper_jobs = jobs.split_off(paper_start);
    let paper_outcomes = all.split_off(paper_start);
    let radial_jobs = jobs.split_off(perturbed_end + 1);
    let radial_outcomes = all.split_off(perturbed_end + 1);
    let channel_outcome = all.pop().expect("the channel ran");
    jobs.pop();
    let perturbed_jobs = jobs.split_off(lake_jobs);
    let perturbed_outcomes = all.split_off(lake_jobs);
    let outcomes = all;
    md.push_str("### Lake at rest over a hump and a step, t = 10 s\n\n");
    md.push_str("`lake-at-rest-2d`: H = 1 m in the walled square [0, 10 m]², Z = 0.3 exp(−((x − 5)² + (y − 4)²)/4) + 0.2 [x > 7]. The issue's bounds: max|u| ≤ 1e-13 in f64 and ≤ 1e-30 at 113 bits for the jittered 48 × 48 cloud with corrected weights; kernel weights on that cloud visibly not at rest.\n\n");
    let (rows, csv_rows) = lake_rows(jobs.iter().zip(&outcomes), true);
    md.push_str(&table(&lake_header(true), &rows));
    write_atomically(
        &dir.join("lake_at_rest_2d.csv"),
        &csv_bytes(&lake_csv_header(true), &csv_rows),
    )?;
    md.push_str("\nRow sums are max_i |Σ_j c_ij n_ij| / Σ_j c_ij. On the square lattice they vanish by symmetry (mirror ghosts included), so kernel weights already balance the lake. On the staggered hexagonal lattice the interior is centrally symmetric, but the mirror ghosts of the shifted rows are not a continuation of the lattice: with kernel weights the largest speeds are at the corners (0.50 m/s at t = 10 s, 5e-3 m/s away from the walls, the waves they sent). On jittered clouds the row sums are off everywhere. In every case the corrected weights keep the lake at rest to round-off.\n\n");
    // Maps of |u| at t = 10 s on the jittered square cloud, kernel against corrected weights.
    let jittered: Vec<MapPanel> = jobs
        .iter()
        .zip(&outcomes)
        .filter(|(o, _)| {
            o.layout.jitter == "0.3"
                && o.layout.lattice == Lattice::Square
                && o.precision == f64_
                && o.layout.volumes == PlanarVolumes::Uniform
        })
        .map(|(o, out)| MapPanel {
            title: format!("|u| at t = 10 s, {} weights", o.weights.name()),
            points: out.fields.iter().map(|f| [f[0], f[1], f[3]]).collect(),
        })
        .collect();
    let extent = ([0.0, 0.0], [10.0, 10.0]);
    for panel in &jittered {
        let stem = dir.join(format!(
            "lake_speed_{}",
            panel
                .title
                .split(", ")
                .last()
                .unwrap_or("")
                .replace(' ', "_")
        ));
        draw_maps(
            &stem,
            std::slice::from_ref(panel),
            extent,
            [10.0 / 48.0; 2],
            false,
        )?;
    }
    md.push_str("Maps: `lake_speed_kernel_weights.png` and `lake_speed_corrected_weights.png` (|u| at t = 10 s on the jittered square cloud, each on its own scale).\n\n");

    // 2. LeVeque's perturbed lake.
    let (jobs, outcomes) = (perturbed_jobs, perturbed_outcomes);
    md.push_str("### LeVeque's perturbed lake\n\n");
    md.push_str("`perturbed-lake-2d` (LeVeque, JCP 146, 1998): [0, 2] × [0, 1] with open sides, Z = 0.8 exp(−5 (x − 0.9)² − 50 (y − 0.5)²), H = 1.01 on 0.05 < x < 0.15 and 1 elsewhere, at rest; 200 × 100 particles, SSP-RK2, t = 0.48 s. The pulse of 0.01 m runs right and is slowed over the hump; a scheme that is not well balanced adds waves of the size of its lake-at-rest error.\n\n");
    let mut rows = Vec::new();
    for (o, out) in jobs.iter().zip(&outcomes) {
        let s = &out.summary;
        // H − 1 (the fields hold H − H(0); H(0) = 1.01 in the initial strip).
        let surface: Vec<f64> = out
            .fields
            .iter()
            .map(|f| f[2] + initial_offset(f))
            .collect();
        let high = surface.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let low = surface.iter().cloned().fold(f64::INFINITY, f64::min);
        rows.push(vec![
            cloud_label(o),
            s.weights.clone(),
            s.figures.steps.to_string(),
            sci(high),
            sci(low),
            sci(s.figures.relative_mass_change),
            format!("{:.1}", s.figures.wall_seconds),
        ]);
    }
    md.push_str(&table(
        &[
            "cloud",
            "weights",
            "steps",
            "max (H − 1)",
            "min (H − 1)",
            "mass change (open sides)",
            "s",
        ],
        &rows,
    ));
    let extent = ([0.0, 0.0], [2.0, 1.0]);
    let spacing = 0.01;
    let lattice_run = &outcomes[0];
    let panels: Vec<MapPanel> = lattice_run
        .snapshot_fields
        .iter()
        .filter(|(t, _)| *t > 0.0)
        .map(|(t, fields)| MapPanel {
            title: format!("H − 1 at t = {t:.2} s"),
            points: fields
                .iter()
                .map(|f| [f[0], f[1], f[2] + initial_offset(f)])
                .collect(),
        })
        .collect();
    draw_maps(
        &dir.join("perturbed_lake_lattice"),
        &panels,
        extent,
        [spacing; 2],
        true,
    )?;
    let panels: Vec<MapPanel> = jobs
        .iter()
        .zip(&outcomes)
        .map(|(o, out)| MapPanel {
            title: format!(
                "{}, {} weights: H − 1, t = 0.48 s",
                cloud_label(o),
                o.weights.name()
            ),
            points: out
                .fields
                .iter()
                .map(|f| [f[0], f[1], f[2] + initial_offset(f)])
                .collect(),
        })
        .collect();
    draw_maps(
        &dir.join("perturbed_lake_clouds"),
        &panels,
        extent,
        [spacing; 2],
        true,
    )?;
    md.push_str(&perturbed_note());
    md.push_str(&channel_section(dir, &channel_outcome)?);
    md.push_str(&radial_section(dir, &radial_jobs, &radial_outcomes)?);
    md.push_str(&paper_section(dir, &paper_jobs, &paper_outcomes)?);
    Ok(md)
}

fn perturbed_note() -> String {
    String::from("\nKernel weights on the jittered cloud are not in the table: with open sides that run blows up (tried: `wbsph run perturbed-lake-2d --jitter 0.3 --seed 7 --weights kernel --integrator ssp-rk2` stops at step 7919, t = 0.028 s, at the corner particle (1.997, 0.987), its time steps having collapsed): the unbalanced row sums drive a flow that the open ghosts copy back. Maps: `perturbed_lake_lattice.png` (H − 1 at t = 0.12, 0.24, 0.36, 0.48 s on the lattice) and `perturbed_lake_clouds.png` (t = 0.48 s: the lattice with kernel weights and the jittered cloud with corrected weights).\n\n")
}

/// Lattice sizes n × n of the radial dam break.
const RADIAL_COUNTS: [usize; 3] = [50, 100, 200];

/// max|Δh|, max|Δq_x| between a channel run and the 1D run of its rows' spacing, particle
/// by particle, and max|q_y|.
fn channel_differences(planar: &PlanarOutcome, line: &crate::simulate::Outcome) -> [f64; 3] {
    let field = |row: Row, k: usize| row[k].parse::<f64>().unwrap_or(f64::NAN);
    let nx = planar.summary.lattice_counts[0];
    let (mut dh, mut dq, mut across) = (0.0f64, 0.0f64, 0.0f64);
    for (k, row) in planar.rows.iter().enumerate() {
        let one = line.rows.row(k % nx);
        dh = dh.max((field(row, 3) - field(one, 2)).abs());
        dq = dq.max((field(row, 6) - field(one, 4)).abs());
        across = across.max(field(row, 7).abs());
    }
    [dh, dq, across]
}

/// The lake-at-rest table's columns: the run's cloud, weights and precision, the figures
/// at t = 10 s and the wall time; `detail` adds the pairs and the weight correction's
/// report (Newton iterations, c/c⁰, row sums before and after).
pub(super) fn lake_header(detail: bool) -> Vec<&'static str> {
    let mut header = vec!["cloud", "weights", "precision"];
    if detail {
        header.extend(["pairs", "Newton", "c/c⁰", "row sums before", "after"]);
    }
    header.extend(["steps", "max\\|u\\|", "max\\|H − H₀\\|", "mass change", "s"]);
    header
}

/// The lake-at-rest CSV's columns; `detail` adds the volumes, the pairs and the wall time.
pub(super) fn lake_csv_header(detail: bool) -> Vec<&'static str> {
    let mut header = vec!["lattice", "jitter", "n"];
    if detail {
        header.push("volumes");
    }
    header.extend(["weights", "precision"]);
    if detail {
        header.push("pairs");
    }
    header.extend([
        "steps",
        "max_abs_u",
        "max_abs_free_surface_deviation",
        "relative_mass_change",
        "max_abs_u_full",
    ]);
    if detail {
        header.push("wall_seconds");
    }
    header
}

/// The rows of [`lake_header`] and [`lake_csv_header`] for these runs.
pub(super) fn lake_rows<'a>(
    runs: impl Iterator<Item = (&'a RunOptions, &'a PlanarOutcome)>,
    detail: bool,
) -> (Vec<Vec<String>>, Vec<Vec<String>>) {
    let mut rows = Vec::new();
    let mut csv_rows = Vec::new();
    for (o, out) in runs {
        let s = &out.summary;
        let f = &s.figures;
        let mut row = vec![cloud_label(o), s.weights.clone(), s.precision.clone()];
        let mut csv = vec![
            o.layout.lattice.name().to_owned(),
            o.layout.jitter.clone(),
            o.counts().0.to_string(),
        ];
        if detail {
            let range = s
                .weight_ratio_range
                .map_or("1".to_owned(), |[a, b]| format!("{a:.2} … {b:.2}"));
            row.extend([
                s.pairs.to_string(),
                s.newton_iterations.map_or("".to_owned(), |n| n.to_string()),
                range,
                s.row_residual_kernel.map_or("".to_owned(), sci),
                s.row_residual_corrected.map_or("".to_owned(), sci),
            ]);
            csv.push(o.layout.volumes.name().to_owned());
        }
        row.extend([
            f.steps.to_string(),
            sci(f.max_abs_u),
            sci(f.max_abs_free_surface_deviation),
            sci(f.relative_mass_change),
            format!("{:.1}", f.wall_seconds),
        ]);
        csv.extend([s.weights.clone(), s.precision.clone()]);
        if detail {
            csv.push(s.pairs.to_string());
        }
        csv.extend([
            f.steps.to_string(),
            f.max_abs_u.to_string(),
            f.max_abs_free_surface_deviation.to_string(),
            f.relative_mass_change.to_string(),
            s.full_precision.max_abs_u.clone(),
        ]);
        if detail {
            csv.push(f.wall_seconds.to_string());
        }
        rows.push(row);
        csv_rows.push(csv);
    }
    (rows, csv_rows)
}

/// `sph` in the plane: the paper's (8)–(9) with one X̄ per axis, on the lake at rest and in
/// the channel against the paper's 1D scheme.
fn paper_section(
    dir: &Path,
    jobs: &[RunOptions],
    outcomes: &[PlanarOutcome],
) -> Result<String, CliError> {
    let mut md = String::from(
        "### The paper's (8)–(9) in the plane: `sph`, one X̄ per axis

",
    );
    md.push_str("`--scheme sph` in the plane: the paper's source (8) component by component, with the corrected (9) per axis, X̄_i^a = ½ Σ_j c_ij X_ij² n_ij^a / Σ_j c_ij (X_ij − X̃_i) n_ij^a (TWO-D.md: a scalar X̄_i cannot cancel both components of the lake-at-rest residual). X̄_i^a cancels the residual of its axis wherever that denominator is not zero, on any cloud. Where it is exactly zero (X constant on the stencil, or a particle upwind of all its pairs, which at rest some particles are) the residual is the row sum's, so the lake is kept where the vector row sums vanish: on lattices and with corrected weights. The scheme is tied to the axes: a quarter turn gives the rotated bits (`tests/plane.rs`); invariance under other rotations is not claimed, since X̄ is defined per axis. Same set-up as above.\n\n");
    let channel = jobs
        .iter()
        .zip(outcomes)
        .find(|(o, _)| o.case() == PlanarCase::ChannelG3);
    let lakes = jobs
        .iter()
        .zip(outcomes)
        .filter(|(o, _)| o.case() != PlanarCase::ChannelG3);
    let (rows, csv_rows) = lake_rows(lakes, false);
    md.push_str("Lake at rest over the hump and the step, t = 10 s:\n\n");
    md.push_str(&table(&lake_header(false), &rows));
    write_atomically(
        &dir.join("lake_at_rest_2d_sph.csv"),
        &csv_bytes(&lake_csv_header(false), &csv_rows),
    )?;
    let (_, planar) = channel.expect("the sph channel ran");
    let line = simulate(&RunOptions::paper(PaperCase::G3))?;
    let [dh, dq, across] = channel_differences(planar, &line);
    let (s1, s2) = (&line.summary, &planar.summary);
    let norm = |v: Option<f64>| v.map_or("".to_owned(), sci);
    md.push_str(&format!("\n`channel-g3-2d` with `sph` ({}×{}, ℓ = 0.7 Δx) against the paper's 1D scheme on 200 particles (Table 1's set-up), t = 600 s: discharge L2 {} (1D: {}), steady residual {} (1D: {}); particle by particle max|Δh| = {}, max|Δq_x| = {}, max|q_y| = {}. Across the channel (9)'s y denominator and Σ (Z_ij − Z_i) n^y are exactly 0, and along it X̄^x is the 1D X̄: the planar rates are κ times the 1D ones (`tests/plane.rs`, to 1.2 ε).\n\n", s2.lattice_counts[0], s2.lattice_counts[1], norm(s2.discharge_l2), norm(s1.discharge_l2), sci(s2.steady_residual), sci(s1.steady_residual), sci(dh), sci(dq), sci(across)));
    Ok(md)
}

/// `channel-g3-2d` against the 1D G3 on sph-hu with the same spacing, kernel and flux.
fn channel_section(dir: &Path, planar: &PlanarOutcome) -> Result<String, CliError> {
    let line = simulate(&RunOptions {
        scheme: Scheme::SphHu,
        ..RunOptions::paper(PaperCase::G3)
    })?;
    let s2 = &planar.summary;
    let s1 = &line.summary;
    let [dh, dq, across] = channel_differences(planar, &line);
    let mut md = String::from("### G3 in a channel against 1D\n\n");
    md.push_str(&format!("`channel-g3-2d`: the paper's G3 (q = 4.42 m²/s in, h = 2 m out, from rest to t = 600 s) in the channel [0, 25] × [0, 0.5] with walls across, {}×{} particles (Δx = Δy = 0.125 m, the 1D spacing), ℓ = 0.7 Δx, inflow and outflow imposed per row from the row's end particle as in 1D; against the 1D sph-hu on 200 particles, ℓ = Δx, same kernel, flux, CFL and integrator. With ℓ below Δx/√2 a lattice particle reaches its four axis neighbours only, and for a state that does not vary across the channel the planar rates are the 1D rates times one factor κ (`tests/plane.rs` checks it to 1.4 ε on a moving state; κ ≈ 0.65): the two runs take different steps towards the same discrete steady state, and differ by their distance from it.\n\n", s2.lattice_counts[0], s2.lattice_counts[1]));
    let norm = |v: Option<f64>| v.map_or("".to_owned(), sci);
    md.push_str(&table(
        &[
            "run",
            "steps",
            "discharge L2",
            "discharge L∞",
            "depth L1",
            "steady residual",
            "s",
        ],
        &[
            vec![
                "1D sph-hu, 200".to_owned(),
                s1.figures.steps.to_string(),
                norm(s1.discharge_l2),
                norm(s1.discharge_linf),
                norm(s1.depth_l1),
                sci(s1.steady_residual),
                format!("{:.1}", s1.figures.wall_seconds),
            ],
            vec![
                format!("channel {}×{}", s2.lattice_counts[0], s2.lattice_counts[1]),
                s2.figures.steps.to_string(),
                norm(s2.discharge_l2),
                norm(s2.discharge_linf),
                norm(s2.depth_l1),
                sci(s2.steady_residual),
                format!("{:.1}", s2.figures.wall_seconds),
            ],
        ],
    ));
    md.push_str(&format!("\nParticle by particle, channel against 1D: max|Δh| = {}, max|Δq_x| = {}, max|q_y| = {} (the pairs across cancel exactly). The errors against the exact solution are the 1D ones (the channel's norms are per row). At ℓ = 1.3 Δx, diagonal neighbours enter, and the channel is a different (still consistent) scheme: its steady state then differs from the 1D one at the discretization error's size.\n\n", sci(dh), sci(dq), sci(across)));
    write_atomically(
        &dir.join("channel_g3_2d.csv"),
        &csv_bytes(
            &[
                "max_abs_dh",
                "max_abs_dqx",
                "max_abs_qy",
                "discharge_l2_1d",
                "discharge_l2_2d",
                "steady_residual_1d",
                "steady_residual_2d",
            ],
            &[vec![
                dh.to_string(),
                dq.to_string(),
                across.to_string(),
                s1.discharge_l2.unwrap_or(f64::NAN).to_string(),
                s2.discharge_l2.unwrap_or(f64::NAN).to_string(),
                s1.steady_residual.to_string(),
                s2.steady_residual.to_string(),
            ]],
        ),
    )?;
    Ok(md)
}

/// `radial-dam-break` against the 1D radial reference at three resolutions, with the
/// observed orders and a profile picture.
fn radial_section(
    dir: &Path,
    jobs: &[RunOptions],
    outcomes: &[PlanarOutcome],
) -> Result<String, CliError> {
    let case = PlanarCase::RadialDamBreak;
    let dam = case.radial_dam(&9.81).expect("a radial case");
    let t_end: f64 = case.t_end();
    let reference = radial_reference(&dam, t_end)?;
    // The reference's cells (r, h, q) for peers' errors on the same footing
    // (data/reference/clawpack/radial_dam_break.py reads it).
    let cells: Vec<Vec<String>> = (reference.depth.iter().zip(&reference.discharge))
        .enumerate()
        .map(|(i, (h, q))| {
            let r = (i as f64 + 0.5) * reference.spacing;
            vec![r.to_string(), h.to_string(), q.to_string()]
        })
        .collect();
    write_atomically(
        &dir.join("radial_reference.csv"),
        &csv_bytes(&["r", "h", "q"], &cells),
    )?;
    let mut md = String::from("### Radial dam break against the 1D radial reference\n\n");
    md.push_str(&format!("`radial-dam-break`: h = 2 m for r < 0.5 m and 1 m beyond, at rest, flat bottom, walled square [−2, 2]², t = 0.2 s; square lattices, kernel weights, ℓ = 1.3 Δx, SSP-RK2. The reference solves the radial equations ∂_t(rh) + ∂_r(rhu) = 0, ∂_t(rhu) + ∂_r(r(hu² + gh²/2)) = gh²/2 on {} cells of [0, 3 m] (MUSCL-minmod, HLL, SSP-RK2, CFL 0.5; `wbsph::swe::radial`). Errors are ω-weighted over the plane: depth L1 = Σ_i ω_i |h_i − h(r_i)| (m³), discharge L2 = √(Σ_i ω_i |q_i − q(r_i) r̂_i|²); the order is log₂ of the ratio of successive errors.\n\n", RADIAL_REFERENCE_CELLS));
    let mut rows = Vec::new();
    let mut csv_rows = Vec::new();
    let mut previous: Option<(f64, f64)> = None;
    for (o, out) in jobs.iter().zip(outcomes) {
        let s = &out.summary;
        let (l1, l2) = (
            s.depth_l1.unwrap_or(f64::NAN),
            s.discharge_l2.unwrap_or(f64::NAN),
        );
        let order = |now: f64, before: f64| format!("{:.2}", (before / now).log2());
        let (o1, o2) = match previous {
            Some((p1, p2)) => (order(l1, p1), order(l2, p2)),
            None => (String::new(), String::new()),
        };
        previous = Some((l1, l2));
        rows.push(vec![
            format!("{}×{}", o.counts().0, o.counts().1),
            s.pairs.to_string(),
            s.figures.steps.to_string(),
            sci(l1),
            o1,
            sci(s.depth_linf.unwrap_or(f64::NAN)),
            sci(l2),
            o2,
            sci(s.figures.relative_mass_change),
            format!("{:.1}", s.figures.wall_seconds),
        ]);
        csv_rows.push(vec![
            o.counts().0.to_string(),
            s.figures.steps.to_string(),
            l1.to_string(),
            s.depth_linf.unwrap_or(f64::NAN).to_string(),
            l2.to_string(),
            s.figures.relative_mass_change.to_string(),
        ]);
    }
    md.push_str(&table(
        &[
            "lattice",
            "pairs",
            "steps",
            "depth L1",
            "order",
            "depth L∞",
            "discharge L2",
            "order",
            "mass change",
            "s",
        ],
        &rows,
    ));
    write_atomically(
        &dir.join("radial_dam_break.csv"),
        &csv_bytes(
            &[
                "n",
                "steps",
                "depth_l1",
                "depth_linf",
                "discharge_l2",
                "relative_mass_change",
            ],
            &csv_rows,
        ),
    )?;
    // h against r: every particle of the two finest clouds, and the reference.
    let mut series = Vec::new();
    for (o, out) in jobs.iter().zip(outcomes).skip(1) {
        let points: Vec<(f64, f64)> = out
            .rows
            .iter()
            .map(|row| {
                let v = |k: usize| row[k].parse::<f64>().unwrap_or(f64::NAN);
                (v(0).hypot(v(1)), v(3))
            })
            .collect();
        series.push(Series {
            label: format!("{}×{} particles", o.counts().0, o.counts().1),
            points,
            mark: Mark::Points,
        });
    }
    let radii: Vec<f64> = (0..=600).map(|k| k as f64 * 2.9 / 600.0).collect();
    let depths: Vec<f64> = radii.iter().map(|r| reference.at(r).0).collect();
    series.push(Series::new("radial reference", &radii, &depths, Mark::Line));
    draw(
        &dir.join("radial_dam_break"),
        &[Panel {
            title: "radial dam break: h against r at t = 0.2 s".into(),
            x_label: "r (m)".into(),
            y_label: "h (m)".into(),
            log_x: false,
            log_y: false,
            series,
        }],
    )?;
    md.push_str("\nPicture: `radial_dam_break.png` (h against r of every particle of the 100 × 100 and 200 × 200 clouds, and the reference). The scheme is first order, and the solution has a shock: the L1 order is expected near 1 for smooth parts and ½ to 1 overall.\n\n");
    Ok(md)
}

/// The fields hold H − H(0); H(0) − 1 is 0.01 in the initial strip 0.05 < x < 0.15 (the
/// strip of jittered particles is decided by their positions, as the case does).
fn initial_offset(f: &[f64; 4]) -> f64 {
    if f[0] > 0.05 && f[0] < 0.15 {
        0.01
    } else {
        0.0
    }
}
