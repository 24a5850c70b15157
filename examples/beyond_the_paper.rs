//! The two extensions past the paper as library calls:
//! - corrected pair weights keep the lake at rest on particles jittered by ±30 % of the
//!   spacing (the paper's weights do not), in f64 and at 113 bits;
//! - sph-fwb keeps the moving steady state G3 exactly in q.
//!
//! `cargo run --release --example beyond_the_paper`

use wbsph::prelude::*;
use wbsph::swe::PaperCase;

/// max|u| of the lake at rest after `seconds` on jittered particles with `weights`.
fn jittered_lake<T: Real>(weights: WeightKind, seconds: i64) -> T {
    let case = PaperCase::LakeAtRest;
    let spec = case
        .spec::<T>(200)
        .with_jitter(T::from_ratio(3, 10), 7, VolumeKind::Voronoi)
        .with_weights(weights);
    let bottom = spec.bottom_at_particles(&case.topography()).unwrap();
    // Any pair operator: here the division-free pairwise source (sph-hu).
    let model = spec
        .build_pairwise(bottom, &CubicSpline, |cloud, pairs, g| {
            Ok(PairOperator::with_pairs(
                cloud,
                pairs,
                SphHu::new(HllDavis),
                g,
            )?)
        })
        .unwrap();
    let h = model.lake_at_rest_depth(&T::from_ratio(1, 2)).unwrap();
    let mut sim = Simulation::new(model, h, None, T::from_ratio(1, 2), Integrator::Euler).unwrap();
    sim.run_until(&T::from_int(seconds), |_| Ok(())).unwrap();
    sim.diagnostics().max_abs_velocity
}

fn main() {
    for weights in WeightKind::ALL {
        let u: f64 = jittered_lake(weights, 60);
        println!("lake at rest, ±30 % jitter, {weights} weights, f64, t = 60 s: max|u| = {u:.2e}");
    }
    let u: Quad = jittered_lake(WeightKind::Corrected, 60);
    println!(
        "lake at rest, ±30 % jitter, corrected weights, 113 bits: max|u| = {:.2e}",
        u.as_f64()
    );

    let case = PaperCase::G3;
    let model = case
        .spec::<f64>(200)
        .build_pairwise(
            case.spec::<f64>(200)
                .bottom_at_particles(&case.topography())
                .unwrap(),
            &CubicSpline,
            |cloud, pairs, g| {
                let scheme = SphFwb::with(HllDavis, FwbParameters::default());
                Ok(PairOperator::with_pairs(cloud, pairs, scheme, g)?)
            },
        )
        .unwrap();
    let (h, q) = case.initial_state(model.positions(), model.bottom());
    let mut sim = Simulation::new(model, h, Some([q]), 0.5, Integrator::Euler).unwrap();
    sim.run_until(&600.0, |_| Ok(())).unwrap();
    let [q] = sim.discharge();
    let l2 = q.iter().map(|q| (q - 4.42).powi(2)).sum::<f64>().sqrt();
    println!("G3 with sph-fwb, t = 600 s: discharge L2 = {l2:.2e} (the paper's scheme: 9.6e-2)");
}
