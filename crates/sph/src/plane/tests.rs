//! Checks of the planar operator, one generic body per property, in f64 and at 113 bits.

use super::*;
use crate::{Rates, SpatialOperator, Sph, SphHu};
use nalgebra::Vector2;
use wbsph_kernels::{CubicSpline, PlanarKernel};
use wbsph_real::Real;
use wbsph_riemann::FluxKind;

fn unit_square<T: Real>(boundaries: [AxisBoundary; 2]) -> Rectangle<T> {
    Rectangle::new([T::zero(), T::zero()], [T::one(), T::one()], boundaries).unwrap()
}

/// A rough bottom: a smooth hump, a step at x = 0.7, and a deterministic per-particle
/// roughness of up to ±0.05 (TWO-D.md's prototype case).
pub(super) fn rough_bottom<T: Real>(positions: &[Vector2<T>]) -> Vec<T> {
    positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let dx = p.x.clone() - T::from_ratio(1, 2);
            let dy = p.y.clone() - T::from_ratio(2, 5);
            let hump = T::from_ratio(1, 5) * (-(dx.square() + dy.square()) * T::from_int(20)).exp();
            let step = if p.x > T::from_ratio(7, 10) {
                T::from_ratio(1, 10)
            } else {
                T::zero()
            };
            let rough = T::from_ratio(((i * 7919) % 101) as i64 - 50, 1000);
            hump + step + rough
        })
        .collect()
}

/// A cloud, its pairs and bottom (every cloud index), and the flux: the operator of either
/// scheme on it.
pub(super) struct Setup<T: Real> {
    pub(super) cloud: PlanarCloud<T>,
    pub(super) pairs: Vec<PlanarPair<T>>,
    pub(super) flux: FluxKind,
    pub(super) z: Vec<T>,
}

pub(super) fn setup<T: Real>(
    n: usize,
    jitter: f64,
    ratio: (i64, i64),
    boundaries: [AxisBoundary; 2],
    corrected: bool,
    flux: FluxKind,
) -> Setup<T> {
    let domain = unit_square::<T>(boundaries);
    let particles = PlanarParticles::lattice(
        &domain,
        n,
        n,
        Lattice::Square,
        &T::from_f64_rounded(jitter),
        7,
    )
    .unwrap();
    let kernel = PlanarKernel::<T, _>::new(CubicSpline);
    let ell = T::from_ratio(ratio.0, ratio.1 * n as i64);
    let cloud = PlanarCloud::new(&particles, &domain, &kernel.reach(&ell)).unwrap();
    let mut pairs = build_planar_pairs(&cloud, &kernel, &ell).unwrap();
    if corrected {
        correct_planar_weights(&cloud, &mut pairs).unwrap();
    }
    let z_real = rough_bottom(particles.positions());
    let mut z = z_real.clone();
    z.extend(cloud.images().iter().map(|g| z_real[g.source].clone()));
    Setup {
        cloud,
        pairs,
        flux,
        z,
    }
}

impl<T: Real> Setup<T> {
    /// The operator of `scheme` on this set-up.
    pub(super) fn op<S: PairScheme<T, Plane>>(&self, scheme: S) -> PlaneOperator<T, S> {
        let g = T::from_ratio(981, 100);
        PairOperator::with_pairs(self.cloud.clone(), self.pairs.clone(), scheme, g).unwrap()
    }

    /// `sph-hu` on it.
    fn sph_hu(&self) -> PlaneOperator<T, SphHu<FluxKind>> {
        self.op(SphHu::new(self.flux))
    }

    /// `sph` on it.
    fn sph(&self) -> PlaneOperator<T, Sph<FluxKind>> {
        self.op(Sph::new(self.flux))
    }
}

