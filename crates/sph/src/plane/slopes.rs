//! The slopes of `sph-hr2` in the plane: least-squares gradients limited so that every face
//! state lies between the particle's value and the pair's middle, their mirror images at the
//! ghosts, and the CFL length under which the face states keep h ≥ 0.

use super::hull::inner_radius;
use super::{PlanarCloud, PlanarPair, Plane, PlaneAround};
use crate::schemes::{SlopeGeometry, SlopeNode, Slopes};
use crate::sweep::{offsets_around, GroupedSweep};
use crate::OperatorError;
use nalgebra::Vector2;
use rayon::prelude::*;
use wbsph_real::Real;

/// The variables with slopes: h, H, u_x, u_y.
const VARIABLES: usize = 4;

/// `sph-hr2` in the plane ([`SphHr2`](crate::SphHr2) with the pair's offset d_ij = x_j − x_i,
/// the minimum image across periodic sides).
///
/// **Slopes.** At every real particle i strictly surrounded by its neighbours (0 inside the
/// convex hull of its offsets d_ij; with mirror ghosts every particle is), for v = h, H, u_x,
/// u_y (u desingularized), the weighted least-squares gradient
///
/// σ_i^v = G_i⁻¹ Σ_j c_ij d_ij (v_j − v_i),   G_i = Σ_j c_ij d_ij d_ijᵀ,
///
/// exact for linear fields, then limited (Barth & Jespersen 1989): s_i^v = φ_i^v σ_i^v with
/// the largest φ ∈ [0, 1] such that every face state v_i + φ σ·d_ij/2 lies within the
/// neighbours' range [v_i + m_i, v_i + M_i], m_i = min(0, min_j (v_j − v_i)),
/// M_i = max(0, max_j (v_j − v_i)):
///
/// φ_i^v = min(1, min_j r_j),  r_j = 2M_i/(σ·d_ij) if σ·d_ij > 0, 2m_i/(σ·d_ij) if σ·d_ij < 0.
///
/// (Bounding each face by its own pair's middle instead zeroes the slope wherever a
/// neighbour lies on a level line of the field, where rounding picks the sign of σ·d_ij.)
/// A particle that is not surrounded gets no slope (first order there). The
/// face states are those of the line, v^f = v + s·d/2 clamped to the interval between v and
/// the pair's middle. All sums run in the gather's quarter-turn order, so a quarter-turned
/// lattice gives the turned slopes bit for bit.
///
/// **Ghosts** take their source's slopes mirrored: s_g = M s_k for h and H, and
/// ±M s_k for a velocity component negated by the wall (M flips the mirrored axes).
///
/// **Lake at rest**, wet or dry at each particle. At a wet particle no neighbour has a lower
/// H (wet ones are level with it, dry ones above the water), so m_i = 0 and the limiter asks
/// φ σ·d_ij ≥ 0 for every j; a surrounded particle has some d_ij on each side of any
/// direction, so s^H = 0 and H^f = H (to the rounding of H = h + Z). A dry particle has
/// h_j ≥ h_i = 0, so s^h = 0 and h^f = 0 on all its pairs, and its H face lies between its
/// own H = Z, above the water, and the pair's middle (the clamp). From there the line's
/// argument holds pair by pair, along n_LR: each side's momentum term is g/2 h_K² n_LR, their
/// sum −g h_i² S_i with the vector row sum S_i = Σ_j c_ij n_ij (zero on lattices with mirror
/// ghosts, and to round-off with corrected weights), and a dry particle exchanges nothing
/// and stays exactly dry.
///
/// **Positivity** (h ≥ 0 after every Euler step, so after every SSP-RK step) holds under
///
/// Δt λ ≤ ½ δ₂,   δ₂ = min_i ω_i / K_i,   K_i = C_i + M_i / ρ_i,
///
/// with C_i = Σ_j c_ij, M_i = max over unit e of Σ_j c_ij (e·d_ij)⁺ (the largest half-plane
/// moment of the weights) and ρ_i the distance from x_i to the boundary of the convex hull
/// of its neighbours (K_i = C_i where i has no slope). On square lattices δ₂ ≈ 0.74 δ of
/// `sph-hr` at ℓ = Δx and 0.82 δ at 1.3 Δx (the step counts of `wbsph run lake-at-rest-2d
/// --t-end 1`: 76 against 56, 57 against 47).
/// *Proof.* Every h_j ≥ 0, so m_i ≥ −h_i and the limiter gives s·d_ij ≥ 2m_i ≥ −2h_i for
/// every j, hence |s| ≤ 2h_i/ρ_i (take the direction −s/|s|: some d_ij has a component
/// ≥ ρ_i along it). The clamp keeps every face depth ≥ 0 and h_ij^f − h_i ≤ (s·d_ij/2)⁺
/// (it only moves a value towards h_i or to the middle below it), so
/// Σ_j c_ij h_ij^f ≤ h_i C_i + ½ |s| M_i ≤ h_i K_i. A positivity preserving flux takes at most
/// 2c_ij λ h_ij* ≤ 2c_ij λ h_ij^f from i through a pair, so
/// ω_i h_i^{n+1} ≥ h_i (ω_i − 2 Δt λ K_i) ≥ 0. Nothing is clipped.
impl SlopeGeometry for Plane {
    fn limited_slopes<T: Real>(nodes: &mut [SlopeNode<T, Plane>], around: PlaneAround<'_, T>) {
        let cloud = around.cloud;
        let real = cloud.real_len();
        // Each particle's slopes read only its neighbours' values: computed apart (on
        // rayon's pool for large clouds, the same bits in any order), then stored.
        let read = &*nodes;
        let slopes: Vec<Slopes<T, Plane>> = if real >= PARALLEL_SLOPES {
            (0..real)
                .into_par_iter()
                .map_init(Vec::new, |buffer, i| {
                    particle_slopes(read, around, i, buffer)
                })
                .collect()
        } else {
            let mut buffer = Vec::new();
            (0..real)
                .map(|i| particle_slopes(read, around, i, &mut buffer))
                .collect()
        };
        for (node, slopes) in nodes.iter_mut().zip(slopes) {
            node.slopes = slopes;
        }
        for (g, image) in cloud.images().iter().enumerate() {
            let mut slopes = nodes[image.source].slopes.clone();
            for v in 0..VARIABLES {
                let slope = slopes_of(&mut slopes, v);
                for (axis, s) in slope.iter_mut().enumerate() {
                    // The value's sign (a velocity component a wall negates) times the
                    // mirror of the axis.
                    let value_flipped = v >= 2 && image.reflect[v - 2];
                    if value_flipped != image.flip[axis] {
                        s.negate();
                    }
                }
            }
            nodes[real + g].slopes = slopes;
        }
    }

