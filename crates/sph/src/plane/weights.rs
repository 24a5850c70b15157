//! Corrected pair weights in the plane (TWO-D.md): the positive weights closest to the
//! kernel's in the Kullback–Leibler sense whose vector row sums vanish.

use super::cloud::PlanarCloud;
use super::pairs::PlanarPair;
use thiserror::Error;
use wbsph_real::Real;

/// Why the planar corrected weights could not be computed.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum PlanarWeightError {
    /// The directions to a particle's neighbours leave a gap of at least π: no positive
    /// weights can make Σ_j c_ij n_ij = 0 there.
    #[error("corrected weights: particle {particle} at ({x}, {y}) is not surrounded by its neighbours (their directions leave a gap of {gap_degrees}° ≥ 180°): no positive weights balance it; use walls or periodic sides, a larger smoothing ratio, or less jitter")]
    NotSurrounded {
        /// The particle.
        particle: usize,
        /// Its x.
        x: String,
        /// Its y.
        y: String,
        /// The widest angular gap between neighbour directions.
        gap_degrees: String,
    },
    /// Newton's method did not reach zero row sums.
    #[error("corrected weights: Newton did not converge in {iterations} iterations (largest relative row sum {residual} at particle {particle}); try a larger smoothing ratio or less jitter")]
    NotConverged {
        /// Newton iterations done.
        iterations: usize,
        /// max_i |S_i| / Σ_j c_ij.
        residual: String,
        /// Where it is largest.
        particle: usize,
    },
    /// More particles than the solves' 32-bit indices reach.
    #[error("corrected weights: the cloud has {0} particles; they take at most 2^32 - 1")]
    TooManyParticles(usize),
}

/// What [`correct_planar_weights`] reports.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarCorrection<T> {
    /// Newton iterations.
    pub iterations: usize,
    /// Conjugate-gradient iterations, all Newton steps together.
    pub linear_iterations: usize,
    /// max_i |S_i| / Σ_j c_ij with the kernel weights (before).
    pub initial_residual: T,
    /// The same with the corrected weights.
    pub row_residual: T,
    /// The smallest and largest ratio c_ij / c⁰_ij.
    pub ratio_range: (T, T),
}

/// The real unknown a pair's right end carries, and the mirror flips of a ghost.
#[derive(Debug, Clone, Copy)]
struct RightEnd {
    /// 32 bits, as the lefts of the linear solves: their passes stream less.
    unknown: u32,
    /// (±1, ±1): λ of a mirror ghost is F λ_source, F = diag(±1, ±1).
    flip: [bool; 2],
    ghost: bool,
}

fn flipped<T: Real>(v: &[T; 2], flip: [bool; 2]) -> [T; 2] {
    core::array::from_fn(|a| if flip[a] { -v[a].clone() } else { v[a].clone() })
}

fn dot<T: Real>(a: &[T; 2], b: &[T; 2]) -> T {
    a[0].clone() * &b[0] + b[1].clone() * &a[1]
}

/// max_i |S_i|/Σ_j c_ij and where, over the real particles.
fn relative_residual<T: Real>(n: usize, pairs: &[PlanarPair<T>], sums: &[[T; 2]]) -> (T, usize) {
    let mut total = vec![T::zero(); n];
    for p in pairs {
        total[p.left] += &p.weight;
        if p.right < n {
            total[p.right] += &p.weight;
        }
    }
    let mut worst = (T::zero(), 0);
    for (i, (s, t)) in sums.iter().zip(&total).enumerate() {
        let r = (s[0].square() + s[1].square()).sqrt() / t;
        if !(r <= worst.0) {
            worst = (r, i);
        }
    }
    worst
}

/// The range of the first moments m_i that [`normalize_planar_moments`] divided by.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarNormalization<T> {
    /// min over real particles of m_i.
    pub smallest: T,
    /// max over real particles of m_i.
    pub largest: T,
}

