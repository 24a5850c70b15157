//! `sph-hr` and `sph-hr2` in the plane: dry particles, shorelines and emerged ground, in f64
//! and at 113 bits, on lattices with kernel weights and on jittered clouds with corrected
//! weights. Every test body takes the scheme as a function of the flux.

use super::tests::{run, setup, Setup};
use super::*;
use crate::{Rates, SpatialOperator, SphHr, SphHr2};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
#[cfg(feature = "mpfr")]
#[cfg(feature = "mpfr")]
use wbsph_real::Quad;
use wbsph_real::Real;
use wbsph_riemann::FluxKind;

/// h = max(0, level − Z) at every cloud index (ghosts copy their source's Z, so their depth
/// is their source's).
fn depths_at_level<T: Real>(z: &[T], level: &T) -> Vec<T> {
    z.iter()
        .map(|z| (level.clone() - z).max(T::zero()))
        .collect()
}

/// The lake at rest over emerged ground: the rough bottom of the other tests (a hump of 0.2,
/// a step of 0.1 for x > 0.7 and ±0.05 of roughness, so Z ∈ [−0.05, 0.35]) under the level
/// 0.12, where about half the particles are dry. Every pair's mass flux is exactly zero and
/// the momentum terms sum to −g h_i² Σ_j c_ij n_ij: zero on the walled lattice by symmetry and
/// with corrected weights to round-off, whatever the dry pattern. So:
/// - dry particles have dh/dt = dq/dt = 0 bit for bit (they stay exactly dry);
/// - wet ones have |dq/dt| δ / g ≤ 64 ε (δ = min ω_i/Σ_j c_ij, the scale of the cancelling
///   terms being g h Σ_j c_ij/ω_i ≤ g/δ with h ≤ 1) and |dh/dt| δ/√g ≤ 64 ε: the two
///   reconstructed depths of a wet pair, (L − Z_K) + Z_K − Z*, agree only to an ulp, and so
///   does the mass flux to zero (≤ √(g h) times that ulp).
fn dry_lake_at_rest<T: Real, S: PairScheme<T, Plane>>(n: usize, scheme: fn(FluxKind) -> S) {
    let walls = [AxisBoundary::Walls; 2];
    let tol = T::epsilon() * T::from_int(64);
    for (jitter, corrected) in [(0.0, false), (0.3, true)] {
        let s = setup::<T>(n, jitter, (13, 10), walls, corrected, FluxKind::Hll);
        let op = s.op(scheme(s.flux));
        let real = op.cloud().real_len();
        let h = depths_at_level(&s.z, &T::from_ratio(3, 25));
        let zero = vec![T::zero(); h.len()];
        let mut eval = op.workspace();
        op.evaluate(&h, [&zero, &zero], &s.z, &mut eval);
        let g = T::from_ratio(981, 100);
        let scale = op.cfl_length().clone() / &g;
        let dry = (0..real).filter(|&i| h[i].is_zero()).count();
        assert!(
            dry > real / 10 && dry < real * 9 / 10,
            "{dry} of {real} dry"
        );
        for (i, depth) in h.iter().enumerate().take(real) {
            let (dh, dqx, dqy) = (&eval.dh()[i], &eval.dq(0)[i], &eval.dq(1)[i]);
            let label = format!("jitter {jitter}, corrected {corrected}, particle {i}");
            if depth.is_zero() {
                let rates = [dh, dqx, dqy];
                assert!(
                    rates.iter().all(|r| r.is_zero()),
                    "{label} (dry): {rates:?}"
                );
            } else {
                let r = (dqx.square() + dqy.square()).sqrt() * &scale;
                assert!(r <= tol, "{label}: |dq/dt| δ/g = {r}");
                let r = dh.abs() * op.cfl_length() / g.sqrt();
                assert!(r <= tol, "{label}: |dh/dt| δ/√g = {r}");
            }
        }
    }
}

#[test]
fn dry_lake_at_rest_f64() {
    dry_lake_at_rest::<f64, _>(16, SphHr::new);
}

#[cfg(feature = "mpfr")]
#[test]
fn dry_lake_at_rest_quad() {
    dry_lake_at_rest::<Quad, _>(10, SphHr::new);
}

/// `sph-hr2`: its slopes vanish at rest (H^f = H, h^f = 0 where dry; see `plane/slopes.rs`),
/// so the same bounds hold.
#[test]
fn dry_lake_at_rest_second_order_f64() {
    dry_lake_at_rest::<f64, _>(16, SphHr2::new);
}

#[cfg(feature = "mpfr")]
#[test]
fn dry_lake_at_rest_second_order_quad() {
    dry_lake_at_rest::<Quad, _>(10, SphHr2::new);
}