    /// Nothing past the weights' signs: a particle that is not surrounded has no slope.
    fn check_slopes<T: Real>(
        _cloud: &PlanarCloud<T>,
        _pairs: &[PlanarPair<T>],
    ) -> Result<(), OperatorError> {
        Ok(())
    }

    /// δ₂ = min_i ω_i / (C_i + M_i/ρ_i) (see above), sums in the gather's order.
    fn positivity_length<T: Real>(
        cloud: &PlanarCloud<T>,
        pairs: &[PlanarPair<T>],
        sweep: &GroupedSweep,
    ) -> T {
        let around = PlaneAround {
            cloud,
            pairs,
            sweep,
        };
        (0..cloud.real_len())
            .map(|i| {
                let mut k = around.sum(i, |(p, _)| pairs[p].weight.clone());
                if around.surrounded(i) {
                    let offsets = offsets_around(sweep.plan(i), pairs);
                    k += &(largest_half_moment(&around, i, &offsets) / inner_radius(&offsets));
                }
                cloud.volumes()[i].clone() / &k
            })
            .reduce(|a, b| a.min(b))
            .expect("a cloud has real particles")
    }
}

/// M_i = max over unit e of Σ_j c_ij (e·d_ij)⁺, `offsets` being i's d_ij in its plan's order.
///
/// For e in an open arc between two directions normal to offsets, the set S of the j with
/// e·d_ij > 0 is fixed, and the sum e·V_S (V_S = Σ_{j∈S} c_ij d_ij) is largest at e along
/// V_S or at an end of the arc; either way M_i = max over these sets of |V_S|, and every
/// |V_S| ≤ M_i. The sets are read off at each normal e₀ = ±d_k⊥, turning either way
/// (t = ±e₀⊥): S = {e₀·d > 0} ∪ {e₀·d = 0, t·d > 0}. O(n²) per particle, at set-up.
fn largest_half_moment<T: Real>(
    around: &PlaneAround<'_, T>,
    i: usize,
    offsets: &[Vector2<T>],
) -> T {
    let zero = T::zero();
    let dot = |a: &[T; 2], d: &Vector2<T>| a[0].clone() * &d.x + a[1].clone() * &d.y;
    let mut largest = zero.clone();
    for d in offsets {
        for sign in [false, true] {
            // e₀ = ±d⊥ and the two ways of turning from it.
            let mut normal = [-d.y.clone(), d.x.clone()];
            if sign {
                normal = [d.y.clone(), -d.x.clone()];
            }
            for turn in [false, true] {
                let mut tangent = [-normal[1].clone(), normal[0].clone()];
                if turn {
                    tangent = [normal[1].clone(), -normal[0].clone()];
                }
                let [x, y] = around.sums::<2>(i, |j, side| {
                    let d = &offsets[j];
                    let along = dot(&normal, d);
                    let inside = along > zero || (along == zero && dot(&tangent, d) > zero);
                    if inside {
                        let c = &around.pairs[side.0].weight;
                        [c.clone() * &d.x, c.clone() * &d.y]
                    } else {
                        [T::zero(), T::zero()]
                    }
                });
                let length = (x.square() + y.square()).sqrt();
                if length > largest {
                    largest = length;
                }
            }
        }
    }
    largest
}

