//! Beyond the paper, part A (BEYOND.md §A): the schemes on particles jittered by ±30 % of
//! the spacing, with corrected pair weights. Seeds 7 and 11; HLL unless said; cubic spline.
//!
//! Bounds and their reasons:
//! - weights: zero row sums to 16 ε relative to Σ_j |C_ij| (the Newton solve stops there;
//!   measured ≤ 2 ε), the moment condition to 64 ε (a sum of ~4N rounded terms; measured
//!   ≤ 17 ε in f64);
//! - lake at rest for 600 s: the 1e-13 (f64) and 1e-30 (113 bits), as for Figure 1
//!   (measured 3e-15 … 1.5e-14 in f64);
//! - mass: relative change ≤ 1e-13 over 600 s (a few ε per step over ~2·10⁴ steps,
//!   measured ≤ 3e-15);
//! - G3: the discharge L2 error within 10 % of the uniform-particle value (the bound;
//!   BEYOND.md measured 0.101–0.125 jittered against 0.096–0.120 uniform).

mod support;

use support::*;
use wbsph::prelude::*;
use wbsph::sph::{residuals, VolumeKind, WeightKind};
use wbsph::swe::PaperCase;

const SEEDS: [u64; 2] = [7, 11];

/// Every jittered configuration of the issue: both volume kinds, ℓ = Δx and 1.3 Δx.
fn configurations<T: Real>() -> Vec<(VolumeKind, T, u64)> {
    let mut all = Vec::new();
    for volumes in VolumeKind::ALL {
        for ratio in [T::one(), T::from_ratio(13, 10)] {
            for seed in SEEDS {
                all.push((volumes, ratio.clone(), seed));
            }
        }
    }
    all
}

/// Row sums, signs and the moment condition of the corrected weights, for walls, periodic
/// and inflow/outflow ghosts.
fn corrected_weights_body<T: Real>() {
    let eps = T::epsilon();
    for (volumes, ratio, seed) in configurations::<T>() {
        for case in [PaperCase::LakeAtRest, PaperCase::G3] {
            for periodic in [false, true] {
                let (mut spec, bottom, ..) = case_setup::<T>(
                    case,
                    60,
                    Some((seed, volumes)),
                    ratio.clone(),
                    WeightKind::Kernel,
                );
                if periodic {
                    spec = spec.with_boundaries(Boundary::Periodic, Boundary::Periodic);
                }
                let model = |weights| {
                    spec.clone()
                        .with_weights(weights)
                        .build_with_bottom(bottom.clone(), &CubicSpline, HllDavis)
                        .unwrap()
                };
                let (kernel, corrected) = (model(WeightKind::Kernel), model(WeightKind::Corrected));
                let (base, pairs) = (kernel.operator().pairs(), corrected.operator().pairs());
                let cloud = corrected.operator().cloud();
                let label =
                    format!("{case} {volumes} ℓ/Δx = {ratio} seed {seed} periodic {periodic}");
                let (rows, moment) = residuals(cloud, pairs);
                assert!(
                    rows <= eps.clone() * T::from_int(16),
                    "{label}: rows {rows}"
                );
                assert!(
                    moment <= eps.clone() * T::from_int(64),
                    "{label}: moment {moment}"
                );
                // The paper's weights are far from it: what the correction is for.
                let (base_rows, _) = residuals(kernel.operator().cloud(), base);
                assert!(
                    base_rows > T::from_ratio(1, 100),
                    "{label}: kernel rows {base_rows}"
                );
                assert_eq!(base.len(), pairs.len());
                for (b, c) in base.iter().zip(pairs) {
                    assert_eq!((b.left, b.right), (c.left, c.right));
                    assert!(
                        b.weight > T::zero() && c.weight > T::zero(),
                        "{label}: sign"
                    );
                }
            }
        }
    }
}

#[test]
fn corrected_weights_f64() {
    corrected_weights_body::<f64>();
}

#[cfg(feature = "mpfr")]
#[test]
fn corrected_weights_converge_at_113_bits() {
    corrected_weights_body::<Quad>();
}

/// Without ghosts an end particle has neighbours on one side only: no positive weights have
/// zero row sums there, and the solve says so instead of returning garbage.
#[test]
fn corrected_weights_report_an_infeasible_set() {
    let particles = Particles::<f64>::uniform(&0.0, &1.0, 10).unwrap();
    let cloud = Cloud::without_ghosts(&particles);
    let mut pairs = wbsph::sph::build_pairs(&cloud, &CubicSpline, &0.1);
    let error = wbsph::sph::correct_weights(&cloud, &mut pairs).unwrap_err();
    assert!(error.to_string().contains("did not converge"), "{error}");
}

#[test]
fn lake_at_rest_600_s_on_jittered_particles_f64() {
    for (volumes, ratio, seed) in configurations::<f64>() {
        for scheme in SCHEMES {
            let run = run_case(
                PaperCase::LakeAtRest,
                scheme,
                200,
                Some((seed, volumes)),
                ratio,
                WeightKind::Corrected,
            );
            let label = format!("{scheme:?} {volumes} ℓ/Δx = {ratio} seed {seed}");
            eprintln!(
                "{label}: max|u| {:e} max|ΔH| {:e} mass {:e} steps {}",
                run.max_u,
                run.max_surface_change(),
                run.relative_mass_change(),
                run.steps
            );
            assert!(run.failure.is_none(), "{label}: {:?}", run.failure);
            assert!(run.max_u <= 1e-13, "{label}: max|u| = {:e}", run.max_u);
            assert!(run.max_surface_change() <= 1e-13, "{label}");
            assert!(run.relative_mass_change() <= 1e-13, "{label}");
        }
    }
}

