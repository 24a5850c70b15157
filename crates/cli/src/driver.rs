//! The time loop of a run, line or plane, with its side outputs: snapshots, the diagnostics
//! time series, checkpoints (every digit of the run's precision, so a resumed run continues
//! bit for bit), a progress bar, a steady-state stop, and a clean stop on Ctrl-C. It sees
//! the simulation as a [`Stepper`](crate::stepper::Stepper): compiled once per float type,
//! whatever the scheme.

use crate::columns::{solution_rows, vtu_bytes, PLANAR_SOLUTION_HEADER, SOLUTION_HEADER};
use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use crate::stepper::{Points, Stepper};
use crate::watch::{GaugeAt, SavedMaxima, Watch, WatchPlan, GAUGES_HEADER};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use wbsph::real::Real;

/// Set by the Ctrl-C handler; the loop then writes a checkpoint and stops.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The header of `series.csv` on the line.
pub const SERIES_HEADER: [&str; 6] = [
    "t",
    "dt",
    "mass",
    "momentum",
    "max_abs_u",
    "steady_residual",
];

/// The header of `series.csv` in the plane (momentum per axis).
pub const PLANAR_SERIES_HEADER: [&str; 7] = [
    "t",
    "dt",
    "mass",
    "momentum_x",
    "momentum_y",
    "max_abs_u",
    "steady_residual",
];

/// Side outputs of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct OutputPlan {
    /// Directory for snapshots, the series and checkpoints (`None`: no side outputs).
    pub dir: Option<PathBuf>,
    /// Simulated seconds between snapshots (decimal text); steps land on the snapshot times.
    pub snapshot_every: Option<String>,
    /// Steps between rows of `series.csv`.
    pub series_every: Option<u64>,
    /// Simulated seconds between checkpoints (decimal text): one is written at the first step
    /// at or past each multiple, without shortening a step (a run with checkpoints is the run
    /// without them, bit for bit).
    pub checkpoint_every: Option<String>,
    /// Draw a progress bar (only on a terminal).
    pub progress: bool,
    /// Behave as if Ctrl-C came after this many steps (for tests of the interrupt path).
    pub interrupt_after_steps: Option<u64>,
    /// Gauges and per-particle maxima.
    #[serde(flatten)]
    pub watch: WatchPlan,
}

/// A snapshot written: its index in the series, its time (text) and its file.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// 0, 1, ... in the order written.
    pub index: u64,
    /// The time, at the run's precision (the plane's list keeps it in f64).
    pub time: String,
    /// The file name, relative to the run's directory.
    pub file: String,
}

/// The state of a run at a checkpoint, as decimal text at the run's precision. Stored as
/// the line's or the plane's form ([`LineSaved`], [`PlanarSaved`]) by its number of axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "SavedForm", into = "SavedForm")]
pub struct SavedState {
    /// Time reached.
    pub time: String,
    /// Steps taken.
    pub steps: u64,
    /// Depths at the real particles.
    pub h: Vec<String>,
    /// Discharges at the real particles, one vector per axis.
    pub q: Vec<Vec<String>>,
    /// H_i(0), for the free-surface deviation.
    pub initial_free_surface: Vec<String>,
    /// Σ ω h at t = 0.
    pub mass_initial: String,
    /// Σ ω q at t = 0, per axis.
    pub momentum_initial: Vec<String>,
    /// Rows of the time series so far.
    pub series: Vec<Vec<String>>,
    /// Snapshots written so far.
    pub snapshots: Vec<Snapshot>,
    /// Rows of `gauges.csv` so far.
    pub gauges: Vec<Vec<String>>,
    /// The per-particle maxima so far, if asked for.
    pub maxima: Option<SavedMaxima>,
}

/// A line run's checkpoint state, as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LineSaved {
    time: String,
    steps: u64,
    h: Vec<String>,
    q: Vec<String>,
    initial_free_surface: Vec<String>,
    mass_initial: String,
    momentum_initial: String,
    series: Vec<Vec<String>>,
    /// (index, time).
    snapshots: Vec<(u64, String)>,
    /// Rows of `gauges.csv` so far (none before gauges existed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    gauges: Vec<Vec<String>>,
    /// The per-particle maxima so far, if asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    maxima: Option<SavedMaxima>,
}

/// A planar run's checkpoint state, as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanarSaved {
    time: String,
    steps: u64,
    h: Vec<String>,
    qx: Vec<String>,
    qy: Vec<String>,
    initial_free_surface: Vec<String>,
    mass_initial: String,
    momentum_initial: [String; 2],
    /// (t, file).
    snapshots: Vec<(f64, String)>,
    /// The time series (checkpoints from before the planar series have none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    series: Vec<Vec<String>>,
    /// Rows of `gauges.csv` so far (none before gauges existed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    gauges: Vec<Vec<String>>,
    /// The per-particle maxima so far, if asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    maxima: Option<SavedMaxima>,
}

