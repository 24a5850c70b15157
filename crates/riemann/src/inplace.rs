//! Allocation-free flux evaluation: the same operations as the value-returning fluxes, in
//! the same order (so the same bits), on reused storage. For `f64` this changes nothing;
//! for MPFR types every value returned by `flux` is a heap allocation, which these avoid.

use crate::{Flux, State};
use wbsph_real::Real;

/// Temporaries for [`NumericalFlux::flux_into`](crate::NumericalFlux::flux_into), made once
/// and reused for every pair (their MPFR limbs are allocated once).
#[derive(Debug, Clone)]
pub struct FluxScratch<T> {
    pub(crate) t: [T; 12],
    /// The two celerities, when the caller does not give them.
    pub(crate) cl: T,
    pub(crate) cr: T,
    /// The two momentum fluxes, when the caller does not give them.
    pub(crate) pl: T,
    pub(crate) pr: T,
}

impl<T: Real> Default for FluxScratch<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> FluxScratch<T> {
    /// Fresh temporaries at the type's precision (on the calling thread, for `MpDyn`).
    pub fn new() -> Self {
        Self {
            t: core::array::from_fn(|_| T::zero()),
            cl: T::zero(),
            cr: T::zero(),
            pl: T::zero(),
            pr: T::zero(),
        }
    }
}

impl<T: Real> Flux<T> {
    /// A zero flux, storage for [`flux_into`](crate::NumericalFlux::flux_into).
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            momentum: T::zero(),
            max_speed: T::zero(),
        }
    }
}

/// What a caller that meets each state in several pairs can compute once per state for
/// [`NumericalFlux::flux_into_with_terms`](crate::NumericalFlux::flux_into_with_terms): the
/// celerity c = √(g h) and the momentum component q u + g h²/2 of the physical flux F(U).
#[derive(Debug, Clone)]
pub struct StateTerms<T> {
    /// c = √(g h).
    pub celerity: T,
    /// q u + g h²/2.
    pub momentum_flux: T,
}

impl<T: Real> Default for StateTerms<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> StateTerms<T> {
    /// Zero terms, storage for [`compute`](Self::compute).
    pub fn new() -> Self {
        Self {
            celerity: T::zero(),
            momentum_flux: T::zero(),
        }
    }

    /// The terms of `state` under gravity `g`, in place (`tmp` a temporary), with the
    /// operations the fluxes use, so that the fluxes give the same bits with them.
    #[inline]
    pub fn compute(&mut self, state: &State<T>, g: &T, tmp: &mut T) {
        // g h once for both: (g h) h/2 + q u, then √(g h); the operations of
        // `celerity_into` and `momentum_flux_into`, one product fewer.
        let gh = &mut self.celerity;
        gh.assign_mul(g, &state.h);
        tmp.assign_mul(gh, &state.h);
        tmp.halve();
        self.momentum_flux.assign_mul(&state.q, &state.u);
        self.momentum_flux += &*tmp;
        self.celerity.sqrt_assign();
    }
}

/// c ← √(g h).
#[inline]
pub(crate) fn celerity_into<T: Real>(state: &State<T>, g: &T, c: &mut T) {
    c.assign_mul(g, &state.h);
    c.sqrt_assign();
}

/// momentum ← q u + g h²/2, the momentum component of F(U) (its mass component is q
/// itself), `tmp` a temporary. Halving is a multiplication by ½: the same correctly rounded
/// value as a division by 2, and cheaper.
#[inline]
pub(crate) fn momentum_flux_into<T: Real>(state: &State<T>, g: &T, momentum: &mut T, tmp: &mut T) {
    tmp.assign_mul(g, &state.h);
    *tmp *= &state.h;
    tmp.halve();
    momentum.assign_mul(&state.q, &state.u);
    *momentum += &*tmp;
}

