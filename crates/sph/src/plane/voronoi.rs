//! Voronoi volumes of a planar cloud, clipped to its rectangle: ω_i = |V_i ∩ Ω| with
//! V_i = {x : |x − x_i| ≤ |x − x_j| for all j}.
//!
//! The tessellation is the dual of the Delaunay triangulation of the `spade` crate (robust
//! predicates; Stötzel et al.). Clipping needs no polygon clipping: the particles near a wall
//! or an open side are mirrored across it (and across both sides at a corner), and near a
//! periodic side shifted by the period, before triangulating. The bisector between a
//! particle and its mirror image is the side itself, so each real particle's cell in the
//! extended cloud is exactly its cell clipped to the rectangle (or wrapped around a periodic
//! side). Its area is the shoelace formula over its Voronoi vertices, the circumcentres of
//! the Delaunay triangles around it in counterclockwise order.
//!
//! Computed in f64 from the f64 positions, like the neighbour search, then held exactly in
//! the run's type: the same volumes at every precision. They tile the rectangle: Σ ω_i is its
//! area to f64 round-off, which is checked.

use super::geometry::{AxisBoundary, GeometryError, PlanarParticles, Rectangle};
use spade::handles::FixedVertexHandle;
use spade::{DelaunayTriangulation, Point2, Triangulation};
use wbsph_real::Real;

/// What a planar cloud's volumes ω_i are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum PlanarVolumes {
    /// The lattice cell Δx Δy for every particle (or the volumes given with the positions).
    #[default]
    Uniform,
    /// The Voronoi cells of the positions, clipped to the rectangle.
    Voronoi,
}

impl PlanarVolumes {
    /// `uniform` or `voronoi`.
    pub fn name(&self) -> &'static str {
        match self {
            PlanarVolumes::Uniform => "uniform",
            PlanarVolumes::Voronoi => "voronoi",
        }
    }
}

impl core::str::FromStr for PlanarVolumes {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "uniform" => Ok(PlanarVolumes::Uniform),
            "voronoi" => Ok(PlanarVolumes::Voronoi),
            other => Err(format!(
                "unknown planar volumes `{other}` (expected uniform or voronoi)"
            )),
        }
    }
}

/// The Voronoi volumes of `particles` clipped to `domain` (see the module's documentation).
/// Errors name two coincident particles, or report a tessellation whose cells do not tile
/// the rectangle (which the images make impossible short of a bug).
pub fn voronoi_volumes<T: Real>(
    particles: &PlanarParticles<T>,
    domain: &Rectangle<T>,
) -> Result<Vec<T>, GeometryError> {
    let n = particles.len();
    let points: Vec<[f64; 2]> = particles
        .positions()
        .iter()
        .map(|p| [p.x.as_f64(), p.y.as_f64()])
        .collect();
    let lower = [domain.lower[0].as_f64(), domain.lower[1].as_f64()];
    let upper = [domain.upper[0].as_f64(), domain.upper[1].as_f64()];
    let area = (upper[0] - lower[0]) * (upper[1] - lower[1]);
    // Images within `band` of a side: three mean spacings first, then wider if a cell was
    // not closed by them (a large gap in the cloud), up to the whole rectangle.
    let spacing = (area / n as f64).sqrt();
    let mut band = 3.0 * spacing;
    loop {
        let whole = (0..2).all(|axis| band >= upper[axis] - lower[axis]);
        // Too few images leave a cell open, reaching past a wall, or (across a periodic
        // side) too large: the areas then do not sum to the rectangle's.
        let volumes = cells(&points, domain.boundaries, lower, upper, band)?;
        let total: Option<f64> = volumes.as_ref().map(|v| v.iter().sum());
        match (volumes, total) {
            (Some(volumes), Some(total)) if (total - area).abs() <= 1e-9 * area => {
                return Ok(volumes.into_iter().map(T::from_f64_rounded).collect());
            }
            (_, total) if whole => {
                return Err(GeometryError::Tessellation {
                    reason: match total {
                        Some(total) => {
                            format!("the cells' areas sum to {total}, not the rectangle's {area}")
                        }
                        None => "a cell is not closed even with every particle imaged".to_owned(),
                    },
                })
            }
            _ => band *= 2.0,
        }
    }
}