/// max_i |dq_i/dt| at rest (H = 1), over the scale g H Σ_j c_ij/ω_i of the terms that cancel.
fn rest_residual<T: Real, S: PairScheme<T, Plane>>(s: &Setup<T>, scheme: S) -> (T, T) {
    let op = s.op(scheme);
    let cloud = op.cloud();
    let h: Vec<T> = s.z.iter().map(|z| T::one() - z).collect();
    let zero = vec![T::zero(); cloud.len()];
    let mut eval = op.workspace();
    op.evaluate(&h, [&zero, &zero], &s.z, &mut eval);
    let mut worst = T::zero();
    let mut dh = T::zero();
    for i in 0..cloud.real_len() {
        let v = (eval.dq(0)[i].square() + eval.dq(1)[i].square()).sqrt();
        worst = worst.max(v);
        dh = dh.max(eval.dh()[i].abs());
    }
    // dh/dt is round-off too (H = (1 − z) + z is 1 within an ulp): scaled by δ/√(g H).
    let delta = op.cfl_length();
    let g = T::from_ratio(981, 100);
    (worst * delta / &g, dh * delta / g.sqrt())
}

/// On a square lattice with walls the vector row sums vanish by symmetry: the lake at rest
/// over the rough bottom is kept to round-off with the kernel weights. On the ±30 %
/// jittered lattice the kernel weights do not balance it (relative residual ≥ 1e-2); the
/// corrected ones do, to round-off. Tolerance: 64 ε of the scales g H Σ_j c_ij / ω_i (dq/dt)
/// and √(g H) Σ_j c_ij / ω_i (dh/dt).
fn lake_at_rest<T: Real>(n: usize) {
    let walls = [AxisBoundary::Walls; 2];
    let tol = T::epsilon() * T::from_int(64);
    let sph_hu = |s: &Setup<T>| rest_residual(s, SphHu::new(s.flux));
    let lattice = setup::<T>(n, 0.0, (13, 10), walls, false, FluxKind::Hll);
    let (r, dh) = sph_hu(&lattice);
    assert!(
        r <= tol && dh <= tol,
        "lattice, kernel weights: {r}, dh {dh}"
    );
    let jittered = setup::<T>(n, 0.3, (13, 10), walls, false, FluxKind::Hll);
    let (r, _) = sph_hu(&jittered);
    assert!(r >= T::from_ratio(1, 100), "jittered, kernel weights: {r}");
    let corrected = setup::<T>(n, 0.3, (13, 10), walls, true, FluxKind::Hll);
    let (r, dh) = sph_hu(&corrected);
    assert!(r <= tol && dh <= tol, "jittered, corrected: {r}, dh {dh}");
    let periodic = [AxisBoundary::Periodic, AxisBoundary::Walls];
    let mixed = setup::<T>(n, 0.3, (13, 10), periodic, true, FluxKind::Rusanov);
    let (r, _) = sph_hu(&mixed);
    assert!(r <= tol, "periodic x, corrected: {r}");
}

/// A moving state: Σ_i ω_i dh_i/dt = 0 to round-off, and on a flat bottom with periodic
/// sides Σ_i ω_i dq_i/dt = 0 too. The tolerance is 16 ε times Σ_i |ω_i dh_i/dt| (the sum
/// cancels terms of that size).
fn conservation<T: Real>(flux: FluxKind) {
    let periodic = [AxisBoundary::Periodic; 2];
    let mut s = setup::<T>(12, 0.3, (3, 2), periodic, false, flux);
    s.z = vec![T::zero(); s.cloud.len()];
    let op = s.sph_hu();
    let cloud = op.cloud();
    let n = cloud.real_len();
    let wave = |i: usize, k: i64| T::from_ratio(((i as i64 * k) % 17) - 8, 40);
    let h: Vec<T> = (0..n).map(|i| T::one() + wave(i, 5)).collect();
    let qx: Vec<T> = (0..n).map(|i| wave(i, 3)).collect();
    let qy: Vec<T> = (0..n).map(|i| wave(i, 11)).collect();
    let mut eval = op.workspace();
    op.evaluate(&h, [&qx, &qy], &s.z, &mut eval);
    let w = &cloud.volumes()[..n];
    for (name, rate) in [("mass", eval.dh()), ("qx", eval.dq(0)), ("qy", eval.dq(1))] {
        let total = (0..n).fold(T::zero(), |acc, i| acc + rate[i].clone() * &w[i]);
        let scale = (0..n).fold(T::zero(), |acc, i| acc + (rate[i].clone() * &w[i]).abs());
        assert!(
            total.abs() <= scale.clone() * T::epsilon() * T::from_int(16),
            "{flux} {name}: {total} of {scale}"
        );
    }
}

