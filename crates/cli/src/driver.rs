//! The time loop of a run with its side outputs: snapshots, the diagnostics time series,
//! checkpoints (every digit of the run's precision, so a resumed run continues bit for bit),
//! a progress bar, and a clean stop on Ctrl-C.

use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use wbsph::real::Real;
use wbsph::sph::{Line, SpatialOperator};
use wbsph::swe::Simulation;

/// Set by the Ctrl-C handler; the loop then writes a checkpoint and stops.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The header of `series.csv`.
pub const SERIES_HEADER: [&str; 6] = [
    "t",
    "dt",
    "mass",
    "momentum",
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
}

/// The state of a run at a checkpoint, as decimal text at the run's precision.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SavedState {
    /// Time reached.
    pub time: String,
    /// Steps taken.
    pub steps: u64,
    /// Depths at the real particles.
    pub h: Vec<String>,
    /// Discharges at the real particles.
    pub q: Vec<String>,
    /// H_i(0), for the free-surface deviation.
    pub initial_free_surface: Vec<String>,
    /// Σ ω h at t = 0.
    pub mass_initial: String,
    /// Σ ω q at t = 0.
    pub momentum_initial: String,
    /// Rows of the time series so far.
    pub series: Vec<Vec<String>>,
    /// Snapshots written so far.
    pub snapshots: Vec<(u64, String)>,
}

/// What the loop did.
#[derive(Debug, Clone, Default)]
pub struct DriveReport {
    /// Snapshots written (index, time).
    pub snapshots: Vec<(u64, String)>,
    /// Rows of the series.
    pub series: Vec<Vec<String>>,
    /// Seconds spent in the time steps alone (no side outputs, progress bar or checks).
    pub step_seconds: f64,
}

fn state_of<T: Real, O: SpatialOperator<T, Geometry = Line>>(
    sim: &Simulation<T, O>,
    mass0: &str,
    momentum0: &str,
    report: &DriveReport,
) -> SavedState {
    let text = |v: &[T]| v.iter().map(|x| x.to_string()).collect();
    SavedState {
        time: sim.time().to_string(),
        steps: sim.steps(),
        h: text(sim.depth()),
        q: text(sim.discharge()[0]),
        initial_free_surface: text(sim.initial_free_surface()),
        mass_initial: mass0.to_owned(),
        momentum_initial: momentum0.to_owned(),
        series: report.series.clone(),
        snapshots: report.snapshots.clone(),
    }
}

/// Rows x, z, h, u, q, H of the current state, every digit.
pub fn state_rows<T: Real, O: SpatialOperator<T, Geometry = Line>>(
    sim: &Simulation<T, O>,
) -> Vec<Vec<String>> {
    let model = sim.model();
    let (x, z) = (model.positions(), model.bottom());
    let [u] = sim.velocity();
    (0..x.len())
        .map(|i| {
            let (h, q) = (&sim.depth()[i], &sim.discharge()[0][i]);
            vec![
                x[i].to_string(),
                z[i].to_string(),
                h.to_string(),
                u[i].to_string(),
                q.to_string(),
                (h.clone() + &z[i]).to_string(),
            ]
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
            Ok(v) if v > T::zero() => Ok(Some(v)),
            _ => Err(CliError::option(
                option,
                t,
                "must be a positive decimal number",
            )),
        },
    }
}

