//! The shallow-water model in the plane: ghost states at the walls, explicit time stepping
//! (the same integrators and the same stage update as in 1D) and diagnostics, for any
//! [`PlanarOperator`].

use crate::simulation::{Check, StageUpdate};
use crate::{Integrator, ModelError, SimulationError};
use wbsph_real::Real;
use wbsph_sph::plane::{PlanarOperator, PlanarRates};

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
                let reason = "must make H = h + z positive: the planar sph-hu divides by H (dry particles are not supported in 2D yet)";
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
        };
        let [h, qx, qy] = &mut sim.state;
        fill_ghosts(&sim.operator, h, qx, qy);
        Ok(sim)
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

    /// max_i |dh_i/dt| and max_i |dq_i/dt| (the Euclidean norm) at the current state: 0 at
    /// a discrete steady state.
    pub fn residual(&mut self) -> (T, T) {
        let [h, qx, qy] = &mut self.state;
        fill_ghosts(&self.operator, h, qx, qy);
        self.operator
            .evaluate(h, qx, qy, &self.bottom, &mut self.eval);
        let n = self.operator.cloud().real_len();
        let (mut dh, mut dq) = (T::zero(), T::zero());
        for i in 0..n {
            dh = dh.max(self.eval.dh()[i].abs());
            let norm = (self.eval.dqx()[i].square() + self.eval.dqy()[i].square()).sqrt();
            dq = dq.max(norm);
        }
        (dh, dq)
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
                fill_ghosts(&self.operator, h, qx, qy);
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

/// Ghost states from their images: h copied, the components of q reflected at walls negated.
fn fill_ghosts<T: Real, O: PlanarOperator<T>>(
    operator: &O,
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
}
