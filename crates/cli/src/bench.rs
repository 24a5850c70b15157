//! `wbsph bench`: particle updates per second of whole time steps, per configuration, and
//! the 113-bit/f64 cost ratio measured in the same run. (Criterion benchmarks of the parts
//! are under `benches/`.)

use crate::error::CliError;
use std::time::{Duration, Instant};
use wbsph::kernels::KernelKind;
use wbsph::real::Real;
use wbsph::riemann::HllDavis;
use wbsph::swe::{Integrator, PaperCase, Simulation};

/// One configuration's result.
#[derive(Debug, Clone)]
pub struct Measurement {
    /// What ran.
    pub label: String,
    /// Particles.
    pub particles: usize,
    /// Steps timed.
    pub steps: u64,
    /// Particle updates (one particle, one Euler step) per second.
    pub updates_per_second: f64,
}

/// Times Euler steps of G3 (from rest: a moving flow) with `particles` particles until
/// `budget` has passed (at least 3 steps).
fn measure<T: Real>(
    label: &str,
    particles: usize,
    kernel: KernelKind,
    ratio: T,
    threads: usize,
    budget: Duration,
) -> Result<Measurement, CliError> {
    let case = PaperCase::G3;
    let spec = case.spec::<T>(particles).with_smoothing_ratio(ratio);
    let bottom = spec.bottom_at_particles(&case.topography())?;
    let support = wbsph::kernels::Kernel::support::<T>(&kernel);
    let model = spec.build_operator(bottom, &support, |cloud, ell, g| {
        let op = wbsph::sph::HybridSph::new(cloud, &kernel, ell, HllDavis, g)?;
        Ok(if threads > 1 {
            op.parallel_above(4096)
        } else {
            op
        })
    })?;
    let (h, q) = case.initial_state(model.particles().positions(), model.bottom());
    let mut sim = Simulation::new(model, h, Some(q), T::from_ratio(1, 2), Integrator::Euler)?;
    let end = T::from_int(1_000_000_000); // never reached: the budget stops the loop
    sim.advance(&end)?; // warm-up
    let clock = Instant::now();
    let mut steps = 0u64;
    while steps < 3 || clock.elapsed() < budget {
        sim.advance(&end)?;
        steps += 1;
    }
    let seconds = clock.elapsed().as_secs_f64();
    Ok(Measurement {
        label: label.to_owned(),
        particles,
        steps,
        updates_per_second: steps as f64 * particles as f64 / seconds,
    })
}

fn in_pool<R: Send>(threads: usize, body: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
        .install(body)
}

/// Runs the configurations and prints a table; returns the measurements.
pub fn bench(budget: Duration, largest: usize) -> Result<Vec<Measurement>, CliError> {
    let mut all = Vec::new();
    let mut push = |m: Measurement| {
        println!(
            "{:<48} N = {:>8}  {:>8} steps  {:>10.3e} particle-updates/s",
            m.label, m.particles, m.steps, m.updates_per_second
        );
        all.push(m);
    };
    let cubic = KernelKind::Cubic;
    push(measure::<f64>(
        "f64, cubic, l = dx, HLL",
        200,
        cubic,
        1.0,
        1,
        budget,
    )?);
    push(measure::<f64>(
        "f64, cubic, l = dx, HLL",
        20_000,
        cubic,
        1.0,
        1,
        budget,
    )?);
    push(measure::<wbsph::real::Quad>(
        "113 bits (Quad), cubic, l = dx, HLL",
        200,
        cubic,
        wbsph::real::Quad::from_int(1),
        1,
        budget,
    )?);
    for (ratio, name) in [(1.3, "1.3"), (2.0, "2")] {
        push(measure::<f64>(
            &format!("f64, cubic, l = {name} dx, HLL"),
            20_000,
            cubic,
            ratio,
            1,
            budget,
        )?);
    }
    let mut n = 100;
    while n <= largest {
        push(measure::<f64>(
            "f64, cubic, l = dx, HLL (N-scaling)",
            n,
            cubic,
            1.0,
            1,
            budget,
        )?);
        n *= 10;
    }
    for threads in [1, 2] {
        let m = in_pool(threads, || {
            measure::<f64>(
                &format!("f64, cubic, l = dx, HLL, {threads} thread(s)"),
                100_000,
                cubic,
                1.0,
                threads,
                budget,
            )
        })?;
        push(m);
    }
    let f64_200 = all[0].updates_per_second;
    let quad_200 = all[2].updates_per_second;
    println!(
        "113-bit / f64 cost per particle update at N = 200: {:.1}",
        f64_200 / quad_200
    );
    let t1 = all[all.len() - 2].updates_per_second;
    let t2 = all[all.len() - 1].updates_per_second;
    println!("2 threads / 1 thread at N = 100000: {:.2}", t2 / t1);
    Ok(all)
}
