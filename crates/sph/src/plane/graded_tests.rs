//! Graded clouds: per-particle smoothing lengths through the one pair loop, and the clouds
//! a [`GradingRule`] lays. In f64 and at 113 bits.

use super::tests::rough_bottom;
use super::*;
use crate::{Rates, SpatialOperator, SphHr, SphHr2, SphHu};
use nalgebra::Vector2;
use wbsph_kernels::{CubicSpline, PlanarKernel};
#[cfg(feature = "mpfr")]
#[cfg(feature = "mpfr")]
use wbsph_real::Quad;
use wbsph_real::Real;
use wbsph_riemann::FluxKind;

fn square<T: Real>(side: i64, boundaries: [AxisBoundary; 2]) -> Rectangle<T> {
    Rectangle::new(
        [T::zero(), T::zero()],
        [T::from_int(side), T::from_int(side)],
        boundaries,
    )
    .unwrap()
}

/// Equal lengths ℓ_i = ℓ give the uniform cloud's ghosts and pairs bit for bit (so a graded
/// run of equal lengths is today's run), on a jittered lattice for every kind of side.
fn equal_lengths_give_the_uniform_pairs<T: Real>() {
    let kinds = [
        [AxisBoundary::Walls; 2],
        [AxisBoundary::Periodic, AxisBoundary::Walls],
        [AxisBoundary::Open, AxisBoundary::Periodic],
        [AxisBoundary::Periodic; 2],
    ];
    let kernel = PlanarKernel::<T, _>::new(CubicSpline);
    for boundaries in kinds {
        let domain = square::<T>(1, boundaries);
        let jitter = T::from_ratio(3, 10);
        let particles =
            PlanarParticles::lattice(&domain, 13, 13, Lattice::Square, &jitter, 5).unwrap();
        let ell = T::from_ratio(13, 130);
        let uniform = PlanarCloud::new(&particles, &domain, &kernel.reach(&ell)).unwrap();
        let pairs = build_planar_pairs(&uniform, &kernel, &ell).unwrap();
        let lengths = vec![ell.clone(); particles.len()];
        let graded_particles = particles.clone().with_smoothing_lengths(lengths).unwrap();
        let support = T::from_int(2);
        let graded = PlanarCloud::graded(&graded_particles, &domain, &support).unwrap();
        assert_eq!(graded.positions(), uniform.positions(), "{boundaries:?}");
        assert_eq!(graded.images(), uniform.images(), "{boundaries:?}");
        let graded_pairs = build_graded_planar_pairs(&graded, &kernel).unwrap();
        assert_eq!(graded_pairs.len(), pairs.len(), "{boundaries:?}");
        assert!(graded_pairs == pairs, "{boundaries:?}: the pairs differ");
    }
}

#[test]
fn equal_lengths_give_the_uniform_pairs_f64() {
    equal_lengths_give_the_uniform_pairs::<f64>();
}

#[cfg(feature = "mpfr")]
#[test]
fn equal_lengths_give_the_uniform_pairs_quad() {
    equal_lengths_give_the_uniform_pairs::<Quad>();
}

/// A rule fine (1/8 of the coarsest) in a disc and along a band.
fn rule() -> GradingRule {
    GradingRule::new(
        0.8,
        vec![
            RefinementRegion {
                region: Refinement::Disc {
                    centre: [3.0, 6.5],
                    radius: 1.0,
                },
                spacing: 0.1,
            },
            RefinementRegion {
                region: Refinement::Rectangle {
                    lower: [6.0, 0.0],
                    upper: [10.0, 1.0],
                },
                spacing: 0.2,
            },
        ],
    )
}

