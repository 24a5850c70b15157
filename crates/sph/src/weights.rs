//! Corrected pair weights: antisymmetric, zero row sums, same signs as W' (BEYOND.md §A).

use crate::{Cloud, Pair};
use core::fmt;
use core::str::FromStr;
use thiserror::Error;
use wbsph_real::Real;

/// Which pair weights an operator uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum WeightKind {
    /// The paper's a_ij = 2 ω_i ω_j W'_ij.
    #[default]
    Kernel,
    /// a_ij = 2 C_ij with the corrected weights of [`correct_weights`].
    Corrected,
    /// In the plane: the kernel weights scaled so that the discrete first moment is the
    /// identity on average ([`normalize_planar_moments`](crate::plane::normalize_planar_moments)).
    Normalized,
    /// In the plane: the corrected weights of the normalized ones (zero row sums, and the
    /// closest in the Kullback–Leibler sense to weights of unit mean first moment), so that
    /// a disordered cloud keeps its lake at rest with about the moment a lattice's
    /// normalized weights have.
    Consistent,
}

impl WeightKind {
    /// The kinds on the line and in the plane (the tables compare these two).
    pub const ALL: [WeightKind; 2] = [WeightKind::Kernel, WeightKind::Corrected];

    /// `kernel`, `corrected` or `normalized`.
    pub fn name(&self) -> &'static str {
        match self {
            WeightKind::Kernel => "kernel",
            WeightKind::Corrected => "corrected",
            WeightKind::Normalized => "normalized",
            WeightKind::Consistent => "consistent",
        }
    }
}

impl fmt::Display for WeightKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for WeightKind {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        (WeightKind::ALL
            .into_iter()
            .chain([WeightKind::Normalized, WeightKind::Consistent]))
        .find(|w| w.name() == text)
        .ok_or_else(|| {
            format!(
                "unknown weights `{text}` (expected kernel, corrected, normalized or consistent)"
            )
        })
    }
}

/// Why the corrected weights could not be computed.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum WeightError {
    /// A ghost has no image record: mirror and periodic pairs cannot be identified.
    #[error("corrected weights need to know which particle each ghost copies (ghost {ghost})")]
    MissingImage {
        /// Cloud index of the ghost.
        ghost: usize,
    },
    /// The Newton iteration on the dual did not reach zero row sums (no positive solution:
    /// e.g. an end particle without ghosts has neighbours on one side only).
    #[error(
        "corrected weights: Newton did not converge in {iterations} iterations \
         (largest relative row sum {residual} at particle {particle}): zero row sums with the \
         signs of W' need neighbours on both sides of every particle; give ghosts (boundaries), \
         or a larger smoothing ratio, or less jitter"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// max_i |Σ_j C_ij| / Σ_j |C_ij| at the end.
        residual: String,
        /// Cloud index where it is largest (or `usize::MAX` for the moment condition).
        particle: usize,
    },
}

/// What [`correct_weights`] reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Correction<T> {
    /// Newton iterations used.
    pub iterations: usize,
    /// max_i |Σ_j C_ij| / Σ_j |C_ij| over real particles, with the final weights.
    pub row_residual: T,
    /// |Σ_i Σ_j C_ij (x_j − x_i) − Σ_i ω_i| / Σ_i ω_i.
    pub moment_residual: T,
}

/// A pair's endpoint as seen by the dual: the real particle whose multiplier λ it carries,
/// and the sign (−1 for a mirror ghost, whose λ is −λ of its source).
#[derive(Debug, Clone, Copy)]
struct Endpoint {
    unknown: usize,
    negated: bool,
}

/// One pair in the dual problem: C = C⁰ exp(θ), θ = ±λ_L ∓ λ_R + 2μ (x_R − x_L).
#[derive(Debug, Clone)]
struct DualPair<T> {
    base: T,
    /// (unknown, coefficient) of θ's gradient, duplicates merged; the μ coefficient last.
    gradient: Vec<(usize, T)>,
    /// m = (number of real endpoints)/2: a mirror or periodic pair and its partner share
    /// one weight, each entry carrying half of it.
    multiplicity: T,
}

