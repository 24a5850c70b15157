//! How the ghost particles' states are set before every evaluation, on the line and in the
//! plane alike: each ghost copies its source (the discharge components across a wall
//! negated), or takes the state an inflow or outflow side imposes from its anchor.

use crate::boundary::imposed_state;
use crate::{Boundary, Side};
use wbsph_real::Real;

/// An inflow or outflow condition a ghost carries (see [`imposed_state`]).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Imposed<T> {
    pub(crate) boundary: Boundary<T>,
    /// Lower (`Left`) or upper (`Right`) side of its axis.
    pub(crate) side: Side,
    /// The side's normal axis (0 for x).
    pub(crate) axis: usize,
    /// The real particle whose state the condition is imposed from: on the line the one
    /// nearest the side; in the plane the one nearest the ghost's foot on it.
    pub(crate) anchor: usize,
    /// The tangential velocity is negated (a corner ghost also mirrored across a wall).
    pub(crate) reflect_tangential: bool,
}

/// One ghost's rule.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GhostRule<T> {
    /// Cloud index of the ghost.
    pub(crate) ghost: usize,
    /// Cloud index of the real particle it copies.
    pub(crate) source: usize,
    /// Per axis: the discharge component is negated (mirrored across a wall).
    pub(crate) reflect: [bool; 2],
    /// An inflow or outflow condition, which wins where it imposes a state.
    pub(crate) imposed: Option<Imposed<T>>,
}

/// A ghost's imposed (h_b, q_b): solved for it, or the same as an earlier ghost's.
enum ImposedState<T> {
    Solved((T, T)),
    Copied(usize),
}

/// `values[to] ← values[from]` by `clone_from` (reusing `values[to]`'s storage).
fn copy_within<T: Clone>(values: &mut [T], from: usize, to: usize) {
    if from < to {
        let (head, tail) = values.split_at_mut(to);
        tail[0].clone_from(&head[from]);
    } else {
        let (head, tail) = values.split_at_mut(from);
        head[to].clone_from(&tail[0]);
    }
}

/// Sets every ghost entry of cloud-indexed `h` and `q` (one slice per axis) from the real
/// entries by `rules`, at time `time` (of the forced sides), over the cloud-indexed bottom
/// `bottom`.
pub(crate) fn fill_ghosts<T: Real>(
    rules: &[GhostRule<T>],
    (g, time, bottom): (&T, &T, &[T]),
    h: &mut [T],
    q: &mut [Vec<T>],
) {
    // The last imposed rule's ghost and whether it got a state: the next ghost of the same
    // side, anchor and bottom gets the same (on the line every ghost of a side does), so
    // each side's Newton solve runs once per evaluation, not once per ghost.
    let mut last: Option<(&Imposed<T>, usize, bool)> = None;
    for rule in rules {
        let ghost = rule.ghost;
        let imposed = rule.imposed.as_ref().and_then(|imposed| {
            let same = last.filter(|(before, before_ghost, _)| {
                (before.side, before.axis, before.anchor)
                    == (imposed.side, imposed.axis, imposed.anchor)
                    && bottom[*before_ghost] == bottom[ghost]
            });
            let state = match same {
                Some((_, before_ghost, true)) => Some(ImposedState::Copied(before_ghost)),
                Some((_, _, false)) => None,
                None => {
                    let a = imposed.anchor;
                    let state = imposed_state(
                        &imposed.boundary,
                        imposed.side,
                        (g, time, &bottom[ghost]),
                        &h[a],
                        &q[imposed.axis][a],
                    );
                    last = Some((imposed, ghost, state.is_some()));
                    state.map(ImposedState::Solved)
                }
            };
            state.map(|state| (imposed, state))
        });
        match imposed {
            Some((imposed, state)) => {
                let anchor = imposed.anchor;
                match state {
                    ImposedState::Solved((hb, qb)) => {
                        h[ghost] = hb;
                        q[imposed.axis][ghost] = qb;
                    }
                    ImposedState::Copied(before) => {
                        copy_within(h, before, ghost);
                        copy_within(&mut q[imposed.axis], before, ghost);
                    }
                }
                for (axis, q) in q.iter_mut().enumerate() {
                    if axis == imposed.axis {
                        continue;
                    }
                    // The tangential discharge: 0 at an inflow, the anchor's at an outflow
                    // or a level.
                    q[ghost] = match imposed.boundary {
                        Boundary::Inflow { .. } | Boundary::Hydrograph { .. } => T::zero(),
                        _ if imposed.reflect_tangential => -q[anchor].clone(),
                        _ => q[anchor].clone(),
                    };
                }
            }
            None => {
                // Copied in place (no allocation for MPFR types): a ghost is never its own
                // source.
                copy_within(h, rule.source, rule.ghost);
                for (q, reflect) in q.iter_mut().zip(rule.reflect) {
                    copy_within(q, rule.source, rule.ghost);
                    if reflect {
                        q[rule.ghost].negate();
                    }
                }
            }
        }
    }
}
