use crate::{one_minus_half_q_pow, Kernel};
use wbsph_real::Real;

/// Wendland's C² kernel in 1D (Wendland, "Piecewise polynomial, positive definite and
/// compactly supported radial functions of minimal degree", Adv. Comput. Math. 4, 1995),
/// φ(r) = (1 − r)³₊ (3r + 1) scaled to support 2ℓ and unit mass:
///
/// f(q) = 5/8 (1 − q/2)³ (1 + 3q/2),   f'(q) = −15/8 q (1 − q/2)².
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WendlandC2;

impl Kernel for WendlandC2 {
    fn name(&self) -> &'static str {
        "wendland-c2"
    }
    fn support<T: Real>(&self) -> T {
        T::from_int(2)
    }
    fn profile<T: Real>(&self, q: &T) -> T {
        let poly = T::one() + q.clone() * T::from_ratio(3, 2);
        T::from_ratio(5, 8) * one_minus_half_q_pow(q, 3) * poly
    }
    fn profile_derivative<T: Real>(&self, q: &T) -> T {
        -T::from_ratio(15, 8) * q * one_minus_half_q_pow(q, 2)
    }
    /// ∫_0^2 f(q) q dq = 1/4 (Beta integrals in s = q/2), so σ₂ = 2/π. This is the line's
    /// Wendland function in the plane, not the plane's own C² function (1 − r)⁴(4r + 1).
    fn planar_moment<T: Real>(&self) -> T {
        T::from_ratio(1, 4)
    }
}

/// Wendland's C⁴ kernel in 1D (Wendland 1995), φ(r) = (1 − r)⁵₊ (8r² + 5r + 1) scaled to
/// support 2ℓ and unit mass:
///
/// f(q) = 3/4 (1 − q/2)⁵ (1 + 5q/2 + 2q²),   f'(q) = −21/8 q (1 + 2q) (1 − q/2)⁴.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WendlandC4;

impl Kernel for WendlandC4 {
    fn name(&self) -> &'static str {
        "wendland-c4"
    }
    fn support<T: Real>(&self) -> T {
        T::from_int(2)
    }
    fn profile<T: Real>(&self, q: &T) -> T {
        // 1 + q(5/2 + 2q)
        let poly = T::one() + q.clone() * (T::from_ratio(5, 2) + q.clone() * T::from_int(2));
        T::from_ratio(3, 4) * one_minus_half_q_pow(q, 5) * poly
    }
    fn profile_derivative<T: Real>(&self, q: &T) -> T {
        let poly = T::one() + q.clone() * T::from_int(2);
        -T::from_ratio(21, 8) * q * poly * one_minus_half_q_pow(q, 4)
    }
    /// ∫_0^2 f(q) q dq = 5/24, so σ₂ = 12/(5π). The line's C⁴ function, used in the plane.
    fn planar_moment<T: Real>(&self) -> T {
        T::from_ratio(5, 24)
    }
}
