//! Particle clouds in the plane: the rectangle they fill, its boundaries, lattices and
//! seeded jitter.

use crate::jitter::SplitMix64;
use nalgebra::Vector2;
use thiserror::Error;
use wbsph_real::Real;

/// What happens at both sides of the rectangle along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AxisBoundary {
    /// The sides are identified: pairs across them use the minimum image.
    Periodic,
    /// Solid walls at both sides: mirror ghosts (velocity reflected across the wall).
    Walls,
    /// Open (transmissive) sides: mirror ghosts that copy the state unreflected, so the
    /// ghost continues the flow with zero normal gradient (zero-order extrapolation); waves
    /// leave with little reflection. Mass is not conserved through open sides.
    Open,
}

impl AxisBoundary {
    /// `periodic` or `walls`.
    pub fn name(&self) -> &'static str {
        match self {
            AxisBoundary::Periodic => "periodic",
            AxisBoundary::Walls => "walls",
            AxisBoundary::Open => "open",
        }
    }
}

/// The rectangle [x₀, x₁] × [y₀, y₁] and the boundary along each axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Rectangle<T> {
    /// (x₀, y₀).
    pub lower: [T; 2],
    /// (x₁, y₁).
    pub upper: [T; 2],
    /// Along x (the sides x = x₀, x₁), then along y.
    pub boundaries: [AxisBoundary; 2],
}

impl<T: Real> Rectangle<T> {
    /// Checks that the sides are finite and x₀ < x₁, y₀ < y₁.
    pub fn new(
        lower: [T; 2],
        upper: [T; 2],
        boundaries: [AxisBoundary; 2],
    ) -> Result<Self, GeometryError> {
        for axis in 0..2 {
            let (a, b) = (&lower[axis], &upper[axis]);
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(GeometryError::Rectangle {
                    axis: AXES[axis],
                    lower: a.to_string(),
                    upper: b.to_string(),
                });
            }
        }
        Ok(Self {
            lower,
            upper,
            boundaries,
        })
    }

    /// x₁ − x₀ or y₁ − y₀.
    pub fn length(&self, axis: usize) -> T {
        self.upper[axis].clone() - &self.lower[axis]
    }

    /// The area (x₁ − x₀)(y₁ − y₀).
    pub fn area(&self) -> T {
        self.length(0) * self.length(1)
    }
}

/// Axis names in messages.
pub(crate) const AXES: [&str; 2] = ["x", "y"];

/// The arrangement of a lattice cloud.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Lattice {
    /// Particles at the centres of nx × ny equal cells.
    #[default]
    Square,
    /// Rows of nx particles, every other row shifted by half a spacing: x = x₀ + (i + ¼)Δx
    /// in even rows and (i + ¾)Δx in odd ones, y = y₀ + (j + ½)Δy. Hexagonal when
    /// Δy = (√3/2) Δx; every particle has the volume Δx Δy.
    Hexagonal,
}

impl Lattice {
    /// `square` or `hex`.
    pub fn name(&self) -> &'static str {
        match self {
            Lattice::Square => "square",
            Lattice::Hexagonal => "hex",
        }
    }
}

impl core::str::FromStr for Lattice {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "square" => Ok(Lattice::Square),
            "hex" => Ok(Lattice::Hexagonal),
            other => Err(format!(
                "unknown lattice `{other}` (expected square or hex)"
            )),
        }
    }
}

