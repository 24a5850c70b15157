//! `reproduce wetdry`: dry land. The emerged-bump lake at rest in f64 and at 113 bits,
//! Ritter's and Thacker's solutions against the exact ones (profiles, the Thacker shoreline
//! against time), convergence orders, and the two schemes that take dry particles (`hr`,
//! `sph-hr`) side by side, with Clawpack's figures quoted from the issue.

use super::convergence::orders;
use super::markdown::{sci, table};
use super::plot::{draw, Mark, Panel, Series};
use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use crate::precision::Precision;
use crate::scheme::Scheme;
use crate::simulate::{simulate, Disorder, RunOptions};
use std::path::Path;
use wbsph::prelude::*;
use wbsph::sph::{SphHr, VolumeKind, WeightKind};
use wbsph::swe::{ExactCase, PaperCase};

/// The schemes that take dry particles.
const SCHEMES: [Scheme; 2] = [Scheme::Hr, Scheme::SphHr];

/// Particle counts of the convergence study.
const COUNTS: [usize; 6] = [100, 200, 400, 800, 1600, 3200];

/// Clawpack 5.14, GeoClaw's augmented solver, first order, 200 cells, dry tolerance 1e-6,
/// as measured and quoted in issue 13 (not rerun here).
const CLAWPACK: &str = "Clawpack 5.14 (GeoClaw's augmented solver `sw_aug_1D`, first order, 200 cells, dry tolerance 1e-6), **quoted from issue 13, not rerun here**: emerged-bump lake at rest to t = 100 s max|u| 1.9e-15; Ritter (t = 0.5) h L1 6.6e-2, L∞ 5.5e-2, mass exact; Thacker after one period h L1 6.9e-3.";

fn options(case: PaperCase, scheme: Scheme, n: usize) -> RunOptions {
    RunOptions {
        scheme,
        particles: Some(n),
        ..RunOptions::paper(case)
    }
}

/// Runs the study into `dir` and returns its Markdown summary.
pub fn reproduce(dir: &Path) -> Result<String, CliError> {
    let mut md = String::from("## Dry land: shorelines, dry beds, emerged topography\n\n");
    md.push_str("The schemes that take dry particles: `hr` (Audusse et al. 2004, finite volumes) and `sph-hr` (the hybrid SPH scheme with a pairwise hydrostatic reconstruction), HLL (Davis), CFL 0.5 (positivity needs CFL ≤ ½), explicit Euler, cubic spline with ℓ = Δx. The other schemes refuse dry particles. Depth errors are L1 = Σ_i ω_i |h_i − h_exact| and L∞; mass drift is |Σω h(t) − Σω h(0)| / Σω h(0).\n\n");
    md.push_str(&format!("{CLAWPACK}\n\n"));
    md.push_str(&lake(dir)?);
    md.push_str(&side_by_side(dir)?);
    md.push_str(&convergence(dir)?);
    md.push_str(&shoreline(dir)?);
    Ok(md)
}