/// out ← ½(F_L + F_R − D) with D = (d_mass, d_momentum) given in `out.mass`, `out.momentum`
/// on entry and the momentum fluxes (p_L, p_R): the in-place form of
/// `central_minus_dissipation`.
#[inline]
pub(crate) fn central_minus_dissipation_into<T: Real>(
    left: &State<T>,
    right: &State<T>,
    (pl, pr): (&T, &T),
    t: &mut [T; 12],
    out: &mut Flux<T>,
) {
    let [mass, momentum, ..] = t;
    // (ml + mr − d) · ½, as the value form computes it; the mass fluxes are q_L, q_R.
    mass.assign_add(&left.q, &right.q);
    *mass -= &out.mass;
    mass.halve();
    momentum.assign_add(pl, pr);
    *momentum -= &out.momentum;
    momentum.halve();
    core::mem::swap(&mut out.mass, mass);
    core::mem::swap(&mut out.momentum, momentum);
}

/// `*target` ← the larger of `a` and `b` as [`Real::max`] picks it (`a` on ties).
fn max_into<T: Real>(a: &T, b: &T, target: &mut T) {
    target.clone_from(if b > a { b } else { a });
}

/// `[c_L, c_R, p_L, p_R]` for the flux cores, computed into `scratch` (the celerities only
/// if not `given`), with the rest of the scratch storage.
#[inline]
fn computed_terms<'a, T: Real>(
    (left, right): (&State<T>, &State<T>),
    given: Option<(&'a T, &'a T)>,
    g: &T,
    scratch: &'a mut FluxScratch<T>,
) -> ([&'a T; 4], &'a mut [T; 12]) {
    let FluxScratch { t, cl, cr, pl, pr } = scratch;
    let (cl, cr) = match given {
        Some(celerities) => celerities,
        None => {
            celerity_into(left, g, cl);
            celerity_into(right, g, cr);
            (&*cl, &*cr)
        }
    };
    momentum_flux_into(left, g, pl, &mut t[0]);
    momentum_flux_into(right, g, pr, &mut t[0]);
    ([cl, cr, pl, pr], t)
}

/// `[c_L, c_R, p_L, p_R]` from both states' [`StateTerms`].
fn given_terms<'a, T>((tl, tr): (&'a StateTerms<T>, &'a StateTerms<T>)) -> [&'a T; 4] {
    [
        &tl.celerity,
        &tr.celerity,
        &tl.momentum_flux,
        &tr.momentum_flux,
    ]
}

/// [`flux_hll_davis`](crate::flux_hll_davis), in place: the same operations in the same
/// order, hence the same bits.
#[inline]
pub fn flux_hll_davis_into<T: Real>(
    left: &State<T>,
    right: &State<T>,
    g: &T,
    scratch: &mut FluxScratch<T>,
    out: &mut Flux<T>,
) {
    let (terms, t) = computed_terms((left, right), None, g, scratch);
    hll_davis_core(left, right, terms, t, out);
}

/// [`flux_hll_davis_into`] with the celerities c_L = √(g h_L), c_R = √(g h_R) given (a
/// caller that has them per particle saves two square roots per pair): the same bits.
#[inline]
pub fn flux_hll_davis_with_celerities<T: Real>(
    left: &State<T>,
    right: &State<T>,
    celerities: (&T, &T),
    g: &T,
    scratch: &mut FluxScratch<T>,
    out: &mut Flux<T>,
) {
    let (terms, t) = computed_terms((left, right), Some(celerities), g, scratch);
    hll_davis_core(left, right, terms, t, out);
}

/// [`flux_hll_davis_into`] with both states' [`StateTerms`] given (a caller that has them
/// per particle saves two square roots and six products per pair): the same bits.
#[inline]
pub fn flux_hll_davis_with_terms<T: Real>(
    left: &State<T>,
    right: &State<T>,
    terms: (&StateTerms<T>, &StateTerms<T>),
    scratch: &mut FluxScratch<T>,
    out: &mut Flux<T>,
) {
    let terms = given_terms(terms);
    hll_davis_core(left, right, terms, &mut scratch.t, out);
}

