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

mod support;

use support::rates;
use wbsph::prelude::*;
use wbsph::sph::plane::{Lattice, PlaneOperator};
use wbsph::sph::{Line, WeightKind};
use wbsph::swe::{PaperCase, PlanarCase, PlanarSpec};

/// Runs the lake to t = 10 s; returns (max|u|, relative mass change, steps).
fn lake<T: Real>(n: usize, jitter: (i64, i64), weights: WeightKind) -> (T, T, u64) {
    let case = PlanarCase::LakeAtRest;
    let spec = PlanarSpec {
        jitter: T::from_ratio(jitter.0, jitter.1),
        seed: 7,
        ..PlanarSpec::lattice((n, n), T::from_ratio(13, 10), weights)
    };
    let model = spec.build(case, CubicSpline, SphHu::new(HllDavis)).unwrap();
    let level = case.initial_level::<T>();
    let h = model
        .model
        .bottom()
        .iter()
        .map(|z| level.clone() - z)
        .collect();
    let mut sim =
        Simulation::new(model.model, h, None, T::from_ratio(1, 2), Integrator::Euler).unwrap();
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

/// The double-word on the jittered cloud with corrected weights: max|u| ≤ 1e-29 (≈ 800 u²,
/// u² = 2⁻¹⁰⁶), as the 113-bit bound 1e-30 is for its ε.
#[test]
fn lake_at_rest_2d_corrected_weights_dd() {
    let (u, mass, steps) = lake::<Dd>(24, (3, 10), WeightKind::Corrected);
    let bound = Dd::parse_decimal("1e-29").unwrap();
    assert!(
        u <= bound && mass <= bound,
        "max|u| {u}, mass {mass}, {steps} steps"
    );
}

/// The cloud of a 32 × 32 square lattice on [−8, 8]² (spacing ½, every position exact) and
/// its copy rotated by 90° about the origin, (x, y) ↦ (−y, x), listed in the same order;
/// a moving state over an asymmetric bottom, and its rotation. Both run 40 SSP-RK2 steps:
/// the rotated run's h is the same bits and its q is the rotated q, bit for bit. For `sph`
/// (one X̄ per axis) the quarter turn swaps the axes exactly. The water stands at `level`
/// plus a bump, h = max(0, level − Z + bump): with level 0.05 the ground right of x = 3 and
/// the hump are dry (for `sph-hr`).
fn quarter_turn_run<S: PairScheme<f64, Plane> + Copy>(
    boundaries: [wbsph::sph::plane::AxisBoundary; 2],
    flux: FluxKind,
    scheme: S,
    level: f64,
) {
    use nalgebra::Vector2;
    use wbsph::kernels::PlanarKernel;
    use wbsph::sph::plane::{build_planar_pairs, PlanarCloud, PlanarParticles, Rectangle};
    use wbsph::swe::ShallowWater;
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
        .map(|(p, z)| {
            (level - z + 0.1 * (-(p.x + 1.0).powi(2) - (p.y - 2.0).powi(2)).exp()).max(0.0)
        })
        .collect();
    let wet = |i: usize, q: f64| if h[i] > 0.0 { q } else { 0.0 };
    let qx: Vec<f64> = (p0.iter().enumerate())
        .map(|(i, p)| wet(i, 0.02 * p.x - 0.01 * p.y))
        .collect();
    let qy: Vec<f64> = (p0.iter().enumerate())
        .map(|(i, p)| wet(i, -0.03 + 0.01 * p.x * p.y / 8.0))
        .collect();
    let dry = h.iter().filter(|h| **h == 0.0).count();
    assert!(
        (level >= 1.0) == (dry == 0),
        "{dry} dry particles at level {level}"
    );
    let run = |particles: &PlanarParticles<f64>, q: [Vec<f64>; 2]| {
        let cloud = PlanarCloud::new(particles, &domain, &kernel.reach(&ell)).unwrap();
        let pairs = build_planar_pairs(&cloud, &kernel, &ell).unwrap();
        let op = PairOperator::with_pairs(cloud, pairs, scheme, 9.81).unwrap();
        let model = ShallowWater::planar(op, z.clone(), ell).unwrap();
        let mut sim = Simulation::new(model, h.clone(), Some(q), 0.5, Integrator::SspRk2).unwrap();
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
    // And the run moved: the check is not of a state at rest, where h would change by
    // round-off only (the wet runs move by more than 1e-4, the thin dry-land ones by 3e-6).
    let moved = h0
        .iter()
        .zip(&h)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-6, "{flux}: moved by {moved}");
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
        quarter_turn_run([AxisBoundary::Walls; 2], flux, SphHu::new(flux), 1.0);
    }
    let (hll, roe) = (FluxKind::Hll, FluxKind::Roe);
    quarter_turn_run([AxisBoundary::Periodic; 2], hll, SphHu::new(hll), 1.0);
    quarter_turn_run([AxisBoundary::Walls; 2], hll, Sph::new(hll), 1.0);
    quarter_turn_run([AxisBoundary::Periodic; 2], roe, Sph::new(roe), 1.0);
    // sph-hr and sph-hr2 (slopes, their ghosts' mirrors and δ₂ included), wet and with
    // dry ground.
    for (boundaries, flux) in [
        ([AxisBoundary::Walls; 2], hll),
        ([AxisBoundary::Periodic; 2], FluxKind::Rusanov),
    ] {
        quarter_turn_run(boundaries, flux, SphHr::new(flux), 1.0);
        quarter_turn_run(boundaries, flux, SphHr::new(flux), 0.05);
        quarter_turn_run(boundaries, flux, SphHr2::new(flux), 1.0);
        quarter_turn_run(boundaries, flux, SphHr2::new(flux), 0.05);
    }
}