/// Scales the kernel weights c_LR of `pairs` so that the discrete first moment is the
/// identity on average: c_LR ← 2 c_LR / (m_L + m_R), with
///
/// m_i = ½ tr M_i = (1/(2ω_i)) Σ_j c_ij r_ij,   M_i = (1/ω_i) Σ_j c_ij n_ij ⊗ (x_j − x_i),
///
/// the mean eigenvalue of the moment the pressure gradient is consistent with (TWO-D.md's
/// caveat). A kernel's lattice sum is not its integral: with the cubic spline on a square
/// lattice m = 1.0131 at ℓ = Δx, 1.0105 at 1.3 Δx and 0.851 at 0.8 Δx, so the scheme's
/// gravity waves run by √m too fast (or slow), an error that does not shrink with Δx at a
/// fixed ℓ/Δx. The scale is symmetric in L and R, so mass and momentum stay conserved; on
/// a lattice every m_i is the same up to rounding (ghosts take their source's), so the
/// row sums stay zero and the lake at rest stays balanced. Sums run in the gather's
/// quarter-turn order: a turned lattice gets the turned weights bit for bit.
pub fn normalize_planar_moments<T: Real>(
    cloud: &PlanarCloud<T>,
    pairs: &mut [PlanarPair<T>],
) -> PlanarNormalization<T> {
    let plan = crate::sweep::gather_plan(cloud, pairs);
    let real = cloud.real_len();
    let mut moments: Vec<T> = (0..real)
        .map(|i| {
            let sum = crate::sweep::gather_sum(plan.of(i), |(k, _)| {
                let p = &pairs[k as usize];
                p.weight.clone() * &p.distance
            });
            let mut m = sum / &cloud.volumes()[i];
            m.halve();
            m
        })
        .collect();
    let range = PlanarNormalization {
        smallest: moments
            .iter()
            .cloned()
            .reduce(|a, b| a.min(b))
            .expect("real particles"),
        largest: moments
            .iter()
            .cloned()
            .reduce(|a, b| a.max(b))
            .expect("real particles"),
    };
    let ghosts: Vec<T> = (cloud.images().iter())
        .map(|g| moments[g.source].clone())
        .collect();
    moments.extend(ghosts);
    let two = T::from_int(2);
    for p in pairs.iter_mut() {
        // m_L + m_R and m_R + m_L: the same bits, whichever end is real.
        let scale = two.clone() / (moments[p.left].clone() + &moments[p.right]);
        p.weight *= &scale;
    }
    range
}

/// Checks that every real particle is surrounded: the widest gap between the directions to
/// its neighbours (ghosts included) is below π.
pub fn check_surrounded<T: Real>(
    cloud: &PlanarCloud<T>,
    pairs: &[PlanarPair<T>],
) -> Result<(), PlanarWeightError> {
    let mut angles: Vec<Vec<f64>> = vec![Vec::new(); cloud.real_len()];
    for p in pairs {
        let (nx, ny) = (p.normal.x.as_f64(), p.normal.y.as_f64());
        angles[p.left].push(ny.atan2(nx));
        if cloud.is_real(p.right) {
            angles[p.right].push((-ny).atan2(-nx));
        }
    }
    for (i, a) in angles.iter_mut().enumerate() {
        a.sort_by(f64::total_cmp);
        let gap = match (a.first(), a.last()) {
            (Some(first), Some(last)) => {
                let wrap = first + core::f64::consts::TAU - last;
                a.windows(2).map(|w| w[1] - w[0]).fold(wrap, f64::max)
            }
            _ => core::f64::consts::TAU,
        };
        // A margin of 1e-9 rad: a gap of π up to rounding (a particle on a straight edge)
        // has no positive balance either.
        if gap >= core::f64::consts::PI - 1e-9 {
            let p = &cloud.positions()[i];
            return Err(PlanarWeightError::NotSurrounded {
                particle: i,
                x: p.x.to_string(),
                y: p.y.to_string(),
                gap_degrees: format!("{:.1}", gap.to_degrees()),
            });
        }
    }
    Ok(())
}

