//! `reproduce disorder`: the schemes on particles jittered by ±30 % of the spacing
//! (BEYOND.md §A): the lake at rest over time with the paper's weights and with the
//! corrected ones, and G3's discharge error on such particles.

use super::markdown::{sci, table};
use super::plot::{draw, Mark, Panel, Series};
use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use crate::precision::Precision;
use crate::scheme::Scheme;
use crate::simulate::{simulate, Disorder, RunOptions};
use std::path::Path;
use wbsph::sph::{VolumeKind, WeightKind};
use wbsph::swe::PaperCase;

const JITTER: &str = "0.3";
const SEED: u64 = 7;
/// Seconds recorded at every step.
const EARLY: &str = "5";

/// (scheme, weights) of the lake-at-rest comparison.
const VARIANTS: [(Scheme, WeightKind); 4] = [
    (Scheme::Sph, WeightKind::Kernel),
    (Scheme::Sph, WeightKind::Corrected),
    (Scheme::SphHu, WeightKind::Corrected),
    (Scheme::SphFwb, WeightKind::Corrected),
];

fn label(scheme: Scheme, weights: WeightKind) -> String {
    format!("{scheme}, {weights} weights")
}

fn jittered(case: PaperCase, volumes: VolumeKind, ratio: &str) -> RunOptions {
    RunOptions {
        smoothing_ratio: ratio.to_owned(),
        disorder: Some(Disorder {
            jitter: JITTER.to_owned(),
            seed: SEED,
            volumes,
        }),
        ..RunOptions::paper(case)
    }
}