/// The emerged-bump lake at rest, 200 particles, t = 100 s.
fn lake(dir: &Path) -> Result<String, CliError> {
    let mut jobs = Vec::new();
    for precision in [Precision::F64, Precision::Mp(113)] {
        for scheme in SCHEMES {
            jobs.push((scheme, precision, false));
        }
        jobs.push((Scheme::SphHr, precision, true));
    }
    let runs = super::par_map(&jobs, |&(scheme, precision, jitter)| {
        simulate(&RunOptions {
            precision,
            weights: if jitter {
                WeightKind::Corrected
            } else {
                WeightKind::Kernel
            },
            disorder: jitter.then(|| Disorder {
                jitter: "0.3".into(),
                seed: 7,
                volumes: VolumeKind::Voronoi,
            }),
            ..options(PaperCase::LakeEmerged, scheme, 200)
        })
    });
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    for ((scheme, precision, jitter), run) in jobs.iter().zip(runs) {
        let run = run?;
        let p = &run.profile;
        let dry = p.h_exact.iter().filter(|h| **h == 0.0).count();
        let wetted = (p.h_exact.iter().zip(&p.h))
            .filter(|(exact, h)| **exact == 0.0 && **h != 0.0)
            .count();
        let particles = if *jitter {
            "±30 % jitter, corrected weights"
        } else {
            "uniform"
        };
        let s = &run.summary;
        rows.push(vec![
            scheme.to_string(),
            particles.to_string(),
            precision.to_string(),
            sci(s.max_abs_u),
            sci(s.max_abs_free_surface_deviation),
            sci(s.relative_mass_change),
            format!("{wetted} of {dry}"),
            s.steps.to_string(),
        ]);
        csv.push(vec![
            scheme.to_string(),
            particles.to_string(),
            precision.to_string(),
            s.max_abs_u.to_string(),
            s.max_abs_free_surface_deviation.to_string(),
            s.relative_mass_change.to_string(),
            dry.to_string(),
            wetted.to_string(),
            s.steps.to_string(),
        ]);
    }
    write_atomically(
        &dir.join("lake_emerged.csv"),
        &csv_bytes(
            &[
                "scheme",
                "particles",
                "precision",
                "max_abs_u",
                "max_abs_free_surface_deviation",
                "relative_mass_change",
                "dry_particles",
                "dry_particles_wetted",
                "steps",
            ],
            &csv,
        ),
    )?;
    let mut md = String::from("### Lake at rest with an emerged bump (SWASHES 1D bump case 5)\n\n200 particles on [0, 25], h + Z = 0.1 over the Goutal–Maurel bump (crest 0.2: dry over [8.59, 11.41]), walls, t = 100 s. Expected: max|u| at round-off (≤ 1e-13 in f64, ≤ 1e-30 at 113 bits) and the dry particles exactly dry.\n\n");
    md.push_str(&table(
        &[
            "scheme",
            "particles",
            "precision",
            "max abs u",
            "max abs (H − H0)",
            "mass drift",
            "dry particles wetted",
            "steps",
        ],
        &rows,
    ));
    md.push_str("\nFile: `lake_emerged.csv`.\n\n");
    Ok(md)
}

/// Ritter, Stoker and Thacker at 200 particles, both schemes, with profile pictures.
fn side_by_side(dir: &Path) -> Result<String, CliError> {
    let cases = [PaperCase::Ritter, PaperCase::Stoker, PaperCase::Thacker];
    let mut jobs = Vec::new();
    for case in cases {
        for scheme in SCHEMES {
            jobs.push(options(case, scheme, 200));
        }
    }
    let runs = super::par_map(&jobs, simulate);
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    let mut panels = Vec::new();
    for (options, run) in jobs.iter().zip(runs) {
        let run = run?;
        let s = &run.summary;
        let case = options.case.name();
        rows.push(vec![
            case.clone(),
            options.scheme.to_string(),
            sci(super::measured(s.depth_l1)),
            sci(super::measured(s.depth_linf)),
            sci(s.relative_mass_change),
            s.steps.to_string(),
        ]);
        csv.push(vec![
            case.clone(),
            options.scheme.to_string(),
            super::measured(s.depth_l1).to_string(),
            super::measured(s.depth_linf).to_string(),
            s.relative_mass_change.to_string(),
            s.steps.to_string(),
        ]);
        if options.scheme == Scheme::SphHr && case != "stoker" {
            let p = &run.profile;
            panels.push(Panel {
                title: format!(
                    "{case}: depth at t = {:.4} s, sph-hr, 200 particles",
                    s.t_end
                ),
                x_label: "x".into(),
                y_label: "h".into(),
                log_x: false,
                log_y: false,
                series: vec![
                    Series::new("exact", &p.x, &p.h_exact, Mark::Line),
                    Series::new("sph-hr", &p.x, &p.h, Mark::Points),
                ],
            });
        }
    }
    write_atomically(
        &dir.join("dry_cases.csv"),
        &csv_bytes(
            &[
                "case",
                "scheme",
                "depth_l1",
                "depth_linf",
                "relative_mass_change",
                "steps",
            ],
            &csv,
        ),
    )?;
    draw(&dir.join("profiles"), &panels)?;
    let mut md = String::from("### Ritter, Stoker and Thacker at 200 particles\n\nRitter: h = 1 | 0 at x = 5 on [0, 10], walls, t = 0.5 s (Clawpack: L1 6.6e-2, L∞ 5.5e-2; the issue asks for ≤ 7.26e-2). Stoker: the same dam over a wet bed h = 0.2. Thacker: the planar surface in the bowl Z = 0.5 ((x − 2)² − 1) after one period (Clawpack: L1 6.9e-3; the issue asks for ≤ 1.38e-2).\n\n");
    md.push_str(&table(
        &["case", "scheme", "h L1", "h L∞", "mass drift", "steps"],
        &rows,
    ));
    md.push_str("\n**Thacker is not within 2× of Clawpack**: both schemes are 5× above it at 200 particles, and first order (table below). Most of the error is a phase lag of the oscillation spread over the whole lake; it does not depend on the flux (HLL, HLLE, Rusanov and Godunov measured 3.4–3.5e-2 with `hr`) nor on the time step (CFL 0.1: 4.4e-2), so it is the first-order hydrostatic reconstruction's O(Δx) error on a bottom that is steep against the depth (ΔZ per cell up to 0.03 against depths of 0.1–0.5). A Chen–Noelle (SINUM 2017) variant of the pair reconstruction, tried while building this, measured 3.6e-2 too. GeoClaw's augmented solver puts the bottom into the Riemann problem instead. Files: `dry_cases.csv`, `profiles.svg`/`.png`.\n\n");
    Ok(md)
}