/// The paper's source per axis (`sph`). Its X̄_i^a cancels the lake-at-rest residual of each
/// axis wherever (9)'s denominator Σ_j c_ij (X_ij − X̃_i) n_ij^a is not zero, whatever the
/// row sums. Where it is exactly zero (X constant on the stencil: a flat bottom; or a
/// particle upwind of all its pairs, which at rest, where the mass fluxes are round-off or
/// ties to the left, happens) the residual is −g H² X̃_i² 2 S_i^a / ω_i, zero only where
/// the vector row sum S_i vanishes. So the lake is kept to round-off on the lattice (rough
/// and flat bottoms) and with corrected weights, and not on the ±30 % jittered cloud with
/// kernel weights (relative residual ≥ 1e-2; measured 0.12 rough and 0.21 flat in f64, 0.10
/// and 0.18 at 113 bits).
/// Tolerances as in [`lake_at_rest`].
fn paper_lake_at_rest<T: Real>(n: usize) {
    let walls = [AxisBoundary::Walls; 2];
    let tol = T::epsilon() * T::from_int(64);
    let flat = |s: Setup<T>| Setup {
        z: vec![T::zero(); s.z.len()],
        ..s
    };
    let paper = |s: Setup<T>| rest_residual(&s, Sph::new(s.flux));
    for (bottom, shape) in [("rough", false), ("flat", true)] {
        let shaped = |s: Setup<T>| if shape { flat(s) } else { s };
        let lattice = setup::<T>(n, 0.0, (13, 10), walls, false, FluxKind::Hll);
        let (r, dh) = paper(shaped(lattice));
        assert!(r <= tol && dh <= tol, "{bottom} lattice: {r}, dh {dh}");
        let kernel = setup::<T>(n, 0.3, (13, 10), walls, false, FluxKind::Hll);
        let (r, _) = paper(shaped(kernel));
        assert!(r >= T::from_ratio(1, 100), "{bottom} jittered, kernel: {r}");
        let corrected = setup::<T>(n, 0.3, (13, 10), walls, true, FluxKind::Hll);
        let (r, dh) = paper(shaped(corrected));
        assert!(
            r <= tol && dh <= tol,
            "{bottom} jittered, corrected: {r}, dh {dh}"
        );
    }
}

/// `sph` conserves mass on any cloud, and momentum on a flat periodic one even with kernel
/// weights on a jittered cloud and Z ≡ ¼ (the X̄ part is exactly zero there and the rest
/// is antisymmetric pair by pair); sph-hu does not (its source sums to −g Z Σ h_i S_i).
/// Tolerance as in [`conservation`].
fn paper_conservation<T: Real>(flux: FluxKind) {
    let periodic = [AxisBoundary::Periodic; 2];
    let base = setup::<T>(12, 0.3, (3, 2), periodic, false, flux);
    let z = vec![T::from_ratio(1, 4); base.cloud.len()];
    let n = base.cloud.real_len();
    let wave = |i: usize, k: i64| T::from_ratio(((i as i64 * k) % 17) - 8, 40);
    let h: Vec<T> = (0..n).map(|i| T::one() + wave(i, 5)).collect();
    let qx: Vec<T> = (0..n).map(|i| wave(i, 3)).collect();
    let qy: Vec<T> = (0..n).map(|i| wave(i, 11)).collect();
    fn totals<T: Real, S: PairScheme<T, Plane>>(
        op: &PlaneOperator<T, S>,
        (h, qx, qy, z): (&[T], &[T], &[T], &[T]),
    ) -> [(T, T); 3] {
        let n = op.cloud().real_len();
        let mut eval = op.workspace();
        op.evaluate(h, [qx, qy], z, &mut eval);
        let w = &op.cloud().volumes()[..n];
        [eval.dh(), eval.dq(0), eval.dq(1)].map(|rate| {
            let total = (0..n).fold(T::zero(), |acc, i| acc + rate[i].clone() * &w[i]);
            let scale = (0..n).fold(T::zero(), |acc, i| acc + (rate[i].clone() * &w[i]).abs());
            (total.abs(), scale * T::epsilon() * T::from_int(16))
        })
    }
    let state = (&h[..], &qx[..], &qy[..], &z[..]);
    for (name, (total, tol)) in ["mass", "qx", "qy"].iter().zip(totals(&base.sph(), state)) {
        assert!(total <= tol, "{flux} sph {name}: {total} > {tol}");
    }
    let [_, (qx_total, tol), _] = totals(&base.sph_hu(), state);
    assert!(
        qx_total > tol,
        "sph-hu would conserve too: the test shows nothing"
    );
}

