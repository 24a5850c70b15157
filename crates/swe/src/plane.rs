//! The shallow-water model in the plane: ghost states at the walls, explicit time stepping
//! (the same integrators and the same stage update as in 1D) and diagnostics, for any
//! [`PlanarOperator`].

use crate::boundary::imposed_state;
use crate::simulation::{Check, StageUpdate};
use crate::{Boundary, Integrator, ModelError, Side, SimulationError};
use wbsph_real::Real;
use wbsph_sph::plane::{AxisBoundary, PlanarOperator, PlanarRates};

/// Global diagnostics of the real particles in the plane.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarDiagnostics<T> {
    /// Mass Σ_i ω_i h_i.
    pub mass: T,
    /// Momentum Σ_i ω_i q_i.
    pub momentum: [T; 2],
    /// max_i |u_i| (the Euclidean norm).
    pub max_abs_velocity: T,
    /// max_i |H_i − H_i(0)|.
    pub max_free_surface_deviation: T,
}

/// Time integration of a planar operator: h, q_x, q_y at every cloud index, wall ghosts set
/// from their images before each evaluation (depth and bottom copied, the mirrored
/// velocity components negated), explicit steps Δt = CFL · δ / max λ.
///
/// A step producing a non-finite value, a negative depth or H ≤ 0 is undone and reported
/// as [`SimulationError::Blowup`] with the step, time, particle and position.
#[derive(Debug, Clone)]
pub struct PlanarSimulation<T: Real, O: PlanarOperator<T>> {
    operator: O,
    /// Z at every cloud index.
    bottom: Vec<T>,
    negated_bottom: Vec<T>,
    state: [Vec<T>; 3],
    next: [Vec<T>; 3],
    eval: O::Workspace,
    initial_free_surface: Vec<T>,
    time: T,
    steps: u64,
    last_dt: T,
    cfl: T,
    integrator: Integrator,
    stage_weights: Vec<(T, T)>,
    zero: T,
    imposed: Vec<ImposedGhost<T>>,
}

/// A ghost across an open side with an inflow or outflow condition: its state is the one the
/// condition imposes from the state of its anchor, the real particle nearest to the ghost's
/// foot on the side (on a lattice, the first particle of the ghost's row: the 1D rule).
#[derive(Debug, Clone)]
struct ImposedGhost<T> {
    /// Cloud index of the ghost.
    ghost: usize,
    /// Its anchor (a real particle).
    anchor: usize,
    /// The side's normal axis (0 for x).
    axis: usize,
    /// Lower (`Left`) or upper (`Right`) side.
    side: Side,
    /// The tangential velocity is negated (a corner ghost also mirrored across a wall).
    reflect_tangential: bool,
    boundary: Boundary<T>,
}

impl<T: Real, O: PlanarOperator<T>> PlanarSimulation<T, O> {
    /// Starts at t = 0 from the depths `h` and discharges `q` (zero if `None`) of the real
    /// particles over the bottom `bottom` (at the real particles), CFL ∈ (0, 1].
    pub fn new(
        operator: O,
        bottom: Vec<T>,
        h: Vec<T>,
        q: Option<[Vec<T>; 2]>,
        cfl: T,
        integrator: Integrator,
    ) -> Result<Self, ModelError> {
        if !(cfl.is_finite() && cfl.gt_zero() && cfl <= T::one()) {
            return Err(ModelError::Cfl(cfl.to_string()));
        }
        let cloud = operator.cloud();
        let n = cloud.real_len();
        let [qx, qy] = q.unwrap_or_else(|| [vec![T::zero(); n], vec![T::zero(); n]]);
        for (field, v) in [("bottom", &bottom), ("h", &h), ("qx", &qx), ("qy", &qy)] {
            if v.len() != n {
                return Err(ModelError::Length {
                    field,
                    got: v.len(),
                    expected: n,
                });
            }
        }
        let at = |i: usize| {
            let p = &cloud.positions()[i];
            format!("({}, {})", p.x, p.y)
        };
        let invalid = |field, index: usize, value: &T, requirement| ModelError::InvalidValue {
            field,
            index,
            x: at(index),
            value: value.to_string(),
            requirement,
        };
        for i in 0..n {
            if !bottom[i].is_finite() {
                return Err(invalid("bottom", i, &bottom[i], "must be finite"));
            }
            if !h[i].is_finite() || h[i] < T::zero() {
                return Err(invalid("h", i, &h[i], "must be finite and not negative"));
            }
            if !(h[i].clone() + &bottom[i]).gt_zero() {
                let reason = "must make H = h + z positive: the planar schemes (sph-hu, sph) divide by H (dry particles are not supported in 2D yet)";
                return Err(invalid("h", i, &h[i], reason));
            }
            for (field, v) in [("qx", &qx[i]), ("qy", &qy[i])] {
                if !v.is_finite() {
                    return Err(invalid(field, i, v, "must be finite"));
                }
            }
        }
        let len = cloud.len();
        let extend = |real: &[T]| {
            let mut v = real.to_vec();
            v.extend(cloud.images().iter().map(|g| real[g.source].clone()));
            debug_assert_eq!(v.len(), len);
            v
        };
        let full_bottom = extend(&bottom);
        let initial_free_surface = h.iter().zip(&bottom).map(|(h, z)| h.clone() + z).collect();
        let state = [extend(&h), extend(&qx), extend(&qy)];
        let stage_weights = integrator
            .stages()
            .iter()
            .map(|&(keep, fresh, den)| (T::from_ratio(keep, den), T::from_ratio(fresh, den)))
            .collect();
        let mut sim = Self {
            eval: operator.workspace(),
            negated_bottom: bottom.iter().map(|z| -z.clone()).collect(),
            bottom: full_bottom,
            next: state.clone(),
            state,
            operator,
            initial_free_surface,
            time: T::zero(),
            steps: 0,
            last_dt: T::zero(),
            cfl,
            integrator,
            stage_weights,
            zero: T::zero(),
            imposed: Vec::new(),
        };
        sim.refresh_ghosts();
        Ok(sim)
    }

