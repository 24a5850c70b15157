//! Model-level checks with ghost particles: lake at rest on uniform particles with symmetric
//! ghosts for random topographies (smooth, discontinuous, flat in parts), mass conservation
//! with walls and periodic ghosts, momentum on a periodic flat bottom, boundary states, and
//! input errors. Generic bodies for every kernel and flux, in f64 and at 113 bits.

use crate::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use wbsph_kernels::{Kernel, KernelKind};
use wbsph_real::Real;
use wbsph_riemann::{FluxKind, HllDavis, NumericalFlux, Roe};
use wbsph_sph::HybridSph;

/// A proptest runner with a fixed seed, so CI runs the same cases every time.
fn runner(cases: u32) -> TestRunner {
    let config = Config::with_cases(cases);
    let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
}

/// A random bottom on [0, 1]: a smooth sum of sines, steps, or flat stretches with bumps.
#[derive(Debug, Clone)]
enum Bottom {
    Smooth(Vec<(f64, f64)>),
    Steps(Vec<(f64, f64)>),
    FlatInParts(Vec<(f64, f64, f64)>),
}

impl Bottom {
    fn at(&self, x: f64) -> f64 {
        match self {
            Bottom::Smooth(modes) => modes.iter().map(|(a, k)| a * (1.0 + (k * x).sin())).sum(),
            Bottom::Steps(steps) => steps
                .iter()
                .filter(|(p, _)| x >= *p)
                .map(|(_, dz)| dz)
                .sum(),
            Bottom::FlatInParts(bumps) => bumps
                .iter()
                .map(|(c, w, a)| {
                    if (x - c).abs() < *w {
                        a * (1.0 - ((x - c) / w).powi(2))
                    } else {
                        0.0
                    }
                })
                .sum(),
        }
    }
}

fn bottom() -> impl Strategy<Value = Bottom> {
    prop_oneof![
        prop::collection::vec((0.0f64..0.05, 1.0f64..30.0), 1..4).prop_map(Bottom::Smooth),
        prop::collection::vec((0.0f64..1.0, 0.0f64..0.1), 1..5).prop_map(Bottom::Steps),
        prop::collection::vec((0.0f64..1.0, 0.02f64..0.2, 0.0f64..0.15), 1..3)
            .prop_map(Bottom::FlatInParts),
    ]
}

fn build<T: Real, K: Kernel, F: NumericalFlux>(
    n: usize,
    ratio: f64,
    boundaries: (Boundary<T>, Boundary<T>),
    z: &dyn Fn(f64) -> f64,
    kernel: &K,
    flux: F,
) -> ShallowWater<T, HybridSph<T, F>> {
    let spec = ModelSpec::uniform(T::zero(), T::one(), n)
        .with_boundaries(boundaries.0, boundaries.1)
        .with_smoothing_ratio(T::from_f64_rounded(ratio));
    let x: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) / n as f64).collect();
    let bottom = x.iter().map(|x| T::from_f64_rounded(z(*x))).collect();
    spec.build_with_bottom(bottom, kernel, flux).unwrap()
}

/// Cloud-indexed h, q after filling the ghosts.
fn cloud_state<T: Real, F: NumericalFlux>(
    model: &ShallowWater<T, HybridSph<T, F>>,
    h: &[T],
    q: &[T],
) -> (Vec<T>, Vec<T>) {
    let n = model.operator().cloud().len();
    let real = model.operator().cloud().real();
    let (mut hc, mut qc) = (vec![T::zero(); n], vec![T::zero(); n]);
    for (k, i) in real.enumerate() {
        hc[i] = h[k].clone();
        qc[i] = q[k].clone();
    }
    model.fill_ghosts(&T::zero(), &mut hc, core::slice::from_mut(&mut qc));
    (hc, qc)
}