/// Runs `sim` to `t_end` (or to a steady state within `steady_tolerance`), with the side
/// outputs of `plan`. `checkpoint_header` is stored with each checkpoint (the run's
/// options), `previous` continues the series and snapshot list of a resumed run.
#[allow(clippy::too_many_arguments)]
pub fn drive<T: Real, O: SpatialOperator<T, Geometry = Line>>(
    sim: &mut Simulation<T, O>,
    t_end: &T,
    steady_tolerance: Option<f64>,
    plan: &OutputPlan,
    checkpoint_header: &serde_json::Value,
    mass0: &str,
    momentum0: &str,
    previous: Option<&SavedState>,
) -> Result<DriveReport, CliError> {
    let snapshot_every = parse_interval::<T>("snapshot-every", &plan.snapshot_every)?;
    let checkpoint_every = parse_interval::<T>("checkpoint-every", &plan.checkpoint_every)?;
    let dir = plan.dir.clone().unwrap_or_else(|| PathBuf::from("."));
    let mut report = DriveReport {
        snapshots: previous.map(|p| p.snapshots.clone()).unwrap_or_default(),
        series: previous.map(|p| p.series.clone()).unwrap_or_default(),
        step_seconds: 0.0,
    };
    let tolerance = steady_tolerance.map(T::from_f64_rounded);
    let bar = progress_bar(plan, sim.time().as_f64(), t_end.as_f64());
    let clock = Instant::now();
    let steps_at_start = sim.steps();
    let mut last_draw = Instant::now();
    let mut next_snapshot = next_mark(sim.time(), &snapshot_every);
    let mut next_checkpoint = next_mark(sim.time(), &checkpoint_every);
    let write_checkpoint =
        |sim: &Simulation<T, O>, report: &DriveReport| -> Result<PathBuf, CliError> {
            let state = state_of(sim, mass0, momentum0, report);
            let document =
                serde_json::json!({ "version": 1, "run": checkpoint_header, "state": state });
            let path = dir.join("checkpoint.json");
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
            if plan.dir.is_some() {
                let path = dir.join("last_good_state.csv");
                write_atomically(
                    &path,
                    &csv_bytes(&crate::run::SOLUTION_HEADER, &state_rows(sim)),
                )?;
            }
            if let Some(bar) = &bar {
                bar.abandon();
            }
            return Err(CliError::Simulation(error));
        }
        if let Some(every) = plan.series_every {
            if sim.steps() % every == 0 {
                let d = sim.diagnostics();
                let dt = sim.last_dt().to_string();
                let residual = sim.residual().1;
                report.series.push(vec![
                    sim.time().to_string(),
                    dt,
                    d.mass.to_string(),
                    d.momentum[0].to_string(),
                    d.max_abs_velocity.to_string(),
                    residual.to_string(),
                ]);
            }
        }
        if next_snapshot.as_ref() == Some(sim.time())
            || (next_snapshot.is_some() && *sim.time() == *t_end)
        {
            let index = report.snapshots.len() as u64;
            let path = dir
                .join("snapshots")
                .join(format!("snapshot_{index:04}.csv"));
            write_atomically(
                &path,
                &csv_bytes(&crate::run::SOLUTION_HEADER, &state_rows(sim)),
            )?;
            report.snapshots.push((index, sim.time().to_string()));
            let index_rows: Vec<Vec<String>> = report
                .snapshots
                .iter()
                .map(|(i, t)| vec![format!("snapshot_{i:04}.csv"), t.clone()])
                .collect();
            write_atomically(
                &dir.join("snapshots").join("index.csv"),
                &csv_bytes(&["file", "t"], &index_rows),
            )?;
            next_snapshot = next_mark(sim.time(), &snapshot_every);
        }
        if next_checkpoint
            .as_ref()
            .is_some_and(|mark| *sim.time() >= *mark)
        {
            write_checkpoint(sim, &report)?;
            next_checkpoint = next_mark(sim.time(), &checkpoint_every);
        }
        let asked = plan
            .interrupt_after_steps
            .is_some_and(|n| sim.steps() - steps_at_start >= n);
        if INTERRUPTED.load(Ordering::SeqCst) || asked {
            let path = write_checkpoint(sim, &report)?;
            if let Some(bar) = &bar {
                bar.abandon();
            }
            return Err(CliError::Interrupted {
                time: sim.time().to_string(),
                steps: sim.steps(),
                checkpoint: path,
            });
        }
        if let (Some(tol), true) = (&tolerance, sim.steps() % 200 == 0) {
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
    if plan.dir.is_some() && plan.series_every.is_some() {
        write_atomically(
            &dir.join("series.csv"),
            &csv_bytes(&SERIES_HEADER, &report.series),
        )?;
    }
    if plan.checkpoint_every.is_some() {
        write_checkpoint(sim, &report)?;
    }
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

/// Reads `DIR/checkpoint.json` of a 1D run: the run's options and its saved state.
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
