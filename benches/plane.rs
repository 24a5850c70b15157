//! Criterion benchmarks of the planar pair loop (#15): one evaluation of planar sph-hu on
//! LeVeque's perturbed lake (a square lattice, cubic spline, ℓ = 1.3 Δx, HLL), per particle,
//! in f64 and at 113 bits, and on 1 and 2 threads; and planar sph (the paper's source per
//! axis) against sph-hu on the same cloud; and the corrected weights' solve in f64 and at
//! 113 bits. Run: `cargo bench --bench plane`.

use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion, Throughput};
use std::hint::black_box;
use wbsph::prelude::*;
use wbsph::sph::plane::PlaneOperator;
use wbsph::sph::WeightKind;
use wbsph::swe::{PlanarCase, PlanarSpec};

struct Setup<T: Real, S: PairScheme<T, Plane>> {
    op: PlaneOperator<T, S>,
    h: Vec<T>,
    q: Vec<T>,
    z: Vec<T>,
}

fn setup<T: Real, S: PairScheme<T, Plane>>(n: usize, scheme: S) -> Setup<T, S> {
    let case = PlanarCase::PerturbedLake;
    let spec = PlanarSpec::lattice((2 * n, n), T::from_ratio(13, 10), WeightKind::Kernel);
    let model = spec.build(case, CubicSpline, scheme).unwrap();
    let h_real = model.initial_depth(case).unwrap();
    let cloud = model.operator().cloud();
    let images = cloud.images();
    let extend = |v: &[T]| {
        let mut all = v.to_vec();
        all.extend(images.iter().map(|g| v[g.source].clone()));
        all
    };
    let h = extend(&h_real);
    let z = model.model.cloud_bottom().to_vec();
    // A moving state: u = 0.1 everywhere (q = 0.1 h), so every flux has work to do.
    let q = h.iter().map(|h| h.clone() * T::from_ratio(1, 10)).collect();
    Setup {
        op: model.model.operator().clone(),
        h,
        q,
        z,
    }
}

fn evaluation<T: Real>(c: &mut Criterion, name: &str, n: usize) {
    let s = setup::<T, _>(n, SphHu::new(HllDavis));
    let particles = s.op.cloud().real_len();
    let mut ws = s.op.workspace();
    let mut group = c.benchmark_group(format!("planar_evaluate/{name}"));
    group.throughput(Throughput::Elements(particles as u64));
    group.bench_function(
        format!("N={particles}, pairs={}", s.op.pairs().len()),
        |b| b.iter(|| s.op.evaluate(black_box(&s.h), [&s.q, &s.q], &s.z, &mut ws)),
    );
    group.finish();
}

fn threads(c: &mut Criterion) {
    let s = setup::<f64, _>(224, SphHu::new(HllDavis));
    let particles = s.op.cloud().real_len();
    let mut group = c.benchmark_group("planar_evaluate/threads");
    group.throughput(Throughput::Elements(particles as u64));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut ws = s.op.workspace();
        group.bench_function(format!("N={particles}, {threads} thread(s)"), |b| {
            pool.install(|| b.iter(|| s.op.evaluate(black_box(&s.h), [&s.q, &s.q], &s.z, &mut ws)))
        });
    }
    group.finish();
}

/// The two topography sources on one cloud: what the paper's per-axis X̄ costs.
fn sources(c: &mut Criterion) {
    fn one<S: PairScheme<f64, Plane>>(group: &mut BenchmarkGroup<'_, WallTime>, scheme: S) {
        let s = setup::<f64, _>(71, scheme);
        let particles = s.op.cloud().real_len();
        group.throughput(Throughput::Elements(particles as u64));
        let mut ws = s.op.workspace();
        let name = s.op.scheme().name();
        group.bench_function(format!("N={particles}, {name}"), |b| {
            b.iter(|| s.op.evaluate(black_box(&s.h), [&s.q, &s.q], &s.z, &mut ws))
        });
    }
    let mut group = c.benchmark_group("planar_evaluate/source");
    one(&mut group, SphHu::new(HllDavis));
    one(&mut group, Sph::new(HllDavis));
    group.finish();
}

/// The corrected weights' Newton solve alone (#24) on lake-islands-2d's 24 × 24 lattice
/// jittered by ±30 % (seed 7), cubic spline, ℓ = 1.3 Δx: in f64, and at 113 bits (solved in
/// f64 first, then polished with its linear solves in f64).
fn corrected_weights(c: &mut Criterion) {
    fn one<T: Real>(group: &mut BenchmarkGroup<'_, WallTime>, name: &str) {
        use wbsph::kernels::PlanarKernel;
        use wbsph::sph::plane::{
            build_planar_pairs, correct_planar_weights, Lattice, PlanarCloud, PlanarParticles,
        };
        let domain = PlanarCase::LakeIslands.domain::<T>();
        let jitter = T::from_ratio(3, 10);
        let particles =
            PlanarParticles::lattice(&domain, 24, 24, Lattice::Square, &jitter, 7).unwrap();
        let kernel = PlanarKernel::<T, _>::new(CubicSpline);
        let ell = T::from_ratio(13, 10) * domain.length(0) / T::from_int(24);
        let cloud = PlanarCloud::new(&particles, &domain, &kernel.reach(&ell)).unwrap();
        let pairs = build_planar_pairs(&cloud, &kernel, &ell).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut pairs = pairs.clone();
                black_box(correct_planar_weights(&cloud, &mut pairs).unwrap());
            })
        });
    }
    let mut group = c.benchmark_group("corrected_weights/24x24 jittered");
    one::<f64>(&mut group, "f64");
    #[cfg(feature = "mpfr")]
    one::<wbsph::real::Quad>(&mut group, "quad");
    group.finish();
}

fn benches(c: &mut Criterion) {
    corrected_weights(c);
    sources(c);
    evaluation::<f64>(c, "f64", 71);
    #[cfg(feature = "mpfr")]
    evaluation::<wbsph::real::Quad>(c, "quad", 22);
    threads(c);
}

criterion_group! {
    name = plane;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(plane);
