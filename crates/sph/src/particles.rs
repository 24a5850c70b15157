use thiserror::Error;
use wbsph_real::Real;

/// Why a particle set was rejected. Values are printed at full precision.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ParticleError {
    /// Fewer than two particles.
    #[error("at least 2 particles are needed, got {count}")]
    TooFew {
        /// Number of particles given.
        count: usize,
    },
    /// Positions and volumes differ in length.
    #[error("{positions} positions but {volumes} volumes")]
    LengthMismatch {
        /// Number of positions.
        positions: usize,
        /// Number of volumes.
        volumes: usize,
    },
    /// A position or volume is NaN or infinite.
    #[error("{field}[{index}] = {value} is not finite")]
    NotFinite {
        /// `"position"` or `"volume"`.
        field: &'static str,
        /// Particle index.
        index: usize,
        /// The value, as text.
        value: String,
    },
    /// A volume is zero or negative.
    #[error("volume[{index}] = {value} must be positive")]
    NonPositiveVolume {
        /// Particle index.
        index: usize,
        /// The value, as text.
        value: String,
    },
    /// A graded line's rule out of range.
    #[error("graded line: {field} = {value} {requirement}")]
    Grading {
        /// `coarsest`, `ratio`, `region` or `spacing`.
        field: &'static str,
        /// The value, as text.
        value: String,
        /// What it must be.
        requirement: &'static str,
    },
    /// A jitter amplitude outside [0, ½).
    #[error("jitter = {value} must lie in [0, 0.5) (a fraction of the mean spacing)")]
    Jitter {
        /// The value, as text.
        value: String,
    },
    /// Positions are not strictly increasing (unsorted or coincident).
    #[error("positions must increase strictly: position[{index}] = {left} but position[{}] = {right}", index + 1)]
    NotIncreasing {
        /// First index i with x_i ≥ x_{i+1}.
        index: usize,
        /// x_i, as text.
        left: String,
        /// x_{i+1}, as text.
        right: String,
    },
}

/// A validated set of fixed particles: positions x_i, strictly increasing and finite, and
/// volumes ω_i > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Particles<T> {
    positions: Vec<T>,
    volumes: Vec<T>,
}

impl<T: Real> Particles<T> {
    /// Validates and wraps `positions` and `volumes`.
    pub fn new(positions: Vec<T>, volumes: Vec<T>) -> Result<Self, ParticleError> {
        if positions.len() != volumes.len() {
            return Err(ParticleError::LengthMismatch {
                positions: positions.len(),
                volumes: volumes.len(),
            });
        }
        if positions.len() < 2 {
            return Err(ParticleError::TooFew {
                count: positions.len(),
            });
        }
        validate_positions(&positions)?;
        for (index, volume) in volumes.iter().enumerate() {
            if !volume.is_finite() {
                return Err(ParticleError::NotFinite {
                    field: "volume",
                    index,
                    value: volume.to_string(),
                });
            }
            if *volume <= T::zero() {
                return Err(ParticleError::NonPositiveVolume {
                    index,
                    value: volume.to_string(),
                });
            }
        }
        Ok(Self { positions, volumes })
    }

    /// `count` particles at the cell centres x_i = a + (i + ½)Δx of [a, b], ω_i = Δx = (b − a)/N:
    /// the paper's set-up (200 particles on [0, 25]).
    pub fn uniform(a: &T, b: &T, count: usize) -> Result<Self, ParticleError> {
        if count < 2 {
            return Err(ParticleError::TooFew { count });
        }
        let n = T::from_int(count as i64);
        let dx = (b.clone() - a) / &n;
        let half = T::from_ratio(1, 2);
        let positions = (0..count)
            .map(|i| a.clone() + (T::from_int(i as i64) + &half) * &dx)
            .collect();
        Self::new(positions, vec![dx; count])
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Always false: a set has at least two particles.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Positions x_i.
    pub fn positions(&self) -> &[T] {
        &self.positions
    }

    /// Volumes ω_i.
    pub fn volumes(&self) -> &[T] {
        &self.volumes
    }

    /// The smallest gap min_i (x_{i+1} − x_i).
    pub fn min_spacing(&self) -> T {
        self.positions
            .windows(2)
            .map(|w| w[1].clone() - &w[0])
            .reduce(T::min)
            .expect("at least two particles")
    }
}

/// Checks that positions are finite and strictly increasing.
pub(crate) fn validate_positions<T: Real>(positions: &[T]) -> Result<(), ParticleError> {
    for (index, x) in positions.iter().enumerate() {
        if !x.is_finite() {
            return Err(ParticleError::NotFinite {
                field: "position",
                index,
                value: x.to_string(),
            });
        }
    }
    if let Some(index) = positions.windows(2).position(|w| !(w[0] < w[1])) {
        return Err(ParticleError::NotIncreasing {
            index,
            left: positions[index].to_string(),
            right: positions[index + 1].to_string(),
        });
    }
    Ok(())
}
