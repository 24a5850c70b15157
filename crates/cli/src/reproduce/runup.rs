//! `reproduce wetdry2d`'s conical island: Briggs et al.'s (1995) run-up case B, a solitary
//! wave driven in by a level time series, read at their gauges 6, 9, 16 and 22, and the
//! run-up around the cone from each particle's largest depth.

use super::markdown::{sci, table};
use super::twod::{options, run_all};
use crate::error::CliError;
use crate::options::RunOptions;
use crate::outcome::PlanarOutcome;
use crate::precision::Precision;
use crate::scheme::Scheme;
use crate::watch::{GaugeSpec, MaximaPlan};
use std::path::Path;
use wbsph::sph::plane::Lattice;
use wbsph::sph::WeightKind;
use wbsph::swe::{ConicalIsland, Integrator, PlanarCase};

/// A particle counts as reached by the water when its largest depth is at least this (m).
pub const WET_DEPTH: f64 = 1e-3;

/// Angular sectors of the run-up table, each 360/SECTORS degrees wide.
const SECTORS: usize = 16;

/// The conical island's run of `reproduce wetdry2d` and of `data/cases/conical-island.toml`
/// (the same bits, tested): `sph-hr2`, SSP-RK2, kernel weights, ℓ = 1.3 Δx, HLL, CFL 0.5,
/// f64, the case's gauges read every step, maxima with the arrival depth 1 mm, on
/// an `counts` lattice.
pub fn conical_island_run(dir: &Path, counts: (usize, usize)) -> RunOptions {
    let case = PlanarCase::ConicalIsland;
    let mut o = options(
        dir,
        case,
        counts,
        Lattice::Square,
        "0",
        WeightKind::Kernel,
        Precision::F64,
        Integrator::SspRk2,
        None,
    );
    o.scheme = Scheme::SphHr2;
    o.plan.watch.gauges = GaugeSpec::of_case(case);
    o.plan.watch.maxima = Some(MaximaPlan {
        arrival_depth: WET_DEPTH.to_string(),
    });
    // Any thread count gives the same bits; two halve the section's time.
    o.threads = 2;
    o
}

/// The graded conical island of `data/cases/conical-island-graded.toml`: the lattice run's
/// options on the cloud of [`GRADED_RULE`](super::laboratory::GRADED_RULE), corrected
/// weights, and the measured incident wave (written into `dir` as `wave-measured.csv`).
pub fn conical_island_graded_run(dir: &Path) -> Result<RunOptions, CliError> {
    let mut o = conical_island_run(dir, PlanarCase::ConicalIsland.default_counts());
    let wave = dir.join("wave-measured.csv");
    crate::output::write_atomically(&wave, conical_measured_wave_csv().as_bytes())?;
    o.layout.counts = None;
    o.layout.graded = Some(super::laboratory::GRADED_RULE.to_owned());
    o.layout.sides = vec![format!("x-lower=level:{}", wave.display())];
    o.weights = WeightKind::Corrected;
    o.plan.dir = Some(dir.join("runs").join("conical-island-graded"));
    Ok(o)
}

/// The wave maker's level of `conical-island` as the CSV `t,level` that
/// `data/cases/conical-island/wave.csv` holds (a test checks it byte for byte): the case's
/// series in f64, every number in its shortest decimal that reads back to the same f64, so
/// that the case file's f64 run has the built-in case's bits.
pub fn conical_wave_csv() -> String {
    wave_csv(&PlanarCase::conical_island::<f64>())
}

/// The measured incident wave of case B, H/d = 0.096 (the benchmark's description; the
/// built-in case keeps its 0.09), as `data/cases/conical-island/wave-measured.csv` holds it
/// (a test checks it byte for byte), in the form of [`conical_wave_csv`].
pub fn conical_measured_wave_csv() -> String {
    wave_csv(&ConicalIsland::briggs((96, 1000), &9.81))
}

/// `island`'s wave maker level every 0.02 s as `t,level` rows, shortest decimals.
fn wave_csv(island: &ConicalIsland<f64>) -> String {
    let series = island.wave_series(50);
    let mut csv = String::from("t,level\n");
    for (t, level) in series.times().iter().zip(series.values()) {
        csv.push_str(&format!("{t},{level}\n"));
    }
    csv
}

/// Per gauge of `out`: (name, its readings (t, value)) with the value `value` of a
/// `gauges.csv` row (t, gauge, h, u, v, H).
pub fn gauge_readings(
    out: &PlanarOutcome,
    value: impl Fn(&[String]) -> f64,
) -> Vec<(String, Vec<(f64, f64)>)> {
    (out.summary.gauges.iter())
        .map(|g| {
            let readings = (out.gauge_rows.iter())
                .filter(|r| r[1] == g.name)
                .map(|r| (r[0].parse().unwrap_or(f64::NAN), value(r)))
                .collect();
            (g.name.clone(), readings)
        })
        .collect()
}

/// The largest reading and when, of one gauge's readings.
pub fn largest(readings: &[(f64, f64)]) -> (f64, f64) {
    (readings.iter()).fold((f64::NAN, f64::NEG_INFINITY), |best, &(t, v)| {
        if v > best.1 {
            (t, v)
        } else {
            best
        }
    })
}

