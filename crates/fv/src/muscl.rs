//! `hr2`: the hydrostatic reconstruction of Audusse et al. (2004) at second order in space,
//! with MUSCL (minmod) reconstructions of h, H = h + Z and u in each cell.

use crate::workspace::{check_cloud, FvError};
use wbsph_real::Real;
use wbsph_riemann::{desingularized_velocity, thin_layer_depth, NumericalFlux};
use wbsph_sph::{hydrostatic_pair, minmod, Cloud, Line, Rates, SpatialOperator};

/// The second-order hydrostatic reconstruction, `hr2` (Audusse, Bouchut, Bristeau, Klein &
/// Perthame, SIAM J. Sci. Comput. 25, 2004, §3.2), on the flux `F`.
///
/// **Reconstruction.** In each cell i, with the minmod slope of v over the neighbouring
/// centres,
///
/// σ_v = minmod((v_{i+1} − v_i)/(x_{i+1} − x_i), (v_i − v_{i−1})/(x_i − x_{i−1})),
///
/// the face values are v_{i−½+} = v_i − σ_v Δx_i/2 and v_{i+½−} = v_i + σ_v Δx_i/2 for
/// v = h, H = h + Z and u (u desingularized below √ε), and Z_{i±½∓} = H_{i±½∓} − h_{i±½∓}.
/// The outermost cells of the cloud (ghosts, two per side) keep a zero slope; the ghost next
/// to each boundary has a full stencil, so at a wall its face state is the mirror image of
/// the real cell's and the wall lets no mass through.
///
/// **Interfaces.** At i+½ the first-order reconstruction [`hydrostatic_pair`] runs on the
/// face states (h, u, Z)_{i+½−} and (h, u, Z)_{i+½+}: flux F* and the pressure terms
/// g/2 (h_{i+½∓}² − h*²). Each cell adds the centred source of the bottom inside it,
///
/// Δx_i dq_i/dt ∋ −g/2 (h_{i−½+} + h_{i+½−}) (Z_{i+½−} − Z_{i−½+}).
///
/// **Properties.**
/// - *Lake at rest* (u = 0, H constant where wet, h = 0 where dry): σ_H = 0 in wet cells,
///   every flux is (0, g h*²/2), and in each cell the pressure terms,
///   g/2 (h_{i+½−}² − h_{i−½+}²), cancel the centred source exactly in exact arithmetic. A
///   dry cell has σ_h = 0 (minmod of slopes of opposite signs or zero) and h± = 0; a
///   dry cell next to the shore reconstructs its bottom at or above the water level (minmod
///   takes at most the full difference to the wet neighbour over the centre distance, and
///   half a cell of it), so nothing flows onto emerged land.
/// - *Positivity*: minmod keeps h± ≥ 0 and h_i = (h_{i−½+} + h_{i+½−})/2. A positivity
///   preserving flux drains at most λ h* ≤ λ h± through each face, so an Euler step keeps
///   h ≥ 0 for Δt λ ≤ ½ Δx, the condition of the first-order scheme: CFL ≤ ½ as for `hr`
///   (and SSP Runge–Kutta steps, convex combinations of Euler steps, too).
/// - *Mass* is conserved: each interface gives to one cell what it takes from the other.
///
/// Second order needs a second-order time integrator as well (`Integrator::SspRk2`); with
/// explicit Euler the scheme is second order in space only.
#[derive(Debug, Clone)]
pub struct HydrostaticReconstruction2<T, F> {
    cloud: Cloud<T>,
    flux: F,
    gravity: T,
    half_gravity: T,
    cfl_length: T,
    thin: T,
}

impl<T: Real, F: NumericalFlux> HydrostaticReconstruction2<T, F> {
    /// On `cloud` (cell centres, widths as volumes, at least two ghost cells per side: the
    /// slope of the ghost next to a boundary needs its outer neighbour, so that a wall sees
    /// mirror-image face states and lets no mass through) with the flux `flux` and gravity
    /// `gravity`. `wbsph_swe::ModelSpec::build_operator` with a support of 2 (cells) gives
    /// two ghosts.
    pub fn new(cloud: Cloud<T>, flux: F, gravity: T) -> Result<Self, FvError> {
        let cfl_length = check_cloud(&cloud, &gravity)?;
        let real = cloud.real();
        let (left, right) = (real.start, cloud.len() - real.end);
        if left < 2 || right < 2 {
            return Err(FvError::TooFewGhosts {
                scheme: "hr2",
                needed: 2,
                left,
                right,
            });
        }
        let half_gravity = gravity.clone() / T::from_int(2);
        Ok(Self {
            cloud,
            flux,
            gravity,
            half_gravity,
            cfl_length,
            thin: thin_layer_depth(),
        })
    }
}

