//! Time integration of a shallow-water model on the line or in the plane: CFL steps,
//! explicit Euler or SSP Runge–Kutta, blow-up detection and diagnostics.

use crate::{Integrator, ModelError, ShallowWater, SimulationError};
use rayon::prelude::*;
use wbsph_real::Real;
use wbsph_riemann::{desingularized_velocity, thin_layer_depth};
use wbsph_sph::{Components, Geometry, ParticleSet, Rates, SpatialOperator};

/// The geometry of an operator.
type GeometryOf<T, O> = <O as SpatialOperator<T>>::Geometry;
/// Values per axis in the geometry of an operator.
pub type VectorOf<T, O, E> = <GeometryOf<T, O> as Geometry>::Vector<E>;

/// Global diagnostics of the real particles, in a geometry `G`.
#[derive(Debug, Clone)]
pub struct Diagnostics<T: Real, G: Geometry> {
    /// Mass Σ_i ω_i h_i.
    pub mass: T,
    /// Momentum Σ_i ω_i q_i, per axis.
    pub momentum: G::Vector<T>,
    /// max_i |u_i| (the Euclidean norm in the plane).
    pub max_abs_velocity: T,
    /// max_i |H_i − H_i(0)|, H = h + Z, against the initial free surface.
    pub max_free_surface_deviation: T,
}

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

/// Time integration of a [`ShallowWater`] model, on the line or in the plane: h and q (per
/// axis) at every cloud index (ghosts set before each evaluation), explicit steps
/// Δt = CFL · δ / max λ (δ: the operator's
/// [`cfl_length`](wbsph_sph::SpatialOperator::cfl_length); λ: the fluxes' wave speeds on
/// V = (H, Hu), which include √(g H) so that a lake at rest still has a finite step).
///
/// A step that produces a non-finite value, a negative depth or H ≤ 0 (for operators that
/// refuse dry states) is undone and reported as [`SimulationError::Blowup`], naming the step,
/// the time and the particle.
#[derive(Debug, Clone)]
pub struct Simulation<T: Real, O: SpatialOperator<T>> {
    model: ShallowWater<T, O>,
    h: Vec<T>,
    /// One vector per axis.
    q: Vec<Vec<T>>,
    /// The state a step builds (all its stages), swapped with (h, q) when it is valid:
    /// the step neither copies U⁰ first nor restores it after a blow-up.
    h_next: Vec<T>,
    q_next: Vec<Vec<T>>,
    eval: O::Workspace,
    initial_free_surface: Vec<T>,
    time: T,
    steps: u64,
    last_dt: T,
    cfl: T,
    integrator: Integrator,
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
}

impl<T: Real, O: SpatialOperator<T>> Simulation<T, O> {
    /// Starts at t = 0 from depths `h` and discharges `q` (per axis; zero if `None`) at the
    /// real particles, with CFL number `cfl` ∈ (0, 1].
    pub fn new(
        model: ShallowWater<T, O>,
        h: Vec<T>,
        q: Option<VectorOf<T, O, Vec<T>>>,
        cfl: T,
        integrator: Integrator,
    ) -> Result<Self, ModelError> {
        if !(cfl.is_finite() && cfl > T::zero() && cfl <= T::one()) {
            return Err(ModelError::Cfl(cfl.to_string()));
        }
        let q: Vec<Vec<T>> = match q {
            Some(q) => q.as_slice().to_vec(),
            None => (0..<GeometryOf<T, O>>::DIM)
                .map(|_| vec![T::zero(); h.len()])
                .collect(),
        };
        model.validate_state(&h, VectorOf::<T, O, &[T]>::from_fn(|a| &q[a][..]))?;
        let cloud_len = model.operator().cloud().len();
        let real = model.operator().cloud().real();
        let spread = |real_values: &[T]| {
            let mut cloud = vec![T::zero(); cloud_len];
            for (k, i) in real.clone().enumerate() {
                cloud[i] = real_values[k].clone();
            }
            cloud
        };
        let mut h_cloud = spread(&h);
        let mut q_cloud: Vec<Vec<T>> = q.iter().map(|q| spread(q)).collect();
        model.fill_ghosts(&mut h_cloud, &mut q_cloud);
        let initial_free_surface = h
            .iter()
            .zip(model.bottom())
            .map(|(h, z)| h.clone() + z)
            .collect();
        let eval = model.operator().workspace();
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
        let negated_bottom = model.bottom().iter().map(|z| -z.clone()).collect();
        let (chunks, update_chunk) = if real.len() >= PARALLEL_UPDATE_FROM {
            let wanted = real.len().div_ceil(PARALLEL_UPDATE_CHUNK);
            let chunks = wanted.next_multiple_of(UPDATE_CHUNKS_MULTIPLE);
            (chunks, real.len().div_ceil(chunks))
        } else {
            (0, PARALLEL_UPDATE_CHUNK)
        };
        Ok(Self {
            dry_states: model.operator().dry_states(),
            chunk_updates: vec![T::zero(); chunks],
            update_chunk,
            stage_weights,
            negated_bottom,
            step: StepScratch {
                remaining: T::zero(),
                dt: T::zero(),
                update: T::zero(),
            },
            zero: T::zero(),
            h_next: h_cloud.clone(),
            q_next: q_cloud.clone(),
            h: h_cloud,
            q: q_cloud,
            eval,
            initial_free_surface,
            model,
            time: T::zero(),
            steps: 0,
            last_dt: T::zero(),
            cfl,
            integrator,
        })
    }

