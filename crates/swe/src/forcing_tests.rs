//! Sides forced by time series: the series' interpolation and errors, the stage times, a
//! constant hydrograph against the constant inflow (the same bits), a lake at rest under
//! level sides (round-off, in f64 and at 113 bits), a level's ghosts at the stage's time, and
//! a forced run resumed halfway giving the uninterrupted run's bits.

use crate::*;
use wbsph_kernels::KernelKind;
use wbsph_real::Real;
use wbsph_riemann::HllDavis;
use wbsph_sph::HybridSph;

fn series<T: Real>(rows: &[(&str, &str)]) -> TimeSeries<T> {
    let parse = |s: &str| T::parse_decimal(s).unwrap();
    TimeSeries::new(rows.iter().map(|(t, v)| (parse(t), parse(v))).collect()).unwrap()
}

/// v(t) is each row's value at its time, the chord between rows, and held beyond the ends;
/// at the type's precision: the midpoint of 0.1 and 0.3 is 0.2 within 2 ε (two roundings of
/// the chord's terms and the decimals' own).
fn interpolates<T: Real>() {
    let s = series::<T>(&[("0", "0.1"), ("1", "0.3"), ("3", "-0.1")]);
    let parse = |s: &str| T::parse_decimal(s).unwrap();
    assert!(s.at(&parse("0")) == parse("0.1"));
    assert!(s.at(&parse("1")) == parse("0.3"));
    assert!(s.at(&parse("3")) == parse("-0.1"));
    assert!(s.at(&parse("-5")) == parse("0.1"));
    assert!(s.at(&parse("7")) == parse("-0.1"));
    let mid = s.at(&parse("0.5"));
    let bound = T::epsilon() * T::from_int(2) * parse("0.2");
    assert!((mid - parse("0.2")).abs() <= bound);
    // Halfway down the second segment: 0.3 − ½·0.4 = 0.1.
    let down = s.at(&parse("2"));
    assert!((down - parse("0.1")).abs() <= T::epsilon() * T::from_int(4) * parse("0.3"));
}

#[test]
fn series_interpolate_f64() {
    interpolates::<f64>();
}

#[cfg(feature = "mpfr")]
#[test]
fn series_interpolate_quad() {
    interpolates::<wbsph_real::Quad>();
}

#[test]
fn bad_series_name_the_row_and_value() {
    let e = TimeSeries::<f64>::new(vec![]).unwrap_err();
    assert!(e.to_string().contains("no rows"), "{e}");
    let e = TimeSeries::new(vec![(0.0, 1.0), (2.0, 1.0), (1.0, 2.0)]).unwrap_err();
    assert_eq!(e.row, 2);
    assert!(e.to_string().contains("t = 1 does not follow t = 2"), "{e}");
    let e = TimeSeries::new(vec![(0.0, 1.0), (0.0, 2.0)]).unwrap_err();
    assert_eq!(e.row, 1);
    let e = TimeSeries::new(vec![(0.0, 1.0), (1.0, f64::NAN)]).unwrap_err();
    assert!(e.to_string().contains("row 1: value = NaN"), "{e}");
    let e = TimeSeries::new(vec![(f64::INFINITY, 1.0)]).unwrap_err();
    assert!(e.to_string().contains("row 0: t = inf"), "{e}");
}

#[test]
fn stage_times_follow_the_stages() {
    assert_eq!(Integrator::Euler.stage_times(), vec![(0, 1)]);
    assert_eq!(Integrator::SspRk2.stage_times(), vec![(0, 1), (1, 1)]);
    assert_eq!(
        Integrator::SspRk3.stage_times(),
        vec![(0, 1), (1, 1), (1, 2)]
    );
}

/// A bumpy bottom on [0, 1] that reaches both sides, so the ghosts' bottoms differ from
/// their anchors'.
fn bumps(x: f64) -> f64 {
    0.2 * (1.0 + (7.0 * x).sin()) + if (0.3..0.45).contains(&x) { 0.1 } else { 0.0 }
}

fn model<T: Real>(
    n: usize,
    sides: (Boundary<T>, Boundary<T>),
    z: fn(f64) -> f64,
) -> ShallowWater<T, HybridSph<T, HllDavis>> {
    let spec = ModelSpec::uniform(T::zero(), T::one(), n).with_boundaries(sides.0, sides.1);
    let x = (0..n).map(|i| (i as f64 + 0.5) / n as f64);
    let bottom = x.map(|x| T::from_f64_rounded(z(x))).collect();
    spec.build_with_bottom(bottom, &KernelKind::Cubic, HllDavis)
        .unwrap()
}

fn run<T: Real>(
    model: ShallowWater<T, HybridSph<T, HllDavis>>,
    h: Vec<T>,
    q: Vec<T>,
    integrator: Integrator,
    t_end: &T,
) -> Simulation<T, HybridSph<T, HllDavis>> {
    let mut sim = Simulation::new(model, h, Some([q]), T::from_ratio(1, 2), integrator).unwrap();
    sim.run_until(t_end, |_| Ok(())).unwrap();
    sim
}

