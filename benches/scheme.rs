//! Criterion benchmarks of the hot parts: one flux, one operator evaluation (per particle),
//! in f64 and at 113 bits. Run: `cargo bench --bench scheme`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use wbsph::prelude::*;
use wbsph::sph::SpatialOperator;

fn flux<T: Real>(c: &mut Criterion, name: &str) {
    let g = T::from_ratio(981, 100);
    let l = State::from_depth_velocity(T::from_ratio(3, 2), T::from_ratio(1, 3));
    let r = State::from_depth_velocity(T::from_ratio(1, 2), T::from_ratio(-1, 7));
    c.bench_function(&format!("flux_hll/{name}"), |b| {
        b.iter(|| HllDavis.flux(black_box(&l), black_box(&r), &g))
    });
}

fn evaluation<T: Real>(c: &mut Criterion, name: &str, particles: usize) {
    let spec = ModelSpec::uniform(T::zero(), T::from_int(25), particles).with_boundaries(
        Boundary::Inflow {
            discharge: T::from_ratio(442, 100),
        },
        Boundary::Outflow {
            depth: T::from_int(2),
        },
    );
    let model = spec
        .build(&Topography::goutal_maurel_bump(), &CubicSpline, HllDavis)
        .unwrap();
    let n = model.operator().cloud().len();
    let real = model.operator().cloud().real();
    let (mut h, mut q) = (vec![T::zero(); n], vec![T::zero(); n]);
    for (k, i) in real.enumerate() {
        h[i] = T::from_int(2) - &model.bottom()[k];
        q[i] = T::from_ratio(442, 100);
    }
    model.fill_ghosts(&T::zero(), &mut h, core::slice::from_mut(&mut q));
    let mut ws = model.operator().workspace();
    let mut group = c.benchmark_group(format!("evaluate/{name}"));
    group.throughput(Throughput::Elements(particles as u64));
    group.bench_function(format!("N={particles}"), |b| {
        b.iter(|| {
            model
                .operator()
                .evaluate(black_box(&h), [&q], model.cloud_bottom(), &mut ws)
        })
    });
    group.finish();
}

/// The parallel evaluation at N = 100 000 on 1 and 2 threads (same bits either way).
fn threads(c: &mut Criterion) {
    let particles = 100_000;
    let spec = ModelSpec::<f64>::uniform(0.0, 25.0, particles).with_boundaries(
        Boundary::Inflow { discharge: 4.42 },
        Boundary::Outflow { depth: 2.0 },
    );
    let model = spec
        .build(&Topography::goutal_maurel_bump(), &CubicSpline, HllDavis)
        .unwrap();
    let operator = model.operator().clone().parallel_above(1);
    let n = operator.cloud().len();
    let (mut h, mut q) = (vec![0.0; n], vec![0.0; n]);
    for (k, i) in operator.cloud().real().enumerate() {
        h[i] = 2.0 - model.bottom()[k];
        q[i] = 4.42;
    }
    model.fill_ghosts(&0.0, &mut h, core::slice::from_mut(&mut q));
    let mut group = c.benchmark_group("evaluate_threads/f64/N=100000");
    group.throughput(Throughput::Elements(particles as u64));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        // Made in the pool it evaluates in: room for that pool's tasks.
        let mut ws = pool.install(|| operator.evaluation());
        group.bench_function(format!("threads={threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    operator.evaluate(black_box(&h), [&q], model.cloud_bottom(), &mut ws)
                })
            })
        });
    }
    let serial = model.operator().clone().serial();
    let mut ws = serial.workspace();
    group.bench_function("serial", |b| {
        b.iter(|| serial.evaluate(black_box(&h), [&q], model.cloud_bottom(), &mut ws))
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    flux::<f64>(c, "f64");
    #[cfg(feature = "mpfr")]
    flux::<Quad>(c, "quad");
    evaluation::<f64>(c, "f64", 200);
    #[cfg(feature = "mpfr")]
    evaluation::<Quad>(c, "quad", 200);
    evaluation::<f64>(c, "f64", 20_000);
}

criterion_group!(scheme, benches, threads);
criterion_main!(scheme);