    /// Continues a run from a saved state: depths and discharges at the real particles,
    /// the time and step count reached, and the initial free surface the diagnostics compare
    /// with. With the same model, CFL and integrator, the run then proceeds exactly as the
    /// uninterrupted one would have: a step depends on nothing else.
    #[allow(clippy::too_many_arguments)]
    pub fn resume(
        model: ShallowWater<T, O>,
        h: Vec<T>,
        q: VectorOf<T, O, Vec<T>>,
        initial_free_surface: Vec<T>,
        time: T,
        steps: u64,
        cfl: T,
        integrator: Integrator,
    ) -> Result<Self, ModelError> {
        if initial_free_surface.len() != h.len() {
            return Err(ModelError::Length {
                field: "initial free surface",
                got: initial_free_surface.len(),
                expected: h.len(),
            });
        }
        if let Some((index, value)) = (initial_free_surface.iter().enumerate())
            .find(|(_, v)| !v.is_finite())
        {
            return Err(ModelError::InvalidValue {
                field: "initial free surface",
                index,
                x: model.position_text(index),
                value: value.to_string(),
                requirement: "must be finite",
            });
        }
        if !(time.is_finite() && time >= T::zero()) {
            return Err(ModelError::InvalidValue {
                field: "time",
                index: 0,
                x: String::new(),
                value: time.to_string(),
                requirement: "must be finite and not negative",
            });
        }
        let mut sim = Self::new(model, h, Some(q), cfl, integrator)?;
        sim.initial_free_surface = initial_free_surface;
        sim.time = time;
        sim.steps = steps;
        Ok(sim)
    }

    /// Continues this simulation from a saved state instead (see [`resume`](Self::resume)):
    /// the state is checked as a new one is.
    pub fn restore(
        &mut self,
        time: T,
        steps: u64,
        h: Vec<T>,
        q: VectorOf<T, O, Vec<T>>,
        initial_free_surface: Vec<T>,
    ) -> Result<(), ModelError> {
        let model = self.model.clone();
        let (cfl, integrator) = (self.cfl.clone(), self.integrator);
        *self = Self::resume(model, h, q, initial_free_surface, time, steps, cfl, integrator)?;
        Ok(())
    }

    /// H_i(0) = h_i(0) + Z_i, the reference of the free-surface deviation.
    pub fn initial_free_surface(&self) -> &[T] {
        &self.initial_free_surface
    }

    /// The model.
    pub fn model(&self) -> &ShallowWater<T, O> {
        &self.model
    }

    /// The operator.
    pub fn operator(&self) -> &O {
        self.model.operator()
    }

