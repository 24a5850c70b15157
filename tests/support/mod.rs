//! Shared by the beyond-the-paper tests: build a model on any of the three particle schemes
//! and run it, measuring what the targets of the issue name.
#![allow(dead_code)]

use wbsph::prelude::*;
use wbsph::sph::{
    FwbParameters, Line, Rates, SpatialOperator, SphFwb, SphHu, VolumeKind, WeightKind,
};
use wbsph::swe::{ModelError, PaperCase, SimulationError};

/// The particle schemes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// The paper's (7)-(9).
    Paper,
    /// sph-hu.
    Hu,
    /// sph-fwb.
    Fwb,
}

pub const SCHEMES: [Scheme; 3] = [Scheme::Paper, Scheme::Hu, Scheme::Fwb];

/// What to do with a built model, whatever its operator type.
pub trait Job<T: Real> {
    type Output;
    fn run<O: SpatialOperator<T, Geometry = Line>>(self, model: ShallowWater<T, O>)
        -> Self::Output;
}

/// Builds `spec` with `bottom` on `scheme` (cubic spline, flux `flux`) and hands it to `job`.
pub fn with_model<T: Real, F: NumericalFlux, J: Job<T>>(
    scheme: Scheme,
    spec: &ModelSpec<T>,
    bottom: Vec<T>,
    flux: F,
    job: J,
) -> Result<J::Output, ModelError> {
    let k = &CubicSpline;
    Ok(match scheme {
        Scheme::Paper => job.run(spec.build_pairwise(bottom, k, |c, p, g| {
            Ok(PairOperator::with_pairs(c, p, Sph::new(flux), g)?)
        })?),
        Scheme::Hu => job.run(spec.build_pairwise(bottom, k, |c, p, g| {
            Ok(PairOperator::with_pairs(c, p, SphHu::new(flux), g)?)
        })?),
        Scheme::Fwb => job.run(spec.build_pairwise(bottom, k, |c, p, g| {
            let scheme = SphFwb::with(flux, FwbParameters::default());
            Ok(PairOperator::with_pairs(c, p, scheme, g)?)
        })?),
    })
}

/// The state and diagnostics at the end of a run, or where it stopped.
#[derive(Debug, Clone)]
pub struct Run<T> {
    pub x: Vec<T>,
    pub z: Vec<T>,
    pub h: Vec<T>,
    pub q: Vec<T>,
    pub h0: Vec<T>,
    pub q0: Vec<T>,
    pub mass0: T,
    pub mass: T,
    pub momentum0: T,
    pub momentum: T,
    pub max_u: T,
    pub steps: u64,
    /// The error that stopped the run, if any.
    pub failure: Option<SimulationError>,
    /// max_i |dq_i/dt| of one evaluation at the final state.
    pub residual: T,
}

impl<T: Real> Run<T> {
    /// max_i |H_i − H_i(0)|.
    pub fn max_surface_change(&self) -> T {
        (0..self.h.len())
            .map(|i| (self.h[i].clone() - &self.h0[i]).abs())
            .fold(T::zero(), T::max)
    }

    /// max_i |q_i − q_i(0)|.
    pub fn max_discharge_change(&self) -> T {
        (0..self.q.len())
            .map(|i| (self.q[i].clone() - &self.q0[i]).abs())
            .fold(T::zero(), T::max)
    }

    /// |mass − mass(0)| / mass(0).
    pub fn relative_mass_change(&self) -> T {
        (self.mass.clone() - &self.mass0).abs() / &self.mass0
    }
}

/// Runs to `t_end` from (h, q) with CFL 0.5, explicit Euler (the paper's settings).
pub struct RunTo<T> {
    pub h: Vec<T>,
    pub q: Vec<T>,
    pub t_end: T,
}

