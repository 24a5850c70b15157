use crate::{power, Kernel};
use wbsph_real::Real;

/// The cubic B-spline (M4) of Monaghan, "Smoothed particle hydrodynamics", ARAA 30 (1992),
/// normalized in 1D (σ = 2/3), support 2ℓ:
///
/// f(q) = 2/3 − q² + q³/2 for 0 ≤ q < 1, (2 − q)³/6 for 1 ≤ q < 2, 0 beyond.
///
/// With ℓ = Δx on uniform particles only nearest neighbours interact, with
/// W'_{i,i±1} = ∓1/(2Δx²): the hybrid scheme is then a first-order finite-volume scheme.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CubicSpline;

impl Kernel for CubicSpline {
    fn name(&self) -> &'static str {
        "cubic"
    }
    fn support<T: Real>(&self) -> T {
        T::from_int(2)
    }
    fn profile<T: Real>(&self, q: &T) -> T {
        let one = T::one();
        let two = T::from_int(2);
        if *q < one {
            // 2/3 + q²(q/2 − 1)
            T::from_ratio(2, 3) + q.square() * (q.clone() / &two - one)
        } else if *q < two {
            power(&(two - q), 3) / T::from_int(6)
        } else {
            T::zero()
        }
    }
    fn profile_derivative<T: Real>(&self, q: &T) -> T {
        let one = T::one();
        let two = T::from_int(2);
        if *q < one {
            // q(3q/2 − 2)
            q.clone() * (q.clone() * T::from_ratio(3, 2) - two)
        } else if *q < two {
            -(two - q).square() / T::from_int(2)
        } else {
            T::zero()
        }
    }
    /// ∫_0^2 f(q) q dq = 7/30, so σ₂ = 15/(7π).
    fn planar_moment<T: Real>(&self) -> T {
        T::from_ratio(7, 30)
    }
}