/// The graded builder finds exactly the pairs that a search of every pair finds: real
/// (L < R) or a real L and a ghost R, r_LR < κ (ℓ_L + ℓ_R)/2, minimum images across periodic
/// sides; and each with the weight ω_L ω_R |∂W₂/∂r (r, ℓ_LR)|.
#[test]
fn graded_pairs_are_every_pair_within_its_support() {
    let kernel = PlanarKernel::<f64, _>::new(CubicSpline);
    for boundaries in [
        [AxisBoundary::Walls; 2],
        [AxisBoundary::Periodic, AxisBoundary::Open],
    ] {
        let domain = square::<f64>(10, boundaries);
        let cloud = rule().generate(&domain, &|_| 0.0, 100_000).unwrap();
        let particles = cloud.particles(&domain, &1.3).unwrap();
        let cloud = PlanarCloud::graded(&particles, &domain, &2.0).unwrap();
        let pairs = build_graded_planar_pairs(&cloud, &kernel).unwrap();
        let lengths = cloud.smoothing_lengths().unwrap();
        let (p, w) = (cloud.positions(), cloud.volumes());
        let periods = cloud.periods();
        let mut expected = Vec::new();
        for l in 0..cloud.real_len() {
            for r in l + 1..cloud.len() {
                let mut d = [p[r].x - p[l].x, p[r].y - p[l].y];
                for a in 0..2 {
                    if let Some(period) = periods[a] {
                        d[a] -= period * (d[a] / period).round();
                    }
                }
                let distance = d[0].hypot(d[1]);
                let ell = (lengths[l] + lengths[r]) / 2.0;
                if distance < 2.0 * ell {
                    let weight = w[l] * w[r] * kernel.radial_derivative(&distance, &ell).abs();
                    expected.push((l, r, weight));
                }
            }
        }
        let found: Vec<(usize, usize, f64)> =
            pairs.iter().map(|q| (q.left, q.right, q.weight)).collect();
        assert_eq!(found.len(), expected.len(), "{boundaries:?}");
        let largest = expected.iter().fold(0.0f64, |m, e| m.max(e.2));
        for (f, e) in found.iter().zip(&expected) {
            assert_eq!((f.0, f.1), (e.0, e.1), "{boundaries:?}");
            // The same formula; the distance from another rounding of the offset.
            // (relative to the largest weight: near the support's edge W' vanishes, and an
            // ulp of r there is a large part of it).
            assert!(
                (f.2 - e.2).abs() <= 1e-12 * largest,
                "{boundaries:?}: {f:?} {e:?}"
            );
        }
    }
}

/// The laid cloud has the density the rule asks for: the spacing ratio between nearest
/// neighbours (closer than 1.3 spacings: 5.3 a particle, the first ring) stays within the
/// rule's ratio 1.25, the finest and coarsest spacings are the rule's 1 : 8 within the area
/// scale, the Voronoi volumes tile the square and follow the spacings.
#[test]
fn graded_clouds_keep_their_ratio() {
    let domain = square::<f64>(10, [AxisBoundary::Walls; 2]);
    let rule = rule();
    let cloud = rule.generate(&domain, &|_| 0.0, 100_000).unwrap();
    let particles = cloud.particles(&domain, &1.3).unwrap();
    let total: f64 = particles.volumes().iter().sum();
    assert!((total - 100.0).abs() < 1e-9, "volumes sum to {total}");
    let s = &cloud.spacings;
    let (low, high) = (
        s.iter().copied().fold(f64::INFINITY, f64::min),
        s.iter().copied().fold(0.0, f64::max),
    );
    assert!(
        high / low > 7.0 && high / low < 9.0,
        "finest {low}, coarsest {high}"
    );
    let mut worst: f64 = 1.0;
    let p = &cloud.positions;
    for i in 0..p.len() {
        for j in 0..p.len() {
            let d = (p[j][0] - p[i][0]).hypot(p[j][1] - p[i][1]);
            if i != j && d < 1.3 * s[i].min(s[j]) {
                worst = worst.max(s[j] / s[i]);
            }
        }
    }
    eprintln!("nearest neighbours' spacing ratio at most {worst}");
    assert!(
        worst <= rule.ratio,
        "nearest neighbours' spacing ratio {worst}"
    );
    // The volumes follow the spacings: each ω_i within a factor 2 of s_i² (the relaxation's
    // cells are not square).
    for (w, s) in particles.volumes().iter().zip(s) {
        assert!(
            *w > 0.5 * s * s && *w < 2.0 * s * s,
            "ω = {w}, s² = {}",
            s * s
        );
    }
}