/// L1 depth errors of Ritter and Thacker against N, both schemes, and the observed orders.
fn convergence(dir: &Path) -> Result<String, CliError> {
    let cases = [PaperCase::Ritter, PaperCase::Thacker];
    let mut keys = Vec::new();
    for case in cases {
        for scheme in SCHEMES {
            for n in COUNTS {
                keys.push((case, scheme, n));
            }
        }
    }
    let jobs: Vec<RunOptions> = (keys.iter())
        .map(|&(case, scheme, n)| options(case, scheme, n))
        .collect();
    let runs = super::par_map(&jobs, simulate);
    let mut errors = Vec::new();
    for run in runs {
        errors.push(super::measured(run?.summary.depth_l1));
    }
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    let mut panel = Panel {
        title: "depth L1 error against N".into(),
        x_label: "N".into(),
        y_label: "Σ ω |h − h_exact|".into(),
        log_x: true,
        log_y: true,
        series: vec![],
    };
    for (k, chunk) in errors.chunks(COUNTS.len()).enumerate() {
        let (case, scheme, _) = keys[k * COUNTS.len()];
        let mut row = vec![case.to_string(), scheme.to_string()];
        row.extend(chunk.iter().map(|e| sci(*e)));
        row.extend(orders(chunk).iter().map(|o| format!("{o:.2}")));
        rows.push(row);
        for (n, e) in COUNTS.iter().zip(chunk) {
            csv.push(vec![
                case.to_string(),
                scheme.to_string(),
                n.to_string(),
                e.to_string(),
            ]);
        }
        let n: Vec<f64> = COUNTS.iter().map(|&n| n as f64).collect();
        panel.series.push(Series::new(
            format!("{case} {scheme}"),
            &n,
            chunk,
            Mark::LinePoints,
        ));
    }
    write_atomically(
        &dir.join("convergence.csv"),
        &csv_bytes(&["case", "scheme", "particles", "depth_l1"], &csv),
    )?;
    draw(&dir.join("convergence"), &[panel])?;
    let mut header: Vec<String> = vec!["case".into(), "scheme".into()];
    header.extend(COUNTS.iter().map(|n| format!("N={n}")));
    header.extend(
        COUNTS
            .windows(2)
            .map(|w| format!("order {}→{}", w[0], w[1])),
    );
    let mut md = String::from("### Convergence: depth L1 error against N\n\nRitter at t = 0.5 s, Thacker after one period; observed orders log2(e_N / e_2N).\n\n");
    md.push_str(&table(
        &header.iter().map(String::as_str).collect::<Vec<_>>(),
        &rows,
    ));
    md.push_str("\nFiles: `convergence.csv`, `convergence.svg`/`.png`.\n\n");
    Ok(md)
}

