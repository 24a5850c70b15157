//! `wbsph bench`: particle updates per second of whole time steps, per configuration, and
//! the 113-bit/f64 cost ratio measured in the same run. (Criterion benchmarks of the parts
//! are under `benches/`.)

use crate::error::CliError;
use std::time::{Duration, Instant};
use wbsph::kernels::KernelKind;
use wbsph::real::Real;
use wbsph::riemann::{FluxKind, HllDavis};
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
    /// Pair evaluations (one flux and its terms) per second.
    pub pairs_per_second: f64,
    /// Seconds to build the model (particles, ghosts, pairs, weights) and its first state.
    pub setup_seconds: f64,
}

/// A field of /proc/self/status in bytes (`VmHWM`: the peak resident set), or `None` where
/// the file is not there (not Linux).
pub fn resident_bytes(field: &str) -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    let kilobytes: f64 = line[field.len()..]
        .trim_start_matches(':')
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kilobytes * 1024.0)
}

/// Times Euler steps of LeVeque's perturbed lake in the plane (planar sph-hu, square
/// lattice, cubic spline, ℓ = 1.3 Δx, HLL) on a (2n) × n lattice, with the flux as
/// `wbsph run` takes it in the plane ([`FluxKind`], matched per pair): the loop timed is
/// the tool's own, not an instance of it only the bench builds.
fn measure_planar<T: Real>(
    label: &str,
    n: usize,
    budget: Duration,
) -> Result<Measurement, CliError> {
    use wbsph::sph::SphHu;
    use wbsph::swe::{PlanarCase, PlanarSpec};
    let case = PlanarCase::PerturbedLake;
    let built = Instant::now();
    let spec = PlanarSpec::lattice(
        (2 * n, n),
        T::from_ratio(13, 10),
        wbsph::sph::WeightKind::Kernel,
    );
    let model = spec.build(case, KernelKind::Cubic, SphHu::new(FluxKind::Hll))?;
    let pairs = model.operator().pairs().len();
    let particles = model.operator().cloud().real_len();
    let mut sim = model.into_simulation(case, T::from_ratio(1, 2), Integrator::Euler)?;
    let setup_seconds = built.elapsed().as_secs_f64();
    let end = T::from_int(1_000_000_000); // never reached: the budget stops the loop
    let step = || sim.advance(&end).map(drop);
    timed_steps((label, particles, pairs), setup_seconds, budget, step)
}

/// Times `step` (one time step a call) after one warm-up call, until `budget` has passed
/// and at least 3 steps ran: the rates of `particles` particles and `pairs` pairs a step.
fn timed_steps<E: Into<CliError>>(
    (label, particles, pairs): (&str, usize, usize),
    setup_seconds: f64,
    budget: Duration,
    mut step: impl FnMut() -> Result<(), E>,
) -> Result<Measurement, CliError> {
    step().map_err(Into::into)?; // warm-up
    let clock = Instant::now();
    let mut steps = 0u64;
    while steps < 3 || clock.elapsed() < budget {
        step().map_err(Into::into)?;
        steps += 1;
    }
    let seconds = clock.elapsed().as_secs_f64();
    Ok(Measurement {
        label: label.to_owned(),
        particles,
        steps,
        updates_per_second: steps as f64 * particles as f64 / seconds,
        pairs_per_second: steps as f64 * pairs as f64 / seconds,
        setup_seconds,
    })
}

fn planar_config(label: String, n: usize, threads: usize) -> Config {
    Box::new(move |budget| in_pool(threads, || measure_planar::<f64>(&label, n, budget)))
}

