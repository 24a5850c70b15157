//! The planar scheme (#15) on the built-in `lake-at-rest-2d`: still water over a hump and a
//! step in a walled 10 m square, sph-hu, HLL, cubic spline, ℓ = 1.3 Δx, CFL ½, Euler, t = 10 s.
//!
//! Bounds and their reasons:
//! - lake at rest: the 1e-13 (f64) and 1e-30 (113 bits) for max|u|, on a ±30 %
//!   jittered lattice with corrected weights;
//! - with kernel weights the same run must visibly move (max|u| ≥ 1e-3 m/s; measured
//!   figures in `wbsph reproduce twod`): the correction is what balances it;
//! - mass: relative change ≤ 1e-13 (f64) and 1e-30 (113 bits) after ~10³ steps (a few ε per
//!   step).

use wbsph::prelude::*;
use wbsph::sph::plane::Lattice;
use wbsph::sph::WeightKind;
use wbsph::swe::plane::PlanarSimulation;
use wbsph::swe::{PlanarCase, PlanarSpec};

/// Runs the lake to t = 10 s; returns (max|u|, relative mass change, steps).
fn lake<T: Real>(n: usize, jitter: (i64, i64), weights: WeightKind) -> (T, T, u64) {
    let case = PlanarCase::LakeAtRest;
    let spec = PlanarSpec {
        counts: (n, n),
        lattice: Lattice::Square,
        jitter: T::from_ratio(jitter.0, jitter.1),
        seed: 7,
        smoothing_ratio: T::from_ratio(13, 10),
        weights,
        gravity: T::from_ratio(981, 100),
    };
    let model = spec.build(case, CubicSpline, HllDavis).unwrap();
    let level = case.initial_level::<T>();
    let h = model.bottom.iter().map(|z| level.clone() - z).collect();
    let mut sim = PlanarSimulation::new(
        model.operator,
        model.bottom,
        h,
        None,
        T::from_ratio(1, 2),
        Integrator::Euler,
    )
    .unwrap();
    let mass0 = sim.diagnostics().mass;
    sim.run_until(&T::from_int(case.t_end()), |_| Ok(()))
        .unwrap();
    let d = sim.diagnostics();
    let drift = (d.mass - &mass0).abs() / mass0;
    (d.max_abs_velocity, drift, sim.steps())
}

#[test]
fn lake_at_rest_2d_corrected_weights_f64() {
    let (u, mass, steps) = lake::<f64>(48, (3, 10), WeightKind::Corrected);
    assert!(
        u <= 1e-13 && mass <= 1e-13,
        "max|u| {u}, mass {mass}, {steps} steps"
    );
}

#[test]
fn lake_at_rest_2d_kernel_weights_move_f64() {
    let (u, mass, _) = lake::<f64>(48, (3, 10), WeightKind::Kernel);
    assert!(
        u >= 1e-3,
        "kernel weights on a jittered cloud should not balance: {u}"
    );
    assert!(mass <= 1e-13, "mass {mass}");
    // On the plain lattice the kernel weights balance by symmetry.
    let (u, _, _) = lake::<f64>(48, (0, 1), WeightKind::Kernel);
    assert!(u <= 1e-13, "lattice: {u}");
}

#[cfg(feature = "mpfr")]
#[test]
fn lake_at_rest_2d_corrected_weights_quad() {
    use wbsph::real::Quad;
    let (u, mass, steps) = lake::<Quad>(16, (3, 10), WeightKind::Corrected);
    let bound =
        Quad::from_ratio(1, 1_000_000_000_000_000) * Quad::from_ratio(1, 1_000_000_000_000_000);
    assert!(
        u <= bound && mass <= bound,
        "max|u| {u}, mass {mass}, {steps} steps"
    );
}
