//! Maps of a field over a planar particle cloud: one coloured square per particle, in PNG
//! (written whole or not at all), several panels side by side with a shared colour scale.

use crate::PlotError;
use plotters::prelude::*;
use std::path::Path;

/// One map: a title and (x, y, value) per particle.
#[derive(Debug, Clone)]
pub struct MapPanel {
    /// Title.
    pub title: String,
    /// (x, y, value).
    pub points: Vec<[f64; 3]>,
}

/// The colour of t ∈ [0, 1]: blue (0), white (½), red (1) for a diverging scale; from white
/// to dark blue for a sequential one.
fn colour(t: f64, diverging: bool) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.5
    };
    let mix = |a: (f64, f64, f64), b: (f64, f64, f64), s: f64| {
        let c = |x: f64, y: f64| (x + (y - x) * s).round() as u8;
        RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
    };
    let (blue, white, red) = (
        (33.0, 102.0, 172.0),
        (247.0, 247.0, 247.0),
        (178.0, 24.0, 43.0),
    );
    if diverging {
        if t < 0.5 {
            mix(blue, white, t * 2.0)
        } else {
            mix(white, red, (t - 0.5) * 2.0)
        }
    } else {
        mix(white, (8.0, 48.0, 107.0), t)
    }
}

/// Draws `panels` side by side into `stem.png`, each particle a cell of sides `cell` (Δx,
/// Δy of a lattice; the mean spacing twice for a cloud), coloured on [−m, m] (diverging, m the largest |value|) or [0, m]
/// (sequential), with the scale in each title.
pub fn draw_maps(
    stem: &Path,
    panels: &[MapPanel],
    extent: ([f64; 2], [f64; 2]),
    cell: [f64; 2],
    diverging: bool,
) -> Result<(), PlotError> {
    draw_maps_by_cell(stem, panels, extent, &|_| cell, diverging)
}

/// [`draw_maps`] with particle k a cell of sides `cell(k)`: a graded cloud, cell by cell
/// (√ω_k on both axes).
pub fn draw_maps_by_cell(
    stem: &Path,
    panels: &[MapPanel],
    extent: ([f64; 2], [f64; 2]),
    cell: &dyn Fn(usize) -> [f64; 2],
    diverging: bool,
) -> Result<(), PlotError> {
    let largest = panels
        .iter()
        .flat_map(|p| p.points.iter().map(|v| v[2].abs()))
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let scale = if largest > 0.0 { largest } else { 1.0 };
    let (lower, upper) = extent;
    let aspect = (upper[1] - lower[1]) / (upper[0] - lower[0]);
    let width = 560u32;
    let height = (f64::from(width - 80) * aspect) as u32 + 90;
    let size = (width * panels.len() as u32, height);
    crate::write_whole(&stem.with_extension("png"), |temporary| {
        let root = BitMapBackend::new(temporary, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        for (area, panel) in root.split_evenly((1, panels.len())).iter().zip(panels) {
            let range = if diverging {
                format!("[−{scale:.2e}, {scale:.2e}]")
            } else {
                format!("[0, {scale:.2e}]")
            };
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{} {range}", panel.title), ("sans-serif", 15))
                .margin(8)
                .x_label_area_size(28)
                .y_label_area_size(40)
                .build_cartesian_2d(lower[0]..upper[0], lower[1]..upper[1])
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(5)
                .y_labels(5)
                .draw()
                .map_err(|e| e.to_string())?;
            chart
                // A point without a value (a particle never reached) is left blank.
                .draw_series(
                    (panel.points.iter().enumerate())
                        .filter(|(_, v)| v[2].is_finite())
                        .map(|(k, v)| {
                            let side = cell(k);
                            let half = [side[0] / 2.0, side[1] / 2.0];
                            let t = if diverging {
                                0.5 + v[2] / (2.0 * scale)
                            } else {
                                v[2] / scale
                            };
                            Rectangle::new(
                                [
                                    (v[0] - half[0], v[1] - half[1]),
                                    (v[0] + half[0], v[1] + half[1]),
                                ],
                                colour(t, diverging).filled(),
                            )
                        }),
                )
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())
    })
}
