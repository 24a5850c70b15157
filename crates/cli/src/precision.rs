//! `--precision f32|f64|dd|mpN`, and the dispatch of generic code onto the matching type.

use core::fmt;
use core::str::FromStr;
use wbsph::riemann::{FluxKind, NumericalFlux};

/// Smallest and largest MPFR precision the tool accepts.
pub const MP_BITS: core::ops::RangeInclusive<u32> = 24..=4096;

/// A float type chosen at run time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// IEEE binary32.
    F32,
    /// IEEE binary64.
    F64,
    /// A double-word: two f64, 106 bits, each operation within a proven small multiple of
    /// 2⁻¹⁰⁶ ([`wbsph::real::Dd`]): quadruple precision at a fraction of MPFR's cost.
    Dd,
    /// MPFR with this many significand bits (`MpDyn` inside a precision scope: it computes
    /// exactly what `Mp<N>` computes).
    Mp(u32),
}

impl fmt::Display for Precision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Precision::F32 => f.write_str("f32"),
            Precision::F64 => f.write_str("f64"),
            Precision::Dd => f.write_str("dd"),
            Precision::Mp(bits) => write!(f, "mp{bits}"),
        }
    }
}

impl FromStr for Precision {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "f32" => Ok(Precision::F32),
            "f64" => Ok(Precision::F64),
            "dd" => Ok(Precision::Dd),
            _ => {
                let bits = text
                    .strip_prefix("mp")
                    .and_then(|n| n.parse::<u32>().ok())
                    .ok_or_else(|| {
                        format!("precision `{text}` is not f32, f64, dd or mpN (N bits)")
                    })?;
                if MP_BITS.contains(&bits) {
                    Ok(Precision::Mp(bits))
                } else {
                    Err(format!(
                        "precision mp{bits}: N must lie in {}..={}",
                        MP_BITS.start(),
                        MP_BITS.end()
                    ))
                }
            }
        }
    }
}

/// Runs generic code `$body` with the type alias `$t` bound to the precision's float type.
#[macro_export]
macro_rules! with_precision_type {
    ($precision:expr, $t:ident => $body:expr) => {
        match $precision {
            $crate::precision::Precision::F32 => {
                type $t = f32;
                $body
            }
            $crate::precision::Precision::F64 => {
                type $t = f64;
                $body
            }
            $crate::precision::Precision::Dd => {
                type $t = wbsph::real::Dd;
                $body
            }
            $crate::precision::Precision::Mp(bits) => {
                type $t = wbsph::real::MpDyn;
                wbsph::real::with_precision(bits, || $body).expect("bits validated on parsing")
            }
        }
    };
}

/// What a run needs of its float type beyond [`Real`]: how a line case's pair loop meets the
/// flux that `--flux` names.
///
/// The pair loop is compiled once per precision × scheme × flux type. In f64 on the line the
/// flux is a zero-sized type, matched once outside the loop ([`with_flux!`]), so it inlines
/// into the pair loop: matching per pair costs 3 to 15 % of a line run's speed in
/// `wbsph bench`. At the other precisions [`FluxKind`] itself is the flux: it matches per call
/// and forwards every form to the flux it names, so it gives the same bits. In MPFR one pair
/// costs hundreds of MPFR calls and the match does not show; in f32 it costs what it costs
/// in f64, and buys a fifth of the f32 code to build. (Planar runs use `FluxKind` at every
/// precision: a planar pair costs far more than the match, once the fluxes that are calls
/// get copies of the states (`NumericalFlux::flux_into`'s default), so that the pair loop's
/// temporaries stay in registers; `wbsph bench` times that loop.)
///
/// [`Real`]: wbsph::real::Real
/// [`with_flux!`]: wbsph::riemann::with_flux
pub trait RunFloat: wbsph::real::Real {
    /// `body.run(flux)` on the line, with the flux `kind` names.
    fn with_line_flux<B: FluxBody<Self>>(kind: FluxKind, body: B) -> B::Output;
}

/// Code generic over the flux, run by [`RunFloat::with_line_flux`].
pub trait FluxBody<T> {
    /// What the body returns.
    type Output;
    /// The body, on `flux`.
    fn run<F: NumericalFlux + 'static>(self, flux: F) -> Self::Output;
}

impl RunFloat for f64 {
    fn with_line_flux<B: FluxBody<Self>>(kind: FluxKind, body: B) -> B::Output {
        wbsph::riemann::with_flux!(kind, f => body.run(f))
    }
}

impl RunFloat for f32 {
    fn with_line_flux<B: FluxBody<Self>>(kind: FluxKind, body: B) -> B::Output {
        body.run(kind)
    }
}

// The double-word as MPFR: matching the flux per call costs little beside a double-word
// pair (measured: the statically dispatched flux ran the lake at rest no faster), and a
// copy of the line loop per flux would lengthen the build.
impl RunFloat for wbsph::real::Dd {
    fn with_line_flux<B: FluxBody<Self>>(kind: FluxKind, body: B) -> B::Output {
        body.run(kind)
    }
}

impl RunFloat for wbsph::real::MpDyn {
    fn with_line_flux<B: FluxBody<Self>>(kind: FluxKind, body: B) -> B::Output {
        body.run(kind)
    }
}
