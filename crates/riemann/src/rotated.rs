//! Fluxes in the plane by rotation: every [`NumericalFlux`] of this crate solves the 2D
//! shallow-water equations across an interface of unit normal n.
//!
//! ∂_t h + ∇·(h u) = 0,   ∂_t (h u) + ∇·(h u ⊗ u + g h²/2 I) = 0,   u ∈ ℝ².
//!
//! Rotational invariance reduces the flux through n to the 1D problem on the normal
//! components: with t = (−n_y, n_x), u_n = u·n, u_t = u·t and the 1D flux
//! (f_h, f_m) = f(h_L, u_n,L; h_R, u_n,R), the planar flux is
//!
//! F_h = f_h,   F_q = f_m n + f_h u_t,up t,
//!
//! where u_t,up is the tangential velocity of the upwind side of the mass flux (left if
//! f_h ≥ 0): the tangential velocity is a passive scalar carried by the contact wave
//! (Toro, *Shock-capturing methods for free-surface shallow flows*, 2001, §11.2 (the
//! x-split 2D problem)). Waves: u_n − c, the contact u_n (shear), u_n + c.
//!
//! Properties (tested): F(U, U; n) = (h u·n, h u (u·n) + g h²/2 n) (consistency, to a few ε:
//! the rotation rounds); rotating every state and n by 90° rotates F bit for bit; and for
//! the fluxes that are mirror symmetric bit for bit in 1D (all but Godunov, whose star depth
//! is an iterate), F(U_R, U_L; −n) = −F(U_L, U_R; n) bit for bit.

use crate::{Flux, FluxScratch, NumericalFlux, State};
use nalgebra::Vector2;
use wbsph_real::Real;

/// A 2D shallow-water state: depth h ≥ 0, velocity u and discharge q = h u.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarState<T: Real> {
    /// Depth h.
    pub h: T,
    /// Velocity u (0 where h = 0).
    pub velocity: Vector2<T>,
    /// Discharge q = h u.
    pub discharge: Vector2<T>,
}

impl<T: Real> PlanarState<T> {
    /// From depth and velocity.
    pub fn from_depth_velocity(h: T, velocity: Vector2<T>) -> Self {
        let discharge = Vector2::new(h.clone() * &velocity.x, h.clone() * &velocity.y);
        Self {
            h,
            velocity,
            discharge,
        }
    }

    /// From depth and discharge; the velocity of a dry state (h = 0) is 0.
    pub fn from_depth_discharge(h: T, discharge: Vector2<T>) -> Self {
        let velocity = if h.gt_zero() {
            Vector2::new(discharge.x.clone() / &h, discharge.y.clone() / &h)
        } else {
            Vector2::new(T::zero(), T::zero())
        };
        Self {
            h,
            velocity,
            discharge,
        }
    }

    /// The normal and tangential parts: the 1D state (h, u·n, q·n) and u·t, t = (−n_y, n_x).
    pub fn split(&self, normal: &Vector2<T>) -> (State<T>, T) {
        let along = |v: &Vector2<T>| v.x.clone() * &normal.x + v.y.clone() * &normal.y;
        let across = |v: &Vector2<T>| v.y.clone() * &normal.x - v.x.clone() * &normal.y;
        let state = State {
            h: self.h.clone(),
            u: along(&self.velocity),
            q: along(&self.discharge),
        };
        (state, across(&self.velocity))
    }
}

/// A flux through an interface in the plane, and the largest |wave speed| it involved.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarFlux<T: Real> {
    /// Mass flux F_h.
    pub mass: T,
    /// Momentum flux F_q.
    pub momentum: Vector2<T>,
    /// max |λ| of the normal problem (|u_n| + c bounds the shear wave too).
    pub max_speed: T,
}

/// The physical flux through n: (q·n, q (u·n) + g h²/2 n).
pub fn physical_flux_planar<T: Real>(
    state: &PlanarState<T>,
    normal: &Vector2<T>,
    g: &T,
) -> (T, Vector2<T>) {
    let un = state.velocity.x.clone() * &normal.x + state.velocity.y.clone() * &normal.y;
    let qn = state.discharge.x.clone() * &normal.x + state.discharge.y.clone() * &normal.y;
    let pressure = g.clone() * &state.h * &state.h / T::from_int(2);
    let momentum = Vector2::new(
        state.discharge.x.clone() * &un + pressure.clone() * &normal.x,
        state.discharge.y.clone() * &un + pressure * &normal.y,
    );
    (qn, momentum)
}

/// `flux` through the unit normal `normal` (from `left` to `right`) by rotation: the 1D flux
/// on the normal components and the upwinded tangential velocity (module documentation).
pub fn flux_rotated<T: Real, F: NumericalFlux>(
    flux: &F,
    left: &PlanarState<T>,
    right: &PlanarState<T>,
    normal: &Vector2<T>,
    g: &T,
) -> PlanarFlux<T> {
    let (l, tangential_l) = left.split(normal);
    let (r, tangential_r) = right.split(normal);
    let f = flux.flux(&l, &r, g);
    let tangential = if f.mass.ge_zero() {
        tangential_l
    } else {
        tangential_r
    };
    let shear = f.mass.clone() * &tangential;
    // F_q = f_m n + (f_h u_t) t with t = (−n_y, n_x).
    let momentum = Vector2::new(
        f.momentum.clone() * &normal.x - shear.clone() * &normal.y,
        f.momentum * &normal.y + shear * &normal.x,
    );
    PlanarFlux {
        mass: f.mass,
        momentum,
        max_speed: f.max_speed,
    }
}