/// The lake at rest with islands (`lake-islands-2d`'s bottom, the level 1 m) on a cloud
/// refined 1 : 8 along its shores, with corrected weights (of the kernel's, or of the
/// normalized ones: `consistent`): one evaluation at rest keeps dry
/// particles exactly (dh/dt = dq/dt = 0 bit for bit) and wet ones to round-off:
/// |dq/dt| δ_i / g ≤ 64 ε and |dh/dt| δ_i / √g ≤ 64 ε with δ_i = ω_i / Σ_j c_ij the
/// particle's own CFL length (its terms' scale, known from the weights before the
/// evaluation), as on the lattices ([`super::dry_tests`]).
fn graded_lake_at_rest<T: Real, S: PairScheme<T, Plane>>(scheme: S, consistent: bool) {
    let domain64 = square::<f64>(10, [AxisBoundary::Walls; 2]);
    let bottom64 = |p: [f64; 2]| islands::<f64>(&Vector2::new(p[0], p[1]));
    let rule = GradingRule::new(
        0.8,
        vec![RefinementRegion {
            region: Refinement::Shore {
                level: 1.0,
                depth: 0.3,
                height: 0.3,
            },
            spacing: 0.1,
        }],
    );
    let laid = rule.generate(&domain64, &bottom64, 100_000).unwrap();
    let domain = square::<T>(10, [AxisBoundary::Walls; 2]);
    let particles = laid.particles(&domain, &T::from_ratio(13, 10)).unwrap();
    let cloud = PlanarCloud::graded(&particles, &domain, &T::from_int(2)).unwrap();
    let kernel = PlanarKernel::<T, _>::new(CubicSpline);
    let mut pairs = build_graded_planar_pairs(&cloud, &kernel).unwrap();
    if consistent {
        normalize_planar_moments(&cloud, &mut pairs);
    }
    correct_planar_weights(&cloud, &mut pairs).unwrap();
    let g = T::from_ratio(981, 100);
    let op = PairOperator::with_pairs(cloud, pairs, scheme, g.clone()).unwrap();
    let cloud = op.cloud();
    let real = cloud.real_len();
    let z: Vec<T> = (0..cloud.len())
        .map(|i| {
            let k = if i < real {
                i
            } else {
                cloud.images()[i - real].source
            };
            islands(&cloud.positions()[k])
        })
        .collect();
    let h: Vec<T> = z.iter().map(|z| (T::one() - z).max(T::zero())).collect();
    let mut sums = vec![T::zero(); real];
    for p in op.pairs() {
        sums[p.left] += &p.weight;
        if p.right < real {
            sums[p.right] += &p.weight;
        }
    }
    let zero = vec![T::zero(); cloud.len()];
    let mut eval = op.workspace();
    op.evaluate(&h, [&zero, &zero], &z, &mut eval);
    let tol = T::epsilon() * T::from_int(64);
    let dry = (0..real).filter(|&i| h[i].is_zero()).count();
    assert!(dry > 0 && dry < real / 2, "{dry} of {real} dry");
    for i in 0..real {
        let (dh, dqx, dqy) = (&eval.dh()[i], &eval.dq(0)[i], &eval.dq(1)[i]);
        if h[i].is_zero() {
            assert!(dh.is_zero() && dqx.is_zero() && dqy.is_zero(), "dry {i}");
        } else {
            let delta = cloud.volumes()[i].clone() / &sums[i];
            let r = (dqx.square() + dqy.square()).sqrt() * &delta / &g;
            assert!(r <= tol, "particle {i}: |dq/dt| δ/g = {r}");
            let r = dh.abs() * &delta / g.sqrt();
            assert!(r <= tol, "particle {i}: |dh/dt| δ/√g = {r}");
        }
    }
}