/// A particle within the cone's foot: its offset from the centre, its bottom and its
/// largest depth over the run.
pub(super) struct ConePoint {
    pub dx: f64,
    pub dy: f64,
    pub z: f64,
    pub max_depth: f64,
}

/// The particles of `out` within the cone's foot (none without maxima).
pub(super) fn cone_points(out: &PlanarOutcome) -> Vec<ConePoint> {
    let island = PlanarCase::conical_island::<f64>();
    let Some(maxima) = &out.maxima else {
        return Vec::new();
    };
    let column = |name: &str| out.header.iter().position(|h| *h == name);
    let (Some(x), Some(y), Some(z)) = (column("x"), column("y"), column("z")) else {
        return Vec::new();
    };
    let value = |text: &str| text.parse::<f64>().unwrap_or(f64::NAN);
    (out.rows.iter().zip(&maxima.depth))
        .map(|(row, depth)| ConePoint {
            dx: value(&row[x]) - island.centre[0],
            dy: value(&row[y]) - island.centre[1],
            z: value(&row[z]),
            max_depth: value(depth),
        })
        .filter(|p| p.dx.hypot(p.dy) < island.toe_radius)
        .collect()
}

/// The run-up around the cone, per angular sector θ (0 facing the wave maker, counted
/// towards +y): the highest bottom Z among the particles the water reached (largest depth
/// ≥ 1 mm) and the lowest among those it never reached, both above the still level
/// d, within the cone's foot. The true run-up lies between (the lattice resolves it to the
/// rise of one spacing on the slope, ¼ Δx). Rows: (θ from, θ to, reached, not reached).
pub fn runup_by_sector(out: &PlanarOutcome) -> Vec<[f64; 4]> {
    let island = PlanarCase::conical_island::<f64>();
    let width = 360.0 / SECTORS as f64;
    let mut sectors = vec![[f64::NEG_INFINITY, f64::INFINITY]; SECTORS];
    for p in cone_points(out) {
        // θ from the direction −x (the wave maker), counter-clockwise.
        let theta = (p.dy.atan2(-p.dx).to_degrees() + 360.0) % 360.0;
        let sector = &mut sectors[((theta / width) as usize).min(SECTORS - 1)];
        let rise = p.z - island.depth;
        if p.max_depth >= WET_DEPTH {
            sector[0] = sector[0].max(rise);
        } else {
            sector[1] = sector[1].min(rise);
        }
    }
    (sectors.iter().enumerate())
        .map(|(k, [reached, dry])| {
            let from = k as f64 * width;
            [from, from + width, *reached, *dry]
        })
        .collect()
}

