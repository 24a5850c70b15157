//! Generic kernel checks, run for every built-in kernel in f32, f64 and 113-bit MPFR.

use crate::{consistency_sums, Kernel, KernelKind};
use proptest::test_runner::{Config, TestRunner};
use wbsph_real::Real;

/// A proptest runner with a fixed seed, so CI runs the same cases every time.
fn runner(cases: u32) -> TestRunner {
    let config = Config::with_cases(cases);
    let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
}

/// ∫_0^pieces g by 5-point Gauss–Legendre on unit pieces: exact (to round-off) for piecewise
/// polynomials of degree ≤ 9 with integer knots, which covers every kernel, its derivative
/// and the planar integrands f(q) q.
fn integrate<T: Real>(g: impl Fn(&T) -> T, pieces: i64) -> T {
    // Nodes 0, ±(1/3)√(5 ∓ 2√(10/7)) on [−1, 1]; weights 128/225, (322 ± 13√70)/900.
    let root = T::from_ratio(10, 7).sqrt() * T::from_int(2);
    let inner = (T::from_int(5) - root.clone()).sqrt() / T::from_int(3);
    let outer = (T::from_int(5) + root).sqrt() / T::from_int(3);
    let root70 = T::from_int(70).sqrt() * T::from_int(13);
    let w_inner = (T::from_int(322) + root70.clone()) / T::from_int(900);
    let w_outer = (T::from_int(322) - root70) / T::from_int(900);
    let half = T::from_ratio(1, 2);
    let mut total = T::zero();
    for k in 0..pieces {
        let mid = T::from_int(k) + &half;
        total += g(&mid) * T::from_ratio(128, 225) * &half;
        for (node, weight) in [(&inner, &w_inner), (&outer, &w_outer)] {
            let offset = node.clone() * &half;
            let pair = g(&(mid.clone() - &offset)) + g(&(mid.clone() + &offset));
            total += pair * weight * &half;
        }
    }
    total
}

fn support_pieces<K: Kernel>(kernel: &K) -> i64 {
    kernel.support::<f64>().ceil() as i64
}

/// ∫_ℝ W dx = 2 ∫_0^κ f(q) dq = 1, to round-off.
fn unit_mass<T: Real, K: Kernel>(kernel: K) {
    let mass = integrate(|q: &T| kernel.profile(q), support_pieces(&kernel)) * T::from_int(2);
    let err = (mass.clone() - T::one()).abs();
    assert!(
        err <= T::epsilon() * T::from_int(16),
        "{kernel:?}: ∫W = {mass}"
    );
}

/// ∫_0^κ f' dq = f(κ) − f(0) = −f(0): the derivative belongs to the profile. (∫_ℝ W' dx = 0
/// then follows from oddness, and is checked too.)
fn derivative_integrates_to_profile<T: Real, K: Kernel>(kernel: K) {
    let pieces = support_pieces(&kernel);
    let slope_mass = integrate(|q: &T| kernel.profile_derivative(q), pieces);
    let expected = -kernel.profile(&T::zero());
    let err = (slope_mass.clone() - &expected).abs();
    assert!(
        err <= T::epsilon() * T::from_int(16),
        "{kernel:?}: ∫f' = {slope_mass}"
    );
    let ell = T::one();
    let right = integrate(|q: &T| kernel.gradient(q, &ell), pieces);
    let left = integrate(|q: &T| kernel.gradient(&-q.clone(), &ell), pieces);
    assert!((right + left).abs() <= T::epsilon() * T::from_int(16));
}

/// Compact support and a C¹ edge: f(κ) = f'(κ) = 0 and nothing beyond.
fn compact_support<T: Real, K: Kernel>(kernel: K) {
    let kappa = kernel.support::<T>();
    for q in [
        kappa.clone(),
        kappa.clone() + T::from_ratio(1, 1000),
        kappa.clone() * T::from_int(7),
    ] {
        assert!(kernel.profile(&q) == T::zero(), "{kernel:?}: f({q}) ≠ 0");
        assert!(
            kernel.profile_derivative(&q) == T::zero(),
            "{kernel:?}: f'({q}) ≠ 0"
        );
    }
    let ell = T::from_ratio(1, 8);
    assert!(kernel.value(&(kappa.clone() * &ell), &ell) == T::zero());
    assert!(kernel.gradient(&-(kappa * &ell), &ell) == T::zero());
}