/// `lake-islands-2d`'s bottom: three Gaussian bumps, two rising out of the level 1.
fn islands<T: Real>(p: &Vector2<T>) -> T {
    let bump = |height: (i64, i64), cx: (i64, i64), cy: (i64, i64), width: (i64, i64)| {
        let dx = p.x.clone() - T::from_ratio(cx.0, cx.1);
        let dy = p.y.clone() - T::from_ratio(cy.0, cy.1);
        T::from_ratio(height.0, height.1)
            * (-(dx.square() + dy.square()) / T::from_ratio(width.0, width.1)).exp()
    };
    bump((3, 2), (3, 1), (13, 2), (2, 1))
        + bump((5, 4), (7, 1), (3, 1), (3, 2))
        + bump((3, 5), (13, 2), (15, 2), (1, 1))
}

#[test]
fn graded_lake_at_rest_f64() {
    for consistent in [false, true] {
        graded_lake_at_rest::<f64, _>(SphHr::new(FluxKind::Hll), consistent);
        graded_lake_at_rest::<f64, _>(SphHr2::new(FluxKind::Hll), consistent);
    }
}

#[cfg(feature = "mpfr")]
#[test]
fn graded_lake_at_rest_quad() {
    graded_lake_at_rest::<Quad, _>(SphHr::new(FluxKind::Hll), false);
    graded_lake_at_rest::<Quad, _>(SphHr::new(FluxKind::Hll), true);
}

/// The rough bottom of the other tests on a graded cloud (fine in a disc), wet everywhere,
/// `sph-hu` with corrected weights: the same bound.
#[test]
fn graded_rough_lake_at_rest_sph_hu() {
    let domain = square::<f64>(10, [AxisBoundary::Walls; 2]);
    let laid = rule().generate(&domain, &|_| 0.0, 100_000).unwrap();
    let particles = laid.particles(&domain, &1.3).unwrap();
    let cloud = PlanarCloud::graded(&particles, &domain, &2.0).unwrap();
    let kernel = PlanarKernel::<f64, _>::new(CubicSpline);
    let mut pairs = build_graded_planar_pairs(&cloud, &kernel).unwrap();
    correct_planar_weights(&cloud, &mut pairs).unwrap();
    let op: PlaneOperator<f64, _> =
        PairOperator::with_pairs(cloud, pairs, SphHu::new(FluxKind::Rusanov), 9.81).unwrap();
    let cloud = op.cloud();
    let real = cloud.real_len();
    let scaled: Vec<Vector2<f64>> = cloud.positions().iter().map(|p| p / 10.0).collect();
    let z_real = rough_bottom(&scaled[..real]);
    let mut z = z_real.clone();
    z.extend(cloud.images().iter().map(|g| z_real[g.source]));
    let h: Vec<f64> = z.iter().map(|z| 1.0 - z).collect();
    let zero = vec![0.0; cloud.len()];
    let mut eval = op.workspace();
    op.evaluate(&h, [&zero, &zero], &z, &mut eval);
    let mut sums = vec![0.0; real];
    for p in op.pairs() {
        sums[p.left] += p.weight;
        if p.right < real {
            sums[p.right] += p.weight;
        }
    }
    for (i, sum) in sums.iter().enumerate().take(real) {
        let delta = cloud.volumes()[i] / sum;
        let r = eval.dq(0)[i].hypot(eval.dq(1)[i]) * delta / 9.81;
        assert!(r <= 64.0 * f64::EPSILON, "particle {i}: {r}");
    }
}

/// A graded unit square with walls: 0.08 in the open, 0.01 (1 : 8) in a disc, the rough
/// bottom of the lattice tests, for `dry_step`.
fn graded_setup(corrected: bool) -> super::tests::Setup<f64> {
    let domain = square::<f64>(1, [AxisBoundary::Walls; 2]);
    let rule = GradingRule::new(
        0.08,
        vec![RefinementRegion {
            region: Refinement::Disc {
                centre: [0.35, 0.6],
                radius: 0.12,
            },
            spacing: 0.01,
        }],
    );
    let laid = rule.generate(&domain, &|_| 0.0, 100_000).unwrap();
    let particles = laid.particles(&domain, &1.3).unwrap();
    let cloud = PlanarCloud::graded(&particles, &domain, &2.0).unwrap();
    let kernel = PlanarKernel::<f64, _>::new(CubicSpline);
    let mut pairs = build_graded_planar_pairs(&cloud, &kernel).unwrap();
    if corrected {
        correct_planar_weights(&cloud, &mut pairs).unwrap();
    }
    let z_real = rough_bottom(particles.positions());
    let mut z = z_real.clone();
    z.extend(cloud.images().iter().map(|g| z_real[g.source]));
    super::tests::Setup {
        cloud,
        pairs,
        flux: FluxKind::Hll,
        z,
    }
}