#[test]
fn paper_lake_at_rest_f64() {
    paper_lake_at_rest::<f64>(16);
}

#[cfg(feature = "mpfr")]
#[test]
fn paper_lake_at_rest_quad() {
    paper_lake_at_rest::<wbsph_real::Quad>(10);
}

#[test]
fn paper_conservation_f64() {
    for flux in FluxKind::ALL {
        paper_conservation::<f64>(flux);
    }
}

#[cfg(feature = "mpfr")]
#[test]
fn paper_conservation_quad() {
    paper_conservation::<wbsph_real::Quad>(FluxKind::Hll);
}

#[test]
fn lake_at_rest_f64() {
    lake_at_rest::<f64>(16);
}

#[cfg(feature = "mpfr")]
#[test]
fn lake_at_rest_quad() {
    lake_at_rest::<wbsph_real::Quad>(10);
}

#[test]
fn conservation_f64() {
    for flux in FluxKind::ALL {
        conservation::<f64>(flux);
    }
}

#[cfg(feature = "mpfr")]
#[test]
fn conservation_quad() {
    conservation::<wbsph_real::Quad>(FluxKind::Hll);
}

/// The corrected weights converge at 113 bits too, to a few ε of that type.
#[cfg(feature = "mpfr")]
#[test]
fn corrected_weights_converge_at_113_bits() {
    use wbsph_real::Quad;
    let domain = unit_square::<Quad>([AxisBoundary::Walls; 2]);
    let particles = PlanarParticles::lattice(
        &domain,
        12,
        12,
        Lattice::Hexagonal,
        &Quad::from_ratio(3, 10),
        3,
    )
    .unwrap();
    let kernel = PlanarKernel::<Quad, _>::new(CubicSpline);
    let ell = Quad::from_ratio(13, 120);
    let cloud = PlanarCloud::new(&particles, &domain, &kernel.reach(&ell)).unwrap();
    let mut pairs = build_planar_pairs(&cloud, &kernel, &ell).unwrap();
    let c = correct_planar_weights(&cloud, &mut pairs).unwrap();
    assert!(
        c.row_residual <= Quad::epsilon() * Quad::from_int(32),
        "{c:?}"
    );
    assert!(c.initial_residual > Quad::from_ratio(1, 100), "{c:?}");
}

/// The bits of dh/dt, dq_x/dt and dq_y/dt of `op` at the state (h, q_x, q_y, Z), evaluated on
/// a pool of `threads` threads.
pub(super) fn run<S: PairScheme<f64, Plane>>(
    op: &PlaneOperator<f64, S>,
    threads: usize,
    (h, qx, qy, z): (&[f64], &[f64], &[f64], &[f64]),
) -> [Vec<u64>; 4] {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    pool.install(|| {
        let mut eval = op.workspace();
        op.evaluate(h, [qx, qy], z, &mut eval);
        let speed = vec![eval.max_speed().to_bits()];
        [bits(eval.dh()), bits(eval.dq(0)), bits(eval.dq(1)), speed]
    })
}

