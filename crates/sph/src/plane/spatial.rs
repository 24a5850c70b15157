//! The interface between planar space discretizations and the time stepping of `wbsph-swe`.

use super::cloud::PlanarCloud;
use core::fmt::Debug;
use wbsph_real::Real;

/// The results of one evaluation of a planar semi-discrete operator dU/dt = L(U).
pub trait PlanarRates<T> {
    /// dh_i/dt for every cloud index (0 at ghosts).
    fn dh(&self) -> &[T];
    /// d(q_x)_i/dt.
    fn dqx(&self) -> &[T];
    /// d(q_y)_i/dt.
    fn dqy(&self) -> &[T];
    /// The largest wave speed the evaluation used.
    fn max_speed(&self) -> &T;
}

/// A space discretization of the 2D shallow-water equations on a fixed [`PlanarCloud`].
pub trait PlanarOperator<T: Real>: Clone + Debug + Send + Sync {
    /// Scratch storage and results of [`evaluate`](Self::evaluate).
    type Workspace: PlanarRates<T> + Clone + Debug + Send;

    /// Short name (`sph-hu`).
    fn name(&self) -> &'static str;

    /// The particles, ghosts included.
    fn cloud(&self) -> &PlanarCloud<T>;

    /// Gravity g.
    fn gravity(&self) -> &T;

    /// The length δ in the CFL condition Δt ≤ CFL · δ / max λ: min_i ω_i / Σ_j c_ij, which
    /// is the 1D operator's min_i 2ω_i / Σ_j |a_ij|.
    fn cfl_length(&self) -> &T;

    /// Storage sized for this cloud.
    fn workspace(&self) -> Self::Workspace;

    /// Evaluates dU/dt from h, q = (q_x, q_y) and z at every cloud index (ghost states set by
    /// the caller).
    fn evaluate(&self, h: &[T], qx: &[T], qy: &[T], z: &[T], workspace: &mut Self::Workspace);
}