/// Uniform particles, walls (mirror ghosts) or periodic: a lake at rest keeps dh and dq at
/// round-off, |dh_i| ≤ 16 e M^h_i and |dq_i| ≤ 16 e M^q_i (`roundoff_scale`; e the error of
/// one operation, `Real::operation_error`: ε/2 where rounding is correct, so 8ε), and one
/// Euler step keeps h within 16 e Δt M^h and u within 16 e Δt M^q / h.
fn lake_at_rest_with_ghosts<T: Real, K: Kernel, F: NumericalFlux>(
    kernel: K,
    flux: F,
    n: usize,
    ratio: f64,
    periodic: bool,
    floor: &Bottom,
    freeboard: f64,
) {
    let boundaries = if periodic {
        (Boundary::Periodic, Boundary::Periodic)
    } else {
        (Boundary::Wall, Boundary::Wall)
    };
    // Periodic: make the bottom periodic by mirroring it into [0, 1].
    let z = |x: f64| {
        if periodic {
            floor.at(0.5 - (x - 0.5).abs())
        } else {
            floor.at(x)
        }
    };
    let model = build::<T, _, _>(n, ratio, boundaries, &z, &kernel, flux);
    let top = model.bottom().iter().map(T::as_f64).fold(0.0, f64::max);
    let level = T::from_f64_rounded(top + freeboard);
    let h = model.lake_at_rest_depth(&level).unwrap();
    let q = vec![T::zero(); n];
    let (hc, qc) = cloud_state(&model, &h, &q);
    let op = model.operator();
    let mut eval = op.evaluation_recording();
    op.evaluate(&hc, [&qc], model.cloud_bottom(), &mut eval);
    let scale = op.roundoff_scale(&hc, &qc, model.cloud_bottom(), &eval);
    let eight_eps = T::operation_error() * T::from_int(16); // 8ε where rounding is correct
    for i in op.cloud().real() {
        assert!(
            eval.dh()[i].abs() <= scale.mass[i].clone() * &eight_eps,
            "{kernel:?} {flux:?} dh[{i}] = {}",
            eval.dh()[i]
        );
        assert!(
            eval.dq()[i].abs() <= scale.momentum[i].clone() * &eight_eps,
            "{kernel:?} {flux:?} dq[{i}] = {}, scale {}",
            eval.dq()[i],
            scale.momentum[i]
        );
    }
    let mut sim = Simulation::new(
        model,
        h.clone(),
        None,
        T::from_ratio(1, 2),
        Integrator::Euler,
    )
    .unwrap();
    let dt = sim.step(&T::one()).unwrap();
    let real = sim.model().operator().cloud().real();
    for (k, i) in real.enumerate() {
        let dh = (sim.depth()[k].clone() - &h[k]).abs();
        assert!(
            dh <= dt.clone() * &scale.mass[i] * &eight_eps
                + T::operation_error() * T::from_int(2) * &h[k],
            "h[{k}] moved by {dh}"
        );
        let u = sim.velocity()[0][k].abs();
        assert!(
            u <= dt.clone() * &scale.momentum[i] * &eight_eps / &h[k],
            "u[{k}] = {u}"
        );
    }
}

#[allow(clippy::too_many_arguments)]
/// Mass Σ ω_i h_i is conserved for arbitrary states with walls or periodic ghosts, and
/// momentum Σ ω_i q_i on a flat bottom Z = c > 0 with periodic ghosts: the real-ghost pairs
/// of the two ends cancel each other (mirror symmetry of the fluxes, resp. periodicity).
fn conservation_with_ghosts<T: Real, K: Kernel, F: NumericalFlux>(
    kernel: K,
    flux: F,
    n: usize,
    ratio: f64,
    periodic: bool,
    depth: &[f64],
    velocity: &[f64],
    floor: &Bottom,
) {
    let boundaries = if periodic {
        (Boundary::Periodic, Boundary::Periodic)
    } else {
        (Boundary::Wall, Boundary::Wall)
    };
    let c = 0.3;
    let z = |x: f64| if periodic { c } else { floor.at(x) };
    let model = build::<T, _, _>(n, ratio, boundaries, &z, &kernel, flux);
    let h: Vec<T> = depth[..n].iter().map(|v| T::from_f64_rounded(*v)).collect();
    let q: Vec<T> = (0..n)
        .map(|i| h[i].clone() * T::from_f64_rounded(velocity[i]))
        .collect();
    let (hc, qc) = cloud_state(&model, &h, &q);
    let op = model.operator();
    let mut eval = op.evaluation_recording();
    op.evaluate(&hc, [&qc], model.cloud_bottom(), &mut eval);
    let scale = op.roundoff_scale(&hc, &qc, model.cloud_bottom(), &eval);
    let w = op.cloud().volumes();
    let (mut mass, mut mass_scale, mut momentum, mut momentum_scale) =
        (T::zero(), T::zero(), T::zero(), T::zero());
    for i in op.cloud().real() {
        mass += eval.dh()[i].clone() * &w[i];
        mass_scale += scale.mass[i].clone() * &w[i];
        momentum += eval.dq()[i].clone() * &w[i];
        momentum_scale += scale.momentum[i].clone() * &w[i];
    }
    let tol = T::operation_error() * T::from_int(32);
    assert!(
        mass.abs() <= mass_scale * &tol,
        "{kernel:?} {flux:?} periodic={periodic}: Σ ω dh = {mass}"
    );
    if periodic {
        assert!(
            momentum.abs() <= momentum_scale * &tol,
            "{kernel:?} {flux:?}: Σ ω dq = {momentum}"
        );
    }
}