    /// Imposes `lower` and `upper` on the two sides of the open axis `axis` (0 for x, 1 for
    /// y) through their ghosts, as in 1D ([`Boundary::Inflow`], [`Boundary::Outflow`], or
    /// [`Boundary::Transmissive`], the open sides' default). The discharge of an inflow is
    /// the component of q along the axis (positive towards +x or +y); the tangential
    /// component is 0 at an inflow and copied from the anchor at an outflow. Each ghost takes
    /// the state imposed from its anchor, the real particle nearest to the ghost's foot on
    /// the side: on a lattice, the row's first particle, so a channel whose state does not
    /// vary across it sees exactly the 1D condition.
    pub fn with_side_conditions(
        mut self,
        axis: usize,
        lower: Boundary<T>,
        upper: Boundary<T>,
    ) -> Result<Self, ModelError> {
        const AXIS_NAMES: [&str; 2] = ["x", "y"];
        let axis_name = AXIS_NAMES[axis.min(1)];
        let cloud = self.operator.cloud();
        let domain = cloud.domain();
        for (condition, side) in [(&lower, "lower"), (&upper, "upper")] {
            let error = |reason: String| ModelError::PlanarSide {
                axis: axis_name,
                side,
                reason,
            };
            if axis > 1 {
                return Err(error(format!("axis {axis}: must be 0 (x) or 1 (y)")));
            }
            if domain.boundaries[axis] != AxisBoundary::Open {
                return Err(error(format!(
                    "an {} condition needs an open side, not {}",
                    condition.name(),
                    domain.boundaries[axis].name()
                )));
            }
            match condition {
                Boundary::Inflow { discharge } if !discharge.is_finite() => {
                    return Err(error(format!(
                        "inflow discharge {discharge} must be finite"
                    )));
                }
                Boundary::Outflow { depth } if !(depth.is_finite() && depth.gt_zero()) => {
                    return Err(error(format!(
                        "outflow depth {depth} must be positive and finite"
                    )));
                }
                Boundary::Inflow { .. } | Boundary::Outflow { .. } | Boundary::Transmissive => {}
                Boundary::Wall | Boundary::Periodic => {
                    return Err(error(format!(
                        "{} is set by the cloud's rectangle (AxisBoundary), not as a side condition",
                        condition.name()
                    )));
                }
            }
        }
        let n = cloud.real_len();
        let other = 1 - axis;
        let mut imposed = Vec::new();
        for (side, condition) in [(Side::Left, &lower), (Side::Right, &upper)] {
            if matches!(condition, Boundary::Transmissive) {
                continue;
            }
            let wall = match side {
                Side::Left => &domain.lower[axis],
                Side::Right => &domain.upper[axis],
            };
            let beyond = |v: &T| match side {
                Side::Left => v < wall,
                Side::Right => v > wall,
            };
            let ghosts: Vec<(usize, usize)> = (cloud.images().iter().enumerate())
                .filter(|(k, image)| image.flip[axis] && beyond(&cloud.positions()[n + k][axis]))
                .map(|(k, image)| (n + k, image.source))
                .collect();
            // The anchors are among the sources of this side's ghosts (the particles within
            // a support of it); f64 distances suffice to pick the nearest.
            let sources: Vec<usize> = ghosts.iter().map(|&(_, s)| s).collect();
            let wall_f64 = wall.as_f64();
            for &(ghost, source) in &ghosts {
                let foot = cloud.positions()[source][other].as_f64();
                let anchor = sources
                    .iter()
                    .copied()
                    .min_by(|&a, &b| {
                        let distance = |k: usize| {
                            let p = &cloud.positions()[k];
                            (p[axis].as_f64() - wall_f64).hypot(p[other].as_f64() - foot)
                        };
                        distance(a).total_cmp(&distance(b)).then(a.cmp(&b))
                    })
                    .expect("a ghost has a source");
                let image = &cloud.images()[ghost - n];
                imposed.push(ImposedGhost {
                    ghost,
                    anchor,
                    axis,
                    side,
                    reflect_tangential: image.reflect[other],
                    boundary: condition.clone(),
                });
            }
        }
        self.imposed.retain(|g| g.axis != axis);
        self.imposed.extend(imposed);
        self.refresh_ghosts();
        Ok(self)
    }

