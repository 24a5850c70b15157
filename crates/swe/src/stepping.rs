//! The time stepping of a simulation, whatever its operator: the state, the CFL step, the
//! stages' updates, the checks and the diagnostics. Written once per float type; the
//! [`Simulation`](crate::Simulation) of an operator only fills the ghosts and evaluates.

use crate::{Integrator, SimulationError};
use core::ops::Range;
use rayon::prelude::*;
use wbsph_real::Real;
use wbsph_riemann::{desingularized_velocity, thin_layer_depth};

/// |v|: the absolute value of one component, √(Σ v_a²) of more.
pub fn norm<T: Real>(v: &[T]) -> T {
    match v {
        [x] => x.abs(),
        _ => v.iter().fold(T::zero(), |s, x| s + x.square()).sqrt(),
    }
}

/// The values a step computes, kept between steps so that they are not reallocated.
#[derive(Debug, Clone)]
struct StepScratch<T> {
    /// t_end − t.
    remaining: T,
    /// Δt of the step being taken.
    dt: T,
    /// Δt · L(U)_i, then a · U⁰_i.
    update: T,
}

/// Real particles from which a step's update runs on rayon's current pool (when it has more
/// than one thread), in chunks of at most `PARALLEL_UPDATE_CHUNK`, as many as a multiple of
/// `UPDATE_CHUNKS_MULTIPLE` (2, 4 or 8 threads then get equal shares: with 13 chunks at
/// 10⁵ particles, one of 2 threads had 7).
const PARALLEL_UPDATE_FROM: usize = 1 << 15;
const PARALLEL_UPDATE_CHUNK: usize = 8192;
const UPDATE_CHUNKS_MULTIPLE: usize = 8;

/// What a stage's update pass checks of the values it writes.
pub(crate) enum Check<'a, T> {
    /// Nothing (not the last stage).
    Nothing,
    /// Depths: finite, h ≥ 0 and, with `floor` = −Z (operators that refuse dry states),
    /// h > −Z.
    Depth { floor: Option<&'a [T]> },
    /// Discharges: finite.
    Discharge,
}

// By hand: derived, they would require T: Copy.
impl<T> Clone for Check<'_, T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Check<'_, T> {}

/// One stage's update U ← a U⁰ + b (U + Δt L(U)) (U = U⁰ at the first stage).
pub(crate) struct StageUpdate<'a, T> {
    pub(crate) dt: &'a T,
    /// (a, b) = (keep, fresh)/denominator.
    pub(crate) weights: (&'a T, &'a T),
    /// a ≠ 0.
    pub(crate) keep: bool,
    pub(crate) first: bool,
    pub(crate) zero: &'a T,
}

impl<T: Real> StageUpdate<'_, T> {
    /// Updates `next` from U⁰ = `start` and the rates, `update` a temporary; returns whether
    /// the new values pass `check` (true for [`Check::Nothing`]).
    pub(crate) fn apply(
        &self,
        next: &mut [T],
        start: &[T],
        rate: &[T],
        check: Check<'_, T>,
        update: &mut T,
    ) -> bool {
        let (a, b) = self.weights;
        let n = next.len();
        let (start, rate) = (&start[..n], &rate[..n]);
        for (i, value) in next.iter_mut().enumerate() {
            update.assign_mul(self.dt, &rate[i]);
            if self.first {
                value.assign_add(&start[i], update);
            } else {
                *value += &*update;
            }
            if self.keep {
                *value *= b;
                update.assign_mul(a, &start[i]);
                *value += &*update;
            }
        }
        match check {
            Check::Nothing => true,
            Check::Depth { floor: Some(floor) } => {
                next.iter().zip(floor).fold(true, |ok, (h, floor)| {
                    ok & h.is_finite() & (*h >= *self.zero) & (*h > *floor)
                })
            }
            Check::Depth { floor: None } => next
                .iter()
                .fold(true, |ok, h| ok & h.is_finite() & (*h >= *self.zero)),
            Check::Discharge => next.iter().fold(true, |ok, q| ok & q.is_finite()),
        }
    }
}

