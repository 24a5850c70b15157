//! Initial states of one's own in the plane: regions (rectangles, discs, polygons), each with
//! its own free-surface level or depth and velocity, laid over a base state, later regions
//! winning: the dam breaks, reservoirs and ponds of flood studies. Every number is in the
//! run's type, so a region at 113 bits is the region as written, not its f64 rounding.

use nalgebra::Vector2;
use wbsph_real::Real;

/// A region's shape was given wrong: the field, its value, and what it must satisfy.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field} = {value}: {requirement}")]
pub struct RegionError {
    /// The field (`lower`, `radius`, `vertices`, `depth`, ...).
    pub field: &'static str,
    /// Its value, at full precision.
    pub value: String,
    /// What it must satisfy.
    pub requirement: &'static str,
}

/// Where a region lies. A point on a shape's edge is inside a rectangle and a disc (closed
/// sets); for a polygon it is decided by the crossing rule below, so that two polygons
/// that share an edge never both or neither hold a point of it.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape<T> {
    /// [x₀, x₁] × [y₀, y₁].
    Rectangle {
        /// (x₀, y₀).
        lower: Vector2<T>,
        /// (x₁, y₁).
        upper: Vector2<T>,
    },
    /// |p − c| ≤ r.
    Disc {
        /// c.
        centre: Vector2<T>,
        /// r > 0.
        radius: T,
    },
    /// A simple or self-intersecting polygon, by the even–odd (crossing-number) rule:
    /// p is inside when a ray from p towards +x crosses the edges an odd number of times,
    /// an edge (a, b) counting when min(a_y, b_y) ≤ p_y < max(a_y, b_y) (half-open, so a
    /// vertex on the ray counts once).
    Polygon(Vec<Vector2<T>>),
}

fn finite<T: Real>(field: &'static str, p: &Vector2<T>) -> Result<(), RegionError> {
    if p.x.is_finite() && p.y.is_finite() {
        Ok(())
    } else {
        Err(RegionError {
            field,
            value: format!("({}, {})", p.x, p.y),
            requirement: "must be finite",
        })
    }
}

impl<T: Real> Shape<T> {
    /// The rectangle [lower, upper], checked: finite corners, lower < upper on each axis.
    pub fn rectangle(lower: Vector2<T>, upper: Vector2<T>) -> Result<Self, RegionError> {
        finite("lower", &lower)?;
        finite("upper", &upper)?;
        if !(lower.x < upper.x && lower.y < upper.y) {
            return Err(RegionError {
                field: "upper",
                value: format!("({}, {})", upper.x, upper.y),
                requirement: "must exceed lower on both axes",
            });
        }
        Ok(Self::Rectangle { lower, upper })
    }

    /// The disc of `centre` and `radius`, checked: finite centre, 0 < radius < ∞.
    pub fn disc(centre: Vector2<T>, radius: T) -> Result<Self, RegionError> {
        finite("centre", &centre)?;
        if !(radius.is_finite() && radius.gt_zero()) {
            return Err(RegionError {
                field: "radius",
                value: radius.to_string(),
                requirement: "must be positive and finite",
            });
        }
        Ok(Self::Disc { centre, radius })
    }

    /// The polygon of `vertices` (in order, not repeating the first), checked: at least
    /// three, all finite.
    pub fn polygon(vertices: Vec<Vector2<T>>) -> Result<Self, RegionError> {
        if vertices.len() < 3 {
            return Err(RegionError {
                field: "vertices",
                value: format!("{} vertices", vertices.len()),
                requirement: "a polygon needs at least 3",
            });
        }
        for v in &vertices {
            finite("vertices", v)?;
        }
        Ok(Self::Polygon(vertices))
    }