/// Times Euler steps of G3 (from rest: a moving flow) with `particles` particles until
/// `budget` has passed (at least 3 steps).
fn measure<T: Real>(
    label: &str,
    particles: usize,
    kernel: KernelKind,
    ratio: T,
    budget: Duration,
) -> Result<Measurement, CliError> {
    let case = PaperCase::G3;
    let built = Instant::now();
    let spec = case.spec::<T>(particles).with_smoothing_ratio(ratio);
    let bottom = spec.bottom_at_particles(&case.topography())?;
    let support = wbsph::kernels::Kernel::support::<T>(&kernel);
    let model = spec.build_operator(bottom, &support, |cloud, ell, g| {
        Ok(wbsph::sph::HybridSph::new(
            cloud,
            &kernel,
            ell,
            wbsph::sph::Sph::new(HllDavis),
            g,
        )?)
    })?;
    let (h, q) = case.initial_state(model.positions(), model.bottom());
    let pairs = model.operator().pairs().len();
    let mut sim = Simulation::new(model, h, Some([q]), T::from_ratio(1, 2), Integrator::Euler)?;
    let setup_seconds = built.elapsed().as_secs_f64();
    let end = T::from_int(1_000_000_000); // never reached: the budget stops the loop
    let step = || sim.advance(&end).map(drop);
    timed_steps((label, particles, pairs), setup_seconds, budget, step)
}

fn in_pool<R: Send>(threads: usize, body: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
        .install(body)
}

/// One configuration of the table: a measurement for a time budget.
type Config = Box<dyn Fn(Duration) -> Result<Measurement, CliError>>;

fn f64_config(label: String, particles: usize, ratio: f64, threads: usize) -> Config {
    Box::new(move |budget| {
        in_pool(threads, || {
            measure::<f64>(&label, particles, KernelKind::Cubic, ratio, budget)
        })
    })
}