/// 1 and 2 threads give the same bits (the pair terms are gathered in a fixed order), for
/// both sources.
#[test]
fn threads_give_the_same_bits() {
    let s = setup::<f64>(
        40,
        0.3,
        (13, 10),
        [AxisBoundary::Walls; 2],
        true,
        FluxKind::Hll,
    );
    assert!(s.pairs.len() >= 4096, "the parallel path must run");
    let n = s.cloud.len();
    let h: Vec<f64> = (0..n)
        .map(|i| 1.2 - s.z[i] + 0.01 * (i % 7) as f64)
        .collect();
    let qx: Vec<f64> = (0..n).map(|i| 0.1 * ((i % 5) as f64 - 2.0)).collect();
    let qy: Vec<f64> = (0..n).map(|i| 0.1 * ((i % 3) as f64 - 1.0)).collect();
    let state = (&h[..], &qx[..], &qy[..], &s.z[..]);
    let sph_hu = s.sph_hu();
    assert_eq!(run(&sph_hu, 1, state), run(&sph_hu, 2, state), "sph-hu");
    let sph = s.sph();
    assert_eq!(run(&sph, 1, state), run(&sph, 2, state), "sph");
}

/// A 40 × 40 jittered cloud between walls, kernel weights, HLL, and a flowing state on it
/// (depths 1.5 − Z + 0.2 k, k = 0 … 10, and velocities of a few tenths): h, q_x, q_y.
fn jittered_flow() -> (Setup<f64>, [Vec<f64>; 3]) {
    let s = setup::<f64>(
        40,
        0.3,
        (13, 10),
        [AxisBoundary::Walls; 2],
        false,
        FluxKind::Hll,
    );
    let n = s.cloud.len();
    let h: Vec<f64> = (0..n)
        .map(|i| 1.5 - s.z[i] + 0.2 * ((i * 37) % 11) as f64)
        .collect();
    let qx: Vec<f64> = (0..n).map(|i| 0.3 * ((i % 5) as f64 - 2.0)).collect();
    let qy: Vec<f64> = (0..n).map(|i| 0.2 * ((i % 3) as f64 - 1.0)).collect();
    (s, [h, qx, qy])
}

/// The CFL speed is the largest pair speed, on one thread and on two (each task keeps its
/// own running maximum): checked against the maximum of every pair's flux speed, computed
/// here pair by pair.
#[test]
fn max_speed_is_the_largest_pair_speed() {
    use crate::space::Geometry;
    let (s, [h, qx, qy]) = jittered_flow();
    let g = 9.81;
    let velocity = |i: usize| [qx[i] / h[i], qy[i] / h[i]];
    let expected = (s.pairs.iter())
        .map(|p| {
            let (l, r) = (p.left, p.right);
            let left = (h[l] + s.z[l], &velocity(l));
            let right = (h[r] + s.z[r], &velocity(r));
            Plane::depth_flux(&FluxKind::Hll, left, right, &p.normal, &g).2
        })
        .fold(0.0, f64::max);
    assert!(expected > 1.0, "a flow, not a lake: {expected}");
    let op = s.sph_hu();
    for threads in [1, 2] {
        let speed = f64::from_bits(run(&op, threads, (&h, &qx, &qy, &s.z))[3][0]);
        assert_eq!(speed, expected, "{threads} thread(s)");
    }
}

