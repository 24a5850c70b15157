//! Criterion benchmarks of whole time steps and whole runs: a step per particle in f64 and
//! at 113 bits, the N-scaling sweep 10² … 10⁶, G3 to t = 600 s, and the lake at rest at 113
//! bits; every flux in both its forms; the pair build. Run: `cargo bench --bench steps`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use wbsph::prelude::*;
use wbsph::riemann::{with_flux, Flux, FluxScratch};
use wbsph::swe::PaperCase;

/// G3 from rest with `n` particles (HLL, cubic, ℓ = Δx, CFL 0.5, Euler), after `warm` steps.
fn g3<T: Real>(n: usize, warm: usize) -> Simulation<T, HybridSph<T, HllDavis>> {
    let case = PaperCase::G3;
    let model = case
        .spec::<T>(n)
        .build(&case.topography(), &CubicSpline, HllDavis)
        .unwrap();
    let x = model.positions().to_vec();
    let (h, q) = case.initial_state(&x, model.bottom());
    let mut sim =
        Simulation::new(model, h, Some([q]), T::from_ratio(1, 2), Integrator::Euler).unwrap();
    let end = T::from_int(600);
    for _ in 0..warm {
        sim.advance(&end).unwrap();
    }
    sim
}

fn fluxes<T: Real>(c: &mut Criterion, name: &str) {
    let g = T::from_ratio(981, 100);
    let l = State::from_depth_velocity(T::from_ratio(3, 2), T::from_ratio(1, 3));
    let r = State::from_depth_velocity(T::from_ratio(1, 2), T::from_ratio(-1, 7));
    let mut group = c.benchmark_group(format!("fluxes/{name}"));
    for kind in FluxKind::ALL {
        with_flux!(kind, f => {
            group.bench_function(BenchmarkId::new("value", kind), |b| {
                b.iter(|| f.flux(black_box(&l), black_box(&r), &g))
            });
            let mut scratch = FluxScratch::new();
            let mut out = Flux::zero();
            group.bench_function(BenchmarkId::new("in-place", kind), |b| {
                b.iter(|| f.flux_into(black_box(&l), black_box(&r), &g, &mut scratch, &mut out))
            });
        });
    }
    group.finish();
}

fn step<T: Real>(c: &mut Criterion, name: &str, counts: &[usize]) {
    let mut group = c.benchmark_group(format!("step/{name}"));
    for &n in counts {
        if n >= 100_000 {
            group.sample_size(10);
        }
        let mut sim = g3::<T>(n, 10);
        // Far away: criterion takes as many steps as it likes.
        let end = T::from_int(1_000_000_000);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter(|| sim.advance(black_box(&end)).unwrap())
        });
    }
    group.finish();
}

fn whole_runs(c: &mut Criterion) {
    let mut group = c.benchmark_group("runs");
    group.sample_size(10);
    group.bench_function("g3/f64/N=200/t=600", |b| {
        b.iter(|| {
            let mut sim = g3::<f64>(200, 0);
            sim.run_until(&600.0, |_| Ok(())).unwrap();
            sim.steps()
        })
    });
    // Figure 1 at 113 bits, 10 of its 600 simulated seconds (354 steps): the full run is
    // 60 × this.
    #[cfg(feature = "mpfr")]
    group.bench_function("lake_at_rest/quad/N=200/t=10", |b| {
        b.iter(|| {
            let model = ModelSpec::uniform(Quad::zero(), Quad::from_int(25), 200)
                .build(
                    &Topography::paper_sine_exponential(),
                    &CubicSpline,
                    HllDavis,
                )
                .unwrap();
            let h = model.lake_at_rest_depth(&Quad::from_ratio(1, 2)).unwrap();
            let mut sim =
                Simulation::new(model, h, None, Quad::from_ratio(1, 2), Integrator::Euler).unwrap();
            sim.run_until(&Quad::from_int(10), |_| Ok(())).unwrap();
            sim.steps()
        })
    });
    group.finish();
}

/// The neighbour-pair build: one sweep over sorted positions, O(N · neighbours).
fn pair_build(c: &mut Criterion) {
    let mut group = c.benchmark_group("build_pairs/f64");
    group.sample_size(10);
    for n in [1_000usize, 10_000, 100_000, 1_000_000] {
        let particles = Particles::<f64>::uniform(&0.0, &25.0, n).unwrap();
        let cloud = Cloud::without_ghosts(&particles);
        let ell = 25.0 / n as f64;
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter(|| wbsph::sph::build_pairs(black_box(&cloud), &CubicSpline, &ell).len())
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    fluxes::<f64>(c, "f64");
    #[cfg(feature = "mpfr")]
    fluxes::<Quad>(c, "quad");
    step::<f64>(
        c,
        "f64",
        &[100, 200, 1_000, 10_000, 20_000, 100_000, 1_000_000],
    );
    #[cfg(feature = "mpfr")]
    step::<Quad>(c, "quad", &[200]);
    whole_runs(c);
    pair_build(c);
}

criterion_group!(steps, benches);
criterion_main!(steps);