/// The 1D case `case` with the scheme `scheme` (HLL, cubic spline, ℓ = Δx: nearest
/// neighbours only) on `n` particles.
fn line_model<S: PairScheme<f64, Line>>(
    case: PaperCase,
    n: usize,
    scheme: S,
) -> ShallowWater<f64, PairOperator<f64, Line, S>> {
    let spec = case.spec::<f64>(n);
    let bottom = spec.bottom_at_particles(&case.topography()).unwrap();
    spec.build_pairwise(bottom, &CubicSpline, |c, p, g| {
        Ok(PairOperator::with_pairs(c, p, scheme, g)?)
    })
    .unwrap()
}

/// 1D G3 (see [`line_model`]).
fn g3_line<S: PairScheme<f64, Line>>(
    n: usize,
    scheme: S,
) -> ShallowWater<f64, PairOperator<f64, Line, S>> {
    line_model(PaperCase::G3, n, scheme)
}

/// `channel-g3-2d` on an n × 2 lattice (Δy = Δx = 25/n, ℓ = 0.7 Δx) with `scheme`, starting
/// from the 1D state (h, q) copied into every row (the case's inflow and outflow imposed).
fn g3_channel<S: PairScheme<f64, Plane>>(
    n: usize,
    h: &[f64],
    q: &[f64],
    scheme: S,
) -> Simulation<f64, PlaneOperator<f64, S>> {
    channel(PlanarCase::ChannelG3, n, h, q, scheme)
}

/// The channel case `case` on an n × 2 lattice (Δy = Δx, ℓ = 0.7 Δx) with `scheme`,
/// starting from the 1D state (h, q) copied into every row.
fn channel<S: PairScheme<f64, Plane>>(
    case: PlanarCase,
    n: usize,
    h: &[f64],
    q: &[f64],
    scheme: S,
) -> Simulation<f64, PlaneOperator<f64, S>> {
    let spec = PlanarSpec::lattice((n, 2), 0.7, WeightKind::Kernel);
    let model = spec.build(case, CubicSpline, scheme).unwrap();
    let rows = |v: &[f64]| [v, v].concat();
    Simulation::new(
        model.model,
        rows(h),
        Some([rows(q), vec![0.0; 2 * n]]),
        0.5,
        Integrator::Euler,
    )
    .unwrap()
}

