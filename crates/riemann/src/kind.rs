use crate::{Flux, FluxScratch, NumericalFlux, State, StateTerms};
use core::fmt;
use core::str::FromStr;
use thiserror::Error;
use wbsph_real::Real;

/// The built-in fluxes, chosen by name at run time.
///
/// `FluxKind` implements [`NumericalFlux`] by matching per call, every method (the in-place
/// forms too) forwarded to the chosen flux, so it gives that flux's bits. An f64 hot loop
/// should rather match once, outside the loop, onto the zero-sized flux types
/// ([`with_flux!`](crate::with_flux)) so the flux inlines into the pair loop; where the
/// arithmetic itself costs far more than a branch (MPFR), a loop on `FluxKind` is one
/// compiled copy instead of five at no measurable cost (the `wbsph` tool does that).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FluxKind {
    /// [`Rusanov`](crate::Rusanov), name `rusanov`.
    Rusanov,
    /// [`HllDavis`](crate::HllDavis), name `hll`.
    Hll,
    /// [`HllEinfeldt`](crate::HllEinfeldt), name `hll-einfeldt`.
    HllEinfeldt,
    /// [`Roe`](crate::Roe), name `roe`.
    Roe,
    /// [`Godunov`](crate::Godunov), name `godunov`.
    Godunov,
}

impl FluxKind {
    /// Every built-in flux.
    pub const ALL: [FluxKind; 5] = [
        FluxKind::Rusanov,
        FluxKind::Hll,
        FluxKind::HllEinfeldt,
        FluxKind::Roe,
        FluxKind::Godunov,
    ];
}

/// A flux name that is not one of [`FluxKind::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown flux `{name}` (expected one of: rusanov, hll, hll-einfeldt, roe, godunov)")]
pub struct UnknownFlux {
    /// The name given.
    pub name: String,
}

impl FromStr for FluxKind {
    type Err = UnknownFlux;
    fn from_str(name: &str) -> Result<Self, UnknownFlux> {
        FluxKind::ALL
            .into_iter()
            .find(|kind| kind.name() == name.trim())
            .ok_or_else(|| UnknownFlux {
                name: name.to_owned(),
            })
    }
}

impl fmt::Display for FluxKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl NumericalFlux for FluxKind {
    fn name(&self) -> &'static str {
        crate::with_flux!(self, f => f.name())
    }
    fn flux<T: Real>(&self, left: &State<T>, right: &State<T>, g: &T) -> Flux<T> {
        crate::with_flux!(self, f => f.flux(left, right, g))
    }
    fn positivity_preserving(&self) -> bool {
        crate::with_flux!(self, f => f.positivity_preserving())
    }
    fn flux_into<T: Real>(
        &self,
        left: &State<T>,
        right: &State<T>,
        g: &T,
        scratch: &mut FluxScratch<T>,
        out: &mut Flux<T>,
    ) {
        crate::with_flux!(self, f => f.flux_into(left, right, g, scratch, out))
    }
    // Inlined into the caller's pair loop (the plane's, where it is the flux at every
    // precision): called, the match's states and results went through memory.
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
        crate::with_flux!(self, f => {
            f.flux_into_with_celerities(left, right, celerities, g, scratch, out)
        })
    }
    fn flux_into_with_terms<T: Real>(
        &self,
        left: &State<T>,
        right: &State<T>,
        terms: (&StateTerms<T>, &StateTerms<T>),
        g: &T,
        scratch: &mut FluxScratch<T>,
        out: &mut Flux<T>,
    ) {
        crate::with_flux!(self, f => f.flux_into_with_terms(left, right, terms, g, scratch, out))
    }
}

/// Runs `$body` with `$f` bound to the zero-sized flux type of a [`FluxKind`] value: match
/// once, outside the hot loop, so the loop itself is statically dispatched.
///
/// ```
/// use wbsph_riemann::{with_flux, FluxKind, NumericalFlux, State};
/// let kind: FluxKind = "roe".parse().unwrap();
/// let s = State::from_depth_velocity(1.0f64, 0.5);
/// let mass = with_flux!(kind, f => f.flux(&s, &s, &9.81).mass);
/// assert_eq!(mass, 0.5);
/// ```
#[macro_export]
macro_rules! with_flux {
    ($kind:expr, $f:ident => $body:expr) => {
        match $kind {
            $crate::FluxKind::Rusanov => {
                let $f = $crate::Rusanov;
                $body
            }
            $crate::FluxKind::Hll => {
                let $f = $crate::HllDavis;
                $body
            }
            $crate::FluxKind::HllEinfeldt => {
                let $f = $crate::HllEinfeldt;
                $body
            }
            $crate::FluxKind::Roe => {
                let $f = $crate::Roe;
                $body
            }
            $crate::FluxKind::Godunov => {
                let $f = $crate::Godunov;
                $body
            }
        }
    };
}
