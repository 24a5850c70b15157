//! The plane as a [`Geometry`]: clouds in a rectangle, pairs with c_LR and n_LR, fluxes by
//! rotation onto n_LR, and the quarter-turn gather.

use super::cloud::PlanarCloud;
use super::pairs::PlanarPair;
use crate::space::{Geometry, PairOf, ParticleSet};
use crate::sweep::GroupedSweep;
use core::fmt::Debug;
use core::ops::Range;
use nalgebra::Vector2;
use wbsph_real::Real;
use wbsph_riemann::{
    flux_rotated, flux_rotated_into_with_celerities, NumericalFlux, PlanarFlux, PlanarState,
    RotatedScratch,
};

/// A planar particle's state as the rotated flux takes it, with its celerity √(g H) computed
/// once per particle rather than once per side of each of its pairs (about ten at
/// ℓ = 1.3 Δx): it does not depend on the pair's normal.
#[derive(Debug, Clone)]
pub struct PlanarNodeState<T: Real> {
    /// V = (H, u, H u).
    pub state: PlanarState<T>,
    /// √(g H), the product and the root each rounded once, as the fluxes compute it.
    pub celerity: T,
}

/// What a planar per-particle pass sees of the neighbours
/// ([`PairScheme::complete`](crate::PairScheme::complete)): the cloud, its pairs and every
/// real particle's pairs in the gather's order ([`PlaneAround::sides`]).
#[derive(Debug)]
pub struct PlaneAround<'a, T: Real> {
    /// The particles, ghosts included.
    pub cloud: &'a PlanarCloud<T>,
    /// The pairs, as built (their offsets x_R − x_L exact as computed).
    pub pairs: &'a [PlanarPair<T>],
    pub(crate) sweep: &'a GroupedSweep,
}

// By hand: the derives would ask T: Copy.
impl<T: Real> Clone for PlaneAround<'_, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T: Real> Copy for PlaneAround<'_, T> {}

impl<'a, T: Real> PlaneAround<'a, T> {
    /// Real particle `i`'s pairs in quarter-turn groups, as (pair index, whether `i` is its
    /// left particle): sums in this order and grouping ([`PlaneAround::sum`]) turn with the
    /// cloud bit for bit.
    pub fn sides(&self, i: usize) -> impl Iterator<Item = (usize, bool)> + 'a {
        crate::sweep::plan_sides(self.sweep.plan(i))
    }

    /// Σ_j value(pair, i is left) over real particle `i`'s pairs, in the gather's order and
    /// grouping (a rotated cloud gives the rotated sums bit for bit).
    pub fn sum(&self, i: usize, value: impl Fn((usize, bool)) -> T) -> T {
        crate::sweep::gather_sum(self.sweep.plan(i), |(k, left)| value((k as usize, left)))
    }

    /// [`sum`](Self::sum) of `K` values per side at once; `value` also gets the side's
    /// position in [`sides`](Self::sides)' order.
    pub fn sums<const K: usize>(
        &self,
        i: usize,
        value: impl Fn(usize, (usize, bool)) -> [T; K],
    ) -> [T; K] {
        crate::sweep::gather_sums(self.sweep.plan(i), |position, (k, left)| {
            value(position, (k as usize, left))
        })
    }

    /// Whether real particle `i` is strictly surrounded by its neighbours (0 inside the
    /// convex hull of its offsets), if the operator was built for a scheme that reads
    /// neighbours; `false` otherwise.
    pub fn surrounded(&self, i: usize) -> bool {
        self.sweep.surrounded(i)
    }
}

/// The plane: particles (x, y) in a rectangle, pairs with the scalar weight c_LR ≥ 0 and
/// the unit normal n_LR, fluxes solved on the normal components and rotated back
/// ([`flux_rotated_into_with_celerities`]), and particles adding their pairs in
/// quarter-turn groups ([`GroupedSweep`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct Plane;

/// A planar pair as the loop streams it: 32-bit indices, c_LR and n_LR (32 bytes in f64,
/// half a [`PlanarPair`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarLink<T: Real> {
    /// L (real).
    pub left: u32,
    /// R.
    pub right: u32,
    /// c_LR.
    pub weight: T,
    /// n_LR.
    pub normal: Vector2<T>,
}

