//! Which process owns which particle, and what each one reads of the others.
//!
//! The real particles are split into R parts by recursive coordinate bisection weighted by
//! each particle's pairs (1 + its pair count, the cost of its gather): the longer side of the
//! part's box is cut at the weighted median, into ⌊R/2⌋ and ⌈R/2⌉ parts. Every process
//! computes the same split from the same cloud. A process's particles are its own and a halo:
//! every particle within `depth` links of its own in the graph of pairs, ghosts and their
//! sources and anchors, so that its own particles' pairs, their neighbours' slopes and their
//! ghosts' states are all complete.

use wbsph_real::Real;
use wbsph_sph::plane::{PlanarCloud, PlanarPair};

/// The owner of each real particle, by recursive coordinate bisection into `parts` parts
/// weighted by `weights`.
pub fn bisect(points: &[[f64; 2]], weights: &[u64], parts: usize) -> Vec<u32> {
    let mut owner = vec![0u32; points.len()];
    let mut all: Vec<usize> = (0..points.len()).collect();
    split(points, weights, &mut all, 0, parts, &mut owner);
    owner
}

fn split(
    points: &[[f64; 2]],
    weights: &[u64],
    members: &mut [usize],
    first: usize,
    parts: usize,
    owner: &mut [u32],
) {
    if parts <= 1 {
        for &i in members.iter() {
            owner[i] = first as u32;
        }
        return;
    }
    let extent = |axis: usize| {
        let (lo, hi) = (members.iter()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
            (lo.min(points[i][axis]), hi.max(points[i][axis]))
        });
        hi - lo
    };
    let axis = if extent(1) > extent(0) { 1 } else { 0 };
    members
        .sort_unstable_by(|&a, &b| (points[a][axis].total_cmp(&points[b][axis])).then(a.cmp(&b)));
    let lower_parts = parts / 2;
    let total: u128 = members.iter().map(|&i| weights[i] as u128).sum();
    let target = total * lower_parts as u128 / parts as u128;
    let mut sum = 0u128;
    let mut cut = 0;
    while cut < members.len() && sum < target {
        sum += weights[members[cut]] as u128;
        cut += 1;
    }
    let (lower, upper) = members.split_at_mut(cut);
    split(points, weights, lower, first, lower_parts, owner);
    split(
        points,
        weights,
        upper,
        first + lower_parts,
        parts - lower_parts,
        owner,
    );
}

/// The graph a halo spans: the pairs and, for each ghost, (ghost, source) and (ghost,
/// anchor), over the whole cloud's indices (real particles and ghosts), both ways.
#[derive(Debug, Clone)]
pub struct LinkGraph {
    /// Node i's neighbours are `next[start[i]..start[i + 1]]`.
    start: Vec<usize>,
    next: Vec<usize>,
    real: usize,
}

impl LinkGraph {
    /// The graph of `cloud`'s `pairs` and `ghosts` ((ghost, source, anchor) each).
    pub fn new<T: Real>(
        cloud: &PlanarCloud<T>,
        pairs: &[PlanarPair<T>],
        ghosts: &[(usize, usize, Option<usize>)],
    ) -> Self {
        let n = cloud.len();
        let mut edges = Vec::with_capacity(2 * pairs.len() + 4 * ghosts.len());
        let mut edge = |a: usize, b: usize| {
            edges.push((a, b));
            edges.push((b, a));
        };
        for p in pairs {
            edge(p.left, p.right);
        }
        for &(ghost, source, anchor) in ghosts {
            edge(ghost, source);
            if let Some(anchor) = anchor {
                edge(ghost, anchor);
            }
        }
        let mut start = vec![0usize; n + 1];
        for &(a, _) in &edges {
            start[a + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut next = vec![0usize; edges.len()];
        for &(a, b) in &edges {
            next[fill[a]] = b;
            fill[a] += 1;
        }
        Self {
            start,
            next,
            real: cloud.real_len(),
        }
    }

    /// The real particles within `depth` links of `own` (sorted, `own` included).
    pub fn within(&self, own: &[usize], depth: usize) -> Vec<usize> {
        let mut reached = vec![false; self.start.len() - 1];
        let mut front: Vec<usize> = own.to_vec();
        for &i in own {
            reached[i] = true;
        }
        for _ in 0..depth {
            let mut further = Vec::new();
            for &i in &front {
                for &j in &self.next[self.start[i]..self.start[i + 1]] {
                    if !reached[j] {
                        reached[j] = true;
                        further.push(j);
                    }
                }
            }
            front = further;
        }
        (0..self.real).filter(|&i| reached[i]).collect()
    }
}