/// The clipped cell areas with images within `band` of the sides; `None` if some cell was
/// not closed by them.
fn cells(
    points: &[[f64; 2]],
    boundaries: [AxisBoundary; 2],
    lower: [f64; 2],
    upper: [f64; 2],
    band: f64,
) -> Result<Option<Vec<f64>>, GeometryError> {
    let n = points.len();
    let mut sites: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p[0], p[1])).collect();
    for p in points {
        // Per axis: the coordinates of this particle's images (none, one or two).
        let images: [Vec<(f64, bool)>; 2] = core::array::from_fn(|axis| {
            let (a, b, v) = (lower[axis], upper[axis], p[axis]);
            let mut out = vec![(v, false)];
            let periodic = boundaries[axis] == AxisBoundary::Periodic;
            if v - a < band {
                out.push((if periodic { v + (b - a) } else { 2.0 * a - v }, true));
            }
            if b - v < band {
                out.push((if periodic { v - (b - a) } else { 2.0 * b - v }, true));
            }
            out
        });
        for &(x, moved_x) in &images[0] {
            for &(y, moved_y) in &images[1] {
                if moved_x || moved_y {
                    sites.push(Point2::new(x, y));
                }
            }
        }
    }
    let total = sites.len();
    let triangulation: DelaunayTriangulation<Point2<f64>> =
        DelaunayTriangulation::bulk_load_stable(sites).map_err(|e| {
            GeometryError::Tessellation {
                reason: format!("the Delaunay triangulation failed: {e}"),
            }
        })?;
    if triangulation.num_vertices() < total {
        return Err(coincident(points));
    }
    let mut volumes = Vec::with_capacity(n);
    for (i, &[px, py]) in points.iter().enumerate() {
        let vertex = triangulation.vertex(FixedVertexHandle::from_index(i));
        let mut corners = Vec::new();
        for edge in vertex.out_edges() {
            match edge.face().as_inner() {
                Some(face) => corners.push(face.circumcenter()),
                None => return Ok(None),
            }
        }
        // Shoelace over the counterclockwise Voronoi vertices, relative to the site.
        let mut twice = 0.0;
        for k in 0..corners.len() {
            let (a, b) = (corners[k], corners[(k + 1) % corners.len()]);
            twice += (a.x - px) * (b.y - py) - (b.x - px) * (a.y - py);
        }
        // A cell reaching beyond the band's images is not the clipped one.
        let outside = corners.iter().any(|c| {
            let c = [c.x, c.y];
            (0..2).any(|axis| {
                let slack = 1e-9 * (upper[axis] - lower[axis]);
                boundaries[axis] != AxisBoundary::Periodic
                    && (c[axis] < lower[axis] - slack || c[axis] > upper[axis] + slack)
            })
        });
        if outside {
            return Ok(None);
        }
        volumes.push(twice / 2.0);
    }
    Ok(Some(volumes))
}

/// The first two particles at the same f64 position.
fn coincident(points: &[[f64; 2]]) -> GeometryError {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        (points[a][0], points[a][1])
            .partial_cmp(&(points[b][0], points[b][1]))
            .expect("finite positions")
    });
    for w in order.windows(2) {
        if points[w[0]] == points[w[1]] {
            let (first, second) = (w[0].min(w[1]), w[0].max(w[1]));
            return GeometryError::Coincident {
                first,
                second,
                x: points[first][0].to_string(),
                y: points[first][1].to_string(),
            };
        }
    }
    GeometryError::Tessellation {
        reason: "a particle coincides with an image of another across a side".to_owned(),
    }
}
