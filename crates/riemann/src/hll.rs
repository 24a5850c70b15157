use crate::{central_minus_dissipation, physical_flux, Flux, NumericalFlux, State};
use wbsph_real::Real;

/// HLL flux (Harten, Lax & van Leer 1983) with Davis's wave-speed estimates
/// s_L = min(u_L − c_L, u_R − c_R), s_R = max(u_L + c_L, u_R + c_R) (Davis 1988).
///
/// Two waves s_L ≤ s_R enclose one intermediate state; the flux is F(U_L) if s_L ≥ 0,
/// F(U_R) if s_R ≤ 0, and otherwise
///
/// f = ½(F_L + F_R) − ½ (s_R + s_L)/(s_R − s_L) (F_R − F_L) + s_L s_R/(s_R − s_L) (U_R − U_L),
///
/// the usual (s_R F_L − s_L F_R + s_L s_R (U_R − U_L))/(s_R − s_L) rearranged so that equal
/// states give F(U) exactly. With CFL 0.5 and ℓ = Δx this is the flux that reproduces the
/// paper's Table 1 (see `shared/paper/NOTES.md`).
pub fn flux_hll_davis<T: Real>(left: &State<T>, right: &State<T>, g: &T) -> Flux<T> {
    let cl = left.celerity(g);
    let cr = right.celerity(g);
    let s_left = (left.u.clone() - &cl).min(right.u.clone() - &cr);
    let s_right = (left.u.clone() + &cl).max(right.u.clone() + &cr);
    flux_hll_with_speeds(left, right, g, s_left, s_right)
}

/// HLL flux with Einfeldt's estimates (HLLE, Einfeldt 1988):
/// s_L = min(u_L − c_L, û − ĉ), s_R = max(u_R + c_R, û + ĉ), with the Roe averages
/// û = (√h_L u_L + √h_R u_R)/(√h_L + √h_R) and ĉ = √(g (h_L + h_R)/2).
pub fn flux_hll_einfeldt<T: Real>(left: &State<T>, right: &State<T>, g: &T) -> Flux<T> {
    let cl = left.celerity(g);
    let cr = right.celerity(g);
    let (u_roe, c_roe) = crate::roe::roe_averages(left, right, g);
    let s_left = (left.u.clone() - &cl).min(u_roe.clone() - &c_roe);
    let s_right = (right.u.clone() + &cr).max(u_roe + &c_roe);
    flux_hll_with_speeds(left, right, g, s_left, s_right)
}

fn flux_hll_with_speeds<T: Real>(
    left: &State<T>,
    right: &State<T>,
    g: &T,
    s_left: T,
    s_right: T,
) -> Flux<T> {
    let zero = T::zero();
    let max_speed = s_left.abs().max(s_right.abs());
    if s_left >= zero {
        let (mass, momentum) = physical_flux(left, g);
        return Flux {
            mass,
            momentum,
            max_speed,
        };
    }
    if s_right <= zero {
        let (mass, momentum) = physical_flux(right, g);
        return Flux {
            mass,
            momentum,
            max_speed,
        };
    }
    let width = s_right.clone() - &s_left;
    let upwinding = (s_right.clone() + &s_left) / &width;
    let jump_weight = s_left * &s_right / &width * T::from_int(2);
    let (ml, pl) = physical_flux(left, g);
    let (mr, pr) = physical_flux(right, g);
    let dissipation_mass =
        upwinding.clone() * (mr - ml) - jump_weight.clone() * (right.h.clone() - &left.h);
    let dissipation_momentum = upwinding * (pr - pl) - jump_weight * (right.q.clone() - &left.q);
    central_minus_dissipation(
        left,
        right,
        g,
        dissipation_mass,
        dissipation_momentum,
        max_speed,
    )
}

/// [`flux_hll_davis`] as a [`NumericalFlux`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct HllDavis;

impl NumericalFlux for HllDavis {
    fn name(&self) -> &'static str {
        "hll"
    }
    fn positivity_preserving(&self) -> bool {
        true
    }
    fn flux<T: Real>(&self, left: &State<T>, right: &State<T>, g: &T) -> Flux<T> {
        flux_hll_davis(left, right, g)
    }
    #[inline]
    fn flux_into<T: Real>(
        &self,
        left: &State<T>,
        right: &State<T>,
        g: &T,
        scratch: &mut crate::FluxScratch<T>,
        out: &mut Flux<T>,
    ) {
        crate::flux_hll_davis_into(left, right, g, scratch, out)
    }
    #[inline]
    fn flux_into_with_celerities<T: Real>(
        &self,
        left: &State<T>,
        right: &State<T>,
        celerities: (&T, &T),
        g: &T,
        scratch: &mut crate::FluxScratch<T>,
        out: &mut Flux<T>,
    ) {
        crate::flux_hll_davis_with_celerities(left, right, celerities, g, scratch, out)
    }
    #[inline]
    fn flux_into_with_terms<T: Real>(
        &self,
        left: &State<T>,
        right: &State<T>,
        terms: (&crate::StateTerms<T>, &crate::StateTerms<T>),
        g: &T,
        scratch: &mut crate::FluxScratch<T>,
        out: &mut Flux<T>,
    ) {
        let _ = g;
        crate::flux_hll_davis_with_terms(left, right, terms, scratch, out)
    }
}

/// [`flux_hll_einfeldt`] as a [`NumericalFlux`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct HllEinfeldt;

impl NumericalFlux for HllEinfeldt {
    fn name(&self) -> &'static str {
        "hll-einfeldt"
    }
    fn positivity_preserving(&self) -> bool {
        true
    }
    fn flux<T: Real>(&self, left: &State<T>, right: &State<T>, g: &T) -> Flux<T> {
        flux_hll_einfeldt(left, right, g)
    }
}