/// Replaces the weights c_LR of `pairs` (from [`build_planar_pairs`](super::build_planar_pairs)
/// on `cloud`) by the corrected weights of TWO-D.md: the positive weights closest to
/// c⁰_LR in the Kullback–Leibler sense with Σ_j c_ij n_ij = 0 at every real particle.
///
/// The minimiser is c_LR = c⁰_LR exp((λ_R − λ_L)·n_LR) with one λ_i ∈ ℝ² per real particle
/// and λ of a mirror ghost = F λ_source (F flips the mirrored components), so that a pair
/// (i, ghost of k) and its mirror partner (k, ghost of i) get the same weight. λ solves
/// S(λ) = 0, the gradient of the convex dual Σ c(λ); Newton's method needs the SPD system
/// −J δ = S with −J = Σ_pairs c n nᵀ (2 × 2 blocks, a weighted graph Laplacian), solved by
/// conjugate gradients preconditioned block-Jacobi (per particle, Σ c n nᵀ over its pairs:
/// the 2 × 2 diagonal block of −J without the −c n (F n)ᵀ term of a pair with its own mirror
/// ghost, which keeps it SPD and cheap) to a relative residual of 1e-6 (inexact Newton). The
/// constant shift of λ (its null space on a periodic rectangle) is harmless: CG stays in the
/// range. Steps are damped until the residual decreases. A solution exists iff every
/// particle is surrounded by its neighbours ([`check_surrounded`], checked first).
///
/// **Precision.** In f64 (and below) everything runs in `T`, from λ = 0. Above f64 the
/// problem is first solved in f64 (the pairs' weights and normals rounded to f64), and its
/// λ, rounded to `T`, starts Newton's method in `T`, whose linear solves then run in f64
/// too, to a relative residual of 1e-10: a Newton correction needs only a few correct
/// digits, while S(λ) and the weights are formed in `T`, so the weights still balance to
/// 32 ε of `T`; should those corrections stall short of it, Newton's method restarts from
/// the f64 solution with its solves in `T`. At 113 bits that replaces about eight Newton
/// steps with 600 conjugate-gradient iterations in MPFR by two or three steps whose MPFR
/// work is the weights' exponentials (`cargo bench --bench plane -- corrected_weights`).
pub fn correct_planar_weights<T: Real>(
    cloud: &PlanarCloud<T>,
    pairs: &mut [PlanarPair<T>],
) -> Result<PlanarCorrection<T>, PlanarWeightError> {
    if u32::try_from(cloud.len()).is_err() {
        return Err(PlanarWeightError::TooManyParticles(cloud.len()));
    }
    check_surrounded(cloud, pairs)?;
    let n = cloud.real_len();
    let ends: Vec<RightEnd> = pairs
        .iter()
        .map(|p| {
            if cloud.is_real(p.right) {
                RightEnd {
                    unknown: p.right as u32,
                    flip: [false, false],
                    ghost: false,
                }
            } else {
                let image = cloud.images()[p.right - n];
                RightEnd {
                    unknown: image.source as u32,
                    flip: image.flip,
                    ghost: true,
                }
            }
        })
        .collect();
    if T::precision() <= f64::MANTISSA_DIGITS {
        return newton(n, &ends, pairs, None, Linear::InType).map(|(c, _)| c);
    }
    let mut coarse: Vec<PlanarPair<f64>> = (pairs.iter())
        .map(|p| PlanarPair {
            left: p.left,
            right: p.right,
            normal: nalgebra::Vector2::new(p.normal.x.as_f64(), p.normal.y.as_f64()),
            offset: nalgebra::Vector2::new(p.offset.x.as_f64(), p.offset.y.as_f64()),
            distance: p.distance.as_f64(),
            weight: p.weight.as_f64(),
        })
        .collect();
    let (first, lambda) = newton(n, &ends, &mut coarse, None, Linear::InType)?;
    let start: Vec<[T; 2]> = (lambda.iter())
        .map(|l| [T::from_f64_rounded(l[0]), T::from_f64_rounded(l[1])])
        .collect();
    let kernel: Vec<T> = pairs.iter().map(|p| p.weight.clone()).collect();
    let polished = match newton(n, &ends, pairs, Some(start.clone()), Linear::F64) {
        Ok((polished, _)) => polished,
        // The f64 corrections stalled short of the type's round-off (seen on one jittered
        // periodic cloud at 9e-27): finish from the f64 solution with the solves in `T`.
        Err(PlanarWeightError::NotConverged { .. }) => {
            for (p, c) in pairs.iter_mut().zip(kernel) {
                p.weight = c;
            }
            newton(n, &ends, pairs, Some(start), Linear::InType)?.0
        }
        Err(other) => return Err(other),
    };
    // The polish's initial residual is the kernel weights' in `T`: it starts from them.
    Ok(PlanarCorrection {
        iterations: first.iterations + polished.iterations,
        linear_iterations: first.linear_iterations + polished.linear_iterations,
        ..polished
    })
}

