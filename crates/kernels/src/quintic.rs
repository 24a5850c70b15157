use crate::{power, Kernel};
use wbsph_real::Real;

/// The quintic spline (M6) in 1D, normalized (σ = 1/120), support 3ℓ
/// (Morris, Fox & Zhu, "Modeling low Reynolds number incompressible flows using SPH",
/// JCP 136, 1997):
///
/// f(q) = [(3 − q)⁵₊ − 6 (2 − q)⁵₊ + 15 (1 − q)⁵₊]/120,
/// f'(q) = −[(3 − q)⁴₊ − 6 (2 − q)⁴₊ + 15 (1 − q)⁴₊]/24.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct QuinticSpline;

/// Σ_k c_k (k − q)ⁿ₊ over the spline's three knots k = 3, 2, 1 with weights 1, −6, 15.
fn truncated_powers<T: Real>(q: &T, n: u32) -> T {
    let mut sum = T::zero();
    for (knot, weight) in [(3, 1), (2, -6), (1, 15)] {
        let t = T::from_int(knot) - q;
        if t > T::zero() {
            sum += power(&t, n) * T::from_int(weight);
        }
    }
    sum
}

impl Kernel for QuinticSpline {
    fn name(&self) -> &'static str {
        "quintic"
    }
    fn support<T: Real>(&self) -> T {
        T::from_int(3)
    }
    fn profile<T: Real>(&self, q: &T) -> T {
        truncated_powers(q, 5) / T::from_int(120)
    }
    fn profile_derivative<T: Real>(&self, q: &T) -> T {
        -truncated_powers(q, 4) / T::from_int(24)
    }
    /// ∫_0^3 f(q) q dq = (3⁷ − 6·2⁷ + 15)/(42·120) = 239/840, so σ₂ = 420/(239π)
    /// (Morris et al.'s 7/(478π) for the unscaled profile).
    fn planar_moment<T: Real>(&self) -> T {
        T::from_ratio(239, 840)
    }
}
