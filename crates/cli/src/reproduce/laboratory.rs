//! Briggs et al.'s measured records of the conical island, case B
//! (`data/reference/nthmp-bp06/`), and the figures a run is compared on: each gauge's peak
//! above its pre-wave baseline and its time (aligned on gauge 6), and the run-up by angle.

use super::runup::{cone_points, gauge_readings, largest, WET_DEPTH};
use crate::error::CliError;
use crate::outcome::PlanarOutcome;
use std::path::Path;
use wbsph::swe::PlanarCase;

/// The records' folder, from the repository root.
pub const BP06: &str = "data/reference/nthmp-bp06";

/// The gauges the case reads, as the records name them.
pub const GAUGES: [&str; 4] = ["g6", "g9", "g16", "g22"];

/// Rows of the laboratory clock before every wave: a record's baseline is their mean (the
/// first 2 s, 20–22 s; the wave reaches gauge 1 after 26 s).
const BASELINE_ROWS: usize = 50;

/// Half the width of the angular window around each measured angle (degrees).
pub const HALF_WINDOW: f64 = 5.0;

/// The measured records: each gauge's (t, η) on the laboratory clock, and the run-up (angle
/// in degrees, 0° the side towards −y, 90° the lee, 270° the face towards the wave maker;
/// run-up in metres).
#[derive(Debug, Clone)]
pub struct Measured {
    /// (name, readings) of g6, g9, g16, g22.
    pub gauges: Vec<(String, Vec<(f64, f64)>)>,
    /// (angle, run-up).
    pub runup: Vec<(f64, f64)>,
}

/// Reads `ts2b.txt` and `run2b.txt` from `dir`; errors name the file.
pub fn read_measured(dir: &Path) -> Result<Measured, CliError> {
    let read = |name: &str| {
        let path = dir.join(name);
        std::fs::read_to_string(&path)
            .map_err(|e| CliError::Case(format!("{}: cannot read: {e}", path.display())))
    };
    // Data rows are the lines whose every word is a number.
    let numbers = |text: &str, width: usize| -> Vec<Vec<f64>> {
        (text.lines())
            .filter_map(|l| {
                let row: Option<Vec<f64>> = l.split_whitespace().map(|w| w.parse().ok()).collect();
                row.filter(|r| r.len() == width)
            })
            .collect()
    };
    let series = numbers(&read("ts2b.txt")?, 9);
    let runup = numbers(&read("run2b.txt")?, 4);
    if series.len() < BASELINE_ROWS || runup.is_empty() {
        return Err(CliError::Case(format!(
            "{}: ts2b.txt has {} rows of 9 numbers and run2b.txt {} of 4",
            dir.display(),
            series.len(),
            runup.len()
        )));
    }
    // Columns: t, g1, g2, g3, g4, g6, g9, g16, g22.
    let gauges = (GAUGES.iter().enumerate())
        .map(|(k, name)| {
            let column = 5 + k;
            (
                (*name).to_owned(),
                series.iter().map(|r| (r[0], r[column])).collect(),
            )
        })
        .collect();
    Ok(Measured {
        gauges,
        runup: runup.iter().map(|r| (r[1], r[2] / 100.0)).collect(),
    })
}

/// The peak of `readings` above the mean of its first rows (the record's baseline), and
/// when: (t, height).
pub fn peak(readings: &[(f64, f64)], baseline_rows: usize) -> (f64, f64) {
    let rows = baseline_rows.min(readings.len()).max(1);
    let base = readings[..rows].iter().map(|r| r.1).sum::<f64>() / rows as f64;
    let (t, high) = largest(readings);
    (t, high - base)
}

/// A gauge's figures, computed beside measured: peak heights (m) and times (s), the times
/// on each clock shifted so that gauge 6 peaks at 0.
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeComparison {
    /// The gauge.
    pub name: String,
    /// Measured peak above the baseline.
    pub measured: f64,
    /// Computed peak above the still water.
    pub computed: f64,
    /// Measured time after gauge 6's peak.
    pub measured_time: f64,
    /// Computed time after gauge 6's peak.
    pub computed_time: f64,
}

/// The four gauges of `out` against `measured`.
pub fn compare_gauges(out: &PlanarOutcome, measured: &Measured) -> Vec<GaugeComparison> {
    let still = PlanarCase::conical_island::<f64>().depth;
    let computed = gauge_readings(out, |r| r[5].parse::<f64>().unwrap_or(f64::NAN) - still);
    let find = |set: &[(String, Vec<(f64, f64)>)], name: &str| {
        (set.iter())
            .find(|(n, _)| n == name || n.trim_start_matches('g') == name.trim_start_matches('g'))
            .map(|(_, r)| r.clone())
    };
    // The computed records start from still water: their baseline is 0 (one row).
    let computed_peak = |name: &str| find(&computed, name).map(|r| largest(&r));
    let measured_peak = |name: &str| find(&measured.gauges, name).map(|r| peak(&r, BASELINE_ROWS));
    let (Some(c6), Some(m6)) = (computed_peak("g6"), measured_peak("g6")) else {
        return Vec::new();
    };
    (GAUGES.iter())
        .filter_map(|name| {
            let (c, m) = (computed_peak(name)?, measured_peak(name)?);
            Some(GaugeComparison {
                name: (*name).to_owned(),
                measured: m.1,
                computed: c.1,
                measured_time: m.0 - m6.0,
                computed_time: c.0 - c6.0,
            })
        })
        .collect()
}

