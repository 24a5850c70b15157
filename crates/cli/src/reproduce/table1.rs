//! Table 1: discharge errors on G1–G3 for SPH, HR and HU at 200 particles/cells, and the
//! two schemes past the paper (sph-hu, sph-fwb) in the same setting.

use super::markdown::{sci, table};
use super::paper::TABLE1;
use super::plot::{draw, Mark, Panel, Series};
use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use crate::scheme::Scheme;
use crate::simulate::{simulate, RunOptions};
use std::path::Path;
use wbsph::riemann::{FluxKind, NumericalFlux};

const SCHEMES: [Scheme; 3] = [Scheme::Hr, Scheme::Hu, Scheme::Sph];

/// The schemes past the paper (BEYOND.md), run in the same setting.
const BEYOND: [Scheme; 2] = [Scheme::SphHu, Scheme::SphFwb];

/// Clawpack's f-wave solver on G1 and G3, as BEYOND.md quotes it (q error ≈ 3e-13; not
/// run here, and no figure is given for G2).
const CLAWPACK_FWAVE: &str = "≈ 3e-13 (quoted)";

/// Runs the table, its flux alternatives for HR and HU, and the discharge-error plot.
pub fn reproduce(dir: &Path) -> Result<String, CliError> {
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    let mut panels = Vec::new();
    let mut gaps = Vec::new();
    let jobs: Vec<RunOptions> = TABLE1
        .iter()
        .flat_map(|(case, _)| {
            SCHEMES.map(|scheme| RunOptions {
                scheme,
                ..RunOptions::paper(*case)
            })
        })
        .collect();
    let beyond_jobs: Vec<RunOptions> = TABLE1
        .iter()
        .flat_map(|(case, _)| {
            BEYOND.map(|scheme| RunOptions {
                scheme,
                ..RunOptions::paper(*case)
            })
        })
        .collect();
    // The same runs in the double-word: discretization errors must not move beyond its
    // round-off.
    let dd_jobs: Vec<RunOptions> = (jobs.iter())
        .map(|job| RunOptions {
            precision: crate::precision::Precision::Dd,
            ..job.clone()
        })
        .collect();
    let mut dd_outcomes = super::par_map(&dd_jobs, simulate).into_iter();
    let mut dd_rows = Vec::new();
    let mut largest_difference = 0.0f64;
    let mut outcomes = super::par_map(&jobs, simulate).into_iter();
    let mut beyond = super::par_map(&beyond_jobs, simulate).into_iter();
    let mut beyond_rows = Vec::new();
    let mut beyond_csv = Vec::new();
    for (case, paper) in TABLE1 {
        let mut beyond_row = vec![case.to_string()];
        for scheme in BEYOND {
            let s = beyond.next().expect("one outcome per job")?.summary;
            let (l2, linf) = (
                super::measured(s.discharge_l2),
                super::measured(s.discharge_linf),
            );
            beyond_row.push(sci(l2));
            beyond_row.push(sci(linf));
            beyond_csv.push(vec![
                case.to_string(),
                scheme.to_string(),
                "hll".into(),
                l2.to_string(),
                linf.to_string(),
            ]);
        }
        beyond_row.push(match case {
            wbsph::swe::PaperCase::G2 => "—".to_owned(),
            _ => CLAWPACK_FWAVE.to_owned(),
        });
        beyond_rows.push(beyond_row);
        let mut panel = Panel {
            title: format!("{case}: q − q_exact at t = 600 s"),
            x_label: "x".into(),
            y_label: "discharge error".into(),
            log_x: false,
            log_y: false,
            series: vec![],
        };
        let mut row = vec![case.to_string()];
        for (scheme, (paper_l2, paper_linf)) in SCHEMES.into_iter().zip(paper) {
            let outcome = outcomes.next().expect("one outcome per job")?;
            let s = &outcome.summary;
            let dd = dd_outcomes.next().expect("one outcome per job")?.summary;
            let mut dd_row = vec![case.to_string(), scheme.to_string()];
            for (ours, theirs) in [
                (s.discharge_l2, dd.discharge_l2),
                (s.discharge_linf, dd.discharge_linf),
            ] {
                let (ours, theirs) = (super::measured(ours), super::measured(theirs));
                dd_row.push(sci(ours));
                dd_row.push(sci(theirs));
                let difference = (theirs - ours).abs() / ours;
                largest_difference = largest_difference.max(difference);
                dd_row.push(sci(difference));
            }
            dd_rows.push(dd_row);
            let (r2, ri) = (
                super::measured(s.discharge_l2) / paper_l2,
                super::measured(s.discharge_linf) / paper_linf,
            );
            row.push(format!(
                "{} ({:.3})",
                sci(super::measured(s.discharge_l2)),
                r2
            ));
            row.push(format!(
                "{} ({:.3})",
                sci(super::measured(s.discharge_linf)),
                ri
            ));
            csv.push(vec![
                case.to_string(),
                scheme.to_string(),
                "hll".into(),
                super::measured(s.discharge_l2).to_string(),
                super::measured(s.discharge_linf).to_string(),
                paper_l2.to_string(),
                paper_linf.to_string(),
                r2.to_string(),
                ri.to_string(),
            ]);
            for (norm, ratio) in [("L2", r2), ("L∞", ri)] {
                if (ratio - 1.0).abs() > 0.1 {
                    gaps.push((case, scheme, norm, ratio));
                }
            }
            let p = &outcome.profile;
            let error: Vec<f64> = p.q.iter().zip(&p.q_exact).map(|(q, e)| q - e).collect();
            panel
                .series
                .push(Series::new(scheme.to_string(), &p.x, &error, Mark::Line));
        }
        rows.push(row);
        panels.push(panel);
    }
    let header = [
        "case",
        "scheme",
        "flux",
        "discharge_l2",
        "discharge_linf",
        "paper_l2",
        "paper_linf",
        "ratio_l2",
        "ratio_linf",
    ];
    write_atomically(&dir.join("table1.csv"), &csv_bytes(&header, &csv))?;
    write_atomically(
        &dir.join("table1_beyond.csv"),
        &csv_bytes(
            &["case", "scheme", "flux", "discharge_l2", "discharge_linf"],
            &beyond_csv,
        ),
    )?;
    draw(&dir.join("discharge_errors"), &panels)?;

    // The paper leaves the baselines' flux open: every flux for HR and HU.
    let mut alternatives = Vec::new();
    let mut alt_csv = Vec::new();
    // (case, scheme, norm) → the flux whose ratio is closest to 1.
    type Key<'a> = (wbsph::swe::PaperCase, Scheme, &'a str);
    let mut best: Vec<(Key, (FluxKind, f64))> = Vec::new();
    let jobs: Vec<RunOptions> = TABLE1
        .iter()
        .flat_map(|(case, _)| [Scheme::Hr, Scheme::Hu].map(|scheme| (case, scheme)))
        .flat_map(|(case, scheme)| {
            FluxKind::ALL.map(|flux| RunOptions {
                scheme,
                flux,
                ..RunOptions::paper(*case)
            })
        })
        .collect();
    let mut outcomes = super::par_map(&jobs, simulate).into_iter();
    for (case, paper) in TABLE1 {
        for (k, scheme) in [Scheme::Hr, Scheme::Hu].into_iter().enumerate() {
            let (paper_l2, paper_linf) = paper[k];
            let mut row = vec![case.to_string(), scheme.to_string()];
            for flux in FluxKind::ALL {
                let s = outcomes.next().expect("one outcome per job")?.summary;
                let (r2, ri) = (
                    super::measured(s.discharge_l2) / paper_l2,
                    super::measured(s.discharge_linf) / paper_linf,
                );
                row.push(format!("{:.2} / {:.2}", r2, ri));
                alt_csv.push(vec![
                    case.to_string(),
                    scheme.to_string(),
                    flux.to_string(),
                    super::measured(s.discharge_l2).to_string(),
                    super::measured(s.discharge_linf).to_string(),
                    r2.to_string(),
                    ri.to_string(),
                ]);
                for (norm, ratio) in [("L2", r2), ("L∞", ri)] {
                    let key = (case, scheme, norm);
                    match best.iter_mut().find(|(k, _)| *k == key) {
                        Some((_, (f, r))) if (ratio - 1.0).abs() < (*r - 1.0).abs() => {
                            (*f, *r) = (flux, ratio)
                        }
                        Some(_) => {}
                        None => best.push((key, (flux, ratio))),
                    }
                }
            }
            alternatives.push(row);
        }
    }
    write_atomically(
        &dir.join("table1_fluxes.csv"),
        &csv_bytes(
            &[
                "case",
                "scheme",
                "flux",
                "discharge_l2",
                "discharge_linf",
                "ratio_l2",
                "ratio_linf",
            ],
            &alt_csv,
        ),
    )?;

    let mut md = String::from("## Table 1: discharge errors at t = 600 s, 200 particles/cells\n\n");
    md.push_str("Ours, with the ratio ours/paper in brackets. SPH: cubic spline, ℓ = Δx, HLL (Davis), CFL 0.5, explicit Euler. HR and HU: first-order finite volumes with the same HLL flux. L2 = √(Σ_i (q_i − q_exact)²) without cell width, as the paper's (see shared/paper/NOTES.md).\n\n");
    md.push_str(&table(
        &[
            "case", "HR L2", "HR L∞", "HU L2", "HU L∞", "SPH L2", "SPH L∞",
        ],
        &rows,
    ));
    md.push_str("\nThe paper's values:\n\n");
    let paper_rows: Vec<Vec<String>> = TABLE1
        .iter()
        .map(|(case, v)| {
            std::iter::once(case.to_string())
                .chain(v.iter().flat_map(|(a, b)| [sci(*a), sci(*b)]))
                .collect()
        })
        .collect();
    md.push_str(&table(
        &[
            "case", "HR L2", "HR L∞", "HU L2", "HU L∞", "SPH L2", "SPH L∞",
        ],
        &paper_rows,
    ));
    md.push_str("\n### Past the paper: sph-hu and sph-fwb in the same setting\n\n");
    md.push_str("Same particles, kernel, flux and time stepping. sph-hu: the division-free pairwise source; sph-fwb: the pairwise hydrodynamic reconstruction, exact at moving steady states (BEYOND.md). The last column is not ours: it is Clawpack's f-wave solver as BEYOND.md quotes it, for reference.\n\n");
    md.push_str(&table(
        &[
            "case",
            "sph-hu L2",
            "sph-hu L∞",
            "sph-fwb L2",
            "sph-fwb L∞",
            "Clawpack f-wave (quoted, BEYOND.md)",
        ],
        &beyond_rows,
    ));
    md.push_str("\n### In the double-word\n\n");
    md.push_str(&format!("The table's runs again at `--precision dd` (106 bits). The discretization errors agree with f64's to {}, relatively: f64's own round-off, accumulated over the runs' tens of thousands of steps to t = 600 s (ε = 2.2e-16; the double-word's is about 10¹⁶ times smaller).\n\n", sci(largest_difference)));
    md.push_str(&table(
        &[
            "case",
            "scheme",
            "L2 f64",
            "L2 dd",
            "relative difference",
            "L∞ f64",
            "L∞ dd",
            "relative difference",
        ],
        &dd_rows,
    ));
    md.push_str("\n### Gaps above 10 %\n\n");
    if gaps.is_empty() {
        md.push_str("None.\n");
    }
    for (case, scheme, norm, ratio) in &gaps {
        let mut why = Vec::new();
        if *case == wbsph::swe::PaperCase::G2 && *norm == "L∞" {
            why.push("G2's L∞ is the error of the one cell at the hydraulic jump, which depends on where the discrete jump settles within a cell".to_owned());
        }
        if let Some((_, (flux, r))) = best.iter().find(|(k, _)| *k == (*case, *scheme, *norm)) {
            if (r - 1.0).abs() <= 0.1 {
                why.push(format!("the paper does not say which flux its baselines use; with {flux} the ratio is {r:.2}"));
            } else {
                why.push(format!("no flux closes it (closest: {flux}, ratio {r:.2}), so it comes from details the paper leaves open (its HR/HU variant and boundary treatment); the largest errors sit at the ends of the bump, x = 8 and 12, where Z' jumps"));
            }
        }
        md.push_str(&format!(
            "- {case} {scheme} {norm}: ratio {ratio:.2}. {}.\n",
            capitalize(&why.join("; "))
        ));
    }
    md.push_str("\n### HR and HU with every flux (ratio ours/paper, L2 / L∞)\n\n");
    let mut header = vec!["case", "scheme"];
    header.extend(FluxKind::ALL.iter().map(|f| f.name()));
    md.push_str(&table(&header, &alternatives));
    md.push_str("\nFiles: `table1.csv`, `table1_beyond.csv`, `table1_fluxes.csv`, `discharge_errors.svg`/`.png` (q − q_exact along the channel).\n");
    Ok(md)
}

fn capitalize(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map(|c| c.to_uppercase().chain(chars).collect())
        .unwrap_or_default()
}