/// The state of a simulation at every cloud index and what a step needs besides the
/// operator.
#[derive(Debug, Clone)]
pub(crate) struct Stepping<T> {
    pub(crate) h: Vec<T>,
    /// One vector per axis.
    pub(crate) q: Vec<Vec<T>>,
    /// The state a step builds (all its stages), swapped with (h, q) when it is valid:
    /// the step neither copies U⁰ first nor restores it after a blow-up.
    pub(crate) h_next: Vec<T>,
    pub(crate) q_next: Vec<Vec<T>>,
    pub(crate) initial_free_surface: Vec<T>,
    pub(crate) time: T,
    pub(crate) steps: u64,
    pub(crate) last_dt: T,
    pub(crate) cfl: T,
    pub(crate) integrator: Integrator,
    /// The real particles' cloud indices.
    pub(crate) real: Range<usize>,
    /// The stage weights (a, b) of the integrator at the type's precision, −Z_i at the real
    /// particles (for the H > 0 check without a sum) and step temporaries: a step of an MPFR
    /// simulation allocates nothing.
    stage_weights: Vec<(T, T)>,
    negated_bottom: Vec<T>,
    step: StepScratch<T>,
    /// One update temporary per chunk of a parallel update (none below
    /// `PARALLEL_UPDATE_FROM` particles): made here, on the caller's thread, so that a
    /// parallel MPFR step allocates nothing either.
    chunk_updates: Vec<T>,
    /// Particles per chunk of a parallel update.
    update_chunk: usize,
    /// The operator takes dry states: depths are checked for h ≥ 0 only, not H > 0.
    dry_states: bool,
    zero: T,
    /// c_k of each stage ([`Integrator::stage_times`]) at the type's precision, and the time
    /// t^n + c_k Δt of the stage being evaluated (kept up only for a forced model).
    stage_fractions: Vec<T>,
    stage_time: T,
    /// The real particles whose state a step checks (`None`: all): a part of a cloud run on
    /// several processes checks the particles it owns, not its halo's rim, whose rates are
    /// incomplete and overwritten by their owners' values.
    pub(crate) checked: Option<Vec<bool>>,
}

impl<T: Real> Stepping<T> {
    /// The state (h, q) of the real particles `real` of a cloud of `cloud_len` particles
    /// (ghost entries 0 until filled), over the bottom `bottom` of the real particles.
    pub(crate) fn new(
        (h, q): (Vec<T>, Vec<Vec<T>>),
        (cloud_len, real): (usize, Range<usize>),
        bottom: &[T],
        dry_states: bool,
        cfl: T,
        integrator: Integrator,
    ) -> Self {
        let spread = |real_values: &[T]| {
            let mut cloud = vec![T::zero(); cloud_len];
            for (k, i) in real.clone().enumerate() {
                cloud[i] = real_values[k].clone();
            }
            cloud
        };
        let h_cloud = spread(&h);
        let q_cloud: Vec<Vec<T>> = q.iter().map(|q| spread(q)).collect();
        let initial_free_surface = h.iter().zip(bottom).map(|(h, z)| h.clone() + z).collect();
        let stage_weights = integrator
            .stages()
            .iter()
            .map(|&(keep, fresh, denominator)| {
                (
                    T::from_ratio(keep, denominator),
                    T::from_ratio(fresh, denominator),
                )
            })
            .collect();
        let (chunks, update_chunk) = if real.len() >= PARALLEL_UPDATE_FROM {
            let wanted = real.len().div_ceil(PARALLEL_UPDATE_CHUNK);
            let chunks = wanted.next_multiple_of(UPDATE_CHUNKS_MULTIPLE);
            (chunks, real.len().div_ceil(chunks))
        } else {
            (0, PARALLEL_UPDATE_CHUNK)
        };
        Self {
            h_next: h_cloud.clone(),
            q_next: q_cloud.clone(),
            h: h_cloud,
            q: q_cloud,
            initial_free_surface,
            time: T::zero(),
            steps: 0,
            last_dt: T::zero(),
            cfl,
            integrator,
            real,
            stage_weights,
            negated_bottom: bottom.iter().map(|z| -z.clone()).collect(),
            step: StepScratch {
                remaining: T::zero(),
                dt: T::zero(),
                update: T::zero(),
            },
            chunk_updates: vec![T::zero(); chunks],
            update_chunk,
            dry_states,
            zero: T::zero(),
            stage_fractions: (integrator.stage_times().iter())
                .map(|&(num, den)| T::from_ratio(num, den))
                .collect(),
            stage_time: T::zero(),
            checked: None,
        }
    }

