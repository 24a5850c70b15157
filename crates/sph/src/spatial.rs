use crate::space::Geometry;
use core::fmt::Debug;
use wbsph_real::Real;

/// The results of one evaluation of a semi-discrete operator dU/dt = L(U).
pub trait Rates<T> {
    /// dh_i/dt for every cloud index (0 at ghosts).
    fn dh(&self) -> &[T];
    /// Component `axis` of dq_i/dt for every cloud index (0 at ghosts): the only one on the
    /// line (`axis` = 0), x or y in the plane.
    fn dq(&self, axis: usize) -> &[T];
    /// The largest wave speed the evaluation used: the CFL speed.
    fn max_speed(&self) -> &T;
}

/// A space discretization of the shallow-water equations on a fixed cloud of its
/// [`Geometry`]: the hybrid SPH schemes of this crate ([`PairOperator`](crate::PairOperator)),
/// on the line or in the plane, or the finite-volume baselines of `wbsph-fv` (on the line).
/// The model, ghost particles and time stepping of `wbsph-swe` work with any of them.
pub trait SpatialOperator<T: Real>: Clone + Debug + Send + Sync {
    /// The line or the plane.
    type Geometry: Geometry;
    /// Scratch storage and results of [`evaluate`](Self::evaluate).
    type Workspace: Rates<T> + Clone + Debug + Send;

    /// Short name (`sph`, `hr`, `hu`, ...).
    fn name(&self) -> &'static str;

    /// The particles (cells), ghosts included.
    fn cloud(&self) -> &<Self::Geometry as Geometry>::Cloud<T>;

    /// Gravity g.
    fn gravity(&self) -> &T;

    /// The length δ in the CFL condition Δt ≤ CFL · δ / max λ.
    fn cfl_length(&self) -> &T;

    /// Whether the operator takes dry states (h = 0, possibly with H = h + Z ≤ 0) and keeps
    /// h ≥ 0 under its CFL condition: the hydrostatic reconstructions (`hr`, `hr2`,
    /// `sph-hr`, `sph-hr2`) on a positivity preserving flux. The others divide by H = h + Z
    /// (the paper's reformulation X = h/H) or by h, and refuse dry particles. Default
    /// `false`.
    fn dry_states(&self) -> bool {
        false
    }

    /// Whether the scheme takes dry states on a positivity preserving flux, whatever the flux
    /// it has now: what a refusal says (the flux is the obstacle, or the scheme). Default
    /// `false`.
    fn dry_capable(&self) -> bool {
        false
    }

    /// Storage sized for this cloud.
    fn workspace(&self) -> Self::Workspace;

    /// Evaluates dU/dt from h, q (per axis) and z at every cloud index (ghost states set by
    /// the caller).
    fn evaluate<'a>(
        &self,
        h: &'a [T],
        q: <Self::Geometry as Geometry>::Vector<&'a [T]>,
        z: &'a [T],
        workspace: &mut Self::Workspace,
    );
}
