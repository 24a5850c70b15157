//! A particle's neighbourhood as a set of offsets d_j = x_j − x_i: whether it surrounds the
//! particle, and how far the particle is from the edge of their convex hull. Both are exact
//! up to the rounding of the cross products, and turn with the cloud: a quarter turn maps
//! every cross product to the same value (its two products swap, or change sign together).

use nalgebra::Vector2;
use wbsph_real::Real;

/// a × b = a_x b_y − a_y b_x.
fn cross<T: Real>(a: &Vector2<T>, b: &Vector2<T>) -> T {
    a.x.clone() * &b.y - b.x.clone() * &a.y
}

/// b − a.
fn difference<T: Real>(a: &Vector2<T>, b: &Vector2<T>) -> Vector2<T> {
    Vector2::new(b.x.clone() - &a.x, b.y.clone() - &a.y)
}

/// Whether 0 lies strictly inside the convex hull of `offsets`: no closed half-plane through
/// 0 holds them all. If one did, turning its boundary until it meets an offset d_k gives
/// one whose boundary is the line of d_k, so it is enough to try the 2n half-planes
/// bounded by the lines of the offsets: O(n²).
pub(crate) fn strictly_surrounded<T: Real>(offsets: &[Vector2<T>]) -> bool {
    let zero = T::zero();
    !offsets.is_empty()
        && offsets.iter().all(|k| {
            let (mut left, mut right) = (false, false);
            for d in offsets {
                let c = cross(k, d);
                left |= c > zero;
                right |= c < zero;
            }
            left && right
        })
}

/// ρ = min over unit e of max_j e·d_j: the distance from 0 to the boundary of the convex
/// hull of `offsets`, which must surround 0 strictly ([`strictly_surrounded`]). Every
/// vector s with s·d_j ≥ −m for all j then has |s| ≤ m/ρ (take e = −s/|s|).
///
/// The hull by Graham's scan over the offsets sorted by angle (exact comparisons: half-plane
/// first, then the sign of a cross product), started at the farthest offset (a vertex);
/// offsets on an edge are dropped. ρ is the smallest distance from 0 to an edge's line,
/// (a × b)/|b − a| for consecutive vertices a, b.
pub(crate) fn inner_radius<T: Real>(offsets: &[Vector2<T>]) -> T {
    let zero = T::zero();
    let upper = |d: &Vector2<T>| d.y > zero || (d.y == zero && d.x > zero);
    let mut sorted: Vec<&Vector2<T>> = offsets.iter().collect();
    sorted.sort_by(|a, b| {
        use core::cmp::Ordering;
        match (upper(a), upper(b)) {
            (true, false) => Ordering::Less,
            (false, true) => Ordering::Greater,
            _ => {
                let c = cross(*a, *b);
                if c > zero {
                    Ordering::Less
                } else if c < zero {
                    Ordering::Greater
                } else {
                    Ordering::Equal
                }
            }
        }
    });
    let norm2 = |d: &Vector2<T>| d.x.square() + d.y.square();
    let start = (0..sorted.len())
        .reduce(|best, k| {
            if norm2(sorted[k]) > norm2(sorted[best]) {
                k
            } else {
                best
            }
        })
        .expect("a surrounded particle has neighbours");
    sorted.rotate_left(start);
    let mut hull: Vec<&Vector2<T>> = Vec::with_capacity(sorted.len());
    // Once around, then the start again to close the cycle.
    for &p in sorted.iter().chain(core::iter::once(&sorted[0])) {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            let turn = cross(&difference(a, b), &difference(b, p));
            if turn > zero {
                break;
            }
            hull.pop();
        }
        hull.push(p);
    }
    // The last vertex is the start again: the edges are the consecutive vertices.
    (hull.windows(2))
        .map(|w| {
            let edge = difference(w[0], w[1]);
            cross(w[0], w[1]) / (edge.x.square() + edge.y.square()).sqrt()
        })
        .reduce(|a, b| a.min(b))
        .expect("a surrounding hull has edges")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    #[test]
    fn surround_needs_every_side() {
        let ring = [v(1.0, 0.0), v(0.0, 1.0), v(-1.0, 0.0), v(0.0, -1.0)];
        assert!(strictly_surrounded(&ring));
        // Three of them: 0 is on the hull's edge.
        assert!(!strictly_surrounded(&ring[..3]));
        assert!(!strictly_surrounded(&[v(1.0, 0.0), v(-1.0, 0.0)]));
        assert!(!strictly_surrounded::<f64>(&[]));
        assert!(strictly_surrounded(&[
            v(1.0, 0.1),
            v(-1.0, 1.0),
            v(-1.0, -1.0)
        ]));
    }

    /// The square of half-side 1 with points on its edges and inside: ρ = 1; turned by a
    /// quarter turn, the same bits.
    #[test]
    fn inner_radius_of_a_square_with_points_on_its_edges() {
        let mut offsets = Vec::new();
        for x in -2..=2 {
            for y in -2..=2 {
                if (x, y) != (0, 0) {
                    offsets.push(v(x as f64 * 0.5, y as f64 * 0.5));
                }
            }
        }
        assert_eq!(inner_radius(&offsets), 1.0);
        let turned: Vec<_> = offsets.iter().map(|d| v(-d.y, d.x)).collect();
        assert_eq!(inner_radius(&turned), 1.0);
        // A triangle: the distance to its nearest edge, from (2, 0) to (−1, ±1): 2/√10.
        let tri = [v(2.0, 0.0), v(-1.0, 1.0), v(-1.0, -1.0)];
        assert!((inner_radius(&tri) - 2.0 / 10f64.sqrt()).abs() < 1e-15);
        let skew = [v(3.0, 0.0), v(0.0, 1.0), v(-1.0, 0.0), v(0.0, -2.0)];
        // Nearest edge: from (0, 1) to (−1, 0), at 1/√2.
        assert!((inner_radius(&skew) - 0.5f64.sqrt()).abs() < 1e-15);
    }
}