impl<T: Real> ParticleSet<T> for PlanarCloud<T> {
    type Point = Vector2<T>;
    fn len(&self) -> usize {
        PlanarCloud::len(self)
    }
    fn positions(&self) -> &[Vector2<T>] {
        PlanarCloud::positions(self)
    }
    fn volumes(&self) -> &[T] {
        PlanarCloud::volumes(self)
    }
    fn real(&self) -> Range<usize> {
        0..self.real_len()
    }
    fn is_real(&self, i: usize) -> bool {
        PlanarCloud::is_real(self, i)
    }
    fn position_text(&self, i: usize) -> String {
        let p = &PlanarCloud::positions(self)[i];
        format!("({}, {})", p.x, p.y)
    }
    fn smoothing_lengths(&self) -> Option<&[T]> {
        PlanarCloud::smoothing_lengths(self)
    }
}

impl<T: Real> PairOf<T> for PlanarPair<T> {
    fn left(&self) -> usize {
        self.left
    }
    fn right(&self) -> usize {
        self.right
    }
    fn weight(&self) -> &T {
        &self.weight
    }
}

impl Geometry for Plane {
    const DIM: usize = 2;
    const NAME: &'static str = "plane";
    type Vector<E: Clone + Debug + Send + Sync> = [E; 2];
    type Cloud<T: Real> = PlanarCloud<T>;
    type Pair<T: Real> = PlanarPair<T>;
    type Link<T: Real> = PlanarLink<T>;
    type State<T: Real> = PlanarNodeState<T>;
    type Flux<T: Real> = PlanarFlux<T>;
    type FluxScratch<T: Real> = RotatedScratch<T>;
    type Sweep<T: Real> = GroupedSweep;
    type Frame<T: Real> = Vector2<T>;
    type Around<'a, T: Real + 'a> = PlaneAround<'a, T>;
    /// The period along each axis, `None` along walls.
    type Wrap<T: Real> = [Option<T>; 2];

    /// L real, R a real particle after L or a ghost, c_LR finite and ≥ 0.
    fn check_pairs<T: Real>(
        cloud: &PlanarCloud<T>,
        pairs: &[PlanarPair<T>],
    ) -> Result<(), crate::OperatorError> {
        let n = cloud.real_len();
        for (k, p) in pairs.iter().enumerate() {
            let bad = p.left >= n || p.right >= cloud.len() || p.left >= p.right;
            if bad || !(p.weight.is_finite() && p.weight.ge_zero()) {
                return Err(crate::OperatorError::NegativeWeight {
                    pair: k,
                    left: p.left,
                    right: p.right,
                    weight: p.weight.to_string(),
                });
            }
        }
        Ok(())
    }

    fn link<T: Real>(pair: &PlanarPair<T>) -> Option<PlanarLink<T>> {
        Some(PlanarLink {
            left: u32::try_from(pair.left).ok()?,
            right: u32::try_from(pair.right).ok()?,
            weight: pair.weight.clone(),
            normal: pair.normal.clone(),
        })
    }

    fn zero_state<T: Real>() -> PlanarNodeState<T> {
        PlanarNodeState {
            state: PlanarState::from_depth_velocity(T::zero(), Vector2::new(T::zero(), T::zero())),
            celerity: T::zero(),
        }
    }

    #[inline(always)]
    fn set_state<T: Real>(
        node: &mut PlanarNodeState<T>,
        (h, q, z): (&T, [&T; 2], &T),
        (g, zero): (&T, &T),
        _tmp: &mut T,
    ) {
        let state = &mut node.state;
        state.h.assign_add(h, z);
        node.celerity.assign_mul(g, &state.h);
        node.celerity.sqrt_assign();
        let wet = h.gt_zero();
        for (axis, q) in q.into_iter().enumerate() {
            let u = &mut state.velocity[axis];
            if wet {
                u.assign_div(q, h);
            } else {
                u.clone_from(zero);
            }
            state.discharge[axis].assign_mul(&state.h, u);
        }
    }

    #[inline(always)]
    fn state_depth<T: Real>(node: &PlanarNodeState<T>) -> &T {
        &node.state.h
    }

    fn zero_flux<T: Real>() -> PlanarFlux<T> {
        PlanarFlux::zero()
    }

    fn flux_scratch<T: Real>() -> RotatedScratch<T> {
        RotatedScratch::new()
    }