/// The pair terms live in a ring of a few rows of pairs, not in a buffer of every pair's;
/// with the pairs in another order (reversed, so that each particle's pairs span the whole
/// list) the ring grows to hold them all, and the rates are the same bits: on a jittered
/// cloud every gather group has one member, ordered by its offset, not by the pair index.
#[test]
fn pair_order_sets_the_ring_not_the_rates() {
    let (s, [h, qx, qy]) = jittered_flow();
    let sorted = s.sph_hu();
    let mut reversed_pairs = s.pairs.clone();
    reversed_pairs.reverse();
    let reversed: PlaneOperator<f64, SphHu<FluxKind>> =
        PairOperator::with_pairs(s.cloud.clone(), reversed_pairs, SphHu::new(s.flux), 9.81)
            .unwrap();
    let (small, large) = (sorted.sweep.ring, reversed.sweep.ring);
    assert!(
        small * 8 <= s.pairs.len(),
        "ring {small} of {} pairs",
        s.pairs.len()
    );
    assert!(
        large >= s.pairs.len(),
        "ring {large} of {} pairs",
        s.pairs.len()
    );
    for threads in [1, 2] {
        let state = (&h[..], &qx[..], &qy[..], &s.z[..]);
        let (a, b) = (run(&sorted, threads, state), run(&reversed, threads, state));
        assert!(a[3][0] != 0, "a flow, not a lake");
        assert_eq!(a, b, "{threads} thread(s)");
    }
}

/// The gather plan holds each real particle's sides once each (its pairs as left, and as
/// right where it is real), grouped by the offset's quarter-turn class d₀ in increasing
/// (lexicographic) order, at most two members per half: on a square lattice (of spacing
/// 1/16, so that its offsets are exact and equal up to quarter turns) and on a jittered
/// cloud.
#[test]
fn gather_plan_holds_every_side_once_by_quarter_turn_class() {
    use crate::sweep::{gather_plan, plan_sides};
    for jitter in [0.0, 0.3] {
        let s = setup::<f64>(
            16,
            jitter,
            (13, 10),
            [AxisBoundary::Walls; 2],
            false,
            FluxKind::Hll,
        );
        let plan = gather_plan(&s.cloud, &s.pairs);
        let real = s.cloud.real_len();
        let mut expected: Vec<Vec<(usize, bool)>> = vec![Vec::new(); real];
        for (k, p) in s.pairs.iter().enumerate() {
            expected[p.left].push((k, true));
            if p.right < real {
                expected[p.right].push((k, false));
            }
        }
        let class = |(k, left): (usize, bool)| {
            let d = s.pairs[k].offset * if left { 1.0 } else { -1.0 };
            // d = R^k d₀ with d₀ in x > 0, y ≥ 0.
            let turns = [(d.x, d.y), (d.y, -d.x), (-d.x, -d.y), (-d.y, d.x)];
            let d0 = turns
                .into_iter()
                .find(|&(a, b)| a > 0.0 && b >= 0.0)
                .unwrap();
            [d0.0, d0.1]
        };
        for (i, expected) in expected.iter_mut().enumerate() {
            let groups = plan.of(i);
            let mut sides: Vec<(usize, bool)> = plan_sides(groups).collect();
            sides.sort();
            expected.sort();
            assert_eq!(&sides, expected, "particle {i}");
            let mut last: Option<[f64; 2]> = None;
            for group in groups {
                let members: Vec<(usize, bool)> = (group.even().sides().into_iter())
                    .chain(group.odd().sides())
                    .flatten()
                    .map(|(k, left)| (k as usize, left))
                    .collect();
                assert!(!members.is_empty(), "particle {i}: an empty group");
                let d0 = class(members[0]);
                assert!(members.iter().all(|&m| class(m) == d0), "particle {i}");
                assert!(
                    last.is_none_or(|l| l < d0),
                    "particle {i}: groups out of order"
                );
                last = Some(d0);
            }
            if jitter == 0.0 && i == real / 2 + 8 {
                // An inner particle of the lattice: its 20 neighbours at ℓ = 1.3 Δx fall in
                // five classes, (1,0), (1,1), (2,0), (1,2) and (2,1).
                assert_eq!((sides.len(), groups.len()), (20, 5), "particle {i}");
            }
        }
    }
}

