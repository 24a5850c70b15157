use thiserror::Error;
use wbsph_real::Real;
use wbsph_riemann::State;
use wbsph_sph::{Cloud, Rates};

/// Why a finite-volume operator could not be built.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum FvError {
    /// A side without a ghost cell: the boundary interface would have no outer state.
    #[error("finite volumes need at least one ghost cell on each side (real cells {start}..{end} of {len})")]
    NoGhost {
        /// First real index.
        start: usize,
        /// One past the last real index.
        end: usize,
        /// Cloud length.
        len: usize,
    },
    /// Fewer ghost cells on a side than the scheme's stencil reaches.
    #[error("{scheme} needs {needed} ghost cells on each side, the cloud has {left} on the left and {right} on the right (build the model with a support of {needed} cells)")]
    TooFewGhosts {
        /// The scheme's name.
        scheme: &'static str,
        /// Ghost cells it needs per side.
        needed: usize,
        /// Ghost cells on the left.
        left: usize,
        /// Ghost cells on the right.
        right: usize,
    },
    /// Gravity not positive.
    #[error("gravity g = {0} must be positive and finite")]
    Gravity(String),
}

/// Scratch and results of a finite-volume evaluation.
#[derive(Debug, Clone)]
pub struct FvWorkspace<T> {
    pub(crate) states: Vec<State<T>>,
    pub(crate) dh: Vec<T>,
    pub(crate) dq: Vec<T>,
    pub(crate) max_speed: T,
}

impl<T: Real> FvWorkspace<T> {
    pub(crate) fn new(len: usize) -> Self {
        let zero = State::from_depth_velocity(T::zero(), T::zero());
        Self {
            states: vec![zero; len],
            dh: vec![T::zero(); len],
            dq: vec![T::zero(); len],
            max_speed: T::zero(),
        }
    }

    /// Zeroes the results before an evaluation.
    pub(crate) fn reset(&mut self) {
        for v in self.dh.iter_mut().chain(self.dq.iter_mut()) {
            *v = T::zero();
        }
        self.max_speed = T::zero();
    }
}

impl<T: Real> Rates<T> for FvWorkspace<T> {
    fn dh(&self) -> &[T] {
        &self.dh
    }
    fn dq(&self, _axis: usize) -> &[T] {
        &self.dq
    }
    fn max_speed(&self) -> &T {
        &self.max_speed
    }
}

/// Checks the ghosts and gravity; returns min Δx over real cells (the CFL length).
pub(crate) fn check_cloud<T: Real>(cloud: &Cloud<T>, gravity: &T) -> Result<T, FvError> {
    let real = cloud.real();
    if real.start == 0 || real.end == cloud.len() {
        return Err(FvError::NoGhost {
            start: real.start,
            end: real.end,
            len: cloud.len(),
        });
    }
    if !(gravity.is_finite() && *gravity > T::zero()) {
        return Err(FvError::Gravity(gravity.to_string()));
    }
    Ok(cloud.volumes()[real]
        .iter()
        .cloned()
        .reduce(T::min)
        .expect("non-empty"))
}

/// Velocity u = q/h (0 where dry).
pub(crate) fn velocity<T: Real>(h: &T, q: &T) -> T {
    if *h > T::zero() {
        q.clone() / h
    } else {
        T::zero()
    }
}