/// Face values of one cell: (h, u, Z) at its left face (i−½+) and right face (i+½−).
#[derive(Debug, Clone)]
struct Faces<T> {
    left: (T, T, T),
    right: (T, T, T),
}

/// Scratch and results of an `hr2` evaluation.
#[derive(Debug, Clone)]
pub struct MusclWorkspace<T> {
    velocity: Vec<T>,
    surface: Vec<T>,
    faces: Vec<Faces<T>>,
    dh: Vec<T>,
    dq: Vec<T>,
    max_speed: T,
}

impl<T: Real> Rates<T> for MusclWorkspace<T> {
    fn dh(&self) -> &[T] {
        &self.dh
    }
    fn dq(&self, _axis: usize) -> &[T] {
        &self.dq
    }
    fn max_speed(&self) -> &T {
        &self.max_speed
    }
}

impl<T: Real, F: NumericalFlux> SpatialOperator<T> for HydrostaticReconstruction2<T, F> {
    type Geometry = Line;
    type Workspace = MusclWorkspace<T>;

    fn name(&self) -> &'static str {
        "hr2"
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
        self.flux.positivity_preserving()
    }
    fn dry_capable(&self) -> bool {
        true
    }
    fn workspace(&self) -> MusclWorkspace<T> {
        let n = self.cloud.len();
        let zero = T::zero();
        let triple = (zero.clone(), zero.clone(), zero.clone());
        MusclWorkspace {
            velocity: vec![zero.clone(); n],
            surface: vec![zero.clone(); n],
            faces: vec![
                Faces {
                    left: triple.clone(),
                    right: triple
                };
                n
            ],
            dh: vec![zero.clone(); n],
            dq: vec![zero.clone(); n],
            max_speed: zero,
        }
    }

    fn evaluate<'a>(&self, h: &'a [T], [q]: [&'a [T]; 1], z: &'a [T], ws: &mut MusclWorkspace<T>) {
        let n = self.cloud.len();
        let x = self.cloud.positions();
        let width = self.cloud.volumes();
        let two = T::from_int(2);
        for i in 0..n {
            ws.velocity[i] = desingularized_velocity(&h[i], &q[i], &self.thin);
            ws.surface[i] = h[i].clone() + &z[i];
            ws.dh[i] = T::zero();
            ws.dq[i] = T::zero();
        }
        ws.max_speed = T::zero();
        for i in 0..n {
            // Half a cell over the distances to the neighbouring centres, once per cell: the
            // three slopes share them. The outermost cells keep a zero slope.
            let scales = (i > 0 && i + 1 < n).then(|| {
                let half = width[i].clone() / &two;
                (
                    half.clone() / (x[i + 1].clone() - &x[i]),
                    half / (x[i].clone() - &x[i - 1]),
                )
            });
            let slope = |v: &[T]| -> T {
                match &scales {
                    Some((right, left)) => minmod(
                        (v[i + 1].clone() - &v[i]) * right,
                        (v[i].clone() - &v[i - 1]) * left,
                    ),
                    None => T::zero(),
                }
            };
            let (dh, du, dsurface) = (slope(h), slope(&ws.velocity), slope(&ws.surface));
            let h_left = h[i].clone() - &dh;
            let h_right = h[i].clone() + &dh;
            let z_left = ws.surface[i].clone() - &dsurface - &h_left;
            let z_right = ws.surface[i].clone() + &dsurface - &h_right;
            ws.faces[i] = Faces {
                left: (h_left, ws.velocity[i].clone() - &du, z_left),
                right: (h_right, ws.velocity[i].clone() + &du, z_right),
            };
        }
        let real = self.cloud.real();
        for l in real.start - 1..real.end {
            let r = l + 1;
            let (hl, ul, zl) = &ws.faces[l].right;
            let (hr, ur, zr) = &ws.faces[r].left;
            let t = hydrostatic_pair(
                &self.flux,
                &self.gravity,
                &self.half_gravity,
                (hl, ul, zl),
                (hr, ur, zr),
            );
            if t.max_speed > ws.max_speed {
                ws.max_speed = t.max_speed;
            }
            if real.contains(&l) {
                ws.dh[l] -= t.mass.clone() / &width[l];
                ws.dq[l] -= t.momentum_left / &width[l];
            }
            if real.contains(&r) {
                ws.dh[r] += t.mass / &width[r];
                ws.dq[r] += t.momentum_right / &width[r];
            }
        }
        for i in real {
            let Faces { left, right } = &ws.faces[i];
            let source = self.half_gravity.clone()
                * (left.0.clone() + &right.0)
                * (right.2.clone() - &left.2);
            ws.dq[i] -= source / &width[i];
        }
    }
}
