//! Dry land (issue 13): the schemes that take dry particles, `hr` and `hr2` (finite volumes,
//! first and second order) and `sph-hr` and `sph-hr2` (pairwise hydrostatic reconstruction,
//! first and second order), on shorelines, dry beds and emerged topography, in f64 and at 113
//! bits; the others refuse dry particles by name.
//!
//! Bounds and their reasons:
//! - lake at rest with an emerged bump for 100 s: the 1e-13 (f64) and 1e-30 (113
//!   bits); dry particles exactly dry (nothing may flow onto them: every flux they see is
//!   between two dry reconstructed states);
//! - mass: relative change ≤ 64 ε over a run (round-off of the sums; measured ≤ 8 ε);
//! - one step (property tests): h ≥ 0 at CFL ½, the stated positivity condition, with no
//!   clipping anywhere (the step itself refuses a negative depth); the lake-at-rest residual
//!   ≤ 256 ε g H² Δt/δ (each of a particle's pair terms is g h²/2 with a relative rounding of a
//!   few ε, weighted by Δt Σ_j a_ij/ω_i ≤ 2 Δt/δ; measured ≤ 20 ε);
//! - Ritter at 200 particles: h L1 ≤ 1.1 × Clawpack's 6.6e-2 (the bound; measured
//!   6.2e-2 for both schemes);
//! - Thacker after one period at 200 particles, first order (hr, sph-hr): h L1 ≤ 3.6e-2, the
//!   measured 3.41e-2 with 5 % slack, and the shorelines (depths above 1e-2) within 8 particle
//!   spacings of the exact ones at every step (measured 6.3): regression bounds, not the
//!   issue's 1.38e-2 (2 × Clawpack) and two spacings, which the first-order hydrostatic
//!   reconstruction does not reach (README, "Dry land": a phase lag, and a film left on the
//!   banks);
//! - Thacker with hr2 and sph-hr2 and SSP-RK2: the h L1 ≤ 1.38e-2 (measured 2.37e-3
//!   and 2.45e-3; sph-hr2 on ±30 % jittered particles with corrected weights 9.30e-3) and two
//!   spacings counting depths above 1e-3 (measured 1.82 and 1.85); above 1e-6, ≤ 5.5
//!   (measured 5.20 and 5.14).

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRng, TestRunner};
use wbsph::fv::{HydrostaticReconstruction, HydrostaticReconstruction2};
use wbsph::prelude::*;
use wbsph::riemann::{Roe, Rusanov};
use wbsph::sph::{
    Line, LineOperator, Rates as _, SpatialOperator, SphHr, SphHr2, VolumeKind, WeightKind,
};
use wbsph::swe::{ModelError, PaperCase, Topography};

/// The dry-capable schemes.
#[derive(Debug, Clone, Copy)]
enum DryScheme {
    Hr,
    SphHr,
    Hr2,
    SphHr2,
}

const DRY_SCHEMES: [DryScheme; 4] = [
    DryScheme::Hr,
    DryScheme::SphHr,
    DryScheme::Hr2,
    DryScheme::SphHr2,
];

impl DryScheme {
    /// The particle schemes, which take jittered particles and corrected weights.
    fn is_particle(self) -> bool {
        matches!(self, DryScheme::SphHr | DryScheme::SphHr2)
    }
}

/// Builds `spec` with `bottom` on `scheme` with `flux` and runs `job` on the model.
fn with_dry_model<T: Real, F: NumericalFlux, R>(
    scheme: DryScheme,
    spec: &ModelSpec<T>,
    bottom: Vec<T>,
    flux: F,
    job: impl DryJob<T, Output = R>,
) -> Result<R, ModelError> {
    Ok(match scheme {
        DryScheme::Hr => job.run(spec.build_operator(bottom, &T::one(), |cloud, _, g| {
            HydrostaticReconstruction::new(cloud, flux, g)
                .map_err(|e| ModelError::Scheme(e.to_string()))
        })?),
        DryScheme::SphHr => job.run(spec.build_pairwise(bottom, &CubicSpline, |c, p, g| {
            Ok(PairOperator::with_pairs(c, p, SphHr::new(flux), g)?)
        })?),
        DryScheme::Hr2 => {
            job.run(spec.build_operator(bottom, &T::from_int(2), |cloud, _, g| {
                HydrostaticReconstruction2::new(cloud, flux, g)
                    .map_err(|e| ModelError::Scheme(e.to_string()))
            })?)
        }
        DryScheme::SphHr2 => {
            // Ghosts over 2κℓ: the slopes of the ghosts in pairs need their own neighbours.
            let ghosts = T::from_int(4);
            job.run(
                spec.build_pairwise_with_ghosts(bottom, &CubicSpline, &ghosts, |c, p, g| {
                    Ok(PairOperator::with_pairs(c, p, SphHr2::new(flux), g)?)
                })?,
            )
        }
    })
}

trait DryJob<T: Real> {
    type Output;
    fn run<O: SpatialOperator<T, Geometry = Line>>(self, model: ShallowWater<T, O>)
        -> Self::Output;
}