    /// Whether `p` lies in the shape (see the variants for the edges).
    pub fn contains(&self, p: &Vector2<T>) -> bool {
        match self {
            Shape::Rectangle { lower, upper } => {
                lower.x <= p.x && p.x <= upper.x && lower.y <= p.y && p.y <= upper.y
            }
            Shape::Disc { centre, radius } => {
                let dx = p.x.clone() - &centre.x;
                let dy = p.y.clone() - &centre.y;
                dx.square() + dy.square() <= radius.square()
            }
            Shape::Polygon(vertices) => {
                let mut inside = false;
                let n = vertices.len();
                for k in 0..n {
                    let (a, b) = (&vertices[k], &vertices[(k + 1) % n]);
                    if (a.y <= p.y) != (b.y <= p.y) {
                        // The edge crosses the line y = p_y at x_c; count it when x_c > p_x.
                        let t = (p.y.clone() - &a.y) / (b.y.clone() - &a.y);
                        let x_crossing = a.x.clone() + t * (b.x.clone() - &a.x);
                        if p.x < x_crossing {
                            inside = !inside;
                        }
                    }
                }
                inside
            }
        }
    }
}

/// What a region sets inside it.
#[derive(Debug, Clone, PartialEq)]
pub enum Fill<T> {
    /// The free surface H = L: h = max(0, L − Z).
    Level(T),
    /// The depth h = d ≥ 0 (0: dry).
    Depth(T),
}

/// One region of an initial state: its shape, what it fills and the velocity (u, v) of its
/// water (q = h u).
#[derive(Debug, Clone, PartialEq)]
pub struct Region<T> {
    /// Where.
    pub shape: Shape<T>,
    /// Level or depth.
    pub fill: Fill<T>,
    /// (u, v).
    pub velocity: [T; 2],
}

impl<T: Real> Region<T> {
    /// A region, checked: a finite level, a finite non-negative depth, a finite velocity.
    pub fn new(shape: Shape<T>, fill: Fill<T>, velocity: [T; 2]) -> Result<Self, RegionError> {
        match &fill {
            Fill::Level(l) if !l.is_finite() => {
                return Err(RegionError {
                    field: "level",
                    value: l.to_string(),
                    requirement: "must be finite",
                })
            }
            Fill::Depth(d) if !(d.is_finite() && *d >= T::zero()) => {
                return Err(RegionError {
                    field: "depth",
                    value: d.to_string(),
                    requirement: "must be finite and not negative",
                })
            }
            _ => {}
        }
        for (field, u) in ["u", "v"].into_iter().zip(&velocity) {
            if !u.is_finite() {
                return Err(RegionError {
                    field,
                    value: u.to_string(),
                    requirement: "must be finite",
                });
            }
        }
        Ok(Self {
            shape,
            fill,
            velocity,
        })
    }

    /// (h, q) of this region at a particle at p over the bottom z: h from the fill, q = h u.
    pub fn state_at(&self, z: &T) -> (T, [T; 2]) {
        let h = match &self.fill {
            Fill::Level(level) => (level.clone() - z).max(T::zero()),
            Fill::Depth(depth) => depth.clone(),
        };
        let q = [h.clone() * &self.velocity[0], h.clone() * &self.velocity[1]];
        (h, q)
    }
}