    #[inline(always)]
    fn flux_into<T: Real, F: NumericalFlux>(
        flux: &F,
        (l, r): (&PlanarNodeState<T>, &PlanarNodeState<T>),
        link: &PlanarLink<T>,
        g: &T,
        scratch: &mut RotatedScratch<T>,
        out: &mut PlanarFlux<T>,
    ) {
        let (states, celerities) = ((&l.state, &r.state), (&l.celerity, &r.celerity));
        flux_rotated_into_with_celerities(flux, states, celerities, &link.normal, g, scratch, out);
    }

    #[inline(always)]
    fn frame<T: Real>(link: &PlanarLink<T>) -> &Vector2<T> {
        &link.normal
    }

    fn origin<T: Real>() -> Vector2<T> {
        Vector2::new(T::zero(), T::zero())
    }

    fn wrap<T: Real>(cloud: &PlanarCloud<T>) -> [Option<T>; 2] {
        cloud.periods()
    }

    /// The minimum image: a periodic axis's offset is moved by a period into
    /// [−P/2, P/2] (pairs are shorter than P/3).
    #[inline(always)]
    fn half_offset<T: Real>(
        left: &Vector2<T>,
        right: &Vector2<T>,
        periods: &[Option<T>; 2],
    ) -> [T; 2] {
        core::array::from_fn(|axis| {
            let mut d = right[axis].clone() - &left[axis];
            if let Some(period) = &periods[axis] {
                let mut half_period = period.clone();
                half_period.halve();
                if d > half_period {
                    d -= period;
                } else if d < -half_period {
                    d += period;
                }
            }
            d.halve();
            d
        })
    }

    #[inline(always)]
    fn depth_flux<T: Real, F: NumericalFlux>(
        flux: &F,
        (h_l, [ul_x, ul_y]): (T, &[T; 2]),
        (h_r, [ur_x, ur_y]): (T, &[T; 2]),
        normal: &Vector2<T>,
        g: &T,
    ) -> (T, [T; 2], T) {
        let left = PlanarState::from_depth_velocity(h_l, Vector2::new(ul_x.clone(), ul_y.clone()));
        let right = PlanarState::from_depth_velocity(h_r, Vector2::new(ur_x.clone(), ur_y.clone()));
        let f = flux_rotated(flux, &left, &right, normal, g);
        (f.mass, f.momentum.into(), f.max_speed)
    }

    #[inline(always)]
    fn add_along_normal<T: Real>([x, y]: &mut [T; 2], s: &T, normal: &Vector2<T>) {
        *x += &(s.clone() * &normal.x);
        *y += &(s.clone() * &normal.y);
    }

    #[inline(always)]
    fn flux_mass<T: Real>(flux: &PlanarFlux<T>) -> &T {
        &flux.mass
    }

    #[inline(always)]
    fn flux_momentum<T: Real>(flux: &PlanarFlux<T>, axis: usize) -> &T {
        &flux.momentum[axis]
    }

    #[inline(always)]
    fn flux_speed<T: Real>(flux: &PlanarFlux<T>) -> &T {
        &flux.max_speed
    }

    #[inline(always)]
    fn doubled_weight<'a, T: Real>(link: &'a PlanarLink<T>, tmp: &'a mut T) -> &'a T {
        tmp.clone_from(&link.weight);
        tmp.double();
        tmp
    }

    #[inline(always)]
    fn orient<T: Real>([x, y]: &mut [T; 2], link: &PlanarLink<T>) {
        // (s n_x, s n_y) from s in the first component: y first, while x still holds s.
        y.assign_mul(x, &link.normal.y);
        *x *= &link.normal.x;
    }

    fn cfl_length<T: Real>(
        cloud: &PlanarCloud<T>,
        pairs: &[PlanarPair<T>],
        sweep: &GroupedSweep,
    ) -> Result<T, usize> {
        // Σ_j c_ij in the gather order, so that δ (and Δt) are rotation invariant too.
        let mut cfl_length: Option<T> = None;
        for i in 0..cloud.real_len() {
            let sum =
                crate::sweep::gather_sum(sweep.plan(i), |(k, _)| pairs[k as usize].weight.clone());
            if !sum.gt_zero() {
                return Err(i);
            }
            let length = cloud.volumes()[i].clone() / &sum;
            cfl_length = Some(match cfl_length {
                Some(c) => c.min(length),
                None => length,
            });
        }
        Ok(cfl_length.expect("a cloud has real particles"))
    }
}
