//! A running simulation as the tool's driver and outputs see it, whatever its geometry,
//! scheme and flux: one object behind a vtable, so that the driver, the outputs and the
//! summaries are compiled once per float type rather than once per operator.

use nalgebra::Vector2;
use wbsph::real::Real;
use wbsph::sph::{Components, Geometry, ParticleSet, SpatialOperator};
use wbsph::swe::{Simulation, SimulationError};

/// The positions of the real particles.
#[derive(Debug, Clone, Copy)]
pub enum Points<'a, T: Real> {
    /// x on the line.
    Line(&'a [T]),
    /// (x, y) in the plane.
    Plane(&'a [Vector2<T>]),
}

/// What the tool reads of the real particles' state.
#[derive(Debug, Clone)]
pub struct StateView<'a, T: Real> {
    /// Positions.
    pub points: Points<'a, T>,
    /// Volumes ω_i.
    pub volumes: &'a [T],
    /// Bottom Z_i.
    pub bottom: &'a [T],
    /// Depths h_i.
    pub depth: &'a [T],
    /// Discharges q_i, one slice per axis.
    pub discharge: Vec<&'a [T]>,
    /// H_i(0).
    pub initial_free_surface: &'a [T],
    /// ℓ_i of a graded cloud's real particles.
    pub smoothing_lengths: Option<&'a [T]>,
}

/// Mass, momentum (per axis), max |u| and max |H − H(0)|.
#[derive(Debug, Clone)]
pub struct Diagnostics<T> {
    /// Σ ω_i h_i.
    pub mass: T,
    /// Σ ω_i q_i, per axis.
    pub momentum: Vec<T>,
    /// max_i |u_i| (the Euclidean norm in the plane).
    pub max_abs_velocity: T,
    /// max_i |H_i − H_i(0)|.
    pub max_free_surface_deviation: T,
}

/// A simulation the driver can step and read: [`Simulation`] of any operator.
pub trait Stepper<T: Real>: Send {
    /// One step towards `t_end` (shortened to land on it).
    fn advance(&mut self, t_end: &T) -> Result<(), SimulationError>;
    /// The time reached.
    fn time(&self) -> &T;
    /// Steps taken.
    fn steps(&self) -> u64;
    /// The last Δt.
    fn last_dt(&self) -> &T;
    /// The real particles' state.
    fn state(&self) -> StateView<'_, T>;
    /// Velocities, one vector per axis (desingularized below √ε).
    fn velocity(&self) -> Vec<Vec<T>>;
    /// Mass, momentum, max |u|, max |H − H(0)|.
    fn diagnostics(&self) -> Diagnostics<T>;
    /// max |dh/dt| and max |dq/dt| of the current state.
    fn residual(&mut self) -> (T, T);
    /// The scheme's name.
    fn scheme(&self) -> &'static str;
    /// Whether the scheme runs with dry particles (h = 0) now.
    fn dry_states(&self) -> bool;
    /// Real particles, and ghosts.
    fn counts(&self) -> (usize, usize);
    /// Every process's halo traffic, if the run is shared (every process calls it at once).
    fn halo_traffic(&mut self) -> Option<Vec<wbsph::swe::distributed::HaloTraffic>> {
        None
    }
    /// Brings the whole state up to date before it is read, if the run is shared (every
    /// process calls it at once).
    fn gather(&mut self) {}
    /// Whether any process says `stop` (every process calls it at once).
    fn any(&mut self, stop: bool) -> bool {
        stop
    }
}

/// The positions of a geometry's points as [`Points`].
pub trait AsPoints<T: Real>: Sized {
    /// The slice as points.
    fn points(points: &[Self]) -> Points<'_, T>;
}

impl<T: Real> AsPoints<T> for T {
    fn points(points: &[T]) -> Points<'_, T> {
        Points::Line(points)
    }
}

impl<T: Real> AsPoints<T> for Vector2<T> {
    fn points(points: &[Vector2<T>]) -> Points<'_, T> {
        Points::Plane(points)
    }
}

/// A position type of an operator.
type PointOf<T, O> =
    <<<O as SpatialOperator<T>>::Geometry as Geometry>::Cloud<T> as ParticleSet<T>>::Point;

