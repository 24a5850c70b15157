//! `wbsph reproduce`: the paper's Table 1 and Figures 1–2, and seven studies past it (a
//! precision sweep, convergence orders, disordered particles, moving steady states, dry
//! land, the plane, dry land in the plane). Each target writes CSV data, a Markdown summary
//! and plots (SVG and PNG) into its own directory under the output directory.

mod convergence;
mod disorder;
mod figures;
mod laboratory;
mod markdown;
mod moving;
mod paper;
mod precision_sweep;
mod runup;
mod table1;
mod twod;
mod wetdry;
mod wetdry2d;

/// The plots' panels, from `wbsph-plot`.
pub use wbsph_plot::lines as plot;
/// The plots' maps, from `wbsph-plot`.
pub use wbsph_plot::maps as map;

pub use runup::{conical_island_run, conical_measured_wave_csv, conical_wave_csv, runup_by_sector};
pub use wetdry2d::{track_planar_shoreline, valley_flood, valley_grid, PlanarShoreTrack};

use crate::error::CliError;
use crate::output::write_atomically;
use core::str::FromStr;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// An error norm of a built-in case (which always has an exact solution).
pub fn measured(norm: Option<f64>) -> f64 {
    norm.unwrap_or(f64::NAN)
}

/// `f` over `items` on all cores, results in the order of `items`. The runs are
/// independent simulations (an MPFR run sets its precision on the thread that runs it), so
/// the results do not depend on the number of threads; only wall times do.
pub fn par_map<I: Sync, R: Send>(items: &[I], f: impl Fn(&I) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(items.len())
        .max(1);
    let next = AtomicUsize::new(0);
    let mut indexed: Vec<(usize, R)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= items.len() {
                            break done;
                        }
                        done.push((i, f(&items[i])));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("a reproduction run panicked"))
            .collect()
    });
    indexed.sort_by_key(|(i, _)| *i);
    indexed.into_iter().map(|(_, r)| r).collect()
}

/// How far the sweeps go: the default keeps `reproduce all` within its time budget; the long
/// sweep adds the runs that would not fit (today: `moving` at N = 3200).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Sweep {
    /// The default sweeps.
    #[default]
    Default,
    /// The default sweeps and the long runs.
    Long,
}

/// What to reproduce.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// Table 1: discharge errors of SPH, HR, HU on G1–G3.
    Table1,
    /// Figure 1: the lake at rest in f64 and at 113 bits.
    Fig1,
    /// Figure 2: G1–G3 profiles with the exact solutions.
    Fig2,
    /// max|u| of the lake at rest against the precision, 24 to 1024 bits.
    Precision,
    /// Errors against exact solutions for N = 50 … 3200, observed orders.
    Convergence,
    /// The lake at rest and G3 on jittered particles, paper's against corrected weights.
    Disorder,
    /// G1 and G3 discharge errors against N for sph, sph-hu, sph-fwb and HR.
    Moving,
    /// Dry land: the emerged-bump lake, Ritter, Stoker, Thacker, for hr and sph-hr.
    WetDry,
    /// The plane: the lake at rest on lattices and jittered clouds, LeVeque's perturbed lake.
    TwoD,
    /// Dry land in the plane: the lake at rest with islands on `sph-hr`.
    WetDry2d,
    /// Everything above.
    All,
}

impl Target {
    const EACH: [Target; 10] = [
        Target::Table1,
        Target::Fig1,
        Target::Fig2,
        Target::Precision,
        Target::Convergence,
        Target::Disorder,
        Target::Moving,
        Target::WetDry,
        Target::TwoD,
        Target::WetDry2d,
    ];

    fn name(&self) -> &'static str {
        match self {
            Target::Table1 => "table1",
            Target::Fig1 => "fig1",
            Target::Fig2 => "fig2",
            Target::Precision => "precision",
            Target::Convergence => "convergence",
            Target::Disorder => "disorder",
            Target::Moving => "moving",
            Target::WetDry => "wetdry",
            Target::TwoD => "twod",
            Target::WetDry2d => "wetdry2d",
            Target::All => "all",
        }
    }
}

impl FromStr for Target {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        Target::EACH
            .into_iter()
            .chain([Target::All])
            .find(|t| t.name() == text)
            .ok_or_else(|| format!("unknown target `{text}` (expected one of: table1, fig1, fig2, precision, convergence, disorder, moving, wetdry, twod, all)"))
    }
}

/// Runs one target into `out/<target>/` and returns its Markdown summary.
fn run_one(target: Target, out: &Path, sweep: Sweep) -> Result<String, CliError> {
    let dir = out.join(target.name());
    let clock = Instant::now();
    let markdown = match target {
        Target::Table1 => table1::reproduce(&dir)?,
        Target::Fig1 => figures::figure1(&dir)?,
        Target::Fig2 => figures::figure2(&dir)?,
        Target::Precision => precision_sweep::reproduce(&dir)?,
        Target::Convergence => convergence::reproduce(&dir)?,
        Target::Disorder => disorder::reproduce(&dir)?,
        Target::Moving => moving::reproduce(&dir, sweep)?,
        Target::WetDry => wetdry::reproduce(&dir)?,
        Target::TwoD => twod::reproduce(&dir)?,
        Target::WetDry2d => wetdry2d::reproduce(&dir, sweep)?,
        Target::All => unreachable!("expanded by the caller"),
    };
    let markdown = format!(
        "{markdown}\n_`wbsph reproduce {}` took {:.1} s._\n",
        target.name(),
        clock.elapsed().as_secs_f64()
    );
    write_atomically(&dir.join("summary.md"), markdown.as_bytes())?;
    println!("{}: wrote {}", target.name(), dir.display());
    Ok(markdown)
}

/// Runs `target` into `out` with the sweeps `sweep`; `all` also writes `out/README.md`, the
/// summaries in one page.
pub fn reproduce(target: Target, out: &Path, sweep: Sweep) -> Result<(), CliError> {
    if target != Target::All {
        return run_one(target, out, sweep).map(|_| ());
    }
    let clock = Instant::now();
    let command = match sweep {
        Sweep::Default => "reproduce all",
        Sweep::Long => "reproduce all --long",
    };
    let mut page = format!("# wbsph: the paper reproduced\n\nMade by `cargo run --release --bin wbsph -- {command}`.\n");
    for t in Target::EACH {
        page.push('\n');
        page.push_str(&run_one(t, out, sweep)?);
    }
    page.push_str(&format!(
        "\n_All targets took {:.1} s of wall time._\n",
        clock.elapsed().as_secs_f64()
    ));
    write_atomically(&out.join("README.md"), page.as_bytes())?;
    println!("all: wrote {}", out.join("README.md").display());
    Ok(())
}
