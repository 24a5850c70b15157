use crate::Cloud;
use std::borrow::Cow;
use wbsph_kernels::Kernel;
use wbsph_real::Real;

/// One interacting pair, oriented left to right: `left` < `right` (so x_left < x_right),
/// with the paper's pair weight `weight` = a_LR = 2 ω_L ω_R W'(x_L − x_R, ℓ) ≥ 0.
/// Seen from the right particle the weight is a_RL = −a_LR (W' is odd).
#[derive(Debug, Clone, PartialEq)]
pub struct Pair<T> {
    /// Index of the particle at smaller x.
    pub left: usize,
    /// Index of the particle at larger x.
    pub right: usize,
    /// a_LR = 2 ω_L ω_R W'_LR.
    pub weight: T,
}

/// Every pair of `cloud` within the kernel support κℓ that involves at least one real
/// particle and has a non-zero weight, in O(N · neighbours) (positions are sorted).
/// Particles are fixed, so this runs once per particle set.
pub fn build_pairs<T: Real, K: Kernel>(cloud: &Cloud<T>, kernel: &K, ell: &T) -> Vec<Pair<T>> {
    let reach = kernel.support::<T>() * ell;
    pairs_within(cloud, kernel, |_| reach.clone(), |_, _| Cow::Borrowed(ell))
}

/// The pairs (left, right > left) closer than `reach_of(left)`, at least one of them real,
/// with the weight a_LR = 2 ω_L ω_R W'(x_L − x_R, ℓ_LR) for ℓ_LR = `ell_of(left, right)`,
/// where it is not zero.
fn pairs_within<'a, T: Real, K: Kernel>(
    cloud: &Cloud<T>,
    kernel: &K,
    reach_of: impl Fn(usize) -> T,
    ell_of: impl Fn(usize, usize) -> Cow<'a, T>,
) -> Vec<Pair<T>> {
    let x = cloud.positions();
    let w = cloud.volumes();
    let mut pairs = Vec::new();
    for left in 0..x.len() {
        let reach = reach_of(left);
        for right in left + 1..x.len() {
            let gap = x[right].clone() - &x[left];
            if gap >= reach {
                break;
            }
            if !cloud.is_real(left) && !cloud.is_real(right) {
                continue;
            }
            let ell = ell_of(left, right);
            let weight = kernel.gradient(&-gap, &ell) * &w[left] * &w[right] * T::from_int(2);
            if weight != T::zero() {
                pairs.push(Pair {
                    left,
                    right,
                    weight,
                });
            }
        }
    }
    pairs
}

/// [`build_pairs`] with one smoothing length per cloud index (`lengths[i]` = ℓ_i, ghosts
/// included: a graded line), each pair under the symmetric pair length
/// ℓ_LR = (ℓ_L + ℓ_R)/2: a_LR = 2 ω_L ω_R W'(x_L − x_R, ℓ_LR), nonzero within κ ℓ_LR. One
/// kernel a pair keeps a_RL = −a_LR (mass conserved pair by pair), and equal lengths give
/// [`build_pairs`]' pairs at that ℓ bit for bit ((ℓ + ℓ)/2 = ℓ exactly).
///
/// # Panics
/// If `lengths` is not one per cloud index.
pub fn build_graded_pairs<T: Real, K: Kernel>(
    cloud: &Cloud<T>,
    kernel: &K,
    lengths: &[T],
) -> Vec<Pair<T>> {
    assert_eq!(
        lengths.len(),
        cloud.len(),
        "one smoothing length per cloud index"
    );
    let longest = (lengths.iter()).fold(lengths[0].clone(), |m, l| m.max(l.clone()));
    let support = kernel.support::<T>();
    let half = T::from_ratio(1, 2);
    // No partner of `left` lies beyond κ (ℓ_left + ℓ_max)/2.
    let reach_of = |left: usize| (lengths[left].clone() + &longest) * &half * &support;
    let ell_of =
        |left: usize, right: usize| Cow::Owned((lengths[left].clone() + &lengths[right]) * &half);
    pairs_within(cloud, kernel, reach_of, ell_of)
}