/// Runs every configuration `rounds` times, round-robin (so that each is sampled at
/// several moments of a shared, noisy machine), and keeps each one's best rate: the ratios
/// printed compare bests measured in the same run. With `planar_largest`, first (so that
/// the process's peak resident set is its own) one planar lattice of about that many
/// particles, built and stepped once, its peak resident set per particle printed. Prints a
/// table; returns the bests.
pub fn bench(
    budget: Duration,
    largest: usize,
    rounds: usize,
    planar_largest: Option<usize>,
) -> Result<Vec<Measurement>, CliError> {
    if let Some(wanted) = planar_largest {
        let n = ((wanted as f64 / 2.0).sqrt().round() as usize).max(2);
        let m = measure_planar::<f64>(
            "2D f64, cubic, l = 1.3 dx, HLL (largest)",
            n,
            Duration::ZERO,
        )?;
        let peak = resident_bytes("VmHWM").map_or("unknown".to_owned(), |b| {
            format!("{:.0} bytes/particle", b / m.particles as f64)
        });
        println!(
            "{:<48} N = {:>8}  set-up {:.1} s, {} steps at {:.3e} particle-updates/s ({:.3e} pairs/s); peak resident set {peak}",
            m.label, m.particles, m.setup_seconds, m.steps, m.updates_per_second, m.pairs_per_second
        );
    }
    let mut configs: Vec<Config> = vec![
        f64_config("f64, cubic, l = dx, HLL".into(), 200, 1.0, 1),
        f64_config("f64, cubic, l = dx, HLL".into(), 20_000, 1.0, 1),
        Box::new(|budget| {
            let one = wbsph::real::Quad::from_int(1);
            let label = "113 bits (Quad), cubic, l = dx, HLL";
            measure::<wbsph::real::Quad>(label, 200, KernelKind::Cubic, one, budget)
        }),
        Box::new(|budget| {
            let one = wbsph::real::Dd::from_int(1);
            let label = "double-word (dd), cubic, l = dx, HLL";
            measure::<wbsph::real::Dd>(label, 200, KernelKind::Cubic, one, budget)
        }),
    ];
    for (ratio, name) in [(1.3, "1.3"), (2.0, "2")] {
        let label = format!("f64, cubic, l = {name} dx, HLL");
        configs.push(f64_config(label, 20_000, ratio, 1));
    }
    let mut n = 100;
    while n <= largest {
        configs.push(f64_config(
            "f64, cubic, l = dx, HLL (N-scaling)".into(),
            n,
            1.0,
            1,
        ));
        n *= 10;
    }
    for threads in [1, 2] {
        let label = format!("f64, cubic, l = dx, HLL, {threads} thread(s)");
        configs.push(f64_config(label, 100_000, 1.0, threads));
    }
    // The plane: N = 2n² particles, 10⁴ (always, for the ratios) up to `largest`.
    let planar_first = configs.len();
    for n in [71usize, 224, 707] {
        if n == 71 || 2 * n * n <= largest {
            configs.push(planar_config("2D f64, cubic, l = 1.3 dx, HLL".into(), n, 1));
        }
    }
    configs.push(Box::new(|budget| {
        let label = "2D 113 bits (Quad), cubic, l = 1.3 dx, HLL";
        measure_planar::<wbsph::real::Quad>(label, 71, budget)
    }));
    configs.push(Box::new(|budget| {
        let label = "2D double-word (dd), cubic, l = 1.3 dx, HLL";
        measure_planar::<wbsph::real::Dd>(label, 71, budget)
    }));
    for threads in [1, 2] {
        let label = format!("2D f64, cubic, l = 1.3 dx, HLL, {threads} thread(s)");
        configs.push(planar_config(label, 224, threads));
    }
    let mut best: Vec<Option<Measurement>> = vec![None; configs.len()];
    for _ in 0..rounds {
        for (config, best) in configs.iter().zip(&mut best) {
            let m = config(budget)?;
            if !best
                .as_ref()
                .is_some_and(|b| b.updates_per_second >= m.updates_per_second)
            {
                *best = Some(m);
            }
        }
    }
    let all: Vec<Measurement> = best.into_iter().flatten().collect();
    println!("best of {rounds} rounds, {budget:?} each:");
    for m in &all {
        println!(
            "{:<48} N = {:>8}  {:>8} steps  {:>10.3e} particle-updates/s  {:>10.3e} pairs/s",
            m.label, m.particles, m.steps, m.updates_per_second, m.pairs_per_second
        );
    }
    // The configurations' rates by label and size (each is in the list once).
    let rate = |label: &str, particles: usize| {
        (all.iter())
            .find(|m| m.label == label && m.particles == particles)
            .map_or(f64::NAN, |m| m.updates_per_second)
    };
    let f64_200 = rate("f64, cubic, l = dx, HLL", 200);
    println!(
        "cost per particle update at N = 200 against f64: 113 bits {:.1}, dd {:.1}",
        f64_200 / rate("113 bits (Quad), cubic, l = dx, HLL", 200),
        f64_200 / rate("double-word (dd), cubic, l = dx, HLL", 200)
    );
    let threads = |k: usize| rate(&format!("f64, cubic, l = dx, HLL, {k} thread(s)"), 100_000);
    println!(
        "2 threads / 1 thread at N = 100000: {:.2}",
        threads(2) / threads(1)
    );
    let planar = all[planar_first].particles;
    let f64_2d = all[planar_first].updates_per_second;
    let threaded = all[all.len() - 1].particles;
    let threads_2d = |k: usize| {
        rate(
            &format!("2D f64, cubic, l = 1.3 dx, HLL, {k} thread(s)"),
            threaded,
        )
    };
    println!(
        "2D: cost per particle update at N = {planar} against f64: 113 bits {:.1}, dd {:.1}; 2 threads / 1 thread at N = {threaded}: {:.2}",
        f64_2d / rate("2D 113 bits (Quad), cubic, l = 1.3 dx, HLL", planar),
        f64_2d / rate("2D double-word (dd), cubic, l = 1.3 dx, HLL", planar),
        threads_2d(2) / threads_2d(1)
    );
    Ok(all)
}
