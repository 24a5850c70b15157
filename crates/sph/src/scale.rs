use crate::sweep::LineEvaluation;
use crate::{HybridSph, Sph};
use wbsph_real::Real;
use wbsph_riemann::{NumericalFlux, State};

/// Magnitudes of the terms that cancel in one evaluation, per cloud index (0 at ghosts):
/// the rounding error of dh_i and dq_i, and their response to ε-perturbations of the free
/// surface, are a few ε times these. A precision study divides |dq_i| by ε · `momentum[i]`.
///
/// Each pair's terms are weighted by its conditioning κ_ij = 1 + max(|x_L|, |x_R|)/(x_R − x_L):
/// positions are themselves rounded (to ε|x|), so a weight a_ij = 2ω_iω_j W'(x_i − x_j) is
/// only known to a relative ε κ_ij. On "uniform" particles x_i = (i + ½)Δx this is what keeps
/// Σ_j ω_j W'_ij from being exactly zero unless Δx is dyadic.
#[derive(Debug, Clone, PartialEq)]
pub struct RoundoffScale<T> {
    /// M^h_i = Σ_j κ_ij |a_ij| X_ij (|(Hu)_ij| + λ_ij max(H_L, H_R)) / ω_i: the mass flux and its
    /// dissipation, λ_ij the pair's wave speed.
    pub mass: Vec<T>,
    /// M^q_i = Σ_j κ_ij |a_ij| (X_ij |(Hu² + gH²/2)_ij| + g/2 X_ij H_ij |Z_ij| +
    /// g H̄_i |X̄_i| (|Z_ij| + |Z_i|)) / ω_i: the flux and the two parts of (8) as evaluated,
    /// large where X̄_i is.
    pub momentum: Vec<T>,
}

impl<T: Real, F: NumericalFlux> HybridSph<T, F> {
    /// The [`RoundoffScale`] of the state (h, q, z) after [`evaluate`](Self::evaluate) filled
    /// `eval` (its X̄ is reused). Recomputes every pair's flux: a diagnostic, not for hot loops.
    ///
    /// # Panics
    /// If `eval` does not record X̄ (make it with
    /// [`evaluation_recording`](HybridSph::evaluation_recording)).
    pub fn roundoff_scale(
        &self,
        h: &[T],
        q: &[T],
        z: &[T],
        eval: &LineEvaluation<T, Sph<F>>,
    ) -> RoundoffScale<T> {
        let x_bar = eval
            .recorded()
            .expect("roundoff_scale needs an evaluation that records X̄ (evaluation_recording)");
        let n = self.cloud().len();
        let g = self.gravity().clone();
        let surface: Vec<State<T>> = (0..n)
            .map(|i| {
                let free_surface = h[i].clone() + &z[i];
                let u = if h[i] > T::zero() {
                    q[i].clone() / &h[i]
                } else {
                    T::zero()
                };
                State::from_depth_velocity(free_surface, u)
            })
            .collect();
        let mut mass = vec![T::zero(); n];
        let mut momentum = vec![T::zero(); n];
        for pair in self.pairs() {
            let (l, r) = (pair.left, pair.right);
            let flux = self.scheme().flux().flux(&surface[l], &surface[r], &g);
            let up = if flux.mass >= T::zero() { l } else { r };
            let x = h[up].clone() / &surface[up].h;
            let dissipation =
                flux.max_speed.clone() * surface[l].h.clone().max(surface[r].h.clone());
            let positions = self.cloud().positions();
            let (xl, xr) = (&positions[l], &positions[r]);
            let conditioning = T::one() + xl.abs().max(xr.abs()) / (xr.clone() - xl);
            let weight = pair.weight.clone() * conditioning;
            let mass_term = weight.clone() * &x * (flux.mass.abs() + dissipation);
            let flux_term = x.clone() * flux.momentum.abs()
                + g.clone() * &x * &surface[up].h * z[up].abs() / T::from_int(2);
            for i in [l, r] {
                if !self.cloud().is_real(i) {
                    continue;
                }
                let x_bar = x_bar[i].abs();
                let source = g.clone() * &surface[i].h * &x_bar * (z[up].abs() + z[i].abs());
                mass[i] += &mass_term;
                momentum[i] += weight.clone() * (flux_term.clone() + source);
            }
        }
        for i in self.cloud().real() {
            let volume = &self.cloud().volumes()[i];
            mass[i] = mass[i].clone() / volume;
            momentum[i] = momentum[i].clone() / volume;
        }
        RoundoffScale { mass, momentum }
    }
}
