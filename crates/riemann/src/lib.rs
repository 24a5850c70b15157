//! Numerical fluxes for the one-dimensional shallow-water equations
//!
//! ∂_t h + ∂_x (h u) = 0,   ∂_t (h u) + ∂_x (h u² + g h²/2) = 0,
//!
//! generic over the float type. Each flux takes the left and right [`State`]s of a Riemann
//! problem and returns the interface [`Flux`] together with the largest wave speed it used,
//! for the CFL condition. Waves: a 1-wave (speed u − c) and a 2-wave (u + c), c = √(g h).
//!
//! | function | solver | reference |
//! |---|---|---|
//! | [`flux_rusanov`] | local Lax–Friedrichs | Rusanov (1961) |
//! | [`flux_hll_davis`] | HLL, speeds min/max(u ∓ c) | Harten, Lax & van Leer, SIAM Rev. 25 (1983); Davis, SISSC 9 (1988) |
//! | [`flux_hll_einfeldt`] | HLL, speeds with Roe averages | Einfeldt, SINUM 25 (1988) |
//! | [`flux_roe`] | Roe, Harten–Hyman entropy fix | Roe, JCP 43 (1981); Harten & Hyman, JCP 50 (1983) |
//! | [`flux_godunov`] | exact Riemann solver | Toro, *Shock-capturing methods for free-surface shallow flows* (2001) |
//!
//! In the plane, [`flux_rotated`] applies any of them to the normal problem of an interface
//! and upwinds the tangential velocity.
//!
//! In the well-balanced hybrid SPH scheme of Berthon, de Leffe & Michel-Dansac (FVCA VII
//! 2014) these fluxes are applied to V = (H, H u), H = h + Z the free surface: pass
//! `State::from_depth_velocity(H, u)`.
//!
//! ```
//! use wbsph_riemann::{flux_hll_davis, State};
//! let g = 9.81f64;
//! let rest = State::from_depth_velocity(0.5, 0.0);
//! let f = flux_hll_davis(&rest, &rest, &g);
//! assert_eq!((f.mass, f.momentum), (0.0, g * 0.5 * 0.5 / 2.0)); // the paper's (10)
//! ```

#![warn(missing_docs)]
// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod exact;
mod hll;
mod inplace;
mod kind;
mod roe;
mod rotated;
mod rusanov;

pub use exact::{flux_godunov, solve_exact, ExactSolution, Godunov, Wave};
pub use hll::{flux_hll_davis, flux_hll_einfeldt, HllDavis, HllEinfeldt};
pub use inplace::{
    flux_hll_davis_into, flux_hll_davis_with_celerities, flux_hll_davis_with_terms,
    flux_rusanov_into, flux_rusanov_with_celerities, flux_rusanov_with_terms, FluxScratch,
    StateTerms,
};
pub use kind::{FluxKind, UnknownFlux};
pub use roe::{flux_roe, Roe};
pub use rotated::{
    flux_rotated, flux_rotated_into, flux_rotated_into_with_celerities, physical_flux_planar,
    PlanarFlux, PlanarState, RotatedScratch,
};
pub use rusanov::{flux_rusanov, Rusanov};

use core::fmt::Debug;
use wbsph_real::Real;

/// A shallow-water state: depth h ≥ 0, velocity u and discharge q = h u.
///
/// Both u and q are stored because fluxes need both and particles reuse one state in many
/// pairs: computing u = q/h once per particle instead of once per pair.
#[derive(Debug, Clone, PartialEq)]
pub struct State<T> {
    /// Depth h.
    pub h: T,
    /// Velocity u (0 where h = 0).
    pub u: T,
    /// Discharge q = h u.
    pub q: T,
}

impl<T: Real> State<T> {
    /// From depth and velocity.
    pub fn from_depth_velocity(h: T, u: T) -> Self {
        let q = h.clone() * &u;
        Self { h, u, q }
    }

    /// From depth and discharge; the velocity of a dry state (h = 0) is 0.
    pub fn from_depth_discharge(h: T, q: T) -> Self {
        let u = if h > T::zero() {
            q.clone() / &h
        } else {
            T::zero()
        };
        Self { h, u, q }
    }