/// f' agrees with a central difference of f, f ≥ 0 and f' ≤ 0 (bell shape), at q in (0, κ).
/// Step δ = ε^(1/3) balances truncation (δ² f''') and cancellation (ε/δ): error ~ ε^(2/3).
fn derivative_matches_finite_difference<T: Real, K: Kernel>(kernel: K, fraction: f64) {
    let eps = T::epsilon();
    let delta = eps.cbrt();
    let kappa = kernel.support::<T>();
    let span = kappa - delta.clone() * T::from_int(4);
    let q = delta.clone() * T::from_int(2) + span * T::from_f64_rounded(fraction);
    let fd = (kernel.profile(&(q.clone() + &delta)) - kernel.profile(&(q.clone() - &delta)))
        / (delta * T::from_int(2));
    let exact = kernel.profile_derivative(&q);
    let tol = eps.cbrt().square() * T::from_int(100);
    assert!(
        (fd.clone() - &exact).abs() <= tol,
        "{kernel:?} at q = {q}: fd {fd}, f' {exact}"
    );
    assert!(kernel.profile(&q) >= T::zero());
    assert!(exact <= T::zero());
}

fn every_kernel(body: impl Fn(KernelKind)) {
    #[cfg(feature = "mpfr")]
    wbsph_real::with_precision(113, || KernelKind::ALL.into_iter().for_each(&body)).unwrap();
    #[cfg(not(feature = "mpfr"))]
    KernelKind::ALL.into_iter().for_each(body);
}

/// The exact planar moment of each built-in kernel equals the quadrature's (five-point
/// Gauss–Legendre, exact for these piecewise polynomials), to a few ε: a mis-normalised
/// constant would be off by far more.
fn planar_moment_is_exact<T: Real, K: Kernel>(kernel: K) {
    let exact = kernel.planar_moment::<T>();
    let quadrature = crate::planar_moment_by_quadrature::<T, _>(&kernel, 1);
    let finer = crate::planar_moment_by_quadrature::<T, _>(&kernel, 4);
    for q in [&quadrature, &finer] {
        let err = (q.clone() - &exact).abs();
        assert!(
            err <= T::epsilon() * T::from_int(16),
            "{kernel:?}: m₂ = {exact}, quadrature {q}"
        );
    }
}

/// ∫_ℝ² W₂ dx = 2π ∫_0^κ W₂(r) r dr = 1 at ℓ = 3/4, and ∫_0^κℓ ∂W₂/∂r dr = −W₂(0): the
/// radial derivative belongs to the planar value.
fn planar_mass_and_derivative<T: Real, K: Kernel>(kernel: K) {
    let planar = crate::PlanarKernel::<T, K>::new(kernel);
    let ell = T::from_ratio(3, 4);
    let pieces = support_pieces(&kernel);
    // r = ℓ q: ∫ W₂(r) r dr = ℓ² ∫ W₂(ℓq) q dq.
    let radial = integrate(|q: &T| planar.value(&(q.clone() * &ell), &ell) * q, pieces);
    let mass = radial * T::pi() * T::from_int(2) * ell.square();
    let tol = T::epsilon() * T::from_int(64);
    assert!(
        (mass.clone() - T::one()).abs() <= tol,
        "{kernel:?}: ∫W₂ = {mass}"
    );
    let slope = integrate(
        |q: &T| planar.radial_derivative(&(q.clone() * &ell), &ell),
        pieces,
    ) * &ell;
    let expected = -planar.value(&T::zero(), &ell);
    let err = (slope.clone() - &expected).abs();
    assert!(
        err <= tol * &expected.abs(),
        "{kernel:?}: ∫∂W₂/∂r = {slope}, −W₂(0) = {expected}"
    );
}

macro_rules! generic_kernel_tests {
    ($($module:ident: $t:ty,)*) => {$(
        mod $module {
            use super::*;
            type T = $t;
            #[test]
            fn mass_is_one() { every_kernel(unit_mass::<T, _>); }
            #[test]
            fn derivative_integral() { every_kernel(derivative_integrates_to_profile::<T, _>); }
            #[test]
            fn support_is_compact() { every_kernel(compact_support::<T, _>); }
            #[test]
            fn planar_moment() { every_kernel(planar_moment_is_exact::<T, _>); }
            #[test]
            fn planar_mass() { every_kernel(planar_mass_and_derivative::<T, _>); }
            #[test]
            fn derivative_is_consistent() {
                let mut runner = runner(64);
                runner.run(&(0.0f64..1.0), |fraction| {
                    every_kernel(|k| derivative_matches_finite_difference::<T, _>(k, fraction));
                    Ok(())
                }).unwrap();
            }
        }
    )*};
}

generic_kernel_tests! {
    for_f32: f32,
    for_f64: f64,
}

#[cfg(feature = "mpfr")]
generic_kernel_tests! {
    for_quad: wbsph_real::Quad,
    for_mp_dyn: wbsph_real::MpDyn,
}

#[test]
fn names_parse_and_unknown_names_are_errors() {
    for kind in KernelKind::ALL {
        assert_eq!(kind.to_string().parse::<KernelKind>().unwrap(), kind);
    }
    let err = "gaussian".parse::<KernelKind>().unwrap_err();
    assert!(err.to_string().contains("gaussian"), "{err}");
}

