//! max|u| of the lake at rest against the precision, from 24 to 1024 bits, and the
//! double-word (106 bits) against the MPFR runs' fit.

use super::markdown::{sci, table};
use super::plot::{draw, Mark, Panel, Series};
use crate::error::CliError;
use crate::output::{csv_bytes, write_atomically};
use crate::precision::Precision;
use crate::simulate::{simulate, RunOptions};
use std::path::Path;
use wbsph::swe::PaperCase;

/// The simulated time of each run: 60 s (2 127 steps) reaches the round-off plateau
/// (measured: 113 bits gives 1.7e-33 at 60 s and 2.5e-33 at 600 s).
const T_END: &str = "60";

/// The precisions of the sweep.
fn precisions() -> Vec<Precision> {
    let mut list = vec![Precision::F32, Precision::F64, Precision::Dd];
    list.extend(
        [
            24, 32, 53, 64, 80, 96, 113, 128, 160, 192, 256, 320, 384, 512, 768, 1024,
        ]
        .map(Precision::Mp),
    );
    list
}

/// Least-squares slope and intercept of y against x.
pub fn fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// Runs the sweep.
pub fn reproduce(dir: &Path) -> Result<String, CliError> {
    let mut csv = Vec::new();
    let mut rows = Vec::new();
    let (mut bits_mp, mut log2_u) = (Vec::new(), Vec::new());
    let mut series_u = (Vec::new(), Vec::new());
    let mut dd_point = None;
    let mut series_h = (Vec::new(), Vec::new());
    let jobs: Vec<RunOptions> = precisions()
        .into_iter()
        .map(|precision| RunOptions {
            precision,
            t_end: Some(T_END.into()),
            ..RunOptions::paper(PaperCase::LakeAtRest)
        })
        .collect();
    for (job, outcome) in jobs.iter().zip(super::par_map(&jobs, simulate)) {
        let (precision, o) = (job.precision, outcome?);
        let s = &o.summary;
        let bits = s.precision_bits as f64;
        let dev = o.profile.h_error.iter().cloned().fold(0.0, f64::max);
        let eps = 2f64.powi(1 - s.precision_bits as i32);
        csv.push(vec![
            precision.to_string(),
            s.precision_bits.to_string(),
            s.full_precision.max_abs_u.clone(),
            dev.to_string(),
            (s.figures.max_abs_u / eps).to_string(),
            s.figures.wall_seconds.to_string(),
        ]);
        rows.push(vec![
            precision.to_string(),
            s.precision_bits.to_string(),
            sci(s.figures.max_abs_u),
            sci(dev),
            format!("{:.1}", s.figures.max_abs_u / eps),
            format!("{:.2}", s.figures.wall_seconds),
        ]);
        if precision == Precision::Dd {
            dd_point = Some((bits, s.figures.max_abs_u));
        }
        if matches!(precision, Precision::Mp(_)) && s.figures.max_abs_u > 0.0 {
            bits_mp.push(bits);
            log2_u.push(s.figures.max_abs_u.log2());
        }
        series_u.0.push(bits);
        series_u.1.push(s.figures.max_abs_u);
        series_h.0.push(bits);
        series_h.1.push(dev.max(f64::MIN_POSITIVE));
    }
    let (slope, intercept) = fit(&bits_mp, &log2_u);
    write_atomically(
        &dir.join("precision.csv"),
        &csv_bytes(
            &[
                "precision",
                "bits",
                "max_abs_u",
                "max_abs_H_minus_H0",
                "max_abs_u_over_eps",
                "wall_seconds",
            ],
            &csv,
        ),
    )?;
    let fitted: Vec<f64> = series_u
        .0
        .iter()
        .map(|b| 2f64.powf(intercept + slope * b))
        .collect();
    draw(
        &dir.join("precision"),
        &[Panel {
            title: format!("Lake at rest, t = {T_END} s: round-off against precision (fitted slope {slope:.3} per bit)"),
            x_label: "significand bits".into(),
            y_label: "max abs u, max abs(H − 0.5)".into(),
            log_x: false,
            log_y: true,
            series: vec![
                Series::new("max |u|", &series_u.0, &series_u.1, Mark::Points),
                Series::new("max |H − 0.5|", &series_h.0, &series_h.1, Mark::Points),
                Series::new(format!("fit 2^({intercept:.1} {slope:+.3} bits)"), &series_u.0, &fitted, Mark::Thin),
            ],
        }],
    )?;
    let mut md = format!("## Precision sweep: the lake at rest (Figure 1's case) to t = {T_END} s at 24 to 1024 bits\n\n");
    md.push_str(&format!("Least-squares fit over the MPFR runs: log2(max|u|) = {intercept:.2} {slope:+.4} · bits, i.e. round-off scales like 2^({slope:.3}·bits) (pure round-off: −1).\n\n"));
    if let Some((bits, u)) = dd_point {
        let predicted = 2f64.powf(intercept + slope * bits);
        let (mut with_bits, mut with_u) = (bits_mp.clone(), log2_u.clone());
        with_bits.push(bits);
        with_u.push(u.log2());
        let (slope_dd, _) = fit(&with_bits, &with_u);
        // max|u| / ε of the MPFR runs: the scatter about the fit.
        let ratios = (bits_mp.iter().zip(&log2_u)).map(|(b, l)| 2f64.powf(l + b - 1.0));
        let (low, high) = ratios.fold((f64::INFINITY, 0.0f64), |(lo, hi), r| {
            (lo.min(r), hi.max(r))
        });
        md.push_str(&format!("The double-word `dd` ({bits} bits, not correctly rounded: each operation within 3–15 · 2⁻¹⁰⁶): max|u| = {} against the fit's {} at {bits} bits ({:.2} ×), max|u| / ε = {:.1} where the MPFR runs give {low:.1} to {high:.1}; the fit through the MPFR runs and the dd point has slope {slope_dd:.4} per bit.\n\n", sci(u), sci(predicted), u / predicted, u / 2f64.powf(1.0 - bits)));
    }
    md.push_str(&table(
        &[
            "precision",
            "bits",
            "max abs u",
            "max abs(H − 0.5)",
            "max abs u / ε",
            "wall s",
        ],
        &rows,
    ));
    md.push_str("\n`dd` is the double-word (`wbsph::real::Dd`). `mp24` and `mp53` are MPFR at the precisions of f32 and f64. Files: `precision.csv`, `precision.svg`/`.png`.\n");
    Ok(md)
}
