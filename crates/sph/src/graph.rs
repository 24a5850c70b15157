use crate::{Cloud, Pair};
use std::ops::Range;
use wbsph_real::Real;

/// Real particles per [`Block`] unless chosen: a block's nodes and sums (about 100 bytes a
/// particle in f64) stay in the core's L2 cache while its passes run.
pub(crate) const BLOCK_PARTICLES: usize = 2048;

/// A run of consecutive real particles evaluated together (serially, or within one task of
/// a parallel evaluation), with what their evaluation reads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Block {
    /// Its real particles: the graph's `block_size` of them, from the first (the last block
    /// may have fewer).
    pub(crate) particles: Range<usize>,
    /// The pair indices from the first to the last pair incident to one of its particles.
    pub(crate) pairs: Range<usize>,
    /// The cloud indices of its particles and of both ends of those pairs.
    pub(crate) span: Range<usize>,
}

/// A pair as the pair loop reads it: 32-bit indices (16 bytes with an f64 weight, not 24:
/// the pairs are streamed from memory every evaluation).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Link<T> {
    pub(crate) left: u32,
    pub(crate) right: u32,
    /// a_LR.
    pub(crate) weight: T,
}

/// The pairs of a fixed cloud with what every pair-loop operator derives from them once:
/// the CFL length and the blocks the paper's operator is evaluated in.
#[derive(Debug, Clone)]
pub(crate) struct PairGraph<T> {
    pub(crate) cloud: Cloud<T>,
    pub(crate) pairs: Vec<Pair<T>>,
    /// The pairs, compact, in the same order.
    pub(crate) links: Vec<Link<T>>,
    /// δ = min_i 2ω_i / Σ_j |a_ij| over real particles.
    pub(crate) cfl_length: T,
    /// 1/ω_i for every cloud index.
    pub(crate) inverse_volumes: Vec<T>,
    /// The real particles in blocks of `block_size`, in order.
    pub(crate) blocks: Vec<Block>,
    pub(crate) block_size: usize,
    /// The first and last pair of every cloud index (`usize::MAX` and 0 if it has none).
    first_pair: Vec<usize>,
    last_pair: Vec<usize>,
}

impl<T: Real> PairGraph<T> {
    /// `Err(i)`: real particle i has no pair of non-zero weight.
    ///
    /// # Panics
    /// If a pair names an index beyond the cloud or the cloud has more than 2^32
    /// particles (the caller checks both).
    pub(crate) fn new(cloud: Cloud<T>, pairs: Vec<Pair<T>>) -> Result<Self, usize> {
        let mut reach_sum = vec![T::zero(); cloud.len()];
        for pair in &pairs {
            let a = pair.weight.abs();
            reach_sum[pair.left] += &a;
            reach_sum[pair.right] += &a;
        }
        let mut cfl_length: Option<T> = None;
        for i in cloud.real() {
            if reach_sum[i] == T::zero() {
                return Err(i);
            }
            let length = cloud.volumes()[i].clone() * T::from_int(2) / &reach_sum[i];
            cfl_length = Some(match cfl_length {
                Some(current) => current.min(length),
                None => length,
            });
        }
        // The first and last pair of every cloud index (every real one has a pair).
        let mut first_pair = vec![usize::MAX; cloud.len()];
        let mut last_pair = vec![0; cloud.len()];
        for (k, p) in pairs.iter().enumerate() {
            for i in [p.left, p.right] {
                first_pair[i] = first_pair[i].min(k);
                last_pair[i] = last_pair[i].max(k);
            }
        }
        let inverse_volumes = cloud.volumes().iter().map(|w| T::one() / w).collect();
        let index = |i: usize| u32::try_from(i).expect("the caller checked the cloud's size");
        let links = (pairs.iter())
            .map(|p| Link {
                left: index(p.left),
                right: index(p.right),
                weight: p.weight.clone(),
            })
            .collect();
        let mut graph = Self {
            inverse_volumes,
            blocks: Vec::new(),
            block_size: BLOCK_PARTICLES,
            first_pair,
            last_pair,
            cloud,
            pairs,
            links,
            cfl_length: cfl_length.expect("a cloud has real particles"),
        };
        graph.set_block_size(BLOCK_PARTICLES);
        Ok(graph)
    }

    /// The most particles a block's evaluation touches (its span): what a store holds.
    pub(crate) fn largest_span(&self) -> usize {
        self.blocks.iter().map(|b| b.span.len()).max().unwrap_or(0)
    }

    /// Splits the real particles into blocks of `size` (at least 1).
    pub(crate) fn set_block_size(&mut self, size: usize) {
        self.block_size = size.max(1);
        self.blocks = blocks(self, self.block_size);
    }
}

/// The blocks of `size` real particles of `graph` (each real particle has a pair).
fn blocks<T: Real>(graph: &PairGraph<T>, size: usize) -> Vec<Block> {
    let (pairs, first_pair, last_pair) = (&graph.pairs, &graph.first_pair, &graph.last_pair);
    let real = graph.cloud.real();
    real.clone()
        .step_by(size)
        .map(|start| {
            let particles = start..start.saturating_add(size).min(real.end);
            let first = particles.clone().map(|i| first_pair[i]).min().unwrap_or(0);
            let last = particles.clone().map(|i| last_pair[i]).max().unwrap_or(0);
            let touched = &pairs[first..=last];
            let low = touched.iter().map(|p| p.left.min(p.right)).min();
            let high = touched.iter().map(|p| p.left.max(p.right)).max();
            let span_start = low.map_or(particles.start, |l| l.min(particles.start));
            let span_end = high.map_or(particles.end, |h| (h + 1).max(particles.end));
            Block {
                pairs: first..last + 1,
                span: span_start..span_end,
                particles,
            }
        })
        .collect()
}