/// The stored forms of [`SavedState`]: the plane's has `qx`, `qy`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum SavedForm {
    Plane(PlanarSaved),
    Line(LineSaved),
}

impl From<SavedForm> for SavedState {
    fn from(form: SavedForm) -> Self {
        match form {
            SavedForm::Line(s) => SavedState {
                time: s.time,
                steps: s.steps,
                h: s.h,
                q: vec![s.q],
                initial_free_surface: s.initial_free_surface,
                mass_initial: s.mass_initial,
                momentum_initial: vec![s.momentum_initial],
                series: s.series,
                snapshots: (s.snapshots.into_iter())
                    .map(|(index, time)| Snapshot {
                        index,
                        file: line_snapshot_file(index),
                        time,
                    })
                    .collect(),
                gauges: s.gauges,
                maxima: s.maxima,
            },
            SavedForm::Plane(s) => SavedState {
                time: s.time,
                steps: s.steps,
                h: s.h,
                q: vec![s.qx, s.qy],
                initial_free_surface: s.initial_free_surface,
                mass_initial: s.mass_initial,
                momentum_initial: s.momentum_initial.to_vec(),
                series: s.series,
                snapshots: (s.snapshots.into_iter().enumerate())
                    .map(|(k, (time, file))| Snapshot {
                        index: k as u64,
                        time: time.to_string(),
                        file,
                    })
                    .collect(),
                gauges: s.gauges,
                maxima: s.maxima,
            },
        }
    }
}

impl From<SavedState> for SavedForm {
    fn from(s: SavedState) -> Self {
        let mut q = s.q.into_iter();
        let first = q.next().unwrap_or_default();
        match q.next() {
            None => SavedForm::Line(LineSaved {
                time: s.time,
                steps: s.steps,
                h: s.h,
                q: first,
                initial_free_surface: s.initial_free_surface,
                mass_initial: s.mass_initial,
                momentum_initial: s.momentum_initial.into_iter().next().unwrap_or_default(),
                series: s.series,
                snapshots: s.snapshots.into_iter().map(|s| (s.index, s.time)).collect(),
                gauges: s.gauges,
                maxima: s.maxima,
            }),
            Some(second) => {
                let mut m = s.momentum_initial.into_iter();
                SavedForm::Plane(PlanarSaved {
                    time: s.time,
                    steps: s.steps,
                    h: s.h,
                    qx: first,
                    qy: second,
                    initial_free_surface: s.initial_free_surface,
                    mass_initial: s.mass_initial,
                    momentum_initial: [m.next().unwrap_or_default(), m.next().unwrap_or_default()],
                    snapshots: (s.snapshots.into_iter())
                        .map(|s| (s.time.parse().unwrap_or(f64::NAN), s.file))
                        .collect(),
                    series: s.series,
                    gauges: s.gauges,
                    maxima: s.maxima,
                })
            }
        }
    }
}

/// A line snapshot's file, under `snapshots/`.
fn line_snapshot_file(index: u64) -> String {
    format!("snapshots/snapshot_{index:04}.csv")
}

/// What the loop did.
#[derive(Debug, Clone, Default)]
pub struct DriveReport {
    /// Snapshots written.
    pub snapshots: Vec<Snapshot>,
    /// Rows of the series.
    pub series: Vec<Vec<String>>,
    /// Seconds spent in the time steps alone (no side outputs, progress bar or checks).
    pub step_seconds: f64,
    /// In the plane: (t, (x, y, H − H(0), |u|) per particle) at every snapshot, for maps.
    pub snapshot_fields: Vec<(f64, Vec<[f64; 4]>)>,
    /// Where the gauges read.
    pub gauges: Vec<GaugeAt>,
    /// Rows of `gauges.csv`.
    pub gauge_rows: Vec<Vec<String>>,
    /// The per-particle maxima at the end, if asked for.
    pub maxima: Option<SavedMaxima>,
}

/// Mass and momentum at t = 0, as text (a resumed run's are the original run's).
#[derive(Debug, Clone)]
pub struct Start {
    /// Σ ω h(0).
    pub mass: String,
    /// Σ ω q(0), per axis.
    pub momentum: Vec<String>,
}

