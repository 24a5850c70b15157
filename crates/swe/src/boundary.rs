use crate::TimeSeries;
use core::fmt;
use wbsph_real::Real;

/// Which end of the domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// x = a.
    Left,
    /// x = b.
    Right,
}

impl Side {
    /// `"left"` or `"right"`.
    pub fn name(&self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// −1 on the left, +1 on the right: the sign of the outgoing characteristic u ± c.
    pub(crate) fn outward(&self) -> i64 {
        match self {
            Side::Left => -1,
            Side::Right => 1,
        }
    }
}

/// A boundary condition, imposed through ghost particles that fill the kernel support
/// beyond the boundary. All but `Periodic` place ghosts at mirrored positions 2a − x_k with
/// the volume ω_k and bottom Z_k of their source particle k.
#[derive(Debug, Clone, PartialEq)]
pub enum Boundary<T> {
    /// Solid wall: ghost = mirror image (h_k, −q_k). Mass flux through it is exactly zero for
    /// mirror-symmetric fluxes.
    Wall,
    /// Periodic: ghosts are the particles of the other end, shifted by ±(b − a), with their
    /// states. Both sides must be periodic.
    Periodic,
    /// Transmissive (zeroth-order extrapolation): ghost = (h_k, q_k) at the mirrored position.
    Transmissive,
    /// Imposed discharge q_b: ghosts carry (h_b, q_b), h_b from the outgoing Riemann invariant
    /// of the nearest particle n, q_b/h_b ∓ 2√(g h_b) = u_n ∓ 2√(g h_n) (− on the left).
    Inflow {
        /// Imposed discharge q_b (positive into the domain on the left).
        discharge: T,
    },
    /// Imposed depth h_b while the flow at the nearest particle n is subcritical
    /// (|u_n| < √(g h_n)); velocity from the outgoing invariant u_b ± 2√(g h_b) = u_n ± 2√(g h_n)
    /// (+ on the right). Supercritical: transmissive (free outflow).
    Outflow {
        /// Imposed depth h_b > 0.
        depth: T,
    },
    /// Imposed discharge q_b(t) from a time series (a hydrograph): [`Inflow`](Self::Inflow)
    /// with the discharge of the series at the time of each stage.
    Hydrograph {
        /// q_b(t), positive into the domain on the left.
        discharge: TimeSeries<T>,
    },
    /// Imposed free-surface level H_b(t) from a time series (a wave maker, a tide): the
    /// ghost's depth is h_b = H_b(t) − Z_g over its own bottom Z_g, with the velocity from
    /// the outgoing invariant as at an [`Outflow`](Self::Outflow), while the flow at the
    /// nearest particle is subcritical and wet and h_b > 0; otherwise transmissive. A lake at
    /// rest under a constant level H_b stays at rest: h_b + Z_g = H_b and u_b = u_n = 0.
    Level {
        /// H_b(t).
        level: TimeSeries<T>,
    },
}

impl<T> Boundary<T> {
    /// Name: `wall`, `periodic`, `transmissive`, `inflow`, `outflow`, `hydrograph`, `level`.
    pub fn name(&self) -> &'static str {
        match self {
            Boundary::Wall => "wall",
            Boundary::Periodic => "periodic",
            Boundary::Transmissive => "transmissive",
            Boundary::Inflow { .. } => "inflow",
            Boundary::Outflow { .. } => "outflow",
            Boundary::Hydrograph { .. } => "hydrograph",
            Boundary::Level { .. } => "level",
        }
    }

    /// The condition imposes a state on its ghosts from the nearest particle (inflow,
    /// outflow, hydrograph, level) rather than copying their sources.
    pub fn imposes_state(&self) -> bool {
        matches!(
            self,
            Boundary::Inflow { .. }
                | Boundary::Outflow { .. }
                | Boundary::Hydrograph { .. }
                | Boundary::Level { .. }
        )
    }

    /// The condition depends on time (a hydrograph or a level series).
    pub fn is_forced(&self) -> bool {
        matches!(self, Boundary::Hydrograph { .. } | Boundary::Level { .. })
    }
}

