//! Operator checks: finite-volume equivalence, lake at rest on arbitrary particles (with the
//! residual NOTES.md §2 predicts where (9) degenerates), conservation. Generic bodies, run
//! for every kernel and flux in f64 and at 113 bits.

use crate::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use wbsph_kernels::{CubicSpline, Kernel, KernelKind, WendlandC4};
use wbsph_real::Real;
use wbsph_riemann::{FluxKind, HllDavis, NumericalFlux, State};

/// A proptest runner with a fixed seed, so CI runs the same cases every time.
fn runner(cases: u32) -> TestRunner {
    let config = Config::with_cases(cases);
    let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
}

fn to_t<T: Real>(v: &[f64]) -> Vec<T> {
    v.iter().map(|x| T::from_f64_rounded(*x)).collect()
}

/// A random particle set: n particles on [0, 1] jittered by up to ±30 % of the spacing, and
/// volumes Δx (1 ± 30 %). All values are f64, exactly representable at ≥ 53 bits.
fn particle_set() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (6usize..14).prop_flat_map(|n| {
        let dx = 1.0 / n as f64;
        (
            prop::collection::vec(-0.3f64..0.3, n),
            prop::collection::vec(-0.3f64..0.3, n),
        )
            .prop_map(move |(jitter, vol)| {
                let x = (0..n).map(|i| (i as f64 + 0.5 + jitter[i]) * dx).collect();
                let w = vol.iter().map(|v| dx * (1.0 + v)).collect();
                (x, w)
            })
    })
}

/// Dyadic numbers k·2⁻²⁰: h = H − Z and H = h + Z are then exact, so a lake at rest has
/// exactly equal free surfaces and every pair's mass flux is exactly 0 (ties go left).
fn dyadic(k: u32) -> f64 {
    k as f64 / (1u32 << 20) as f64
}

fn with_every_kernel_and_flux(body: &dyn Fn(KernelKind, FluxKind)) {
    for kernel in KernelKind::ALL {
        for flux in FluxKind::ALL {
            body(kernel, flux);
        }
    }
}

/// One evaluation of a lake at rest on an arbitrary particle set without ghosts:
/// - dh_i = 0 exactly (every mass flux is exactly 0);
/// - where the denominator of (9) is non-zero (every particle with a left neighbour, since
///   ties go left), |dq_i| ≤ 8 ε M_i, M_i = [`HybridSph::roundoff_scale`]'s momentum, the
///   sum of the magnitudes of the cancelling terms (measured: the largest ratio over these
///   draws lies between 1 and 2 ε M_i);
/// - at the first particle the denominator is exactly 0, and NOTES.md §2 predicts
///   dq_0 = −g H² X_0² S_0 with S_0 = Σ_j ω_j W'_0j.
fn lake_at_rest<T: Real, K: Kernel, F: NumericalFlux>(
    kernel: K,
    flux: F,
    (x, w): &(Vec<f64>, Vec<f64>),
    bottom: &[u32],
    level: u32,
    ratio: f64,
) {
    let n = x.len();
    let particles = Particles::new(to_t::<T>(x), to_t::<T>(w)).unwrap();
    let ell = T::from_f64_rounded(ratio / n as f64);
    let g = T::from_ratio(981, 100);
    let op = match HybridSph::new(
        Cloud::without_ghosts(&particles),
        &kernel,
        &ell,
        Sph::new(flux),
        g.clone(),
    ) {
        Ok(op) => op,
        Err(OperatorError::Isolated { .. }) => return, // a jitter gap wider than κℓ
        Err(e) => panic!("{e}"),
    };
    let level = T::from_f64_rounded(dyadic(level));
    let z: Vec<T> = bottom[..n]
        .iter()
        .map(|k| T::from_f64_rounded(dyadic(*k)))
        .collect();
    let h: Vec<T> = z.iter().map(|z| level.clone() - z).collect();
    let q = vec![T::zero(); n];
    let mut eval = op.evaluation_recording();
    op.evaluate(&h, [&q], &z, &mut eval);
    let magnitude = op.roundoff_scale(&h, &q, &z, &eval).momentum;
    for i in 0..n {
        assert!(
            eval.dh()[i] == T::zero(),
            "{kernel:?} {flux:?}: dh[{i}] = {}",
            eval.dh()[i]
        );
    }
    for (i, scale) in magnitude.iter().enumerate().skip(1) {
        let tol = scale.clone() * T::operation_error() * T::from_int(16);
        assert!(
            eval.dq()[i].abs() <= tol,
            "{kernel:?} {flux:?} i={i}: dq = {}, tol {tol}",
            eval.dq()[i]
        );
    }
    let s0 = (1..n).fold(T::zero(), |s, j| {
        s + particles.volumes()[j].clone()
            * kernel.gradient(
                &(particles.positions()[0].clone() - &particles.positions()[j]),
                &ell,
            )
    });
    let x0 = h[0].clone() / &level;
    let predicted = -(g * &level * &level * &x0 * &x0 * s0);
    let tol = (magnitude[0].clone() + predicted.abs()) * T::operation_error() * T::from_int(128);
    assert!(
        (eval.dq()[0].clone() - &predicted).abs() <= tol,
        "{kernel:?} {flux:?}: dq0 = {}, predicted {predicted}",
        eval.dq()[0]
    );
}