/// Replaces the weights a_LR = 2 ω_L ω_R W'_LR of `pairs` (built on `cloud` by
/// [`build_pairs`](crate::build_pairs)) by a_LR = 2 C_LR with the corrected weights of
/// BEYOND.md §A: the positive weights closest to C⁰_LR = ω_L ω_R W'_LR in the
/// Kullback–Leibler sense such that
///
/// - Σ_j C_ij = 0 for every real particle i (so S_i = 0 and the paper's lake-at-rest
///   residual −g H² ω_i X_i² S_i vanishes wherever (9) degenerates), and
/// - Σ_i Σ_j C_ij (x_j − x_i) = Σ_i ω_i (one global first-moment condition: the gradient of a
///   linear function is exact on average).
///
/// The minimiser has the closed form C_LR = C⁰_LR exp(λ_L − λ_R + 2μ (x_R − x_L)), with one
/// λ per real particle, λ of a mirror ghost = −λ of its source and λ of a periodic ghost = λ
/// of its source (so that the pair (i, ghost of k) and its partner (k, ghost of i) carry the
/// same weight and satisfy both rows). λ and μ minimise the convex dual
/// Φ = Σ_pairs m C(λ, μ) − μ Σ ω; Newton's method with a backtracking line search solves it,
/// the Hessian being banded (plus the μ border, plus the wrap-around rows of a periodic
/// set), factorised by a profile Cholesky in `T`: the solve converges at any precision.
/// Every weight keeps the sign of W' by construction. With periodic ghosts only (or no
/// ghosts) λ is fixed up to a constant; λ of the first particle is then pinned to 0.
///
/// Cost: a few Newton iterations of O(N · neighbours²); particles are fixed, so this runs
/// once per particle set.
pub fn correct_weights<T: Real>(
    cloud: &Cloud<T>,
    pairs: &mut [Pair<T>],
) -> Result<Correction<T>, WeightError> {
    let real = cloud.real();
    let n = real.len();
    let mu = n;
    let x = cloud.positions();
    let two = T::from_int(2);
    let half = T::one() / &two;
    let mut pinned = true;
    let endpoint = |i: usize| -> Result<Endpoint, WeightError> {
        if cloud.is_real(i) {
            return Ok(Endpoint {
                unknown: i - real.start,
                negated: false,
            });
        }
        let image = cloud
            .image(i)
            .ok_or(WeightError::MissingImage { ghost: i })?;
        Ok(Endpoint {
            unknown: image.source - real.start,
            negated: image.mirrored,
        })
    };
    let mut dual = Vec::with_capacity(pairs.len());
    for pair in pairs.iter() {
        let (l, r) = (endpoint(pair.left)?, endpoint(pair.right)?);
        if l.negated || r.negated {
            pinned = false;
        }
        let sign = |negated: bool| if negated { -T::one() } else { T::one() };
        let mut gradient: Vec<(usize, T)> = vec![(l.unknown, sign(l.negated))];
        let right = -sign(r.negated);
        if r.unknown == l.unknown {
            gradient[0].1 += &right;
        } else {
            gradient.push((r.unknown, right));
        }
        gradient.sort_by_key(|e| e.0);
        gradient.push((mu, (x[pair.right].clone() - &x[pair.left]) * &two));
        let reals = [pair.left, pair.right]
            .iter()
            .filter(|&&i| cloud.is_real(i))
            .count();
        dual.push(DualPair {
            base: pair.weight.clone() / &two,
            gradient,
            multiplicity: T::from_int(reals as i64) / &two,
        });
    }
    let total_volume = real
        .clone()
        .map(|i| cloud.volumes()[i].clone())
        .fold(T::zero(), |s, w| s + w);

    // Profile of the Hessian: first[i] = smallest column coupled to row i.
    let mut first: Vec<usize> = (0..=n).collect();
    first[mu] = 0;
    for d in &dual {
        for (p, _) in &d.gradient {
            for (q, _) in &d.gradient {
                if q < p && first[*p] > *q {
                    first[*p] = *q;
                }
            }
        }
    }
    let mut y = vec![T::zero(); n + 1];
    let mut weights: Vec<T> = dual.iter().map(|d| d.base.clone()).collect();
    let exponentiate = |y: &[T], out: &mut [T]| {
        for (d, c) in dual.iter().zip(out.iter_mut()) {
            let theta = d
                .gradient
                .iter()
                .fold(T::zero(), |s, (k, g)| s + g.clone() * &y[*k]);
            *c = d.base.clone() * theta.exp();
        }
    };
    let objective = |weights: &[T], y: &[T]| -> T {
        dual.iter()
            .zip(weights)
            .fold(T::zero(), |s, (d, c)| s + d.multiplicity.clone() * c)
            - y[mu].clone() * &total_volume
    };
    // The gradient ∇Φ, and the magnitudes its components are sums of.
    let gradient_of = |weights: &[T]| -> (Vec<T>, Vec<T>) {
        let mut g = vec![T::zero(); n + 1];
        let mut scale = vec![T::zero(); n + 1];
        for (d, c) in dual.iter().zip(weights) {
            let mc = d.multiplicity.clone() * c;
            for (k, coefficient) in &d.gradient {
                let term = mc.clone() * coefficient;
                scale[*k] += &term.abs();
                g[*k] += &term;
            }
        }
        g[mu] -= &total_volume;
        scale[mu] = total_volume.clone();
        if pinned {
            g[0] = T::zero();
        }
        (g, scale)
    };
    let worst = |g: &[T], scale: &[T]| -> (T, usize) {
        let mut worst = (T::zero(), 0);
        for k in 0..=n {
            let relative = if scale[k] > T::zero() {
                g[k].abs() / &scale[k]
            } else {
                g[k].abs()
            };
            if relative > worst.0 || !relative.is_finite() {
                worst = (relative, k);
            }
        }
        worst
    };
    let tolerance = T::epsilon() * T::from_int(16);
    let max_iterations = 100;
    let mut iterations = 0;
    let (mut g, mut scale) = gradient_of(&weights);
    let mut best = worst(&g, &scale).0;
    let mut stalled = 0;
    let mut trial = weights.clone();
    loop {
        let (residual, at) = worst(&g, &scale);
        if residual <= tolerance || (stalled >= 3 && best <= tolerance.clone() * T::from_int(8)) {
            break;
        }
        if iterations == max_iterations || !residual.is_finite() {
            return Err(WeightError::NotConverged {
                iterations,
                residual: residual.to_string(),
                particle: if at == mu {
                    usize::MAX
                } else {
                    at + real.start
                },
            });
        }
        iterations += 1;
        // Hessian Σ m C g gᵀ in profile storage, then the Newton direction.
        let mut hessian = Profile::new(&first, &T::zero());
        for (d, c) in dual.iter().zip(&weights) {
            let mc = d.multiplicity.clone() * c;
            for (p, gp) in &d.gradient {
                let mcg = mc.clone() * gp;
                for (q, gq) in &d.gradient {
                    if q <= p {
                        *hessian.at_mut(*p, *q) += &(mcg.clone() * gq);
                    }
                }
            }
        }
        if pinned {
            hessian.pin(0);
        }
        let mut step: Vec<T> = g.iter().map(|v| -v.clone()).collect();
        if hessian.factor().is_err() {
            return Err(WeightError::NotConverged {
                iterations,
                residual: residual.to_string(),
                particle: at + real.start,
            });
        }
        hessian.solve(&mut step);
        // Backtracking (Armijo) on the convex Φ. Near the solution the decrease Φ can show
        // is below its own round-off; a step that halves the residual is then taken too.
        let slope = g
            .iter()
            .zip(&step)
            .fold(T::zero(), |s, (a, b)| s + a.clone() * b);
        let current = objective(&weights, &y);
        let mut t = T::one();
        let armijo = T::from_ratio(1, 10_000);
        let mut accepted = false;
        for _ in 0..60 {
            let candidate: Vec<T> = y
                .iter()
                .zip(&step)
                .map(|(a, b)| a.clone() + t.clone() * b)
                .collect();
            exponentiate(&candidate, &mut trial);
            let value = objective(&trial, &candidate);
            let decreases =
                value.is_finite() && value <= current.clone() + armijo.clone() * &t * &slope;
            let (trial_g, trial_scale) = gradient_of(&trial);
            if decreases || worst(&trial_g, &trial_scale).0 <= residual.clone() / &two {
                y = candidate;
                accepted = true;
                break;
            }
            t *= &half;
        }
        if !accepted {
            // No decrease representable along the Newton direction: at the round-off floor.
            stalled = 3;
            best = residual;
            continue;
        }
        core::mem::swap(&mut weights, &mut trial);
        (g, scale) = gradient_of(&weights);
        let (now, _) = worst(&g, &scale);
        if now < best.clone() / &two {
            best = now;
            stalled = 0;
        } else {
            stalled += 1;
            if now < best {
                best = now;
            }
        }
    }
    for (pair, c) in pairs.iter_mut().zip(&weights) {
        pair.weight = c.clone() * &two;
    }
    let (row_residual, moment_residual) = residuals(cloud, pairs);
    Ok(Correction {
        iterations,
        row_residual,
        moment_residual,
    })
}