/// A particle whose neighbours all lie on one side cannot be balanced: the error names it.
#[test]
fn unsurrounded_particle_is_named() {
    let domain = unit_square::<f64>([AxisBoundary::Walls; 2]);
    let mut positions = vec![Vector2::new(0.5, 0.5)];
    for k in 0..6 {
        positions.push(Vector2::new(0.55 + 0.01 * k as f64, 0.45 + 0.02 * k as f64));
    }
    let volumes = vec![1e-3; positions.len()];
    let particles = PlanarParticles::new(positions, volumes, &domain).unwrap();
    let kernel = PlanarKernel::<f64, _>::new(CubicSpline);
    let ell = 0.1;
    let cloud = PlanarCloud::new(&particles, &domain, &kernel.reach(&ell)).unwrap();
    let mut pairs = build_planar_pairs(&cloud, &kernel, &ell).unwrap();
    let err = correct_planar_weights(&cloud, &mut pairs).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("particle 0 at (0.5, 0.5)"), "{text}");
}

/// Bad input gets named errors: coincident particles, a particle on a wall, a jitter out
/// of range, a periodic side shorter than three supports.
#[test]
fn bad_geometry_is_named() {
    let domain = unit_square::<f64>([AxisBoundary::Walls; 2]);
    let on_wall = PlanarParticles::new(vec![Vector2::new(0.0, 0.5)], vec![1.0], &domain);
    assert!(on_wall
        .unwrap_err()
        .to_string()
        .contains("particle 0 at (0, 0.5)"));
    let same = vec![Vector2::new(0.5, 0.5), Vector2::new(0.5, 0.5)];
    let particles = PlanarParticles::new(same, vec![0.1, 0.1], &domain).unwrap();
    let kernel = PlanarKernel::<f64, _>::new(CubicSpline);
    let cloud = PlanarCloud::new(&particles, &domain, &0.2).unwrap();
    let err = build_planar_pairs(&cloud, &kernel, &0.1).unwrap_err();
    assert!(err.to_string().contains("particles 0 and 1"), "{err}");
    let jitter = PlanarParticles::lattice(&domain, 4, 4, Lattice::Square, &0.5, 1);
    assert!(jitter.unwrap_err().to_string().contains("jitter = 0.5"));
    let periodic = unit_square::<f64>([AxisBoundary::Periodic; 2]);
    let p = PlanarParticles::lattice(&periodic, 4, 4, Lattice::Square, &0.0, 1).unwrap();
    let short = PlanarCloud::new(&p, &periodic, &0.5).unwrap_err();
    assert!(short.to_string().contains("along x"), "{short}");
}

/// The Voronoi cell of particle `i` clipped to the rectangle, by brute force: the rectangle
/// cut by the half-plane {x : |x − x_i| ≤ |x − x_j|} of every other particle j (and, across
/// periodic sides, of its shifted copies). Independent of the Delaunay route.
fn brute_force_cell_area(
    points: &[[f64; 2]],
    i: usize,
    lower: [f64; 2],
    upper: [f64; 2],
    periodic: [bool; 2],
) -> f64 {
    let mut polygon = vec![
        [lower[0], lower[1]],
        [upper[0], lower[1]],
        [upper[0], upper[1]],
        [lower[0], upper[1]],
    ];
    let p = points[i];
    // Across a periodic side the cell is the clipped cell of the site in the unrolled plane:
    // start from a rectangle centred on the site instead.
    for axis in 0..2 {
        if periodic[axis] {
            let half = (upper[axis] - lower[axis]) / 2.0;
            for corner in &mut polygon {
                corner[axis] += p[axis] - (lower[axis] + half);
            }
        }
    }
    let shifts = |axis: usize| -> Vec<f64> {
        if periodic[axis] {
            let l = upper[axis] - lower[axis];
            vec![-l, 0.0, l]
        } else {
            vec![0.0]
        }
    };
    for (j, q) in points.iter().enumerate() {
        for sx in shifts(0) {
            for sy in shifts(1) {
                if j == i && sx == 0.0 && sy == 0.0 {
                    continue;
                }
                let q = [q[0] + sx, q[1] + sy];
                // Keep x with (x − m)·d ≤ 0, m the midpoint, d = q − p.
                let d = [q[0] - p[0], q[1] - p[1]];
                let m = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
                let side = |x: &[f64; 2]| (x[0] - m[0]) * d[0] + (x[1] - m[1]) * d[1];
                let mut clipped = Vec::new();
                for k in 0..polygon.len() {
                    let (a, b) = (polygon[k], polygon[(k + 1) % polygon.len()]);
                    let (sa, sb) = (side(&a), side(&b));
                    if sa <= 0.0 {
                        clipped.push(a);
                    }
                    if (sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0) {
                        let t = sa / (sa - sb);
                        clipped.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
                    }
                }
                polygon = clipped;
            }
        }
    }
    let mut twice = 0.0;
    for k in 0..polygon.len() {
        let (a, b) = (polygon[k], polygon[(k + 1) % polygon.len()]);
        twice += a[0] * b[1] - b[0] * a[1];
    }
    twice / 2.0
}