/// Σ ω_i dh_i = 0 for any state on a closed cloud (no ghosts): pair terms are antisymmetric.
/// And on a flat bottom Z = c > 0, Σ ω_i dq_i = 0 too (H_ij(1 − X_ij) = H̄_i(1 − X̃_i) = c).
fn conservation<T: Real, K: Kernel, F: NumericalFlux>(
    kernel: K,
    flux: F,
    (x, w): &(Vec<f64>, Vec<f64>),
    depth: &[f64],
    velocity: &[f64],
    bottom: &[u32],
    flat: bool,
) {
    let n = x.len();
    let particles = Particles::new(to_t::<T>(x), to_t::<T>(w)).unwrap();
    let ell = T::from_f64_rounded(1.3 / n as f64);
    let g = T::from_ratio(981, 100);
    let cloud = Cloud::without_ghosts(&particles);
    let Ok(op) = HybridSph::new(cloud, &kernel, &ell, Sph::new(flux), g) else {
        return;
    };
    let z: Vec<T> = (0..n)
        .map(|i| T::from_f64_rounded(dyadic(if flat { bottom[0] } else { bottom[i] })))
        .collect();
    let h = to_t::<T>(&depth[..n]);
    let q: Vec<T> = (0..n)
        .map(|i| h[i].clone() * T::from_f64_rounded(velocity[i]))
        .collect();
    let mut eval = op.evaluation_recording();
    op.evaluate(&h, [&q], &z, &mut eval);
    let vol = particles.volumes();
    let mass = (0..n).fold(T::zero(), |s, i| s + eval.dh()[i].clone() * &vol[i]);
    let mass_scale = (0..n).fold(T::zero(), |s, i| s + (eval.dh()[i].clone() * &vol[i]).abs())
        + op.pairs()
            .iter()
            .fold(T::zero(), |s, p| s + p.weight.clone());
    assert!(
        mass.abs() <= mass_scale * T::operation_error() * T::from_int(64),
        "{kernel:?} {flux:?}: Σ ω dh = {mass}"
    );
    if flat {
        let momentum = (0..n).fold(T::zero(), |s, i| s + eval.dq()[i].clone() * &vol[i]);
        let magnitude = op.roundoff_scale(&h, &q, &z, &eval).momentum;
        let scale = (0..n).fold(T::zero(), |s, i| s + magnitude[i].clone() * &vol[i]);
        assert!(
            momentum.abs() <= scale * T::operation_error() * T::from_int(128),
            "{kernel:?} {flux:?}: Σ ω dq = {momentum}"
        );
    }
}

