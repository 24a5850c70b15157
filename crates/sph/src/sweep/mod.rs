//! The pair sweeps: how every pair's terms are computed once and reach the sums of both its
//! particles, serially or on rayon's threads with the same bits, for any [`PairScheme`].
//!
//! - [`LineSweep`] (the line): blocks of consecutive particles, each pair's terms added to
//!   both particles as the pairs are met, so every particle adds its pairs in increasing
//!   pair order; a block recomputes the few pairs and nodes it shares with its neighbours.
//! - [`GroupedSweep`] (the plane): every pair's terms into a buffer, then each particle adds
//!   its pairs group by group in an order that is invariant under quarter turns.

mod grouped;
mod line;

pub(crate) use grouped::{gather_plan, gather_sum, gather_sums, offsets_around, plan_sides};
pub use grouped::{GroupedEvaluation, GroupedSweep, GroupedWork};
pub use line::{LineEvaluation, LineSweep, LineWork, Link};

use crate::space::Geometry;
use crate::{PairOperator, PairScheme, Rates};
use core::fmt::Debug;
use wbsph_real::Real;

/// The state an evaluation reads at every cloud index: h, q per axis, Z.
pub type Inputs<'a, T, G> = (&'a [T], <G as Geometry>::Vector<&'a [T]>, &'a [T]);

/// A way of sweeping the pairs of a fixed cloud: what a [`Geometry`] evaluates with.
pub trait Sweep<T: Real, G: Geometry>: Clone + Debug + Send + Sync + Sized {
    /// The storage and results of one evaluation of the scheme `S`.
    type Workspace<S: PairScheme<T, G>>: Rates<T> + Clone + Debug + Send;

    /// The sweep of `pairs` on `cloud`, for a scheme whose nodes read `halo` neighbours.
    fn new(cloud: &G::Cloud<T>, pairs: &[G::Pair<T>], halo: usize) -> Self;

    /// A workspace for `op` (recording the scheme's per-particle value if `record`), made
    /// on the calling thread: an evaluation creates no value.
    fn workspace<S: PairScheme<T, G>>(
        op: &PairOperator<T, G, S>,
        record: bool,
    ) -> Self::Workspace<S>;

    /// dh/dt and dq/dt at every real particle of `op` from `inputs` (0 at ghosts).
    fn evaluate<S: PairScheme<T, G>>(
        op: &PairOperator<T, G, S>,
        inputs: Inputs<'_, T, G>,
        workspace: &mut Self::Workspace<S>,
    );
}

/// The results of one evaluation in a geometry of `D` axes (dh/dt and dq/dt at every cloud
/// index, 0 at ghosts; the CFL speed; the scheme's per-particle value if recorded), with the
/// sweep's own storage `W`. Made on the calling thread, with everything an evaluation needs:
/// an evaluation creates no value.
#[derive(Debug, Clone)]
pub struct Evaluation<T, const D: usize, W> {
    pub(crate) dh: Vec<T>,
    pub(crate) dq: [Vec<T>; D],
    /// Recorded only when asked for: writing it cost 2–7 % of a line run at 20 000 particles.
    pub(crate) record: Option<Vec<T>>,
    pub(crate) max_speed: T,
    pub(crate) work: W,
}

impl<T: Real, const D: usize, W> Evaluation<T, D, W> {
    /// Zero results for `len` cloud indices, recording if `record`, with the sweep's `work`.
    pub(crate) fn new(len: usize, record: bool, work: W) -> Self {
        Self {
            dh: vec![T::zero(); len],
            dq: core::array::from_fn(|_| vec![T::zero(); len]),
            record: record.then(|| vec![T::zero(); len]),
            max_speed: T::zero(),
            work,
        }
    }

    /// dh_i/dt for every cloud index (0 at ghosts).
    pub fn dh(&self) -> &[T] {
        &self.dh
    }

    /// The scheme's recorded value at every cloud index (X̄_i of (9) as used for `sph`, its
    /// x component in the plane; 0 at ghosts), if this workspace records it
    /// ([`PairOperator::evaluation_recording`]).
    pub fn recorded(&self) -> Option<&[T]> {
        self.record.as_deref()
    }

    /// The largest wave speed any pair's flux reported: the CFL speed.
    pub fn max_speed(&self) -> &T {
        &self.max_speed
    }
}

impl<T: Real, W> Evaluation<T, 1, W> {
    /// dq_i/dt for every cloud index (0 at ghosts).
    pub fn dq(&self) -> &[T] {
        &self.dq[0]
    }
}

impl<T: Real, const D: usize, W: Clone + Debug + Send> Rates<T> for Evaluation<T, D, W> {
    fn dh(&self) -> &[T] {
        &self.dh
    }
    fn dq(&self, axis: usize) -> &[T] {
        &self.dq[axis]
    }
    fn max_speed(&self) -> &T {
        &self.max_speed
    }
}

/// `out ← value` for a finished rate, `value` left as scratch: copied where a clone is a
/// plain copy (f32, f64: one store, where a swap costs three moves per value in the 1D
/// finish), swapped otherwise (for MPFR a move of the headers, no allocation).
#[inline(always)]
pub(crate) fn put_rate<T: Real>(out: &mut T, value: &mut T) {
    if T::CLONE_IS_CHEAP {
        out.clone_from(value);
    } else {
        core::mem::swap(out, value);
    }
}