    /// Continues from a saved state (a checkpoint): time, steps, h and (q_x, q_y) at the real
    /// particles, and the initial free surface H(0) the diagnostics compare with. Values are
    /// checked as in [`new`](Self::new); the ghosts are set from them. A state saved with
    /// every digit continues the run bit for bit.
    pub fn restore(
        &mut self,
        time: T,
        steps: u64,
        h: Vec<T>,
        q: [Vec<T>; 2],
        initial_free_surface: Vec<T>,
    ) -> Result<(), ModelError> {
        let n = self.operator.cloud().real_len();
        let [qx, qy] = q;
        for (field, v) in [
            ("h", &h),
            ("qx", &qx),
            ("qy", &qy),
            ("initial free surface", &initial_free_surface),
        ] {
            if v.len() != n {
                return Err(ModelError::Length {
                    field,
                    got: v.len(),
                    expected: n,
                });
            }
        }
        if !(time.is_finite() && time.ge_zero()) {
            return Err(ModelError::InvalidValue {
                field: "time",
                index: 0,
                x: String::new(),
                value: time.to_string(),
                requirement: "must be finite and not negative",
            });
        }
        let cloud = self.operator.cloud();
        for i in 0..n {
            let checks = [
                (
                    "h",
                    &h[i],
                    h[i].is_finite()
                        && h[i].ge_zero()
                        && (h[i].clone() + &self.bottom[i]).gt_zero(),
                ),
                ("qx", &qx[i], qx[i].is_finite()),
                ("qy", &qy[i], qy[i].is_finite()),
                (
                    "initial free surface",
                    &initial_free_surface[i],
                    initial_free_surface[i].is_finite(),
                ),
            ];
            if let Some((field, value, _)) = checks.into_iter().find(|c| !c.2) {
                let p = &cloud.positions()[i];
                return Err(ModelError::InvalidValue {
                    field,
                    index: i,
                    x: format!("({}, {})", p.x, p.y),
                    value: value.to_string(),
                    requirement: "must be finite (h not negative, with H = h + z positive)",
                });
            }
        }
        for (k, real) in [h, qx, qy].into_iter().enumerate() {
            for (i, v) in real.into_iter().enumerate() {
                self.state[k][i] = v;
            }
        }
        self.initial_free_surface = initial_free_surface;
        self.time = time;
        self.steps = steps;
        self.refresh_ghosts();
        Ok(())
    }

    /// Sets every ghost's state from the real particles (mirror images, then the imposed
    /// states of inflow and outflow sides).
    fn refresh_ghosts(&mut self) {
        let [h, qx, qy] = &mut self.state;
        fill_ghosts(&self.operator, &self.imposed, h, qx, qy);
    }

    /// The operator.
    pub fn operator(&self) -> &O {
        &self.operator
    }