fn each_kernel_and_flux(body: &dyn Fn(KernelKind, FluxKind)) {
    for kernel in KernelKind::ALL {
        for flux in FluxKind::ALL {
            body(kernel, flux);
        }
    }
}

macro_rules! generic_model_tests {
    ($($module:ident: $t:ty, $cases:expr;)*) => {$(
        mod $module {
            use super::*;
            type T = $t;
            fn scoped(body: impl FnOnce()) {
                #[cfg(feature = "mpfr")]
                wbsph_real::with_precision(113, body).unwrap();
                #[cfg(not(feature = "mpfr"))]
                body();
            }
            #[test]
            fn lake_at_rest_on_uniform_particles_with_symmetric_ghosts() {
                let case = (12usize..40, prop_oneof![Just(1.0), Just(1.3), Just(2.0)], any::<bool>(), bottom(), 0.01f64..1.0);
                runner($cases).run(&case, |(n, ratio, periodic, floor, freeboard)| {
                    scoped(|| each_kernel_and_flux(&|k, f| wbsph_riemann::with_flux!(f, flux => lake_at_rest_with_ghosts::<T, _, _>(k, flux, n, ratio, periodic, &floor, freeboard))));
                    Ok(())
                }).unwrap();
            }
            #[test]
            fn mass_and_periodic_flat_momentum_are_conserved() {
                let case = (12usize..30, prop_oneof![Just(1.0), Just(1.3), Just(2.0)], any::<bool>(),
                    prop::collection::vec(0.05f64..2.0, 30), prop::collection::vec(-2.0f64..2.0, 30), bottom());
                runner($cases).run(&case, |(n, ratio, periodic, h, u, floor)| {
                    scoped(|| each_kernel_and_flux(&|k, f| wbsph_riemann::with_flux!(f, flux => conservation_with_ghosts::<T, _, _>(k, flux, n, ratio, periodic, &h, &u, &floor))));
                    Ok(())
                }).unwrap();
            }
        }
    )*};
}

generic_model_tests! {
    for_f64: f64, 32;
    for_dd: wbsph_real::Dd, 12;
}

#[cfg(feature = "mpfr")]
generic_model_tests! {
    for_quad: wbsph_real::Quad, 4;
    for_mp_dyn: wbsph_real::MpDyn, 2;
}

#[test]
fn ghosts_fill_the_kernel_support() {
    // Quintic, ℓ = 1.3Δx: support 3.9Δx, so 4 ghosts per side.
    let spec = ModelSpec::uniform(0.0, 1.0, 20)
        .with_boundaries(Boundary::Wall, Boundary::Transmissive)
        .with_smoothing_ratio(1.3);
    let model = spec
        .build(&Topography::Flat(0.0), &KernelKind::Quintic, HllDavis)
        .unwrap();
    let cloud = model.operator().cloud();
    assert_eq!(cloud.real(), 4..24);
    assert_eq!(cloud.len(), 28);
    // Mirror images about x = 0 and x = 1.
    assert!((cloud.positions()[3] + cloud.positions()[4]).abs() < 1e-15);
    assert!((cloud.positions()[24] + cloud.positions()[23] - 2.0).abs() < 1e-15);
}