/// One Euler step of a random moving state with random dry patches on a random cloud in a
/// box with walls (mirror ghosts): mass is conserved (|Σ_i ω_i dh_i/dt| ≤ 16 ε Σ_i |ω_i dh_i/dt|, the sum cancelling
/// terms of that size), every rate is finite, and with Δt = ½ δ/λ (CFL ½, the condition of
/// the positivity proof in [`SphHr`]) every depth stays ≥ 0 and a particle that was dry
/// and whose neighbours are all dry stays exactly dry.
pub(super) fn dry_step<T: Real, S: PairScheme<T, Plane>>(
    s: &Setup<T>,
    scheme: fn(FluxKind) -> S,
    (level, seed): (f64, u64),
    cfl: &T,
) -> Result<(), TestCaseError> {
    let op = s.op(scheme(s.flux));
    let cloud = op.cloud();
    let real = cloud.real_len();
    let mut random = crate::jitter::SplitMix64(seed);
    let mut h = depths_at_level(&s.z, &T::from_f64_rounded(level));
    // Random wet depths above the level, and a thin layer (1 cm) over the dry ground left of
    // x = ½; the rest stays dry.
    let half = T::from_ratio(1, 2);
    for (i, depth) in h.iter_mut().enumerate().take(real) {
        if depth.gt_zero() {
            *depth += T::from_ratio(1, 20) * (random.symmetric::<T>() + T::one());
        } else if cloud.positions()[i].x < half {
            *depth = T::from_ratio(1, 100);
        }
    }
    // A flow that spreads from a random point at up to 2 m/s, supercritical on the thin
    // layer: the divergent flow that empties a particle fastest, so that CFL > ½ would break
    // positivity (it does at CFL 2).
    let centre = [random.symmetric::<T>(), random.symmetric::<T>()]
        .map(|r| (r + T::one()) * T::from_ratio(1, 2));
    let positions = cloud.positions();
    let mut velocity = |i: usize, axis: usize| {
        let p = &positions[i];
        let d = [p.x.clone() - &centre[0], p.y.clone() - &centre[1]];
        let r = (d[0].square() + d[1].square()).sqrt().max(T::epsilon());
        d[axis].clone() * T::from_int(2) / r + random.symmetric::<T>() * T::from_ratio(1, 2)
    };
    let mut qx: Vec<T> = (0..h.len())
        .map(|i| h[i].clone() * velocity(i, 0))
        .collect();
    let mut qy: Vec<T> = (0..h.len())
        .map(|i| h[i].clone() * velocity(i, 1))
        .collect();
    // The wall ghosts mirror their source: same depth, the normal velocity negated.
    for (k, image) in cloud.images().iter().enumerate() {
        let (ghost, source) = (real + k, image.source);
        h[ghost] = h[source].clone();
        for (q, reflect) in [(&mut qx, image.reflect[0]), (&mut qy, image.reflect[1])] {
            q[ghost] = if reflect {
                -q[source].clone()
            } else {
                q[source].clone()
            };
        }
    }
    let mut eval = op.workspace();
    op.evaluate(&h, [&qx, &qy], &s.z, &mut eval);
    let w = cloud.volumes();
    let mut total = T::zero();
    let mut magnitude = T::zero();
    for (i, w) in w.iter().enumerate().take(real) {
        for rate in [&eval.dh()[i], &eval.dq(0)[i], &eval.dq(1)[i]] {
            prop_assert!(rate.is_finite(), "particle {i}: rate {rate}");
        }
        let m = eval.dh()[i].clone() * w;
        magnitude += &m.abs();
        total += &m;
    }
    let tol = magnitude * T::epsilon() * T::from_int(16);
    prop_assert!(total.abs() <= tol, "mass: {total} (tolerance {tol})");
    let speed = eval.max_speed().clone();
    if speed.is_zero() {
        return Ok(());
    }
    let dt = op.cfl_length().clone() * cfl / speed;
    let pairs = op.pairs();
    for i in 0..real {
        let next = h[i].clone() + dt.clone() * &eval.dh()[i];
        prop_assert!(next.ge_zero(), "particle {i}: h = {} → {next}", h[i]);
        let isolated = pairs
            .iter()
            .filter(|p| p.left == i || p.right == i)
            .all(|p| h[p.left].is_zero() && h[p.right].is_zero());
        if isolated {
            prop_assert!(next.is_zero(), "particle {i} in a dry patch: {next}");
        }
    }
    Ok(())
}

/// A random case of [`dry_steps`]: jitter, corrected weights, level, (seed, rough bottom),
/// flux.
type DryCase = (f64, bool, f64, (u64, bool), usize);

