//! Table 1's G3 entry for the SPH scheme in a few lines: subcritical flow over the bump,
//! 200 particles, t = 600 s, discharge errors against the exact q = 4.42.
//! The paper reports L2 = 9.83e-2 and L∞ = 2.74e-2.
//!
//! `cargo run --release --example table1_g3`

use wbsph::prelude::*;
use wbsph::swe::PaperCase;

fn main() {
    let case = PaperCase::G3;
    let model = case
        .spec::<f64>(200)
        .build(&case.topography(), &CubicSpline, HllDavis)
        .unwrap();
    let (h, q) = case.initial_state(model.positions(), model.bottom());
    let mut sim = Simulation::new(model, h, Some([q]), 0.5, Integrator::Euler).unwrap();
    sim.run_until(&600.0, |_| Ok(())).unwrap();
    let [q] = sim.discharge();
    let errors: Vec<f64> = q.iter().map(|q| q - 4.42).collect();
    let l2 = errors.iter().map(|e| e * e).sum::<f64>().sqrt();
    let linf = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    println!("G3, SPH: L2 = {l2:.3e} (paper 9.83e-2), L∞ = {linf:.3e} (paper 2.74e-2)");
}
