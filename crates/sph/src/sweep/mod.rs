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

pub(crate) use grouped::gather_sum;
pub use grouped::{GroupedEvaluation, GroupedSweep};
pub use line::{LineEvaluation, LineSweep, Link};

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