/// Per real particle, S_i ω_i = Σ_j C_ij with C = a/2 the pair weights of `pairs` (0 at
/// ghosts): what the corrected weights make zero.
pub fn row_sums<T: Real>(cloud: &Cloud<T>, pairs: &[Pair<T>]) -> Vec<T> {
    let two = T::from_int(2);
    let mut sums = vec![T::zero(); cloud.len()];
    for pair in pairs {
        let c = pair.weight.clone() / &two;
        if cloud.is_real(pair.left) {
            sums[pair.left] += &c;
        }
        if cloud.is_real(pair.right) {
            sums[pair.right] -= &c;
        }
    }
    sums
}

/// (max_i |Σ_j C_ij| / Σ_j |C_ij|, |Σ_i Σ_j C_ij (x_j − x_i) − Σ ω| / Σ ω) over real particles.
pub fn residuals<T: Real>(cloud: &Cloud<T>, pairs: &[Pair<T>]) -> (T, T) {
    let two = T::from_int(2);
    let sums = row_sums(cloud, pairs);
    let mut magnitude = vec![T::zero(); cloud.len()];
    let mut moment = T::zero();
    let x = cloud.positions();
    for pair in pairs {
        let c = pair.weight.clone() / &two;
        let lever = c.clone() * (x[pair.right].clone() - &x[pair.left]);
        for i in [pair.left, pair.right] {
            if cloud.is_real(i) {
                magnitude[i] += &c.abs();
                moment += &lever;
            }
        }
    }
    let total = cloud
        .real()
        .map(|i| cloud.volumes()[i].clone())
        .fold(T::zero(), |s, w| s + w);
    let rows = cloud.real().fold(T::zero(), |m, i| {
        let r = sums[i].abs() / &magnitude[i];
        if r > m {
            r
        } else {
            m
        }
    });
    (rows, (moment - &total).abs() / total)
}

