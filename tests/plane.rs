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
        given: None,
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
    sim.run_until(&case.t_end::<T>(), |_| Ok(())).unwrap();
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

/// The cloud of a 32 × 32 square lattice on [−8, 8]² (spacing ½, every position exact) and
/// its copy rotated by 90° about the origin, (x, y) ↦ (−y, x), listed in the same order;
/// a moving state over an asymmetric bottom, and its rotation. Both run 40 SSP-RK2 steps:
/// the rotated run's h is the same bits and its q is the rotated q, bit for bit.
fn quarter_turn_run(boundaries: [wbsph::sph::plane::AxisBoundary; 2], flux: FluxKind) {
    use nalgebra::Vector2;
    use wbsph::kernels::PlanarKernel;
    use wbsph::sph::plane::{
        build_planar_pairs, PlanarCloud, PlanarParticles, PlanarSphHu, Rectangle,
    };
    let domain = Rectangle::new([-8.0, -8.0], [8.0, 8.0], boundaries).unwrap();
    let lattice = PlanarParticles::lattice(&domain, 32, 32, Lattice::Square, &0.0, 1).unwrap();
    let turn = |p: &Vector2<f64>| Vector2::new(-p.y, p.x);
    let positions: Vec<Vector2<f64>> = lattice.positions().iter().map(turn).collect();
    let rotated = PlanarParticles::new(positions, lattice.volumes().to_vec(), &domain).unwrap();
    let kernel = PlanarKernel::<f64, _>::new(CubicSpline);
    let ell = 0.65;
    let p0 = lattice.positions();
    let z: Vec<f64> = p0
        .iter()
        .map(|p| {
            0.1 * (-(p.x - 2.0).powi(2) - (p.y + 1.0).powi(2)).exp()
                + if p.x > 3.0 { 0.05 } else { 0.0 }
        })
        .collect();
    let h: Vec<f64> = p0
        .iter()
        .zip(&z)
        .map(|(p, z)| 1.0 - z + 0.1 * (-(p.x + 1.0).powi(2) - (p.y - 2.0).powi(2)).exp())
        .collect();
    let qx: Vec<f64> = p0.iter().map(|p| 0.02 * p.x - 0.01 * p.y).collect();
    let qy: Vec<f64> = p0.iter().map(|p| -0.03 + 0.01 * p.x * p.y / 8.0).collect();
    let run = |particles: &PlanarParticles<f64>, q: [Vec<f64>; 2]| {
        let cloud = PlanarCloud::new(particles, &domain, &kernel.reach(&ell)).unwrap();
        let pairs = build_planar_pairs(&cloud, &kernel, &ell).unwrap();
        let op = PlanarSphHu::with_pairs(cloud, pairs, flux, 9.81).unwrap();
        let mut sim =
            PlanarSimulation::new(op, z.clone(), h.clone(), Some(q), 0.5, Integrator::SspRk2)
                .unwrap();
        for _ in 0..40 {
            sim.advance(&100.0).unwrap();
        }
        let [qx, qy] = sim.discharge();
        (
            sim.depth().to_vec(),
            qx.to_vec(),
            qy.to_vec(),
            sim.time().to_bits(),
        )
    };
    let (h0, qx0, qy0, t0) = run(&lattice, [qx.clone(), qy.clone()]);
    let turned_q = [qy.iter().map(|v| -v).collect(), qx.clone()];
    let (h1, qx1, qy1, t1) = run(&rotated, turned_q);
    // The first particle whose values differ in any bit, if any.
    let first_difference = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .position(|(x, y)| x.to_bits() != y.to_bits())
    };
    let negated: Vec<f64> = qy0.iter().map(|x| -x).collect();
    assert_eq!(t0, t1, "{flux}: the time steps differ");
    assert_eq!(first_difference(&h0, &h1), None, "{flux}: depths");
    assert_eq!(
        first_difference(&negated, &qx1),
        None,
        "{flux}: q_x of the rotated run"
    );
    assert_eq!(
        first_difference(&qx0, &qy1),
        None,
        "{flux}: q_y of the rotated run"
    );
    // And the run moved: the check is not of a state at rest.
    assert!(h0.iter().zip(&h).any(|(a, b)| (a - b).abs() > 1e-4));
}

#[test]
fn quarter_turn_gives_the_rotated_bits() {
    use wbsph::sph::plane::AxisBoundary;
    for flux in [
        FluxKind::Hll,
        FluxKind::Rusanov,
        FluxKind::HllEinfeldt,
        FluxKind::Roe,
    ] {
        quarter_turn_run([AxisBoundary::Walls; 2], flux);
    }
    quarter_turn_run([AxisBoundary::Periodic; 2], FluxKind::Hll);
}