    /// Depths h_i of the real particles.
    pub(crate) fn depth(&self) -> &[T] {
        &self.h[self.real.clone()]
    }

    /// Discharges q_i of the real particles along `axis`.
    pub(crate) fn discharge(&self, axis: usize) -> &[T] {
        &self.q[axis][self.real.clone()]
    }

    /// Velocities of the real particles along `axis`, desingularized below √ε.
    pub(crate) fn velocity(&self, axis: usize) -> Vec<T> {
        let thin = thin_layer_depth::<T>();
        (self.depth().iter().zip(self.discharge(axis)))
            .map(|(h, q)| desingularized_velocity(h, q, &thin))
            .collect()
    }

    /// Mass Σ ω_i h_i, max |u| and the free-surface deviation, for the real particles'
    /// volumes and bottom; the momentum Σ ω_i q_i per axis into `momentum`.
    pub(crate) fn diagnostics(&self, volumes: &[T], z: &[T], momentum: &mut [T]) -> (T, T, T) {
        let thin = thin_layer_depth::<T>();
        let h = self.depth();
        let mut mass = T::zero();
        let mut max_u = T::zero();
        let mut max_dev = T::zero();
        let mut u = vec![T::zero(); self.q.len()];
        for m in momentum.iter_mut() {
            *m = T::zero();
        }
        for i in 0..h.len() {
            mass += volumes[i].clone() * &h[i];
            for (axis, (m, u)) in momentum.iter_mut().zip(&mut u).enumerate() {
                let q = &self.discharge(axis)[i];
                *m += volumes[i].clone() * q;
                *u = desingularized_velocity(&h[i], q, &thin);
            }
            max_u = max_u.max(norm(&u));
            let deviation = (h[i].clone() + &z[i] - &self.initial_free_surface[i]).abs();
            max_dev = max_dev.max(deviation);
        }
        (mass, max_u, max_dev)
    }

    /// max |dh/dt| and max |dq/dt| (the Euclidean norm over the axes) of rates at the real
    /// particles.
    pub(crate) fn residual_of(dh: &[T], dq: &[&[T]]) -> (T, T) {
        let mut dh_max = T::zero();
        let mut dq_max = T::zero();
        let mut v = vec![T::zero(); dq.len()];
        for i in 0..dh.len() {
            dh_max = dh_max.max(dh[i].abs());
            for (v, dq) in v.iter_mut().zip(dq) {
                v.clone_from(&dq[i]);
            }
            dq_max = dq_max.max(norm(&v));
        }
        (dh_max, dq_max)
    }

    /// The state a stage evaluates (U⁰ at stage 0, the state being built after) and the
    /// stage's time t^n + c_k Δt, formed (without
    /// allocating, after the first) only if `forced`: else the time is stale and must not be
    /// read (an unforced model's ghosts ignore it).
    pub(crate) fn stage_state_at(
        &mut self,
        stage: usize,
        forced: bool,
    ) -> (&T, &mut Vec<T>, &mut Vec<Vec<T>>) {
        if forced {
            let time = &mut self.stage_time;
            if stage == 0 {
                time.clone_from(&self.time);
            } else {
                time.assign_mul(&self.step.dt, &self.stage_fractions[stage]);
                *time += &self.time;
            }
        }
        let (h, q) = if stage == 0 {
            (&mut self.h, &mut self.q)
        } else {
            (&mut self.h_next, &mut self.q_next)
        };
        (&self.stage_time, h, q)
    }