/// Voronoi volumes against the brute-force clipped cells, on jittered clouds with walls, open
/// sides and periodic sides (a ±45 % jitter leaves large gaps): equal to 1e-12 of a cell
/// (f64 round-off of circumcentres and clipped corners, a few ε of the coordinates squared).
#[test]
fn voronoi_volumes_are_the_clipped_cells() {
    use AxisBoundary::*;
    for boundaries in [
        [Walls, Walls],
        [Open, Walls],
        [Periodic, Walls],
        [Periodic, Periodic],
    ] {
        for (lattice, jitter) in [(Lattice::Square, 0.45), (Lattice::Hexagonal, 0.2)] {
            let domain = Rectangle::new([0.0, -1.0], [3.0, 1.0], boundaries).unwrap();
            let particles = PlanarParticles::lattice(&domain, 12, 9, lattice, &jitter, 11).unwrap();
            let volumes = voronoi_volumes(&particles, &domain).unwrap();
            let points: Vec<[f64; 2]> = particles.positions().iter().map(|p| [p.x, p.y]).collect();
            let periodic = boundaries.map(|b| b == Periodic);
            let cell = 6.0 / (12.0 * 9.0);
            let mut worst: f64 = 0.0;
            for (i, w) in volumes.iter().enumerate() {
                let exact = brute_force_cell_area(&points, i, [0.0, -1.0], [3.0, 1.0], periodic);
                worst = worst.max((w - exact).abs());
            }
            assert!(
                worst <= 1e-12 * cell,
                "{boundaries:?} {lattice:?}: worst {worst:e} of a cell {cell}"
            );
            let total: f64 = volumes.iter().sum();
            assert!((total - 6.0).abs() <= 1e-12, "sum {total}");
        }
    }
}

/// On a square lattice every cell is Δx Δy (walls: the mirror images close the boundary
/// cells), at 113 bits too (the volumes are f64 values held exactly); coincident particles
/// are named.
#[test]
fn voronoi_volumes_of_a_lattice_and_named_errors() {
    fn lattice<T: Real>() {
        let domain = unit_square::<T>([AxisBoundary::Walls; 2]);
        let particles =
            PlanarParticles::lattice(&domain, 8, 5, Lattice::Square, &T::zero(), 1).unwrap();
        let volumes = voronoi_volumes(&particles, &domain).unwrap();
        let cell = 1.0 / 40.0;
        for (i, w) in volumes.iter().enumerate() {
            assert!((w.as_f64() - cell).abs() <= 1e-15, "particle {i}: {w}");
        }
    }
    lattice::<f64>();
    #[cfg(feature = "mpfr")]
    lattice::<wbsph_real::Quad>();
    let domain = unit_square::<f64>([AxisBoundary::Walls; 2]);
    let positions = vec![
        Vector2::new(0.25, 0.25),
        Vector2::new(0.75, 0.25),
        Vector2::new(0.5, 0.75),
        Vector2::new(0.75, 0.25),
    ];
    let particles = PlanarParticles::new(positions, vec![0.25; 4], &domain).unwrap();
    let message = voronoi_volumes(&particles, &domain)
        .unwrap_err()
        .to_string();
    assert!(message.contains("particles 1 and 3"), "{message}");
}