/// Runs the study.
pub fn reproduce(dir: &Path) -> Result<String, CliError> {
    let mut md =
        format!("## Disordered particles: positions jittered by ±{JITTER} Δx (seed {SEED})\n\n");
    md.push_str("200 particles, cubic spline, HLL, CFL 0.5, explicit Euler, walls. Volumes: the Voronoi cells of the positions, or Δx(1 ± 0.3) drawn independently (`--volumes random`). Corrected weights: antisymmetric, zero row sums, the signs of W', one global first-moment condition (BEYOND.md §A).\n\n");

    // 1. The lake at rest (Figure 1's case) for 600 s, max|u| every 100 steps, and every
    // step over the first 5 s (where the paper's weights go wrong: a log time axis).
    let mut configurations = Vec::new();
    for volumes in VolumeKind::ALL {
        for ratio in ["1", "1.3"] {
            configurations.push((volumes, ratio));
        }
    }
    let mut jobs = Vec::new();
    for (volumes, ratio) in &configurations {
        for (scheme, weights) in VARIANTS {
            let mut o = jittered(PaperCase::LakeAtRest, *volumes, ratio);
            o.scheme = scheme;
            o.weights = weights;
            o.plan.series_every = Some(100);
            let mut early = o.clone();
            early.t_end = Some(EARLY.to_owned());
            early.plan.series_every = Some(1);
            jobs.push(o);
            jobs.push(early);
        }
    }
    // And one run at 113 bits.
    let mut quad = jittered(PaperCase::LakeAtRest, VolumeKind::Voronoi, "1");
    quad.scheme = Scheme::SphHu;
    quad.weights = WeightKind::Corrected;
    quad.precision = Precision::Mp(113);
    jobs.push(quad);
    let mut outcomes = super::par_map(&jobs, simulate).into_iter();
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    for (volumes, ratio) in &configurations {
        let mut panel = Panel {
            title: format!("lake at rest, {volumes} volumes, ℓ = {ratio} Δx: max|u|"),
            x_label: "t (s)".into(),
            y_label: "max|u|".into(),
            log_x: true,
            log_y: true,
            series: vec![],
        };
        for (scheme, weights) in VARIANTS {
            let outcome = outcomes.next().expect("one outcome per job");
            let early = outcomes.next().expect("one outcome per job");
            let (name, result) = (label(scheme, weights), outcome);
            match result {
                Ok(o) => {
                    // Every step to t = EARLY, then the long run's rows after it.
                    let early_rows = early.map(|e| e.series).unwrap_or_default();
                    let end_of_early: f64 = EARLY.parse().expect("a number");
                    let parse = |r: &Vec<String>| {
                        let value = |k: usize| r[k].parse::<f64>().unwrap_or(f64::NAN);
                        (value(0), value(4))
                    };
                    let (t, u): (Vec<f64>, Vec<f64>) = early_rows
                        .iter()
                        .map(parse)
                        .chain(
                            o.series
                                .iter()
                                .map(parse)
                                .filter(|(t, _)| *t > end_of_early),
                        )
                        .unzip();
                    for (t, u) in t.iter().zip(&u) {
                        csv.push(vec![
                            volumes.to_string(),
                            ratio.to_string(),
                            scheme.to_string(),
                            weights.to_string(),
                            t.to_string(),
                            u.to_string(),
                        ]);
                    }
                    panel
                        .series
                        .push(Series::new(name.clone(), &t, &u, Mark::Line));
                    let s = &o.summary;
                    rows.push(vec![
                        volumes.to_string(),
                        ratio.to_string(),
                        name,
                        "53".into(),
                        sci(s.figures.max_abs_u),
                        sci(s.figures.max_abs_free_surface_deviation),
                        sci(s.figures.relative_mass_change),
                        s.figures.steps.to_string(),
                    ]);
                }
                Err(e) => rows.push(vec![
                    volumes.to_string(),
                    ratio.to_string(),
                    name,
                    "53".into(),
                    format!("stopped: {e}"),
                    String::new(),
                    String::new(),
                    String::new(),
                ]),
            }
        }
        panels.push(panel);
    }
    let q = outcomes.next().expect("the 113-bit run")?;
    rows.push(vec![
        "voronoi".into(),
        "1".into(),
        label(Scheme::SphHu, WeightKind::Corrected),
        "113".into(),
        sci(q.summary.figures.max_abs_u),
        sci(q.summary.figures.max_abs_free_surface_deviation),
        sci(q.summary.figures.relative_mass_change),
        q.summary.figures.steps.to_string(),
    ]);
    write_atomically(
        &dir.join("lake_at_rest.csv"),
        &csv_bytes(
            &[
                "volumes",
                "smoothing_ratio",
                "scheme",
                "weights",
                "t",
                "max_abs_u",
            ],
            &csv,
        ),
    )?;
    md.push_str("### Lake at rest, Z = 0.4 e^(sin x − 1), H = 0.5, t = 600 s\n\n");
    md.push_str(&table(
        &[
            "volumes",
            "ℓ/Δx",
            "scheme",
            "bits",
            "max|u|",
            "max|H − 0.5|",
            "mass change",
            "steps",
        ],
        &rows,
    ));
    md.push_str("\nWith the paper's weights S_i = Σ_j ω_j W'_ij ≠ 0 and the lake at rest is lost: max|u| above 1 m/s, a free surface metres off (but no blow-up: the blow-up check cannot see it); with corrected weights every scheme stays at round-off.\n\n");

    // 2. G3 on jittered particles against uniform ones.
    let mut g3_jobs = Vec::new();
    let schemes = [Scheme::Sph, Scheme::SphHu, Scheme::SphFwb];
    for scheme in schemes {
        g3_jobs.push(RunOptions {
            scheme,
            ..RunOptions::paper(PaperCase::G3)
        });
        for volumes in VolumeKind::ALL {
            let mut o = jittered(PaperCase::G3, volumes, "1");
            o.scheme = scheme;
            o.weights = WeightKind::Corrected;
            g3_jobs.push(o);
        }
    }
    let mut g3 = super::par_map(&g3_jobs, simulate).into_iter();
    let mut g3_rows = Vec::new();
    let mut g3_csv = Vec::new();
    let mut profile = Panel {
        title: "G3 on jittered particles (Voronoi volumes, corrected weights): q − q_exact".into(),
        x_label: "x".into(),
        y_label: "discharge error".into(),
        log_x: false,
        log_y: false,
        series: vec![],
    };
    for scheme in schemes {
        let mut row = vec![scheme.to_string()];
        for layout in [
            "uniform, kernel weights",
            "voronoi, corrected",
            "random, corrected",
        ] {
            let o = g3.next().expect("one outcome per job")?;
            let l2 = super::measured(o.summary.discharge_l2);
            row.push(sci(l2));
            g3_csv.push(vec![scheme.to_string(), layout.to_string(), l2.to_string()]);
            if layout.starts_with("voronoi") && scheme != Scheme::SphFwb {
                let p = &o.profile;
                let e: Vec<f64> = p.q.iter().zip(&p.q_exact).map(|(q, e)| q - e).collect();
                profile
                    .series
                    .push(Series::new(scheme.to_string(), &p.x, &e, Mark::Line));
            }
        }
        g3_rows.push(row);
    }
    panels.push(profile);
    write_atomically(
        &dir.join("g3.csv"),
        &csv_bytes(&["scheme", "particles", "discharge_l2"], &g3_csv),
    )?;
    draw(&dir.join("disorder"), &panels)?;
    md.push_str("### G3 (subcritical over the bump), discharge L2 at t = 600 s\n\n");
    md.push_str(&table(
        &[
            "scheme",
            "uniform, kernel weights",
            "jittered, Voronoi, corrected",
            "jittered, random, corrected",
        ],
        &g3_rows,
    ));
    md.push_str(
        "\nFiles: `lake_at_rest.csv` (max|u| against t), `g3.csv`, `disorder.svg`/`.png`.\n",
    );
    Ok(md)
}