/// (particle set, bottom, level, ℓ/Δx).
type LakeCase = ((Vec<f64>, Vec<f64>), Vec<u32>, u32, f64);

fn cases() -> impl Strategy<Value = LakeCase> {
    // Z in (0, 0.4] distinct per particle (nowhere locally constant), H in [0.45, 1].
    let bottom = prop::collection::vec(1u32..(0.4 * (1u32 << 20) as f64) as u32, 14);
    let level = ((0.45 * (1u32 << 20) as f64) as u32)..(1u32 << 20);
    (
        particle_set(),
        bottom,
        level,
        prop_oneof![Just(1.0), Just(1.3), Just(2.0)],
    )
}

macro_rules! generic_operator_tests {
    ($($module:ident: $t:ty, $cases:expr;)*) => {$(
        mod $module {
            use super::*;
            type T = $t;
            #[test]
            fn lake_at_rest_on_arbitrary_particles() {
                runner($cases).run(&cases(), |(set, bottom, level, ratio)| {
                    with_every_kernel_and_flux(&|kernel, flux| wbsph_riemann::with_flux!(flux, f => lake_at_rest::<T, _, _>(kernel, f, &set, &bottom, level, ratio)));
                    Ok(())
                }).unwrap();
            }
            #[test]
            fn mass_and_flat_bottom_momentum_are_conserved() {
                let states = (particle_set(), prop::collection::vec(0.05f64..2.0, 14), prop::collection::vec(-2.0f64..2.0, 14), prop::collection::vec(1u32..400_000, 14), any::<bool>());
                runner($cases).run(&states, |(set, h, u, z, flat)| {
                    with_every_kernel_and_flux(&|kernel, flux| wbsph_riemann::with_flux!(flux, f => conservation::<T, _, _>(kernel, f, &set, &h, &u, &z, flat)));
                    Ok(())
                }).unwrap();
            }
        }
    )*};
}

generic_operator_tests! {
    for_f64: f64, 24;
    for_dd: wbsph_real::Dd, 12;
}

#[cfg(feature = "mpfr")]
generic_operator_tests! {
    for_quad: wbsph_real::Quad, 4;
}

/// Uniform particles, cubic spline, ℓ = Δx, flat bottom Z = 0: the operator is the
/// first-order finite-volume scheme dU_i/dt = −(F_{i+½} − F_{i−½})/Δx, bit for bit.
#[test]
fn cubic_with_unit_ratio_is_finite_volume() {
    let n = 16;
    let particles = Particles::<f64>::uniform(&0.0, &2.0, n).unwrap();
    let dx = 2.0 / n as f64;
    let op = HybridSph::new(
        Cloud::without_ghosts(&particles),
        &CubicSpline,
        &dx,
        Sph::new(HllDavis),
        9.81,
    )
    .unwrap();
    assert_eq!(op.pairs().len(), n - 1, "nearest neighbours only");
    assert!(op.pairs().iter().all(|p| p.weight == 1.0));
    // 2ω/Σ|a|: Δx inside (two pairs of weight 1), 2Δx at the two ends.
    assert_eq!(*op.cfl_length(), dx);
    let h: Vec<f64> = (0..n).map(|i| 1.0 + 0.3 * (i as f64).sin()).collect();
    let q: Vec<f64> = (0..n).map(|i| 0.2 * (i as f64).cos()).collect();
    let z = vec![0.0; n];
    let mut eval = op.evaluation();
    op.evaluate(&h, [&q], &z, &mut eval);
    let s: Vec<State<f64>> = (0..n)
        .map(|i| State::from_depth_discharge(h[i], q[i]))
        .collect();
    for i in 1..n - 1 {
        let left = HllDavis.flux(&s[i - 1], &s[i], &9.81);
        let right = HllDavis.flux(&s[i], &s[i + 1], &9.81);
        assert_eq!(eval.dh()[i], -((right.mass - left.mass) / dx), "dh[{i}]");
        assert_eq!(
            eval.dq()[i],
            -((right.momentum - left.momentum) / dx),
            "dq[{i}]"
        );
    }
}