/// A hydrograph of one row is the constant inflow: the same bits after 40 steps of SSP-RK3
/// (whose stages read the series at t, t + Δt and t + Δt/2).
#[test]
fn constant_hydrograph_is_the_inflow() {
    let q_b = 0.37;
    let constant = TimeSeries::constant(q_b).unwrap();
    let sides = |left| (left, Boundary::Outflow { depth: 1.0 });
    let h = vec![1.0; 60];
    let q = vec![0.0; 60];
    let t_end = 0.05;
    let a = run(
        model(60, sides(Boundary::Inflow { discharge: q_b }), bumps),
        h.clone(),
        q.clone(),
        Integrator::SspRk3,
        &t_end,
    );
    let forced = model(
        60,
        sides(Boundary::Hydrograph {
            discharge: constant,
        }),
        bumps,
    );
    assert!(forced.is_forced());
    let b = run(forced, h, q, Integrator::SspRk3, &t_end);
    assert!(a.steps() > 10);
    assert_eq!(a.depth(), b.depth());
    assert_eq!(a.discharge(), b.discharge());
}

/// Level sides at the lake's level keep the lake at rest over a bottom that reaches both
/// sides: max |u| ≤ 64 ε after 200 steps (the scheme's own round-off; the paper's Figure 1
/// reaches 1e-15 in f64).
fn lake_under_level_sides<T: Real>() {
    // Above the bottom's top (0.5) everywhere.
    let level = T::one();
    let side = || Boundary::Level {
        level: TimeSeries::new(vec![(T::zero(), level.clone()), (T::one(), level.clone())])
            .unwrap(),
    };
    let m = model::<T>(50, (side(), side()), bumps);
    let h = m.lake_at_rest_depth(&level).unwrap();
    let q = vec![T::zero(); h.len()];
    let mut sim =
        Simulation::new(m, h, Some([q]), T::from_ratio(1, 2), Integrator::SspRk2).unwrap();
    for _ in 0..200 {
        sim.advance(&T::from_int(100)).unwrap();
    }
    let u = sim.diagnostics().max_abs_velocity;
    assert!(u <= T::epsilon() * T::from_int(64), "max |u| = {u}");
}

#[test]
fn lake_at_rest_under_level_sides_f64() {
    lake_under_level_sides::<f64>();
}

#[cfg(feature = "mpfr")]
#[test]
fn lake_at_rest_under_level_sides_quad() {
    lake_under_level_sides::<wbsph_real::Quad>();
}

/// A level side's ghosts take h_b = H_b(t) − Z_g at the time they are filled, over each
/// ghost's own bottom, with the anchor's outgoing invariant (on the left u_b − 2 c_b =
/// u_n − 2 c_n); a supercritical anchor leaves the ghosts copies of their sources.
#[test]
fn level_ghosts_follow_the_series() {
    let level = TimeSeries::new(vec![(0.0, 1.0), (2.0, 1.5)]).unwrap();
    let m = model(20, (Boundary::Level { level }, Boundary::Wall), |x| 0.1 * x);
    let n = m.operator().cloud().len();
    let real = m.operator().cloud().real();
    let (h, q) = (0.8, 0.3);
    let g = 9.81f64;
    for (t, expected) in [(0.0, 1.0), (1.0, 1.25), (5.0, 1.5)] {
        let (mut hc, mut qc) = (vec![h; n], vec![q; n]);
        m.fill_ghosts(&t, &mut hc, core::slice::from_mut(&mut qc));
        for ghost in 0..real.start {
            let z = m.cloud_bottom()[ghost];
            assert!((hc[ghost] - (expected - z)).abs() <= 4.0 * f64::EPSILON);
            let invariant = |h: f64, q: f64| q / h - 2.0 * (g * h).sqrt();
            assert!((invariant(hc[ghost], qc[ghost]) - invariant(h, q)).abs() < 1e-13);
        }
    }
    // Supercritical anchor: the ghosts copy their sources.
    let (mut hc, mut qc) = (vec![h; n], vec![5.0; n]);
    m.fill_ghosts(&1.0, &mut hc, core::slice::from_mut(&mut qc));
    assert!((0..real.start).all(|k| hc[k] == h && qc[k] == 5.0));
}

/// A run forced by a rising level, saved at t = 0.1 and resumed from that state, ends at
/// t = 0.3 with the bits of the run that went on (the stage times come from the resumed time).
#[test]
fn forced_run_resumes_exactly() {
    let level = || Boundary::Level {
        level: TimeSeries::new(vec![(0.0, 1.0), (0.05, 1.08), (0.2, 1.02)]).unwrap(),
    };
    let m = model(80, (level(), Boundary::Transmissive), bumps);
    let h = m.lake_at_rest_depth(&1.0).unwrap();
    let q = vec![0.0; h.len()];
    let mass_at_rest: f64 = h.iter().sum::<f64>() / 80.0;
    let half = run(m.clone(), h, q, Integrator::SspRk2, &0.1);
    let mut went_on = half.clone();
    went_on.run_until(&0.3, |_| Ok(())).unwrap();
    let [q_half] = half.discharge();
    let mut resumed = Simulation::resume(
        m,
        half.depth().to_vec(),
        [q_half.to_vec()],
        half.initial_free_surface().to_vec(),
        *half.time(),
        half.steps(),
        0.5,
        Integrator::SspRk2,
    )
    .unwrap();
    resumed.run_until(&0.3, |_| Ok(())).unwrap();
    assert!(went_on.steps() > half.steps() + 10);
    assert_eq!(resumed.depth(), went_on.depth());
    assert_eq!(resumed.discharge(), went_on.discharge());
    // The raised level let water in.
    let grown = half.diagnostics().mass / mass_at_rest - 1.0;
    assert!(grown > 1e-3, "mass grew by {grown:e}");
}