fn state_of<T: Real>(
    sim: &dyn Stepper<T>,
    start: &Start,
    report: &DriveReport,
    watch: &Watch<T>,
) -> SavedState {
    let text = |v: &[T]| v.iter().map(|x| x.to_string()).collect();
    let state = sim.state();
    SavedState {
        time: sim.time().to_string(),
        steps: sim.steps(),
        h: text(state.depth),
        q: state.discharge.iter().map(|q| text(q)).collect(),
        initial_free_surface: text(state.initial_free_surface),
        mass_initial: start.mass.clone(),
        momentum_initial: start.momentum.clone(),
        series: report.series.clone(),
        snapshots: report.snapshots.clone(),
        gauges: watch.rows().to_vec(),
        maxima: watch.saved_maxima(),
    }
}

/// (x, y, H − H(0), |u|) per real particle of a planar run, in f64 (empty on the line).
pub fn planar_fields<T: Real>(sim: &dyn Stepper<T>) -> Vec<[f64; 4]> {
    let state = sim.state();
    let Points::Plane(points) = state.points else {
        return Vec::new();
    };
    let velocity = sim.velocity();
    (0..points.len())
        .map(|i| {
            let p = &points[i];
            let dev = state.depth[i].clone() + &state.bottom[i] - &state.initial_free_surface[i];
            let speed = (velocity[0][i].square() + velocity[1][i].square()).sqrt();
            [p.x.as_f64(), p.y.as_f64(), dev.as_f64(), speed.as_f64()]
        })
        .collect()
}

/// The next multiple of `every` after `time` (None without an interval).
pub(crate) fn next_mark<T: Real>(time: &T, every: &Option<T>) -> Option<T> {
    let every = every.as_ref()?;
    let mut k = (time.as_f64() / every.as_f64()).floor().max(0.0) as i64;
    loop {
        let mark = every.clone() * T::from_int(k);
        if mark > *time {
            return Some(mark);
        }
        k += 1;
    }
}

pub(crate) fn parse_interval<T: Real>(
    option: &'static str,
    text: &Option<String>,
) -> Result<Option<T>, CliError> {
    match text {
        None => Ok(None),
        Some(t) => match T::parse_decimal(t) {
            Ok(v) if v.is_finite() && v > T::zero() => Ok(Some(v)),
            _ => Err(CliError::option(
                option,
                t,
                "must be a positive decimal number",
            )),
        },
    }
}

/// How snapshots are written: on the line a CSV each under `snapshots/` with an index; in
/// the plane a VTU each beside the solution, the initial state included, and a PVD series.
struct Snapshots<'a> {
    dir: &'a Path,
    planar: bool,
}

impl Snapshots<'_> {
    fn write<T: Real>(
        &self,
        sim: &dyn Stepper<T>,
        report: &mut DriveReport,
    ) -> Result<(), CliError> {
        if !crate::processes::writes() {
            // Process 0 writes a shared run's outputs.
            return Ok(());
        }
        let index = report.snapshots.len() as u64;
        let rows = solution_rows(sim);
        let file = if self.planar {
            let file = format!("snapshot-{index:05}.vtu");
            let state = sim.state();
            let lengths: Option<Vec<String>> =
                (state.smoothing_lengths).map(|l| l.iter().map(|v| v.to_string()).collect());
            let bytes = vtu_bytes(&rows, sim.dry_states(), lengths.as_deref());
            write_atomically(&self.dir.join(&file), &bytes)?;
            report
                .snapshot_fields
                .push((sim.time().as_f64(), planar_fields(sim)));
            file
        } else {
            let file = line_snapshot_file(index);
            write_atomically(&self.dir.join(&file), &csv_bytes(&SOLUTION_HEADER, &rows))?;
            file
        };
        let time = if self.planar {
            sim.time().as_f64().to_string()
        } else {
            sim.time().to_string()
        };
        report.snapshots.push(Snapshot { index, time, file });
        if !self.planar {
            let index_rows: Vec<Vec<String>> = (report.snapshots.iter())
                .map(|s| vec![format!("snapshot_{:04}.csv", s.index), s.time.clone()])
                .collect();
            write_atomically(
                &self.dir.join("snapshots").join("index.csv"),
                &csv_bytes(&["file", "t"], &index_rows),
            )?;
        }
        Ok(())
    }

    /// The PVD series of the planar snapshots.
    fn finish(&self, report: &DriveReport) -> Result<(), CliError> {
        if !self.planar || report.snapshots.is_empty() || !crate::processes::writes() {
            return Ok(());
        }
        let mut pvd = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
        for s in &report.snapshots {
            pvd.push_str(&format!(
                "<DataSet timestep=\"{}\" file=\"{}\"/>\n",
                s.time, s.file
            ));
        }
        pvd.push_str("</Collection>\n</VTKFile>\n");
        write_atomically(&self.dir.join("snapshots.pvd"), pvd.as_bytes())
    }
}