/// Thacker's shorelines against time: the outermost particles with h > 1e-6 (Clawpack's dry
/// tolerance), sph-hr, 200 particles, against x± = 2 ∓ 1 − ½ cos ωt.
fn shoreline(dir: &Path) -> Result<String, CliError> {
    let case = PaperCase::Thacker;
    let n = 200;
    let spec = case.spec::<f64>(n);
    let bottom = spec.bottom_at_particles(&case.topography())?;
    let model = spec.build_pairwise(bottom.clone(), &CubicSpline, |c, p, g| {
        Ok(SphHr::with_pairs(c, p, HllDavis, g)?)
    })?;
    let x = model.particles().positions().to_vec();
    let (h, q) = case.initial_state(&x, &bottom);
    let mut sim = Simulation::new(model, h, Some(q), 0.5, Integrator::Euler)?;
    let ExactCase::Thacker(exact) = case.exact::<f64>(&9.81) else {
        unreachable!("Thacker's case has Thacker's solution")
    };
    let dx = 4.0 / n as f64;
    let mut track = Vec::new();
    // The worst distance with the dry tolerances 1e-6 (Clawpack's) and 1e-2.
    let mut worst = [0.0f64; 2];
    sim.run_until(&case.end_time(), |s| {
        let (xl, xr) = exact.shorelines(s.time());
        let mut shore = [(0.0, 0.0); 2];
        for (k, tolerance) in [1e-6, 1e-2].into_iter().enumerate() {
            let wet: Vec<usize> = (0..x.len()).filter(|&i| s.depth()[i] > tolerance).collect();
            let (left, right) = (x[wet[0]], x[*wet.last().expect("water")]);
            worst[k] = worst[k].max((left - xl).abs().max((right - xr).abs()));
            shore[k] = (left, right);
        }
        track.push([*s.time(), shore[0].0, shore[0].1, xl, xr]);
        Ok(())
    })?;
    let csv: Vec<Vec<String>> = (track.iter())
        .map(|r| r.iter().map(|v| v.to_string()).collect())
        .collect();
    write_atomically(
        &dir.join("thacker_shoreline.csv"),
        &csv_bytes(
            &["t", "wet_left", "wet_right", "exact_left", "exact_right"],
            &csv,
        ),
    )?;
    let column = |k: usize| track.iter().map(|r| r[k]).collect::<Vec<f64>>();
    let t = column(0);
    draw(
        &dir.join("thacker_shoreline"),
        &[Panel {
            title: "Thacker: shorelines against time, sph-hr, 200 particles".into(),
            x_label: "t".into(),
            y_label: "x".into(),
            log_x: false,
            log_y: false,
            series: vec![
                Series::new("exact left", &t, &column(3), Mark::Line),
                Series::new("exact right", &t, &column(4), Mark::Line),
                Series::new("sph-hr left", &t, &column(1), Mark::Thin),
                Series::new("sph-hr right", &t, &column(2), Mark::Thin),
            ],
        }],
    )?;
    Ok(format!("### Thacker's shorelines\n\nThe outermost particles with h > 1e-6 (Clawpack's dry tolerance) against the exact shorelines x± = 2 ± 1 − ½ cos ωt, every step of one period (sph-hr, 200 particles, Δx = {dx}): worst distance **{} = {:.1} particle spacings**; the issue asks for at most two, and this is **not met**. The receding water leaves a film of 1e-3 to 1e-2 m on the banks that the hydrostatic reconstruction does not drain: a thin layer on a slope sees h* = 0 at its uphill pair, so the pressure terms that should carry g h ∂Z vanish (a known weakness of Audusse's reconstruction; the Chen–Noelle variant tried here brought it to 13 spacings, not 2). Counting only depths above 1e-2 m, the worst distance is {:.1} spacings. Files: `thacker_shoreline.csv`, `thacker_shoreline.svg`/`.png`.\n", sci(worst[0]), worst[0] / dx, worst[1] / dx))
}