    /// Current time t.
    pub fn time(&self) -> &T {
        &self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The CFL number.
    pub fn cfl(&self) -> &T {
        &self.cfl
    }

    /// The time integrator.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// The last step's Δt (0 before the first step).
    pub fn last_dt(&self) -> &T {
        &self.last_dt
    }

    /// Depths h_i of the real particles.
    pub fn depth(&self) -> &[T] {
        &self.h[self.model.operator().cloud().real()]
    }

    /// Discharges q_i of the real particles, per axis.
    pub fn discharge(&self) -> VectorOf<T, O, &[T]> {
        let real = self.model.operator().cloud().real();
        VectorOf::<T, O, &[T]>::from_fn(|a| &self.q[a][real.clone()])
    }

    /// Velocities u_i = q_i/h_i of the real particles, per axis, desingularized below the
    /// thin-layer depth √ε ([`desingularized_velocity`]): 0 where dry, never a division by a
    /// vanishing depth.
    pub fn velocity(&self) -> VectorOf<T, O, Vec<T>> {
        let thin = thin_layer_depth::<T>();
        let h = self.depth();
        let q = self.discharge();
        VectorOf::<T, O, Vec<T>>::from_fn(|a| {
            (h.iter().zip(q.as_slice()[a]))
                .map(|(h, q)| desingularized_velocity(h, q, &thin))
                .collect()
        })
    }

    /// Mass, momentum, max |u| and the free-surface deviation now.
    pub fn diagnostics(&self) -> Diagnostics<T, GeometryOf<T, O>> {
        let volumes = self.model.volumes();
        let z = self.model.bottom();
        let thin = thin_layer_depth::<T>();
        let h = self.depth();
        let q = self.discharge();
        let q = q.as_slice();
        let mut mass = T::zero();
        let mut momentum = VectorOf::<T, O, T>::from_fn(|_| T::zero());
        let mut max_u = T::zero();
        let mut max_dev = T::zero();
        let mut u = VectorOf::<T, O, T>::from_fn(|_| T::zero());
        for i in 0..h.len() {
            mass += volumes[i].clone() * &h[i];
            for ((m, u), q) in (momentum.as_mut_slice().iter_mut())
                .zip(u.as_mut_slice())
                .zip(q)
            {
                *m += volumes[i].clone() * &q[i];
                *u = desingularized_velocity(&h[i], &q[i], &thin);
            }
            max_u = max_u.max(norm(u.as_slice()));
            let deviation = (h[i].clone() + &z[i] - &self.initial_free_surface[i]).abs();
            max_dev = max_dev.max(deviation);
        }
        Diagnostics {
            mass,
            momentum,
            max_abs_velocity: max_u,
            max_free_surface_deviation: max_dev,
        }
    }

    /// The operator's rates at the real particles in the current state, ghosts set from
    /// the boundary conditions first: dh/dt, then dq/dt per axis.
    pub fn rates(&mut self) -> (&[T], VectorOf<T, O, &[T]>) {
        self.model.fill_ghosts(&mut self.h, &mut self.q);
        let q = VectorOf::<T, O, &[T]>::from_fn(|a| &self.q[a][..]);
        self.model
            .operator()
            .evaluate(&self.h, q, self.model.cloud_bottom(), &mut self.eval);
        let real = self.model.operator().cloud().real();
        let eval = &self.eval;
        (
            &eval.dh()[real.clone()],
            VectorOf::<T, O, &[T]>::from_fn(|a| &eval.dq(a)[real.clone()]),
        )
    }

    /// max_i |dh_i/dt| and max_i |dq_i/dt| (the Euclidean norm in the plane) of the current
    /// state: the steady-state residual (for explicit Euler, max |q^{n+1} − q^n|/Δt of a
    /// step from here), 0 at a discrete steady state.
    pub fn residual(&mut self) -> (T, T) {
        let (dh, dq) = self.rates();
        let dq = dq.as_slice();
        let mut dh_max = T::zero();
        let mut dq_max = T::zero();
        let mut v = VectorOf::<T, O, T>::from_fn(|_| T::zero());
        for i in 0..dh.len() {
            dh_max = dh_max.max(dh[i].abs());
            for (v, dq) in v.as_mut_slice().iter_mut().zip(dq) {
                v.clone_from(&dq[i]);
            }
            dq_max = dq_max.max(norm(v.as_slice()));
        }
        (dh_max, dq_max)
    }

    /// One time step, shortened to land exactly on `t_end`. Returns Δt.
    ///
    /// Δt = CFL δ / λ with λ the largest wave speed of the operator (δ its
    /// [`cfl_length`](SpatialOperator::cfl_length)). On a dry-capable operator λ can be 0:
    /// still puddles in pits whose neighbours are dry, or no water at all. Any Δt then meets
    /// the CFL condition, and the step uses λ = √(g max_i h_i) (landing on `t_end` if every
    /// particle is dry). Any other scheme with no positive wave speed is an error.
    pub fn step(&mut self, t_end: &T) -> Result<T, SimulationError> {
        self.advance(t_end)?;
        Ok(self.last_dt.clone())
    }

    /// [`step`](Self::step) without returning Δt (which would be a copy, an allocation for
    /// MPFR types): [`last_dt`](Self::last_dt) has it.
    pub fn advance(&mut self, t_end: &T) -> Result<(), SimulationError> {
        if !(t_end.is_finite() && *t_end > self.time) {
            return Err(SimulationError::EndTime {
                end: t_end.to_string(),
                time: self.time.to_string(),
            });
        }
        let real = self.model.operator().cloud().real();
        let StepScratch {
            remaining,
            dt,
            update,
        } = &mut self.step;
        remaining.clone_from(t_end);
        *remaining -= &self.time;
        let stages = self.integrator.stages();
        let mut valid = true;
        for (stage, &(keep, ..)) in stages.iter().enumerate() {
            // Stage 0 evaluates U⁰ = (h, q), later stages the state being built.
            let (h, q) = if stage == 0 {
                (&mut self.h, &mut self.q)
            } else {
                (&mut self.h_next, &mut self.q_next)
            };
            self.model.fill_ghosts(h, q);
            let q = VectorOf::<T, O, &[T]>::from_fn(|a| &q[a][..]);
            self.model
                .operator()
                .evaluate(h, q, self.model.cloud_bottom(), &mut self.eval);
            if stage == 0 {
                let speed = self.eval.max_speed();
                // Δt = min(CFL δ / λ, t_end − t)
                if *speed > self.zero {
                    dt.clone_from(&self.cfl);
                    *dt *= self.model.operator().cfl_length();
                    *dt /= speed;
                } else if *speed == self.zero && self.dry_states {
                    // Still water in pits between dry particles (or no water at all): every
                    // reconstructed state is dry, no wave moves and the CFL condition bounds
                    // no step. Take the step a wave of the deepest particle, √(g max h),
                    // would allow, so that round-off in the rates is not multiplied by an
                    // arbitrary length of time; with no water anywhere, land on t_end.
                    let deepest = h[real.clone()].iter().fold(self.zero.clone(), |m, h| {
                        if *h > m {
                            h.clone()
                        } else {
                            m
                        }
                    });
                    let gravity_speed = (deepest * self.model.gravity()).sqrt();
                    if gravity_speed > self.zero {
                        dt.clone_from(&self.cfl);
                        *dt *= self.model.operator().cfl_length();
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
            }
            // U ← a U⁰ + b (U + Δt L(U)), a = keep/denominator, b = fresh/denominator,
            // with U = U⁰ at stage 0.
            let (a, b) = &self.stage_weights[stage];
            let last = stage + 1 == stages.len();
            let update_rule = StageUpdate {
                dt,
                weights: (a, b),
                keep: keep != 0,
                first: stage == 0,
                zero: &self.zero,
            };
            let parallel = real.len() >= PARALLEL_UPDATE_FROM && rayon::current_num_threads() > 1;
            let depth_check = Check::Depth {
                floor: (!self.dry_states).then_some(&self.negated_bottom[..]),
            };
            let fields = core::iter::once((&mut self.h_next, (&self.h, self.eval.dh()), depth_check))
                .chain(
                    (self.q_next.iter_mut().zip(&self.q).enumerate())
                        .map(|(a, (next, start))| (next, (start, self.eval.dq(a)), Check::Discharge)),
                );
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
        }
        let reached_end = *dt == *remaining;
        if !valid {
            // (h, q) still hold U⁰: nothing to undo.
            if let Some(error) = self.check_state(reached_end.then_some(t_end)) {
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
    fn check_state(&self, end: Option<&T>) -> Option<SimulationError> {
        let real = self.model.operator().cloud().real();
        let h = &self.h_next[real.clone()];
        let q: Vec<&[T]> = self.q_next.iter().map(|q| &q[real.clone()]).collect();
        for (i, h) in h.iter().enumerate() {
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
                x: self.model.position_text(i),
                h: h.to_string(),
                q,
                reason,
            });
        }
        None
    }

    /// Steps until `t_end`, calling `observer` after every step; an observer's `Err(reason)`
    /// stops the run with [`SimulationError::Stopped`].
    pub fn run_until(
        &mut self,
        t_end: &T,
        mut observer: impl FnMut(&Self) -> Result<(), String>,
    ) -> Result<(), SimulationError> {
        if !(t_end.is_finite() && *t_end > self.time) {
            return Err(SimulationError::EndTime {
                end: t_end.to_string(),
                time: self.time.to_string(),
            });
        }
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
