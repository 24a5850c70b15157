use crate::{Cloud, Pair};
use wbsph_real::Real;

/// The pairs of a fixed cloud with what every pair-loop operator derives from them once:
/// the pairs incident to each particle and the CFL length.
#[derive(Debug, Clone)]
pub(crate) struct PairGraph<T> {
    pub(crate) cloud: Cloud<T>,
    pub(crate) pairs: Vec<Pair<T>>,
    /// For every cloud index i, its pairs (index, i is the pair's left particle) in
    /// increasing pair order: `incident[incident_start[i]..incident_start[i + 1]]`.
    pub(crate) incident: Vec<(usize, bool)>,
    pub(crate) incident_start: Vec<usize>,
    /// δ = min_i 2ω_i / Σ_j |a_ij| over real particles.
    pub(crate) cfl_length: T,
}

impl<T: Real> PairGraph<T> {
    /// `Err(i)`: real particle i has no pair of non-zero weight.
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
        let mut count = vec![0usize; cloud.len() + 1];
        for p in &pairs {
            count[p.left + 1] += 1;
            count[p.right + 1] += 1;
        }
        let mut incident_start = count;
        for i in 1..incident_start.len() {
            incident_start[i] += incident_start[i - 1];
        }
        let mut fill = incident_start.clone();
        let mut incident = vec![(0, false); 2 * pairs.len()];
        for (k, p) in pairs.iter().enumerate() {
            for (i, left) in [(p.left, true), (p.right, false)] {
                incident[fill[i]] = (k, left);
                fill[i] += 1;
            }
        }
        Ok(Self {
            cloud,
            pairs,
            incident,
            incident_start,
            cfl_length: cfl_length.expect("a cloud has real particles"),
        })
    }

    /// The pairs of particle `i`: (pair index, whether i is its left particle).
    pub(crate) fn incident(&self, i: usize) -> &[(usize, bool)] {
        &self.incident[self.incident_start[i]..self.incident_start[i + 1]]
    }
}