/// Where a Newton step's linear system is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Linear {
    /// In the problem's type, to a relative residual of 1e-6.
    InType,
    /// In f64, to a relative residual of 1e-10 (a polish above f64).
    F64,
}

/// S_i = Σ_j c_ij n_ij at the `n` real particles ([`planar_row_sums`](super::planar_row_sums) without the cloud: a
/// pair's right end is real iff its index is below `n`).
fn row_sums<T: Real>(n: usize, pairs: &[PlanarPair<T>]) -> Vec<[T; 2]> {
    let mut sums = vec![[T::zero(), T::zero()]; n];
    // Products into reused temporaries (no MPFR allocation a pair): the same roundings.
    let (mut cx, mut cy) = (T::zero(), T::zero());
    for p in pairs {
        cx.assign_mul(&p.weight, &p.normal.x);
        cy.assign_mul(&p.weight, &p.normal.y);
        sums[p.left][0] += &cx;
        sums[p.left][1] += &cy;
        if p.right < n {
            sums[p.right][0] -= &cx;
            sums[p.right][1] -= &cy;
        }
    }
    sums
}

/// Newton's method for the corrected weights of `pairs` (see [`correct_planar_weights`])
/// from λ = `start` (0 if `None`), the weights c⁰ being the pairs' weights on entry; returns
/// the report and λ.
fn newton<T: Real>(
    n: usize,
    ends: &[RightEnd],
    pairs: &mut [PlanarPair<T>],
    start: Option<Vec<[T; 2]>>,
    linear: Linear,
) -> Result<(PlanarCorrection<T>, Vec<[T; 2]>), PlanarWeightError> {
    let base: Vec<T> = pairs.iter().map(|p| p.weight.clone()).collect();
    let normals: Vec<[T; 2]> = pairs
        .iter()
        .map(|p| [p.normal.x.clone(), p.normal.y.clone()])
        .collect();
    let zero2 = || [T::zero(), T::zero()];
    // c = c⁰ exp((F λ_R − λ_L)·n) a pair at a time, into reused temporaries (above f64 the
    // by-value form allocated and freed eight MPFR values a pair): the roundings of
    // `c⁰ * dot(flipped(λ_R) − λ_L, n).exp()`, in its order.
    let set_weights = |lambda: &[[T; 2]], pairs: &mut [PlanarPair<T>]| {
        let [mut d0, mut d1, mut y, mut term] = core::array::from_fn(|_| T::zero());
        for (k, p) in pairs.iter_mut().enumerate() {
            let e = ends[k];
            for (a, d) in [&mut d0, &mut d1].into_iter().enumerate() {
                d.clone_from(&lambda[e.unknown as usize][a]);
                if e.flip[a] {
                    d.negate();
                }
                *d -= &lambda[p.left][a];
            }
            // dot(d, n) = d₀ n₀ + n₁ d₁.
            y.assign_mul(&d0, &normals[k][0]);
            term.assign_mul(&normals[k][1], &d1);
            y += &term;
            y.exp_assign();
            p.weight.assign_mul(&base[k], &y);
        }
    };
    let norm = |v: &[[T; 2]]| {
        v.iter()
            .fold(T::zero(), |acc, s| acc + s[0].square() + s[1].square())
            .sqrt()
    };
    let initial_residual = relative_residual(n, pairs, &row_sums(n, pairs)).0;
    let mut lambda = match start {
        Some(start) => {
            set_weights(&start, pairs);
            start
        }
        None => vec![zero2(); n],
    };
    let mut sums = row_sums(n, pairs);
    let tolerance = T::epsilon() * T::from_int(32);
    let max_iterations = 60;
    let mut linear_iterations = 0;
    let mut iterations = 0;
    let mut stalled = 0;
    let lefts: Vec<u32> = pairs.iter().map(|p| p.left as u32).collect();
    let normals64: Vec<[f64; 2]> = match linear {
        Linear::F64 => normals
            .iter()
            .map(|v| [v[0].as_f64(), v[1].as_f64()])
            .collect(),
        Linear::InType => Vec::new(),
    };
    loop {
        let (residual, particle) = relative_residual(n, pairs, &sums);
        if residual <= tolerance || (stalled >= 3 && residual <= tolerance.clone() * T::from_int(8))
        {
            // The range of c/c⁰ (Real::min and max's choices, without a value a pair).
            let mut low: Option<T> = None;
            let mut high: Option<T> = None;
            let mut r = T::zero();
            for (p, c0) in pairs.iter().zip(&base) {
                r.assign_div(&p.weight, c0);
                match &mut low {
                    Some(l) if !(r < *l) => {}
                    Some(l) => l.clone_from(&r),
                    None => low = Some(r.clone()),
                }
                match &mut high {
                    Some(h) if !(r > *h) => {}
                    Some(h) => h.clone_from(&r),
                    None => high = Some(r.clone()),
                }
            }
            let correction = PlanarCorrection {
                iterations,
                linear_iterations,
                initial_residual,
                row_residual: residual,
                ratio_range: (low.unwrap_or_else(T::one), high.unwrap_or_else(T::one)),
            };
            return Ok((correction, lambda));
        }
        if iterations == max_iterations || !residual.is_finite() {
            return Err(PlanarWeightError::NotConverged {
                iterations,
                residual: residual.to_string(),
                particle,
            });
        }
        iterations += 1;
        let weights: Vec<T> = pairs.iter().map(|p| p.weight.clone()).collect();
        let delta = match linear {
            Linear::InType => {
                let system = System {
                    n,
                    ends,
                    lefts: &lefts,
                    weights: &weights,
                    normals: &normals,
                };
                let (delta, used) = system.solve(&sums, &T::from_ratio(1, 1_000_000));
                linear_iterations += used;
                delta
            }
            Linear::F64 => {
                let weights64: Vec<f64> = weights.iter().map(T::as_f64).collect();
                let sums64: Vec<[f64; 2]> = sums
                    .iter()
                    .map(|s| [s[0].as_f64(), s[1].as_f64()])
                    .collect();
                let system = System {
                    n,
                    ends,
                    lefts: &lefts,
                    weights: &weights64,
                    normals: &normals64,
                };
                let (delta, used) = system.solve(&sums64, &1e-10);
                linear_iterations += used;
                (delta.iter())
                    .map(|d| [T::from_f64_rounded(d[0]), T::from_f64_rounded(d[1])])
                    .collect()
            }
        };
        // Damped step: halve until ‖S‖ decreases.
        let current = norm(&sums);
        let mut step = T::one();
        let mut accepted = false;
        for _ in 0..40 {
            let trial: Vec<[T; 2]> = lambda
                .iter()
                .zip(&delta)
                .map(|(l, dl)| {
                    [
                        l[0].clone() + step.clone() * &dl[0],
                        l[1].clone() + step.clone() * &dl[1],
                    ]
                })
                .collect();
            match linear {
                Linear::InType => set_weights(&trial, pairs),
                // A polish step is tiny: c ← c exp(y) from the current weights, by its
                // Taylor polynomial where that is exact to the type's rounding.
                Linear::F64 => scale_weights(ends, pairs, &weights, (&delta, &step), &normals),
            }
            let trial_sums = row_sums(n, pairs);
            if norm(&trial_sums) < current {
                lambda = trial;
                sums = trial_sums;
                accepted = true;
                break;
            }
            step.halve();
        }
        if !accepted {
            match linear {
                Linear::InType => set_weights(&lambda, pairs),
                Linear::F64 => {
                    for (p, w) in pairs.iter_mut().zip(&weights) {
                        p.weight.clone_from(w);
                    }
                }
            }
            stalled += 1;
        } else {
            stalled = 0;
        }
        if stalled >= 3 {
            let (residual, particle) = relative_residual(n, pairs, &sums);
            if !(residual <= tolerance.clone() * T::from_int(8)) {
                return Err(PlanarWeightError::NotConverged {
                    iterations,
                    residual: residual.to_string(),
                    particle,
                });
            }
        }
    }
}