/// The computed run-up at each measured angle: the highest level reached, max over the
/// particles within ±[`HALF_WINDOW`]° of the angle and inside the cone's foot whose largest
/// depth reached [`WET_DEPTH`] of (Z + largest depth) − d; `None` where no such particle.
/// Rows: (angle, measured, computed).
pub fn compare_runup(out: &PlanarOutcome, measured: &Measured) -> Vec<(f64, f64, Option<f64>)> {
    let still = PlanarCase::conical_island::<f64>().depth;
    // (angle, level) of every wetted particle on the cone.
    let wetted: Vec<(f64, f64)> = (cone_points(out).into_iter())
        .filter(|p| p.max_depth >= WET_DEPTH)
        .map(|p| {
            // 0° towards −y, 90° towards +x (the lee), 270° towards −x (the wave maker).
            let angle = (p.dy.atan2(p.dx).to_degrees() + 90.0).rem_euclid(360.0);
            (angle, p.z + p.max_depth - still)
        })
        .collect();
    (measured.runup.iter())
        .map(|&(angle, runup)| {
            let near = |a: f64| {
                let d = (a - angle).rem_euclid(360.0);
                d.min(360.0 - d) <= HALF_WINDOW
            };
            let level = (wetted.iter())
                .filter(|(a, _)| near(*a))
                .map(|(_, l)| *l)
                .fold(None, |m: Option<f64>, l| Some(m.map_or(l, |m| m.max(l))));
            (angle, runup, level)
        })
        .collect()
}

/// The measured records' folder: `data/reference/nthmp-bp06` under the working directory
/// (the repository root, where `scripts/reproduce` runs), else under the source tree this
/// binary was built from.
pub fn records_dir() -> std::path::PathBuf {
    let here = Path::new(BP06);
    if here.is_dir() {
        here.to_path_buf()
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(BP06)
    }
}

/// The graded conical island's rule (`data/cases/conical-island-graded.toml`'s): 0.2 m in
/// the basin, 0.05 m where the still water is shallower than 0.12 m or the ground up to
/// 0.12 m above it, ratio 1.25.
pub const GRADED_RULE: &str = "coarsest=0.2,ratio=1.25;shore:0.12,0.12=0.05";