/// Why a planar cloud could not be built.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum GeometryError {
    /// A side of the rectangle is not finite, or lower ≥ upper.
    #[error(
        "rectangle: along {axis}, lower side {lower} must be below upper side {upper}, both finite"
    )]
    Rectangle {
        /// `x` or `y`.
        axis: &'static str,
        /// Lower side.
        lower: String,
        /// Upper side.
        upper: String,
    },
    /// A lattice needs at least 2 × 2 particles.
    #[error("a lattice needs at least 2 particles along each axis, got {nx} × {ny}")]
    TooFew {
        /// Along x.
        nx: usize,
        /// Along y.
        ny: usize,
    },
    /// The jitter amplitude is not in [0, ½) (of a spacing).
    #[error("jitter = {value}: must be in [0, 0.5) of a particle spacing")]
    Jitter {
        /// The amplitude given.
        value: String,
    },
    /// Positions and volumes do not have the same length.
    #[error("{positions} positions but {volumes} volumes")]
    Length {
        /// Positions given.
        positions: usize,
        /// Volumes given.
        volumes: usize,
    },
    /// A position is not finite or outside the rectangle (strictly inside along walls).
    #[error("particle {index} at ({x}, {y}): {reason}")]
    Position {
        /// Index of the particle.
        index: usize,
        /// Its x.
        x: String,
        /// Its y.
        y: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// A graded cloud was asked of particles without smoothing lengths.
    #[error("a graded cloud needs one smoothing length per particle; these particles have none")]
    NotGraded,
    /// Positions and smoothing lengths do not have the same length.
    #[error("{positions} positions but {lengths} smoothing lengths")]
    LengthsCount {
        /// Positions given.
        positions: usize,
        /// Smoothing lengths given.
        lengths: usize,
    },
    /// A smoothing length is not finite and positive.
    #[error("particle {index}: smoothing length ℓ = {value} must be positive and finite")]
    SmoothingLength {
        /// Index of the particle.
        index: usize,
        /// The length.
        value: String,
    },
    /// A volume is not finite and positive.
    #[error("particle {index}: volume ω = {value} must be positive and finite")]
    Volume {
        /// Index of the particle.
        index: usize,
        /// The volume.
        value: String,
    },
    /// Two particles (or a particle and a ghost) at the same place.
    #[error("particles {first} and {second} are at the same position ({x}, {y})")]
    Coincident {
        /// One particle.
        first: usize,
        /// The other (a cloud index: ghosts follow the real particles).
        second: usize,
        /// Where.
        x: String,
        /// Where.
        y: String,
    },
    /// The Voronoi tessellation failed (see the reason).
    #[error("Voronoi volumes: {reason}")]
    Tessellation {
        /// What went wrong.
        reason: String,
    },
    /// A periodic direction shorter than three kernel supports: the minimum image would
    /// not be unique.
    #[error("along {axis} the periodic length {length} must be at least 3 kernel supports κℓ = {reach}: take more particles or a smaller smoothing ratio")]
    PeriodTooShort {
        /// `x` or `y`.
        axis: &'static str,
        /// The rectangle's length.
        length: String,
        /// κℓ.
        reach: String,
    },
}

/// Real particles in a [`Rectangle`]: positions x_i, volumes ω_i and, on a graded cloud,
/// one smoothing length ℓ_i per particle (`None`: one ℓ for all, given when the pairs are
/// built).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarParticles<T: Real> {
    positions: Vec<Vector2<T>>,
    volumes: Vec<T>,
    lengths: Option<Vec<T>>,
}