/// The weights after the step `step` δ from the weights `weights`:
/// c_LR ← c_LR exp(y), y = step (F δ_R − δ_L)·n_LR, by the Taylor polynomial 1 + y + …
/// of the fewest terms whose remainder y^{k+1}/(k+1)! is below ε/4 (up to k = 3; judged on
/// |y| in f64), else by `exp`. In place, with reused temporaries: no MPFR allocation a pair.
fn scale_weights<T: Real>(
    ends: &[RightEnd],
    pairs: &mut [PlanarPair<T>],
    weights: &[T],
    (delta, step): (&[[T; 2]], &T),
    normals: &[[T; 2]],
) {
    let quarter_epsilon = T::epsilon().as_f64() / 4.0;
    let (half, third) = (T::from_ratio(1, 2), T::from_ratio(1, 3));
    let [mut d0, mut d1, mut y, mut term, mut poly] = core::array::from_fn(|_| T::zero());
    for (k, (p, w)) in pairs.iter_mut().zip(weights).enumerate() {
        let e = ends[k];
        // d = F δ_R − δ_L, a component at a time.
        for (a, d) in [&mut d0, &mut d1].into_iter().enumerate() {
            let (right, left) = (&delta[e.unknown as usize][a], &delta[p.left][a]);
            if e.flip[a] {
                d.assign_add(right, left);
                d.negate();
            } else {
                d.assign_sub(right, left);
            }
        }
        y.assign_mul(&d0, &normals[k][0]);
        term.assign_mul(&d1, &normals[k][1]);
        y += &term;
        y *= step;
        let size = y.as_f64().abs();
        let terms = (1..=3).find(|&k| {
            let factorial = [1.0, 2.0, 6.0, 24.0][k];
            size.powi(k as i32 + 1) / factorial <= quarter_epsilon
        });
        match terms {
            // Horner: y (1 + y/2 (1 + y/3)), then c (1 + that).
            Some(terms) => {
                poly.clone_from(&y);
                if terms >= 2 {
                    if terms == 3 {
                        term.assign_mul(&y, &third);
                        term += &T::one();
                        term *= &half;
                    } else {
                        term.clone_from(&half);
                    }
                    term *= &y;
                    term += &T::one();
                    poly *= &term;
                }
                p.weight.assign_mul(w, &poly);
                p.weight += w;
            }
            None => p.weight = w.clone() * y.exp(),
        }
    }
}

