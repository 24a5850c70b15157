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
    pub(crate) two: T,
    pub(crate) half: T,
    pub(crate) zero: T,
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
            two: T::from_int(2),
            half: T::from_ratio(1, 2),
            zero: T::zero(),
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

/// c ← √(g h).
#[inline]
pub(crate) fn celerity_into<T: Real>(state: &State<T>, g: &T, c: &mut T) {
    c.clone_from(g);
    *c *= &state.h;
    c.sqrt_assign();
}

/// (mass, momentum) ← F(U) = (q, q u + g h²/2), `tmp` a temporary. Halving is a
/// multiplication by ½: the same correctly rounded value as a division by 2, and cheaper.
#[inline]
pub(crate) fn physical_flux_into<T: Real>(
    state: &State<T>,
    g: &T,
    half: &T,
    mass: &mut T,
    momentum: &mut T,
    tmp: &mut T,
) {
    mass.clone_from(&state.q);
    tmp.clone_from(g);
    *tmp *= &state.h;
    *tmp *= &state.h;
    *tmp *= half;
    momentum.clone_from(&state.q);
    *momentum *= &state.u;
    *momentum += &*tmp;
}

/// out ← ½(F_L + F_R − D) with D = (d_mass, d_momentum) given in `out.mass`, `out.momentum`
/// on entry: the in-place form of `central_minus_dissipation`.
#[inline]
pub(crate) fn central_minus_dissipation_into<T: Real>(
    left: &State<T>,
    right: &State<T>,
    g: &T,
    t: &mut [T; 12],
    half: &T,
    out: &mut Flux<T>,
) {
    let [ml, pl, mr, pr, tmp, ..] = t;
    physical_flux_into(left, g, half, ml, pl, tmp);
    physical_flux_into(right, g, half, mr, pr, tmp);
    // (ml + mr − d) · ½, as the value form computes it.
    *ml += &*mr;
    *ml -= &out.mass;
    *ml *= half;
    *pl += &*pr;
    *pl -= &out.momentum;
    *pl *= half;
    core::mem::swap(&mut out.mass, ml);
    core::mem::swap(&mut out.momentum, pl);
}

/// `*target` ← the smaller of `a` and `b` as [`Real::min`] picks it (`a` on ties).
fn min_into<T: Real>(a: &T, b: &T, target: &mut T) {
    target.clone_from(if b < a { b } else { a });
}

/// `*target` ← the larger of `a` and `b` as [`Real::max`] picks it (`a` on ties).
fn max_into<T: Real>(a: &T, b: &T, target: &mut T) {
    target.clone_from(if b > a { b } else { a });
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
    celerity_into(left, g, &mut scratch.cl);
    celerity_into(right, g, &mut scratch.cr);
    let FluxScratch {
        t,
        cl,
        cr,
        two,
        half,
        zero,
    } = scratch;
    hll_davis_core(left, right, cl, cr, g, t, [two, half, zero], out);
}

/// [`flux_hll_davis_into`] with the celerities c_L = √(g h_L), c_R = √(g h_R) given (a
/// caller that has them per particle saves two square roots per pair): the same bits.
#[inline]
pub fn flux_hll_davis_with_celerities<T: Real>(
    left: &State<T>,
    right: &State<T>,
    (cl, cr): (&T, &T),
    g: &T,
    scratch: &mut FluxScratch<T>,
    out: &mut Flux<T>,
) {
    let FluxScratch {
        t, two, half, zero, ..
    } = scratch;
    hll_davis_core(left, right, cl, cr, g, t, [two, half, zero], out);
}

#[allow(clippy::too_many_arguments)]
#[inline]
fn hll_davis_core<T: Real>(
    left: &State<T>,
    right: &State<T>,
    cl: &T,
    cr: &T,
    g: &T,
    t: &mut [T; 12],
    [two, half, zero]: [&T; 3],
    out: &mut Flux<T>,
) {
    let [width, upwinding, sl, sr, a, b, ml, pl, mr, pr, tmp, _] = t;
    a.clone_from(&left.u);
    *a -= cl;
    b.clone_from(&right.u);
    *b -= cr;
    min_into(a, b, sl);
    a.clone_from(&left.u);
    *a += cl;
    b.clone_from(&right.u);
    *b += cr;
    max_into(a, b, sr);
    a.clone_from(sl);
    a.abs_assign();
    b.clone_from(sr);
    b.abs_assign();
    max_into(a, b, &mut out.max_speed);
    if *sl >= *zero {
        physical_flux_into(left, g, half, &mut out.mass, &mut out.momentum, tmp);
        return;
    }
    if *sr <= *zero {
        physical_flux_into(right, g, half, &mut out.mass, &mut out.momentum, tmp);
        return;
    }
    // width, upwinding, jump weight (a), as `flux_hll_with_speeds`.
    width.clone_from(sr);
    *width -= &*sl;
    upwinding.clone_from(sr);
    *upwinding += &*sl;
    *upwinding /= &*width;
    a.clone_from(sl);
    *a *= &*sr;
    *a /= &*width;
    *a *= two;
    physical_flux_into(left, g, half, ml, pl, tmp);
    physical_flux_into(right, g, half, mr, pr, tmp);
    // D_mass = upwinding (m_R − m_L) − jump (h_R − h_L), D_momentum alike with q.
    b.clone_from(mr);
    *b -= &*ml;
    *b *= &*upwinding;
    tmp.clone_from(&right.h);
    *tmp -= &left.h;
    *tmp *= &*a;
    *b -= &*tmp;
    // ½(m_L + m_R − D_mass)
    *ml += &*mr;
    *ml -= &*b;
    *ml *= half;
    b.clone_from(pr);
    *b -= &*pl;
    *b *= &*upwinding;
    tmp.clone_from(&right.q);
    *tmp -= &left.q;
    *tmp *= &*a;
    *b -= &*tmp;
    *pl += &*pr;
    *pl -= &*b;
    *pl *= half;
    out.mass.clone_from(ml);
    out.momentum.clone_from(pl);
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
    celerity_into(left, g, &mut scratch.cl);
    celerity_into(right, g, &mut scratch.cr);
    let FluxScratch {
        t, cl, cr, half, ..
    } = scratch;
    rusanov_core(left, right, (cl, cr), g, t, half, out);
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
    let FluxScratch { t, half, .. } = scratch;
    rusanov_core(left, right, celerities, g, t, half, out);
}

#[inline]
fn rusanov_core<T: Real>(
    left: &State<T>,
    right: &State<T>,
    (cl, cr): (&T, &T),
    g: &T,
    t: &mut [T; 12],
    half: &T,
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
    out.mass.clone_from(&right.h);
    out.mass -= &left.h;
    out.mass *= &out.max_speed;
    out.momentum.clone_from(&right.q);
    out.momentum -= &left.q;
    out.momentum *= &out.max_speed;
    central_minus_dissipation_into(left, right, g, t, half, out);
}