    /// The state seen in a mirror x ↦ −x: same depth, opposite velocity.
    pub fn mirrored(&self) -> Self {
        Self {
            h: self.h.clone(),
            u: -self.u.clone(),
            q: -self.q.clone(),
        }
    }

    /// Celerity c = √(g h).
    pub fn celerity(&self, g: &T) -> T {
        (g.clone() * &self.h).sqrt()
    }
}

/// The depth below which a state counts as a thin layer for its velocity: h_ε = √ε of the
/// type (1.5e-8 in f64, 1.4e-17 at 113 bits; depths are in the length unit of the case,
/// metres for the built-in ones). See [`desingularized_velocity`].
pub fn thin_layer_depth<T: Real>() -> T {
    T::epsilon().sqrt()
}

/// The velocity of a state (h, q) that never divides by a vanishing depth:
///
/// u = q/h for h ≥ h_ε,   u = 2 h q / (h² + h_ε²) for 0 ≤ h < h_ε,
///
/// the desingularization of Kurganov & Petrova (Commun. Math. Sci. 5, 2007, eq. (2.17)) with
/// squares instead of fourth powers: continuous at h = h_ε, |u| ≤ |q|/h_ε, and u = 0 on a dry
/// state. Above h_ε it is the plain quotient, so wet states get the same bits as before.
/// `thin` is h_ε, usually [`thin_layer_depth`].
pub fn desingularized_velocity<T: Real>(h: &T, q: &T, thin: &T) -> T {
    if *h >= *thin {
        q.clone() / h
    } else if h.gt_zero() {
        let mut two_hq = h.clone() * q;
        two_hq.double();
        two_hq / (h.square() + thin.square())
    } else {
        T::zero()
    }
}

/// A numerical flux through an interface, and the largest |wave speed| it involved.
#[derive(Debug, Clone, PartialEq)]
pub struct Flux<T> {
    /// Mass flux (first component).
    pub mass: T,
    /// Momentum flux (second component).
    pub momentum: T,
    /// max |λ| over the waves the solver used: the CFL condition's speed.
    pub max_speed: T,
}

/// The physical flux F(U) = (q, q u + g h²/2).
pub fn physical_flux<T: Real>(state: &State<T>, g: &T) -> (T, T) {
    let pressure = g.clone() * &state.h * &state.h / T::from_int(2);
    (state.q.clone(), state.q.clone() * &state.u + pressure)
}

/// A two-point numerical flux f^Δx(U_L, U_R) for the shallow-water system.
///
/// Implementations must be consistent (f(U, U) = F(U)) and should be mirror symmetric:
/// with M(h, q) = (h, −q), f(M U_R, M U_L) = (−f_mass, f_momentum)(U_L, U_R). The hybrid
/// SPH operator solves each pair's problem once, left state = the particle at smaller x.
///
/// This trait is the extension point for user-written fluxes:
///
/// ```
/// use wbsph_real::Real;
/// use wbsph_riemann::{physical_flux, Flux, NumericalFlux, State};
///
/// /// Central flux with a fixed dissipation speed (a toy).
/// #[derive(Debug, Clone, Copy)]
/// struct FixedSpeed;
/// impl NumericalFlux for FixedSpeed {
///     fn name(&self) -> &'static str { "fixed-speed" }
///     fn flux<T: Real>(&self, l: &State<T>, r: &State<T>, g: &T) -> Flux<T> {
///         let speed = T::from_int(10);
///         let (ml, pl) = physical_flux(l, g);
///         let (mr, pr) = physical_flux(r, g);
///         let half = T::from_ratio(1, 2);
///         Flux {
///             mass: (ml + mr - speed.clone() * (r.h.clone() - &l.h)) * &half,
///             momentum: (pl + pr - speed.clone() * (r.q.clone() - &l.q)) * &half,
///             max_speed: speed,
///         }
///     }
/// }
/// let s = State::from_depth_velocity(1.0f64, 0.5);
/// assert_eq!(FixedSpeed.flux(&s, &s, &9.81).mass, 0.5);
/// ```
pub trait NumericalFlux: Copy + Debug + Send + Sync {
    /// Short name, as accepted by [`FluxKind`]'s parser for the built-in fluxes.
    fn name(&self) -> &'static str;

