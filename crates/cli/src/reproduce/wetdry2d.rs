//! `reproduce wetdry2d`: dry land in the plane. The lake at rest with islands
//! (`lake-islands-2d`) on `sph-hr`, in f64 and at 113 bits, on the square lattice with kernel
//! weights and on the ±30 % jittered cloud with corrected weights: the water at rest to
//! round-off and the islands' particles exactly dry. Thacker's planar surface in a
//! paraboloid (`thacker-2d`) after one period against the exact solution at 25², 50², 100²,
//! on `sph-hr` and `sph-hr2`.

use super::convergence::orders;
use super::map::{draw_maps, MapPanel};
use super::markdown::{sci, table};
use super::twod::{lake_csv_header, lake_header, lake_rows, options, run_all, PlanarJob};
use crate::error::CliError;
use crate::outcome::PlanarOutcome;
use crate::output::{csv_bytes, write_atomically};
use crate::precision::Precision;
use crate::scheme::Scheme;
use crate::simulate::RunOptions;
use std::path::Path;
use wbsph::sph::plane::Lattice;
use wbsph::sph::WeightKind;
use wbsph::swe::{Integrator, PlanarCase};

/// The islands lake's runs: 48 × 48 in f64 and 24 × 24 at 113 bits (a quarter of the
/// particles, half the steps), each on the lattice with kernel weights and on the jittered
/// cloud with corrected weights.
fn jobs(dir: &Path) -> Vec<RunOptions> {
    let case = PlanarCase::LakeIslands;
    let mut jobs = Vec::new();
    for (counts, precision) in [((48, 48), Precision::F64), ((24, 24), Precision::Mp(113))] {
        for (jitter, weights) in [("0", WeightKind::Kernel), ("0.3", WeightKind::Corrected)] {
            let mut o = options(
                dir,
                case,
                counts,
                Lattice::Square,
                jitter,
                weights,
                precision,
                Integrator::Euler,
                None,
            );
            o.scheme = Scheme::SphHr;
            jobs.push(o);
        }
    }
    jobs
}

/// Thacker's lattices: n × n.
const THACKER_COUNTS: [usize; 3] = [25, 50, 100];

/// GeoClaw 5.14's figures on the same case, as issue 23 quotes them (not rerun here).
const GEOCLAW: &str = "For scale, GeoClaw 5.14 on the same case (its `bowl-slosh`, uniform grids, second order), **quoted from issue 23, not rerun here**: 9.0 / 6.6 / 6.1 % at 50² / 100² / 200² with its dry tolerance 1e-3, 3.2 / 1.8 / 1.0 % with 1e-6.";

/// The Thacker series (case, scheme, weights, ℓ/Δx): the planar surface on `sph-hr` with
/// kernel weights at ℓ = 1.3 Δx and on `sph-hr2` with the normalized weights at ℓ = Δx, the
/// radial one on the latter.
const THACKER_SERIES: [(PlanarCase, Scheme, WeightKind, &str); 3] = [
    (
        PlanarCase::Thacker,
        Scheme::SphHr,
        WeightKind::Kernel,
        "1.3",
    ),
    (
        PlanarCase::Thacker,
        Scheme::SphHr2,
        WeightKind::Normalized,
        "1",
    ),
    (
        PlanarCase::ThackerRadial,
        Scheme::SphHr2,
        WeightKind::Normalized,
        "1",
    ),
];

/// `thacker-2d` with SSP-RK2 on n × n lattices, series by series.
fn thacker_jobs(dir: &Path) -> Vec<RunOptions> {
    let mut jobs = Vec::new();
    for (case, scheme, weights, ratio) in THACKER_SERIES {
        for n in THACKER_COUNTS {
            let mut o = options(
                dir,
                case,
                (n, n),
                Lattice::Square,
                "0",
                weights,
                Precision::F64,
                Integrator::SspRk2,
                None,
            );
            o.scheme = scheme;
            o.smoothing_ratio = ratio.to_owned();
            jobs.push(o);
        }
    }
    jobs
}

