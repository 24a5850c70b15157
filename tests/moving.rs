//! Beyond the paper, part B (BEYOND.md §B): sph-fwb keeps moving steady states to round-off.
//! 200 particles, HLL, cubic spline, CFL 0.5, explicit Euler, t = 600 s unless said.
//!
//! Bounds and their reasons:
//! - discharge L2 ≤ 1e-12 (the issue's; measured 3e-14 … 7e-13, where the paper's scheme
//!   has 5e-2 … 1e-1);
//! - the Bernoulli head E = q²/(2gh²) + h + Z: its spread max E − min E measures whether the
//!   state is a steady state of the right kind; a state on the wrong branch (q exact, h off
//!   by 0.1) has a spread ≥ 0.1 and a depth error ≥ 0.1, and fails both bounds below;
//! - depth against the exact solution: G3's discrete steady state is the exact one (≤ 1e-12,
//!   measured 1.3e-14); G1's differs near the crest (< 0.05, measured 2.7e-2; the paper's
//!   scheme 1.4e-2) and is first-order close away from it (< 0.01, measured 7.6e-4);
//! - G3 from the exact state: q and h kept to 1e-12 (measured ~3e-14); its one-step residual
//!   at 113 bits ≤ 1e-28 (the issue's; round-off there is ~1e-32 times the terms' size);
//! - G2 (with a shock): discharge error within 25 % of the paper's scheme (the issue's);
//! - dam break on a flat bottom: equal to the paper's scheme to 1e-13 (the two differ only
//!   in how q = H u is rounded).

mod support;

use support::*;
use wbsph::prelude::*;
#[cfg(feature = "mpfr")]
use wbsph::sph::SpatialOperator;
use wbsph::sph::WeightKind;
#[cfg(feature = "mpfr")]
use wbsph::swe::ExactCase;
use wbsph::swe::PaperCase;

fn head<T: Real>(run: &Run<T>, g: &T) -> (T, T) {
    let values: Vec<T> = (0..run.h.len())
        .map(|i| {
            run.q[i].clone() * &run.q[i] / (g.clone() * T::from_int(2) * &run.h[i] * &run.h[i])
                + &run.h[i]
                + &run.z[i]
        })
        .collect();
    let max = values.iter().cloned().fold(values[0].clone(), T::max);
    let min = values.iter().cloned().fold(values[0].clone(), T::min);
    (min, max)
}

/// max_i |h_i − h_exact(x_i)| for a steady bump case.
fn depth_error<T: Real>(case: PaperCase, run: &Run<T>) -> T {
    depth_error_where(case, run, |_| true)
}

/// max |h_i − h_exact(x_i)| over the particles where `keep(x_i)`.
fn depth_error_where<T: Real>(case: PaperCase, run: &Run<T>, keep: impl Fn(&T) -> bool) -> T {
    let exact = case.exact::<T>(&T::from_ratio(981, 100));
    (0..run.x.len())
        .filter(|&i| keep(&run.x[i]))
        .map(|i| {
            let (h, _) = exact.at(&run.x[i], &run.z[i], &T::zero());
            (run.h[i].clone() - h).abs()
        })
        .fold(T::zero(), T::max)
}