#[test]
fn bad_particle_sets_are_errors() {
    let e = Particles::new(vec![0.0, 1.0, 0.5], vec![1.0; 3]).unwrap_err();
    assert!(
        matches!(e, ParticleError::NotIncreasing { index: 1, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("0.5"));
    let e = Particles::new(vec![0.0, 1.0, 1.0], vec![1.0; 3]).unwrap_err();
    assert!(
        matches!(e, ParticleError::NotIncreasing { index: 1, .. }),
        "coincident: {e}"
    );
    let e = Particles::new(vec![0.0, 1.0], vec![1.0, 0.0]).unwrap_err();
    assert!(
        matches!(e, ParticleError::NonPositiveVolume { index: 1, .. }),
        "{e}"
    );
    let e = Particles::new(vec![0.0, f64::NAN], vec![1.0, 1.0]).unwrap_err();
    assert!(e.to_string().contains("position[1] = NaN"), "{e}");
    assert!(matches!(
        Particles::new(vec![0.0], vec![1.0]),
        Err(ParticleError::TooFew { count: 1 })
    ));
    assert!(matches!(
        Particles::new(vec![0.0, 1.0], vec![1.0]),
        Err(ParticleError::LengthMismatch { .. })
    ));
    assert!(Particles::<f64>::uniform(&0.0, &1.0, 1).is_err());
}

#[test]
fn bad_operator_parameters_are_errors() {
    let p = Particles::new(vec![0.0, 0.1, 5.0], vec![0.1; 3]).unwrap();
    let cloud = Cloud::without_ghosts(&p);
    let sph = Sph::new(HllDavis);
    let e = HybridSph::new(cloud.clone(), &CubicSpline, &0.1, sph, 9.81).unwrap_err();
    assert!(matches!(e, OperatorError::Isolated { index: 2, .. }), "{e}");
    let e = HybridSph::new(cloud.clone(), &CubicSpline, &-0.1, sph, 9.81).unwrap_err();
    assert!(e.to_string().contains("-0.1"), "{e}");
    let e = HybridSph::new(cloud.clone(), &CubicSpline, &0.1, sph, f64::NAN).unwrap_err();
    assert!(matches!(e, OperatorError::Gravity(_)), "{e}");
    // Given pairs are checked against the cloud: an error, not an out-of-bounds panic.
    let pairs = vec![
        Pair {
            left: 0,
            right: 1,
            weight: 1.0,
        },
        Pair {
            left: 1,
            right: 3,
            weight: 1.0,
        },
    ];
    let e = HybridSph::with_pairs(cloud, pairs, sph, 9.81).unwrap_err();
    assert_eq!(
        e,
        OperatorError::PairIndex {
            pair: 1,
            index: 3,
            len: 3
        }
    );
    assert!(e.to_string().contains("pair 1 names particle 3"), "{e}");
}

/// A workspace is sized for its operator's blocks: one made for blocks of 100 particles
/// (stores for spans of about 100) is refused by the same operator with blocks of 120
/// (spans of about 120), rather than evaluating a truncated block.
#[test]
#[should_panic(expected = "block size")]
fn an_evaluation_for_other_blocks_is_refused() {
    let particles = Particles::<f64>::uniform(&0.0, &1.0, 300).unwrap();
    let op = HybridSph::new(
        Cloud::without_ghosts(&particles),
        &CubicSpline,
        &(1.0 / 300.0),
        Sph::new(HllDavis),
        9.81,
    )
    .unwrap();
    let mut eval = op.clone().with_block_size(100).evaluation();
    let state = vec![1.0; 300];
    op.with_block_size(120)
        .evaluate(&state, [&vec![0.0; 300]], &vec![0.0; 300], &mut eval);
}

/// Blocks and threads do not change the bits, for every line scheme: evaluating in blocks of
/// 1, 7 or 64 particles (every block boundary a halo of recomputed pairs and nodes), serially
/// or on 1, 2 and 3 threads, gives exactly what one block (one pass over all pairs, in
/// order) gives, in f64, at 113 bits and with a run-time precision. Jittered positions, a
/// wide kernel (ℓ = 1.3Δx, Wendland C4: 2 neighbours a side) and ghosts at both ends, so
/// that halos reach ghosts; `sph-hr2`'s slopes read one particle further.
#[test]
fn blocks_and_threads_do_not_change_the_bits() {
    fn check<T: Real, S: PairScheme<T, Line>>(scheme: S, threads: usize, bits: u32) {
        let n = 300;
        let spacing = |i: f64| T::from_f64_rounded(i / n as f64);
        let x: Vec<T> = (0..n)
            .map(|i| spacing(i as f64 + 0.5 + 0.3 * ((i * 7919 % 13) as f64 / 13.0 - 0.5)))
            .collect();
        let w = vec![T::from_ratio(1, n as i64); n];
        let particles = Particles::new(x, w.clone()).unwrap();
        let ghosts = |offsets: [f64; 3]| -> Vec<(T, T)> {
            offsets
                .iter()
                .map(|&o| (spacing(o), w[0].clone()))
                .collect()
        };
        let left = ghosts([-2.5, -1.5, -0.5]);
        let right = ghosts([n as f64 + 0.5, n as f64 + 1.5, n as f64 + 2.5]);
        let cloud = Cloud::with_ghosts(&particles, left, right).unwrap();
        let ell = T::from_ratio(13, 10 * n as i64);
        let gravity = T::from_ratio(981, 100);
        let one_block = LineOperator::new(cloud.clone(), &WendlandC4, &ell, scheme, gravity)
            .unwrap()
            .serial()
            .with_block_size(usize::MAX);
        let name = one_block.scheme().name();
        let p = cloud.positions();
        let z: Vec<T> = p
            .iter()
            .map(|x| {
                (x.clone() * T::from_int(9)).sin() * T::from_ratio(1, 10) + T::from_ratio(1, 5)
            })
            .collect();
        let h: Vec<T> = p
            .iter()
            .zip(&z)
            .map(|(x, z)| T::one() + (x.clone() * T::from_int(4)).cos() * T::from_ratio(1, 5) - z)
            .collect();
        let q: Vec<T> = p
            .iter()
            .map(|x| (x.clone() * T::from_int(3)).sin())
            .collect();
        let mut reference = one_block.evaluation_recording();
        one_block.evaluate(&h, [&q], &z, &mut reference);
        let reference_record = reference.recorded().expect("recorded");
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .start_handler(move |_| {
                // Not needed by the evaluation (it makes no value on a worker); kept so that
                // a value made there by mistake would have the right precision and fail
                // the comparison by its bits, not by a missing precision.
                #[cfg(feature = "mpfr")]
                wbsph_real::set_thread_precision(bits).unwrap();
                let _ = bits;
            })
            .build()
            .unwrap();
        for size in [1, 7, 64] {
            let blocks = one_block.clone().with_block_size(size);
            for (label, op) in [
                ("serial", blocks.clone()),
                ("parallel", blocks.parallel_above(1)),
            ] {
                // With and without the record (X̄ for sph): the rates must not depend on it.
                // Made in the pool, as a parallel workspace should be: room for its tasks.
                let mut eval = pool.install(|| op.evaluation_recording());
                let mut rates_only = pool.install(|| op.evaluation());
                pool.install(|| op.evaluate(&h, [&q], &z, &mut eval));
                pool.install(|| op.evaluate(&h, [&q], &z, &mut rates_only));
                let record = eval.recorded().expect("recorded");
                assert!(rates_only.recorded().is_none());
                for i in 0..cloud.len() {
                    assert!(
                        reference.dh()[i] == eval.dh()[i]
                            && reference.dq()[i] == eval.dq()[i]
                            && reference_record[i] == record[i]
                            && reference.dh()[i] == rates_only.dh()[i]
                            && reference.dq()[i] == rates_only.dq()[i],
                        "{name}: {label}, blocks of {size}, {threads} threads, particle {i}"
                    );
                }
                assert!(reference.max_speed() == eval.max_speed());
                assert!(reference.max_speed() == rates_only.max_speed());
            }
        }
        // The blocked sweep is the plain loop: every particle adds its pairs in pair order.
        let (dh, dq) = pair_order_rates(&one_block, &h, &q, &z);
        for i in cloud.real() {
            assert!(
                dh[i] == reference.dh()[i] && dq[i] == reference.dq()[i],
                "{name}: the blocked sweep differs from the pair-order loop at particle {i}"
            );
        }
    }
    fn every_scheme<T: Real>(threads: usize, bits: u32) {
        check::<T, _>(Sph::new(HllDavis), threads, bits);
        check::<T, _>(SphHu::new(HllDavis), threads, bits);
        check::<T, _>(
            SphFwb::with(HllDavis, FwbParameters::default()),
            threads,
            bits,
        );
        check::<T, _>(SphHr::new(HllDavis), threads, bits);
        check::<T, _>(SphHr2::new(HllDavis), threads, bits);
    }
    for threads in [1, 2, 3] {
        every_scheme::<f64>(threads, 53);
        #[cfg(feature = "mpfr")]
        every_scheme::<wbsph_real::Quad>(threads, 113);
        #[cfg(feature = "mpfr")]
        wbsph_real::with_precision(200, || every_scheme::<wbsph_real::MpDyn>(threads, 200))
            .unwrap();
    }
}

/// The rates of `op` by the plainest loop there is: every node prepared (and completed) over
/// the whole cloud, every pair's terms added to its two particles in pair order, every real
/// particle finished. What the blocked sweep must reproduce bit for bit.
fn pair_order_rates<T: Real, S: PairScheme<T, Line>>(
    op: &LineOperator<T, S>,
    h: &[T],
    q: &[T],
    z: &[T],
) -> (Vec<T>, Vec<T>) {
    let scheme = op.scheme();
    let c = &op.constants;
    let cloud = op.cloud();
    let n = cloud.len();
    let mut scratch = scheme.scratch();
    let mut nodes = vec![scheme.node(); n];
    for (i, node) in nodes.iter_mut().enumerate() {
        let input = NodeInput {
            depth: &h[i],
            discharge: [&q[i]],
            bottom: &z[i],
            position: &cloud.positions()[i],
        };
        scheme.prepare(c, node, input, &mut scratch);
    }
    scheme.complete(&mut nodes, (true, true));
    let mut sums = vec![<S::Sums as Accumulators<T, Line>>::zeroed(); n];
    let mut terms = scheme.terms();
    for pair in op.pairs() {
        let link = Line::link(pair).unwrap();
        let (l, r) = (pair.left, pair.right);
        scheme.pair(c, &link, (&nodes[l], &nodes[r]), &mut scratch, &mut terms);
        sums[l].add_share(&scheme.share(&terms, true));
        sums[r].add_share(&scheme.share(&terms, false));
    }
    let (mut dh, mut dq) = (vec![T::zero(); n], vec![T::zero(); n]);
    let mut rates = ParticleRates::zero();
    for i in cloud.real() {
        let volume = Volume {
            volume: &cloud.volumes()[i],
            inverse: &op.inverse_volumes[i],
        };
        let particle = Particle {
            node: &nodes[i],
            sums: &sums[i],
            volume,
            record: false,
        };
        scheme.finish(c, particle, &mut scratch, &mut rates);
        dh[i] = rates.dh.clone();
        dq[i] = rates.dq[0].clone();
    }
    (dh, dq)
}