/// HLL (Davis speeds) from the states, their celerities and momentum fluxes
/// `[c_L, c_R, p_L, p_R]`.
#[inline]
fn hll_davis_core<T: Real>(
    left: &State<T>,
    right: &State<T>,
    [cl, cr, pl, pr]: [&T; 4],
    t: &mut [T; 12],
    out: &mut Flux<T>,
) {
    let [width, upwinding, sl, sr, a, b, tmp, jump_q, ..] = t;
    // s_L = min(u_L − c_L, u_R − c_R) and s_R = max(u_L + c_L, u_R + c_R), the values
    // `Real::min` and `Real::max` pick, computed in place and swapped rather than copied
    // (two MPFR copies a pair fewer).
    sl.assign_sub(&left.u, cl);
    a.assign_sub(&right.u, cr);
    if *a < *sl {
        core::mem::swap(sl, a);
    }
    sr.assign_add(&left.u, cl);
    a.assign_add(&right.u, cr);
    if *a > *sr {
        core::mem::swap(sr, a);
    }
    out.max_speed.assign_max_abs(sl, sr);
    // Supersonic: the upwind state's physical flux F = (q, p).
    if sl.ge_zero() {
        out.mass.clone_from(&left.q);
        out.momentum.clone_from(pl);
        return;
    }
    if sr.le_zero() {
        out.mass.clone_from(&right.q);
        out.momentum.clone_from(pr);
        return;
    }
    // width, upwinding, jump weight (a), as `flux_hll_with_speeds`.
    width.assign_sub(sr, sl);
    upwinding.assign_add(sr, sl);
    *upwinding /= &*width;
    a.assign_mul(sl, sr);
    *a /= &*width;
    a.double();
    // D_mass = upwinding (m_R − m_L) − jump (h_R − h_L), D_momentum alike with q; the mass
    // fluxes m are q, so q_R − q_L serves both.
    jump_q.assign_sub(&right.q, &left.q);
    b.assign_mul(jump_q, upwinding);
    tmp.assign_sub(&right.h, &left.h);
    *tmp *= &*a;
    *b -= &*tmp;
    // ½(m_L + m_R − D_mass)
    out.mass.assign_add(&left.q, &right.q);
    out.mass -= &*b;
    out.mass.halve();
    b.assign_sub(pr, pl);
    *b *= &*upwinding;
    tmp.assign_mul(jump_q, a);
    *b -= &*tmp;
    out.momentum.assign_add(pl, pr);
    out.momentum -= &*b;
    out.momentum.halve();
}

/// [`flux_rusanov`](crate::flux_rusanov), in place: the same bits.
#[inline]
pub fn flux_rusanov_into<T: Real>(
    left: &State<T>,
    right: &State<T>,
    g: &T,
    scratch: &mut FluxScratch<T>,
    out: &mut Flux<T>,
) {
    let (terms, t) = computed_terms((left, right), None, g, scratch);
    rusanov_core(left, right, terms, t, out);
}

/// [`flux_rusanov_into`] with the celerities given: the same bits.
#[inline]
pub fn flux_rusanov_with_celerities<T: Real>(
    left: &State<T>,
    right: &State<T>,
    celerities: (&T, &T),
    g: &T,
    scratch: &mut FluxScratch<T>,
    out: &mut Flux<T>,
) {
    let (terms, t) = computed_terms((left, right), Some(celerities), g, scratch);
    rusanov_core(left, right, terms, t, out);
}

/// [`flux_rusanov_into`] with both states' [`StateTerms`] given: the same bits.
#[inline]
pub fn flux_rusanov_with_terms<T: Real>(
    left: &State<T>,
    right: &State<T>,
    terms: (&StateTerms<T>, &StateTerms<T>),
    scratch: &mut FluxScratch<T>,
    out: &mut Flux<T>,
) {
    rusanov_core(left, right, given_terms(terms), &mut scratch.t, out);
}

/// Rusanov from the states, their celerities and momentum fluxes `[c_L, c_R, p_L, p_R]`.
#[inline]
fn rusanov_core<T: Real>(
    left: &State<T>,
    right: &State<T>,
    [cl, cr, pl, pr]: [&T; 4],
    t: &mut [T; 12],
    out: &mut Flux<T>,
) {
    {
        let [a, b, ..] = &mut *t;
        a.clone_from(&left.u);
        a.abs_assign();
        *a += cl;
        b.clone_from(&right.u);
        b.abs_assign();
        *b += cr;
        max_into(a, b, &mut out.max_speed);
    }
    out.mass.assign_sub(&right.h, &left.h);
    out.mass *= &out.max_speed;
    out.momentum.assign_sub(&right.q, &left.q);
    out.momentum *= &out.max_speed;
    central_minus_dissipation_into(left, right, (pl, pr), t, out);
}