/// A symmetric matrix in profile (skyline) storage, lower triangle by rows: row i holds
/// columns first[i] ..= i. Cholesky fill stays inside the profile.
struct Profile<T> {
    first: Vec<usize>,
    rows: Vec<Vec<T>>,
}

impl<T: Real> Profile<T> {
    fn new(first: &[usize], zero: &T) -> Self {
        let rows = first
            .iter()
            .enumerate()
            .map(|(i, &f)| vec![zero.clone(); i - f + 1])
            .collect();
        Self {
            first: first.to_vec(),
            rows,
        }
    }

    fn at_mut(&mut self, i: usize, j: usize) -> &mut T {
        &mut self.rows[i][j - self.first[i]]
    }

    /// Replaces row and column `k` by the identity's (a pinned unknown).
    fn pin(&mut self, k: usize) {
        for i in 0..self.rows.len() {
            if i == k {
                for v in self.rows[i].iter_mut() {
                    *v = T::zero();
                }
                *self.at_mut(k, k) = T::one();
            } else if i > k && self.first[i] <= k {
                *self.at_mut(i, k) = T::zero();
            }
        }
    }

    /// In-place Cholesky A = L Lᵀ; `Err(i)` if the pivot of row i is not positive.
    fn factor(&mut self) -> Result<(), usize> {
        for i in 0..self.rows.len() {
            for j in self.first[i]..=i {
                let start = self.first[i].max(self.first[j]);
                let mut sum = self.rows[i][j - self.first[i]].clone();
                for k in start..j {
                    let lik = &self.rows[i][k - self.first[i]];
                    let ljk = &self.rows[j][k - self.first[j]];
                    sum -= &(lik.clone() * ljk);
                }
                if j < i {
                    let pivot = &self.rows[j][j - self.first[j]];
                    self.rows[i][j - self.first[i]] = sum / pivot;
                } else {
                    if !(sum > T::zero()) {
                        return Err(i);
                    }
                    self.rows[i][i - self.first[i]] = sum.sqrt();
                }
            }
        }
        Ok(())
    }

    /// Solves L Lᵀ x = b in place after [`factor`](Self::factor).
    fn solve(&self, b: &mut [T]) {
        let n = self.rows.len();
        for i in 0..n {
            let first = self.first[i];
            let mut sum = b[i].clone();
            for (l, x) in self.rows[i][..i - first].iter().zip(&b[first..i]) {
                sum -= &(l.clone() * x);
            }
            b[i] = sum / &self.rows[i][i - first];
        }
        for i in (0..n).rev() {
            b[i] = b[i].clone() / &self.rows[i][i - self.first[i]];
            for k in self.first[i]..i {
                let update = self.rows[i][k - self.first[i]].clone() * &b[i];
                b[k] -= &update;
            }
        }
    }
}
