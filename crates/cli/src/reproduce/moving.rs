//! `reproduce moving`: G1 and G3 discharge errors against N for the paper's scheme, sph-hu,
//! sph-fwb and HR (BEYOND.md §B): only sph-fwb reaches round-off at every N.

use super::markdown::{sci, table};
use super::plot::{draw, Mark, Panel, Series};
use super::Sweep;
use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use crate::scheme::Scheme;
use crate::simulate::{simulate, RunOptions};
use std::path::Path;
use wbsph::swe::PaperCase;

/// The schemes compared.
const SCHEMES: [Scheme; 4] = [Scheme::Sph, Scheme::SphHu, Scheme::SphFwb, Scheme::Hr];

/// Particle counts (cells for HR); the last one only in the long sweep.
const COUNTS: [usize; 7] = [50, 100, 200, 400, 800, 1600, 3200];

/// Runs the study: the paper's setting (from rest, HLL, cubic, ℓ = Δx, CFL 0.5, Euler,
/// t = 600 s) at every N up to 1600, and 3200 too in the long sweep. The N = 3200 runs are
/// three quarters of the study's time (about 15 of 20 minutes on a loaded 2-core machine),
/// which would put `reproduce all` over its budget.
pub fn reproduce(dir: &Path, sweep: Sweep) -> Result<String, CliError> {
    let counts = match sweep {
        Sweep::Default => &COUNTS[..COUNTS.len() - 1],
        Sweep::Long => &COUNTS[..],
    };
    let cases = [PaperCase::G1, PaperCase::G3];
    let mut keys = Vec::new();
    for case in cases {
        for scheme in SCHEMES {
            for &n in counts {
                keys.push((case, scheme, n));
            }
        }
    }
    // The largest runs first, so that the two cores finish together.
    let mut order: Vec<usize> = (0..keys.len()).collect();
    order.sort_by_key(|&k| std::cmp::Reverse(keys[k].2));
    let jobs: Vec<RunOptions> = order
        .iter()
        .map(|&k| {
            let (case, scheme, n) = keys[k];
            RunOptions {
                scheme,
                particles: Some(n),
                ..RunOptions::paper(case)
            }
        })
        .collect();
    let mut results = vec![None; keys.len()];
    for (k, outcome) in order.iter().zip(super::par_map(&jobs, simulate)) {
        results[*k] = Some(outcome?.summary);
    }
    let mut csv = Vec::new();
    let mut panels = Vec::new();
    let mut md = String::from("## Moving steady states: discharge error against N\n\n");
    md.push_str("G1 (transcritical) and G3 (subcritical) from rest to t = 600 s, HLL, cubic spline, ℓ = Δx, CFL 0.5, explicit Euler; HR on N cells with HLL. L2 = √(Σ_i (q_i − q_exact)²), as Table 1's. Expected (BEYOND.md §B): sph-fwb at round-off for every N, the others first order.\n\n");
    let mut results = results.into_iter();
    for case in cases {
        let mut panel = Panel {
            title: format!("{case}: discharge L2 error at t = 600 s"),
            x_label: "N".into(),
            y_label: "√Σ(q − q_exact)²".into(),
            log_x: true,
            log_y: true,
            series: vec![],
        };
        let mut rows = Vec::new();
        for scheme in SCHEMES {
            let mut errors = Vec::new();
            let mut row = vec![scheme.to_string()];
            for &n in counts {
                let s = results.next().flatten().expect("one summary per run");
                let l2 = super::measured(s.discharge_l2);
                csv.push(vec![
                    case.to_string(),
                    scheme.to_string(),
                    n.to_string(),
                    l2.to_string(),
                    super::measured(s.discharge_linf).to_string(),
                    super::measured(s.depth_linf).to_string(),
                    s.steady_residual.to_string(),
                    s.figures.steps.to_string(),
                    s.figures.wall_seconds.to_string(),
                ]);
                row.push(sci(l2));
                errors.push(l2);
            }
            let n: Vec<f64> = counts.iter().map(|&n| n as f64).collect();
            panel.series.push(Series::new(
                scheme.to_string(),
                &n,
                &errors,
                Mark::LinePoints,
            ));
            rows.push(row);
        }
        let mut header: Vec<String> = vec!["scheme".into()];
        header.extend(counts.iter().map(|n| format!("N={n}")));
        md.push_str(&format!("### {case}\n\n"));
        md.push_str(&table(
            &header.iter().map(String::as_str).collect::<Vec<_>>(),
            &rows,
        ));
        md.push('\n');
        panels.push(panel);
    }
    write_atomically(
        &dir.join("moving.csv"),
        &csv_bytes(
            &[
                "case",
                "scheme",
                "particles",
                "discharge_l2",
                "discharge_linf",
                "depth_linf",
                "steady_residual",
                "steps",
                "wall_seconds",
            ],
            &csv,
        ),
    )?;
    draw(&dir.join("moving"), &panels)?;
    md.push_str("sph-fwb's round-off floor grows with N: more particles and more steps, each adding a few ε. Where a G1 sph-fwb value stands well above its neighbours the run is still relaxing at t = 600 s (transcritical flow relaxes slowly near the crest; e.g. N = 50: 6.4e-9 at 600 s, 2.7e-9 at 1200 s, `wbsph run g1 --scheme sph-fwb --particles 50 --t-end 1200`): `moving.csv` has each run's steady residual. Files: `moving.csv`, `moving.svg`/`.png`.\n");
    if sweep == Sweep::Default {
        md.push_str("\nN = 3200 is left out of the default sweep (it is three quarters of the study's time); `wbsph reproduce moving --long` adds it.\n");
    }
    Ok(md)
}
