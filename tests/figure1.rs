//! The paper's Figure 1 in full: Z = 0.4 e^{sin x − 1}, h + Z = 0.5, u = 0, 200 particles on
//! [0, 25], walls, cubic spline with ℓ = Δx, HLL, CFL 0.5, explicit Euler, t = 600 s.
//!
//! Bounds: the paper reports max|u| ≈ 1e-15 in f64 and ≈ 1e-33 in quadruple precision; we
//! require 1e-13 and 1e-30 (the bounds: ~100× and ~1000× the paper's figure, i.e.
//! a few hundred ε of the type times the problem's scale √(gH) ≈ 2.2 m/s, which is the size
//! round-off reaches over 21 262 steps). Measured: 1.95e-15 and 2.50e-33; the double-word
//! below.

use wbsph::prelude::*;

struct Outcome {
    max_u: f64,
    max_deviation: f64,
    mass_drift: f64,
    steps: u64,
}

fn figure1<T: Real>() -> Outcome {
    let spec = ModelSpec::uniform(T::zero(), T::from_int(25), 200)
        .with_boundaries(Boundary::Wall, Boundary::Wall);
    let model = spec
        .build(
            &Topography::paper_sine_exponential(),
            &CubicSpline,
            HllDavis,
        )
        .unwrap();
    let level = T::from_ratio(1, 2);
    let h = model.lake_at_rest_depth(&level).unwrap();
    let mut sim = Simulation::new(model, h, None, T::from_ratio(1, 2), Integrator::Euler).unwrap();
    let mass0 = sim.diagnostics().mass;
    sim.run_until(&T::from_int(600), |_| Ok(())).unwrap();
    let z = sim.model().bottom().to_vec();
    let max_deviation = sim
        .depth()
        .iter()
        .zip(&z)
        .map(|(h, z)| (h.clone() + z - &level).abs())
        .fold(T::zero(), T::max);
    let d = sim.diagnostics();
    Outcome {
        max_u: d.max_abs_velocity.as_f64(),
        max_deviation: max_deviation.as_f64(),
        mass_drift: ((d.mass - &mass0) / mass0).abs().as_f64(),
        steps: sim.steps(),
    }
}

#[test]
fn lake_at_rest_600_s_in_f64() {
    let o = figure1::<f64>();
    assert_eq!(o.steps, 21262, "Δt = 0.5 Δx/√(g·0.5)");
    assert!(o.max_u <= 1e-13, "max|u| = {:e}", o.max_u);
    assert!(
        o.max_deviation <= 1e-13,
        "max|H - 0.5| = {:e}",
        o.max_deviation
    );
    // Mass: each step adds at most a few ε of rounding (walls pass no mass).
    assert!(
        o.mass_drift <= 1e-13,
        "relative mass drift {:e}",
        o.mass_drift
    );
}

/// max|u|, max|H − 0.5| and the relative mass drift of `o` each at most `bound`.
fn assert_within(o: &Outcome, bound: f64) {
    assert_eq!(o.steps, 21262);
    assert!(o.max_u <= bound, "max|u| = {:e}", o.max_u);
    assert!(
        o.max_deviation <= bound,
        "max|H - 0.5| = {:e}",
        o.max_deviation
    );
    assert!(
        o.mass_drift <= bound,
        "relative mass drift {:e}",
        o.mass_drift
    );
}

#[cfg(feature = "mpfr")]
#[test]
fn lake_at_rest_600_s_at_113_bits() {
    assert_within(&figure1::<Quad>(), 1e-30);
}

/// The double-word (106 bits, each operation within 3–15 · 2⁻¹⁰⁶): the bound 1e-29,
/// about 800 u² (u² = 2⁻¹⁰⁶ ≈ 1.2e-32) for the round-off of 21 262 steps, as the f64 and
/// 113-bit bounds are for theirs. Measured: 1.05e-31.
#[test]
fn lake_at_rest_600_s_in_double_word() {
    assert_within(&figure1::<Dd>(), 1e-29);
}