/// [`dry_step`] on `cases` random cases of n × n clouds at the CFL number `cfl`; the
/// runner's outcome.
fn dry_steps<T: Real, S: PairScheme<T, Plane>>(
    scheme: fn(FluxKind) -> S,
    cases: u32,
    n: usize,
    cfl: T,
) -> Result<(), proptest::test_runner::TestError<DryCase>> {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
    let mut runner = TestRunner::new_with_rng(config, rng);
    // Walls rather than periodic sides: the corrected weights' Newton solve stalls near 1e-12
    // on a doubly periodic cloud, whose row sums are not independent (they sum to zero).
    let walls = [AxisBoundary::Walls; 2];
    let strategy = (
        0.0..0.3f64,
        any::<bool>(),
        0.0..0.3f64,
        any::<(u64, bool)>(),
        0..3usize,
    );
    runner.run(
        &strategy,
        |(jitter, corrected, level, (seed, rough), flux)| {
            let flux = [FluxKind::Hll, FluxKind::Rusanov, FluxKind::Godunov][flux];
            let mut s = setup::<T>(n, jitter, (13, 10), walls, corrected, flux);
            if !rough {
                // The smooth part of the bottom alone: a hump and a ramp (ghosts: their
                // source's, as in `setup`).
                let real = s.cloud.real_len();
                s.z = s.cloud.positions()[..real]
                    .iter()
                    .map(|p| {
                        let (dx, dy) = (
                            p.x.clone() - T::from_ratio(1, 2),
                            p.y.clone() - T::from_ratio(2, 5),
                        );
                        let hump = (-(dx.square() + dy.square()) * T::from_int(20)).exp();
                        hump * T::from_ratio(1, 5) + p.x.clone() * T::from_ratio(1, 10)
                    })
                    .collect();
                let ghosts: Vec<T> = s
                    .cloud
                    .images()
                    .iter()
                    .map(|g| s.z[g.source].clone())
                    .collect();
                s.z.extend(ghosts);
            }
            dry_step(&s, scheme, (level, seed), &cfl)
        },
    )
}

#[test]
fn dry_steps_conserve_mass_and_stay_nonnegative_f64() {
    dry_steps::<f64, _>(SphHr::new, 48, 12, 0.5).unwrap();
}

#[cfg(feature = "mpfr")]
#[test]
fn dry_steps_conserve_mass_and_stay_nonnegative_quad() {
    dry_steps::<Quad, _>(SphHr::new, 6, 10, Quad::from_ratio(1, 2)).unwrap();
}

/// `sph-hr2` at CFL ½ of its own CFL length δ₂ (the condition of its positivity proof).
#[test]
fn dry_steps_second_order_conserve_mass_and_stay_nonnegative_f64() {
    dry_steps::<f64, _>(SphHr2::new, 48, 12, 0.5).unwrap();
}

#[cfg(feature = "mpfr")]
#[test]
fn dry_steps_second_order_conserve_mass_and_stay_nonnegative_quad() {
    dry_steps::<Quad, _>(SphHr2::new, 6, 10, Quad::from_ratio(1, 2)).unwrap();
}

/// The CFL bound matters: the same cases at CFL 2 (4 × the bound of the positivity proof)
/// drive a depth negative, so the tests above can fail; for `sph-hr2` at CFL 3 (its δ₂
/// carries the bound of the slopes' worst case, so the cases need a larger factor).
#[test]
fn dry_steps_above_the_bound_go_negative() {
    for result in [
        dry_steps::<f64, _>(SphHr::new, 48, 12, 2.0),
        dry_steps::<f64, _>(SphHr2::new, 48, 12, 3.0),
    ] {
        let failure = result.expect_err("CFL 2 kept every depth ≥ 0");
        assert!(failure.to_string().contains("h = "), "{failure}");
    }
}

/// 1 and 2 threads give the same bits for `sph-hr` and `sph-hr2` with dry patches.
#[test]
fn dry_threads_give_the_same_bits() {
    dry_threads::<_>(SphHr::new);
    dry_threads::<_>(SphHr2::new);
}

fn dry_threads<S: PairScheme<f64, Plane>>(scheme: fn(FluxKind) -> S) {
    let walls = [AxisBoundary::Walls; 2];
    let s = setup::<f64>(40, 0.3, (13, 10), walls, true, FluxKind::Hll);
    assert!(s.pairs.len() >= 4096, "the parallel path must run");
    let op = s.op(scheme(s.flux));
    let n = s.cloud.len();
    let h: Vec<f64> = (0..n)
        .map(|i| (0.15 - s.z[i] + 0.01 * (i % 7) as f64).max(0.0))
        .collect();
    let qx: Vec<f64> = (0..n)
        .map(|i| h[i] * 0.3 * ((i % 5) as f64 - 2.0))
        .collect();
    let qy: Vec<f64> = (0..n)
        .map(|i| h[i] * 0.3 * ((i % 3) as f64 - 1.0))
        .collect();
    let state = (&h[..], &qx[..], &qy[..], &s.z[..]);
    assert_eq!(run(&op, 1, state), run(&op, 2, state));
}