/// A Newton step's system −J δ = S at the current weights, in some float type.
struct System<'a, U> {
    n: usize,
    ends: &'a [RightEnd],
    lefts: &'a [u32],
    weights: &'a [U],
    normals: &'a [[U; 2]],
}

impl<U: Real> System<'_, U> {
    /// δ by preconditioned CG from 0 to ‖r‖ ≤ `relative` ‖S‖ (or until the curvature
    /// fails), and the iterations used.
    fn solve(&self, sums: &[[U; 2]], relative: &U) -> (Vec<[U; 2]>, usize) {
        let (n, ends, normals) = (self.n, self.ends, self.normals);
        let zero2 = || [U::zero(), U::zero()];
        let norm = |v: &[[U; 2]]| {
            v.iter()
                .fold(U::zero(), |acc, s| acc + s[0].square() + s[1].square())
                .sqrt()
        };
        // The operator A = −J at the current weights, applied to v.
        let apply = |v: &[[U; 2]], out: &mut [[U; 2]]| {
            for o in out.iter_mut() {
                *o = zero2();
            }
            for (k, (&left, weight)) in self.lefts.iter().zip(self.weights).enumerate() {
                let (e, left) = (ends[k], left as usize);
                let unknown = e.unknown as usize;
                let nk = &normals[k];
                let w = dot(nk, &v[left]);
                let u = dot(nk, &flipped(&v[unknown], e.flip));
                let scale = weight.clone() * (w - &u);
                for a in 0..2 {
                    let t = scale.clone() * &nk[a];
                    out[left][a] += &t;
                    if !e.ghost {
                        out[unknown][a] -= &t;
                    }
                }
            }
        };
        // Block-Jacobi preconditioner: the inverse of each particle's Σ c n nᵀ (its diagonal
        // block of A, less the own-ghost coupling −c n (F n)ᵀ; still SPD).
        let mut blocks = vec![[U::zero(), U::zero(), U::zero()]; n];
        for (k, (&left, weight)) in self.lefts.iter().zip(self.weights).enumerate() {
            let e = ends[k];
            let nk = &normals[k];
            let mut add = |i: usize, scale: U| {
                let c = weight.clone() * scale;
                blocks[i][0] += &(c.clone() * &nk[0] * &nk[0]);
                blocks[i][1] += &(c.clone() * &nk[0] * &nk[1]);
                blocks[i][2] += &(c * &nk[1] * &nk[1]);
            };
            add(left as usize, U::one());
            if !e.ghost {
                add(e.unknown as usize, U::one());
            }
        }
        // The blocks' determinants once, not at every iteration.
        let dets: Vec<U> = (blocks.iter())
            .map(|b| b[0].clone() * &b[2] - b[1].clone() * &b[1])
            .collect();
        let precondition = |r: &[[U; 2]], out: &mut [[U; 2]]| {
            for (i, (b, det)) in blocks.iter().zip(&dets).enumerate() {
                out[i] = [
                    (b[2].clone() * &r[i][0] - b[1].clone() * &r[i][1]) / det,
                    (b[0].clone() * &r[i][1] - b[1].clone() * &r[i][0]) / det,
                ];
            }
        };
        let mut iterations = 0;
        let mut delta = vec![zero2(); n];
        let mut r = sums.to_vec();
        let mut z = vec![zero2(); n];
        precondition(&r, &mut z);
        let mut d = z.clone();
        let mut ad = vec![zero2(); n];
        let dotv =
            |a: &[[U; 2]], b: &[[U; 2]]| a.iter().zip(b).fold(U::zero(), |s, (x, y)| s + dot(x, y));
        let mut rz = dotv(&r, &z);
        let target = norm(sums) * relative;
        for _ in 0..20 * n.max(50) {
            if norm(&r) <= target {
                break;
            }
            iterations += 1;
            apply(&d, &mut ad);
            let curvature = dotv(&d, &ad);
            if !curvature.gt_zero() {
                break;
            }
            let alpha = rz.clone() / &curvature;
            for i in 0..n {
                for a in 0..2 {
                    delta[i][a] += &(alpha.clone() * &d[i][a]);
                    r[i][a] -= &(alpha.clone() * &ad[i][a]);
                }
            }
            precondition(&r, &mut z);
            let rz_next = dotv(&r, &z);
            let beta = rz_next.clone() / &rz;
            rz = rz_next;
            for i in 0..n {
                for a in 0..2 {
                    d[i][a] = z[i][a].clone() + beta.clone() * &d[i][a];
                }
            }
        }
        (delta, iterations)
    }
}
