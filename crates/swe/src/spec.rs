//! The line's model specification: the interval, its particles, boundaries, smoothing
//! length and gravity, turned into a [`ShallowWater`] model on any operator.

use crate::error::ShortSupport;
use crate::ghosts::{GhostRule, Imposed};
use crate::{Boundary, ModelError, ShallowWater, Side, Topography};
use wbsph_kernels::Kernel;
use wbsph_real::Real;
use wbsph_riemann::NumericalFlux;
use wbsph_sph::{
    build_graded_pairs, build_pairs, correct_weights, Cloud, GhostImage, HybridSph, Line, Pair,
    Particles, SpatialOperator, Sph, VolumeKind, WeightKind,
};

/// How the real particles are laid out.
#[derive(Debug, Clone, PartialEq)]
enum Layout<T> {
    Uniform(usize),
    Given(Particles<T>),
    Jittered {
        count: usize,
        amplitude: T,
        seed: u64,
        volumes: VolumeKind,
    },
    /// Jitter asked of a given particle set: an error at build time.
    JitteredGiven,
}

/// Everything that defines a model except the kernel, the flux and the bottom: domain,
/// particles, boundaries, smoothing length and gravity. Build it with
/// [`ModelSpec::build`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModelSpec<T> {
    a: T,
    b: T,
    layout: Layout<T>,
    left: Boundary<T>,
    right: Boundary<T>,
    smoothing_ratio: T,
    gravity: T,
    weights: WeightKind,
    /// ℓ_i = ratio · ω_i per particle (a graded line) instead of one ℓ = ratio · Δx.
    graded: bool,
}

impl<T: Real> ModelSpec<T> {
    /// `count` particles at the cell centres of [a, b] with ω = Δx = (b − a)/count, walls on
    /// both sides, ℓ = Δx, g = 9.81 (as 981/100 at the type's precision).
    pub fn uniform(a: T, b: T, count: usize) -> Self {
        Self {
            a,
            b,
            layout: Layout::Uniform(count),
            left: Boundary::Wall,
            right: Boundary::Wall,
            smoothing_ratio: T::one(),
            gravity: T::from_ratio(981, 100),
            weights: WeightKind::Kernel,
            graded: false,
        }
    }

    /// Gives every particle its own smoothing length ℓ_i = ratio · ω_i (in 1D a particle's
    /// volume is its spacing: a graded line, e.g. [`LineGrading`](wbsph_sph::LineGrading)'s
    /// particles), each pair interacting under ℓ_LR = (ℓ_L + ℓ_R)/2
    /// ([`build_graded_pairs`]); ghosts carry their source's ℓ. On uniform particles it is the
    /// uniform spec bit for bit.
    pub fn with_graded_smoothing(mut self) -> Self {
        self.graded = true;
        self
    }

    /// The particles of `rule` on this spec's [a, b] with ℓ_i = ratio · ω_i
    /// ([`with_graded_smoothing`](Self::with_graded_smoothing)), the rest of the spec
    /// (boundaries, ratio, gravity, weights) kept: a built-in case on a graded line.
    pub fn with_line_grading(mut self, rule: &wbsph_sph::LineGrading) -> Result<Self, ModelError> {
        let particles = rule.particles(&self.a, &self.b)?;
        self.layout = Layout::Given(particles);
        Ok(self.with_graded_smoothing())
    }

    /// Given particles on [a, b] (strictly inside it), otherwise as [`uniform`](Self::uniform).
    pub fn with_particles(a: T, b: T, particles: Particles<T>) -> Self {
        Self {
            layout: Layout::Given(particles),
            ..Self::uniform(a, b, 0)
        }
    }

    /// Sets the boundary conditions.
    pub fn with_boundaries(mut self, left: Boundary<T>, right: Boundary<T>) -> Self {
        self.left = left;
        self.right = right;
        self
    }

    /// Sets ℓ/Δx, with Δx = (b − a)/N the mean spacing.
    pub fn with_smoothing_ratio(mut self, ratio: T) -> Self {
        self.smoothing_ratio = ratio;
        self
    }

    /// Perturbs the uniform particles: x_i = a + (i + ½ + F r_i) Δx with r_i uniform in
    /// [−1, 1) from `seed` and volumes of `volumes` (see [`Particles::jittered`]). Applies to
    /// a uniform layout; given particle sets are rejected at build time.
    pub fn with_jitter(mut self, amplitude: T, seed: u64, volumes: VolumeKind) -> Self {
        self.layout = match self.layout {
            Layout::Uniform(count) | Layout::Jittered { count, .. } => Layout::Jittered {
                count,
                amplitude,
                seed,
                volumes,
            },
            Layout::Given(_) | Layout::JitteredGiven => Layout::JitteredGiven,
        };
        self
    }

