use crate::{central_minus_dissipation, Flux, NumericalFlux, State};
use wbsph_real::Real;

/// Rusanov (local Lax–Friedrichs) flux:
///
/// f = ½(F(U_L) + F(U_R)) − ½ λ (U_R − U_L),   λ = max(|u_L| + c_L, |u_R| + c_R).
///
/// One wave family bounds both: the most diffusive flux here, and positivity preserving
/// under the CFL condition.
pub fn flux_rusanov<T: Real>(left: &State<T>, right: &State<T>, g: &T) -> Flux<T> {
    let speed_l = left.u.abs() + left.celerity(g);
    let speed_r = right.u.abs() + right.celerity(g);
    let lambda = speed_l.max(speed_r);
    let dh = right.h.clone() - &left.h;
    let dq = right.q.clone() - &left.q;
    central_minus_dissipation(
        left,
        right,
        g,
        lambda.clone() * dh,
        lambda.clone() * dq,
        lambda,
    )
}

/// [`flux_rusanov`] as a [`NumericalFlux`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Rusanov;

impl NumericalFlux for Rusanov {
    fn name(&self) -> &'static str {
        "rusanov"
    }
    fn positivity_preserving(&self) -> bool {
        true
    }
    fn flux<T: Real>(&self, left: &State<T>, right: &State<T>, g: &T) -> Flux<T> {
        flux_rusanov(left, right, g)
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
        crate::flux_rusanov_into(left, right, g, scratch, out)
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
        crate::flux_rusanov_with_celerities(left, right, celerities, g, scratch, out)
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
        crate::flux_rusanov_with_terms(left, right, terms, scratch, out)
    }
}
