//! Figures 1 and 2 of the paper.

use super::markdown::{sci, table};
use super::paper::FIG1_MAX_U;
use super::plot::{draw, Mark, Panel, Series};
use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use crate::precision::Precision;
use crate::simulate::{simulate, Outcome, RunOptions};
use std::path::Path;
use wbsph::swe::PaperCase;

fn free_surface(o: &Outcome) -> Vec<f64> {
    o.profile
        .h
        .iter()
        .zip(&o.profile.z)
        .map(|(h, z)| h + z)
        .collect()
}

/// Figure 1: the lake at rest at t = 600 s in f64 and at 113 bits, and beside them the
/// double-word (106 bits, not in the paper).
pub fn figure1(dir: &Path) -> Result<String, CliError> {
    let jobs = [Precision::F64, Precision::Mp(113), Precision::Dd].map(|precision| RunOptions {
        precision,
        ..RunOptions::paper(PaperCase::LakeAtRest)
    });
    let runs: Vec<Outcome> = super::par_map(&jobs, simulate)
        .into_iter()
        .collect::<Result<_, _>>()?;
    let (f64_run, quad_run, dd_run) = (&runs[0], &runs[1], &runs[2]);
    let p = &f64_run.profile;
    let csv: Vec<Vec<String>> = (0..p.x.len())
        .map(|i| {
            vec![
                p.x[i].to_string(),
                p.z[i].to_string(),
                quad_run.rows.row(i)[5].to_owned(),
                p.u[i].to_string(),
                p.h_error[i].to_string(),
                quad_run.profile.u[i].to_string(),
                quad_run.profile.h_error[i].to_string(),
                dd_run.profile.u[i].to_string(),
                dd_run.profile.h_error[i].to_string(),
            ]
        })
        .collect();
    write_atomically(
        &dir.join("fig1.csv"),
        &csv_bytes(
            &[
                "x",
                "z",
                "H_mp113",
                "u_f64",
                "abs_H_minus_H0_f64",
                "u_mp113",
                "abs_H_minus_H0_mp113",
                "u_dd",
                "abs_H_minus_H0_dd",
            ],
            &csv,
        ),
    )?;
    let abs = |v: &[f64]| v.iter().map(|x| x.abs()).collect::<Vec<_>>();
    draw(
        &dir.join("fig1"),
        &[
            Panel {
                title: "Lake at rest, t = 600 s: free surface and bottom".into(),
                x_label: "x".into(),
                y_label: "elevation".into(),
                log_x: false,
                log_y: false,
                series: vec![
                    Series::new("H = h + Z", &p.x, &free_surface(f64_run), Mark::Line),
                    Series::new("Z", &p.x, &p.z, Mark::Line),
                ],
            },
            Panel {
                title: "|u| and |H − 0.5| per particle".into(),
                x_label: "x".into(),
                y_label: "error".into(),
                log_x: false,
                log_y: true,
                series: vec![
                    Series::new("|u|, f64", &p.x, &abs(&p.u), Mark::Points),
                    Series::new("|H − 0.5|, f64", &p.x, &p.h_error, Mark::Points),
                    Series::new(
                        "|u|, 113 bits",
                        &p.x,
                        &abs(&quad_run.profile.u),
                        Mark::Points,
                    ),
                    Series::new(
                        "|H − 0.5|, 113 bits",
                        &p.x,
                        &quad_run.profile.h_error,
                        Mark::Points,
                    ),
                    Series::new("|u|, dd", &p.x, &abs(&dd_run.profile.u), Mark::Points),
                ],
            },
        ],
    )?;
    // The paper's rows, then the double-word's, which it has no figure for.
    let papers = FIG1_MAX_U.map(|(bits, paper)| (bits.to_string(), sci(paper)));
    let labels = papers
        .into_iter()
        .chain([("dd (106)".to_owned(), "—".to_owned())]);
    let rows: Vec<Vec<String>> = runs
        .iter()
        .zip(labels)
        .map(|(o, (bits, paper))| {
            let s = &o.summary;
            let dev = o.profile.h_error.iter().cloned().fold(0.0, f64::max);
            vec![
                bits,
                s.figures.steps.to_string(),
                sci(s.figures.max_abs_u),
                paper,
                sci(dev),
                sci(s.figures.relative_mass_change),
                format!("{:.2}", s.figures.wall_seconds),
            ]
        })
        .collect();
    let mut md = String::from("## Figure 1: lake at rest, Z = 0.4 e^(sin x − 1), h + Z = 0.5, 200 particles, walls, t = 600 s\n\n");
    md.push_str(&table(
        &[
            "bits",
            "steps",
            "max abs u",
            "paper",
            "max abs(H − 0.5)",
            "relative mass change",
            "wall s",
        ],
        &rows,
    ));
    md.push_str("\nThe perturbations are round-off: they scale with the precision (see `precision`). Files: `fig1.csv`, `fig1.svg`/`.png`.\n");
    Ok(md)
}

/// Figure 2: G1, G2, G3 at t = 600 s (SPH), free surface and bottom with the exact solution.
pub fn figure2(dir: &Path) -> Result<String, CliError> {
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let cases = [PaperCase::G1, PaperCase::G2, PaperCase::G3];
    let jobs = cases.map(RunOptions::paper);
    let outcomes: Vec<Outcome> = super::par_map(&jobs, simulate)
        .into_iter()
        .collect::<Result<_, _>>()?;
    for (case, o) in cases.into_iter().zip(outcomes) {
        let p = &o.profile;
        let exact: Vec<f64> = p.h_exact.iter().zip(&p.z).map(|(h, z)| h + z).collect();
        let csv: Vec<Vec<String>> = (0..p.x.len())
            .map(|i| {
                vec![
                    p.x[i].to_string(),
                    p.z[i].to_string(),
                    p.h[i].to_string(),
                    p.q[i].to_string(),
                    p.h_exact[i].to_string(),
                    p.q_exact[i].to_string(),
                ]
            })
            .collect();
        write_atomically(
            &dir.join(format!("{case}.csv")),
            &csv_bytes(&["x", "z", "h", "q", "h_exact", "q_exact"], &csv),
        )?;
        panels.push(Panel {
            title: format!("{case}, t = 600 s"),
            x_label: "x".into(),
            y_label: "elevation".into(),
            log_x: false,
            log_y: false,
            series: vec![
                Series::new("H (SPH)", &p.x, &free_surface(&o), Mark::Line),
                Series::new("H exact", &p.x, &exact, Mark::Thin),
                Series::new("Z", &p.x, &p.z, Mark::Line),
            ],
        });
        let s = &o.summary;
        rows.push(vec![
            case.to_string(),
            sci(super::measured(s.depth_l1)),
            sci(super::measured(s.depth_linf)),
            sci(super::measured(s.discharge_l2)),
            sci(s.steady_residual),
        ]);
    }
    draw(&dir.join("fig2"), &panels)?;
    let mut md =
        String::from("## Figure 2: Goutal–Maurel cases at t = 600 s, SPH, 200 particles\n\n");
    md.push_str(&table(
        &[
            "case",
            "depth L1 (Σ ω abs(h − h_exact))",
            "depth L∞",
            "discharge L2",
            "steady residual max abs(dq/dt)",
        ],
        &rows,
    ));
    md.push_str("\nThe exact solutions: Bernoulli's relation at constant discharge, critical at the crest for G1 and G2, the G2 jump by Rankine–Hugoniot. Files: `g1.csv`, `g2.csv`, `g3.csv`, `fig2.svg`/`.png`.\n");
    Ok(md)
}
