//! Time integration of a shallow-water model on the line or in the plane: CFL steps,
//! explicit Euler or SSP Runge–Kutta, blow-up detection and diagnostics. The stepping itself
//! ([`Stepping`]) is written once per float type; a simulation adds its model: the ghosts
//! and the operator's evaluation.

use crate::stepping::Stepping;
use crate::{Integrator, ModelError, ShallowWater, SimulationError};
use wbsph_real::Real;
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
    eval: O::Workspace,
    /// State, time, step count and what a step needs besides the operator.
    pub(crate) core: Stepping<T>,
    /// A side is forced by a time series: each stage forms its time.
    forced: bool,
}

impl<T: Real, O: SpatialOperator<T>> Simulation<T, O> {
    /// Starts at t = 0 from depths `h` and discharges `q` (per axis; zero if `None`) at the
    /// real particles, with CFL number `cfl` ∈ (0, 1].
    // Called, not inlined: run once, it was compiled twice per operator (here and in
    // `resume`), which the build after a change in the library pays for.
    #[inline(never)]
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
        let cloud = model.operator().cloud();
        let mut core = Stepping::new(
            (h, q),
            (cloud.len(), cloud.real()),
            model.bottom(),
            model.operator().dry_states(),
            cfl,
            integrator,
        );
        // The state being built starts as a copy of U⁰, ghosts included.
        model.fill_ghosts(&core.time, &mut core.h, &mut core.q);
        core.h_next.clone_from(&core.h);
        core.q_next.clone_from(&core.q);
        let eval = model.operator().workspace();
        let forced = model.is_forced();
        Ok(Self {
            model,
            eval,
            core,
            forced,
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
        check_resumed(&initial_free_surface, h.len(), &time, &|i| {
            model.position_text(i)
        })?;
        let mut sim = Self::new(model, h, Some(q), cfl, integrator)?;
        sim.core.initial_free_surface = initial_free_surface;
        sim.core.time = time;
        sim.core.steps = steps;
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
        let (cfl, integrator) = (self.core.cfl.clone(), self.core.integrator);
        *self = Self::resume(
            model,
            h,
            q,
            initial_free_surface,
            time,
            steps,
            cfl,
            integrator,
        )?;
        Ok(())
    }

    /// H_i(0) = h_i(0) + Z_i, the reference of the free-surface deviation.
    pub fn initial_free_surface(&self) -> &[T] {
        &self.core.initial_free_surface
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
        &self.core.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.core.steps
    }

    /// The CFL number.
    pub fn cfl(&self) -> &T {
        &self.core.cfl
    }

    /// The time integrator.
    pub fn integrator(&self) -> Integrator {
        self.core.integrator
    }

    /// The last step's Δt (0 before the first step).
    pub fn last_dt(&self) -> &T {
        &self.core.last_dt
    }

    /// Depths h_i of the real particles.
    pub fn depth(&self) -> &[T] {
        self.core.depth()
    }

    /// Discharges q_i of the real particles, per axis.
    pub fn discharge(&self) -> VectorOf<T, O, &[T]> {
        VectorOf::<T, O, &[T]>::from_fn(|a| self.core.discharge(a))
    }

    /// Velocities u_i = q_i/h_i of the real particles, per axis, desingularized below the
    /// thin-layer depth √ε ([`desingularized_velocity`](wbsph_riemann::desingularized_velocity)):
    /// 0 where dry, never a division by a vanishing depth.
    pub fn velocity(&self) -> VectorOf<T, O, Vec<T>> {
        VectorOf::<T, O, Vec<T>>::from_fn(|a| self.core.velocity(a))
    }

    /// Mass, momentum, max |u| and the free-surface deviation now.
    pub fn diagnostics(&self) -> Diagnostics<T, GeometryOf<T, O>> {
        let mut momentum = VectorOf::<T, O, T>::from_fn(|_| T::zero());
        let (mass, max_abs_velocity, max_free_surface_deviation) = (self.core).diagnostics(
            self.model.volumes(),
            self.model.bottom(),
            momentum.as_mut_slice(),
        );
        Diagnostics {
            mass,
            momentum,
            max_abs_velocity,
            max_free_surface_deviation,
        }
    }

    /// The operator's rates at the real particles in the current state, ghosts set from
    /// the boundary conditions first: dh/dt, then dq/dt per axis.
    pub fn rates(&mut self) -> (&[T], VectorOf<T, O, &[T]>) {
        let (time, h, q) = self.core.stage_state_at(0, true);
        self.model.fill_ghosts(time, h, q);
        let q = VectorOf::<T, O, &[T]>::from_fn(|a| &q[a][..]);
        self.model
            .operator()
            .evaluate(h, q, self.model.cloud_bottom(), &mut self.eval);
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
        Stepping::residual_of(dh, dq.as_slice())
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
        Ok(self.core.last_dt.clone())
    }

    /// [`step`](Self::step) without returning Δt (which would be a copy, an allocation for
    /// MPFR types): [`last_dt`](Self::last_dt) has it.
    pub fn advance(&mut self, t_end: &T) -> Result<(), SimulationError> {
        self.advance_with(t_end, &mut Alone)
    }

    /// [`advance`](Self::advance) with the hooks of a run shared with other processes.
    #[inline(always)]
    pub(crate) fn advance_with(
        &mut self,
        t_end: &T,
        hooks: &mut impl StepHooks<T>,
    ) -> Result<(), SimulationError> {
        let stages = self.core.begin(t_end)?;
        let mut valid = true;
        for stage in 0..stages {
            let (time, h, q) = self.core.stage_state_at(stage, self.forced);
            self.model.fill_ghosts(time, h, q);
            let q = VectorOf::<T, O, &[T]>::from_fn(|a| &q[a][..]);
            let operator = self.model.operator();
            operator.evaluate(h, q, self.model.cloud_bottom(), &mut self.eval);
            if stage == 0 {
                let own = self.eval.max_speed();
                let all = hooks.fastest(own);
                let g = self.model.gravity();
                let speed = all.as_ref().unwrap_or(own);
                (self.core).choose_dt(speed, operator.cfl_length(), g, |deepest| {
                    hooks.deepest(deepest)
                })?;
            }
            let eval = &self.eval;
            let dq = VectorOf::<T, O, &[T]>::from_fn(|a| eval.dq(a));
            valid &= self.core.update(stage, eval.dh(), dq.as_slice());
            hooks.stage_done(&mut self.core.h_next, &mut self.core.q_next);
        }
        let model = &self.model;
        let end = self.core.end(t_end, valid, &|i| model.position_text(i));
        hooks.settle(end)
    }

    /// Steps until `t_end`, calling `observer` after every step; an observer's `Err(reason)`
    /// stops the run with [`SimulationError::Stopped`].
    pub fn run_until(
        &mut self,
        t_end: &T,
        mut observer: impl FnMut(&Self) -> Result<(), String>,
    ) -> Result<(), SimulationError> {
        if !(t_end.is_finite() && *t_end > self.core.time) {
            return Err(SimulationError::EndTime {
                end: t_end.to_string(),
                time: self.core.time.to_string(),
            });
        }
        while self.core.time < *t_end {
            self.advance(t_end)?;
            observer(self).map_err(|reason| SimulationError::Stopped {
                time: self.core.time.to_string(),
                reason,
            })?;
        }
        Ok(())
    }
}

/// What a step asks of the processes a run is shared with (nothing, when it is not:
/// [`Alone`]): the fastest wave and the deepest particle over all of them, the halo's
/// states after each stage, and one outcome for all.
pub(crate) trait StepHooks<T: Real> {
    /// The largest wave speed over every process, from this one's (`None`: this one's; no
    /// copy, which would allocate for MPFR types).
    fn fastest(&mut self, speed: &T) -> Option<T>;
    /// The largest depth over every process, from this one's.
    fn deepest(&mut self, deepest: T) -> T;
    /// After a stage's update of the real particles' `h` and `q`.
    fn stage_done(&mut self, h: &mut [T], q: &mut [Vec<T>]);
    /// The step's outcome over every process, from this one's.
    fn settle(&mut self, outcome: Result<(), SimulationError>) -> Result<(), SimulationError>;
}

/// A run on one process: every hook is the identity.
pub(crate) struct Alone;

impl<T: Real> StepHooks<T> for Alone {
    #[inline(always)]
    fn fastest(&mut self, _speed: &T) -> Option<T> {
        None
    }
    #[inline(always)]
    fn deepest(&mut self, deepest: T) -> T {
        deepest
    }
    #[inline(always)]
    fn stage_done(&mut self, _h: &mut [T], _q: &mut [Vec<T>]) {}
    #[inline(always)]
    fn settle(&mut self, outcome: Result<(), SimulationError>) -> Result<(), SimulationError> {
        outcome
    }
}

/// The checks [`Simulation::resume`] adds to [`Simulation::new`]'s, once per float type: the
/// initial free surface has `len` finite values, the time is finite and not negative.
fn check_resumed<T: Real>(
    initial_free_surface: &[T],
    len: usize,
    time: &T,
    position: &dyn Fn(usize) -> String,
) -> Result<(), ModelError> {
    if initial_free_surface.len() != len {
        return Err(ModelError::Length {
            field: "initial free surface",
            got: initial_free_surface.len(),
            expected: len,
        });
    }
    if let Some((index, value)) =
        (initial_free_surface.iter().enumerate()).find(|(_, v)| !v.is_finite())
    {
        return Err(ModelError::InvalidValue {
            field: "initial free surface",
            index,
            x: position(index),
            value: value.to_string(),
            requirement: "must be finite",
        });
    }
    if !(time.is_finite() && *time >= T::zero()) {
        return Err(ModelError::InvalidValue {
            field: "time",
            index: 0,
            x: String::new(),
            value: time.to_string(),
            requirement: "must be finite and not negative",
        });
    }
    Ok(())
}