/// Real particles from which the slope pass runs on rayon's pool.
const PARALLEL_SLOPES: usize = 1024;

/// Particle `i`'s limited slopes (see [`Plane`'s `SlopeGeometry`](Plane)), `neighbours` a
/// buffer.
fn particle_slopes<T: Real>(
    nodes: &[SlopeNode<T, Plane>],
    around: PlaneAround<'_, T>,
    i: usize,
    neighbours: &mut Vec<(usize, [T; 2])>,
) -> Slopes<T, Plane> {
    let pairs = around.pairs;
    let zero = T::zero();
    let mut slopes = Slopes::<T, Plane>::zero();
    if around.surrounded(i) {
        let side = |(k, left): (usize, bool)| {
            let p = &pairs[k];
            if left {
                (p.right, [p.offset.x.clone(), p.offset.y.clone()])
            } else {
                (p.left, [-p.offset.x.clone(), -p.offset.y.clone()])
            }
        };
        let here = &nodes[i];
        // G = Σ c d dᵀ (xx, xy, yy), then Σ c d (v_j − v_i) for h, H, u_x, u_y.
        let [gxx, gxy, gyy, moments @ ..] = around.sums::<11>(i, |_, s| {
            let (j, [dx, dy]) = side(s);
            let c = &pairs[s.0].weight;
            let (cx, cy) = (c.clone() * &dx, c.clone() * &dy);
            let mut out: [T; 11] = core::array::from_fn(|_| T::zero());
            out[0] = cx.clone() * &dx;
            // c (d_x d_y): the same bits for the quarter-turned d.
            out[1] = c.clone() * (dx.clone() * &dy);
            out[2] = cy.clone() * &dy;
            for v in 0..VARIABLES {
                let difference = nodes[j].value(v).clone() - here.value(v);
                out[3 + 2 * v] = cx.clone() * &difference;
                out[4 + 2 * v] = cy.clone() * &difference;
            }
            out
        });
        neighbours.clear();
        neighbours.extend(around.sides(i).map(side));
        let det = gxx.clone() * &gyy - gxy.clone() * &gxy;
        for v in 0..VARIABLES {
            let (bx, by) = (&moments[2 * v], &moments[2 * v + 1]);
            let sx = (gyy.clone() * bx - gxy.clone() * by) / &det;
            let sy = (gxx.clone() * by - gxy.clone() * bx) / &det;
            // φ: the largest factor keeping every face v_i + φ σ·d/2 between the
            // neighbours' extremes (v_i included).
            let mut low = zero.clone();
            let mut high = zero.clone();
            for (j, _) in neighbours.iter() {
                let difference = nodes[*j].value(v).clone() - here.value(v);
                if difference < low {
                    low = difference;
                } else if difference > high {
                    high = difference;
                }
            }
            low.double();
            high.double();
            let mut factor = T::one();
            for (_, [dx, dy]) in neighbours.iter() {
                // The face's rise σ·d/2, doubled, against the doubled extremes.
                let rise = sx.clone() * dx + sy.clone() * dy;
                let bound = if rise > zero {
                    &high
                } else if rise < zero {
                    &low
                } else {
                    continue;
                };
                factor = factor.min(bound.clone() / rise);
            }
            *slopes_of(&mut slopes, v) = [sx * &factor, sy * &factor];
        }
    }
    slopes
}

