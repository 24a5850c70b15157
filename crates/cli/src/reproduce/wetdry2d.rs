//! `reproduce wetdry2d`: dry land in the plane. The lake at rest with islands
//! (`lake-islands-2d`) on `sph-hr`, in f64 and at 113 bits, on the square lattice with kernel
//! weights and on the ±30 % jittered cloud with corrected weights: the water at rest to
//! round-off and the islands' particles exactly dry. Thacker's planar surface in a
//! paraboloid (`thacker-2d`) after one period against the exact solution at 25², 50², 100²,
//! on `sph-hr` and `sph-hr2`. The terrain example: a dam break in a valley from a grid file,
//! with gauges and the largest depth and arrival maps.

use super::convergence::orders;
use super::map::{draw_maps, MapPanel};
use super::markdown::{sci, table};
use super::twod::{lake_csv_header, lake_header, lake_rows, options, run_all, PlanarJob};
use super::Sweep;
use crate::error::CliError;
use crate::outcome::PlanarOutcome;
use crate::output::{csv_bytes, write_atomically};
use crate::precision::Precision;
use crate::scheme::Scheme;
use crate::simulate::RunOptions;
use std::path::Path;
use wbsph::sph::plane::Lattice;
use wbsph::sph::WeightKind;
use wbsph::swe::{Integrator, PlanarCase};

/// The islands lake's runs: 48 × 48 in f64 and 24 × 24 at 113 bits (a quarter of the
/// particles, half the steps), each on the lattice with kernel weights and on the jittered
/// cloud with corrected weights.
fn jobs(dir: &Path) -> Vec<RunOptions> {
    let case = PlanarCase::LakeIslands;
    let mut jobs = Vec::new();
    for (counts, precision) in [((48, 48), Precision::F64), ((24, 24), Precision::Mp(113))] {
        for (jitter, weights) in [("0", WeightKind::Kernel), ("0.3", WeightKind::Corrected)] {
            let mut o = options(
                dir,
                case,
                counts,
                Lattice::Square,
                jitter,
                weights,
                precision,
                Integrator::Euler,
                None,
            );
            o.scheme = Scheme::SphHr;
            jobs.push(o);
        }
    }
    jobs
}

/// Thacker's lattices: n × n.
const THACKER_COUNTS: [usize; 4] = [25, 50, 100, 200];

/// The Thacker counts of a sweep: 200² only in the long one (`sph-hr2` there takes about
/// 4 minutes of one core, past the target's budget).
fn thacker_counts(sweep: Sweep) -> &'static [usize] {
    match sweep {
        Sweep::Default => &THACKER_COUNTS[..THACKER_COUNTS.len() - 1],
        Sweep::Long => &THACKER_COUNTS,
    }
}

/// GeoClaw 5.14's figures on the same case, as issue 23 quotes them (not rerun here).
const GEOCLAW: &str = "For scale, GeoClaw 5.14 on the same case (its `bowl-slosh`, uniform grids, second order), **quoted from issue 23, not rerun here**: 9.0 / 6.6 / 6.1 % at 50² / 100² / 200² with its dry tolerance 1e-3, 3.2 / 1.8 / 1.0 % with 1e-6.";

/// The Thacker series (case, scheme, weights, ℓ/Δx): the planar surface on `sph-hr` with
/// kernel weights at ℓ = 1.3 Δx and on `sph-hr2` with the normalized weights at ℓ = Δx, the
/// radial one on the latter.
const THACKER_SERIES: [(PlanarCase, Scheme, WeightKind, &str); 3] = [
    (
        PlanarCase::Thacker,
        Scheme::SphHr,
        WeightKind::Kernel,
        "1.3",
    ),
    (
        PlanarCase::Thacker,
        Scheme::SphHr2,
        WeightKind::Normalized,
        "1",
    ),
    (
        PlanarCase::ThackerRadial,
        Scheme::SphHr2,
        WeightKind::Normalized,
        "1",
    ),
];

/// `thacker-2d` with SSP-RK2 on n × n lattices, series by series.
fn thacker_jobs(dir: &Path, sweep: Sweep) -> Vec<RunOptions> {
    let mut jobs = Vec::new();
    for (case, scheme, weights, ratio) in THACKER_SERIES {
        for &n in thacker_counts(sweep) {
            let mut o = options(
                dir,
                case,
                (n, n),
                Lattice::Square,
                "0",
                weights,
                Precision::F64,
                Integrator::SspRk2,
                None,
            );
            o.scheme = scheme;
            o.smoothing_ratio = ratio.to_owned();
            jobs.push(o);
        }
    }
    jobs
}