/// On uniform particles, (4) holds exactly in the interior for the cubic spline with ℓ = Δx
/// and fails at the ends, where half of the support is empty.
#[test]
fn consistency_sums_on_uniform_particles() {
    let dx = 0.125f64;
    let x: Vec<f64> = (0..40).map(|i| (i as f64 + 0.5) * dx).collect();
    let w = vec![dx; 40];
    let sums = consistency_sums(&crate::CubicSpline, &x, &w, &dx).unwrap();
    for i in 2..38 {
        assert!(
            (sums.partition_of_unity[i] - 1.0).abs() <= 4.0 * f64::EPSILON,
            "{i}: {}",
            sums.partition_of_unity[i]
        );
        assert!(sums.gradient_of_one[i].abs() <= 4.0 * f64::EPSILON / dx);
    }
    // First particle: only its right neighbour, W'(−Δx) = 1/(2Δx²), times ω = Δx.
    assert!((sums.gradient_of_one[0] - 0.5 / dx).abs() <= 4.0 * f64::EPSILON / dx);
    assert!((sums.partition_of_unity[0] - (2.0 / 3.0 + 1.0 / 6.0)).abs() <= 4.0 * f64::EPSILON);
    assert!(consistency_sums(&crate::CubicSpline, &[1.0, 0.0], &[1.0, 1.0], &1.0).is_err());
    assert!(consistency_sums(&crate::CubicSpline, &[0.0, 1.0], &[1.0], &1.0).is_err());
}

/// Quad and f64 evaluate the same formulas: they agree to f64 round-off.
#[cfg(feature = "mpfr")]
#[test]
fn quad_agrees_with_f64() {
    use wbsph_real::Quad;
    for kind in KernelKind::ALL {
        for i in 0..=60 {
            let q = i as f64 / 20.0;
            let a = kind.profile(&q);
            let b = kind.profile(&Quad::from_f64_rounded(q)).as_f64();
            assert!((a - b).abs() <= 4.0 * f64::EPSILON, "{kind} f({q})");
            let da = kind.profile_derivative(&q);
            let db = kind.profile_derivative(&Quad::from_f64_rounded(q)).as_f64();
            assert!((da - db).abs() <= 8.0 * f64::EPSILON, "{kind} f'({q})");
        }
    }
}

/// On a square lattice of spacing Δx (volumes Δx²), away from any boundary: the discrete
/// gradient of one Σ_j ω_j ∇W₂(x_i − x_j) vanishes to round-off by symmetry, and the
/// partition of unity Σ_j ω_j W₂ and first moment Σ_j ω_j (x_j − x_i) ⊗ ∇_{x_j} W₂ are the
/// continuous ones (1 and the identity) up to the lattice's quadrature error. Measured at
/// ℓ = 1.3Δx (the same sums in numpy): unity off by 5e-5 (cubic, quintic, C²) and 3.5e-3
/// (C⁴), the diagonal moment by 1.1e-2, 6e-4, 6e-3 and 1.4e-2. The bound asserted, 3e-2,
/// fails for a normalisation off by 3 % or more.
#[test]
fn planar_lattice_moments() {
    for kind in KernelKind::ALL {
        let planar = crate::PlanarKernel::<f64, _>::new(kind);
        let dx = 0.1f64;
        let ell = 1.3 * dx;
        let reach = planar.reach(&ell);
        let span = (reach / dx).ceil() as i64;
        let (mut unity, mut grad, mut moment) = (0.0, [0.0f64; 2], [[0.0f64; 2]; 2]);
        for a in -span..=span {
            for b in -span..=span {
                let d = [a as f64 * dx, b as f64 * dx];
                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                unity += dx * dx * planar.value(&r, &ell);
                if r > 0.0 {
                    let slope = planar.radial_derivative(&r, &ell);
                    // ∇_{x_j} W₂(x_j − x_i) = slope (x_j − x_i)/r; ∇_{x_i} is its negative.
                    for k in 0..2 {
                        grad[k] += dx * dx * slope * d[k] / r;
                        for m in 0..2 {
                            moment[k][m] += dx * dx * d[k] * slope * d[m] / r;
                        }
                    }
                }
            }
        }
        assert!((unity - 1.0).abs() < 3e-2, "{kind}: Σ ω W₂ = {unity}");
        assert!(
            grad[0].abs() < 1e-12 && grad[1].abs() < 1e-12,
            "{kind}: {grad:?}"
        );
        // Σ_j ω_j (x_j − x_i)_k ∂_m W₂(x_j − x_i) ≈ −δ_km (integration by parts).
        for k in 0..2 {
            for m in 0..2 {
                let expected = if k == m { -1.0 } else { 0.0 };
                assert!(
                    (moment[k][m] - expected).abs() < 3e-2,
                    "{kind}: moment {moment:?}"
                );
            }
        }
    }
}
