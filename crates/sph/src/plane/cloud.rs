//! The particles a planar operator acts on: the real particles, then the mirror ghosts that
//! fill the kernel support beyond the walls (corners included), with their images.

use super::geometry::{AxisBoundary, GeometryError, PlanarParticles, Rectangle, AXES};
use nalgebra::Vector2;
use wbsph_real::Real;

/// How a ghost is made from the real particle it copies: mirrored across the sides of the
/// axes flagged (both at a corner). Depth, bottom and volume are the source's; its velocity
/// is the source's with the components of the mirrored wall axes negated (`reflect`), and
/// copied across open sides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanarImage {
    /// Index of the real particle.
    pub source: usize,
    /// Position mirrored across a side of x, of y (the geometry: corrected weights mirror λ
    /// with it).
    pub flip: [bool; 2],
    /// Velocity component negated (mirrored across a wall, not an open side).
    pub reflect: [bool; 2],
}

/// Real particles (indices 0..N) followed by their wall ghosts, in a [`Rectangle`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarCloud<T: Real> {
    domain: Rectangle<T>,
    positions: Vec<Vector2<T>>,
    volumes: Vec<T>,
    real: usize,
    images: Vec<PlanarImage>,
    /// ℓ_i of a graded cloud, real particles then ghosts (a ghost has its source's).
    lengths: Option<Vec<T>>,
}

impl<T: Real> PlanarCloud<T> {
    /// The real particles with the mirror ghosts of every particle closer than `reach` (the
    /// kernel support κℓ) to a wall or an open side: x_g = 2a − x_k across a wall at a, and across both walls
    /// near a corner. Periodic axes need no ghosts (pairs take the minimum image), but must be
    /// at least 3 supports long.
    pub fn new(
        particles: &PlanarParticles<T>,
        domain: &Rectangle<T>,
        reach: &T,
    ) -> Result<Self, GeometryError> {
        Self::with_reaches(particles, domain, reach, |_| reach.clone())
    }

    /// A graded cloud: the real particles, each with its own ℓ_k
    /// ([`PlanarParticles::with_smoothing_lengths`]), and the mirror ghosts that the pairs of
    /// [`build_graded_planar_pairs`](super::build_graded_planar_pairs) can reach. A pair
    /// (i, j) interacts within κ ℓ_ij with ℓ_ij = (ℓ_i + ℓ_j)/2, so particle k is mirrored
    /// where it is closer to a side than κ (ℓ_k + ℓ_max)/2 (ℓ_max the largest length);
    /// `support` is the kernel's κ. A ghost carries its source's ℓ. Without lengths this is
    /// an error.
    pub fn graded(
        particles: &PlanarParticles<T>,
        domain: &Rectangle<T>,
        support: &T,
    ) -> Result<Self, GeometryError> {
        let lengths = particles
            .smoothing_lengths()
            .ok_or(GeometryError::NotGraded)?;
        let longest = (lengths.iter()).fold(lengths[0].clone(), |m, l| m.max(l.clone()));
        let half = T::from_ratio(1, 2);
        let reach = |k: usize| (lengths[k].clone() + &longest) * &half * support;
        let mut cloud = Self::with_reaches(particles, domain, &(longest.clone() * support), reach)?;
        let mut all = lengths.to_vec();
        all.extend(cloud.images.iter().map(|g| lengths[g.source].clone()));
        cloud.lengths = Some(all);
        Ok(cloud)
    }

