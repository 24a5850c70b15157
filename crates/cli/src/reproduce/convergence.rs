//! Errors against the exact solutions for N = 50 … 3200 and the observed orders.

use super::markdown::{sci, table};
use super::plot::{draw, Mark, Panel, Series};
use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use crate::scheme::Scheme;
use crate::simulate::{simulate, RunOptions};
use std::path::Path;
use wbsph::swe::PaperCase;

/// The paper's scheme and the two finite-volume baselines.
const BASE_SCHEMES: [Scheme; 3] = [Scheme::Sph, Scheme::Hr, Scheme::Hu];

/// Particle counts of the study.
pub const COUNTS: [usize; 7] = [50, 100, 200, 400, 800, 1600, 3200];

/// The steady residual at which a G3 run counts as converged to its discrete steady state.
pub const STEADY_TOLERANCE: f64 = 1e-9;

/// Options of one run of the study: G3 starts from the exact solution and runs until it is
/// steady (the discrete steady state is what the error measures; from rest it is the same
/// state, reached much later); the dam break runs to t = 6 s from the dam.
pub fn options(case: PaperCase, scheme: Scheme, particles: usize) -> RunOptions {
    let mut o = RunOptions {
        scheme,
        particles: Some(particles),
        ..RunOptions::paper(case)
    };
    if case == PaperCase::G3 {
        o.initial_exact = true;
        o.steady_tolerance = Some(STEADY_TOLERANCE);
    }
    o
}

/// log2 of successive error ratios.
pub fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// Runs the study.
pub fn reproduce(dir: &Path) -> Result<String, CliError> {
    let mut csv = Vec::new();
    let mut md = String::from("## Convergence: depth error Σ ω_i |h_i − h_exact| against N\n\n");
    md.push_str(&format!("G3 starts from the exact steady solution and runs until max|dq/dt| ≤ {STEADY_TOLERANCE:e} (at most 600 s); the dam break (SWASHES' Stoker case) runs to t = 6 s. SPH: cubic, ℓ = Δx, HLL, CFL 0.5, Euler; HR and HU with HLL.\n\n"));
    let mut panels = Vec::new();
    let cases = [PaperCase::G3, PaperCase::DamBreak];
    let jobs: Vec<RunOptions> = cases
        .iter()
        .flat_map(|case| BASE_SCHEMES.map(|scheme| (*case, scheme)))
        .flat_map(|(case, scheme)| COUNTS.map(|n| options(case, scheme, n)))
        .collect();
    let mut outcomes = super::par_map(&jobs, simulate).into_iter();
    for case in cases {
        let mut panel = Panel {
            title: format!("{case}: depth L1 error"),
            x_label: "N".into(),
            y_label: "Σ ω abs(h − h_exact)".into(),
            log_x: true,
            log_y: true,
            series: vec![],
        };
        let mut rows = Vec::new();
        for scheme in BASE_SCHEMES {
            let mut errors = Vec::new();
            for n in COUNTS {
                let s = outcomes.next().expect("one outcome per job")?.summary;
                csv.push(vec![
                    case.to_string(),
                    scheme.to_string(),
                    n.to_string(),
                    super::measured(s.depth_l1).to_string(),
                    super::measured(s.depth_linf).to_string(),
                    super::measured(s.discharge_l2).to_string(),
                    s.figures.steps.to_string(),
                    s.figures.t_end.to_string(),
                    s.figures.wall_seconds.to_string(),
                ]);
                errors.push(super::measured(s.depth_l1));
            }
            let n: Vec<f64> = COUNTS.iter().map(|&n| n as f64).collect();
            panel.series.push(Series::new(
                scheme.to_string(),
                &n,
                &errors,
                Mark::LinePoints,
            ));
            let mut row = vec![scheme.to_string()];
            row.extend(errors.iter().map(|e| sci(*e)));
            row.extend(orders(&errors).iter().map(|o| format!("{o:.2}")));
            rows.push(row);
        }
        let mut header: Vec<String> = vec!["scheme".into()];
        header.extend(COUNTS.iter().map(|n| format!("N={n}")));
        header.extend(
            COUNTS
                .windows(2)
                .map(|w| format!("order {}→{}", w[0], w[1])),
        );
        md.push_str(&format!("### {case}\n\n"));
        md.push_str(&table(
            &header.iter().map(String::as_str).collect::<Vec<_>>(),
            &rows,
        ));
        md.push('\n');
        panels.push(panel);
    }
    write_atomically(
        &dir.join("convergence.csv"),
        &csv_bytes(
            &[
                "case",
                "scheme",
                "particles",
                "depth_l1",
                "depth_linf",
                "discharge_l2",
                "steps",
                "t_end",
                "wall_seconds",
            ],
            &csv,
        ),
    )?;
    draw(&dir.join("convergence"), &panels)?;
    md.push_str("Files: `convergence.csv`, `convergence.svg`/`.png`.\n");
    Ok(md)
}