#[test]
fn g1_and_g3_discharge_to_round_off_from_rest() {
    let g = 9.81;
    // (case, q, largest measured depth error against the exact solution, head spread bound).
    for (case, q) in [(PaperCase::G1, 1.53), (PaperCase::G3, 4.42)] {
        for ratio in [1.0, 1.3] {
            let run = run_case(case, Scheme::Fwb, 200, None, ratio, WeightKind::Kernel);
            let paper = run_case(case, Scheme::Paper, 200, None, ratio, WeightKind::Kernel);
            let l2 = discharge_l2(&run, &q);
            let (min, max) = head(&run, &g);
            let depth = depth_error(case, &run);
            let paper_depth = depth_error(case, &paper);
            let away = |x: &f64| (x - 10.0).abs() > 2.0;
            let far = depth_error_where(case, &run, away);
            eprintln!(
                "{case} ℓ/Δx = {ratio}: discharge L2 {l2:e} (paper's scheme {:e}), head spread {:e}, \
                 depth error {depth:e} (paper's scheme {paper_depth:e}), {far:e} for |x - 10| > 2",
                discharge_l2(&paper, &q),
                max - min
            );
            assert!(run.failure.is_none());
            assert!(l2 <= 1e-12, "{case} ℓ/Δx = {ratio}: discharge L2 {l2:e}");
            // The head is constant to round-off: each pair's Bernoulli relation is exact at
            // the discrete steady state (measured ≤ 5e-14).
            let spread = max - min;
            assert!(spread <= 1e-12, "{case} head spread {spread:e}");
            // A constant head does not fix the branch (G1's sub- and supercritical sides
            // share it): the depth error does. Near G1's crest the discrete state differs
            // from the sampled exact one (measured 2.7e-2, the paper's scheme 1.4e-2);
            // away from it the error is first-order small.
            assert!(depth < 0.05, "{case}: depth error {depth:e}");
            assert!(
                far < 0.01,
                "{case}: depth error {far:e} away from the crest"
            );
            if case == PaperCase::G3 {
                // Subcritical everywhere: the discrete steady state is the sampled exact
                // one (measured 1.3e-14).
                assert!(depth <= 1e-12, "G3 depth error {depth:e}");
            }
        }
    }
}

/// A state on the wrong branch is caught: take the exact G3 depths shifted by 0.1 with the
/// exact discharge. The discharge error is 0, but the head spread and the depth error are not.
#[test]
fn wrong_branch_fails_the_head_and_depth_checks() {
    let case = PaperCase::G3;
    let (spec, bottom, ..) = case_setup::<f64>(case, 200, None, 1.0, WeightKind::Kernel);
    let x = spec.particles().unwrap().positions().to_vec();
    let exact = case.exact::<f64>(&9.81);
    let h: Vec<f64> = x
        .iter()
        .zip(&bottom)
        .enumerate()
        .map(|(i, (x, z))| exact.at(x, z, &0.0).0 + if i > 100 { 0.1 } else { 0.0 })
        .collect();
    let run = Run {
        x,
        z: bottom,
        q: vec![4.42; h.len()],
        h0: h.clone(),
        q0: vec![4.42; h.len()],
        h,
        mass0: 1.0,
        mass: 1.0,
        momentum0: 0.0,
        momentum: 0.0,
        max_u: 0.0,
        steps: 0,
        failure: None,
        residual: 0.0,
    };
    let (min, max) = head(&run, &9.81);
    assert_eq!(discharge_l2(&run, &4.42), 0.0);
    assert!(max - min > 1e-12 && depth_error(case, &run) >= 0.05);
}

/// Starting from the exact G3 state sampled at the particles, sph-fwb stays there.
#[test]
fn g3_from_the_exact_state_stays() {
    let case = PaperCase::G3;
    let (spec, bottom, ..) = case_setup::<f64>(case, 200, None, 1.0, WeightKind::Kernel);
    let x = spec.particles().unwrap().positions().to_vec();
    let exact = case.exact::<f64>(spec.gravity());
    let (h, q): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(&bottom)
        .map(|(x, z)| exact.at(x, z, &0.0))
        .unzip();
    let run = with_model(
        Scheme::Fwb,
        &spec,
        bottom,
        HllDavis,
        RunTo { h, q, t_end: 600.0 },
    )
    .unwrap();
    eprintln!(
        "G3 from exact: max|Δh| {:e}, max|Δq| {:e}",
        run.max_surface_change(),
        run.max_discharge_change()
    );
    assert!(run.failure.is_none());
    assert!(run.max_surface_change() <= 1e-12);
    assert!(run.max_discharge_change() <= 1e-12);
}