    /// Chooses the pair weights of the SPH operators: the paper's (default) or the corrected
    /// zero-row-sum weights ([`correct_weights`]).
    pub fn with_weights(mut self, weights: WeightKind) -> Self {
        self.weights = weights;
        self
    }

    /// The pair weights chosen.
    pub fn weights(&self) -> WeightKind {
        self.weights
    }

    /// The pairs of `cloud` for `kernel` and ℓ = `ell`, with the chosen weights.
    pub fn pairs<K: Kernel>(
        &self,
        cloud: &Cloud<T>,
        kernel: &K,
        ell: &T,
    ) -> Result<Vec<Pair<T>>, ModelError> {
        self.pairs_of(cloud, kernel, ell, None)
    }

    /// [`pairs`](Self::pairs), graded when `lengths` (ℓ_i at every cloud index) are given
    /// (`ell` is then the longest, for messages).
    fn pairs_of<K: Kernel>(
        &self,
        cloud: &Cloud<T>,
        kernel: &K,
        ell: &T,
        lengths: Option<&[T]>,
    ) -> Result<Vec<Pair<T>>, ModelError> {
        if matches!(
            self.weights,
            WeightKind::Normalized | WeightKind::Consistent
        ) {
            return Err(ModelError::WeightsPlanarOnly(self.weights.name()));
        }
        let mut pairs = match lengths {
            Some(lengths) => build_graded_pairs(cloud, kernel, lengths),
            None => build_pairs(cloud, kernel, ell),
        };
        self.check_neighbours(cloud, &pairs, kernel, ell)?;
        if self.weights == WeightKind::Corrected {
            correct_weights(cloud, &mut pairs)?;
        }
        Ok(pairs)
    }

    /// Every real particle of `cloud` must be in a pair, or it would never evolve. If one is
    /// not, the error names it and the smallest ratio ℓ/Δx that gives every particle a
    /// neighbour: κℓ must exceed the widest gap D between a particle and its nearest
    /// neighbour (ghost images included: 2 (x_0 − a) at a mirrored end, the wrap-around gap
    /// at a periodic one), so ℓ/Δx > D/(κ Δx) with Δx = (b − a)/N.
    fn check_neighbours<K: Kernel>(
        &self,
        cloud: &Cloud<T>,
        pairs: &[Pair<T>],
        kernel: &K,
        ell: &T,
    ) -> Result<(), ModelError> {
        let real = cloud.real();
        let mut paired = vec![false; real.len()];
        for pair in pairs {
            for k in [pair.left, pair.right] {
                if real.contains(&k) {
                    paired[k - real.start] = true;
                }
            }
        }
        let Some(lonely) = paired.iter().position(|p| !p) else {
            return Ok(());
        };
        let x = &cloud.positions()[real.clone()];
        let n = x.len();
        let length = self.b.clone() - &self.a;
        let periodic = matches!(self.left, Boundary::Periodic);
        let wrap = || x[0].clone() - &self.a + (self.b.clone() - &x[n - 1]);
        let two = T::from_int(2);
        let mut widest = T::zero();
        for i in 0..n {
            let left_gap = if i > 0 {
                x[i].clone() - &x[i - 1]
            } else if periodic {
                wrap()
            } else {
                (x[0].clone() - &self.a) * &two
            };
            let right_gap = if i + 1 < n {
                x[i + 1].clone() - &x[i]
            } else if periodic {
                wrap()
            } else {
                (self.b.clone() - &x[n - 1]) * &two
            };
            let nearest = left_gap.min(right_gap);
            if nearest > widest {
                widest = nearest;
            }
        }
        let spacing = length / T::from_int(n as i64);
        let smallest = widest.clone() / (kernel.support::<T>() * &spacing);
        Err(ModelError::SmoothingTooShort(Box::new(ShortSupport {
            ratio: self.smoothing_ratio.to_string(),
            index: lonely,
            x: x[lonely].to_string(),
            reach: (kernel.support::<T>() * ell).to_string(),
            gap: widest.to_string(),
            // Rounded up to four decimals, so that every ratio above the figure works, but not
            // for the round-off in the gaps (0.5 on uniform particles, not 0.5001).
            smallest: ((smallest.as_f64() * (1e4 - 1e-6)).ceil() / 1e4).to_string(),
        })))
    }

