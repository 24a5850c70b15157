//! SPH smoothing kernels W(x, ℓ) in one space dimension, and the same profiles in the plane
//! ([`PlanarKernel`]: W₂(r, ℓ) = σ₂ f(r/ℓ)/ℓ²), generic over the float type.
//!
//! A kernel is a bell-shaped, compactly supported profile f(q) ≥ 0 of the dimensionless
//! distance q = |x|/ℓ (ℓ: smoothing length), with W(x, ℓ) = f(|x|/ℓ)/ℓ. It satisfies the
//! consistency conditions of Berthon, de Leffe & Michel-Dansac (FVCA VII 2014), after (3):
//! ∫ W dx = 1 and ∫ W' dx = 0, where W' = ∂W/∂x. The discrete analogues (4),
//! Σ_j ω_j W_ij = 1 and Σ_j ω_j W'_ij = 0, generally fail on a particle set; [`consistency_sums`]
//! reports them.
//!
//! | kernel | profile f(q) | support κ | reference |
//! |---|---|---|---|
//! | [`CubicSpline`] | 2/3 − q² + q³/2 (q < 1), (2 − q)³/6 (q < 2) | 2 | Monaghan, ARAA 30 (1992) |
//! | [`WendlandC2`] | 5/8 (1 − q/2)³ (1 + 3q/2) | 2 | Wendland, Adv. Comput. Math. 4 (1995) |
//! | [`WendlandC4`] | 3/4 (1 − q/2)⁵ (1 + 5q/2 + 2q²) | 2 | Wendland (1995) |
//! | [`QuinticSpline`] | [(3 − q)⁵₊ − 6 (2 − q)⁵₊ + 15 (1 − q)⁵₊]/120 | 3 | Morris, Fox & Zhu, JCP 136 (1997) |
//!
//! The [`Kernel`] trait is the extension point: implement
//! [`profile`](Kernel::profile), [`profile_derivative`](Kernel::profile_derivative) and
//! [`support`](Kernel::support) for your own kernel and every other crate of the workspace
//! accepts it.
//!
//! ```
//! use wbsph_kernels::{CubicSpline, Kernel};
//! let ell = 0.125f64;
//! // W'(x_i − x_j) for a right neighbour one spacing away: +1/(2ℓ²).
//! assert_eq!(CubicSpline.gradient(&-ell, &ell), 0.5 / (ell * ell));
//! ```

#![warn(missing_docs)]
// `!(x > y)` is deliberate throughout: unlike `x <= y` it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod consistency;
mod cubic;
mod kind;
mod planar;
mod quintic;
mod wendland;

pub use consistency::{consistency_sums, ConsistencyError, ConsistencySums};
pub use cubic::CubicSpline;
pub use kind::{KernelKind, UnknownKernel};
pub use planar::{planar_moment_by_quadrature, PlanarKernel};
pub use quintic::QuinticSpline;
pub use wendland::{WendlandC2, WendlandC4};

use core::fmt::Debug;
use wbsph_real::Real;

/// A radially symmetric 1D SPH kernel W(x, ℓ) = f(|x|/ℓ)/ℓ.
pub trait Kernel: Copy + Debug + Send + Sync {
    /// Short name, as accepted by [`KernelKind`]'s parser for the built-in kernels.
    fn name(&self) -> &'static str;

    /// Support radius κ in units of ℓ: f(q) = 0 for q ≥ κ.
    fn support<T: Real>(&self) -> T;

    /// The normalized profile f(q) for q ≥ 0, with ∫_ℝ f(|q|) dq = 1; zero for q ≥ κ.
    fn profile<T: Real>(&self, q: &T) -> T;

    /// f'(q) = df/dq for q ≥ 0; zero for q ≥ κ.
    fn profile_derivative<T: Real>(&self, q: &T) -> T;

    /// The planar moment m₂ = ∫_0^κ f(q) q dq, which gives the 2D normalisation
    /// σ₂ = 1/(2π m₂) of [`PlanarKernel`]. The default integrates by Gauss–Legendre on unit
    /// pieces ([`planar_moment_by_quadrature`]), exact to round-off for piecewise polynomials
    /// of degree ≤ 8 with integer knots; the built-in kernels return the exact rational.
    fn planar_moment<T: Real>(&self) -> T {
        planar_moment_by_quadrature(self, 1)
    }

    /// W(x, ℓ) = f(|x|/ℓ)/ℓ.
    fn value<T: Real>(&self, x: &T, ell: &T) -> T {
        self.profile(&(x.abs() / ell)) / ell
    }

    /// The paper's W'(x, ℓ) = ∂W/∂x = sign(x) f'(|x|/ℓ)/ℓ², so that
    /// W'_ij = W'(x_i − x_j, ℓ) is positive for a neighbour j to the right of i.
    fn gradient<T: Real>(&self, x: &T, ell: &T) -> T {
        let slope = self.profile_derivative(&(x.abs() / ell)) / ell / ell;
        if *x < T::zero() {
            -slope
        } else {
            slope
        }
    }
}

/// tⁿ by repeated multiplication, left to right. Not `powi`: `f64::powi` and MPFR's `pow`
/// round differently, and kernels must give the same bits in `f64` and `Mp<53>`.
pub(crate) fn power<T: Real>(t: &T, n: u32) -> T {
    let mut product = t.clone();
    for _ in 1..n {
        product *= t;
    }
    product
}

/// (1 − q/2)₊ⁿ, the factor shared by both Wendland kernels.
pub(crate) fn one_minus_half_q_pow<T: Real>(q: &T, n: u32) -> T {
    let t = T::one() - q.clone() / T::from_int(2);
    if t > T::zero() {
        power(&t, n)
    } else {
        T::zero()
    }
}

#[cfg(test)]
mod tests;

// The README's examples are compiled and run as doctests, so they cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
