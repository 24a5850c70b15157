use crate::finite_volume::{FiniteVolume, InterfaceRule, InterfaceTerms};
use wbsph_real::Real;
use wbsph_riemann::{desingularized_velocity, NumericalFlux, State};
use wbsph_sph::hydrostatic_pair;

/// The interface rule of the hydrostatic reconstruction (Audusse et al. 2004): states
/// (h_{i+½∓}, u) with h_{i+½−} = max(0, h_i + Z_i − Z*), Z* = max(Z_i, Z_{i+1}), and the
/// pressure corrections g/2 (h_i² − h_{i+½−}²) on each side: [`hydrostatic_pair`], the same
/// function the particle scheme `sph-hr` calls per pair.
///
/// Dry cells (h = 0) are valid: with a positivity preserving flux the scheme keeps h ≥ 0
/// under CFL ≤ ½ (Audusse et al. 2004; the proof of `wbsph_sph::SphHr` with a = 1, ω = Δx),
/// and a lake at rest with emerged topography is kept, the dry cells exactly dry. Cell
/// velocities are desingularized below the thin-layer depth √ε
/// ([`desingularized_velocity`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Reconstruction;

/// The hydrostatic reconstruction scheme (HR), first order, on the flux `F`.
pub type HydrostaticReconstruction<T, F> = FiniteVolume<T, F, Reconstruction>;

impl InterfaceRule for Reconstruction {
    const NAME: &'static str = "hr";
    const DRY_STATES: bool = true;

    fn cell_state<T: Real>(h: &T, q: &T, _z: &T, thin: &T) -> State<T> {
        State::from_depth_velocity(h.clone(), desingularized_velocity(h, q, thin))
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
        let half_g = g.clone() / T::from_int(2);
        let t = hydrostatic_pair(
            flux,
            g,
            &half_g,
            (&h[l], &states[l].u, &z[l]),
            (&h[r], &states[r].u, &z[r]),
        );
        InterfaceTerms {
            momentum_left: t.momentum_left,
            momentum_right: t.momentum_right,
            mass: t.mass,
            max_speed: t.max_speed,
        }
    }
}