/// Of the particles on the islands (Z ≥ H₀ = 1 m: dry at t = 0), how many are still dry bit
/// for bit (h written as `0`), and how many particles are dry in all, read from the rows of
/// solution.csv (x, y, z, h, ...).
fn dry_counts(out: &PlanarOutcome) -> (usize, usize, usize) {
    let (mut islands, mut still_dry, mut dry) = (0, 0, 0);
    for row in &out.rows {
        let on_island = row[2].parse::<f64>().is_ok_and(|z| z >= 1.0);
        let is_dry = &row[3] == "0";
        islands += usize::from(on_island);
        still_dry += usize::from(on_island && is_dry);
        dry += usize::from(is_dry);
    }
    (islands, still_dry, dry)
}

/// Runs the study.
pub fn reproduce(dir: &Path, sweep: Sweep) -> Result<String, CliError> {
    let mut md = String::from("## Dry land in the plane\n\n");
    md.push_str("### Lake at rest with islands, t = 20 s\n\n");
    md.push_str("`lake-islands-2d`: H = 1 m in the walled square [0, 10 m]² over Z = 1.5 e^{−((x−3)² + (y−6.5)²)/2} + 1.25 e^{−((x−7)² + (y−3)²)/1.5} + 0.6 e^{−((x−6.5)² + (y−7.5)²)}: two islands and a submerged bump. `sph-hr` (the pairwise hydrostatic reconstruction in each pair's frame), rotated HLL, cubic spline, ℓ = 1.3 Δx, CFL 0.5, explicit Euler. The issue's bounds: max|u| ≤ 1e-13 in f64 and ≤ 1e-30 at 113 bits, on the lattice with kernel weights and on the ±30 % jittered cloud with corrected weights, and the particles above the water exactly dry (h = 0 bit for bit).\n\n");
    let jobs = jobs(dir);
    let thacker = thacker_jobs(dir, sweep);
    let all: Vec<RunOptions> = jobs.iter().chain(&thacker).cloned().collect();
    let mut outcomes = run_all(&all)?;
    let thacker_outcomes = outcomes.split_off(jobs.len());
    let (mut rows, csv_rows) = lake_rows(jobs.iter().zip(&outcomes), false);
    let mut header = lake_header(false);
    header.extend(["on islands", "dry at the end"]);
    let mut csv_header = lake_csv_header(false);
    csv_header.extend(["island_particles", "island_particles_dry", "dry_particles"]);
    let mut csv_rows = csv_rows;
    for ((row, csv), out) in rows.iter_mut().zip(&mut csv_rows).zip(&outcomes) {
        let (islands, still_dry, dry) = dry_counts(out);
        row.extend([format!("{still_dry} of {islands} dry"), dry.to_string()]);
        csv.extend([islands, still_dry, dry].map(|n| n.to_string()));
    }
    md.push_str(&table(&header, &rows));
    write_atomically(
        &dir.join("lake_islands_2d.csv"),
        &csv_bytes(&csv_header, &csv_rows),
    )?;
    md.push_str("\n\"On islands\": of the particles with Z ≥ 1 m (dry at t = 0), how many have h = 0 exactly at t = 20 s (solution.csv writes 0); \"dry at the end\" counts every particle with h = 0. Every run is also in `runs/`.\n\n");
    // |u| on the jittered cloud in f64: round-off, with the islands' particles at 0.
    let jittered = jobs
        .iter()
        .zip(&outcomes)
        .find(|(o, _)| o.layout.jitter == "0.3" && o.precision == Precision::F64);
    if let Some((_, out)) = jittered {
        let panel = MapPanel {
            title: "|u| at t = 20 s, jittered cloud, corrected weights".to_owned(),
            points: out.fields.iter().map(|f| [f[0], f[1], f[3]]).collect(),
        };
        let extent = ([0.0, 0.0], [10.0, 10.0]);
        draw_maps(
            &dir.join("islands_speed"),
            &[panel],
            extent,
            [10.0 / 48.0; 2],
            false,
        )?;
        md.push_str("Map: `islands_speed.png` (|u| at t = 20 s on the jittered 48 × 48 cloud with corrected weights).\n\n");
    }
    md.push_str(&thacker_section(dir, &thacker, &thacker_outcomes, sweep)?);
    md.push_str(&planar_shoreline_section(dir)?);
    md.push_str(&ritter_channel_section(dir)?);
    md.push_str(&valley_section(dir)?);
    md.push_str(&super::runup::section(dir)?);
    Ok(md)
}