    /// Builds a model on an SPH pair operator: ghosts fill κℓ, the pairs are built with the
    /// chosen weights, and `make` turns the cloud, the pairs and g into the operator.
    pub fn build_pairwise<K: Kernel, O: SpatialOperator<T, Geometry = Line>>(
        &self,
        bottom: Vec<T>,
        kernel: &K,
        make: impl FnOnce(Cloud<T>, Vec<Pair<T>>, T) -> Result<O, ModelError>,
    ) -> Result<ShallowWater<T, O>, ModelError> {
        self.build_pairwise_with_ghosts(bottom, kernel, &kernel.support::<T>(), make)
    }

    /// [`build_pairwise`](Self::build_pairwise) with the ghosts laid over `ghost_support` · ℓ
    /// instead of κℓ (the pairs still reach κℓ): a second-order operator such as
    /// `wbsph_sph::SphHr2` needs the slopes of the ghosts in its pairs, hence ghosts past
    /// them; 2κ gives every such ghost a full stencil whatever the spacing.
    pub fn build_pairwise_with_ghosts<K: Kernel, O: SpatialOperator<T, Geometry = Line>>(
        &self,
        bottom: Vec<T>,
        kernel: &K,
        ghost_support: &T,
        make: impl FnOnce(Cloud<T>, Vec<Pair<T>>, T) -> Result<O, ModelError>,
    ) -> Result<ShallowWater<T, O>, ModelError> {
        let particles = self.particles()?;
        let LineLayout {
            cloud,
            bottom,
            ghosts,
            smoothing_length,
            lengths,
        } = self.lay_out(particles, bottom, ghost_support)?;
        let pairs = self.pairs_of(&cloud, kernel, &smoothing_length, lengths.as_deref())?;
        let operator = make(cloud, pairs, self.gravity.clone())?;
        Ok(ShallowWater::from_parts(
            operator,
            bottom,
            ghosts,
            smoothing_length,
        ))
    }

    /// Sets g.
    pub fn with_gravity(mut self, gravity: T) -> Self {
        self.gravity = gravity;
        self
    }

    /// g (9.81 unless set).
    pub fn gravity(&self) -> &T {
        &self.gravity
    }

    /// Builds the hybrid SPH model with the bottom `topography` evaluated at the particles.
    pub fn build<K: Kernel, F: NumericalFlux>(
        &self,
        topography: &Topography<T>,
        kernel: &K,
        flux: F,
    ) -> Result<ShallowWater<T, HybridSph<T, F>>, ModelError> {
        let bottom = self.bottom_at_particles(topography)?;
        self.build_with_bottom(bottom, kernel, flux)
    }

    /// Builds the hybrid SPH model with the bottom Z_i given at each real particle.
    pub fn build_with_bottom<K: Kernel, F: NumericalFlux>(
        &self,
        bottom: Vec<T>,
        kernel: &K,
        flux: F,
    ) -> Result<ShallowWater<T, HybridSph<T, F>>, ModelError> {
        self.build_pairwise(bottom, kernel, |cloud, pairs, g| {
            HybridSph::with_pairs(cloud, pairs, Sph::new(flux), g).map_err(ModelError::from)
        })
    }

    /// Z at the particles of this spec.
    pub fn bottom_at_particles(&self, topography: &Topography<T>) -> Result<Vec<T>, ModelError> {
        Ok(self
            .particles()?
            .positions()
            .iter()
            .map(|x| topography.elevation(x))
            .collect())
    }

    /// Builds a model on any [`SpatialOperator`]: ghosts fill `support` · ℓ beyond each
    /// boundary, and `make` turns the cloud, ℓ and g into the operator.
    pub fn build_operator<O: SpatialOperator<T, Geometry = Line>>(
        &self,
        bottom: Vec<T>,
        support: &T,
        make: impl FnOnce(Cloud<T>, &T, T) -> Result<O, ModelError>,
    ) -> Result<ShallowWater<T, O>, ModelError> {
        let particles = self.particles()?;
        self.build_on(particles, bottom, support, make)
    }