    /// The cloud with the ghosts of every particle k closer than `reach_of(k)` to a side;
    /// periodic axes must be at least 3 `longest` long.
    fn with_reaches(
        particles: &PlanarParticles<T>,
        domain: &Rectangle<T>,
        reach: &T,
        reach_of: impl Fn(usize) -> T,
    ) -> Result<Self, GeometryError> {
        for (axis, name) in AXES.iter().enumerate() {
            if domain.boundaries[axis] == AxisBoundary::Periodic
                && domain.length(axis) < reach.clone() * T::from_int(3)
            {
                return Err(GeometryError::PeriodTooShort {
                    axis: name,
                    length: domain.length(axis).to_string(),
                    reach: reach.to_string(),
                });
            }
        }
        let mut positions = particles.positions().to_vec();
        let mut volumes = particles.volumes().to_vec();
        let mut images = Vec::new();
        for (k, p) in particles.positions().iter().enumerate() {
            let reach = &reach_of(k);
            // Per axis: the mirror coordinates this particle needs (none, one, or two when
            // the rectangle is narrower than two supports).
            let mirrors: [Vec<T>; 2] = core::array::from_fn(|axis| {
                let mut out = Vec::new();
                if domain.boundaries[axis] != AxisBoundary::Periodic {
                    let (a, b, v) = (&domain.lower[axis], &domain.upper[axis], &p[axis]);
                    if v.clone() - a < *reach {
                        out.push(a.clone() * T::from_int(2) - v);
                    }
                    if b.clone() - v < *reach {
                        out.push(b.clone() * T::from_int(2) - v);
                    }
                }
                out
            });
            let xs = core::iter::once((p.x.clone(), false))
                .chain(mirrors[0].iter().map(|x| (x.clone(), true)));
            for (x, flip_x) in xs {
                let ys = core::iter::once((p.y.clone(), false))
                    .chain(mirrors[1].iter().map(|y| (y.clone(), true)));
                for (y, flip_y) in ys {
                    if flip_x || flip_y {
                        positions.push(Vector2::new(x.clone(), y));
                        volumes.push(particles.volumes()[k].clone());
                        images.push(PlanarImage {
                            source: k,
                            flip: [flip_x, flip_y],
                            reflect: [
                                flip_x && domain.boundaries[0] == AxisBoundary::Walls,
                                flip_y && domain.boundaries[1] == AxisBoundary::Walls,
                            ],
                        });
                    }
                }
            }
        }
        Ok(Self {
            domain: domain.clone(),
            positions,
            volumes,
            real: particles.len(),
            images,
            lengths: None,
        })
    }

    /// A cloud from its parts as [`part`](Self::part) makes them: already checked.
    pub(crate) fn from_parts(
        domain: Rectangle<T>,
        positions: Vec<Vector2<T>>,
        volumes: Vec<T>,
        real: usize,
        images: Vec<PlanarImage>,
        lengths: Option<Vec<T>>,
    ) -> Self {
        Self {
            domain,
            positions,
            volumes,
            real,
            images,
            lengths,
        }
    }

    /// ℓ_i at every cloud index of a graded cloud (ghosts have their source's); `None` when
    /// one ℓ serves all.
    pub fn smoothing_lengths(&self) -> Option<&[T]> {
        self.lengths.as_deref()
    }

    /// The rectangle.
    pub fn domain(&self) -> &Rectangle<T> {
        &self.domain
    }

    /// Positions, real particles then ghosts.
    pub fn positions(&self) -> &[Vector2<T>] {
        &self.positions
    }

    /// Volumes, real particles then ghosts.
    pub fn volumes(&self) -> &[T] {
        &self.volumes
    }

    /// Real particles and ghosts.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Never true: a cloud has real particles.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The number of real particles N (they are the indices 0..N).
    pub fn real_len(&self) -> usize {
        self.real
    }

    /// Whether index `i` is a real particle.
    pub fn is_real(&self, i: usize) -> bool {
        i < self.real
    }

    /// One image per ghost, ghost N + k having `images()[k]`.
    pub fn images(&self) -> &[PlanarImage] {
        &self.images
    }

    /// The period along each axis (`None` along walls).
    pub fn periods(&self) -> [Option<T>; 2] {
        core::array::from_fn(|axis| {
            (self.domain.boundaries[axis] == AxisBoundary::Periodic)
                .then(|| self.domain.length(axis))
        })
    }
}