impl<T: Real, O: SpatialOperator<T> + 'static> Stepper<T> for Simulation<T, O>
where
    PointOf<T, O>: AsPoints<T>,
{
    fn advance(&mut self, t_end: &T) -> Result<(), SimulationError> {
        Simulation::advance(self, t_end)
    }
    fn time(&self) -> &T {
        Simulation::time(self)
    }
    fn steps(&self) -> u64 {
        Simulation::steps(self)
    }
    fn last_dt(&self) -> &T {
        Simulation::last_dt(self)
    }
    fn state(&self) -> StateView<'_, T> {
        let model = self.model();
        StateView {
            points: AsPoints::points(model.positions()),
            volumes: model.volumes(),
            bottom: model.bottom(),
            depth: self.depth(),
            discharge: self.discharge().as_slice().to_vec(),
            initial_free_surface: self.initial_free_surface(),
            smoothing_lengths: (self.operator().cloud().smoothing_lengths())
                .map(|l| &l[self.operator().cloud().real()]),
        }
    }
    fn velocity(&self) -> Vec<Vec<T>> {
        Simulation::velocity(self).as_slice().to_vec()
    }
    fn diagnostics(&self) -> Diagnostics<T> {
        let d = Simulation::diagnostics(self);
        Diagnostics {
            mass: d.mass,
            momentum: d.momentum.as_slice().to_vec(),
            max_abs_velocity: d.max_abs_velocity,
            max_free_surface_deviation: d.max_free_surface_deviation,
        }
    }
    fn residual(&mut self) -> (T, T) {
        Simulation::residual(self)
    }
    fn scheme(&self) -> &'static str {
        self.operator().name()
    }
    fn dry_states(&self) -> bool {
        self.operator().dry_states()
    }
    fn counts(&self) -> (usize, usize) {
        let n = self.depth().len();
        (n, self.operator().cloud().len() - n)
    }
}

/// The whole simulation of a shared run, whose state is read: gathered since the last step
/// (the driver calls [`Stepper::gather`] first).
fn gathered<T: Real, S, C>(
    parted: &wbsph::swe::distributed::PartedSimulation<T, S, C>,
) -> &Simulation<T, wbsph::sph::PairOperator<T, wbsph::sph::plane::Plane, S>>
where
    S: wbsph::sph::PairScheme<T, wbsph::sph::plane::Plane>,
    C: wbsph::swe::distributed::Communicator,
{
    debug_assert!(!parted.is_stale(), "gathered before it is read");
    parted.whole()
}

impl<T: Real, S, C> Stepper<T> for wbsph::swe::distributed::PartedSimulation<T, S, C>
where
    S: wbsph::sph::PairScheme<T, wbsph::sph::plane::Plane> + 'static,
    C: wbsph::swe::distributed::Communicator,
{
    fn advance(&mut self, t_end: &T) -> Result<(), SimulationError> {
        wbsph::swe::distributed::PartedSimulation::advance(self, t_end)
    }
    fn time(&self) -> &T {
        self.whole().time()
    }
    fn steps(&self) -> u64 {
        self.whole().steps()
    }
    fn last_dt(&self) -> &T {
        self.whole().last_dt()
    }
    fn state(&self) -> StateView<'_, T> {
        Stepper::state(gathered(self))
    }
    fn velocity(&self) -> Vec<Vec<T>> {
        Stepper::velocity(gathered(self))
    }
    fn diagnostics(&self) -> Diagnostics<T> {
        Stepper::diagnostics(gathered(self))
    }
    fn residual(&mut self) -> (T, T) {
        self.whole_residual()
    }
    fn scheme(&self) -> &'static str {
        self.whole().operator().name()
    }
    fn dry_states(&self) -> bool {
        self.whole().operator().dry_states()
    }
    fn counts(&self) -> (usize, usize) {
        Stepper::counts(self.whole())
    }
    fn halo_traffic(&mut self) -> Option<Vec<wbsph::swe::distributed::HaloTraffic>> {
        Some(self.all_traffic())
    }
    fn gather(&mut self) {
        wbsph::swe::distributed::PartedSimulation::gather(self)
    }
    fn any(&mut self, stop: bool) -> bool {
        wbsph::swe::distributed::PartedSimulation::any(self, stop)
    }
}