    /// Starts a step towards `t_end`; the number of stages.
    pub(crate) fn begin(&mut self, t_end: &T) -> Result<usize, SimulationError> {
        if !(t_end.is_finite() && *t_end > self.time) {
            return Err(SimulationError::EndTime {
                end: t_end.to_string(),
                time: self.time.to_string(),
            });
        }
        let remaining = &mut self.step.remaining;
        remaining.clone_from(t_end);
        *remaining -= &self.time;
        Ok(self.integrator.stages().len())
    }

    /// Δt = min(CFL δ / λ, t_end − t) from the largest wave speed `speed` of stage 0 and
    /// the CFL length δ. On a dry-capable operator λ can be 0: still puddles in pits whose
    /// neighbours are dry, or no water at all. Any Δt then meets the CFL condition, and the
    /// step uses λ = √(g max_i h_i) (landing on `t_end` if every particle is dry). Any other
    /// scheme with no positive wave speed is an error.
    /// `deepest_of_all` turns this state's max h into the one the step takes (the largest
    /// over every process of a parted run).
    pub(crate) fn choose_dt(
        &mut self,
        speed: &T,
        cfl_length: &T,
        g: &T,
        deepest_of_all: impl FnOnce(T) -> T,
    ) -> Result<(), SimulationError> {
        let StepScratch { remaining, dt, .. } = &mut self.step;
        if *speed > self.zero {
            dt.clone_from(&self.cfl);
            *dt *= cfl_length;
            *dt /= speed;
        } else if *speed == self.zero && self.dry_states {
            // Still water in pits between dry particles (or no water at all): every
            // reconstructed state is dry, no wave moves and the CFL condition bounds
            // no step. Take the step a wave of the deepest particle, √(g max h),
            // would allow, so that round-off in the rates is not multiplied by an
            // arbitrary length of time; with no water anywhere, land on t_end.
            let deepest = self.h[self.real.clone()]
                .iter()
                .fold(self.zero.clone(), |m, h| if *h > m { h.clone() } else { m });
            let gravity_speed = (deepest_of_all(deepest) * g).sqrt();
            if gravity_speed > self.zero {
                dt.clone_from(&self.cfl);
                *dt *= cfl_length;
                *dt /= &gravity_speed;
            } else {
                dt.clone_from(remaining);
            }
        } else {
            return Err(SimulationError::NoWaveSpeed {
                time: self.time.to_string(),
                speed: speed.to_string(),
            });
        }
        if *remaining < *dt {
            dt.clone_from(remaining);
        }
        Ok(())
    }