/// Of the particles on the islands (Z ≥ H₀ = 1 m: dry at t = 0), how many are still dry bit
/// for bit (h written as `0`), and how many particles are dry in all, read from the rows of
/// solution.csv (x, y, z, h, ...).
fn dry_counts(out: &PlanarOutcome) -> (usize, usize, usize) {
    let (mut islands, mut still_dry, mut dry) = (0, 0, 0);
    for row in &out.rows {
        let on_island = row[2].parse::<f64>().is_ok_and(|z| z >= 1.0);
        let is_dry = row[3] == "0";
        islands += usize::from(on_island);
        still_dry += usize::from(on_island && is_dry);
        dry += usize::from(is_dry);
    }
    (islands, still_dry, dry)
}

/// Runs the study.
pub fn reproduce(dir: &Path) -> Result<String, CliError> {
    let mut md = String::from("## Dry land in the plane\n\n");
    md.push_str("### Lake at rest with islands, t = 20 s\n\n");
    md.push_str("`lake-islands-2d`: H = 1 m in the walled square [0, 10 m]² over Z = 1.5 e^{−((x−3)² + (y−6.5)²)/2} + 1.25 e^{−((x−7)² + (y−3)²)/1.5} + 0.6 e^{−((x−6.5)² + (y−7.5)²)}: two islands and a submerged bump. `sph-hr` (the pairwise hydrostatic reconstruction in each pair's frame), rotated HLL, cubic spline, ℓ = 1.3 Δx, CFL 0.5, explicit Euler. The issue's bounds: max|u| ≤ 1e-13 in f64 and ≤ 1e-30 at 113 bits, on the lattice with kernel weights and on the ±30 % jittered cloud with corrected weights, and the particles above the water exactly dry (h = 0 bit for bit).\n\n");
    let jobs = jobs(dir);
    let thacker = thacker_jobs(dir);
    let all: Vec<RunOptions> = jobs.iter().chain(&thacker).cloned().collect();
    let mut outcomes = run_all(&all)?;
    let thacker_outcomes = outcomes.split_off(jobs.len());
    let (mut rows, csv_rows) = lake_rows(jobs.iter().zip(&outcomes), false);
    let mut header = lake_header(false);
    header.extend(["on islands", "dry at the end"]);
    let mut csv_header = lake_csv_header(false);
    csv_header.extend(["island_particles", "island_particles_dry", "dry_particles"]);
    let mut csv_rows = csv_rows;
    for ((row, csv), out) in rows.iter_mut().zip(&mut csv_rows).zip(&outcomes) {
        let (islands, still_dry, dry) = dry_counts(out);
        row.extend([format!("{still_dry} of {islands} dry"), dry.to_string()]);
        csv.extend([islands, still_dry, dry].map(|n| n.to_string()));
    }
    md.push_str(&table(&header, &rows));
    write_atomically(
        &dir.join("lake_islands_2d.csv"),
        &csv_bytes(&csv_header, &csv_rows),
    )?;
    md.push_str("\n\"On islands\": of the particles with Z ≥ 1 m (dry at t = 0), how many have h = 0 exactly at t = 20 s (solution.csv writes 0); \"dry at the end\" counts every particle with h = 0. Every run is also in `runs/`.\n\n");
    // |u| on the jittered cloud in f64: round-off, with the islands' particles at 0.
    let jittered = jobs
        .iter()
        .zip(&outcomes)
        .find(|(o, _)| o.layout.jitter == "0.3" && o.precision == Precision::F64);
    if let Some((_, out)) = jittered {
        let panel = MapPanel {
            title: "|u| at t = 20 s, jittered cloud, corrected weights".to_owned(),
            points: out.fields.iter().map(|f| [f[0], f[1], f[3]]).collect(),
        };
        let extent = ([0.0, 0.0], [10.0, 10.0]);
        draw_maps(
            &dir.join("islands_speed"),
            &[panel],
            extent,
            10.0 / 48.0,
            false,
        )?;
        md.push_str("Map: `islands_speed.png` (|u| at t = 20 s on the jittered 48 × 48 cloud with corrected weights).\n\n");
    }
    md.push_str(&thacker_section(dir, &thacker, &thacker_outcomes)?);
    Ok(md)
}