/// The paper's scheme, with its own weights, on the same particles: it does not keep the
/// lake at rest (measured: max|u| 5.4–26 m/s after 600 s, no blow-up: the garbage stays
/// finite), and neither do sph-hu and sph-fwb with the paper's weights (S_i ≠ 0; measured
/// 0.35–11 m/s). The bound 1e-3 is ten orders of magnitude above the corrected weights' figure.
#[test]
fn kernel_weights_lose_the_lake_at_rest_on_jittered_particles() {
    for (volumes, ratio, seed) in configurations::<f64>() {
        for scheme in SCHEMES {
            let run = run_case(
                PaperCase::LakeAtRest,
                scheme,
                200,
                Some((seed, volumes)),
                ratio,
                WeightKind::Kernel,
            );
            let label = format!("{scheme:?} {volumes} ℓ/Δx = {ratio} seed {seed}");
            eprintln!(
                "{label}: kernel weights max|u| {:e} {:?}",
                run.max_u, run.failure
            );
            assert!(
                run.failure.is_some() || run.max_u > 1e-3,
                "{label}: max|u| = {:e}",
                run.max_u
            );
        }
    }
}

/// The lake at rest for 600 s on jittered particles with corrected weights, `hu` and the
/// paper's scheme, at `T`: max|u| below `bound`.
fn jittered_lake_at_rest<T: Real>(bound: &str) {
    for scheme in [Scheme::Hu, Scheme::Paper] {
        let run = run_case::<T>(
            PaperCase::LakeAtRest,
            scheme,
            200,
            Some((7, VolumeKind::Voronoi)),
            T::one(),
            WeightKind::Corrected,
        );
        eprintln!("{scheme:?}: max|u| {} steps {}", run.max_u, run.steps);
        assert!(run.failure.is_none());
        assert!(
            run.max_u < T::parse_decimal(bound).unwrap(),
            "{}",
            run.max_u
        );
    }
}

#[cfg(feature = "mpfr")]
#[test]
fn lake_at_rest_600_s_on_jittered_particles_at_113_bits() {
    jittered_lake_at_rest::<Quad>("1e-30");
}

/// The same in the double-word: max|u| < 1e-29 (≈ 800 u², u² = 2⁻¹⁰⁶).
#[test]
fn lake_at_rest_600_s_on_jittered_particles_in_double_word() {
    jittered_lake_at_rest::<Dd>("1e-29");
}

/// A constant moving state over a flat bottom Z = 0.3 on periodic jittered particles is kept
/// to round-off by every scheme with corrected weights (the flux differences cancel because
/// Σ_j C_ij = 0), and mass and momentum are conserved.
#[test]
fn constant_state_on_a_flat_bottom_is_kept() {
    for (volumes, ratio, seed) in configurations::<f64>() {
        for scheme in SCHEMES {
            let spec = ModelSpec::uniform(0.0, 10.0, 80)
                .with_boundaries(Boundary::Periodic, Boundary::Periodic)
                .with_smoothing_ratio(ratio)
                .with_jitter(0.3, seed, volumes)
                .with_weights(WeightKind::Corrected);
            let n = 80;
            let run = with_model(
                scheme,
                &spec,
                vec![0.3; n],
                HllDavis,
                RunTo {
                    h: vec![1.0; n],
                    q: vec![0.5; n],
                    t_end: 5.0,
                },
            )
            .unwrap();
            let label = format!("{scheme:?} {volumes} ℓ/Δx = {ratio} seed {seed}");
            // Round-off: each step adds a few ε of |F| ≈ g h²/2 ≈ 5 to dq·Δt/Δx ≈ 1; over
            // ~300 steps the drift stays below 1e-12 (measured: h 2.1e-15, q 1.5e-14).
            eprintln!(
                "{label}: constant state max|Δh| {:e} max|Δq| {:e}",
                run.max_surface_change(),
                run.max_discharge_change()
            );
            assert!(run.failure.is_none(), "{label}");
            assert!(
                run.max_surface_change() <= 1e-12,
                "{label}: h {:e}",
                run.max_surface_change()
            );
            assert!(
                run.max_discharge_change() <= 1e-12,
                "{label}: q {:e}",
                run.max_discharge_change()
            );
            assert!(run.relative_mass_change() <= 1e-13, "{label}");
            let momentum = (run.momentum - run.momentum0).abs() / run.momentum0;
            assert!(momentum <= 1e-12, "{label}: momentum {momentum:e}");
        }
    }
}

/// G3 (subcritical over the bump, 600 s) on jittered particles with corrected weights: the
/// discharge error stays within 10 % of the uniform-particle value, for the paper's scheme
/// and sph-hu (sph-fwb is exact there: see tests/moving.rs).
#[test]
fn g3_on_jittered_particles_matches_uniform_accuracy() {
    let q = 4.42;
    for scheme in [Scheme::Paper, Scheme::Hu] {
        for ratio in [1.0, 1.3] {
            let uniform = run_case(PaperCase::G3, scheme, 200, None, ratio, WeightKind::Kernel);
            let reference = discharge_l2(&uniform, &q);
            for (volumes, seed) in [(VolumeKind::Voronoi, 7), (VolumeKind::Random, 11)] {
                let run = run_case(
                    PaperCase::G3,
                    scheme,
                    200,
                    Some((seed, volumes)),
                    ratio,
                    WeightKind::Corrected,
                );
                let error = discharge_l2(&run, &q);
                eprintln!(
                    "G3 {scheme:?} ℓ/Δx = {ratio} {volumes}: {error:e} (uniform {reference:e})"
                );
                assert!(run.failure.is_none());
                assert!(
                    (error - reference).abs() <= 0.1 * reference,
                    "{scheme:?} {volumes} ℓ/Δx = {ratio}: {error:e} against {reference:e}"
                );
            }
        }
    }
}