impl<T: Real> PlanarParticles<T> {
    /// Given positions and volumes, checked against `domain`: finite, inside it (strictly
    /// inside along walls, where a particle on the wall would meet its own mirror image),
    /// positive finite volumes. Coincident particles are found when the pairs are built.
    pub fn new(
        positions: Vec<Vector2<T>>,
        volumes: Vec<T>,
        domain: &Rectangle<T>,
    ) -> Result<Self, GeometryError> {
        if positions.len() != volumes.len() {
            return Err(GeometryError::Length {
                positions: positions.len(),
                volumes: volumes.len(),
            });
        }
        for (index, p) in positions.iter().enumerate() {
            let error = |reason| GeometryError::Position {
                index,
                x: p.x.to_string(),
                y: p.y.to_string(),
                reason,
            };
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(error("not finite"));
            }
            for axis in 0..2 {
                let (a, b, v) = (&domain.lower[axis], &domain.upper[axis], &p[axis]);
                let inside = match domain.boundaries[axis] {
                    AxisBoundary::Walls | AxisBoundary::Open => v > a && v < b,
                    AxisBoundary::Periodic => v >= a && v < b,
                };
                if !inside {
                    return Err(error(match domain.boundaries[axis] {
                        AxisBoundary::Walls | AxisBoundary::Open => {
                            "outside the rectangle (or on its side)"
                        }
                        AxisBoundary::Periodic => "outside the periodic rectangle [lower, upper)",
                    }));
                }
            }
        }
        for (index, w) in volumes.iter().enumerate() {
            if !(w.is_finite() && w.gt_zero()) {
                return Err(GeometryError::Volume {
                    index,
                    value: w.to_string(),
                });
            }
        }
        Ok(Self {
            positions,
            volumes,
            lengths: None,
        })
    }

    /// An nx × ny lattice filling `domain`, volumes Δx Δy (Δx = (x₁ − x₀)/nx, Δy likewise),
    /// each position jittered by up to `jitter` · (Δx, Δy) (uniform, independent per axis,
    /// drawn from `seed`; 0 for the plain lattice). The draws are dyadic, so a seed gives the
    /// same cloud at every precision up to the rounding of the formula. With jitter < ½ every
    /// particle stays in its own cell of the square lattice (for the hexagonal one, the
    /// shifted rows may cross a periodic side, and are wrapped; along walls their jitter is
    /// limited to ¼ so that they stay inside).
    pub fn lattice(
        domain: &Rectangle<T>,
        nx: usize,
        ny: usize,
        lattice: Lattice,
        jitter: &T,
        seed: u64,
    ) -> Result<Self, GeometryError> {
        if nx < 2 || ny < 2 {
            return Err(GeometryError::TooFew { nx, ny });
        }
        let half = T::from_ratio(1, 2);
        if !(jitter.is_finite() && jitter.ge_zero() && *jitter < half) {
            return Err(GeometryError::Jitter {
                value: jitter.to_string(),
            });
        }
        let dx = domain.length(0) / T::from_int(nx as i64);
        let dy = domain.length(1) / T::from_int(ny as i64);
        let mut random = SplitMix64(seed);
        let mut positions = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            let shift_x = match lattice {
                Lattice::Square => half.clone(),
                Lattice::Hexagonal if j % 2 == 0 => T::from_ratio(1, 4),
                Lattice::Hexagonal => T::from_ratio(3, 4),
            };
            for i in 0..nx {
                let (rx, ry) = (random.symmetric::<T>(), random.symmetric::<T>());
                let mut jitter_x = jitter.clone();
                if lattice == Lattice::Hexagonal
                    && domain.boundaries[0] != AxisBoundary::Periodic
                    && (i == 0 || i + 1 == nx)
                {
                    jitter_x = jitter_x.min(T::from_ratio(1, 4) - T::epsilon());
                }
                let mut x = domain.lower[0].clone()
                    + (T::from_int(i as i64) + &shift_x + jitter_x * rx) * &dx;
                if domain.boundaries[0] == AxisBoundary::Periodic {
                    if x >= domain.upper[0] {
                        x -= &domain.length(0);
                    } else if x < domain.lower[0] {
                        x += &domain.length(0);
                    }
                }
                let y = domain.lower[1].clone()
                    + (T::from_int(j as i64) + &half + jitter.clone() * ry) * &dy;
                positions.push(Vector2::new(x, y));
            }
        }
        let volumes = vec![dx * &dy; nx * ny];
        Self::new(positions, volumes, domain)
    }

    /// The positions x_i.
    pub fn positions(&self) -> &[Vector2<T>] {
        &self.positions
    }

    /// The volumes ω_i.
    pub fn volumes(&self) -> &[T] {
        &self.volumes
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Replaces the volumes (e.g. by Voronoi cells computed elsewhere), checked positive.
    pub fn with_volumes(mut self, volumes: Vec<T>) -> Result<Self, GeometryError> {
        if volumes.len() != self.positions.len() {
            return Err(GeometryError::Length {
                positions: self.positions.len(),
                volumes: volumes.len(),
            });
        }
        for (index, w) in volumes.iter().enumerate() {
            if !(w.is_finite() && w.gt_zero()) {
                return Err(GeometryError::Volume {
                    index,
                    value: w.to_string(),
                });
            }
        }
        self.volumes = volumes;
        Ok(self)
    }

    /// Gives every particle its own smoothing length ℓ_i (a graded cloud: see
    /// [`PlanarCloud::graded`](super::PlanarCloud::graded)), checked positive and finite.
    pub fn with_smoothing_lengths(mut self, lengths: Vec<T>) -> Result<Self, GeometryError> {
        if lengths.len() != self.positions.len() {
            return Err(GeometryError::LengthsCount {
                positions: self.positions.len(),
                lengths: lengths.len(),
            });
        }
        for (index, l) in lengths.iter().enumerate() {
            if !(l.is_finite() && l.gt_zero()) {
                return Err(GeometryError::SmoothingLength {
                    index,
                    value: l.to_string(),
                });
            }
        }
        self.lengths = Some(lengths);
        Ok(self)
    }

    /// The smoothing lengths ℓ_i of a graded cloud (`None` for one ℓ for all).
    pub fn smoothing_lengths(&self) -> Option<&[T]> {
        self.lengths.as_deref()
    }
}