/// The temporaries of [`flux_rotated_into`]: the two normal 1D states, the tangential
/// velocities, the 1D flux and its scratch. Made once (for MPFR types: with the precision of
/// the thread that makes it) and reused for every pair.
#[derive(Debug, Clone)]
pub struct RotatedScratch<T: Real> {
    left: State<T>,
    right: State<T>,
    tangential: [T; 2],
    shear: T,
    product: T,
    normal_flux: Flux<T>,
    flux: FluxScratch<T>,
}

impl<T: Real> RotatedScratch<T> {
    /// Fresh temporaries.
    pub fn new() -> Self {
        let state = || State::from_depth_velocity(T::zero(), T::zero());
        Self {
            left: state(),
            right: state(),
            tangential: [T::zero(), T::zero()],
            shear: T::zero(),
            product: T::zero(),
            normal_flux: Flux::zero(),
            flux: FluxScratch::new(),
        }
    }
}

impl<T: Real> Default for RotatedScratch<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> PlanarFlux<T> {
    /// All zero: storage for [`flux_rotated_into`].
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            momentum: Vector2::new(T::zero(), T::zero()),
            max_speed: T::zero(),
        }
    }
}

/// [`PlanarState::split`] in place: the normal state into `normal_state`, u·t into
/// `tangential` (`product` a temporary). The same operations, so the same bits.
fn split_into<T: Real>(
    state: &PlanarState<T>,
    normal: &Vector2<T>,
    (normal_state, tangential, product): (&mut State<T>, &mut T, &mut T),
) {
    normal_state.h.clone_from(&state.h);
    for (out, v) in [
        (&mut normal_state.u, &state.velocity),
        (&mut normal_state.q, &state.discharge),
    ] {
        out.assign_mul(&v.x, &normal.x);
        product.assign_mul(&v.y, &normal.y);
        *out += &*product;
    }
    tangential.assign_mul(&state.velocity.y, &normal.x);
    product.assign_mul(&state.velocity.x, &normal.y);
    *tangential -= &*product;
}

/// [`flux_rotated`] written into `out` with reused temporaries: the same bits, and for MPFR
/// types no allocation where the 1D flux computes in place
/// ([`NumericalFlux::flux_into`]: HLL (Davis) and Rusanov).
pub fn flux_rotated_into<T: Real, F: NumericalFlux>(
    flux: &F,
    states: (&PlanarState<T>, &PlanarState<T>),
    normal: &Vector2<T>,
    g: &T,
    scratch: &mut RotatedScratch<T>,
    out: &mut PlanarFlux<T>,
) {
    rotated_into(flux, states, None, normal, g, scratch, out);
}

/// [`flux_rotated_into`] with the celerities c = √(g h) of both states given, for callers
/// that compute them once per particle rather than once per side of every pair (c does not
/// depend on the normal): [`NumericalFlux::flux_into_with_celerities`] on the normal
/// states. The same bits as [`flux_rotated_into`] when `celerities` are √(g h_L), √(g h_R),
/// the product and the root each rounded once.
pub fn flux_rotated_into_with_celerities<T: Real, F: NumericalFlux>(
    flux: &F,
    states: (&PlanarState<T>, &PlanarState<T>),
    celerities: (&T, &T),
    normal: &Vector2<T>,
    g: &T,
    scratch: &mut RotatedScratch<T>,
    out: &mut PlanarFlux<T>,
) {
    rotated_into(flux, states, Some(celerities), normal, g, scratch, out);
}

/// The body of both in-place forms (`celerities` known or not).
#[inline(always)]
fn rotated_into<T: Real, F: NumericalFlux>(
    flux: &F,
    (left, right): (&PlanarState<T>, &PlanarState<T>),
    celerities: Option<(&T, &T)>,
    normal: &Vector2<T>,
    g: &T,
    scratch: &mut RotatedScratch<T>,
    out: &mut PlanarFlux<T>,
) {
    let RotatedScratch {
        left: l,
        right: r,
        tangential: [tangential_l, tangential_r],
        shear,
        product,
        normal_flux: f,
        flux: flux_scratch,
    } = scratch;
    split_into(left, normal, (l, tangential_l, product));
    split_into(right, normal, (r, tangential_r, product));
    match celerities {
        Some(c) => flux.flux_into_with_celerities(l, r, c, g, flux_scratch, f),
        None => flux.flux_into(l, r, g, flux_scratch, f),
    }
    let tangential = if f.mass.ge_zero() {
        &*tangential_l
    } else {
        &*tangential_r
    };
    shear.assign_mul(&f.mass, tangential);
    // F_q = f_m n + (f_h u_t) t with t = (−n_y, n_x), each component a difference or sum of
    // two rounded products as in `flux_rotated`.
    out.momentum.x.assign_mul(&f.momentum, &normal.x);
    product.assign_mul(shear, &normal.y);
    out.momentum.x -= &*product;
    out.momentum.y.assign_mul(&f.momentum, &normal.y);
    product.assign_mul(shear, &normal.x);
    out.momentum.y += &*product;
    out.mass.clone_from(&f.mass);
    out.max_speed.clone_from(&f.max_speed);
}