    /// The real particles this spec lays out (validated).
    pub fn particles(&self) -> Result<Particles<T>, ModelError> {
        if !(self.a.is_finite() && self.b.is_finite() && self.a < self.b) {
            return Err(ModelError::Domain {
                a: self.a.to_string(),
                b: self.b.to_string(),
            });
        }
        Ok(match &self.layout {
            Layout::Uniform(count) => Particles::uniform(&self.a, &self.b, *count)?,
            Layout::Given(particles) => particles.clone(),
            Layout::JitteredGiven => return Err(ModelError::JitterGiven),
            Layout::Jittered {
                count,
                amplitude,
                seed,
                volumes,
            } => Particles::jittered(&self.a, &self.b, *count, amplitude, *seed, *volumes)?,
        })
    }

    fn check_boundary(&self, side: Side, boundary: &Boundary<T>) -> Result<(), ModelError> {
        let fail = |parameter, value: &T, requirement| ModelError::BoundaryParameter {
            side: side.name(),
            parameter,
            value: value.to_string(),
            requirement,
        };
        match boundary {
            Boundary::Inflow { discharge } if !discharge.is_finite() => {
                Err(fail("discharge", discharge, "must be finite"))
            }
            Boundary::Outflow { depth } if !(depth.is_finite() && *depth > T::zero()) => {
                Err(fail("depth", depth, "must be positive and finite"))
            }
            _ => Ok(()),
        }
    }

    fn build_on<O: SpatialOperator<T, Geometry = Line>>(
        &self,
        particles: Particles<T>,
        bottom: Vec<T>,
        support: &T,
        make: impl FnOnce(Cloud<T>, &T, T) -> Result<O, ModelError>,
    ) -> Result<ShallowWater<T, O>, ModelError> {
        let LineLayout {
            cloud,
            bottom,
            ghosts,
            smoothing_length,
            lengths: _,
        } = self.lay_out(particles, bottom, support)?;
        let operator = make(cloud, &smoothing_length, self.gravity.clone())?;
        Ok(ShallowWater::from_parts(
            operator,
            bottom,
            ghosts,
            smoothing_length,
        ))
    }