/// Positivity on a graded cloud: the proof's δ = min_i ω_i / Σ_j c_ij takes each pair's
/// weight at its own length ℓ_ij, so CFL ½ keeps every depth ≥ 0 after an Euler step of a
/// random moving state with dry patches, and conserves mass (the lattices' `dry_step`), for
/// `sph-hr` and `sph-hr2`, kernel and corrected weights, over random seeds and levels; at
/// CFL 3 some case goes negative (the bound is what holds it).
#[test]
fn graded_dry_steps_stay_nonnegative() {
    let mut broke = false;
    for corrected in [false, true] {
        let s = graded_setup(corrected);
        for seed in 0..6u64 {
            for level in [0.05, 0.12, 0.2] {
                let hr = super::dry_tests::dry_step(&s, SphHr::new, (level, seed), &0.5);
                let hr2 = super::dry_tests::dry_step(&s, SphHr2::new, (level, seed), &0.5);
                assert!(
                    hr.is_ok() && hr2.is_ok(),
                    "seed {seed}, level {level}: {hr:?} {hr2:?}"
                );
                broke |= super::dry_tests::dry_step(&s, SphHr::new, (level, seed), &3.0).is_err();
            }
        }
    }
    assert!(broke, "CFL 3 kept every depth ≥ 0 in every case");
}

/// m_i = (1/(2ω_i)) Σ_j c_ij r_ij at every real particle: the mean eigenvalue of the first
/// moment (1 for a consistent gradient).
fn mean_moments(cloud: &PlanarCloud<f64>, pairs: &[PlanarPair<f64>]) -> Vec<f64> {
    let real = cloud.real_len();
    let mut m = vec![0.0; real];
    for p in pairs {
        m[p.left] += p.weight * p.distance;
        if p.right < real {
            m[p.right] += p.weight * p.distance;
        }
    }
    (0..real)
        .map(|i| m[i] / (2.0 * cloud.volumes()[i]))
        .collect()
}

/// Consistent weights (the corrected weights of the normalized ones) on a graded cloud:
/// zero vector row sums as the corrected ones (relative residual at round-off), and mean
/// first moments closer to 1: measured on this 1 : 8 cloud max |m_i − 1| 0.061 (corrected)
/// against 0.035 (consistent), the mean 0.032 against 0.0060; asserted: the largest
/// within 0.7 and the mean within 0.3 of the corrected weights'.
#[test]
fn consistent_weights_keep_the_moment_near_one() {
    let s = graded_setup(false);
    let mut corrected = s.pairs.clone();
    let report = correct_planar_weights(&s.cloud, &mut corrected).unwrap();
    let mut consistent = s.pairs.clone();
    normalize_planar_moments(&s.cloud, &mut consistent);
    let report_c = correct_planar_weights(&s.cloud, &mut consistent).unwrap();
    assert!(report.row_residual <= 1e-13 && report_c.row_residual <= 1e-13);
    let worst = |pairs: &[PlanarPair<f64>]| {
        mean_moments(&s.cloud, pairs)
            .iter()
            .map(|m| (m - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let mean = |pairs: &[PlanarPair<f64>]| {
        let m = mean_moments(&s.cloud, pairs);
        m.iter().map(|m| (m - 1.0).abs()).sum::<f64>() / m.len() as f64
    };
    let (a, b) = (worst(&corrected), worst(&consistent));
    let (ma, mb) = (mean(&corrected), mean(&consistent));
    eprintln!("|m - 1|: corrected max {a} mean {ma}, consistent max {b} mean {mb}");
    assert!(b <= 0.7 * a, "largest: corrected {a}, consistent {b}");
    assert!(mb <= 0.3 * ma, "mean: corrected {ma}, consistent {mb}");
}