/// What a run to `t_end` reports: the final state and the worst shoreline error.
struct Outcome<T> {
    h0: Vec<T>,
    h: Vec<T>,
    mass0: T,
    mass: T,
    max_u: T,
    steps: u64,
}

struct RunTo<T> {
    h: Vec<T>,
    t_end: T,
}

impl<T: Real> DryJob<T> for RunTo<T> {
    type Output = Outcome<T>;
    fn run<O: SpatialOperator<T, Geometry = Line>>(self, model: ShallowWater<T, O>) -> Outcome<T> {
        assert!(model.operator().dry_states());
        let h0 = self.h.clone();
        let mut sim =
            Simulation::new(model, self.h, None, T::from_ratio(1, 2), Integrator::Euler).unwrap();
        let mass0 = sim.diagnostics().mass;
        sim.run_until(&self.t_end, |_| Ok(())).unwrap();
        let d = sim.diagnostics();
        Outcome {
            h0,
            h: sim.depth().to_vec(),
            mass0,
            mass: d.mass,
            max_u: d.max_abs_velocity,
            steps: sim.steps(),
        }
    }
}

/// SWASHES' emerged-bump lake for 100 s: at rest to round-off, dry particles exactly dry,
/// on uniform particles and (sph-hr, sph-hr2) on ±30 % jittered ones with corrected weights.
fn emerged_lake_body<T: Real>(bound: f64) {
    let case = PaperCase::LakeEmerged;
    let mut configurations: Vec<_> = DRY_SCHEMES.iter().map(|&s| (s, None)).collect();
    configurations.push((DryScheme::SphHr, Some(7)));
    configurations.push((DryScheme::SphHr2, Some(7)));
    for (scheme, jitter) in configurations {
        let mut spec = case.spec::<T>(200);
        if let Some(seed) = jitter {
            spec = spec
                .with_jitter(T::from_ratio(3, 10), seed, VolumeKind::Voronoi)
                .with_weights(WeightKind::Corrected);
        }
        let bottom = spec.bottom_at_particles(&case.topography()).unwrap();
        let x = spec.particles().unwrap();
        let (h, _) = case.initial_state(x.positions(), &bottom);
        assert!(h.iter().any(|h| *h == T::zero()), "some particles are dry");
        let run = with_dry_model(
            scheme,
            &spec,
            bottom,
            HllDavis,
            RunTo {
                h,
                t_end: case.end_time(),
            },
        )
        .unwrap();
        let tag = format!("{scheme:?} jitter {jitter:?} {} bits", T::precision());
        assert_kept_at_rest(&run, &tag, bound);
    }
}

/// A lake run kept at rest: max|u| ≤ `bound`, every particle dry at the start exactly dry
/// at the end, the mass to 64 ε.
fn assert_kept_at_rest<T: Real>(run: &Outcome<T>, tag: &str, bound: f64) {
    println!("{tag}: {} steps, max|u| = {}", run.steps, run.max_u);
    assert!(run.max_u.as_f64() <= bound, "{tag}: max|u| = {}", run.max_u);
    for (h0, h) in run.h0.iter().zip(&run.h) {
        if *h0 == T::zero() {
            assert!(*h == T::zero(), "{tag}: a dry particle got h = {h}");
        }
    }
    let drift = ((run.mass.clone() - &run.mass0) / &run.mass0).abs();
    assert!(
        drift <= T::epsilon() * T::from_int(64),
        "{tag}: mass {drift}"
    );
}

#[test]
fn emerged_lake_at_rest_f64() {
    emerged_lake_body::<f64>(1e-13);
}

#[cfg(feature = "mpfr")]
#[test]
fn emerged_lake_at_rest_quad() {
    emerged_lake_body::<Quad>(1e-30);
}

/// The double-word: the bound 1e-29 (≈ 800 u², u² = 2⁻¹⁰⁶).
#[test]
fn emerged_lake_at_rest_dd() {
    emerged_lake_body::<Dd>(1e-29);
}

/// Σ_i ω_i |h_i − h_exact(x_i, t)|.
fn depth_l1<T: Real>(case: PaperCase, x: &Particles<T>, z: &[T], h: &[T], t: &T) -> f64 {
    let exact = case.exact::<T>(&T::from_ratio(981, 100));
    let mut sum = T::zero();
    for i in 0..h.len() {
        let (he, _) = exact.at(&x.positions()[i], &z[i], t);
        sum += x.volumes()[i].clone() * (h[i].clone() - he).abs();
    }
    sum.as_f64()
}

/// What [`dry_case_errors`] measures.
struct DryCaseErrors {
    /// Σ ω |h − h_exact| at the end.
    l1: f64,
    /// Worst distance, in particle spacings over every step, between the outermost particles
    /// with h > 1e-2 and the exact shorelines (Thacker only).
    shore_1e2: f64,
    /// The same with h > 1e-3.
    shore_1e3: f64,
    /// The same with h > 1e-6, Clawpack's dry tolerance.
    shore_1e6: f64,
    /// The worst distance between the outermost particles with h > 1e-2 and 1e-3 and the
    /// exact extents of the water deeper than 1e-2 and 1e-3 (Thacker only).
    extent_1e2: f64,
    extent_1e3: f64,
    /// |mass − mass(0)| / mass(0) / ε at the end.
    drift: f64,
}

