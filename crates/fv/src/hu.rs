use crate::finite_volume::{FiniteVolume, InterfaceRule, InterfaceTerms};
use crate::workspace::velocity;
use wbsph_real::Real;
use wbsph_riemann::{NumericalFlux, State};

/// The interface rule of the hydrostatic upwind scheme (after Berthon & Foucher 2012): the
/// flux on V = (H, Hu), weighted by the upwind X = h/H, and the source
/// g/2 (Z_i h_up − h_i Z_up) on each side (with the sign of the side).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Upwind;

/// The hydrostatic upwind scheme (HU), first order, on the flux `F`.
pub type HydrostaticUpwind<T, F> = FiniteVolume<T, F, Upwind>;

impl InterfaceRule for Upwind {
    const NAME: &'static str = "hu";

    fn cell_state<T: Real>(h: &T, q: &T, z: &T, _thin: &T) -> State<T> {
        State::from_depth_velocity(h.clone() + z, velocity(h, q))
    }

    fn interface<T: Real, F: NumericalFlux>(
        flux: &F,
        g: &T,
        h: &[T],
        z: &[T],
        states: &[State<T>],
        l: usize,
        r: usize,
    ) -> InterfaceTerms<T> {
        let f = flux.flux(&states[l], &states[r], g);
        // Upwind for the mass flux, ties to the left.
        let up = if f.mass >= T::zero() { l } else { r };
        let x_up = h[up].clone() / &states[up].h;
        let momentum = x_up.clone() * &f.momentum;
        let half_g = g.clone() / T::from_int(2);
        // The left cell sees this interface as its i+½, the right one as its i−½.
        let source_l = half_g.clone() * (z[l].clone() * &h[up] - h[l].clone() * &z[up]);
        let source_r = half_g * (z[r].clone() * &h[up] - h[r].clone() * &z[up]);
        InterfaceTerms {
            mass: x_up * f.mass,
            momentum_left: momentum.clone() - source_l,
            momentum_right: momentum - source_r,
            max_speed: f.max_speed,
        }
    }
}
