//! Line and point plots, written as SVG and PNG (each whole or not at all).
//!
//! Text needs a TrueType font: `WBSPH_FONT` if set, else DejaVu Sans from the usual system
//! locations (Debian: package fonts-dejavu-core).

use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A solid line.
    Line,
    /// A dashed-looking line drawn thinner (reference curves).
    Thin,
    /// Points.
    Points,
    /// Points joined by a line.
    LinePoints,
}

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub mark: Mark,
}

impl Series {
    /// A series from parallel x and y slices.
    pub fn new(label: impl Into<String>, x: &[f64], y: &[f64], mark: Mark) -> Self {
        Self {
            label: label.into(),
            points: x.iter().cloned().zip(y.iter().cloned()).collect(),
            mark,
        }
    }
}

/// One panel.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis (non-positive values are clipped to the axis floor).
    pub log_y: bool,
    /// The curves.
    pub series: Vec<Series>,
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(0, 0, 0),
];

pub(crate) fn font_ready() -> Result<(), String> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        let candidates: Vec<PathBuf> = std::env::var_os("WBSPH_FONT")
            .map(PathBuf::from)
            .into_iter()
            .chain(
                [
                    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                    "/usr/share/fonts/TTF/DejaVuSans.ttf",
                    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
                ]
                .map(PathBuf::from),
            )
            .collect();
        let path = candidates.iter().find(|p| p.exists()).ok_or_else(|| {
            "no TrueType font found: install fonts-dejavu-core or set WBSPH_FONT".to_owned()
        })?;
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            Box::leak(bytes.into_boxed_slice()),
        )
        .map_err(|_| format!("{}: not a usable font", path.display()))
    })
    .clone()
}

/// Tick text: powers of ten on log axes, short decimals otherwise.
fn tick(v: f64, log: bool) -> String {
    if log {
        let decade = v.round();
        if (v - decade).abs() < 1e-6 {
            format!("1e{decade}")
        } else {
            format!("{:.1e}", 10f64.powf(v))
        }
    } else if v != 0.0 && (v.abs() < 1e-2 || v.abs() >= 1e4) {
        format!("{v:.1e}")
    } else {
        format!("{}", (v * 1e4).round() / 1e4)
    }
}

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { (1e-20, 1.0) } else { (0.0, 1.0) };
    }
    if log {
        (lo / 2.0, hi * 2.0)
    } else {
        let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    }
}

/// log10 of positive values; non-positive ones go to `floor` (the axis bottom).
fn to_axis(v: f64, log: bool, floor: f64) -> f64 {
    if !log {
        v
    } else if v > 0.0 {
        v.log10()
    } else {
        floor
    }
}

/// Logarithmic axes are drawn as linear axes of log10 values with "1e…" ticks: plotters'
/// own log scale labels nothing over the 300 decades of the precision sweep.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0)),
        panel.log_x,
    );
    let (y0, y1) = range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1)),
        panel.log_y,
    );
    let axis = |lo: f64, hi: f64, log: bool| {
        if log {
            (lo.log10(), hi.log10())
        } else {
            (lo, hi)
        }
    };
    let (x0, x1) = axis(x0, x1, panel.log_x);
    let (y0, y1) = axis(y0, y1, panel.log_y);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .y_labels(12)
        .y_label_formatter(&|v| tick(*v, panel.log_y))
        .x_label_formatter(&|v| tick(*v, panel.log_x))
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, s) in panel.series.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        let points: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|&(x, y)| (to_axis(x, panel.log_x, x0), to_axis(y, panel.log_y, y0)))
            .collect();
        let width = if s.mark == Mark::Thin { 1 } else { 2 };
        let legend = |c: RGBColor| {
            move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
        };
        if matches!(s.mark, Mark::Line | Mark::Thin | Mark::LinePoints) {
            chart
                .draw_series(LineSeries::new(points.clone(), color.stroke_width(width)))
                .map_err(|e| e.to_string())?
                .label(s.label.as_str())
                .legend(legend(color));
        }
        if matches!(s.mark, Mark::Points | Mark::LinePoints) {
            let drawn = chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(|e| e.to_string())?;
            if s.mark == Mark::Points {
                drawn.label(s.label.as_str()).legend(legend(color));
            }
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

fn draw_all<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    panels: &[Panel],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((1, panels.len()));
    for (area, panel) in areas.iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Draws `panels` side by side into `stem.svg` and `stem.png`.
pub fn draw(stem: &Path, panels: &[Panel]) -> Result<(), PlotError> {
    let size = (640 * panels.len() as u32, 480);
    for extension in ["svg", "png"] {
        crate::write_whole(&stem.with_extension(extension), |temporary| {
            if extension == "svg" {
                draw_all(SVGBackend::new(temporary, size).into_drawing_area(), panels)
            } else {
                draw_all(
                    BitMapBackend::new(temporary, size).into_drawing_area(),
                    panels,
                )
            }
        })?;
    }
    Ok(())
}