/// One evaluation at the exact G3 state at 113 bits: the residual is round-off.
#[cfg(feature = "mpfr")]
#[test]
fn g3_exact_state_residual_at_113_bits() {
    let case = PaperCase::G3;
    for ratio in [Quad::one(), Quad::from_ratio(13, 10)] {
        let (spec, bottom, ..) = case_setup::<Quad>(case, 200, None, ratio, WeightKind::Kernel);
        let x = spec.particles().unwrap().positions().to_vec();
        let exact = case.exact::<Quad>(spec.gravity());
        assert!(matches!(exact, ExactCase::Steady(_)));
        let (h, q): (Vec<Quad>, Vec<Quad>) = x
            .iter()
            .zip(&bottom)
            .map(|(x, z)| exact.at(x, z, &Quad::zero()))
            .unzip();
        struct Residual(Vec<Quad>, Vec<Quad>);
        impl Job<Quad> for Residual {
            type Output = (Quad, Quad);
            fn run<O: SpatialOperator<Quad, Geometry = Line>>(
                self,
                model: ShallowWater<Quad, O>,
            ) -> (Quad, Quad) {
                let mut sim = Simulation::new(
                    model,
                    self.0,
                    Some([self.1]),
                    Quad::from_ratio(1, 2),
                    Integrator::Euler,
                )
                .unwrap();
                sim.residual()
            }
        }
        let (dh, dq) = with_model(Scheme::Fwb, &spec, bottom, HllDavis, Residual(h, q)).unwrap();
        eprintln!("G3 exact residual at 113 bits: max|dh/dt| {dh}, max|dq/dt| {dq}");
        let bound = Quad::parse_decimal("1e-28").unwrap();
        assert!(dh <= bound && dq <= bound, "{dh} {dq}");
    }
}

#[test]
fn lake_at_rest_is_kept() {
    for ratio in [1.0, 1.3] {
        let run = run_case(
            PaperCase::LakeAtRest,
            Scheme::Fwb,
            200,
            None,
            ratio,
            WeightKind::Kernel,
        );
        eprintln!("lake at rest ℓ/Δx = {ratio}: max|u| {:e}", run.max_u);
        assert!(run.failure.is_none());
        assert!(run.max_u <= 1e-13 && run.max_surface_change() <= 1e-13);
        assert!(run.relative_mass_change() <= 1e-13);
    }
}

#[test]
fn g2_is_stable_and_as_accurate_as_the_paper() {
    let q = 0.18;
    for ratio in [1.0, 1.3] {
        let run = run_case(
            PaperCase::G2,
            Scheme::Fwb,
            200,
            None,
            ratio,
            WeightKind::Kernel,
        );
        let paper = run_case(
            PaperCase::G2,
            Scheme::Paper,
            200,
            None,
            ratio,
            WeightKind::Kernel,
        );
        let (e, p) = (discharge_l2(&run, &q), discharge_l2(&paper, &q));
        eprintln!("G2 ℓ/Δx = {ratio}: discharge L2 {e:e}, paper's scheme {p:e}");
        assert!(run.failure.is_none());
        assert!((e - p).abs() <= 0.25 * p, "{e:e} against {p:e}");
    }
}

#[test]
fn flat_bottom_dam_break_equals_the_paper_scheme() {
    for ratio in [1.0, 1.3] {
        let fwb = run_case(
            PaperCase::DamBreak,
            Scheme::Fwb,
            200,
            None,
            ratio,
            WeightKind::Kernel,
        );
        let paper = run_case(
            PaperCase::DamBreak,
            Scheme::Paper,
            200,
            None,
            ratio,
            WeightKind::Kernel,
        );
        assert_eq!(fwb.steps, paper.steps);
        let dh = (0..fwb.h.len())
            .map(|i| (fwb.h[i] - paper.h[i]).abs())
            .fold(0.0, f64::max);
        let dq = (0..fwb.q.len())
            .map(|i| (fwb.q[i] - paper.q[i]).abs())
            .fold(0.0, f64::max);
        eprintln!("dam break ℓ/Δx = {ratio}: max|Δh| {dh:e}, max|Δq| {dq:e}");
        assert!(dh <= 1e-13 && dq <= 1e-13, "{dh:e} {dq:e}");
    }
}