/// The section comparing `runs` (label, outcome) with the measured records: the gauges'
/// peaks and times, the run-up at every measured angle, and the plots of both beside the
/// measured (`conical_island_laboratory_gauges`, `conical_island_laboratory_runup`).
pub fn section(dir: &Path, runs: &[(String, &PlanarOutcome)]) -> Result<String, CliError> {
    use super::markdown::table;
    use super::plot::{draw, Mark, Panel, Series};
    let measured = read_measured(&records_dir())?;
    let mut md = String::from("### The conical island against the laboratory\n\n");
    md.push_str("Briggs et al.'s measured records of case B (`data/reference/nthmp-bp06/`: NTHMP benchmark problem 6, copied with their source). Peaks: the largest η at each gauge, the measured ones above each record's baseline (the mean of its first 2 s, before the wave); times after gauge 6's peak on each clock (the laboratory's clock and the run's differ by the wave maker's start). Run-up: the highest level reached, max over the particles within ±5° of each measured angle whose largest depth reached 1 mm of (Z + largest depth) − 0.32 m; angles as in `run2b.txt` (0° the side towards −y, where gauge 16 stands, 90° the lee, 270° the face towards the wave maker).\n\n");
    let gauges: Vec<Vec<GaugeComparison>> = runs
        .iter()
        .map(|(_, o)| compare_gauges(o, &measured))
        .collect();
    let runups: Vec<Vec<(f64, f64, Option<f64>)>> = runs
        .iter()
        .map(|(_, o)| compare_runup(o, &measured))
        .collect();
    let percent = |c: f64, m: f64| format!("{:+.0} %", 100.0 * (c / m - 1.0));
    let mut header = vec![
        "gauge".to_owned(),
        "measured peak (m)".to_owned(),
        "t − t₆ (s)".to_owned(),
    ];
    for (label, _) in runs {
        header.push(format!("{label}: peak (m)"));
        header.push("t − t₆ (s)".to_owned());
    }
    let mut rows = Vec::new();
    for (k, name) in GAUGES.iter().enumerate() {
        let Some(first) = gauges.first().and_then(|g| g.get(k)) else {
            continue;
        };
        let mut row = vec![
            (*name).to_owned(),
            format!("{:.4}", first.measured),
            format!("{:.2}", first.measured_time),
        ];
        for g in &gauges {
            if let Some(g) = g.get(k) {
                row.push(format!(
                    "{:.4} ({})",
                    g.computed,
                    percent(g.computed, g.measured)
                ));
                row.push(format!(
                    "{:.2} ({:+.2})",
                    g.computed_time,
                    g.computed_time - g.measured_time
                ));
            }
        }
        rows.push(row);
    }
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    md.push_str(&table(&header_refs, &rows));
    let mut header = vec!["angle".to_owned(), "measured run-up (m)".to_owned()];
    header.extend(runs.iter().map(|(label, _)| format!("{label} (m)")));
    let mut rows = Vec::new();
    for (k, &(angle, runup)) in measured.runup.iter().enumerate() {
        let mut row = vec![format!("{angle:.1}°"), format!("{runup:.4}")];
        for r in &runups {
            row.push(match r.get(k).and_then(|r| r.2) {
                Some(c) => format!("{c:.4} ({})", percent(c, runup)),
                None => "not reached".to_owned(),
            });
        }
        rows.push(row);
    }
    md.push('\n');
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    md.push_str(&table(&header_refs, &rows));
    // Plots: each gauge's records on the clock of its own gauge 6 peak, measured beside
    // computed; the run-up by angle.
    let mut panels = Vec::new();
    let m6 = (measured.gauges.iter())
        .find(|(n, _)| n == "g6")
        .map(|(_, r)| peak(r, BASELINE_ROWS).0);
    for name in GAUGES {
        let mut series = Vec::new();
        if let (Some((_, r)), Some(t6)) = (measured.gauges.iter().find(|(n, _)| n == name), m6) {
            let rows = BASELINE_ROWS.min(r.len());
            let base = r[..rows].iter().map(|v| v.1).sum::<f64>() / rows as f64;
            let (t, eta): (Vec<f64>, Vec<f64>) = (r.iter())
                .map(|&(t, v)| (t - t6, v - base))
                .filter(|(t, _)| (-5.0..=15.0).contains(t))
                .unzip();
            series.push(Series::new("measured".to_owned(), &t, &eta, Mark::Points));
        }
        for (label, out) in runs {
            let still = PlanarCase::conical_island::<f64>().depth;
            let readings = gauge_readings(out, |r| r[5].parse::<f64>().unwrap_or(f64::NAN) - still);
            let six = readings
                .iter()
                .find(|(n, _)| n == "g6")
                .map(|(_, r)| largest(r).0);
            if let (Some((_, r)), Some(t6)) = (readings.iter().find(|(n, _)| n == name), six) {
                let (t, eta): (Vec<f64>, Vec<f64>) = (r.iter())
                    .map(|&(t, v)| (t - t6, v))
                    .filter(|(t, _)| (-5.0..=15.0).contains(t))
                    .unzip();
                series.push(Series::new(label.clone(), &t, &eta, Mark::Line));
            }
        }
        panels.push(Panel {
            title: format!("gauge {}", name.trim_start_matches('g')),
            x_label: "t − t₆ (s)".to_owned(),
            y_label: "η (m)".to_owned(),
            log_x: false,
            log_y: false,
            series,
        });
    }
    draw(&dir.join("conical_island_laboratory_gauges"), &panels)?;
    let (angles, values): (Vec<f64>, Vec<f64>) = measured.runup.iter().copied().unzip();
    let mut series = vec![Series::new(
        "measured".to_owned(),
        &angles,
        &values,
        Mark::Points,
    )];
    for ((label, _), r) in runs.iter().zip(&runups) {
        let (a, c): (Vec<f64>, Vec<f64>) = r.iter().filter_map(|&(a, _, c)| Some((a, c?))).unzip();
        series.push(Series::new(label.clone(), &a, &c, Mark::Line));
    }
    draw(
        &dir.join("conical_island_laboratory_runup"),
        &[Panel {
            title: "run-up around the cone, case B".to_owned(),
            x_label: "angle (°; 90 the lee, 270 the front)".to_owned(),
            y_label: "run-up (m)".to_owned(),
            log_x: false,
            log_y: false,
            series,
        }],
    )?;
    md.push_str("\nPlots: `conical_island_laboratory_gauges.png`/`.svg` (η at gauges 6, 9, 16, 22, measured points beside the computed lines, on each clock's gauge-6 peak) and `conical_island_laboratory_runup.png`/`.svg` (run-up by angle).\n\n");
    Ok(md)
}