/// Runs `case` on `scheme` at 200 particles with `integrator`, checking at every step that no
/// depth is negative (the step refuses one).
fn dry_case_errors(case: PaperCase, scheme: DryScheme, integrator: Integrator) -> DryCaseErrors {
    dry_case_errors_on(case.spec::<f64>(200), case, scheme, integrator)
}

/// [`dry_case_errors`] on the particles of `spec`.
fn dry_case_errors_on(
    spec: ModelSpec<f64>,
    case: PaperCase,
    scheme: DryScheme,
    integrator: Integrator,
) -> DryCaseErrors {
    struct Job(PaperCase, Integrator);
    impl DryJob<f64> for Job {
        type Output = DryCaseErrors;
        fn run<O: SpatialOperator<f64, Geometry = Line>>(
            self,
            model: ShallowWater<f64, O>,
        ) -> DryCaseErrors {
            let case = self.0;
            let particles = Particles::new(model.positions().to_vec(), model.volumes().to_vec())
                .expect("the model's particles");
            let z = model.bottom().to_vec();
            let (h, q) = case.initial_state(particles.positions(), &z);
            let mut sim = Simulation::new(model, h, Some([q]), 0.5, self.1).unwrap();
            let mass0 = sim.diagnostics().mass;
            let exact = case.exact::<f64>(&9.81);
            let dx = 4.0 / particles.len() as f64;
            let mut worst = [0.0f64; 3];
            let mut worst_extent = [0.0f64; 3];
            let t_end = case.end_time::<f64>();
            sim.run_until(&t_end, |s| {
                if let wbsph::swe::ExactCase::Thacker(th) = &exact {
                    let (xl, xr) = th.shorelines(s.time());
                    let x = particles.positions();
                    for (k, tolerance) in [1e-2, 1e-3, 1e-6].into_iter().enumerate() {
                        let wet: Vec<usize> =
                            (0..x.len()).filter(|&i| s.depth()[i] > tolerance).collect();
                        let (a, b) = (x[wet[0]], x[*wet.last().unwrap()]);
                        worst[k] = worst[k].max((a - xl).abs().max((b - xr).abs()) / dx);
                        let (el, er) = th.wet_extent(s.time(), &tolerance).unwrap();
                        let off = (a - el).abs().max((b - er).abs()) / dx;
                        worst_extent[k] = worst_extent[k].max(off);
                    }
                }
                Ok(())
            })
            .unwrap();
            DryCaseErrors {
                l1: depth_l1(case, &particles, &z, sim.depth(), sim.time()),
                shore_1e2: worst[0],
                shore_1e3: worst[1],
                shore_1e6: worst[2],
                extent_1e2: worst_extent[0],
                extent_1e3: worst_extent[1],
                drift: (sim.diagnostics().mass - mass0).abs() / mass0 / f64::EPSILON,
            }
        }
    }
    let bottom = spec.bottom_at_particles(&case.topography()).unwrap();
    with_dry_model(scheme, &spec, bottom, HllDavis, Job(case, integrator)).unwrap()
}

#[test]
fn ritter_within_clawpack_and_conservative() {
    for scheme in DRY_SCHEMES {
        let e = dry_case_errors(PaperCase::Ritter, scheme, Integrator::Euler);
        println!("ritter {scheme:?}: L1 {:e}, mass drift {} ε", e.l1, e.drift);
        assert!(e.l1 <= 1.1 * 6.6e-2, "{scheme:?}: L1 {:e}", e.l1);
        assert!(e.drift <= 64.0, "{scheme:?}: mass drift {} ε", e.drift);
    }
}

/// The first-order schemes (explicit Euler, the paper's integrator): regression bounds.
#[test]
fn thacker_one_period_first_order() {
    for scheme in [DryScheme::Hr, DryScheme::SphHr] {
        let e = dry_case_errors(PaperCase::Thacker, scheme, Integrator::Euler);
        println!(
            "thacker {scheme:?}: L1 {:e}, shoreline {} / {} spacings, mass {} ε",
            e.l1, e.shore_1e2, e.shore_1e6, e.drift
        );
        assert!(e.l1 <= 3.6e-2, "{scheme:?}: L1 {:e}", e.l1);
        assert!(
            e.shore_1e2 <= 8.0,
            "{scheme:?}: shoreline off by {} spacings",
            e.shore_1e2
        );
        assert!(e.drift <= 64.0, "{scheme:?}: mass drift {} ε", e.drift);
    }
}