/// On a lattice with ℓ = 0.7 Δx < Δx/√2 a particle reaches its four axis neighbours only.
/// For a state that does not vary across the channel the two pairs across cancel (equal
/// states, opposite normals: the flux is antisymmetric bit for bit), and the two along it
/// are the 1D pairs through n = (1, 0) (the 1D flux bit for bit) with weights that differ
/// from the 1D ones by one common factor κ. So the planar rates are κ times the 1D rates:
/// checked on a moving state (a bump on the surface, varying discharge, inflow and outflow
/// ghosts) to 16 ε of the largest term g H²/(2Δx) (κ rounds differently per term); the
/// across rates are exactly 0. For sph-hu against 1D sph-hu, and for `sph` against the
/// paper's 1D scheme: across the channel (9)'s y denominator and Σ (Z_ij − Z_i) n^y are
/// exactly 0, and along it X̄^x is the 1D X̄ (κ cancels in its quotient).
fn channel_rates_match<O: SpatialOperator<f64, Geometry = Line>, S: PairScheme<f64, Plane>>(
    line: &ShallowWater<f64, O>,
    scheme: S,
) {
    let x = line.positions().to_vec();
    let bottom = line.bottom().to_vec();
    let h: Vec<f64> = x
        .iter()
        .zip(&bottom)
        .map(|(x, z)| 2.0 + 0.2 * (-(x - 7.0) * (x - 7.0)).exp() - z)
        .collect();
    let q: Vec<f64> = x.iter().map(|x| 4.0 + 0.3 * (0.4 * x).sin()).collect();
    channel_rates_match_on(line, PlanarCase::ChannelG3, (&h, &q), 2.2, scheme);
}

/// [`channel_rates_match`] on the channel `case` from the 1D state (h, q), the scale of the
/// terms being g H²/(2Δx) with H ≤ `level`.
fn channel_rates_match_on<O, S>(
    line: &ShallowWater<f64, O>,
    case: PlanarCase,
    (h, q): (&[f64], &[f64]),
    level: f64,
    scheme: S,
) where
    O: SpatialOperator<f64, Geometry = Line>,
    S: PairScheme<f64, Plane>,
{
    let source = line.operator().name();
    let x = line.positions().to_vec();
    let n = x.len();
    let (dh1, dq1) = rates(line, h, q);
    let length = case.domain::<f64>().length(0);
    let mut channel = channel(case, n, h, q, scheme);
    let (dh2, [dqx2, dqy2]) = channel.rates();
    let top = (0..n)
        .max_by(|&a, &b| dq1[a].abs().total_cmp(&dq1[b].abs()))
        .unwrap();
    let kappa = dqx2[top] / dq1[top];
    let scale = 9.81 * level * level / 2.0 / (length / n as f64);
    let mut worst: f64 = 0.0;
    for row in 0..2 {
        for i in 0..n {
            let k = row * n + i;
            worst = worst
                .max((dh2[k] - kappa * dh1[i]).abs())
                .max((dqx2[k] - kappa * dq1[i]).abs());
            assert_eq!(dqy2[k], 0.0, "{source}: across rate at particle {k}");
        }
    }
    eprintln!(
        "{source}: κ = {kappa}, worst {:.2} ε × κ g H²/(2Δx)",
        worst / (kappa * scale * f64::EPSILON)
    );
    assert!(
        worst <= 16.0 * f64::EPSILON * kappa * scale,
        "{source}: planar rates differ from κ × 1D by {worst:e} (κ = {kappa})"
    );
}

#[test]
fn channel_rates_are_the_1d_rates_times_one_factor() {
    channel_rates_match(&g3_line(100, SphHr::new(HllDavis)), SphHr::new(HllDavis));
    channel_rates_match(&g3_line(100, SphHu::new(HllDavis)), SphHu::new(HllDavis));
    channel_rates_match(&g3_line(100, Sph::new(HllDavis)), Sph::new(HllDavis));
}

/// So both runs tend to the same discrete steady state: 100 (× 2) particles from rest to
/// t = 600 s. They take different steps (different weights and CFL lengths) and stop within
/// their steady residuals of it; bound 1e-10 on h and q, from the measured 5e-13 (h) and
/// 3e-12 (q) at 200 particles with residuals of 5e-13 (`wbsph reproduce twod`).
#[test]
fn channel_g3_2d_reaches_the_1d_steady_state() {
    let n = 100;
    let line = g3_line(n, SphHu::new(HllDavis));
    let level = 2.0;
    let h: Vec<f64> = line.bottom().iter().map(|z| level - z).collect();
    let mut one = Simulation::new(line, h.clone(), None, 0.5, Integrator::Euler).unwrap();
    one.run_until(&600.0, |_| Ok(())).unwrap();
    let mut two = g3_channel(n, &h, &vec![0.0; n], SphHu::new(HllDavis));
    two.run_until(&600.0, |_| Ok(())).unwrap();
    let [qx, qy] = two.discharge();
    let [q1] = one.discharge();
    let (mut dh, mut dq): (f64, f64) = (0.0, 0.0);
    for k in 0..2 * n {
        let i = k % n;
        dh = dh.max((two.depth()[k] - one.depth()[i]).abs());
        dq = dq.max((qx[k] - q1[i]).abs());
        assert_eq!(qy[k], 0.0, "across discharge at particle {k}");
    }
    eprintln!("max |Δh| {dh:e}, max |Δq| {dq:e}");
    assert!(
        dh <= 1e-10 && dq <= 1e-10,
        "max |Δh| {dh:e}, max |Δq| {dq:e}"
    );
}

