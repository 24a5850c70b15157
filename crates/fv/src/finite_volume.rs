use crate::workspace::{check_cloud, FvError, FvWorkspace};
use core::fmt::Debug;
use wbsph_real::Real;
use wbsph_riemann::{NumericalFlux, State};
use wbsph_sph::{Cloud, Line, SpatialOperator};

/// What one interface (left cell L, right cell R) adds: the update is
/// dh_L −= mass/Δx_L, dq_L −= momentum_left/Δx_L, dh_R += mass/Δx_R, dq_R += momentum_right/Δx_R.
#[derive(Debug, Clone)]
pub struct InterfaceTerms<T> {
    /// Mass flux through the interface.
    pub mass: T,
    /// Momentum flux seen by the left cell (source terms included).
    pub momentum_left: T,
    /// Momentum flux seen by the right cell (source terms included).
    pub momentum_right: T,
    /// The flux's wave speed, for the CFL condition.
    pub max_speed: T,
}

/// The interface rule of a first-order well-balanced finite-volume scheme.
pub trait InterfaceRule: Copy + Debug + Default + Send + Sync {
    /// Short name (`hr`, `hu`).
    const NAME: &'static str;

    /// Whether the rule takes dry cells (with a positivity preserving flux): see
    /// [`SpatialOperator::dry_states`]. Default `false`.
    const DRY_STATES: bool = false;

    /// The per-cell state the flux sees (depth or free surface, and velocity); `thin` is the
    /// thin-layer depth of [`wbsph_riemann::desingularized_velocity`].
    fn cell_state<T: Real>(h: &T, q: &T, z: &T, thin: &T) -> State<T>;

    /// The terms of the interface between cells `l` and `l + 1`.
    #[allow(clippy::too_many_arguments)]
    fn interface<T: Real, F: NumericalFlux>(
        flux: &F,
        g: &T,
        h: &[T],
        z: &[T],
        states: &[State<T>],
        l: usize,
        r: usize,
    ) -> InterfaceTerms<T>;
}

/// A first-order finite-volume scheme on the cells of a cloud (real particles = cell centres,
/// volumes = widths, at least one ghost cell per side), with the flux `F` and the interface
/// rule `S`: see [`HydrostaticReconstruction`](crate::HydrostaticReconstruction) and
/// [`HydrostaticUpwind`](crate::HydrostaticUpwind).
#[derive(Debug, Clone)]
pub struct FiniteVolume<T, F, S> {
    cloud: Cloud<T>,
    flux: F,
    gravity: T,
    cfl_length: T,
    /// The thin-layer depth √ε of the type.
    thin: T,
    rule: S,
}

impl<T: Real, F: NumericalFlux, S: InterfaceRule> FiniteVolume<T, F, S> {
    /// On `cloud` with the flux `flux` and gravity `gravity`.
    pub fn new(cloud: Cloud<T>, flux: F, gravity: T) -> Result<Self, FvError> {
        let cfl_length = check_cloud(&cloud, &gravity)?;
        Ok(Self {
            cloud,
            flux,
            gravity,
            cfl_length,
            thin: wbsph_riemann::thin_layer_depth(),
            rule: S::default(),
        })
    }
}

impl<T: Real, F: NumericalFlux, S: InterfaceRule> SpatialOperator<T> for FiniteVolume<T, F, S> {
    type Geometry = Line;
    type Workspace = FvWorkspace<T>;

    fn name(&self) -> &'static str {
        let _ = self.rule;
        S::NAME
    }
    fn cloud(&self) -> &Cloud<T> {
        &self.cloud
    }
    fn gravity(&self) -> &T {
        &self.gravity
    }
    fn cfl_length(&self) -> &T {
        &self.cfl_length
    }
    fn dry_states(&self) -> bool {
        S::DRY_STATES && self.flux.positivity_preserving()
    }
    fn dry_capable(&self) -> bool {
        S::DRY_STATES
    }
    fn workspace(&self) -> FvWorkspace<T> {
        FvWorkspace::new(self.cloud.len())
    }

    fn evaluate<'a>(&self, h: &'a [T], [q]: [&'a [T]; 1], z: &'a [T], ws: &mut FvWorkspace<T>) {
        ws.reset();
        for (i, state) in ws.states.iter_mut().enumerate() {
            *state = S::cell_state(&h[i], &q[i], &z[i], &self.thin);
        }
        let real = self.cloud.real();
        let width = self.cloud.volumes();
        for l in real.start - 1..real.end {
            let r = l + 1;
            let terms = S::interface(&self.flux, &self.gravity, h, z, &ws.states, l, r);
            if terms.max_speed > ws.max_speed {
                ws.max_speed = terms.max_speed.clone();
            }
            if real.contains(&l) {
                ws.dh[l] -= terms.mass.clone() / &width[l];
                ws.dq[l] -= terms.momentum_left / &width[l];
            }
            if real.contains(&r) {
                ws.dh[r] += terms.mass / &width[r];
                ws.dq[r] += terms.momentum_right / &width[r];
            }
        }
    }
}