/// Mass is conserved to round-off with walls, for a moving flow over the paper's bottom.
#[test]
fn mass_is_conserved_with_walls() {
    for weights in WeightKind::ALL {
        let (spec, bottom, h, _) = case_setup::<f64>(
            PaperCase::LakeAtRest,
            200,
            Some((7, wbsph::sph::VolumeKind::Voronoi)),
            1.0,
            weights,
        );
        let x = spec.particles().unwrap().positions().to_vec();
        let h: Vec<f64> = h
            .iter()
            .zip(&x)
            .map(|(h, x)| h + 0.1 * (-(x - 12.0) * (x - 12.0)).exp())
            .collect();
        let q = vec![0.0; h.len()];
        let run = with_model(
            Scheme::Fwb,
            &spec,
            bottom,
            HllDavis,
            RunTo { h, q, t_end: 100.0 },
        )
        .unwrap();
        eprintln!(
            "moving flow, {weights} weights: mass change {:e}",
            run.relative_mass_change()
        );
        assert!(run.failure.is_none());
        assert!(run.relative_mass_change() <= 1e-13);
    }
}

/// With corrected weights on jittered particles, G3 is also exact in q.
#[test]
fn g3_on_jittered_particles_with_corrected_weights() {
    let run = run_case(
        PaperCase::G3,
        Scheme::Fwb,
        200,
        Some((7, wbsph::sph::VolumeKind::Voronoi)),
        1.0,
        WeightKind::Corrected,
    );
    let l2 = discharge_l2(&run, &4.42);
    let (min, max) = head(&run, &9.81);
    eprintln!(
        "G3 jittered corrected: discharge L2 {l2:e}, head spread {:e}",
        max - min
    );
    assert!(run.failure.is_none());
    assert!(l2 <= 1e-12 && max - min <= 1e-12);
}

/// sph-fwb works with every flux (and both weight kinds on jittered particles): the lake at
/// rest is kept to round-off for 50 s, and G3 from rest reaches the exact discharge with a
/// constant Bernoulli head and the exact depth by t = 600 s (N = 100).
#[test]
fn every_flux_works_in_sph_fwb() {
    use wbsph::sph::VolumeKind;
    for kind in FluxKind::ALL {
        wbsph::riemann::with_flux!(kind, flux => {
            for (jitter, weights) in [
                (None, WeightKind::Kernel),
                (Some((7, VolumeKind::Voronoi)), WeightKind::Corrected),
            ] {
                let (spec, bottom, h, q) =
                    case_setup::<f64>(PaperCase::LakeAtRest, 100, jitter, 1.0, weights);
                let lake = with_model(Scheme::Fwb, &spec, bottom, flux, RunTo { h, q, t_end: 50.0 })
                    .unwrap();
                assert!(lake.failure.is_none() && lake.max_u <= 1e-13, "{kind} {weights}: {:e}", lake.max_u);
            }
            let (spec, bottom, h, q) =
                case_setup::<f64>(PaperCase::G3, 100, None, 1.0, WeightKind::Kernel);
            let g3 = with_model(Scheme::Fwb, &spec, bottom, flux, RunTo { h, q, t_end: 600.0 })
                .unwrap();
            let l2 = discharge_l2(&g3, &4.42);
            let (min, max) = head(&g3, &9.81);
            let depth = depth_error(PaperCase::G3, &g3);
            eprintln!(
                "G3 sph-fwb {kind}, N = 100: discharge L2 {l2:e}, head spread {:e}, depth error {depth:e}",
                max - min
            );
            assert!(g3.failure.is_none(), "{kind}");
            assert!(l2 <= 1e-12 && max - min <= 1e-12 && depth <= 1e-12, "{kind}");
        });
    }
}