    /// The time reached.
    pub fn time(&self) -> &T {
        &self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Δt of the last step.
    pub fn last_dt(&self) -> &T {
        &self.last_dt
    }

    /// Depths at the real particles.
    pub fn depth(&self) -> &[T] {
        &self.state[0][..self.operator.cloud().real_len()]
    }

    /// Discharges (q_x, q_y) at the real particles.
    pub fn discharge(&self) -> [&[T]; 2] {
        let n = self.operator.cloud().real_len();
        [&self.state[1][..n], &self.state[2][..n]]
    }

    /// Z at the real particles.
    pub fn bottom(&self) -> &[T] {
        &self.bottom[..self.operator.cloud().real_len()]
    }

    /// H(0) at the real particles.
    pub fn initial_free_surface(&self) -> &[T] {
        &self.initial_free_surface
    }

    /// Velocities (u, v) = q/h at the real particles (0 where h = 0).
    pub fn velocity(&self) -> [Vec<T>; 2] {
        let [qx, qy] = self.discharge();
        let h = self.depth();
        let div = |q: &[T]| {
            q.iter()
                .zip(h)
                .map(|(q, h)| {
                    if h.gt_zero() {
                        q.clone() / h
                    } else {
                        T::zero()
                    }
                })
                .collect()
        };
        [div(qx), div(qy)]
    }

    /// Mass, momentum, max |u|, max |H − H(0)|.
    pub fn diagnostics(&self) -> PlanarDiagnostics<T> {
        let cloud = self.operator.cloud();
        let n = cloud.real_len();
        let w = &cloud.volumes()[..n];
        let [u, v] = self.velocity();
        let h = self.depth();
        let [qx, qy] = self.discharge();
        let weighted = |x: &[T]| {
            x.iter()
                .zip(w)
                .fold(T::zero(), |s, (x, w)| s + x.clone() * w)
        };
        let mut max_u = T::zero();
        let mut max_dev = T::zero();
        for i in 0..n {
            let speed = (u[i].square() + v[i].square()).sqrt();
            max_u = max_u.max(speed);
            let dev = (h[i].clone() + &self.bottom[i] - &self.initial_free_surface[i]).abs();
            max_dev = max_dev.max(dev);
        }
        PlanarDiagnostics {
            mass: weighted(h),
            momentum: [weighted(qx), weighted(qy)],
            max_abs_velocity: max_u,
            max_free_surface_deviation: max_dev,
        }
    }

    /// The operator's rates (dh/dt, dq_x/dt, dq_y/dt) at the real particles in the current
    /// state, ghosts set from the boundary conditions first.
    pub fn rates(&mut self) -> [&[T]; 3] {
        self.refresh_ghosts();
        let [h, qx, qy] = &self.state;
        self.operator
            .evaluate(h, qx, qy, &self.bottom, &mut self.eval);
        let n = self.operator.cloud().real_len();
        [
            &self.eval.dh()[..n],
            &self.eval.dqx()[..n],
            &self.eval.dqy()[..n],
        ]
    }

    /// max_i |dh_i/dt| and max_i |dq_i/dt| (the Euclidean norm) at the current state: 0 at
    /// a discrete steady state.
    pub fn residual(&mut self) -> (T, T) {
        let [dh, dqx, dqy] = self.rates();
        let (mut dh_max, mut dq_max) = (T::zero(), T::zero());
        for i in 0..dh.len() {
            dh_max = dh_max.max(dh[i].abs());
            let norm = (dqx[i].square() + dqy[i].square()).sqrt();
            dq_max = dq_max.max(norm);
        }
        (dh_max, dq_max)
    }

    /// One step, shortened to land on `t_end`; Δt is [`last_dt`](Self::last_dt).
    pub fn advance(&mut self, t_end: &T) -> Result<(), SimulationError> {
        if !(t_end.is_finite() && *t_end > self.time) {
            return Err(SimulationError::EndTime {
                end: t_end.to_string(),
                time: self.time.to_string(),
            });
        }
        let n = self.operator.cloud().real_len();
        let mut remaining = t_end.clone();
        remaining -= &self.time;
        let mut dt = T::zero();
        let mut update = T::zero();
        let stages = self.integrator.stages();
        let mut valid = true;
        for (stage, &(keep, ..)) in stages.iter().enumerate() {
            let current = if stage == 0 {
                &mut self.state
            } else {
                &mut self.next
            };
            {
                let [h, qx, qy] = current;
                fill_ghosts(&self.operator, &self.imposed, h, qx, qy);
            }
            let [h, qx, qy] = &*current;
            self.operator
                .evaluate(h, qx, qy, &self.bottom, &mut self.eval);
            if stage == 0 {
                let speed = self.eval.max_speed();
                if !speed.gt_zero() {
                    return Err(SimulationError::NoWaveSpeed {
                        time: self.time.to_string(),
                        speed: speed.to_string(),
                    });
                }
                dt = self.cfl.clone() * self.operator.cfl_length() / speed;
                if remaining < dt {
                    dt.clone_from(&remaining);
                }
            }
            let (a, b) = &self.stage_weights[stage];
            let rule = StageUpdate {
                dt: &dt,
                weights: (a, b),
                keep: keep != 0,
                first: stage == 0,
                zero: &self.zero,
            };
            let last = stage + 1 == stages.len();
            let rates = [self.eval.dh(), self.eval.dqx(), self.eval.dqy()];
            for (k, rate) in rates.into_iter().enumerate() {
                let check = match (last, k) {
                    (false, _) => Check::Nothing,
                    (true, 0) => Check::Depth {
                        floor: Some(&self.negated_bottom[..]),
                    },
                    (true, _) => Check::Discharge,
                };
                let next = &mut self.next[k][..n];
                valid &= rule.apply(next, &self.state[k][..n], &rate[..n], check, &mut update);
            }
        }
        let reached_end = dt == remaining;
        let end_time = if reached_end {
            t_end.clone()
        } else {
            self.time.clone() + &dt
        };
        if !valid {
            return Err(self.blowup(&end_time));
        }
        std::mem::swap(&mut self.state, &mut self.next);
        self.time = end_time;
        self.steps += 1;
        self.last_dt = dt;
        Ok(())
    }

    /// The first invalid particle of the state just built.
    fn blowup(&self, time: &T) -> SimulationError {
        let cloud = self.operator.cloud();
        let [h, qx, qy] = &self.next;
        for i in 0..cloud.real_len() {
            let reason = if !(h[i].is_finite() && qx[i].is_finite() && qy[i].is_finite()) {
                "not finite"
            } else if h[i] < self.zero {
                "negative depth"
            } else if h[i] <= self.negated_bottom[i] {
                "free surface H = h + z not positive"
            } else {
                continue;
            };
            let p = &cloud.positions()[i];
            return SimulationError::Blowup {
                step: self.steps + 1,
                time: time.to_string(),
                index: i,
                x: format!("({}, {})", p.x, p.y),
                h: h[i].to_string(),
                q: format!("({}, {})", qx[i], qy[i]),
                reason,
            };
        }
        unreachable!("a failed check names a particle")
    }

    /// Steps until `t_end`, calling `observer` after every step.
    pub fn run_until(
        &mut self,
        t_end: &T,
        mut observer: impl FnMut(&Self) -> Result<(), String>,
    ) -> Result<(), SimulationError> {
        while self.time < *t_end {
            self.advance(t_end)?;
            observer(self).map_err(|reason| SimulationError::Stopped {
                time: self.time.to_string(),
                reason,
            })?;
        }
        Ok(())
    }
}

/// Ghost states from their images (h copied, the components of q reflected at walls
/// negated), then the states imposed by inflow and outflow sides from their anchors (a ghost
/// whose condition imposes nothing, e.g. a supercritical outflow, keeps its image's state).
fn fill_ghosts<T: Real, O: PlanarOperator<T>>(
    operator: &O,
    imposed: &[ImposedGhost<T>],
    h: &mut [T],
    qx: &mut [T],
    qy: &mut [T],
) {
    let cloud = operator.cloud();
    let n = cloud.real_len();
    for (k, image) in cloud.images().iter().enumerate() {
        let (g, s) = (n + k, image.source);
        let depth = h[s].clone();
        h[g] = depth;
        for (q, flip) in [(&mut *qx, image.reflect[0]), (&mut *qy, image.reflect[1])] {
            let v = q[s].clone();
            q[g] = if flip { -v } else { v };
        }
    }
    for ghost in imposed {
        let a = ghost.anchor;
        let (normal, tangential) = if ghost.axis == 0 {
            (&mut *qx, &mut *qy)
        } else {
            (&mut *qy, &mut *qx)
        };
        let state = imposed_state(
            &ghost.boundary,
            ghost.side,
            operator.gravity(),
            &h[a],
            &normal[a],
        );
        if let Some((hb, qb)) = state {
            h[ghost.ghost] = hb;
            normal[ghost.ghost] = qb;
            tangential[ghost.ghost] = match ghost.boundary {
                Boundary::Inflow { .. } => T::zero(),
                _ if ghost.reflect_tangential => -tangential[a].clone(),
                _ => tangential[a].clone(),
            };
        }
    }
}