/// Inflow and outflow need an open axis, and walls or periodicity are the rectangle's, not
/// side conditions: named errors.
#[test]
fn side_conditions_are_checked() {
    let case = PlanarCase::ChannelG3;
    let sim = PlanarSpec::lattice((50, 2), 0.7, WeightKind::Kernel)
        .build(case, CubicSpline, SphHu::new(HllDavis))
        .unwrap()
        .model;
    let inflow = Boundary::Inflow { discharge: 1.0 };
    let across = sim
        .clone()
        .with_side_conditions(1, inflow.clone(), Boundary::Transmissive);
    let message = across.unwrap_err().to_string();
    assert!(
        message.contains("planar side y lower") && message.contains("open side, not walls"),
        "{message}"
    );
    let wall = sim
        .clone()
        .with_side_conditions(0, Boundary::Wall, Boundary::Transmissive);
    let message = wall.unwrap_err().to_string();
    assert!(
        message.contains("x lower") && message.contains("wall is set by the cloud"),
        "{message}"
    );
    let bad = sim.with_side_conditions(0, inflow, Boundary::Outflow { depth: -1.0 });
    let message = bad.unwrap_err().to_string();
    assert!(
        message.contains("x upper") && message.contains("outflow depth -1"),
        "{message}"
    );
}

/// In the plane, a side forced by a constant hydrograph is the constant inflow bit for bit
/// (channel-g3-2d's inflow, 100 SSP-RK2 steps), and a constant level at the channel's
/// outflow depth keeps the channel's outflow side at that level's depth.
#[test]
fn planar_constant_forcing_is_the_constant_condition() {
    use wbsph_swe::TimeSeries;
    let case = PlanarCase::ChannelG3;
    let built = |lower: Boundary<f64>, upper: Boundary<f64>| {
        let spec = PlanarSpec {
            sides: vec![(0, lower, upper)],
            ..PlanarSpec::lattice((50, 2), 0.7, WeightKind::Kernel)
        };
        spec.build(case, CubicSpline, SphHu::new(HllDavis)).unwrap()
    };
    let run = |model: wbsph_swe::PlanarModel<f64, SphHu<HllDavis>>| {
        let mut sim = model
            .into_simulation(case, 0.5, Integrator::SspRk2)
            .unwrap();
        for _ in 0..100 {
            sim.advance(&600.0).unwrap();
        }
        sim
    };
    let inflow = run(built(
        Boundary::Inflow { discharge: 4.42 },
        Boundary::Outflow { depth: 2.0 },
    ));
    let forced = built(
        Boundary::Hydrograph {
            discharge: TimeSeries::new(vec![(0.0, 4.42), (600.0, 4.42)]).unwrap(),
        },
        Boundary::Level {
            level: TimeSeries::constant(2.0).unwrap(),
        },
    );
    assert!(forced.model.is_forced());
    let forced = run(forced);
    assert_eq!(inflow.depth(), forced.depth());
    // The outflow's depth 2 over the channel's flat end is the level 2 there.
    assert_eq!(inflow.discharge(), forced.discharge());
}

/// `ritter-channel-2d` against 1D Ritter in the same sense (see [`channel_rates_match`]): a
/// front running onto dry ground (h = 1 up to x = 4, falling to 0 at x = 6, dry beyond,
/// moving), 40 × 2 (Δy = Δx = 0.25), for sph-hr: measured 0.51 ε of the largest term.
/// (`sph-hr2` has no such identity: its planar slopes are least-squares gradients limited by
/// Barth–Jespersen over all neighbours, not the line's slopes, so its rates differ at first
/// order in Δx where the state bends.)
fn ritter_rates_match<O: SpatialOperator<f64, Geometry = Line>, S: PairScheme<f64, Plane>>(
    line: &ShallowWater<f64, O>,
    scheme: S,
) {
    let x = line.positions().to_vec();
    let h: Vec<f64> = (x.iter())
        .map(|&x: &f64| ((6.0 - x) / 2.0).clamp(0.0, 1.0))
        .collect();
    let q: Vec<f64> = h.iter().zip(&x).map(|(h, x)| h * (0.3 + 0.1 * x)).collect();
    channel_rates_match_on(line, PlanarCase::RitterChannel, (&h, &q), 1.0, scheme);
}

