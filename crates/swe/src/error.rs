use thiserror::Error;
use wbsph_sph::{CloudError, OperatorError, ParticleError, WeightError};

/// A model or initial state that cannot be simulated. Values are printed at full precision.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ModelError {
    /// Invalid particle set.
    #[error("particles: {0}")]
    Particles(#[from] ParticleError),
    /// Invalid ghost particles.
    #[error("ghost particles: {0}")]
    Cloud(#[from] CloudError),
    /// Invalid operator parameters.
    #[error("operator: {0}")]
    Operator(#[from] OperatorError),
    /// The corrected pair weights could not be computed.
    #[error("weights: {0}")]
    Weights(#[from] WeightError),
    /// Jitter asked of particles that are given explicitly.
    #[error("jitter applies to uniform particle counts, not to given particle sets: perturb the positions of the set itself, or lay out uniform particles")]
    JitterGiven,
    /// A planar cloud could not be laid out (positions, volumes, rectangle, pairs).
    #[error("planar cloud: {0}")]
    PlanarGeometry(#[from] wbsph_sph::plane::GeometryError),
    /// The planar corrected weights do not exist or did not converge.
    #[error("planar weights: {0}")]
    PlanarWeights(#[from] wbsph_sph::plane::PlanarWeightError),
    /// A graded cloud's rule or its laying.
    #[error(transparent)]
    Grading(#[from] wbsph_sph::plane::GradingError),
    /// The planar operator rejected its pairs.
    #[error("planar operator: {0}")]
    PlanarOperator(#[from] wbsph_sph::plane::PlanarOperatorError),
    /// A bottom of one's own (a terrain grid) could not give Z at a particle.
    #[error("bottom at particle {index}: {reason}")]
    Bottom {
        /// The particle.
        index: usize,
        /// What went wrong (the grid's error).
        reason: String,
    },
    /// An inflow or outflow condition asked of a side whose axis is not open, or a
    /// condition that the cloud's geometry sets (wall, periodic) given as a side condition.
    #[error("planar side {axis} {side}: {reason}")]
    PlanarSide {
        /// `x` or `y`.
        axis: &'static str,
        /// `lower` or `upper`.
        side: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// Another space discretization rejected the cloud (see its own error type).
    #[error("scheme: {0}")]
    Scheme(String),
    /// Weights that have no form on the line.
    #[error("weights = {0}: planar cases only (on the line use kernel or corrected)")]
    WeightsPlanarOnly(&'static str),
    /// The domain [a, b] is empty or not finite.
    #[error("domain [{a}, {b}] must satisfy a < b, both finite")]
    Domain {
        /// Left end.
        a: String,
        /// Right end.
        b: String,
    },
    /// A real particle lies on or outside the domain boundary (ghosts would coincide with it).
    #[error("particle {index} at x = {x} is not strictly inside the domain [{a}, {b}]")]
    ParticleOutsideDomain {
        /// Particle index.
        index: usize,
        /// Its position.
        x: String,
        /// Left end.
        a: String,
        /// Right end.
        b: String,
    },
    /// Periodic on one side only.
    #[error(
        "boundaries: periodic on one side needs periodic on the other (left {left}, right {right})"
    )]
    PeriodicMismatch {
        /// Left boundary name.
        left: String,
        /// Right boundary name.
        right: String,
    },
    /// The kernel support reaches across the whole domain.
    #[error("the kernel support κℓ = {reach} is not shorter than the domain length {length}: use more particles or a smaller smoothing ratio ℓ/Δx")]
    DomainTooShort {
        /// b − a.
        length: String,
        /// κℓ.
        reach: String,
    },
    /// A boundary parameter is invalid.
    #[error("{side} boundary: {parameter} = {value} {requirement}")]
    BoundaryParameter {
        /// "left" or "right".
        side: &'static str,
        /// Parameter name.
        parameter: &'static str,
        /// The value.
        value: String,
        /// What it must be.
        requirement: &'static str,
    },
    /// A field has the wrong number of values.
    #[error("{field} has {got} values for {expected} particles")]
    Length {
        /// Field name.
        field: &'static str,
        /// Values given.
        got: usize,
        /// Particles.
        expected: usize,
    },
    /// An invalid value of the state or the bottom at one particle.
    #[error("{field}[{index}] = {value} at x = {x}: {requirement}")]
    InvalidValue {
        /// `"h"`, `"q"`, `"z"` or `"H = h + z"`.
        field: &'static str,
        /// Particle index.
        index: usize,
        /// Particle position.
        x: String,
        /// The value.
        value: String,
        /// What it must be.
        requirement: &'static str,
    },
    /// A dry particle (h = 0, or H = h + Z ≤ 0) given to an operator that cannot take it.
    #[error("h[{index}] = {depth} at x = {x} (H = h + z = {free_surface}) is dry, and scheme {scheme} cannot take dry particles ({reason}); use --scheme hr, hr2, sph-hr or sph-hr2 (with a positivity preserving flux: hll, hll-einfeldt, rusanov or godunov), or raise the water above the bottom everywhere")]
    DryParticle {
        /// Particle index.
        index: usize,
        /// Its position.
        x: String,
        /// Its depth.
        depth: String,
        /// h + Z.
        free_surface: String,
        /// The operator's name.
        scheme: &'static str,
        /// Why it cannot.
        reason: &'static str,
    },
    /// CFL number outside (0, 1].
    #[error("CFL number {0} must lie in (0, 1]")]
    Cfl(String),
    /// Gravity not positive.
    #[error("gravity g = {0} must be positive and finite")]
    Gravity(String),
    /// Smoothing length not positive.
    #[error("smoothing length ratio {0} must be positive and finite")]
    SmoothingRatio(String),
    /// The kernel support is too short for a particle to have a neighbour.
    #[error("the smoothing length ratio ℓ/Δx = {} is too small: particle {} at x = {} has no neighbour within the kernel support κℓ = {}. Use a ratio above {}: κℓ must exceed {}, the widest gap between a particle and its nearest neighbour", .0.ratio, .0.index, .0.x, .0.reach, .0.smallest, .0.gap)]
    SmoothingTooShort(Box<ShortSupport>),
}

/// A run that could not go on.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SimulationError {
    /// The state became invalid: the step that produced it is not kept.
    #[error("blow-up at step {step}, t = {time}: particle {index} at x = {x} has h = {h}, q = {q} ({reason})")]
    Blowup {
        /// Step number that produced the state.
        step: u64,
        /// Time it would have reached.
        time: String,
        /// Particle index (among real particles).
        index: usize,
        /// Position.
        x: String,
        /// Depth.
        h: String,
        /// Discharge.
        q: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// No wave speed is positive (zero, or not a number) on a scheme that does not take dry
    /// states: no CFL time step exists. (Dry-capable schemes step through still, dry
    /// domains: see [`Simulation::advance`](crate::Simulation::advance).)
    #[error(
        "no wave moves at t = {time} (largest wave speed {speed}): the CFL time step is undefined"
    )]
    NoWaveSpeed {
        /// Current time.
        time: String,
        /// The largest wave speed the operator reported.
        speed: String,
    },
    /// An end time that is not after the current time, or not finite.
    #[error("end time {end} must be finite and after the current time {time}")]
    EndTime {
        /// End time asked for.
        end: String,
        /// Current time.
        time: String,
    },
    /// The observer asked to stop.
    #[error("stopped by the observer at t = {time}: {reason}")]
    Stopped {
        /// Time reached.
        time: String,
        /// The observer's reason.
        reason: String,
    },
}

/// What [`ModelError::SmoothingTooShort`] reports (boxed: it is the largest error).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShortSupport {
    /// ℓ/Δx given.
    pub ratio: String,
    /// The first real particle without a neighbour (0-based among the real ones).
    pub index: usize,
    /// Its position.
    pub x: String,
    /// κℓ.
    pub reach: String,
    /// The widest nearest-neighbour gap D.
    pub gap: String,
    /// D/(κ Δx) rounded up to four decimals (up to the round-off of the gaps): every ratio
    /// above it gives each particle a neighbour.
    pub smallest: String,
}
