//! The plan past one machine: what a planar run shared by R processes costs each of them, in
//! particles, bytes and halo traffic, from real partitions of square lattices (the library's
//! own split, `swe::distributed::{bisect, LinkGraph}`) where they fit this machine, and from
//! a model of the same split checked against them beyond; and the step time these imply on
//! two stated networks. No run is made: the partitions are computed, not stepped.
//!
//! `cargo run --release --example process_plan` (a few minutes and about 12 GB, for the real
//! partition of the 10⁷-particle lattice; `docs/processes.md` holds
//! its output and where each constant comes from).

use wbsph::kernels::{CubicSpline, Kernel, PlanarKernel};
use wbsph::sph::plane::{
    build_planar_pairs, AxisBoundary, Lattice, PlanarCloud, PlanarParticles, Rectangle,
};
use wbsph::swe::distributed::{bisect, halo_depth, LinkGraph};

/// Bytes a particle costs a planar f64 run while it steps: 14.1 GB at the peak of a
/// 10⁷-particle lattice (`wbsph bench --planar-largest 10000000`, cubic kernel, ℓ = 1.3 Δx).
const BYTES_PER_PARTICLE: f64 = 1444.0;
/// Bytes a halo particle's state costs a message: h, q_x, q_y in f64.
const BYTES_PER_HALO_PARTICLE: f64 = 24.0;
/// Planar f64 pairs a core evaluates per second (`wbsph bench`, 2D f64, cubic, ℓ = 1.3 Δx,
/// HLL, one thread, N = 100 352, 2026-12-25 on this 2-core EPYC: 5.8·10⁷).
const PAIRS_PER_SECOND: f64 = 5.8e7;

/// A network: latency of one message and bandwidth into one process.
struct Network {
    name: &'static str,
    latency: f64,
    bandwidth: f64,
}

/// Vendor figures (not measured here): InfiniBand HDR 200 Gb/s, about 1 μs; 10 Gb Ethernet
/// over TCP, about 25 μs and 1.2 GB/s.
const NETWORKS: [Network; 2] = [
    Network {
        name: "InfiniBand HDR (1 μs, 25 GB/s)",
        latency: 1e-6,
        bandwidth: 25e9,
    },
    Network {
        name: "10 GbE (25 μs, 1.2 GB/s)",
        latency: 25e-6,
        bandwidth: 1.2e9,
    },
];

/// One process's share: owned particles, halo particles, neighbouring processes.
#[derive(Clone, Copy, Debug)]
struct Share {
    owned: f64,
    halo: f64,
    neighbours: f64,
}

/// The lattice offsets (in spacings) within `depth` hops of pairs closer than `reach`
/// spacings: per column offset dx, the largest |dy|.
fn hop_extents(reach: f64, depth: usize) -> Vec<i64> {
    let r = reach.floor() as i64 + 1;
    let single: Vec<(i64, i64)> = (-r..=r)
        .flat_map(|dx| (-r..=r).map(move |dy| (dx, dy)))
        .filter(|&(dx, dy)| (dx * dx + dy * dy) as f64 <= reach * reach * (1.0 - 1e-12))
        .collect();
    let mut set = std::collections::HashSet::from([(0i64, 0i64)]);
    for _ in 0..depth {
        let mut grown = set.clone();
        for &(x, y) in &set {
            for &(dx, dy) in &single {
                grown.insert((x + dx, y + dy));
            }
        }
        set = grown;
    }
    let m = (r * depth as i64).max(0);
    (-m..=m)
        .map(|dx| {
            (set.iter().filter(|(x, _)| *x == dx))
                .map(|(_, y)| y.abs())
                .max()
                .unwrap_or(-1)
        })
        .collect()
}