    /// Whether the mass flux is bounded by the depth of the side it drains:
    /// f_h(U_L, U_R) ≤ λ h_L and −f_h(U_L, U_R) ≤ λ h_R, λ the flux's `max_speed`. This is the
    /// property that makes a first-order scheme on it keep h ≥ 0 under the CFL condition
    /// (see `wbsph_sph::SphHr`) and lets dry states (h = 0) in. HLL (either speed
    /// estimate), Rusanov and Godunov have it; Roe's linearization does not (it can create
    /// negative depths at a dry front). The default is `false`: a flux must claim it.
    fn positivity_preserving(&self) -> bool {
        false
    }

    /// The interface flux between `left` and `right` (left at smaller x), gravity `g`.
    fn flux<T: Real>(&self, left: &State<T>, right: &State<T>, g: &T) -> Flux<T>;

    /// The same flux written into `out`, using `scratch` for temporaries: the hot-loop
    /// form. Must give the same bits as [`flux`](Self::flux). The default calls `flux`
    /// (allocating for MPFR types); HLL (Davis) and Rusanov compute in place.
    ///
    /// The default is always inlined and, where a copy is free (f64, f32), hands `flux`
    /// copies of the states: `flux` may be a call (Roe, Godunov), and a call given the
    /// caller's states, scratch or output lets their address escape, so that a pair loop
    /// keeps all its temporaries in memory, stored and reloaded at every pair (a quarter
    /// of a planar f64 run's steps).
    #[inline(always)]
    fn flux_into<T: Real>(
        &self,
        left: &State<T>,
        right: &State<T>,
        g: &T,
        scratch: &mut FluxScratch<T>,
        out: &mut Flux<T>,
    ) {
        let _ = scratch;
        *out = if T::CLONE_IS_CHEAP {
            let (left, right) = (left.clone(), right.clone());
            self.flux(&left, &right, g)
        } else {
            self.flux(left, right, g)
        };
    }

    /// [`flux_into`](Self::flux_into) with the celerities c = √(g h) of both states given,
    /// for callers that compute them once per particle rather than twice per pair. Must give
    /// the same bits as [`flux`](Self::flux) when `celerities` are √(g h_L), √(g h_R)
    /// computed as `(g · h).sqrt()`. The default ignores them (and inlines, as
    /// [`flux_into`](Self::flux_into)'s).
    #[inline(always)]
    fn flux_into_with_celerities<T: Real>(
        &self,
        left: &State<T>,
        right: &State<T>,
        celerities: (&T, &T),
        g: &T,
        scratch: &mut FluxScratch<T>,
        out: &mut Flux<T>,
    ) {
        let _ = celerities;
        self.flux_into(left, right, g, scratch, out);
    }

    /// [`flux_into`](Self::flux_into) with both states' [`StateTerms`] (celerity √(g h) and
    /// momentum flux q u + g h²/2, from [`StateTerms::compute`]) given, for callers that
    /// compute them once per particle rather than twice per pair. Must give the same bits as
    /// [`flux`](Self::flux). The default uses the celerities only (and inlines).
    #[inline(always)]
    fn flux_into_with_terms<T: Real>(
        &self,
        left: &State<T>,
        right: &State<T>,
        terms: (&StateTerms<T>, &StateTerms<T>),
        g: &T,
        scratch: &mut FluxScratch<T>,
        out: &mut Flux<T>,
    ) {
        let celerities = (&terms.0.celerity, &terms.1.celerity);
        self.flux_into_with_celerities(left, right, celerities, g, scratch, out);
    }
}

/// ½(F_L + F_R) − ½ D, the central form every symmetric flux here is written in: it returns
/// F(U) exactly for U_L = U_R (D = 0), and is mirror symmetric bit for bit.
pub(crate) fn central_minus_dissipation<T: Real>(
    left: &State<T>,
    right: &State<T>,
    g: &T,
    dissipation_mass: T,
    dissipation_momentum: T,
    max_speed: T,
) -> Flux<T> {
    let (ml, pl) = physical_flux(left, g);
    let (mr, pr) = physical_flux(right, g);
    let half = T::from_ratio(1, 2);
    Flux {
        mass: (ml + mr - dissipation_mass) * &half,
        momentum: (pl + pr - dissipation_momentum) * &half,
        max_speed,
    }
}

#[cfg(test)]
mod rotated_tests;
#[cfg(test)]
mod tests;

// The README's examples are compiled and run as doctests, so they cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
