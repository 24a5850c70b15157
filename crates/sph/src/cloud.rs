use crate::particles::{validate_positions, ParticleError, Particles};
use core::ops::Range;
use thiserror::Error;
use wbsph_real::Real;

/// Why a [`Cloud`] could not be built.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum CloudError {
    /// A ghost position or volume is invalid, or the extended positions are not increasing.
    #[error("extended particle set: {0}")]
    Particles(#[from] ParticleError),
    /// Ghost and real particles were not given as left ghosts, real, right ghosts.
    #[error("ghosts must lie outside the real particles: {0}")]
    GhostInside(String),
    /// The ghost images do not match the ghosts.
    #[error("ghost images: {0}")]
    Images(String),
}

/// How a ghost particle is made from the real particle it copies: what pairing rules
/// (corrected weights, §A of BEYOND.md) need to identify a ghost pair with its partner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GhostImage {
    /// Cloud index of the real particle the ghost copies.
    pub source: usize,
    /// Mirror image (x_g = 2a − x_k: walls, inflow, outflow, transmissive) or a shifted
    /// copy (x_g = x_k ± (b − a): periodic).
    pub mirrored: bool,
}

/// The particles an operator acts on: the real particles with, on each side, the ghost
/// particles that fill the kernel support beyond the boundary. Sorted by position; the real
/// particles are the contiguous range [`real`](Cloud::real).
///
/// Ghost states are set by the caller before each evaluation (walls, periodicity, inflow ...:
/// see the `wbsph-swe` crate); the operator never updates them.
#[derive(Debug, Clone, PartialEq)]
pub struct Cloud<T> {
    positions: Vec<T>,
    volumes: Vec<T>,
    real: Range<usize>,
    /// One per ghost (left ghosts, then right ghosts), or empty if not given.
    images: Vec<GhostImage>,
}

impl<T: Real> Cloud<T> {
    /// A cloud without ghosts.
    pub fn without_ghosts(particles: &Particles<T>) -> Self {
        Self {
            positions: particles.positions().to_vec(),
            volumes: particles.volumes().to_vec(),
            real: 0..particles.len(),
            images: Vec::new(),
        }
    }

    /// Real particles with ghosts: `left` and `right` are (position, volume) lists, each sorted
    /// by increasing position, left ghosts below the first real particle and right ghosts
    /// above the last.
    pub fn with_ghosts(
        particles: &Particles<T>,
        left: Vec<(T, T)>,
        right: Vec<(T, T)>,
    ) -> Result<Self, CloudError> {
        let first = left.len();
        let real = first..first + particles.len();
        let mut positions = Vec::with_capacity(left.len() + particles.len() + right.len());
        let mut volumes = Vec::with_capacity(positions.capacity());
        for (x, w) in left {
            positions.push(x);
            volumes.push(w);
        }
        positions.extend_from_slice(particles.positions());
        volumes.extend_from_slice(particles.volumes());
        for (x, w) in right {
            positions.push(x);
            volumes.push(w);
        }
        validate_positions(&positions)?;
        for (index, w) in volumes.iter().enumerate() {
            if !(w.is_finite() && *w > T::zero()) {
                return Err(ParticleError::NonPositiveVolume {
                    index,
                    value: w.to_string(),
                }
                .into());
            }
        }
        Ok(Self {
            positions,
            volumes,
            real,
            images: Vec::new(),
        })
    }

    /// Records which real particle each ghost copies, one [`GhostImage`] per ghost in cloud
    /// order (left ghosts, then right ghosts). The source must be real and have the ghost's
    /// volume.
    pub fn with_images(mut self, images: Vec<GhostImage>) -> Result<Self, CloudError> {
        let ghosts: Vec<usize> = (0..self.len()).filter(|&i| !self.is_real(i)).collect();
        if images.len() != ghosts.len() {
            return Err(CloudError::Images(format!(
                "{} images for {} ghosts",
                images.len(),
                ghosts.len()
            )));
        }
        for (&g, image) in ghosts.iter().zip(&images) {
            if !self.is_real(image.source) {
                return Err(CloudError::Images(format!(
                    "ghost {g} copies particle {}, which is not real",
                    image.source
                )));
            }
            if self.volumes[g] != self.volumes[image.source] {
                return Err(CloudError::Images(format!(
                    "ghost {g} has volume {} but its source {} has {}",
                    self.volumes[g], image.source, self.volumes[image.source]
                )));
            }
        }
        self.images = images;
        Ok(self)
    }

    /// The image record of cloud index `i`, if `i` is a ghost and images were given.
    pub fn image(&self, i: usize) -> Option<&GhostImage> {
        if self.is_real(i) || self.images.is_empty() {
            return None;
        }
        let ghost = if i < self.real.start {
            i
        } else {
            i - self.real.len()
        };
        self.images.get(ghost)
    }

    /// Whether every ghost has an image record.
    pub fn has_images(&self) -> bool {
        self.images.len() == self.len() - self.real.len()
    }

    /// All positions, ghosts included, increasing.
    pub fn positions(&self) -> &[T] {
        &self.positions
    }

    /// All volumes, ghosts included.
    pub fn volumes(&self) -> &[T] {
        &self.volumes
    }

    /// Indices of the real particles.
    pub fn real(&self) -> Range<usize> {
        self.real.clone()
    }

    /// Number of particles, ghosts included.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Whether index `i` is a real particle.
    pub fn is_real(&self, i: usize) -> bool {
        self.real.contains(&i)
    }
}
