//! The same kernels in the plane: W₂(r, ℓ) = σ₂ f(r/ℓ)/ℓ², r = |x|, with the 2D
//! normalisation σ₂ = 1 / (2π ∫_0^κ f(q) q dq) so that ∫_ℝ² W₂ dx = 1.
//!
//! The profile f is the one of [`Kernel`] (normalized on the line, ∫_ℝ f(|q|) dq = 1): only
//! the constant changes with the dimension. For the cubic B-spline σ₂ = 15/(7π), which is
//! Monaghan's 10/(7π) for the profile 1 − 3q²/2 + 3q³/4 (the line's profile is 2/3 of it).

use crate::Kernel;
use wbsph_real::Real;

/// ∫_0^κ f(q) q dq by 5-point Gauss–Legendre on `pieces_per_unit` equal pieces of every unit
/// interval [k, k + 1]: exact to round-off for piecewise polynomials of degree ≤ 8 with knots
/// at multiples of 1/`pieces_per_unit` (every built-in kernel, with 1).
pub fn planar_moment_by_quadrature<T: Real, K: Kernel>(kernel: &K, pieces_per_unit: u32) -> T {
    // Nodes ±(1/3)√(5 ∓ 2√(10/7)) and 0 on [−1, 1]; weights (322 ± 13√70)/900 and 128/225.
    let root = (T::from_ratio(10, 7)).sqrt() * T::from_int(2);
    let inner = (T::from_int(5) - root.clone()).sqrt() / T::from_int(3);
    let outer = (T::from_int(5) + root).sqrt() / T::from_int(3);
    let root70 = T::from_int(70).sqrt() * T::from_int(13);
    let w_inner = (T::from_int(322) + root70.clone()) / T::from_int(900);
    let w_outer = (T::from_int(322) - root70) / T::from_int(900);
    let w_centre = T::from_ratio(128, 225);
    let pieces = kernel.support::<f64>().ceil() as i64 * i64::from(pieces_per_unit.max(1));
    let half = T::from_ratio(1, 2 * i64::from(pieces_per_unit.max(1)));
    let g = |q: T| kernel.profile(&q) * &q;
    let mut total = T::zero();
    for k in 0..pieces {
        let mid = T::from_int(2 * k + 1) * &half;
        let mut piece = g(mid.clone()) * &w_centre;
        for (node, weight) in [(&inner, &w_inner), (&outer, &w_outer)] {
            let offset = node.clone() * &half;
            let pair = g(mid.clone() - &offset) + g(mid.clone() + &offset);
            piece += pair * weight;
        }
        total += piece * &half;
    }
    total
}

/// A [`Kernel`] in two space dimensions, with its normalisation σ₂ computed once at the
/// type's precision (π is correctly rounded for MPFR types).
///
/// ```
/// use wbsph_kernels::{CubicSpline, PlanarKernel};
/// let w = PlanarKernel::<f64, _>::new(CubicSpline);
/// // W₂(0, ℓ) = σ₂ f(0)/ℓ² = (15/(7π)) (2/3) = 10/(7π) for ℓ = 1.
/// assert!((w.value(&0.0, &1.0) - 10.0 / (7.0 * std::f64::consts::PI)).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarKernel<T, K> {
    kernel: K,
    sigma: T,
}

impl<T: Real, K: Kernel> PlanarKernel<T, K> {
    /// The kernel with σ₂ = 1/(2π [`Kernel::planar_moment`]).
    pub fn new(kernel: K) -> Self {
        let mut sigma = T::pi() * kernel.planar_moment::<T>();
        sigma.double();
        let sigma = T::one() / sigma;
        Self { kernel, sigma }
    }

    /// The 1D kernel whose profile this is.
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// σ₂.
    pub fn normalization(&self) -> &T {
        &self.sigma
    }

    /// Support radius κℓ.
    pub fn reach(&self, ell: &T) -> T {
        self.kernel.support::<T>() * ell
    }

    /// W₂(r, ℓ) = σ₂ f(r/ℓ)/ℓ² for r = |x| ≥ 0.
    pub fn value(&self, r: &T, ell: &T) -> T {
        self.kernel.profile(&(r.clone() / ell)) * &self.sigma / &ell.square()
    }

    /// ∂W₂/∂r = σ₂ f'(r/ℓ)/ℓ³ ≤ 0 for r ≥ 0: ∇_{x_i} W₂(x_i − x_j) = (∂W₂/∂r) (x_i − x_j)/r.
    /// The pair weight of TWO-D.md is c_ij = ω_i ω_j |∂W₂/∂r (r_ij)|.
    pub fn radial_derivative(&self, r: &T, ell: &T) -> T {
        let ell3 = ell.square() * ell;
        self.kernel.profile_derivative(&(r.clone() / ell)) * &self.sigma / &ell3
    }
}