#[test]
fn wall_ghosts_mirror_and_periodic_ghosts_copy() {
    let model = build::<f64, _, _>(
        10,
        1.0,
        (Boundary::Wall, Boundary::Wall),
        &|x| x,
        &KernelKind::Cubic,
        HllDavis,
    );
    let h: Vec<f64> = (0..10).map(|i| 1.0 + i as f64).collect();
    let q: Vec<f64> = (0..10).map(|i| 0.5 + i as f64).collect();
    let (hc, qc) = cloud_state(&model, &h, &q);
    let real = model.operator().cloud().real();
    assert_eq!((hc[real.start - 1], qc[real.start - 1]), (h[0], -q[0]));
    assert_eq!((hc[real.end], qc[real.end]), (h[9], -q[9]));
    assert_eq!(model.cloud_bottom()[real.start - 1], model.bottom()[0]);
    let model = build::<f64, _, _>(
        10,
        1.0,
        (Boundary::Periodic, Boundary::Periodic),
        &|_| 0.0,
        &KernelKind::Cubic,
        HllDavis,
    );
    let (hc, qc) = cloud_state(&model, &h, &q);
    let real = model.operator().cloud().real();
    assert_eq!((hc[real.start - 1], qc[real.start - 1]), (h[9], q[9]));
    assert_eq!((hc[real.end], qc[real.end]), (h[0], q[0]));
}

/// Inflow: q = q_b and the outgoing invariant u − 2c of the first particle is kept; outflow:
/// h = h_b while subcritical (with u + 2c kept), copy when supercritical.
#[test]
fn open_boundary_states() {
    let g = 9.81f64;
    let spec = ModelSpec::uniform(0.0, 1.0, 10).with_boundaries(
        Boundary::Inflow { discharge: 1.5 },
        Boundary::Outflow { depth: 0.6 },
    );
    let model = spec
        .build(&Topography::Flat(0.0), &KernelKind::Cubic, HllDavis)
        .unwrap();
    let h = vec![0.8; 10];
    let q = vec![0.9; 10];
    let (hc, qc) = cloud_state(&model, &h, &q);
    let real = model.operator().cloud().real();
    let (hb, qb) = (hc[real.start - 1], qc[real.start - 1]);
    assert_eq!(qb, 1.5);
    let invariant = |h: f64, q: f64| q / h - 2.0 * (g * h).sqrt();
    assert!((invariant(hb, qb) - invariant(0.8, 0.9)).abs() < 1e-13);
    let (ho, qo) = (hc[real.end], qc[real.end]);
    assert_eq!(ho, 0.6);
    let outgoing = |h: f64, q: f64| q / h + 2.0 * (g * h).sqrt();
    assert!((outgoing(ho, qo) - outgoing(0.8, 0.9)).abs() < 1e-13);
    // Every ghost of a side takes its side's state (solved once per side and evaluation),
    // and there is more than one ghost a side, so the sharing is exercised.
    assert!(real.start > 1 && hc.len() - real.end > 1);
    assert!((0..real.start).all(|i| (hc[i], qc[i]) == (hb, qb)));
    assert!((real.end..hc.len()).all(|i| (hc[i], qc[i]) == (ho, qo)));
    // Supercritical at the outflow: copy (free outflow).
    let q_fast = vec![5.0; 10];
    let (hc, qc) = cloud_state(&model, &h, &q_fast);
    assert_eq!((hc[real.end], qc[real.end]), (0.8, 5.0));
}

