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

use crate::{NumericalFlux, State};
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