/// Lays `regions` over the state (h, q) at the particles `positions` over the bottom
/// `bottom`: each particle takes the state of the last region that contains it, and keeps
/// its own if none does. Returns the particles each region took (for the reader's summary:
/// a region that took none is probably misplaced).
pub fn lay_regions<T: Real>(
    regions: &[Region<T>],
    positions: &[Vector2<T>],
    bottom: &[T],
    h: &mut [T],
    q: &mut [Vec<T>; 2],
) -> Vec<usize> {
    let mut taken = vec![0; regions.len()];
    for (i, p) in positions.iter().enumerate().take(h.len()) {
        if let Some(k) = regions.iter().rposition(|r| r.shape.contains(p)) {
            let (depth, discharge) = regions[k].state_at(&bottom[i]);
            h[i] = depth;
            let [qx, qy] = discharge;
            q[0][i] = qx;
            q[1][i] = qy;
            taken[k] += 1;
        }
    }
    taken
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    #[test]
    fn shapes_hold_their_points_and_their_closed_edges() {
        let r = Shape::rectangle(v(0.0, 0.0), v(2.0, 1.0)).unwrap();
        assert!(r.contains(&v(1.0, 0.5)) && r.contains(&v(2.0, 1.0)));
        assert!(!r.contains(&v(2.0 + 1e-12, 0.5)));
        let d = Shape::disc(v(1.0, 1.0), 0.5).unwrap();
        assert!(d.contains(&v(1.5, 1.0)) && !d.contains(&v(1.36, 1.36)));
        // An L-shaped polygon: its notch is outside.
        let l = Shape::polygon(vec![
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 1.0),
            v(1.0, 1.0),
            v(1.0, 2.0),
            v(0.0, 2.0),
        ])
        .unwrap();
        assert!(l.contains(&v(0.5, 1.5)) && l.contains(&v(1.5, 0.5)));
        assert!(!l.contains(&v(1.5, 1.5)) && !l.contains(&v(-0.1, 0.5)));
        // A ray through a vertex (y = 1 at (2, 1) and (1, 1)) counts it once.
        assert!(l.contains(&v(0.5, 1.0)));
    }

    #[test]
    fn two_polygons_sharing_an_edge_split_its_points() {
        let left = Shape::polygon(vec![v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)]);
        let right = Shape::polygon(vec![v(1.0, 0.0), v(2.0, 0.0), v(2.0, 1.0), v(1.0, 1.0)]);
        let (left, right) = (left.unwrap(), right.unwrap());
        for y in [0.0, 0.25, 0.5, 0.999] {
            let p = v(1.0, y);
            assert!(left.contains(&p) != right.contains(&p), "y = {y}");
        }
    }

    #[test]
    fn bad_shapes_and_fills_name_the_field_and_value() {
        let e = Shape::rectangle(v(1.0, 0.0), v(0.0, 1.0)).unwrap_err();
        assert_eq!(e.field, "upper");
        assert_eq!(Shape::disc(v(0.0, 0.0), -1.0).unwrap_err().field, "radius");
        assert_eq!(
            Shape::disc(v(f64::NAN, 0.0), 1.0).unwrap_err().field,
            "centre"
        );
        assert_eq!(
            Shape::polygon(vec![v(0.0, 0.0), v(1.0, 0.0)])
                .unwrap_err()
                .field,
            "vertices"
        );
        let disc = Shape::disc(v(0.0, 0.0), 1.0).unwrap();
        let e = Region::new(disc.clone(), Fill::Depth(-0.5), [0.0, 0.0]).unwrap_err();
        assert_eq!((e.field, e.value.as_str()), ("depth", "-0.5"));
        let e = Region::new(disc, Fill::Level(1.0), [0.0, f64::INFINITY]).unwrap_err();
        assert_eq!(e.field, "v");
    }

    #[test]
    fn later_regions_win_and_levels_leave_high_ground_dry() {
        let positions = [v(0.5, 0.5), v(1.5, 0.5), v(2.5, 0.5)];
        let bottom = [0.0, 0.0, 3.0];
        let mut h = vec![0.1; 3];
        let mut q = [vec![0.0; 3], vec![0.0; 3]];
        let everywhere = Shape::rectangle(v(0.0, 0.0), v(3.0, 1.0)).unwrap();
        let middle = Shape::rectangle(v(1.0, 0.0), v(2.0, 1.0)).unwrap();
        let regions = [
            Region::new(everywhere, Fill::Level(2.0), [1.0, 0.0]).unwrap(),
            Region::new(middle, Fill::Depth(0.25), [0.0, -2.0]).unwrap(),
        ];
        let taken = lay_regions(&regions, &positions, &bottom, &mut h, &mut q);
        assert_eq!(taken, vec![2, 1]);
        assert_eq!(h, vec![2.0, 0.25, 0.0]);
        assert_eq!(q[0], vec![2.0, 0.0, 0.0]);
        assert_eq!(q[1], vec![0.0, -0.5, 0.0]);
    }
}