/// Thacker's planar surface after one period: the relative depth error and its order.
fn thacker_section(
    dir: &Path,
    jobs: &[RunOptions],
    outcomes: &[PlanarOutcome],
    sweep: Sweep,
) -> Result<String, CliError> {
    let mut md = String::from(
        "### Thacker's oscillations in a paraboloid, one period

",
    );
    md.push_str("`thacker-2d` (Thacker 1981; SWASHES' “planar surface in a paraboloid”): [0, 4]², Z = h₀ (r²/a² − 1), a = 1, h₀ = 0.1, η = 0.5, from the exact state at t = 0 to t = 2π/ω ≈ 4.486 s; the shoreline is a circle that moves around the bowl. SSP-RK2, square lattices, HLL, CFL 0.5 (of each scheme's own CFL length): `sph-hr` (first order in space) with kernel weights at ℓ = 1.3 Δx, and `sph-hr2` (limited least-squares slopes, face states at every pair's middle) with the normalized weights (the kernel's scaled to a unit first moment: on this lattice the cubic spline's moment is 1.0131 at ℓ = Δx, an error that would not shrink with Δx) at ℓ = Δx. `thacker-radial-2d` (SWASHES' “radially symmetrical paraboloid”): the same bowl, r₀ = 0.8, the curved surface breathing from rest to t = 2π/ω ≈ 2.243 s. Error: Σ_i ω_i |h_i − h(x_i, T)| / Σ_i ω_i h(x_i, T); orders within each series. A finished run had h ≥ 0 at every step (a negative depth stops a run).

");
    let errors: Vec<f64> = outcomes
        .iter()
        .map(|o| o.summary.relative_depth_l1.unwrap_or(f64::NAN))
        .collect();
    let per_series = thacker_counts(sweep).len();
    let order: Vec<Option<f64>> = errors
        .chunks(per_series)
        .flat_map(|series| core::iter::once(None).chain(orders(series).into_iter().map(Some)))
        .collect();
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    for (k, (o, out)) in jobs.iter().zip(outcomes).enumerate() {
        let s = &out.summary;
        let f = &s.figures;
        let n = o.counts().0;
        let order = order[k].map_or_else(String::new, |v| format!("{v:.2}"));
        let case = o.planar_case().map_or("", |c| c.name());
        rows.push(vec![
            case.to_owned(),
            o.scheme.to_string(),
            format!("{n}²"),
            f.steps.to_string(),
            format!("{:.1} %", 100.0 * errors[k]),
            order,
            sci(s.depth_linf.unwrap_or(f64::NAN)),
            sci(f.relative_mass_change),
            format!("{:.1}", f.wall_seconds),
        ]);
        csv.push(vec![
            case.to_owned(),
            o.scheme.to_string(),
            o.weights.name().to_owned(),
            o.smoothing_ratio.clone(),
            n.to_string(),
            f.steps.to_string(),
            errors[k].to_string(),
            s.depth_l1.unwrap_or(f64::NAN).to_string(),
            s.depth_linf.unwrap_or(f64::NAN).to_string(),
            s.discharge_l2.unwrap_or(f64::NAN).to_string(),
            f.relative_mass_change.to_string(),
            f.wall_seconds.to_string(),
        ]);
    }
    md.push_str(&table(
        &[
            "case",
            "scheme",
            "particles",
            "steps",
            "relative depth error",
            "order",
            "max\\|h − h_exact\\|",
            "mass change",
            "s",
        ],
        &rows,
    ));
    write_atomically(
        &dir.join("thacker_2d.csv"),
        &csv_bytes(
            &[
                "case",
                "scheme",
                "weights",
                "smoothing_ratio",
                "n",
                "steps",
                "relative_depth_l1",
                "depth_l1",
                "depth_linf",
                "discharge_l2",
                "relative_mass_change",
                "wall_seconds",
            ],
            &csv,
        ),
    )?;
    md.push_str(&format!("
First order in space, `sph-hr`'s error converges slowly and is mostly the damping of the oscillation: at 100² it grows in proportion to time (8 % after a quarter period, 16 % after half, measured with `wbsph run thacker-2d --scheme sph-hr --particles 100x100 --integrator ssp-rk2 --t-end 1.1214`). The issue's bound, ≤ 3 % at 100² and an order ≥ 0.8, is for `sph-hr2`. With the kernel weights at ℓ = Δx `sph-hr2` stalls near 4–6 % (4.3 % at 50², 5.9 % at 100²: the waves run √1.0131 too fast, a phase error that grows with the resolution as the damping shrinks) (`wbsph run thacker-2d --scheme sph-hr2 --integrator ssp-rk2 --smoothing-ratio 1 --particles 50x50`, then 100x100). {GEOCLAW}\n\n"));
    Ok(md)
}

/// The terrain example's grid as an Esri ASCII grid: Z = 0.08 (x − 5)² + 0.05 y at the
/// centres of 21 × 21 cells of 0.5 m from (0, 0), rows from the north, each value exact in
/// decimal (10⁴ Z = 50 (2i − 19)² + 125 (2j + 1) at column i, row j from the south): the
/// text of data/cases/terrain/valley.asc (a test checks it byte for byte), made here so
/// that the packaged tool needs no file from the repository.
pub fn valley_grid() -> String {
    let decimal = |tenths_of_milli: i64| {
        let (whole, fraction) = (tenths_of_milli / 10_000, tenths_of_milli % 10_000);
        if fraction == 0 {
            whole.to_string()
        } else {
            let digits = format!("{fraction:04}");
            format!("{whole}.{}", digits.trim_end_matches('0'))
        }
    };
    let mut text = String::from(
        "ncols 21\nnrows 21\nxllcorner 0\nyllcorner 0\ncellsize 0.5\nNODATA_value -9999\n",
    );
    for j in (0..21i64).rev() {
        let row: Vec<String> = (0..21i64)
            .map(|i| decimal(50 * (2 * i - 19).pow(2) + 125 * (2 * j + 1)))
            .collect();
        text.push_str(&row.join(" "));
        text.push('\n');
    }
    text
}

/// The flood of `data/cases/valley-dam-break-2d.toml` (a reservoir at 1.5 m north of
/// y = 7 m over a pond at 0.2 m, in the walled valley of terrain/valley.asc; `sph-hr2`,
/// normalized weights, ℓ = Δx, SSP-RK2; four gauges read every 5 steps; maxima with an
/// arrival depth of 1 cm) on an `counts` lattice to `t_end`, its grid written into `dir`:
/// the same run as the case file's, which a test checks bit for bit.
pub fn valley_flood(
    dir: &Path,
    counts: (usize, usize),
    t_end: &str,
) -> Result<RunOptions, CliError> {
    use crate::options::{RegionSpec, ShapeSpec, TerrainFile};
    use crate::watch::{GaugeSpec, MaximaPlan};
    let grid = dir.join("valley.asc");
    write_atomically(&grid, valley_grid().as_bytes())?;
    let mut o = options(
        dir,
        PlanarCase::LakeAtRest,
        counts,
        Lattice::Square,
        "0",
        WeightKind::Normalized,
        Precision::F64,
        Integrator::SspRk2,
        None,
    );
    o.scheme = Scheme::SphHr2;
    o.smoothing_ratio = "1".to_owned();
    o.t_end = Some(t_end.to_owned());
    o.layout.terrain = Some(TerrainFile {
        path: grid,
        scale: "1".to_owned(),
        offset: "0".to_owned(),
    });
    o.layout.level = Some("0.2".to_owned());
    let pair = |x: &str, y: &str| [x.to_owned(), y.to_owned()];
    o.layout.regions = vec![RegionSpec {
        shape: ShapeSpec::Rectangle(pair("0", "7"), pair("10", "10")),
        fill: (true, "1.5".to_owned()),
        velocity: pair("0", "0"),
        place: "reproduce wetdry2d: the reservoir".to_owned(),
    }];
    o.plan.watch.gauges = [
        ("reservoir", "5", "8.5"),
        ("valley", "5", "5"),
        ("bank", "3.5", "5"),
        ("pond", "5", "1"),
    ]
    .map(|(name, x, y)| GaugeSpec {
        name: name.to_owned(),
        x: x.to_owned(),
        y: y.to_owned(),
    })
    .to_vec();
    o.plan.watch.gauge_every = Some(5);
    o.plan.watch.maxima = Some(MaximaPlan {
        arrival_depth: "0.01".to_owned(),
    });
    o.plan.dir = Some(
        dir.join("runs")
            .join(format!("valley-dam-break-2d-{}x{}", counts.0, counts.1)),
    );
    Ok(o)
}

/// The terrain example: the valley flood at 80 × 80 for 6 s, its gauges (largest depth,
/// when, arrival) and its maps.
fn valley_section(dir: &Path) -> Result<String, CliError> {
    use super::plot::{draw, Mark, Panel, Series};
    let job = valley_flood(dir, (80, 80), "6")?;
    let out = run_all(std::slice::from_ref(&job))?.remove(0);
    let s = &out.summary;
    let mut md = String::from("### A flood of one's own: the valley dam break\n\n");
    md.push_str(&format!("`data/cases/valley-dam-break-2d.toml`: the walled square [0, 10 m]² over the Esri grid `terrain/valley.asc` (also shipped as `valley.tif`, the same bits), Z = 0.08 (x − 5)² + 0.05 y bilinear between the cells' centres; at rest under H = 0.2 m (the pond at the valley's foot, dry above), and a rectangle region y ≥ 7 m at H = 1.5 m (the reservoir, {} particles); the dam vanishes at t = 0. `sph-hr2`, normalized weights, ℓ = Δx, SSP-RK2, 80 × 80, t = 6 s: {} steps, mass change {}, h ≥ 0 at every step (a negative depth stops a run). Gauges read the nearest particle every 5 steps (`runs/valley-dam-break-2d-80x80/gauges.csv`); arrival: the first time h ≥ 1 cm.\n\n", s.regions.first().map_or(0, |r| r.particles), s.figures.steps, sci(s.figures.relative_mass_change)));
    let mut rows = Vec::new();
    let mut panel_series = Vec::new();
    let readings = super::runup::gauge_readings(&out, |r| r[2].parse().unwrap_or(f64::NAN));
    for ((name, readings), g) in readings.into_iter().zip(&s.gauges) {
        let (t_max, h_max) = super::runup::largest(&readings);
        let arrival = readings.iter().find(|(_, h)| *h >= 0.01).map(|(t, _)| *t);
        let last = readings.last().map_or(f64::NAN, |r| r.1);
        rows.push(vec![
            name.clone(),
            format!("({}, {})", g.position[0], g.position[1]),
            format!("{h_max:.4}"),
            format!("{t_max:.3}"),
            arrival.map_or("never".to_owned(), |t| format!("{t:.3}")),
            format!("{last:.4}"),
        ]);
        let (t, h): (Vec<f64>, Vec<f64>) = readings.into_iter().unzip();
        panel_series.push(Series::new(name, &t, &h, Mark::Line));
    }
    md.push_str(&table(
        &[
            "gauge",
            "at",
            "largest h (m)",
            "at t (s)",
            "arrival (s)",
            "h at 6 s",
        ],
        &rows,
    ));
    draw(
        &dir.join("valley_gauges"),
        &[Panel {
            title: "valley dam break: depth at the gauges".to_owned(),
            x_label: "t (s)".to_owned(),
            y_label: "h (m)".to_owned(),
            log_x: false,
            log_y: false,
            series: panel_series,
        }],
    )?;
    crate::outcome::draw_maxima_maps(&out, dir, "valley_")?;
    md.push_str("\nMaps: `valley_max_depth.png`, `valley_arrival_time.png`; gauges: `valley_gauges.png`/`.svg`. The same run is `wbsph run data/cases/valley-dam-break-2d.toml`, which also draws the maps beside its solution.\n\n");
    Ok(md)
}

/// The dry tolerances Thacker's planar shoreline is read with (the line's: Clawpack's 1e-6,
/// then 1e-3, the issue's, and 1e-2).
const SHORE_TOLERANCES: [f64; 3] = [1e-6, 1e-3, 1e-2];

/// One planar Thacker run's shoreline against the exact one at every step: per tolerance τ
/// the largest distance by which a particle lies on the wrong side of the exact extent of
/// the water deeper than τ (wet, h > τ, outside it, or dry inside it); the rows
/// (t, those distances) and the final depths on the row nearest y = 2 with the exact ones.
pub struct PlanarShoreTrack {
    /// The lattice's n.
    pub n: usize,
    /// (t, the wrong-side distance at each of the tolerances 1e-6, 1e-3, 1e-2) per step.
    pub rows: Vec<[f64; 4]>,
    /// The largest distance at each tolerance over the period, in metres.
    pub worst: [f64; 3],
    /// (x, h, exact h) on the row nearest y = 2 at the end.
    pub section: Vec<[f64; 3]>,
    /// Σ ω |h − h_exact| / Σ ω h_exact at the end.
    pub relative_error: f64,
}

/// `thacker-2d` on `sph-hr2` with normalized weights, ℓ = Δx, SSP-RK2, CFL 0.5 on n × n:
/// the run of the Thacker table above, step by step (the same bits: the CLI builds it so).
pub fn track_planar_shoreline(n: usize) -> Result<PlanarShoreTrack, CliError> {
    use wbsph::sph::SphHr2;
    use wbsph::swe::PlanarSpec;
    let case = PlanarCase::Thacker;
    let spec = PlanarSpec::lattice((n, n), 1.0, WeightKind::Normalized);
    let scheme = SphHr2::new(wbsph::riemann::FluxKind::Hll);
    let model = spec.build(case, wbsph::kernels::KernelKind::Cubic, scheme)?;
    let exact = wbsph::swe::PlanarThacker::swashes(&spec.gravity);
    let mut sim = model.into_simulation(case, 0.5, Integrator::SspRk2)?;
    let points: Vec<[f64; 2]> = (sim.model().positions().iter())
        .map(|p| [p.x, p.y])
        .collect();
    let volumes = sim.model().volumes().to_vec();
    let mut rows = Vec::new();
    let mut worst = [0.0f64; 3];
    let (a, h0, eta) = (exact.radius, exact.depth, exact.amplitude);
    sim.run_until(&exact.period(), |s| {
        // The water deeper than τ is the disc of radius a √(1 − τ/h₀) about the bowl's
        // axis moved by η (cos ωt, sin ωt): h = (h₀/a²)(a² − |x′ − η e(t)|²).
        let phase = exact.frequency() * s.time();
        let c = [2.0 + eta * phase.cos(), 2.0 + eta * phase.sin()];
        let mut off = [0.0f64; 3];
        for (k, tau) in SHORE_TOLERANCES.into_iter().enumerate() {
            let radius = a * (1.0 - tau / h0).sqrt();
            for (p, h) in points.iter().zip(s.depth()) {
                let r = ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt();
                let wrong = if *h > tau { r - radius } else { radius - r };
                off[k] = off[k].max(wrong);
            }
            worst[k] = worst[k].max(off[k]);
        }
        rows.push([*s.time(), off[0], off[1], off[2]]);
        Ok(())
    })?;
    let t = *sim.time();
    let dx = 4.0 / n as f64;
    let row_y = 2.0 - dx / 2.0;
    let section = (points.iter().zip(sim.depth()))
        .filter(|(p, _)| (p[1] - row_y).abs() < dx / 4.0)
        .map(|(p, h)| {
            [
                p[0],
                *h,
                exact.state(&nalgebra::Vector2::new(p[0], p[1]), &t).0,
            ]
        })
        .collect();
    let (mut error, mut total) = (0.0, 0.0);
    for ((p, h), w) in points.iter().zip(sim.depth()).zip(&volumes) {
        let h_exact = exact.state(&nalgebra::Vector2::new(p[0], p[1]), &t).0;
        error += w * (h - h_exact).abs();
        total += w * h_exact;
    }
    Ok(PlanarShoreTrack {
        n,
        rows,
        worst,
        section,
        relative_error: error / total,
    })
}

/// Thacker's planar shoreline over one period, read at every step, and a cross-section at
/// the end, at 50² and 100².
fn planar_shoreline_section(dir: &Path) -> Result<String, CliError> {
    use super::par_map;
    use super::plot::{draw, Mark, Panel, Series};
    let tracks: Vec<PlanarShoreTrack> = par_map(&[50, 100], |&n| track_planar_shoreline(n))
        .into_iter()
        .collect::<Result<_, _>>()?;
    let mut md = String::from("### Thacker's planar shoreline over a period\n\n");
    md.push_str("`thacker-2d` on `sph-hr2`, normalized weights, ℓ = Δx, SSP-RK2, CFL 0.5 (the runs of the table above, step by step, built by the library as the CLI builds them). The exact water deeper than τ is the disc of radius a √(1 − τ/h₀) about (2, 2) + η (cos ωt, sin ωt); read at every step, the largest distance by which a particle lies on the wrong side of it (wet, h > τ, outside it, or dry, h ≤ τ, inside it), in spacings Δx: the planar form of the line's extents at τ. The issue asks for at most two spacings at τ = 1e-3 throughout.\n\n");
    let mut table_rows = Vec::new();
    let mut csv = Vec::new();
    for t in &tracks {
        let dx = 4.0 / t.n as f64;
        let mut row = vec![
            format!("{0} × {0}", t.n),
            format!("{:.2} %", 100.0 * t.relative_error),
        ];
        row.extend(t.worst.iter().map(|w| format!("{:.2}", w / dx)));
        table_rows.push(row);
        for r in &t.rows {
            let mut line = vec![t.n.to_string()];
            line.extend(r.iter().map(|v| v.to_string()));
            csv.push(line);
        }
    }
    md.push_str(&table(
        &[
            "lattice",
            "relative depth error at T",
            "worst, τ = 1e-6",
            "τ = 1e-3",
            "τ = 1e-2",
        ],
        &table_rows,
    ));
    write_atomically(
        &dir.join("thacker_2d_shoreline.csv"),
        &csv_bytes(
            &[
                "n",
                "t",
                "wrong_side_1e-6",
                "wrong_side_1e-3",
                "wrong_side_1e-2",
            ],
            &csv,
        ),
    )?;
    let mut panels = Vec::new();
    let mut over_time = Vec::new();
    for t in &tracks {
        let dx = 4.0 / t.n as f64;
        let time: Vec<f64> = t.rows.iter().map(|r| r[0]).collect();
        let off: Vec<f64> = t.rows.iter().map(|r| r[2] / dx).collect();
        over_time.push(Series::new(
            format!("{0}², τ = 1e-3", t.n),
            &time,
            &off,
            Mark::Line,
        ));
    }
    panels.push(Panel {
        title: "thacker-2d: wrong-side distance of the shoreline".to_owned(),
        x_label: "t (s)".to_owned(),
        y_label: "spacings".to_owned(),
        log_x: false,
        log_y: false,
        series: over_time,
    });
    if let Some(t) = tracks.last() {
        let x: Vec<f64> = t.section.iter().map(|s| s[0]).collect();
        let h: Vec<f64> = t.section.iter().map(|s| s[1]).collect();
        let exact: Vec<f64> = t.section.iter().map(|s| s[2]).collect();
        panels.push(Panel {
            title: format!(
                "thacker-2d at T, row y = {:.2}, {1} × {1}",
                2.0 - 2.0 / t.n as f64,
                t.n
            ),
            x_label: "x".to_owned(),
            y_label: "h".to_owned(),
            log_x: false,
            log_y: false,
            series: vec![
                Series::new("sph-hr2", &x, &h, Mark::Points),
                Series::new("exact", &x, &exact, Mark::Line),
            ],
        });
    }
    draw(&dir.join("thacker_2d_shoreline"), &panels)?;
    md.push_str("\nFiles: `thacker_2d_shoreline.csv` (every step), `thacker_2d_shoreline.svg`/`.png` (the distance at τ = 1e-3 against t, and the cross-section at T against the exact depth).\n\n");
    Ok(md)
}

/// Ritter's dam break across the walled channel against the line's: `sph-hr` on 200 × 10
/// at ℓ = 0.7 Δx (the lattice's four axis neighbours: the rates are κ times the 1D rates,
/// `tests/plane.rs`) with the normalized weights (κ = 1) and the kernel's, and at 1.3 Δx,
/// each row's depth L1 error against Ritter's exact solution at t = 0.5 s beside the 1D
/// `sph-hr` run's on the same 200 particles.
fn ritter_channel_section(dir: &Path) -> Result<String, CliError> {
    let case = PlanarCase::RitterChannel;
    let counts = case.default_counts();
    let runs = [
        (WeightKind::Normalized, "0.7"),
        (WeightKind::Kernel, "0.7"),
        (WeightKind::Normalized, "1.3"),
    ];
    let jobs: Vec<RunOptions> = runs
        .map(|(weights, ratio)| {
            let mut o = options(
                dir,
                case,
                counts,
                Lattice::Square,
                "0",
                weights,
                Precision::F64,
                Integrator::Euler,
                None,
            )
            .renamed(&format!("-ratio{ratio}"));
            o.scheme = Scheme::SphHr;
            o.smoothing_ratio = ratio.to_owned();
            o
        })
        .to_vec();
    let outcomes = run_all(&jobs)?;
    let line = crate::simulate::simulate(&RunOptions {
        scheme: Scheme::SphHr,
        particles: Some(counts.0),
        ..RunOptions::paper(wbsph::swe::PaperCase::Ritter)
    })?;
    // The line's case gives the dam, the time and the exact solution (g as the runs take
    // it, 981/100).
    let ritter = wbsph::swe::PaperCase::Ritter;
    let t_end: f64 = ritter.end_time();
    let exact = ritter.exact(&<f64 as wbsph::real::Real>::from_ratio(981, 100));
    let mut rows = vec![vec![
        "1D `sph-hr`, 200 particles, ℓ = Δx".to_owned(),
        line.summary.figures.steps.to_string(),
        sci(super::measured(line.summary.depth_l1)),
        "".to_owned(),
        sci(line.summary.figures.relative_mass_change),
    ]];
    for (job, out) in jobs.iter().zip(&outcomes) {
        let column = |name: &str| out.header.iter().position(|h| *h == name).unwrap_or(0);
        let (x, y, z, h) = (column("x"), column("y"), column("z"), column("h"));
        let [lower, upper] = out.extent;
        let spacing = (upper[0] - lower[0]) / counts.0 as f64;
        let value = |text: &str| text.parse::<f64>().unwrap_or(f64::NAN);
        // Per row (by y), Σ Δx |h − h_exact|.
        let mut by_row: Vec<(f64, f64)> = Vec::new();
        for r in &out.rows {
            let (xi, yi, zi, hi) = (value(&r[x]), value(&r[y]), value(&r[z]), value(&r[h]));
            let error = spacing * (hi - exact.at(&xi, &zi, &t_end).0).abs();
            match by_row.iter_mut().find(|(row, _)| *row == yi) {
                Some((_, sum)) => *sum += error,
                None => by_row.push((yi, error)),
            }
        }
        let errors: Vec<f64> = by_row.iter().map(|(_, e)| *e).collect();
        let low = errors.iter().copied().fold(f64::INFINITY, f64::min);
        let high = errors.iter().copied().fold(0.0, f64::max);
        rows.push(vec![
            format!(
                "`ritter-channel-2d` `sph-hr`, {} × {}, ℓ = {} Δx, {} weights",
                counts.0,
                counts.1,
                job.smoothing_ratio,
                job.weights.name()
            ),
            out.summary.figures.steps.to_string(),
            sci(errors.iter().sum::<f64>() / errors.len().max(1) as f64),
            format!("{} … {}", sci(low), sci(high)),
            sci(out.summary.figures.relative_mass_change),
        ]);
    }
    let mut md = String::from("### Ritter's dam break across a channel\n\n");
    md.push_str("`ritter-channel-2d`: h = 1 | 0 at x = 5 m across the walled channel [0, 10] × [0, 0.5] m, flat, t = 0.5 s, against Ritter's exact solution; the 1D `ritter` with the same 200 particles along x beside it. `sph-hr`, rotated HLL, cubic spline, CFL 0.5, explicit Euler. At ℓ = 0.7 Δx a particle has only its four axis neighbours, and for a state that does not vary across the channel the planar rates are κ times the 1D rates (checked to 0.51 ε of the largest term by `tests/plane.rs`, `ritter_channel_rates_are_the_1d_rates_times_one_factor`). With the kernel's weights κ ≈ 0.65 (their first moment on this lattice), so those rows run the line's scheme at 0.65 of its speed, which a steady state (`channel-g3-2d`) does not see but a dam break does; the normalized weights (the first moment scaled to 1) make κ = 1, and their rows then differ from the line only by their shorter CFL length (more steps). Error: the depth L1 error Σ Δx |h − h_exact| of each row (mean over the rows, and the smallest and largest).\n\n");
    md.push_str(&table(
        &[
            "run",
            "steps",
            "depth L1 error",
            "rows from … to",
            "mass change",
        ],
        &rows,
    ));
    md.push('\n');
    Ok(md)
}