    /// The cloud (real particles and ghosts within the kernel support `support` × ℓ of the
    /// ends), the bottom at every cloud index, the ghost rules and ℓ: everything of a model
    /// but its operator, checked, and built once per float type rather than per operator.
    fn lay_out(
        &self,
        particles: Particles<T>,
        bottom: Vec<T>,
        support: &T,
    ) -> Result<LineLayout<T>, ModelError> {
        let n = particles.len();
        if bottom.len() != n {
            return Err(ModelError::Length {
                field: "z",
                got: bottom.len(),
                expected: n,
            });
        }
        let x = particles.positions();
        for (index, z) in bottom.iter().enumerate() {
            if !z.is_finite() {
                return Err(ModelError::InvalidValue {
                    field: "z",
                    index,
                    x: x[index].to_string(),
                    value: z.to_string(),
                    requirement: "must be finite",
                });
            }
        }
        for (index, xi) in x.iter().enumerate() {
            if !(*xi > self.a && *xi < self.b) {
                return Err(ModelError::ParticleOutsideDomain {
                    index,
                    x: xi.to_string(),
                    a: self.a.to_string(),
                    b: self.b.to_string(),
                });
            }
        }
        let periodic = |b: &Boundary<T>| matches!(b, Boundary::Periodic);
        if periodic(&self.left) != periodic(&self.right) {
            return Err(ModelError::PeriodicMismatch {
                left: self.left.to_string(),
                right: self.right.to_string(),
            });
        }
        self.check_boundary(Side::Left, &self.left)?;
        self.check_boundary(Side::Right, &self.right)?;
        if !(self.gravity.is_finite() && self.gravity > T::zero()) {
            return Err(ModelError::Gravity(self.gravity.to_string()));
        }
        if !(self.smoothing_ratio.is_finite() && self.smoothing_ratio > T::zero()) {
            return Err(ModelError::SmoothingRatio(self.smoothing_ratio.to_string()));
        }
        let length = self.b.clone() - &self.a;
        let w = particles.volumes();
        // A graded line: ℓ_k = ratio ω_k, and particle k's ghost is within reach of a pair
        // while it is closer to the end than support (ℓ_k + ℓ_max)/2.
        let graded: Option<Vec<T>> = self.graded.then(|| {
            w.iter()
                .map(|w| w.clone() * &self.smoothing_ratio)
                .collect()
        });
        let ell = match &graded {
            Some(lengths) => (lengths.iter()).fold(lengths[0].clone(), |m, l| m.max(l.clone())),
            None => length.clone() / T::from_int(n as i64) * &self.smoothing_ratio,
        };
        let reach = support.clone() * &ell;
        let half = T::from_ratio(1, 2);
        let reach_of = |k: usize| match &graded {
            Some(lengths) => (lengths[k].clone() + &ell) * &half * support,
            None => reach.clone(),
        };
        if reach >= length {
            return Err(ModelError::DomainTooShort {
                length: length.to_string(),
                reach: reach.to_string(),
            });
        }

        // Ghosts: for each side, the sources k whose image lies within κℓ of the boundary,
        // in increasing order of the ghost position.
        let near_left: Vec<usize> = (0..n)
            .filter(|&k| x[k].clone() - &self.a < reach_of(k))
            .collect();
        let near_right: Vec<usize> = (0..n)
            .filter(|&k| self.b.clone() - &x[k] < reach_of(k))
            .collect();
        let two = T::from_int(2);
        let (left_sources, left_ghosts): (Vec<usize>, Vec<(T, T)>) = if periodic(&self.left) {
            near_right
                .iter()
                .map(|&k| (k, (x[k].clone() - &length, w[k].clone())))
                .unzip()
        } else {
            near_left
                .iter()
                .rev()
                .map(|&k| (k, (self.a.clone() * &two - &x[k], w[k].clone())))
                .unzip()
        };
        let (right_sources, right_ghosts): (Vec<usize>, Vec<(T, T)>) = if periodic(&self.right) {
            near_left
                .iter()
                .map(|&k| (k, (x[k].clone() + &length, w[k].clone())))
                .unzip()
        } else {
            near_right
                .iter()
                .rev()
                .map(|&k| (k, (self.b.clone() * &two - &x[k], w[k].clone())))
                .unzip()
        };
        let offset = left_sources.len();
        let images = left_sources
            .iter()
            .map(|&k| (k, !periodic(&self.left)))
            .chain(right_sources.iter().map(|&k| (k, !periodic(&self.right))))
            .map(|(k, mirrored)| GhostImage {
                source: k + offset,
                mirrored,
            })
            .collect();
        let cloud =
            Cloud::with_ghosts(&particles, left_ghosts, right_ghosts)?.with_images(images)?;
        // One rule per ghost: the copy of its source (the discharge negated at a wall), or
        // the state an inflow or outflow side imposes from its nearest real particle.
        let rule = |index: usize, source: usize, side: Side| {
            let (boundary, anchor) = match side {
                Side::Left => (&self.left, offset),
                Side::Right => (&self.right, offset + n - 1),
            };
            GhostRule {
                ghost: index,
                source,
                reflect: [matches!(boundary, Boundary::Wall), false],
                imposed: boundary.imposes_state().then(|| Imposed {
                    boundary: boundary.clone(),
                    side,
                    axis: 0,
                    anchor,
                    reflect_tangential: false,
                }),
            }
        };
        let mut ghosts = Vec::with_capacity(left_sources.len() + right_sources.len());
        for (index, &k) in left_sources.iter().enumerate() {
            ghosts.push(rule(index, k + offset, Side::Left));
        }
        for (j, &k) in right_sources.iter().enumerate() {
            ghosts.push(rule(offset + n + j, k + offset, Side::Right));
        }
        let mut z_cloud = Vec::with_capacity(cloud.len());
        z_cloud.extend(left_sources.iter().map(|&k| bottom[k].clone()));
        z_cloud.extend(bottom.iter().cloned());
        z_cloud.extend(right_sources.iter().map(|&k| bottom[k].clone()));
        let lengths = graded.map(|real| {
            let mut all = Vec::with_capacity(cloud.len());
            all.extend(left_sources.iter().map(|&k| real[k].clone()));
            all.extend(real.iter().cloned());
            all.extend(right_sources.iter().map(|&k| real[k].clone()));
            all
        });
        Ok(LineLayout {
            cloud,
            bottom: z_cloud,
            ghosts,
            smoothing_length: ell,
            lengths,
        })
    }
}

/// A line model without its operator (see `ModelSpec::lay_out`).
struct LineLayout<T> {
    cloud: Cloud<T>,
    bottom: Vec<T>,
    ghosts: Vec<GhostRule<T>>,
    smoothing_length: T,
    /// ℓ_i at every cloud index of a graded line.
    lengths: Option<Vec<T>>,
}