/// `hr2` and `sph-hr2` with SSP-RK2 (second order in space and time): h L1 within the
/// issue's 2 × Clawpack's 6.9e-3 (measured 2.37e-3 and 2.45e-3), and the shorelines within
/// two particle spacings at every step counting depths above 1e-3 m (measured 1.82 and 1.85).
/// Counting every depth above 1e-6 it is 5.20 and 5.14 spacings (films left on the receding
/// banks; Clawpack's solver, read the same way, is at 49.5): a regression bound with 5 %
/// slack, not the two. Read against the exact extent of the water deeper than the
/// tolerance (what a wet extent compares with), two spacings hold at 1e-2 and 1e-3 too
/// (measured 1.66 / 1.87 and 1.67 / 1.90; Clawpack 2.17 / 8.39).
#[test]
fn thacker_one_period_second_order() {
    for scheme in [DryScheme::Hr2, DryScheme::SphHr2] {
        let e = dry_case_errors(PaperCase::Thacker, scheme, Integrator::SspRk2);
        println!(
            "thacker {scheme:?} ssp-rk2: L1 {:e}, shoreline {} / {} / {} spacings, mass {} ε",
            e.l1, e.shore_1e2, e.shore_1e3, e.shore_1e6, e.drift
        );
        assert!(e.l1 <= 2.0 * 6.9e-3, "{scheme:?}: L1 {:e}", e.l1);
        assert!(
            e.shore_1e3 <= 2.0,
            "{scheme:?}: shoreline off by {} spacings",
            e.shore_1e3
        );
        assert!(
            e.shore_1e6 <= 5.5,
            "{scheme:?}: shoreline off by {} spacings",
            e.shore_1e6
        );
        assert!(
            e.extent_1e2 <= 2.0 && e.extent_1e3 <= 2.0,
            "{scheme:?}: wet extent off by {} / {} spacings",
            e.extent_1e2,
            e.extent_1e3
        );
        assert!(e.drift <= 64.0, "{scheme:?}: mass drift {} ε", e.drift);
    }
}

/// `sph-hr2` on ±30 % jittered particles (Voronoi volumes) with corrected weights, SSP-RK2:
/// Thacker's h L1 within the 2 × Clawpack (measured 9.30e-3) and mass to round-off;
/// Ritter's within 1.1 × Clawpack (measured 3.61e-2).
#[test]
fn second_order_particles_on_disordered_particles() {
    for case in [PaperCase::Thacker, PaperCase::Ritter] {
        let spec = case
            .spec::<f64>(200)
            .with_jitter(0.3, 7, VolumeKind::Voronoi)
            .with_weights(WeightKind::Corrected);
        let e = dry_case_errors_on(spec, case, DryScheme::SphHr2, Integrator::SspRk2);
        println!("{case} sph-hr2 jittered: L1 {:e}, mass {} ε", e.l1, e.drift);
        let bound = if case == PaperCase::Thacker {
            2.0 * 6.9e-3
        } else {
            1.1 * 6.6e-2
        };
        assert!(e.l1 <= bound, "{case}: L1 {:e}", e.l1);
        assert!(e.drift <= 64.0, "{case}: mass drift {} ε", e.drift);
    }
}

/// One random configuration of the property tests: particles (uniform, or jittered with
/// corrected weights), a bottom of random bumps, a level, dry patches and random velocities.
#[derive(Debug, Clone)]
struct Setup {
    n: usize,
    jitter: Option<(f64, u64)>,
    bumps: Vec<(f64, f64, f64)>,
    level: f64,
    dry: Vec<(usize, usize)>,
    velocity: Vec<f64>,
    flux: usize,
}

fn setups() -> impl Strategy<Value = Setup> {
    (
        20usize..60,
        prop::option::of((0.0f64..0.4, any::<u64>())),
        prop::collection::vec((0.0f64..10.0, 0.05f64..0.8, 0.3f64..2.0), 1..5),
        0.05f64..0.6,
        prop::collection::vec((0usize..60, 1usize..8), 0..4),
        prop::collection::vec(-2.0f64..2.0, 60),
        0usize..3,
    )
        .prop_map(|(n, jitter, bumps, level, dry, velocity, flux)| Setup {
            n,
            jitter,
            bumps,
            level,
            dry,
            velocity,
            flux,
        })
}