/// The slope of variable `v` (h, H, u_x, u_y).
fn slopes_of<T: Real>(slopes: &mut Slopes<T, Plane>, v: usize) -> &mut [T; 2] {
    match v {
        0 => &mut slopes.depth,
        1 => &mut slopes.surface,
        _ => &mut slopes.velocity[v - 2],
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::setup;
    use super::*;
    use crate::plane::AxisBoundary;
    use crate::scheme::{NodeInput, PairScheme};
    use crate::SphHr2;
    #[cfg(feature = "mpfr")]
    use wbsph_real::Quad;
    use wbsph_riemann::FluxKind;

    /// Every node of `op` prepared from (h, q, z) and completed: the slopes the pair loop
    /// reads.
    fn slopes_of_state<T: Real>(
        op: &crate::plane::PlaneOperator<T, SphHr2<FluxKind>>,
        (h, qx, qy, z): (&[T], &[T], &[T], &[T]),
    ) -> Vec<SlopeNode<T, Plane>> {
        let scheme = op.scheme();
        let mut scratch = PairScheme::<T, Plane>::scratch(scheme);
        let positions = op.cloud().positions();
        let mut nodes = vec![PairScheme::<T, Plane>::node(scheme); positions.len()];
        for (i, node) in nodes.iter_mut().enumerate() {
            let input = NodeInput {
                depth: &h[i],
                discharge: [&qx[i], &qy[i]],
                bottom: &z[i],
                position: &positions[i],
            };
            scheme.prepare(&op.constants, node, input, &mut scratch);
        }
        let around = PlaneAround {
            cloud: &op.cloud,
            pairs: &op.pairs,
            sweep: &op.sweep,
        };
        scheme.complete(&mut nodes, around);
        nodes
    }

    /// On a periodic lattice (every particle surrounded, no ghosts) linear h, H and u get
    /// their exact gradients: least squares is exact for linear fields and the limiter lets
    /// them through (every face is then at the pair's middle or inside the neighbours'
    /// range). To round-off: the values (|v| ≤ 3) are rounded to ε|v|, so their differences
    /// over a spacing Δx = 1/12 carry 2ε|v|/Δx; the tolerance is 16 times that.
    fn linear_fields_keep_their_gradients<T: Real>() {
        let periodic = [AxisBoundary::Periodic; 2];
        let s = setup::<T>(12, 0.0, (13, 10), periodic, false, FluxKind::Hll);
        let op = s.op(SphHr2::new(s.flux));
        let real = op.cloud().real_len();
        let p = op.cloud().positions();
        // Linear about the centre, so the periodic wrap never sees a jump within a pair.
        let (a, b) = (T::from_ratio(1, 10), T::from_ratio(-1, 20));
        let field = |i: usize, (ca, cb): (&T, &T), base: i64| {
            let (x, y) = (
                p[i].x.clone() - T::from_ratio(1, 2),
                p[i].y.clone() - T::from_ratio(1, 2),
            );
            T::from_int(base) + ca.clone() * x + cb.clone() * y
        };
        let z: Vec<T> = (0..real).map(|i| field(i, (&b, &a), 0)).collect();
        let h: Vec<T> = (0..real).map(|i| field(i, (&a, &b), 2)).collect();
        let u: Vec<T> = (0..real).map(|i| field(i, (&b, &b), 1)).collect();
        let qx: Vec<T> = (0..real).map(|i| h[i].clone() * &u[i]).collect();
        let nodes = slopes_of_state(&op, (&h, &qx, &vec![T::zero(); real], &z));
        // Only particles whose pairs do not cross the periodic seam see a linear field.
        let reach = T::from_ratio(13 * 2, 10 * 12);
        let tol = T::epsilon() * T::from_int(16 * 2 * 3 * 12);
        let mut checked = 0;
        for (i, node) in nodes.iter().enumerate().take(real) {
            let inside = [&p[i].x, &p[i].y]
                .iter()
                .all(|v| **v > reach && **v < T::one() - &reach);
            if !inside {
                continue;
            }
            checked += 1;
            let close = |s: &[T; 2], e: [&T; 2]| {
                (s[0].clone() - e[0]).abs() <= tol && (s[1].clone() - e[1]).abs() <= tol
            };
            let surface = [a.clone() + &b, b.clone() + &a];
            assert!(
                close(&node.slopes.depth, [&a, &b]),
                "∇h at {i}: {:?}",
                node.slopes.depth
            );
            assert!(
                close(&node.slopes.surface, [&surface[0], &surface[1]]),
                "∇H at {i}: {:?}",
                node.slopes.surface
            );
            let zero = T::zero();
            assert!(close(&node.slopes.velocity[1], [&zero, &zero]), "∇v at {i}");
        }
        assert!(checked >= 16, "{checked} particles checked");
    }

    #[test]
    fn linear_fields_keep_their_gradients_f64() {
        linear_fields_keep_their_gradients::<f64>();
    }

    #[cfg(feature = "mpfr")]
    #[test]
    fn linear_fields_keep_their_gradients_quad() {
        linear_fields_keep_their_gradients::<Quad>();
    }

    /// A smooth maximum is flattened (φ = 0 where every neighbour is lower) and a dry
    /// particle among wet ones gets no depth slope: the limiter's two cases.
    #[test]
    fn extrema_and_dry_particles_get_no_slope() {
        let walls = [AxisBoundary::Walls; 2];
        let s = setup::<f64>(12, 0.2, (13, 10), walls, false, FluxKind::Hll);
        let op = s.op(SphHr2::new(s.flux));
        let n = op.cloud().len();
        let p = op.cloud().positions();
        let peak = 5 * 12 + 5;
        let h: Vec<f64> = (0..n)
            .map(|i| {
                let (dx, dy) = (p[i].x - p[peak].x, p[i].y - p[peak].y);
                if i == 2 * 12 + 2 {
                    0.0
                } else {
                    1.0 - (dx * dx + dy * dy)
                }
            })
            .collect();
        let zero = vec![0.0; n];
        let nodes = slopes_of_state(&op, (&h, &zero, &zero, &zero));
        assert_eq!(nodes[peak].slopes.depth, [0.0, 0.0], "the peak");
        assert_eq!(
            nodes[2 * 12 + 2].slopes.depth,
            [0.0, 0.0],
            "the dry particle"
        );
        assert_ne!(
            nodes[3 * 12 + 8].slopes.depth,
            [0.0, 0.0],
            "a slope elsewhere"
        );
    }
}