impl<T: fmt::Display> fmt::Display for Boundary<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Boundary::Inflow { discharge } => write!(f, "inflow(q = {discharge})"),
            Boundary::Outflow { depth } => write!(f, "outflow(h = {depth})"),
            Boundary::Hydrograph { discharge } => write!(f, "hydrograph(q = {discharge})"),
            Boundary::Level { level } => write!(f, "level(H = {level})"),
            other => f.write_str(other.name()),
        }
    }
}

/// The state (h_b, q_b) that an inflow, outflow, hydrograph or level side imposes on a
/// ghost at time `time`, from the state (h_n, q_n) of the real particle nearest to it; q is
/// the discharge along the side's normal axis, in the global frame (positive towards +x);
/// `z_ghost` is the ghost's bottom (a level's depth is taken over it). `None` where the
/// ghost copies its source instead: other conditions, a dry nearest particle, a
/// supercritical outflow or level, a level at or below the ghost's bottom, or an inflow
/// whose invariant has no subsonic depth.
///
/// - Inflow q_b (a hydrograph: q_b(t)): h_b solves q_b/h_b ∓ 2√(g h_b) = u_n ∓ 2√(g h_n)
///   (− on the left), the outgoing Riemann invariant carried from the domain.
/// - Outflow h_b (a level: h_b = H_b(t) − Z_g) while |u_n| < √(g h_n):
///   u_b = u_n ± 2(√(g h_n) − √(g h_b)) (+ on the right).
pub(crate) fn imposed_state<T: Real>(
    boundary: &Boundary<T>,
    side: Side,
    (g, time, z_ghost): (&T, &T, &T),
    h_n: &T,
    q_n: &T,
) -> Option<(T, T)> {
    if !boundary.imposes_state() {
        return None;
    }
    let zero = T::zero();
    if *h_n <= zero {
        return None;
    }
    let u = q_n.clone() / h_n;
    let c = (g.clone() * h_n).sqrt();
    let s = T::from_int(side.outward());
    let two = T::from_int(2);
    let inflow = |discharge: &T, u: T| {
        let invariant = u + s.clone() * &two * &c;
        depth_from_invariant(discharge, &invariant, side.outward(), g, h_n)
            .map(|hb| (hb, discharge.clone()))
    };
    let subcritical = |depth: &T, u: T| {
        let cb = (g.clone() * depth).sqrt();
        let ub = u + s.clone() * &two * (c.clone() - cb);
        (depth.clone(), depth.clone() * ub)
    };
    match boundary {
        Boundary::Inflow { discharge } => inflow(discharge, u),
        Boundary::Hydrograph { discharge } => inflow(&discharge.at(time), u),
        Boundary::Outflow { depth } if u.abs() < c => Some(subcritical(depth, u)),
        Boundary::Level { level } if u.abs() < c => {
            let depth = level.at(time) - z_ghost;
            depth.gt_zero().then(|| subcritical(&depth, u))
        }
        _ => None,
    }
}

/// h_b solving q_b/h + 2s√(g h) = invariant (s = ±1) by safeguarded Newton from `start`;
/// `None` if it does not converge (no root: the imposed discharge flows outwards).
fn depth_from_invariant<T: Real>(
    discharge: &T,
    invariant: &T,
    outward: i64,
    g: &T,
    start: &T,
) -> Option<T> {
    let s = T::from_int(outward);
    let two = T::from_int(2);
    let eps = T::epsilon();
    let mut h = start.clone();
    for _ in 0..200 {
        let c = (g.clone() * &h).sqrt();
        let residual = discharge.clone() / &h + s.clone() * &two * &c - invariant;
        let slope = -(discharge.clone() / &h / &h) + s.clone() * g / &c;
        if slope == T::zero() || !slope.is_finite() {
            return None;
        }
        let step = residual / slope;
        let mut next = h.clone() - &step;
        if next <= T::zero() {
            next = h.clone() / &two;
        }
        let done = step.abs() <= next.clone() * &eps * T::from_int(4);
        h = next;
        if done {
            return Some(h);
        }
    }
    None
}