#[test]
fn bad_input_is_reported_with_field_and_value() {
    let spec = ModelSpec::uniform(0.0, 1.0, 10);
    let model = spec
        .build(&Topography::Flat(0.0), &KernelKind::Cubic, HllDavis)
        .unwrap();
    let err = |h: Vec<f64>, q: Option<Vec<f64>>, cfl: f64| {
        Simulation::new(model.clone(), h, q.map(|q| [q]), cfl, Integrator::Euler)
            .unwrap_err()
            .to_string()
    };
    let mut h = vec![1.0; 10];
    h[3] = -0.5;
    let e = err(h.clone(), None, 0.5);
    assert!(e.contains("h[3] = -0.5") && e.contains("negative"), "{e}");
    h[3] = f64::NAN;
    assert!(err(h, None, 0.5).contains("h[3] = NaN"));
    let mut q = vec![0.0; 10];
    q[9] = f64::INFINITY;
    assert!(err(vec![1.0; 10], Some(q), 0.5).contains("q[9] = inf"));
    assert!(err(vec![1.0; 10], None, 0.0).contains("CFL number 0"));
    assert!(err(vec![1.0; 10], None, 1.5).contains("CFL number 1.5"));
    assert!(err(vec![1.0; 9], None, 0.5).contains("h has 9 values"));
    // H = h + Z ≤ 0.
    let low = ModelSpec::uniform(0.0, 1.0, 10)
        .build(&Topography::Flat(-2.0), &KernelKind::Cubic, HllDavis)
        .unwrap();
    let e = Simulation::new(low, vec![1.0; 10], None, 0.5, Integrator::Euler)
        .unwrap_err()
        .to_string();
    assert!(e.contains("H = h + z") && e.contains("-1"), "{e}");
    // Periodic on one side only, domain errors, boundary parameters, too few particles.
    let e = ModelSpec::uniform(0.0, 1.0, 10)
        .with_boundaries(Boundary::Periodic, Boundary::Wall)
        .build(&Topography::Flat(0.0), &KernelKind::Cubic, HllDavis)
        .unwrap_err();
    assert!(matches!(e, ModelError::PeriodicMismatch { .. }), "{e}");
    let e = ModelSpec::uniform(1.0, 0.0, 10)
        .build(&Topography::Flat(0.0), &KernelKind::Cubic, HllDavis)
        .unwrap_err();
    assert!(matches!(e, ModelError::Domain { .. }), "{e}");
    let e = ModelSpec::uniform(0.0, 1.0, 10)
        .with_boundaries(Boundary::Wall, Boundary::Outflow { depth: -1.0 })
        .build(&Topography::Flat(0.0), &KernelKind::Cubic, HllDavis)
        .unwrap_err();
    assert!(e.to_string().contains("right boundary: depth = -1"), "{e}");
    let e = ModelSpec::uniform(0.0, 1.0, 1)
        .build(&Topography::Flat(0.0), &KernelKind::Cubic, HllDavis)
        .unwrap_err();
    assert!(e.to_string().contains("at least 2 particles"), "{e}");
    let e = ModelSpec::uniform(0.0, 1.0, 2)
        .with_smoothing_ratio(2.0)
        .build(&Topography::Flat(0.0), &KernelKind::Quintic, HllDavis)
        .unwrap_err();
    assert!(matches!(e, ModelError::DomainTooShort { .. }), "{e}");
}

/// A smoothing ratio too small for some particle to have a neighbour names the particle and
/// the smallest ratio that works, and that ratio is right: just above it every particle has a
/// neighbour, just below it one has none. Uniform particles with walls (the gap is Δx, so
/// 1/κ: ½ for the cubic spline, ⅓ for the quintic), periodic ends, and jittered particles.
#[test]
fn a_short_kernel_support_names_the_smallest_ratio_that_works() {
    let smallest = |spec: &ModelSpec<f64>, kernel: KernelKind| -> f64 {
        match spec.build(&Topography::Flat(0.0), &kernel, HllDavis) {
            Err(ModelError::SmoothingTooShort(short)) => short.smallest.parse().unwrap(),
            Err(e) => panic!("{e}"),
            Ok(_) => panic!("built"),
        }
    };
    let builds = |spec: ModelSpec<f64>, kernel: KernelKind, ratio: f64| {
        spec.with_smoothing_ratio(ratio)
            .build(&Topography::Flat(0.0), &kernel, HllDavis)
            .is_ok()
    };
    let uniform = ModelSpec::uniform(0.0, 1.0, 40).with_smoothing_ratio(0.2);
    assert_eq!(smallest(&uniform, KernelKind::Cubic), 0.5);
    assert_eq!(smallest(&uniform, KernelKind::Quintic), 0.3334);
    let e = uniform
        .build(&Topography::Flat(0.0), &KernelKind::Cubic, HllDavis)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("ℓ/Δx = 0.2")
            && e.contains("particle 0 at x = 0.0125")
            && e.contains("above 0.5"),
        "{e}"
    );
    let periodic = uniform
        .clone()
        .with_boundaries(Boundary::Periodic, Boundary::Periodic);
    assert_eq!(smallest(&periodic, KernelKind::Cubic), 0.5);
    assert!(builds(periodic, KernelKind::Cubic, 0.5001));
    for seed in 0..8 {
        let jittered = ModelSpec::uniform(0.0, 1.0, 40)
            .with_jitter(0.4, seed, wbsph_sph::VolumeKind::Voronoi)
            .with_smoothing_ratio(0.3);
        let ratio = smallest(&jittered, KernelKind::Cubic);
        assert!(
            ratio > 0.5,
            "seed {seed}: a jittered gap is wider than Δx: {ratio}"
        );
        assert!(
            builds(jittered.clone(), KernelKind::Cubic, ratio + 1e-4),
            "seed {seed}"
        );
        assert!(
            !builds(jittered, KernelKind::Cubic, ratio - 1e-3),
            "seed {seed}"
        );
    }
}