/// The section: the run, its gauges (largest elevation above the still water, when),
/// the run-up table by sector, the gauge plot and the maps.
pub fn section(dir: &Path) -> Result<String, CliError> {
    use super::plot::{draw, Mark, Panel, Series};
    let job = conical_island_run(dir, PlanarCase::ConicalIsland.default_counts());
    let graded = conical_island_graded_run(dir)?;
    let mut outs = run_all(&[job, graded])?;
    let graded_out = outs.remove(1);
    let out = outs.remove(0);
    let s = &out.summary;
    let island = PlanarCase::conical_island::<f64>();
    let still = island.depth;
    let mut md = String::from("### The conical island: Briggs et al.'s run-up, case B\n\n");
    md.push_str(&format!(
        "`conical-island` (also `data/cases/conical-island.toml`, whose wave maker reads `conical-island/wave.csv`: the same bits): the basin [0, 25.92] × [0, 27.6] m at still depth 0.32 m, the cone of Briggs, Synolakis, Harkins & Green (Pure Appl. Geophys. 144, 1995: toe radius 3.6 m, crest radius 1.1 m, height 0.625 m, centre (12.96, 13.80)), walls at y = 0 and 27.6 m, x = 25.92 m transmissive. The wave comes in through x = 0 as a level time series (`Boundary::Level`, sampled every 0.02 s): the solitary wave of H/d = 0.09 at the wave maker, crest at t = 2.5 s, d + A (sech²(kc (t − 2.5)) − sech²(2.5 kc)). `sph-hr2`, SSP-RK2, kernel weights, ℓ = 1.3 Δx, {} × {} particles (Δx ≈ 0.2 m), t = 20 s: {} steps, {:.1} s, h ≥ 0 at every step; mass change {} (the wave's own volume in and out of the open side).\n\n",
        s.lattice_counts[0],
        s.lattice_counts[1],
        s.figures.steps,
        s.figures.wall_seconds,
        sci(s.figures.relative_mass_change)
    ));
    let readings = gauge_readings(&out, |r| r[5].parse::<f64>().unwrap_or(f64::NAN) - still);
    let mut rows = Vec::new();
    let mut series = Vec::new();
    for ((name, readings), g) in readings.iter().zip(&s.gauges) {
        let (t_max, high) = largest(readings);
        let (t_min, low) = largest(&readings.iter().map(|&(t, v)| (t, -v)).collect::<Vec<_>>());
        rows.push(vec![
            name.clone(),
            format!("({}, {})", g.position[0], g.position[1]),
            format!(
                "({:.3}, {:.3})",
                g.particle_position[0], g.particle_position[1]
            ),
            format!("{high:.4}"),
            format!("{t_max:.2}"),
            format!("{:.4}", -low),
            format!("{t_min:.2}"),
        ]);
        let (t, eta): (Vec<f64>, Vec<f64>) = readings.iter().copied().unzip();
        series.push(Series::new(name.clone(), &t, &eta, Mark::Line));
    }
    md.push_str(&format!(
        "Gauges (the nearest particle, every step; η = H − {still} m; `runs/.../gauges.csv`):\n\n"
    ));
    md.push_str(&table(
        &[
            "gauge",
            "at",
            "particle",
            "largest η (m)",
            "at t (s)",
            "lowest η (m)",
            "at t (s)",
        ],
        &rows,
    ));
    draw(
        &dir.join("conical_island_gauges"),
        &[Panel {
            title: "conical island, case B: η = H − d at Briggs et al.'s gauges".to_owned(),
            x_label: "t (s)".to_owned(),
            y_label: "η (m)".to_owned(),
            log_x: false,
            log_y: false,
            series,
        }],
    )?;
    let runup = runup_by_sector(&out);
    md.push_str(&format!("\nRun-up around the cone: per sector of θ (0° facing the wave maker, counted towards +y; 180° the lee), the highest ground the water reached (largest depth ≥ {WET_DEPTH} m) and the lowest it never reached, in metres above the still water: the run-up lies between (one lattice spacing rises 0.05 m on the 1 : 4 slope).\n\n"));
    let rows: Vec<Vec<String>> = (runup.iter())
        .map(|[from, to, reached, dry]| {
            vec![
                format!("{from:.1}–{to:.1}°"),
                format!("{reached:.3}"),
                format!("{dry:.3}"),
            ]
        })
        .collect();
    md.push_str(&table(&["θ", "reached (m)", "not reached (m)"], &rows));
    crate::outcome::draw_maxima_maps(&out, dir, "conical_island_")?;
    draw_runup_map(&out, dir)?;
    md.push_str("\nMaps: `conical_island_runup.png` (the largest water level above the still water, max(h + Z) − d, at the particles the water reached around the cone; blank where it never came), `conical_island_max_depth.png`, `conical_island_arrival_time.png`; gauges: `conical_island_gauges.png`/`.svg`. The same run: `wbsph run data/cases/conical-island.toml`.\n\n");

    let g = &graded_out.summary;
    md.push_str(&format!(
        "The graded run (`data/cases/conical-island-graded.toml`, `runs/conical-island-graded/`): the rule `{}` (0.2 m in the basin, 0.05 m where the still water is shallower than 0.12 m or the ground rises up to 0.12 m above it), {} particles, Voronoi volumes, ℓ_i = 1.3 s_i, corrected weights, `sph-hr2`, SSP-RK2, the measured incident wave H/d = 0.096 at the wave maker: {} steps, {:.1} s on {} threads ({:.1} s in the steps).\n\n",
        super::laboratory::GRADED_RULE,
        g.particles,
        g.figures.steps,
        g.figures.wall_seconds,
        g.figures.threads,
        g.figures.loop_seconds,
    ));
    let lattice_label = format!(
        "{} × {} lattice, H/d = 0.09",
        s.lattice_counts[0], s.lattice_counts[1]
    );
    md.push_str(&super::laboratory::section(
        dir,
        &[
            (lattice_label, &out),
            ("graded, H/d = 0.096".to_owned(), &graded_out),
        ],
    )?);
    Ok(md)
}

/// The map of the largest level above the still water around the cone (blank where dry
/// throughout), into `dir/conical_island_runup.png`.
fn draw_runup_map(out: &PlanarOutcome, dir: &Path) -> Result<(), CliError> {
    use super::map::{draw_maps, MapPanel};
    let Some(maxima) = &out.maxima else {
        return Ok(());
    };
    let island = PlanarCase::conical_island::<f64>();
    let reach = island.toe_radius + 1.0;
    let [cx, cy] = island.centre;
    let z = out.header.iter().position(|h| *h == "z").unwrap_or(2);
    let value = |text: &str| text.parse::<f64>().unwrap_or(f64::NAN);
    let points = (out.fields.iter().zip(&out.rows).zip(&maxima.depth))
        .filter(|((f, _), _)| (f[0] - cx).abs() <= reach && (f[1] - cy).abs() <= reach)
        .map(|((f, row), depth)| {
            let depth = value(depth);
            let level = if depth >= WET_DEPTH {
                depth + value(&row[z]) - island.depth
            } else {
                f64::NAN
            };
            [f[0], f[1], level]
        })
        .collect();
    let panel = MapPanel {
        title: "largest level above still water around the cone (m)".to_owned(),
        points,
    };
    draw_maps(
        &dir.join("conical_island_runup"),
        &[panel],
        ([cx - reach, cy - reach], [cx + reach, cy + reach]),
        crate::outcome::map_cell(out),
        false,
    )?;
    Ok(())
}