#[test]
fn ritter_channel_rates_are_the_1d_rates_times_one_factor() {
    let n = 40;
    let line = line_model(PaperCase::Ritter, n, SphHr::new(HllDavis));
    ritter_rates_match(&line, SphHr::new(HllDavis));
}

/// `lake-islands-2d` on a graded cloud (#37): 0.8 m in the open lake, 0.1 m (1 : 8) along
/// the shores (still depth under 0.3 m or ground up to 0.3 m above the level), Voronoi
/// volumes, ℓ_i = 1.3 s_i, corrected weights, `sph-hr`, HLL, CFL ½, explicit Euler, on 1 and
/// on 2 threads. Returns (max|u|, relative mass change, whether every dry particle is
/// exactly dry, steps, the final depths).
fn graded_islands<T: Real>(t_end: T, threads: usize) -> (T, T, bool, u64, Vec<T>) {
    use wbsph::sph::plane::{GradingRule, Refinement, RefinementRegion};
    let case = PlanarCase::LakeIslands;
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
    let spec = PlanarSpec {
        grading: Some(rule),
        ..PlanarSpec::lattice((2, 2), T::from_ratio(13, 10), WeightKind::Corrected)
    };
    let model = spec.build(case, CubicSpline, SphHr::new(HllDavis)).unwrap();
    let h = model.initial_depth(case).unwrap();
    let dry: Vec<usize> = (0..h.len()).filter(|&i| h[i].is_zero()).collect();
    assert!(
        !dry.is_empty() && dry.len() < h.len() / 2,
        "{} dry",
        dry.len()
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim =
            Simulation::new(model.model, h, None, T::from_ratio(1, 2), Integrator::Euler).unwrap();
        let mass0 = sim.diagnostics().mass;
        sim.run_until(&t_end, |_| Ok(())).unwrap();
        let d = sim.diagnostics();
        let drift = (d.mass - &mass0).abs() / mass0;
        let still_dry = dry.iter().all(|&i| sim.depth()[i].is_zero());
        let depths = sim.depth().to_vec();
        (d.max_abs_velocity, drift, still_dry, sim.steps(), depths)
    })
}

/// The graded lake with islands in f64 for 5 s: max|u| ≤ 1e-13 and the mass to 1e-13 (the
/// issue's bounds, as on the lattices), the dry ground exactly dry, and 2 threads the same
/// bits as 1.
#[test]
fn graded_lake_islands_at_rest_f64() {
    let (u, mass, dry, steps, h1) = graded_islands::<f64>(5.0, 1);
    assert!(
        u <= 1e-13 && mass <= 1e-13 && dry,
        "max|u| {u}, mass {mass}, dry kept {dry}, {steps} steps"
    );
    let (_, _, _, _, h2) = graded_islands::<f64>(5.0, 2);
    assert!(h1 == h2, "2 threads changed the bits");
}

/// The same at 113 bits for 0.25 s: max|u| and the mass to 1e-30.
#[cfg(feature = "mpfr")]
#[test]
fn graded_lake_islands_at_rest_quad() {
    use wbsph::real::Quad;
    let (u, mass, dry, steps, _) = graded_islands::<Quad>(Quad::from_ratio(1, 4), 1);
    let bound =
        Quad::from_ratio(1, 1_000_000_000_000_000) * Quad::from_ratio(1, 1_000_000_000_000_000);
    assert!(
        u <= bound && mass <= bound && dry,
        "max|u| {u}, mass {mass}, dry kept {dry}, {steps} steps"
    );
}

/// The graded lake with islands in the double-word for 1 s: max|u| and the mass to 1e-29
/// (≈ 800 u², u² = 2⁻¹⁰⁶), the dry ground exactly dry.
#[test]
fn graded_lake_islands_at_rest_dd() {
    let (u, mass, dry, steps, _) = graded_islands::<Dd>(Dd::one(), 1);
    let bound = Dd::parse_decimal("1e-29").unwrap();
    assert!(
        u <= bound && mass <= bound && dry,
        "max|u| {u}, mass {mass}, dry kept {dry}, {steps} steps"
    );
}