/// The model of a setup on [0, 10] with walls, and (h, q): a lake at rest (h = max(0, level
/// − Z), dry patches emptied) when `at_rest`, else the same depths with random velocities.
fn one_step<T: Real, F: NumericalFlux>(
    s: &Setup,
    scheme: DryScheme,
    flux: F,
    at_rest: bool,
) -> Result<(), TestCaseError> {
    let mut spec = ModelSpec::uniform(T::zero(), T::from_int(10), s.n);
    if let Some((amplitude, seed)) = s.jitter {
        if scheme.is_particle() {
            spec = spec
                .with_jitter(T::from_f64_rounded(amplitude), seed, VolumeKind::Voronoi)
                .with_weights(WeightKind::Corrected);
        }
    }
    let x = spec.particles().unwrap();
    let bottom: Vec<T> = (x.positions().iter())
        .map(|x| {
            let x = x.as_f64();
            let z: f64 = (s.bumps.iter())
                .map(|(c, height, width)| height * (-((x - c) / width).powi(2)).exp())
                .sum();
            T::from_f64_rounded(z)
        })
        .collect();
    let level = T::from_f64_rounded(s.level);
    let mut h: Vec<T> = (bottom.iter())
        .map(|z| (level.clone() - z).max(T::zero()))
        .collect();
    if !at_rest {
        for &(start, len) in &s.dry {
            for hi in h.iter_mut().skip(start % s.n).take(len) {
                *hi = T::zero();
            }
        }
    }
    let q: Vec<T> = (h.iter().zip(&s.velocity))
        .map(|(h, u)| {
            if at_rest {
                T::zero()
            } else {
                h.clone() * T::from_f64_rounded(*u)
            }
        })
        .collect();
    struct Step<T> {
        h: Vec<T>,
        q: Vec<T>,
    }
    impl<T: Real> DryJob<T> for Step<T> {
        type Output = Result<(Vec<T>, Vec<T>, T, T, T, T), String>;
        fn run<O: SpatialOperator<T, Geometry = Line>>(
            self,
            model: ShallowWater<T, O>,
        ) -> Self::Output {
            let delta = model.operator().cfl_length().clone();
            let g = model.gravity().clone();
            let mut sim = Simulation::new(
                model,
                self.h,
                Some([self.q]),
                T::from_ratio(1, 2),
                Integrator::Euler,
            )
            .map_err(|e| e.to_string())?;
            let mass0 = sim.diagnostics().mass;
            sim.step(&T::from_int(1000)).map_err(|e| e.to_string())?;
            let mass = sim.diagnostics().mass;
            let dt = sim.last_dt().clone();
            Ok((
                sim.depth().to_vec(),
                sim.discharge()[0].to_vec(),
                mass0,
                mass,
                dt / delta,
                g,
            ))
        }
    }
    let h0 = h.clone();
    let (h1, q1, mass0, mass, dt_over_delta, g) =
        with_dry_model(scheme, &spec, bottom, flux, Step { h, q })
            .map_err(|e| TestCaseError::fail(e.to_string()))?
            .map_err(TestCaseError::fail)?;
    let eps = T::epsilon();
    for hi in &h1 {
        prop_assert!(*hi >= T::zero(), "negative depth {}", hi);
    }
    if mass0 > T::zero() {
        let drift = ((mass - &mass0) / &mass0).abs();
        prop_assert!(
            drift <= eps.clone() * T::from_int(64),
            "mass drift {}",
            drift
        );
    }
    if at_rest {
        let surface = level.max(T::zero());
        let bound = eps * T::from_int(256) * g * surface.square() * dt_over_delta;
        for i in 0..h1.len() {
            prop_assert!(q1[i].abs() <= bound, "q[{i}] = {} > {}", q1[i], bound);
            prop_assert!((h1[i].clone() - &h0[i]).abs() <= bound, "h[{i}] moved");
            if h0[i] == T::zero() {
                prop_assert!(
                    h1[i] == T::zero() && q1[i] == T::zero(),
                    "dry particle {i} wetted"
                );
            }
        }
    }
    Ok(())
}

