//! The paper's Figure 1 (lake at rest over Z = 0.4 e^{sin x − 1}) written once, generic over
//! the float type, and run in f32, f64, the double-word (106 bits), 113-bit and 200-bit MPFR.
//!
//! `cargo run --release --example lake_at_rest_generic`

use wbsph::prelude::*;
#[cfg(feature = "mpfr")]
use wbsph::real::with_precision;

/// max |u| after `seconds` of simulated time.
fn lake_at_rest<T: Real>(seconds: i64) -> T {
    let spec = ModelSpec::uniform(T::zero(), T::from_int(25), 200)
        .with_boundaries(Boundary::Wall, Boundary::Wall);
    let model = spec
        .build(
            &Topography::paper_sine_exponential(),
            &CubicSpline,
            HllDavis,
        )
        .expect("a valid model");
    let h = model
        .lake_at_rest_depth(&T::from_ratio(1, 2))
        .expect("h + Z = 0.5 > Z");
    let mut sim = Simulation::new(model, h, None, T::from_ratio(1, 2), Integrator::Euler)
        .expect("a valid initial state");
    sim.run_until(&T::from_int(seconds), |_| Ok(()))
        .expect("a stable run");
    sim.diagnostics().max_abs_velocity
}

fn main() {
    println!("f32:     max|u| = {:e}", lake_at_rest::<f32>(10));
    println!("f64:     max|u| = {:e}", lake_at_rest::<f64>(10));
    println!("dd:      max|u| = {:e}", lake_at_rest::<Dd>(10).hi());
    // MPFR's precisions need the feature `mpfr` (the default).
    #[cfg(feature = "mpfr")]
    {
        println!("Quad:    max|u| = {}", lake_at_rest::<Quad>(10));
        let wide = with_precision(200, || lake_at_rest::<MpDyn>(10).to_string()).expect("200 bits");
        println!("200 bit: max|u| = {wide}");
    }
}