/// The model of the split: the n × n lattice cut like [`bisect`] cuts it (the longer side,
/// at the share of ⌊R/2⌋ parts), each part a rectangle of lattice indices; its halo the
/// lattice points within the hop extents of it, inside the domain.
fn model_shares(n: usize, parts: usize, extents: &[i64]) -> Vec<Share> {
    let mut rects = Vec::new();
    split_rect([0.0, 0.0, n as f64, n as f64], parts, &mut rects);
    let m = (extents.len() as i64 - 1) / 2;
    let rounded: Vec<[i64; 4]> = (rects.iter())
        .map(|r| r.map(|v| v.round() as i64))
        .collect();
    (rounded.iter())
        .map(|&[x0, y0, x1, y1]| {
            let owned = ((x1 - x0) * (y1 - y0)) as f64;
            let mut dilated = 0i64;
            for x in (x0 - m).max(0)..(x1 + m).min(n as i64) {
                let d = if x < x0 {
                    x0 - x
                } else if x >= x1 {
                    x - x1 + 1
                } else {
                    0
                };
                let e = extents[(d + m) as usize];
                if e >= 0 {
                    dilated += (y1 + e).min(n as i64) - (y0 - e).max(0);
                }
            }
            let neighbours = (rounded.iter())
                .filter(|&&[a0, b0, a1, b1]| {
                    [a0, b0, a1, b1] != [x0, y0, x1, y1]
                        && a0 < x1 + m
                        && x0 < a1 + m
                        && b0 < y1 + m
                        && y0 < b1 + m
                })
                .count() as f64;
            Share {
                owned,
                halo: dilated as f64 - owned,
                neighbours,
            }
        })
        .collect()
}

fn split_rect(r: [f64; 4], parts: usize, out: &mut Vec<[f64; 4]>) {
    if parts <= 1 {
        out.push(r);
        return;
    }
    let lower = parts / 2;
    let share = lower as f64 / parts as f64;
    let [x0, y0, x1, y1] = r;
    if y1 - y0 > x1 - x0 {
        let cut = y0 + (y1 - y0) * share;
        split_rect([x0, y0, x1, cut], lower, out);
        split_rect([x0, cut, x1, y1], parts - lower, out);
    } else {
        let cut = x0 + (x1 - x0) * share;
        split_rect([x0, y0, cut, y1], lower, out);
        split_rect([cut, y0, x1, y1], parts - lower, out);
    }
}

/// The real split of an n × n walled lattice (cubic kernel, ℓ = 1.3 Δx) into `parts`, and
/// each part's halo at `depth` links.
fn real_shares(n: usize, parts_list: &[usize], depth: usize) -> Vec<(usize, Vec<Share>)> {
    let domain = Rectangle::new(
        [0.0, 0.0],
        [n as f64, n as f64],
        [AxisBoundary::Walls, AxisBoundary::Walls],
    )
    .expect("a rectangle");
    let particles =
        PlanarParticles::lattice(&domain, n, n, Lattice::Square, &0.0, 1).expect("a lattice");
    let kernel = PlanarKernel::<f64, _>::new(CubicSpline);
    let ell = 1.3;
    let cloud = PlanarCloud::new(&particles, &domain, &kernel.reach(&ell)).expect("a cloud");
    let pairs = build_planar_pairs(&cloud, &kernel, &ell).expect("pairs");
    let real = cloud.real_len();
    let ghosts: Vec<_> = (cloud.images().iter().enumerate())
        .map(|(k, image)| (real + k, image.source, None))
        .collect();
    let graph = LinkGraph::new(&cloud, &pairs, &ghosts);
    let mut weights = vec![1u64; real];
    for p in &pairs {
        weights[p.left] += 1;
        if cloud.is_real(p.right) {
            weights[p.right] += 1;
        }
    }
    let points: Vec<[f64; 2]> = (cloud.positions()[..real].iter())
        .map(|p| [p.x, p.y])
        .collect();
    parts_list
        .iter()
        .map(|&parts| {
            let owner = bisect(&points, &weights, parts);
            let shares = (0..parts)
                .map(|rank| {
                    let own: Vec<usize> =
                        (0..real).filter(|&i| owner[i] as usize == rank).collect();
                    let local = graph.within(&own, depth);
                    let mut from = std::collections::BTreeSet::new();
                    for &i in &local {
                        if owner[i] as usize != rank {
                            from.insert(owner[i]);
                        }
                    }
                    Share {
                        owned: own.len() as f64,
                        halo: (local.len() - own.len()) as f64,
                        neighbours: from.len() as f64,
                    }
                })
                .collect();
            (parts, shares)
        })
        .collect()
}