fn property<T: Real>(cases: u32) {
    // A fixed seed: CI and every machine run the same cases.
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::deterministic_rng(config.rng_algorithm);
    let mut runner = TestRunner::new_with_rng(config, rng);
    runner
        .run(&setups(), |s| {
            for scheme in DRY_SCHEMES {
                for at_rest in [true, false] {
                    match s.flux {
                        0 => one_step::<T, _>(&s, scheme, HllDavis, at_rest)?,
                        1 => one_step::<T, _>(&s, scheme, Rusanov, at_rest)?,
                        _ => one_step::<T, _>(&s, scheme, Godunov, at_rest)?,
                    }
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn one_step_keeps_depths_mass_and_rest_f64() {
    property::<f64>(96);
}

#[cfg(feature = "mpfr")]
#[test]
fn one_step_keeps_depths_mass_and_rest_quad() {
    property::<Quad>(12);
}

/// Dry particles given to a scheme that cannot take them (and to hr with Roe's flux, which
/// is not positivity preserving) are refused with an error naming the schemes that can.
#[test]
fn dry_particles_are_refused_by_name() {
    let case = PaperCase::LakeEmerged;
    let spec = case.spec::<f64>(50);
    let bottom = spec.bottom_at_particles(&case.topography()).unwrap();
    let model = spec
        .build_with_bottom(bottom.clone(), &CubicSpline, HllDavis)
        .unwrap();
    let err = model.lake_at_rest_depth(&0.1).unwrap_err().to_string();
    assert!(
        err.contains("scheme sph cannot take dry particles") && err.contains("sph-hr"),
        "{err}"
    );
    let hr_roe = spec
        .build_operator(bottom.clone(), &1.0, |cloud, _, g| {
            HydrostaticReconstruction::new(cloud, Roe, g)
                .map_err(|e| ModelError::Scheme(e.to_string()))
        })
        .unwrap();
    assert!(!hr_roe.operator().dry_states());
    let err = hr_roe.lake_at_rest_depth(&0.1).unwrap_err().to_string();
    assert!(
        err.contains("scheme hr cannot take dry particles (its flux is not positivity preserving)")
            && err.contains("hll, hll-einfeldt, rusanov or godunov"),
        "{err}"
    );
    let hr2_roe = spec
        .build_operator(bottom, &2.0, |cloud, _, g| {
            HydrostaticReconstruction2::new(cloud, Roe, g)
                .map_err(|e| ModelError::Scheme(e.to_string()))
        })
        .unwrap();
    let err = hr2_roe.lake_at_rest_depth(&0.1).unwrap_err().to_string();
    assert!(
        err.contains(
            "scheme hr2 cannot take dry particles (its flux is not positivity preserving)"
        ),
        "{err}"
    );
}

/// Still puddles in pits between dry particles, and a domain with no water: every
/// reconstructed state is dry, no wave moves, and the run still goes to its end (steps of
/// the deepest particle's gravity wave, or one step when there is no water), with the
/// puddles exactly where they were. The bottom is the one of a property-test case that once
/// stopped with "no wave moves" (three bumps on [0, 10], 24 particles, level 0.069).
fn still_puddles<T: Real>() {
    let spec = ModelSpec::uniform(T::zero(), T::from_int(10), 24);
    let x = spec.particles().unwrap();
    let bumps = [
        (9.899014037336348, 0.7053255766097186, 1.3949602659832039),
        (0.0, 0.6448555546981761, 1.4595592557493433),
        (5.022461515451347, 0.5255466787960877, 1.4609057308283504),
    ];
    let bottom: Vec<T> = (x.positions().iter())
        .map(|x| {
            let x = x.as_f64();
            let z: f64 = (bumps.iter())
                .map(|(c, height, width)| height * (-((x - c) / width).powi(2)).exp())
                .sum();
            T::from_f64_rounded(z)
        })
        .collect();
    for (level, wet) in [(0.06938307282743834, true), (0.0, false)] {
        let level = T::from_f64_rounded(level);
        let h: Vec<T> = (bottom.iter())
            .map(|z| (level.clone() - z).max(T::zero()))
            .collect();
        assert_eq!(h.iter().any(|h| *h > T::zero()), wet);
        for scheme in DRY_SCHEMES {
            let t_end = T::from_int(10);
            let job = RunTo {
                h: h.clone(),
                t_end,
            };
            let run = with_dry_model(scheme, &spec, bottom.clone(), HllDavis, job).unwrap();
            assert_eq!(run.h, run.h0, "{scheme:?}: a puddle moved");
            // The pair pressure terms of a puddle cancel to a few ε of g h²/2 ≈ 3e-4 (exactly,
            // for hr); over 10 s that is far below 64 ε m/s (measured 8e-32 in f64).
            let bound = T::epsilon() * T::from_int(64);
            assert!(run.max_u <= bound, "{scheme:?}: max|u| = {}", run.max_u);
            if wet {
                assert!(run.steps > 1, "{scheme:?}: {} steps", run.steps);
            } else {
                assert_eq!(run.steps, 1, "{scheme:?}: a dry domain lands on t_end");
            }
        }
    }
}

#[test]
fn still_puddles_and_dry_domains_run_f64() {
    still_puddles::<f64>();
}

#[cfg(feature = "mpfr")]
#[test]
fn still_puddles_and_dry_domains_run_quad() {
    still_puddles::<Quad>();
}

/// A flat bottom is never touched by the reconstruction, and a dry bed is a valid bottom
/// for the topography helpers too: Ritter's dam on a raised flat bed.
#[test]
fn raised_flat_dry_bed() {
    let spec = ModelSpec::uniform(0.0, 10.0, 100);
    let bottom = spec.bottom_at_particles(&Topography::Flat(3.0)).unwrap();
    let x = spec.particles().unwrap();
    let h: Vec<f64> = x
        .positions()
        .iter()
        .map(|x| if *x < 5.0 { 1.0 } else { 0.0 })
        .collect();
    let run = with_dry_model(
        DryScheme::SphHr,
        &spec,
        bottom,
        HllDavis,
        RunTo { h, t_end: 0.5 },
    )
    .unwrap();
    assert!(run.h.iter().all(|h| *h >= 0.0));
    assert!((run.mass - run.mass0).abs() <= 64.0 * f64::EPSILON * run.mass0);
}

/// What a model's operator gives for one state: (dh/dt, dq/dt) at the real particles.
struct Rates<T> {
    h: Vec<T>,
    q: Vec<T>,
}

impl<T: Real> DryJob<T> for Rates<T> {
    type Output = (Vec<T>, Vec<T>);
    fn run<O: SpatialOperator<T, Geometry = Line>>(
        self,
        model: ShallowWater<T, O>,
    ) -> (Vec<T>, Vec<T>) {
        let op = model.operator();
        let real = op.cloud().real();
        let n = op.cloud().len();
        let (mut h, mut q) = (vec![T::zero(); n], vec![T::zero(); n]);
        h[real.clone()].clone_from_slice(&self.h);
        q[real.clone()].clone_from_slice(&self.q);
        model.fill_ghosts(&T::zero(), &mut h, core::slice::from_mut(&mut q));
        let mut ws = op.workspace();
        op.evaluate(&h, [&q], model.cloud_bottom(), &mut ws);
        (ws.dh()[real.clone()].to_vec(), ws.dq(0)[real].to_vec())
    }
}

/// On uniform particles with nearest-neighbour pairs (cubic spline, ℓ = Δx) `sph-hr2`'s face
/// states are `hr2`'s, so its mass rates are `hr2`'s up to the rounding of the pair weight
/// a = 2 ω² W'(x_R − x_L) against 1/Δx: the positions are rounded to ε |x| (x up to 10), so
/// x_R − x_L is Δx to within ε |x|/Δx ≈ 75 ε, and W' varies there. Bound: 256 ε max|dh/dt|,
/// measured 118 ε (and 0 with Δx = 1/8, where everything is exact), on a wet-and-dry state
/// over a two-bump bottom, at walls and with periodic ends. The momentum rates differ by the
/// source, split per pair (`sph-hr2`) or per cell (`hr2`): not compared.
#[test]
fn second_order_particles_have_hr2_face_states_on_uniform_particles() {
    // Δx = 10/75, not a binary fraction: the weights and slopes round.
    let n = 75;
    for periodic in [false, true] {
        let mut spec = ModelSpec::uniform(0.0, 10.0, n);
        if periodic {
            spec = spec.with_boundaries(Boundary::Periodic, Boundary::Periodic);
        }
        let x = spec.particles().unwrap();
        let bottom: Vec<f64> = (x.positions().iter())
            .map(|x| 0.4 * (-(x - 3.0f64).powi(2)).exp() + 0.3 * (-(x - 7.5f64).powi(2)).exp())
            .collect();
        let h: Vec<f64> = (bottom.iter().enumerate())
            .map(|(i, z)| (0.35 + 0.05 * (i as f64 * 0.7).sin() - z).max(0.0))
            .collect();
        assert!(h.contains(&0.0) && h.iter().any(|h| *h > 0.0));
        let q: Vec<f64> = (h.iter().enumerate())
            .map(|(i, h)| h * 0.8 * (i as f64 * 0.3).cos())
            .collect();
        let rates = |scheme| {
            let job = Rates {
                h: h.clone(),
                q: q.clone(),
            };
            with_dry_model(scheme, &spec, bottom.clone(), HllDavis, job).unwrap()
        };
        let (dh_fv, _) = rates(DryScheme::Hr2);
        let (dh_sph, _) = rates(DryScheme::SphHr2);
        let scale = dh_fv.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        assert!(scale > 0.1, "the state moves: max|dh/dt| = {scale}");
        let worst = (dh_fv.iter().zip(&dh_sph)).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "periodic {periodic}: max|Δ dh/dt| = {} ε max|dh/dt|",
            worst / scale / f64::EPSILON
        );
        assert!(
            worst <= 256.0 * f64::EPSILON * scale,
            "periodic {periodic}: mass rates differ by {worst:e} (scale {scale:e})"
        );
    }
}

/// `sph-hr2` refuses a cloud whose pairs reach its outermost particles (their slope needs a
/// neighbour on each side), naming the pair and what to do: here a cloud without ghosts.
#[test]
fn second_order_particles_refuse_shallow_ghosts() {
    let particles = Particles::uniform(&0.0, &10.0, 40).unwrap();
    let cloud = Cloud::without_ghosts(&particles);
    let err = LineOperator::new(cloud, &CubicSpline, &0.25, SphHr2::new(HllDavis), 9.81)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("reaches the end of the cloud") && err.contains("twice the kernel support"),
        "{err}"
    );
}

/// `sph-hr` and `sph-hr2` refuse a negative pair weight (their positivity proofs need
/// a_LR ≥ 0), naming the pair and its weight.
#[test]
fn dry_capable_particle_schemes_refuse_negative_weights() {
    let spec = ModelSpec::uniform(0.0, 10.0, 40);
    let build = |second_order: bool| {
        let flip = |mut p: Vec<wbsph::sph::Pair<f64>>| {
            p[3].weight = -p[3].weight;
            p
        };
        let err = if second_order {
            spec.build_pairwise_with_ghosts(vec![0.0; 40], &CubicSpline, &4.0, |c, p, g| {
                Ok(PairOperator::with_pairs(
                    c,
                    flip(p),
                    SphHr2::new(HllDavis),
                    g,
                )?)
            })
            .map(|_| ())
        } else {
            spec.build_pairwise(vec![0.0; 40], &CubicSpline, |c, p, g| {
                Ok(PairOperator::with_pairs(
                    c,
                    flip(p),
                    SphHr::new(HllDavis),
                    g,
                )?)
            })
            .map(|_| ())
        };
        err.unwrap_err().to_string()
    };
    for second_order in [false, true] {
        let err = build(second_order);
        assert!(
            err.contains("pair 3 (") && err.contains("< 0; sph-hr and sph-hr2 need a_LR ≥ 0"),
            "{err}"
        );
    }
}

/// A graded line (#37) of `case`'s interval and walls: `rule`'s particles, ℓ_i = ω_i
/// (ratio 1, the paper's ℓ = Δx particle by particle), corrected weights (the kernel's
/// row sums Σ_j ω_j W'_ij do not vanish where the spacing changes).
fn graded_spec<T: Real>(case: PaperCase, rule: &wbsph::sph::LineGrading) -> ModelSpec<T> {
    let (a, b) = match case {
        PaperCase::Ritter => (T::zero(), T::from_int(10)),
        _ => (T::zero(), T::from_int(25)),
    };
    let particles = rule.particles(&a, &b).unwrap();
    ModelSpec::with_particles(a, b, particles)
        .with_boundaries(Boundary::Wall, Boundary::Wall)
        .with_graded_smoothing()
        .with_weights(WeightKind::Corrected)
}

/// The emerged-bump lake on a line refined 1 : 4 around its two shorelines (x ≈ 8.59 and
/// 11.41: 0.125 m coarse, 0.03125 m fine, neighbours' ratio ≤ 1.1), for 100 s: the
/// uniform lines' bounds (max|u| ≤ `bound`, dry particles exactly dry, mass to 64 ε).
fn graded_emerged_lake<T: Real>(bound: f64) {
    let case = PaperCase::LakeEmerged;
    let rule = wbsph::sph::LineGrading {
        coarsest: 0.125,
        regions: vec![(8.2, 9.0, 0.03125), (11.0, 11.8, 0.03125)],
        ratio: 1.1,
    };
    let spec = graded_spec::<T>(case, &rule);
    let bottom = spec.bottom_at_particles(&case.topography()).unwrap();
    let x = spec.particles().unwrap();
    let (h, _) = case.initial_state(x.positions(), &bottom);
    assert!(h.iter().any(|h| *h == T::zero()), "some particles are dry");
    for scheme in [DryScheme::SphHr, DryScheme::SphHr2] {
        let job = RunTo {
            h: h.clone(),
            t_end: case.end_time(),
        };
        let run = with_dry_model(scheme, &spec, bottom.clone(), HllDavis, job).unwrap();
        let tag = format!(
            "graded {scheme:?}, {} particles, {} bits",
            x.len(),
            T::precision()
        );
        assert_kept_at_rest(&run, &tag, bound);
    }
}

#[test]
fn graded_emerged_lake_at_rest_f64() {
    graded_emerged_lake::<f64>(1e-13);
}

#[cfg(feature = "mpfr")]
#[test]
fn graded_emerged_lake_at_rest_quad() {
    graded_emerged_lake::<Quad>(1e-30);
}

#[test]
fn graded_emerged_lake_at_rest_dd() {
    graded_emerged_lake::<Dd>(1e-29);
}

/// Ritter's dam break on a line refined 1 : 4 where the wave runs (0.05 m coarse as the
/// uniform 200 particles, 0.0125 m over [3, 8.6]: the rarefaction's head is at 3.43 m and
/// the wet–dry front at 8.13 m at t = 0.5 s): the uniform line's bounds, h L1 ≤ 1.1 ×
/// Clawpack's 6.6e-2 and the mass to 64 ε, and (the point of refining) at most half the
/// error of the 200 uniform particles (measured with sph-hr: 2.25e-2 against 6.20e-2).
/// Refining the front alone ([7.4, 8.6]) does not help, measured 6.54e-2: the first-order
/// error of this case sits in the rarefaction, not at the front.
#[test]
fn graded_ritter_within_clawpack_and_conservative() {
    let case = PaperCase::Ritter;
    let rule = wbsph::sph::LineGrading {
        coarsest: 0.05,
        regions: vec![(3.0, 8.6, 0.0125)],
        ratio: 1.1,
    };
    for scheme in [DryScheme::SphHr, DryScheme::SphHr2] {
        let integrator = match scheme {
            DryScheme::SphHr2 => Integrator::SspRk2,
            _ => Integrator::Euler,
        };
        let graded = dry_case_errors_on(graded_spec(case, &rule), case, scheme, integrator);
        let uniform = dry_case_errors(case, scheme, integrator);
        println!(
            "graded ritter {scheme:?}: L1 {:e} (uniform {:e}), drift {} ε",
            graded.l1, uniform.l1, graded.drift
        );
        assert!(graded.l1 <= 1.1 * 6.6e-2, "{scheme:?}: L1 {:e}", graded.l1);
        assert!(
            graded.l1 < uniform.l1,
            "{scheme:?}: {:e} ≥ uniform {:e}",
            graded.l1,
            uniform.l1
        );
        assert!(
            graded.drift <= 64.0,
            "{scheme:?}: mass drift {} ε",
            graded.drift
        );
    }
}

/// On uniform particles the graded smoothing (ℓ_i = ratio ω_i = ratio Δx) is the uniform
/// spec bit for bit: the same ghosts, pairs and steps (Ritter, both dry schemes, kernel and
/// corrected weights, ratio 1.3).
#[test]
fn graded_smoothing_on_uniform_particles_is_the_uniform_line() {
    let case = PaperCase::Ritter;
    for weights in [WeightKind::Kernel, WeightKind::Corrected] {
        for scheme in [DryScheme::SphHr, DryScheme::SphHr2] {
            let spec = case
                .spec::<f64>(120)
                .with_smoothing_ratio(1.3)
                .with_weights(weights);
            let run = |spec: &ModelSpec<f64>| {
                let bottom = spec.bottom_at_particles(&case.topography()).unwrap();
                let x = spec.particles().unwrap();
                let (h, _) = case.initial_state(x.positions(), &bottom);
                let job = RunTo { h, t_end: 0.2 };
                with_dry_model(scheme, spec, bottom, HllDavis, job).unwrap()
            };
            let (uniform, graded) = (run(&spec), run(&spec.clone().with_graded_smoothing()));
            assert!(
                uniform.h == graded.h,
                "{scheme:?} {weights:?}: the depths differ"
            );
            assert_eq!(uniform.steps, graded.steps);
        }
    }
}