/// Runs `sim` to `t_end` (or to a steady state within `steady_tolerance`), with the side
/// outputs of `plan`. `run` is stored with each checkpoint (the run's options), `start`
/// holds the initial mass and momentum, `previous` continues the series and snapshot list of
/// a resumed run.
pub fn drive<T: Real>(
    sim: &mut dyn Stepper<T>,
    t_end: &T,
    steady_tolerance: Option<f64>,
    plan: &OutputPlan,
    run: &serde_json::Value,
    start: &Start,
    previous: Option<&SavedState>,
) -> Result<DriveReport, CliError> {
    let snapshot_every = parse_interval::<T>("snapshot-every", &plan.snapshot_every)?;
    let checkpoint_every = parse_interval::<T>("checkpoint-every", &plan.checkpoint_every)?;
    let dir = plan.dir.clone().unwrap_or_else(|| PathBuf::from("."));
    let planar = matches!(sim.state().points, Points::Plane(_));
    let snapshots = Snapshots { dir: &dir, planar };
    let mut report = DriveReport {
        snapshots: previous.map(|p| p.snapshots.clone()).unwrap_or_default(),
        series: previous.map(|p| p.series.clone()).unwrap_or_default(),
        step_seconds: 0.0,
        snapshot_fields: Vec::new(),
        gauges: Vec::new(),
        gauge_rows: Vec::new(),
        maxima: None,
    };
    // A planar series starts with the initial state.
    if planar && snapshot_every.is_some() && previous.is_none() {
        snapshots.write(sim, &mut report)?;
    }
    let mut watch = Watch::new(sim, &plan.watch, previous)?;
    let tolerance = steady_tolerance.map(T::from_f64_rounded);
    let bar = progress_bar(plan, sim.time().as_f64(), t_end.as_f64());
    let clock = Instant::now();
    let steps_at_start = sim.steps();
    let mut last_draw = Instant::now();
    let mut next_snapshot = next_mark(sim.time(), &snapshot_every);
    let mut next_checkpoint = next_mark(sim.time(), &checkpoint_every);
    let write_checkpoint = |sim: &dyn Stepper<T>,
                            report: &DriveReport,
                            watch: &Watch<T>|
     -> Result<PathBuf, CliError> {
        let state = state_of(sim, start, report, watch);
        let document = serde_json::json!({ "version": 1, "run": run, "state": state });
        let path = dir.join("checkpoint.json");
        if !crate::processes::writes() {
            return Ok(path);
        }
        write_atomically(
            &path,
            &serde_json::to_vec_pretty(&document).expect("serializable"),
        )?;
        Ok(path)
    };
    while *sim.time() < *t_end {
        // Only snapshots shorten a step (to land on their times, as documented with the
        // option); checkpoints are taken at the first step at or past their times, so that
        // turning them on never changes a bit of the trajectory.
        let mut target = t_end.clone();
        if let Some(mark) = &next_snapshot {
            if *mark < target {
                target = mark.clone();
            }
        }
        let step_clock = Instant::now();
        let stepped = sim.advance(&target);
        report.step_seconds += step_clock.elapsed().as_secs_f64();
        if let Err(error) = stepped {
            // Every process met the error (a shared run agrees on it).
            sim.gather();
            if plan.dir.is_some() {
                let path = dir.join("last_good_state.csv");
                let header: &[&str] = if planar {
                    &PLANAR_SOLUTION_HEADER
                } else {
                    &SOLUTION_HEADER
                };
                write_atomically(&path, &csv_bytes(header, &solution_rows(sim)))?;
            }
            if let Some(bar) = &bar {
                bar.abandon();
            }
            return Err(CliError::Simulation(error));
        }
        let series_due = plan
            .series_every
            .is_some_and(|every| sim.steps() % every == 0);
        let snapshot_due = next_snapshot.as_ref() == Some(sim.time())
            || (next_snapshot.is_some() && *sim.time() == *t_end);
        let checkpoint_due = (next_checkpoint.as_ref()).is_some_and(|mark| *sim.time() >= *mark);
        let asked = plan
            .interrupt_after_steps
            .is_some_and(|n| sim.steps() - steps_at_start >= n);
        // One decision for all processes of a shared run (a signal reaches each at its own
        // step).
        let stop = sim.any(INTERRUPTED.load(Ordering::SeqCst) || asked);
        let steady_due = tolerance.is_some() && sim.steps() % 200 == 0;
        if !watch.is_idle() || series_due || snapshot_due || checkpoint_due || stop || steady_due {
            sim.gather();
        }
        if !watch.is_idle() {
            watch.observe(sim, false);
        }
        if series_due {
            let d = sim.diagnostics();
            let mut row = vec![sim.time().to_string(), sim.last_dt().to_string()];
            row.push(d.mass.to_string());
            row.extend(d.momentum.iter().map(|m| m.to_string()));
            row.push(d.max_abs_velocity.to_string());
            row.push(sim.residual().1.to_string());
            report.series.push(row);
        }
        if snapshot_due {
            snapshots.write(sim, &mut report)?;
            next_snapshot = next_mark(sim.time(), &snapshot_every);
        }
        if checkpoint_due {
            write_checkpoint(sim, &report, &watch)?;
            next_checkpoint = next_mark(sim.time(), &checkpoint_every);
        }
        if stop {
            let path = write_checkpoint(sim, &report, &watch)?;
            if let Some(bar) = &bar {
                bar.abandon();
            }
            return Err(CliError::Interrupted {
                time: sim.time().to_string(),
                steps: sim.steps(),
                checkpoint: path,
            });
        }
        if let (Some(tol), true) = (&tolerance, steady_due) {
            if sim.residual().1 <= *tol {
                break;
            }
        }
        if let Some(bar) = &bar {
            if last_draw.elapsed() > Duration::from_millis(100) {
                last_draw = Instant::now();
                let rate =
                    (sim.steps() - steps_at_start) as f64 / clock.elapsed().as_secs_f64().max(1e-9);
                bar.set_position((sim.time().as_f64() / t_end.as_f64() * 1000.0) as u64);
                bar.set_message(format!(
                    "t = {:.4} s, {} steps, {:.0} steps/s",
                    sim.time().as_f64(),
                    sim.steps(),
                    rate
                ));
            }
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    sim.gather();
    if plan.dir.is_some() && plan.series_every.is_some() {
        let header: &[&str] = if planar {
            &PLANAR_SERIES_HEADER
        } else {
            &SERIES_HEADER
        };
        write_atomically(&dir.join("series.csv"), &csv_bytes(header, &report.series))?;
    }
    watch.finish(sim);
    if plan.dir.is_some() && !watch.gauges().is_empty() {
        write_atomically(
            &dir.join("gauges.csv"),
            &csv_bytes(&GAUGES_HEADER, watch.rows()),
        )?;
    }
    if plan.checkpoint_every.is_some() {
        write_checkpoint(sim, &report, &watch)?;
    }
    snapshots.finish(&report)?;
    report.gauges = watch.gauges().to_vec();
    report.gauge_rows = watch.rows().to_vec();
    report.maxima = watch.saved_maxima();
    Ok(report)
}

fn progress_bar(plan: &OutputPlan, t0: f64, t_end: f64) -> Option<indicatif::ProgressBar> {
    if !plan.progress || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% eta {eta} {msg}")
            .expect("a valid template"),
    );
    bar.set_position((t0 / t_end * 1000.0) as u64);
    Some(bar)
}

/// Reads `DIR/checkpoint.json` as a JSON document of a known version: `{"version": 1,
/// "run": options, "state": saved state}`.
pub fn read_checkpoint_document(dir: &Path) -> Result<serde_json::Value, CliError> {
    let path = dir.join("checkpoint.json");
    let bytes = std::fs::read(&path).map_err(|e| {
        CliError::Case(format!(
            "{}: cannot read: {e}. `wbsph resume DIR` continues a run whose DIR has a checkpoint: one is written by `wbsph run ... --out DIR --checkpoint-every T`, and when a run is interrupted (Ctrl-C)",
            path.display()
        ))
    })?;
    let document: serde_json::Value = serde_json::from_slice(&bytes)
        .map_err(|e| CliError::Case(format!("{}: not a checkpoint: {e}", path.display())))?;
    if document["version"] != 1 {
        return Err(CliError::Case(format!(
            "{}: unknown checkpoint version {}",
            path.display(),
            document["version"]
        )));
    }
    Ok(document)
}

/// Reads `DIR/checkpoint.json` of a run: the run's stored options and its saved state.
pub fn read_checkpoint(dir: &Path) -> Result<(serde_json::Value, SavedState), CliError> {
    let document = read_checkpoint_document(dir)?;
    let state: SavedState = serde_json::from_value(document["state"].clone()).map_err(|e| {
        CliError::Case(format!(
            "{}: bad state: {e}",
            dir.join("checkpoint.json").display()
        ))
    })?;
    Ok((document["run"].clone(), state))
}