impl<T: Real> Job<T> for RunTo<T> {
    type Output = Run<T>;
    fn run<O: SpatialOperator<T, Geometry = Line>>(self, model: ShallowWater<T, O>) -> Run<T> {
        let x = model.positions().to_vec();
        let z = model.bottom().to_vec();
        let (h0, q0) = (self.h.clone(), self.q.clone());
        let mut sim = Simulation::new(
            model,
            self.h,
            Some([self.q]),
            T::from_ratio(1, 2),
            Integrator::Euler,
        )
        .expect("a valid initial state");
        let d0 = sim.diagnostics();
        let failure = sim.run_until(&self.t_end, |_| Ok(())).err();
        let d = sim.diagnostics();
        let residual = sim.residual().1;
        Run {
            x,
            z,
            h: sim.depth().to_vec(),
            q: sim.discharge()[0].to_vec(),
            h0,
            q0,
            mass0: d0.mass,
            mass: d.mass,
            momentum0: d0.momentum[0].clone(),
            momentum: d.momentum[0].clone(),
            max_u: d.max_abs_velocity,
            steps: sim.steps(),
            failure,
            residual,
        }
    }
}

/// A paper case with `n` particles, optionally jittered by F = 3/10 with `seed`, ℓ/Δx =
/// `ratio`, with `weights`: its spec, bottom and initial state.
pub fn case_setup<T: Real>(
    case: PaperCase,
    n: usize,
    jitter: Option<(u64, VolumeKind)>,
    ratio: T,
    weights: WeightKind,
) -> (ModelSpec<T>, Vec<T>, Vec<T>, Vec<T>) {
    let mut spec = case
        .spec::<T>(n)
        .with_smoothing_ratio(ratio)
        .with_weights(weights);
    if let Some((seed, volumes)) = jitter {
        spec = spec.with_jitter(T::from_ratio(3, 10), seed, volumes);
    }
    let bottom = spec.bottom_at_particles(&case.topography()).unwrap();
    let x = spec.particles().unwrap();
    let (h, q) = case.initial_state(x.positions(), &bottom);
    (spec, bottom, h, q)
}

/// Runs a paper case to its end time on `scheme` with HLL.
pub fn run_case<T: Real>(
    case: PaperCase,
    scheme: Scheme,
    n: usize,
    jitter: Option<(u64, VolumeKind)>,
    ratio: T,
    weights: WeightKind,
) -> Run<T> {
    let (spec, bottom, h, q) = case_setup(case, n, jitter, ratio, weights);
    with_model(
        scheme,
        &spec,
        bottom,
        HllDavis,
        RunTo {
            h,
            q,
            t_end: case.end_time(),
        },
    )
    .unwrap()
}

/// √(Σ_i (q_i − q_exact)²): Table 1's discharge L2 error (NOTES.md).
pub fn discharge_l2<T: Real>(run: &Run<T>, exact_q: &T) -> T {
    run.q
        .iter()
        .fold(T::zero(), |s, q| s + (q.clone() - exact_q).square())
        .sqrt()
}

/// The operator's rates (dh/dt, dq/dt) at the real particles for the real state (h, q),
/// ghosts filled from the model's boundary conditions.
pub fn rates<T: Real, O: SpatialOperator<T, Geometry = Line>>(
    model: &ShallowWater<T, O>,
    h: &[T],
    q: &[T],
) -> (Vec<T>, Vec<T>) {
    let cloud = model.operator().cloud();
    let real = cloud.real();
    let mut hc = vec![T::zero(); cloud.len()];
    let mut qc = vec![T::zero(); cloud.len()];
    for (k, i) in real.clone().enumerate() {
        hc[i] = h[k].clone();
        qc[i] = q[k].clone();
    }
    model.fill_ghosts(&T::zero(), &mut hc, core::slice::from_mut(&mut qc));
    let mut ws = model.operator().workspace();
    model
        .operator()
        .evaluate(&hc, [&qc], model.cloud_bottom(), &mut ws);
    (ws.dh()[real.clone()].to_vec(), ws.dq(0)[real].to_vec())
}