fn largest(shares: &[Share], f: impl Fn(&Share) -> f64) -> f64 {
    shares.iter().map(f).fold(0.0, f64::max)
}

fn main() {
    // The cubic kernel's support κℓ, ℓ = 1.3 Δx, in spacings.
    let reach = CubicSpline.support::<f64>() * 1.3;
    let schemes = [("sph-hr", 0usize), ("sph-hr2", 1usize)];
    let pairs_per_particle = 10.02; // 10 021 990 pairs on the 1000 × 1000 lattice
    println!("## Real partitions against the model (n × n walled lattice, cubic, ℓ = 1.3 Δx)\n");
    println!("| N | R | scheme | links | halo per process, real (max / mean) | model (max / mean) | neighbours, real max / model max |");
    println!("|---|---|---|---|---|---|---|");
    let sizes: [(usize, &[usize]); 3] = [
        (500, &[2, 4, 8, 16, 64]),
        (1000, &[2, 4, 8, 16, 64]),
        (3163, &[10, 100]),
    ];
    for (n, parts_list) in sizes {
        for (name, halo) in schemes {
            let depth = halo_depth(halo);
            let extents = hop_extents(reach, depth);
            for (parts, real) in real_shares(n, parts_list, depth) {
                let model = model_shares(n, parts, &extents);
                let mean = |s: &[Share]| s.iter().map(|s| s.halo).sum::<f64>() / s.len() as f64;
                println!(
                    "| {} | {parts} | {name} | {depth} | {:.0} / {:.0} | {:.0} / {:.0} | {:.0} / {:.0} |",
                    n * n,
                    largest(&real, |s| s.halo),
                    mean(&real),
                    largest(&model, |s| s.halo),
                    mean(&model),
                    largest(&real, |s| s.neighbours),
                    largest(&model, |s| s.neighbours),
                );
            }
        }
    }
    println!("\n## Projection (model), sph-hr2 (4 links), one stage\n");
    println!("| N | R | owned | halo (max) | halo / owned | bytes a process (distributed set-up) | today (whole model + part) | halo bytes a stage (max) | compute a stage | {} | {} | a whole-state gather today ({}) |", NETWORKS[0].name, NETWORKS[1].name, NETWORKS[0].name);
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let depth = halo_depth(1);
    let extents = hop_extents(reach, depth);
    for n in [3163usize, 10_000, 31_623] {
        let total = (n * n) as f64;
        for parts in [10usize, 100, 1000] {
            let shares = model_shares(n, parts, &extents);
            let owned = largest(&shares, |s| s.owned);
            let halo = largest(&shares, |s| s.halo);
            let neighbours = largest(&shares, |s| s.neighbours);
            let bytes = (owned + halo) * BYTES_PER_PARTICLE;
            let today = (total + owned + halo) * BYTES_PER_PARTICLE;
            let halo_bytes = halo * BYTES_PER_HALO_PARTICLE;
            // A process evaluates the pairs of its own and its halo's particles.
            let compute = (owned + halo) * pairs_per_particle / PAIRS_PER_SECOND;
            let times: Vec<String> = (NETWORKS.iter())
                .map(|net| {
                    let exchange = neighbours * net.latency + halo_bytes / net.bandwidth;
                    let reduce = 2.0 * (parts as f64).log2().ceil() * net.latency;
                    let stage = compute + exchange + reduce;
                    format!(
                        "{:.3} s ({:.1} % talk)",
                        stage,
                        100.0 * (exchange + reduce) / stage
                    )
                })
                .collect();
            // Today a read of the run gathers every particle's state into every process.
            let gather = total * BYTES_PER_HALO_PARTICLE / NETWORKS[0].bandwidth;
            println!(
                "| {:.0e} | {parts} | {:.3e} | {:.3e} | {:.3} | {:.2} GB | {:.1} GB | {:.2} MB | {:.3} s | {} | {} | {:.3} s |",
                total,
                owned,
                halo,
                halo / owned,
                bytes / 1e9,
                today / 1e9,
                halo_bytes / 1e6,
                compute,
                times[0],
                times[1],
                gather,
            );
        }
    }
}