    /// Stage `stage`'s update U ← a U⁰ + b (U + Δt L(U)) (a = keep/denominator,
    /// b = fresh/denominator, U = U⁰ at stage 0) from the rates at every cloud index;
    /// whether the last stage's new state passes its checks.
    pub(crate) fn update(&mut self, stage: usize, dh: &[T], dq: &[&[T]]) -> bool {
        let stages = self.integrator.stages();
        let (keep, ..) = stages[stage];
        let (a, b) = &self.stage_weights[stage];
        let last = stage + 1 == stages.len();
        let real = self.real.clone();
        let update_rule = StageUpdate {
            dt: &self.step.dt,
            weights: (a, b),
            keep: keep != 0,
            first: stage == 0,
            zero: &self.zero,
        };
        let update = &mut self.step.update;
        let parallel = real.len() >= PARALLEL_UPDATE_FROM && rayon::current_num_threads() > 1;
        let depth_check = Check::Depth {
            floor: (!self.dry_states).then_some(&self.negated_bottom[..]),
        };
        let fields = core::iter::once((&mut self.h_next, (&self.h, dh), depth_check)).chain(
            (self.q_next.iter_mut().zip(&self.q).zip(dq))
                .map(|((next, start), rate)| (next, (start, *rate), Check::Discharge)),
        );
        let mut valid = true;
        for (next, (start, rate), check) in fields {
            let range = real.clone();
            let next = &mut next[range.clone()];
            let (start, rate) = (&start[range.clone()], &rate[range]);
            // The whole new state is checked in the last stage's pass, without branches;
            // `check_state` finds the particle only if something failed.
            let check = if last { check } else { Check::Nothing };
            valid &= if parallel {
                // Element by element: the same bits with any number of threads.
                let chunk = self.update_chunk;
                let parts = next.par_chunks_mut(chunk).zip(start.par_chunks(chunk));
                parts
                    .zip(rate.par_chunks(chunk))
                    .zip(self.chunk_updates.par_iter_mut())
                    .enumerate()
                    .map(|(k, (((next, start), rate), update))| {
                        let check = match check {
                            Check::Depth { floor: Some(floor) } => Check::Depth {
                                floor: Some(&floor[k * chunk..][..next.len()]),
                            },
                            other => other,
                        };
                        update_rule.apply(next, start, rate, check, update)
                    })
                    .reduce(|| true, |a, b| a & b)
            } else {
                update_rule.apply(next, start, rate, check, update)
            };
        }
        valid
    }

    /// Ends the step: keeps the new state if it is `valid`, else reports the first invalid
    /// particle (named by `position`) as a blow-up.
    pub(crate) fn end(
        &mut self,
        t_end: &T,
        valid: bool,
        position: &dyn Fn(usize) -> String,
    ) -> Result<(), SimulationError> {
        let reached_end = self.step.dt == self.step.remaining;
        if !valid {
            // (h, q) still hold U⁰: nothing to undo.
            if let Some(error) = self.check_state(reached_end.then_some(t_end), position) {
                return Err(error);
            }
        }
        std::mem::swap(&mut self.h, &mut self.h_next);
        std::mem::swap(&mut self.q, &mut self.q_next);
        let dt = &self.step.dt;
        if reached_end {
            self.time.clone_from(t_end);
        } else {
            self.time += dt;
        }
        self.steps += 1;
        self.last_dt.clone_from(dt);
        Ok(())
    }

    /// The first invalid particle of the new state (h_next, q_next), as a blow-up error;
    /// `end` is the time reached if it is the end time (else t + Δt, formed only for the
    /// message).
    fn check_state(
        &self,
        end: Option<&T>,
        position: &dyn Fn(usize) -> String,
    ) -> Option<SimulationError> {
        let real = self.real.clone();
        let h = &self.h_next[real.clone()];
        let q: Vec<&[T]> = self.q_next.iter().map(|q| &q[real.clone()]).collect();
        for (i, h) in h.iter().enumerate() {
            if self.checked.as_ref().is_some_and(|checked| !checked[i]) {
                continue;
            }
            // h + z ≤ 0 ⇔ h ≤ −z: a non-zero exact sum never rounds to 0.
            let reason = if !h.is_finite() || q.iter().any(|q| !q[i].is_finite()) {
                "not finite"
            } else if *h < self.zero {
                "negative depth"
            } else if !self.dry_states && *h <= self.negated_bottom[i] {
                "free surface H = h + z not positive"
            } else {
                continue;
            };
            let time = match end {
                Some(t) => t.clone(),
                None => self.time.clone() + &self.step.dt,
            };
            let q = match &q[..] {
                [q] => q[i].to_string(),
                _ => {
                    let parts: Vec<String> = q.iter().map(|q| q[i].to_string()).collect();
                    format!("({})", parts.join(", "))
                }
            };
            return Some(SimulationError::Blowup {
                step: self.steps + 1,
                time: time.to_string(),
                index: i,
                x: position(i),
                h: h.to_string(),
                q,
                reason,
            });
        }
        None
    }
}