/// Thacker's planar surface after one period: the relative depth error and its order.
fn thacker_section(
    dir: &Path,
    jobs: &[RunOptions],
    outcomes: &[PlanarOutcome],
) -> Result<String, CliError> {
    let mut md = String::from(
        "### Thacker's oscillations in a paraboloid, one period

",
    );
    md.push_str("`thacker-2d` (Thacker 1981; SWASHES' “planar surface in a paraboloid”): [0, 4]², Z = h₀ (r²/a² − 1), a = 1, h₀ = 0.1, η = 0.5, from the exact state at t = 0 to t = 2π/ω ≈ 4.486 s; the shoreline is a circle that moves around the bowl. SSP-RK2, square lattices, HLL, CFL 0.5 (of each scheme's own CFL length): `sph-hr` (first order in space) with kernel weights at ℓ = 1.3 Δx, and `sph-hr2` (limited least-squares slopes, face states at every pair's middle) with the normalized weights (the kernel's scaled to a unit first moment: on this lattice the cubic spline's moment is 1.0131 at ℓ = Δx, an error that would not shrink with Δx) at ℓ = Δx. `thacker-radial-2d` (SWASHES' “radially symmetrical paraboloid”): the same bowl, r₀ = 0.8, the curved surface breathing from rest to t = 2π/ω ≈ 2.243 s. Error: Σ_i ω_i |h_i − h(x_i, T)| / Σ_i ω_i h(x_i, T); orders within each series. A finished run had h ≥ 0 at every step (a negative depth stops a run).

");
    let errors: Vec<f64> = outcomes
        .iter()
        .map(|o| o.summary.relative_depth_l1.unwrap_or(f64::NAN))
        .collect();
    let per_series = THACKER_COUNTS.len();
    let order: Vec<Option<f64>> = errors
        .chunks(per_series)
        .flat_map(|series| core::iter::once(None).chain(orders(series).into_iter().map(Some)))
        .collect();
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    for (k, (o, out)) in jobs.iter().zip(outcomes).enumerate() {
        let s = &out.summary;
        let f = &s.figures;
        let n = o.counts().0;
        let order = order[k].map_or_else(String::new, |v| format!("{v:.2}"));
        let case = o.planar_case().map_or("", |c| c.name());
        rows.push(vec![
            case.to_owned(),
            o.scheme.to_string(),
            format!("{n}²"),
            f.steps.to_string(),
            format!("{:.1} %", 100.0 * errors[k]),
            order,
            sci(s.depth_linf.unwrap_or(f64::NAN)),
            sci(f.relative_mass_change),
            format!("{:.1}", f.wall_seconds),
        ]);
        csv.push(vec![
            case.to_owned(),
            o.scheme.to_string(),
            o.weights.name().to_owned(),
            o.smoothing_ratio.clone(),
            n.to_string(),
            f.steps.to_string(),
            errors[k].to_string(),
            s.depth_l1.unwrap_or(f64::NAN).to_string(),
            s.depth_linf.unwrap_or(f64::NAN).to_string(),
            s.discharge_l2.unwrap_or(f64::NAN).to_string(),
            f.relative_mass_change.to_string(),
            f.wall_seconds.to_string(),
        ]);
    }
    md.push_str(&table(
        &[
            "case",
            "scheme",
            "particles",
            "steps",
            "relative depth error",
            "order",
            "max\\|h − h_exact\\|",
            "mass change",
            "s",
        ],
        &rows,
    ));
    write_atomically(
        &dir.join("thacker_2d.csv"),
        &csv_bytes(
            &[
                "case",
                "scheme",
                "weights",
                "smoothing_ratio",
                "n",
                "steps",
                "relative_depth_l1",
                "depth_l1",
                "depth_linf",
                "discharge_l2",
                "relative_mass_change",
                "wall_seconds",
            ],
            &csv,
        ),
    )?;
    md.push_str(&format!("
First order in space, `sph-hr`'s error converges slowly and is mostly the damping of the oscillation: at 100² it grows in proportion to time (8 % after a quarter period, 16 % after half, measured with `wbsph run thacker-2d --scheme sph-hr --particles 100x100 --integrator ssp-rk2 --t-end 1.1214`). The issue's bound, ≤ 3 % at 100² and an order ≥ 0.8, is for `sph-hr2`. With the kernel weights at ℓ = Δx `sph-hr2` stalls near 4–6 % (4.3 % at 50², 5.9 % at 100²: the waves run √1.0131 too fast, a phase error that grows with the resolution as the damping shrinks) (`wbsph run thacker-2d --scheme sph-hr2 --integrator ssp-rk2 --smoothing-ratio 1 --particles 50x50`, then 100x100). {GEOCLAW}\n\n"));
    Ok(md)
}