/// Two streams moving apart at 10 m/s: Roe's linearized solver is not positively
/// conservative (Einfeldt, Munz, Roe & Sjögreen, JCP 92, 1991) and the depth between them
/// goes negative within a few steps; HLL, which is, survives the same problem. The step that
/// breaks is undone and reported with its step, time and particle.
#[test]
fn blowup_is_reported_with_step_time_and_particle() {
    fn run<F: NumericalFlux>(
        flux: F,
    ) -> (
        Result<(), SimulationError>,
        Simulation<f64, HybridSph<f64, F>>,
    ) {
        let spec = ModelSpec::uniform(0.0, 1.0, 50)
            .with_boundaries(Boundary::Transmissive, Boundary::Transmissive);
        let model = spec
            .build(&Topography::Flat(0.0), &KernelKind::Cubic, flux)
            .unwrap();
        let q: Vec<f64> = (0..50).map(|i| if i < 25 { -10.0 } else { 10.0 }).collect();
        let mut sim =
            Simulation::new(model, vec![1.0; 50], Some([q]), 0.5, Integrator::Euler).unwrap();
        (sim.run_until(&0.02, |_| Ok(())), sim)
    }
    let (result, sim) = run(Roe);
    match result {
        Err(e @ SimulationError::Blowup { .. }) => {
            let SimulationError::Blowup {
                step,
                index,
                reason,
                ..
            } = &e
            else {
                unreachable!()
            };
            assert!(
                *step >= 2 && (23..27).contains(index) && *reason == "negative depth",
                "{e}"
            );
            let text = e.to_string();
            assert!(
                text.contains(&format!("step {step}"))
                    && text.contains("t = 0.00")
                    && text.contains("x = 0.4"),
                "{text}"
            );
            assert!(
                sim.depth().iter().all(|h| h.is_finite() && *h >= 0.0),
                "last good state kept"
            );
            assert_eq!(sim.steps(), step - 1);
        }
        other => panic!("expected a blow-up, got {other:?} at t = {}", sim.time()),
    }
    let (result, sim) = run(HllDavis);
    assert!(result.is_ok() && sim.depth().iter().all(|h| *h >= 0.0));
}

/// The three integrators advance the same semi-discrete system: against SSP-RK3 with an
/// eight times smaller step, Euler's error halves when Δt halves (order 1) and SSP-RK2's
/// quarters (order 2). Runs land exactly on the end time.
#[test]
fn integrators_have_their_orders_and_land_on_the_end_time() {
    let run = |integrator, cfl: f64| {
        let spec = ModelSpec::uniform(0.0, 1.0, 40).with_boundaries(Boundary::Wall, Boundary::Wall);
        let model = spec
            .build(
                &Topography::goutal_maurel_bump(),
                &KernelKind::Cubic,
                HllDavis,
            )
            .unwrap();
        let h: Vec<f64> = (0..40)
            .map(|i| 1.0 + 0.05 * ((i as f64) * 0.3).sin())
            .collect();
        let mut sim = Simulation::new(model, h, None, cfl, integrator).unwrap();
        sim.run_until(&0.05, |_| Ok(())).unwrap();
        assert_eq!(*sim.time(), 0.05);
        sim.depth().to_vec()
    };
    let distance = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    for (integrator, order) in [(Integrator::Euler, 1.0), (Integrator::SspRk2, 2.0)] {
        let coarse = distance(&run(integrator, 0.4), &run(Integrator::SspRk3, 0.05));
        let fine = distance(&run(integrator, 0.2), &run(Integrator::SspRk3, 0.025));
        let observed = (coarse / fine).log2();
        assert!(
            (observed - order).abs() < 0.25,
            "{integrator}: observed order {observed}"
        );
    }
}

#[test]
fn end_time_must_be_ahead() {
    assert!(matches!(
        Simulation::new(
            ModelSpec::uniform(0.0, 1.0, 10)
                .build(&Topography::Flat(0.0), &KernelKind::Cubic, HllDavis)
                .unwrap(),
            vec![1.0; 10],
            None,
            0.5,
            Integrator::Euler
        )
        .unwrap()
        .run_until(&-1.0, |_| Ok(())),
        Err(SimulationError::EndTime { .. })
    ));
}
