//! Built-in planar cases and the one-call set-up of a planar model: cloud, ghosts, pairs,
//! weights and operator.

use crate::conical::ConicalIsland;
use crate::radial::RadialDamBreak;
use crate::regions::{lay_regions, Region};
use crate::thacker2d::{PlanarThacker, RadialThacker, Thacker2d};
use crate::{Boundary, Integrator, ModelError, PaperCase, ShallowWater, Simulation, Topography};
use nalgebra::Vector2;
use wbsph_kernels::{Kernel, PlanarKernel};
use wbsph_real::Real;
use wbsph_sph::plane::{
    build_graded_planar_pairs, build_planar_pairs, correct_planar_weights,
    normalize_planar_moments, voronoi_volumes, AxisBoundary, GradingRule, Lattice, PlanarCloud,
    PlanarCorrection, PlanarParticles, PlanarVolumes, Plane, Rectangle,
};
use wbsph_sph::{PairOperator, PairScheme, SpatialOperator as _, WeightKind};

/// The built-in planar cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlanarCase {
    /// `lake-at-rest-2d`: still water at H = 1 m in the square [0, 10 m]² with walls, over a
    /// rough bottom: a smooth hump 0.3 exp(−((x − 5)² + (y − 4)²)/4) and a 0.2 m step for
    /// x > 7 m. Must stay at rest.
    LakeAtRest,
    /// `perturbed-lake-2d`: LeVeque's small perturbation of a lake at rest (LeVeque, JCP 146,
    /// 1998, §7; Clawpack's and Trixi's examples): [0, 2] × [0, 1] with open sides, the
    /// elliptical hump Z = 0.8 exp(−5 (x − 0.9)² − 50 (y − 0.5)²), H = 1 + 0.01 on
    /// 0.05 < x < 0.15 and 1 elsewhere, at rest. The 0.01 pulse travels right and is scattered
    /// by the hump; a scheme that is not well balanced shows spurious waves of that size.
    PerturbedLake,
    /// `channel-g3-2d`: the paper's G3 (Goutal–Maurel subcritical flow over the bump,
    /// q = 4.42 m²/s in, h = 2 m out, t = 600 s) in the channel [0, 25] × [0, 0.5] with walls
    /// across: inflow and outflow conditions on the open ends x = 0, 25, imposed per row from
    /// the row's end particle as in 1D. Default 200 × 4 particles (Δx = Δy = 0.125, the 1D
    /// spacing) and smoothing ratio 0.7: below 1/√2 only the four axis neighbours of a
    /// lattice particle interact, and then a state that does not vary across the channel
    /// satisfies exactly the 1D scheme's steady equations (the pairs across it cancel in
    /// antisymmetric pairs; those along it are the 1D pairs up to one common factor of
    /// their weights), so the steady state is the 1D one (ratio 1, whose support also holds
    /// only the nearest neighbours).
    ChannelG3,
    /// `radial-dam-break`: a circular dam of radius 0.5 m at the centre of the walled square
    /// [−2, 2]² on a flat bottom, h = 2 m inside and 1 m outside, at rest, t = 0.2 s (the
    /// shock is then at r ≈ 1.2 m, far from the walls). Compared with the fine 1D radial
    /// solution of [`RadialDamBreak`](crate::radial::RadialDamBreak).
    RadialDamBreak,
    /// `lake-islands-2d`: still water at H = 1 m in the walled square [0, 10 m]² over three
    /// Gaussian bumps, two of which rise out of it as islands, t = 20 s:
    ///
    /// Z = 1.5 e^{−((x − 3)² + (y − 6.5)²)/2} + 1.25 e^{−((x − 7)² + (y − 3)²)/1.5} +
    /// 0.6 e^{−((x − 6.5)² + (y − 7.5)²)/1}.
    ///
    /// The dry particles must stay exactly dry and the water at rest (the schemes that take
    /// dry particles: `sph-hr`).
    LakeIslands,
    /// `thacker-2d`: Thacker's planar surface turning in a paraboloid (SWASHES' “planar
    /// surface in a paraboloid”: [0, 4]² with walls the water never reaches, a = 1,
    /// h₀ = 0.1, η = 0.5), from its exact
    /// state at t = 0 to one period, t = 2π/ω ≈ 4.486 s: a moving shoreline, against the
    /// exact solution ([`PlanarThacker`](crate::PlanarThacker)). Default 100 × 100.
    Thacker,
    /// `thacker-radial-2d`: Thacker's radially symmetric surface breathing in the same
    /// paraboloid (SWASHES' “radially symmetrical paraboloid”: [0, 4]², a = 1, r₀ = 0.8,
    /// h₀ = 0.1), from rest at t = 0 to one period, t = 2π/ω ≈ 2.243 s, against the exact
    /// solution ([`RadialThacker`](crate::RadialThacker)). Default 100 × 100.
    ThackerRadial,
    /// `ritter-channel-2d`: Ritter's dam break onto a dry bed across a walled channel,
    /// [0, 10] × [0, 0.5], h = 1 | 0 at x = 5, flat, t = 0.5 s: the 1D `ritter` in every row
    /// (its exact solution is the reference). Default 200 × 10.
    RitterChannel,
    /// `terrain-2d`: a walled rectangle of one's own, flat (Z = 0) unless a bottom is given
    /// (a terrain grid: the rectangle is then by default the grid's extent), still water at
    /// the level 0 (the sea level of a terrain whose sea lies below 0: dry where Z ≥ 0) unless
    /// another initial state is given, t = 10 s. Its rectangle here is the unit square; a
    /// run gives its own ([`PlanarSpec::domain`]).
    Terrain,
    /// `conical-island`: Briggs et al.'s (1995) run-up on a conical island, case B
    /// ([`ConicalIsland`]): the basin [0, 25.92] × [0, 27.6] at still depth 0.32 m, walls at
    /// y = 0 and 27.6, the cone (toe radius 3.6 m, crest radius 1.1 m, height 0.625 m) at
    /// (12.96, 13.80) standing out of the water, a solitary wave of H/d = 0.09 entering
    /// through x = 0 by a level time series ([`Boundary::Level`], sampled every 0.02 s),
    /// x = 25.92 transmissive, t = 20 s. Default 130 × 138 (Δx ≈ Δy ≈ 0.2 m).
    ConicalIsland,
}

impl PlanarCase {
    /// Every built-in planar case.
    pub const ALL: [PlanarCase; 10] = [
        PlanarCase::LakeAtRest,
        PlanarCase::PerturbedLake,
        PlanarCase::ChannelG3,
        PlanarCase::RadialDamBreak,
        PlanarCase::LakeIslands,
        PlanarCase::Thacker,
        PlanarCase::ThackerRadial,
        PlanarCase::RitterChannel,
        PlanarCase::Terrain,
        PlanarCase::ConicalIsland,
    ];

    /// The name the CLI takes.
    pub fn name(&self) -> &'static str {
        match self {
            PlanarCase::LakeAtRest => "lake-at-rest-2d",
            PlanarCase::PerturbedLake => "perturbed-lake-2d",
            PlanarCase::ChannelG3 => "channel-g3-2d",
            PlanarCase::RadialDamBreak => "radial-dam-break",
            PlanarCase::LakeIslands => "lake-islands-2d",
            PlanarCase::Thacker => "thacker-2d",
            PlanarCase::ThackerRadial => "thacker-radial-2d",
            PlanarCase::RitterChannel => "ritter-channel-2d",
            PlanarCase::Terrain => "terrain-2d",
            PlanarCase::ConicalIsland => "conical-island",
        }
    }

    /// Every built-in planar case's name, comma separated (for messages).
    pub fn names() -> String {
        Self::ALL.map(|c| c.name()).join(", ")
    }

    /// From its name.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The rectangle and its boundaries.
    pub fn domain<T: Real>(&self) -> Rectangle<T> {
        let (upper, boundaries) = match self {
            PlanarCase::LakeAtRest | PlanarCase::LakeIslands => {
                ([T::from_int(10), T::from_int(10)], [AxisBoundary::Walls; 2])
            }
            PlanarCase::PerturbedLake => ([T::from_int(2), T::one()], [AxisBoundary::Open; 2]),
            PlanarCase::ChannelG3 => (
                [T::from_int(25), T::from_ratio(1, 2)],
                [AxisBoundary::Open, AxisBoundary::Walls],
            ),
            PlanarCase::Thacker | PlanarCase::ThackerRadial => {
                ([T::from_int(4), T::from_int(4)], [AxisBoundary::Walls; 2])
            }
            PlanarCase::Terrain => ([T::one(), T::one()], [AxisBoundary::Walls; 2]),
            PlanarCase::ConicalIsland => (
                ConicalIsland::<T>::basin(),
                [AxisBoundary::Open, AxisBoundary::Walls],
            ),
            PlanarCase::RitterChannel => (
                [T::from_int(10), T::from_ratio(1, 2)],
                [AxisBoundary::Walls; 2],
            ),
            PlanarCase::RadialDamBreak => {
                let two = T::from_int(2);
                return Rectangle::new(
                    [-two.clone(), -two.clone()],
                    [two.clone(), two],
                    [AxisBoundary::Walls; 2],
                )
                .expect("a valid rectangle");
            }
        };
        Rectangle::new([T::zero(), T::zero()], upper, boundaries).expect("a valid rectangle")
    }

    /// The default particle counts (Δx = Δy).
    pub fn default_counts(&self) -> (usize, usize) {
        match self {
            PlanarCase::LakeAtRest | PlanarCase::LakeIslands => (48, 48),
            PlanarCase::PerturbedLake => (200, 100),
            PlanarCase::ChannelG3 => (200, 4),
            PlanarCase::RadialDamBreak | PlanarCase::Thacker | PlanarCase::ThackerRadial => {
                (100, 100)
            }
            PlanarCase::RitterChannel => (200, 10),
            PlanarCase::Terrain => (64, 64),
            PlanarCase::ConicalIsland => (130, 138),
        }
    }

    /// The default smoothing ratio ℓ/Δx, as a decimal: on a lattice 1 (0.7 for the
    /// channel, see [`PlanarCase::ChannelG3`]), on a `disordered` cloud (jittered, graded,
    /// a file's) 1.3. Chosen by measurement (#37) with the weights of
    /// [`PlanarCase::default_weights`]. On lattices, normalized at ℓ = Δx is the more
    /// accurate and the cheaper (about 12 neighbours instead of 20) on every case measured
    /// at 100 × 100: `thacker-2d` with `sph-hr2` 1.48 % instead of 4.13 % (kernel weights at
    /// 1.3 Δx, the default before #37), with `sph-hr` 27.0 % instead of 29.1 %; the radial
    /// dam break's depth L1 0.316 instead of 0.382 (`sph-hu`), 0.132 instead of 0.172
    /// (`sph-hr2`). On the graded conical island (corrected weights) ℓ = Δx overshoots the
    /// measured run-up by 15–50 % where 1.3 Δx is within −16…+20 %: disordered clouds
    /// keep 1.3.
    pub fn default_smoothing_ratio(&self, disordered: bool) -> &'static str {
        match (self, disordered) {
            (_, true) => "1.3",
            (PlanarCase::ChannelG3, false) => "0.7",
            (_, false) => "1",
        }
    }

    /// The default pair weights of a planar run: normalized (the kernel's scaled to a unit
    /// first moment, [`normalize_planar_moments`]) on a lattice, which keep its lake at
    /// rest by symmetry and correct the kernel's lattice-sum error in the wave speed; and
    /// corrected ([`correct_planar_weights`]) on a `disordered` cloud (jittered, graded or
    /// read from a file), where only zero row sums keep the lake at rest. The channel keeps
    /// the kernel weights on its lattice: its steady state is the 1D one whatever common
    /// factor the weights carry, and the normalized ones (moment 0.85 at 0.7 Δx) take 1.58 ×
    /// the steps to it. Before #37 the kernel weights everywhere.
    pub fn default_weights(&self, disordered: bool) -> WeightKind {
        match (self, disordered) {
            (_, true) => WeightKind::Corrected,
            (PlanarCase::ChannelG3, false) => WeightKind::Kernel,
            (_, false) => WeightKind::Normalized,
        }
    }

    /// The inflow and outflow conditions of the case's open sides, as (axis, lower, upper)
    /// for [`ShallowWater::with_side_conditions`];
    /// `None` where open sides are transmissive.
    pub fn side_conditions<T: Real>(&self) -> Option<(usize, Boundary<T>, Boundary<T>)> {
        match self {
            PlanarCase::ChannelG3 => Some((
                0,
                Boundary::Inflow {
                    discharge: T::from_ratio(442, 100),
                },
                Boundary::Outflow {
                    depth: T::from_int(2),
                },
            )),
            PlanarCase::ConicalIsland => Some((
                0,
                Boundary::Level {
                    level: Self::conical_island::<T>().wave_series(50),
                },
                Boundary::Transmissive,
            )),
            _ => None,
        }
    }

    /// The radial dam of `radial-dam-break` (g = `gravity`), whose 1D radial solution is
    /// its reference.
    pub fn radial_dam<T: Real>(&self, gravity: &T) -> Option<RadialDamBreak<T>> {
        match self {
            PlanarCase::RadialDamBreak => Some(RadialDamBreak {
                radius: T::from_ratio(1, 2),
                inside: T::from_int(2),
                outside: T::one(),
                gravity: gravity.clone(),
            }),
            _ => None,
        }
    }

    /// The set-up of `conical-island`: Briggs et al.'s case B at g = 9.81.
    pub fn conical_island<T: Real>() -> ConicalIsland<T> {
        ConicalIsland::briggs((9, 100), &T::from_ratio(981, 100))
    }

    /// The gauges a case is read at by default, as (name, x, y) in decimals: Briggs et al.'s
    /// 6, 9, 16 and 22 for `conical-island`, none for the others.
    pub fn gauges(&self) -> &'static [(&'static str, &'static str, &'static str)] {
        match self {
            PlanarCase::ConicalIsland => &ConicalIsland::<f64>::GAUGES,
            _ => &[],
        }
    }

    /// Thacker's exact solution of `thacker-2d` or `thacker-radial-2d` (g = `gravity`).
    pub fn thacker<T: Real>(&self, gravity: &T) -> Option<Thacker2d<T>> {
        match self {
            PlanarCase::Thacker => Some(Thacker2d::Planar(PlanarThacker::swashes(gravity))),
            PlanarCase::ThackerRadial => Some(Thacker2d::Radial(RadialThacker::swashes(gravity))),
            _ => None,
        }
    }

    /// The initial velocity where the depth is `h` (0 where dry), for gravity `gravity`:
    /// (0, η ω) for `thacker-2d`, at rest for the others (`thacker-radial-2d` starts at
    /// rest too).
    pub fn initial_velocity<T: Real>(&self, h: &T, gravity: &T) -> [T; 2] {
        match self.thacker(gravity) {
            Some(Thacker2d::Planar(th)) if h.gt_zero() => th.velocity(&T::zero()),
            _ => [T::zero(), T::zero()],
        }
    }

    /// The 1D case a planar one reproduces across its width (`g3` for the channel).
    pub fn line_case(&self) -> Option<PaperCase> {
        match self {
            PlanarCase::ChannelG3 => Some(PaperCase::G3),
            PlanarCase::RitterChannel => Some(PaperCase::Ritter),
            _ => None,
        }
    }

    /// The bottom Z at a point.
    pub fn bottom<T: Real>(&self, p: &Vector2<T>) -> T {
        match self {
            PlanarCase::LakeAtRest => {
                let dx = p.x.clone() - T::from_int(5);
                let dy = p.y.clone() - T::from_int(4);
                let exponent = -(dx.square() + dy.square()) / T::from_int(4);
                let hump = T::from_ratio(3, 10) * exponent.exp();
                let step = if p.x > T::from_int(7) {
                    T::from_ratio(1, 5)
                } else {
                    T::zero()
                };
                hump + step
            }
            PlanarCase::PerturbedLake => {
                let dx = p.x.clone() - T::from_ratio(9, 10);
                let dy = p.y.clone() - T::from_ratio(1, 2);
                let exponent = -(dx.square() * T::from_int(5)) - dy.square() * T::from_int(50);
                T::from_ratio(4, 5) * exponent.exp()
            }
            PlanarCase::ChannelG3 => Topography::goutal_maurel_bump().elevation(&p.x),
            PlanarCase::RadialDamBreak | PlanarCase::RitterChannel | PlanarCase::Terrain => {
                T::zero()
            }
            PlanarCase::Thacker | PlanarCase::ThackerRadial => {
                PlanarThacker::swashes(&T::from_ratio(981, 100)).bottom(p)
            }
            PlanarCase::ConicalIsland => Self::conical_island::<T>().bottom(p),
            PlanarCase::LakeIslands => {
                // (height, centre x, centre y, 2σ²) of each bump, as exact ratios.
                type Ratio = (i64, i64);
                let bumps: [(Ratio, Ratio, Ratio, Ratio); 3] = [
                    ((3, 2), (3, 1), (13, 2), (2, 1)),
                    ((5, 4), (7, 1), (3, 1), (3, 2)),
                    ((3, 5), (13, 2), (15, 2), (1, 1)),
                ];
                let mut z = T::zero();
                for (height, cx, cy, width) in bumps {
                    let dx = p.x.clone() - T::from_ratio(cx.0, cx.1);
                    let dy = p.y.clone() - T::from_ratio(cy.0, cy.1);
                    let exponent = -(dx.square() + dy.square()) / T::from_ratio(width.0, width.1);
                    z += &(T::from_ratio(height.0, height.1) * exponent.exp());
                }
                z
            }
        }
    }

    /// The free surface at rest, H₀ (the level the case perturbs, if it does).
    pub fn initial_level<T: Real>(&self) -> T {
        match self {
            PlanarCase::ChannelG3 => T::from_int(2),
            PlanarCase::Terrain => T::zero(),
            PlanarCase::ConicalIsland => Self::conical_island::<T>().depth,
            _ => T::one(),
        }
    }

    /// The initial free surface H(x, 0) at a point (every case but `thacker-2d` starts at
    /// rest: [`initial_velocity`](Self::initial_velocity)).
    pub fn initial_free_surface<T: Real>(&self, p: &Vector2<T>) -> T {
        match self {
            PlanarCase::LakeAtRest | PlanarCase::LakeIslands => T::one(),
            PlanarCase::ChannelG3 => T::from_int(2),
            PlanarCase::Terrain => T::zero(),
            PlanarCase::ConicalIsland => Self::conical_island::<T>().depth,
            PlanarCase::RadialDamBreak => {
                let inside = p.x.square() + p.y.square() < T::from_ratio(1, 4);
                T::from_int(if inside { 2 } else { 1 })
            }
            PlanarCase::Thacker => {
                PlanarThacker::swashes(&T::from_ratio(981, 100)).surface(p, &T::zero())
            }
            PlanarCase::ThackerRadial => {
                RadialThacker::swashes(&T::from_ratio(981, 100)).surface(p, &T::zero())
            }
            // Dry (H = Z = 0) right of the dam.
            PlanarCase::RitterChannel => T::from_int(i64::from(p.x < T::from_int(5))),
            PlanarCase::PerturbedLake => {
                if p.x > T::from_ratio(1, 20) && p.x < T::from_ratio(3, 20) {
                    T::from_ratio(101, 100)
                } else {
                    T::one()
                }
            }
        }
    }

    /// The end time in seconds.
    pub fn t_end<T: Real>(&self) -> T {
        match self {
            PlanarCase::LakeAtRest | PlanarCase::Terrain => T::from_int(10),
            PlanarCase::LakeIslands | PlanarCase::ConicalIsland => T::from_int(20),
            PlanarCase::Thacker => PlanarThacker::swashes(&T::from_ratio(981, 100)).period(),
            PlanarCase::ThackerRadial => RadialThacker::swashes(&T::from_ratio(981, 100)).period(),
            PlanarCase::RitterChannel => PaperCase::Ritter.end_time(),
            PlanarCase::PerturbedLake => T::from_ratio(12, 25),
            PlanarCase::ChannelG3 => T::from_int(600),
            PlanarCase::RadialDamBreak => T::from_ratio(1, 5),
        }
    }
}

/// How to lay out and weight a planar model.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarSpec<T: Real> {
    /// Particles along x and y.
    pub counts: (usize, usize),
    /// Square or hexagonal.
    pub lattice: Lattice,
    /// Jitter, in spacings, [0, ½).
    pub jitter: T,
    /// Seed of the jitter.
    pub seed: u64,
    /// ℓ over the spacing Δx along x.
    pub smoothing_ratio: T,
    /// Kernel or corrected weights.
    pub weights: WeightKind,
    /// g.
    pub gravity: T,
    /// A given cloud (e.g. read from a file) instead of the lattice: `counts`, `lattice`,
    /// `jitter` and `seed` are then unused, and ℓ = ratio · √(area / N), or the cloud's own
    /// ℓ_i if it has them (a graded cloud: [`PlanarParticles::with_smoothing_lengths`]).
    pub given: Option<PlanarParticles<T>>,
    /// A graded cloud laid by this rule over the run's bottom instead of the lattice
    /// ([`GradingRule::generate`]): Voronoi volumes, ℓ_i = ratio · s_i, the pairs of
    /// [`build_graded_planar_pairs`]. At most [`PlanarSpec::GRADED_LIMIT`] particles.
    pub grading: Option<GradingRule>,
    /// Uniform volumes (the lattice's Δx Δy, or the given cloud's own) or the Voronoi cells
    /// of the positions clipped to the rectangle ([`voronoi_volumes`]).
    pub volumes: PlanarVolumes,
    /// The rectangle (and its side kinds) instead of the case's: a terrain of one's own.
    pub domain: Option<Rectangle<T>>,
    /// Side conditions (axis, lower, upper) of open axes, instead of the case's on their
    /// axis (see [`ShallowWater::with_side_conditions`]): a wave maker's level series, a
    /// hydrograph, an outflow.
    pub sides: Vec<(usize, Boundary<T>, Boundary<T>)>,
}

/// A built planar model of the scheme `S`: the model (operator, bottom, ghosts, the case's
/// side conditions or the spec's) and the weight correction's report (if corrected).
#[derive(Debug, Clone)]
pub struct PlanarModel<T: Real, S: PairScheme<T, Plane>> {
    /// The model.
    pub model: ShallowWater<T, PairOperator<T, Plane, S>>,
    /// What the weight correction reported.
    pub correction: Option<PlanarCorrection<T>>,
}

impl<T: Real, S: PairScheme<T, Plane>> PlanarModel<T, S> {
    /// The operator.
    pub fn operator(&self) -> &PairOperator<T, Plane, S> {
        self.model.operator()
    }

    /// The case's simulation on this model: h from its initial free surface, at rest.
    pub fn into_simulation(
        self,
        case: PlanarCase,
        cfl: T,
        integrator: Integrator,
    ) -> Result<Simulation<T, PairOperator<T, Plane, S>>, ModelError> {
        let h = self.initial_depth(case)?;
        let q = self.initial_discharge(case, &h);
        Simulation::new(self.model, h, Some(q), cfl, integrator)
    }

    /// q = h u(0) at the real particles for the depths `h` of `case`, at the model's gravity
    /// (zero for the cases at rest).
    pub fn initial_discharge(&self, case: PlanarCase, h: &[T]) -> [Vec<T>; 2] {
        let g = self.model.operator().gravity();
        let velocity: Vec<[T; 2]> = h.iter().map(|h| case.initial_velocity(h, g)).collect();
        core::array::from_fn(|axis| {
            (h.iter().zip(&velocity))
                .map(|(h, u)| h.clone() * &u[axis])
                .collect()
        })
    }

    /// h = H(x, 0) − Z at the real particles, for `case`'s initial free surface (see
    /// [`initial_depth_under`](Self::initial_depth_under)).
    pub fn initial_depth(&self, case: PlanarCase) -> Result<Vec<T>, ModelError> {
        self.initial_depth_under(|p| case.initial_free_surface(p))
    }

    /// h = H(x) − Z at the real particles for the free surface `surface` (a level of one's
    /// own: `|_| level`). Where that is not positive the particle is dry (h = 0) for a scheme
    /// that takes dry particles (`sph-hr` on a positivity preserving flux), and an error
    /// naming it for the others.
    pub fn initial_depth_under(
        &self,
        surface: impl Fn(&Vector2<T>) -> T,
    ) -> Result<Vec<T>, ModelError> {
        let dry_states = self.model.operator().dry_states();
        let cloud = self.model.operator().cloud();
        let positions = &cloud.positions()[..cloud.real_len()];
        positions
            .iter()
            .zip(self.model.bottom())
            .enumerate()
            .map(|(index, (p, z))| depth_taken(dry_states, index, p, surface(p) - z))
            .collect()
    }

    /// Lays `regions` over the initial state (h, q) (see [`lay_regions`]): each particle
    /// takes the state of the last region holding it. A particle a region leaves dry is an
    /// error naming it unless the scheme takes dry particles. Returns the particles each
    /// region took.
    pub fn lay_regions(
        &self,
        regions: &[Region<T>],
        h: &mut [T],
        q: &mut [Vec<T>; 2],
    ) -> Result<Vec<usize>, ModelError> {
        let cloud = self.model.operator().cloud();
        let positions = &cloud.positions()[..cloud.real_len()];
        let taken = lay_regions(regions, positions, self.model.bottom(), h, q);
        let dry_states = self.model.operator().dry_states();
        for (index, (p, h)) in positions.iter().zip(h.iter_mut()).enumerate() {
            *h = depth_taken(dry_states, index, p, h.clone())?;
        }
        Ok(taken)
    }
}

/// The initial depth `h` of particle `index` at p: h itself if positive, else 0 (dry) for
/// a scheme that takes dry particles, and an error naming the particle for the others.
fn depth_taken<T: Real>(
    dry_states: bool,
    index: usize,
    p: &Vector2<T>,
    h: T,
) -> Result<T, ModelError> {
    if h.gt_zero() {
        Ok(h)
    } else if dry_states {
        Ok(T::zero())
    } else {
        Err(ModelError::InvalidValue {
            field: "h",
            index,
            x: format!("({}, {})", p.x, p.y),
            value: h.to_string(),
            requirement: "must be positive: this scheme takes no dry particles (sph-hr with a positivity preserving flux does)",
        })
    }
}

impl<T: Real> PlanarSpec<T> {
    /// The most particles a [`grading`](Self::grading) rule may lay.
    pub const GRADED_LIMIT: usize = 20_000_000;

    /// An nx × ny square lattice without jitter (seed 1), smoothing ratio `smoothing_ratio`,
    /// `weights`, g = 9.81: change the public fields for the rest
    /// (`PlanarSpec { jitter, ..PlanarSpec::lattice(...) }`).
    pub fn lattice(counts: (usize, usize), smoothing_ratio: T, weights: WeightKind) -> Self {
        Self {
            counts,
            lattice: Lattice::Square,
            jitter: T::zero(),
            seed: 1,
            smoothing_ratio,
            weights,
            gravity: T::from_ratio(981, 100),
            given: None,
            grading: None,
            volumes: PlanarVolumes::Uniform,
            domain: None,
            sides: Vec::new(),
        }
    }

    /// Builds the particles, ghosts, pairs (kernel `kernel`, ℓ = ratio · Δx) and weights of
    /// `case`, the operator of `scheme` (e.g. [`SphHu`](wbsph_sph::SphHu) or
    /// [`Sph`](wbsph_sph::Sph) of a flux) and the model with the case's side conditions.
    pub fn build<K: Kernel, S: PairScheme<T, Plane>>(
        &self,
        case: PlanarCase,
        kernel: K,
        scheme: S,
    ) -> Result<PlanarModel<T, S>, ModelError> {
        self.build_over(case, kernel, scheme, |p| {
            Ok::<T, core::convert::Infallible>(case.bottom(p))
        })
    }

    /// [`build`](Self::build) over the bottom `bottom` instead of the case's (a terrain of
    /// one's own: [`TerrainGrid::elevation`](crate::TerrainGrid::elevation)); its error for a
    /// particle becomes [`ModelError::Bottom`] naming the particle.
    pub fn build_over<K: Kernel, S: PairScheme<T, Plane>, E: core::fmt::Display>(
        &self,
        case: PlanarCase,
        kernel: K,
        scheme: S,
        bottom: impl Fn(&Vector2<T>) -> Result<T, E>,
    ) -> Result<PlanarModel<T, S>, ModelError> {
        if !(self.smoothing_ratio.is_finite() && self.smoothing_ratio.gt_zero()) {
            return Err(ModelError::SmoothingRatio(self.smoothing_ratio.to_string()));
        }
        let domain = self.domain.clone().unwrap_or_else(|| case.domain::<T>());
        let (nx, ny) = self.counts;
        if self.given.is_some() && self.grading.is_some() {
            return Err(crate::ModelError::Grading(
                wbsph_sph::plane::GradingError::Rule(
                    "a given cloud and a grading rule: give one of them".to_owned(),
                ),
            ));
        }
        let (particles, spacing) = match (&self.given, &self.grading) {
            (None, Some(rule)) => {
                let to_t = |p: [f64; 2]| {
                    Vector2::new(T::from_f64_rounded(p[0]), T::from_f64_rounded(p[1]))
                };
                // The rule sees the bottom in f64 (a cloud is geometry); a point where the
                // bottom fails is taken as deep water, and the particle there fails below.
                let bottom64 =
                    |p: [f64; 2]| bottom(&to_t(p)).map_or(f64::NEG_INFINITY, |z| z.as_f64());
                let domain64 = Rectangle::new(
                    [domain.lower[0].as_f64(), domain.lower[1].as_f64()],
                    [domain.upper[0].as_f64(), domain.upper[1].as_f64()],
                    domain.boundaries,
                )?;
                let laid = rule.generate(&domain64, &bottom64, Self::GRADED_LIMIT)?;
                let graded = laid.particles(&domain, &self.smoothing_ratio)?;
                (graded, T::zero())
            }
            (Some(given), _) => {
                // Checked against this case's rectangle (a file's cloud may not fit it).
                let checked = PlanarParticles::new(
                    given.positions().to_vec(),
                    given.volumes().to_vec(),
                    &domain,
                )?;
                let checked = match given.smoothing_lengths() {
                    Some(lengths) => checked.with_smoothing_lengths(lengths.to_vec())?,
                    None => checked,
                };
                let mean = (domain.area() / T::from_int(checked.len() as i64)).sqrt();
                (checked, mean)
            }
            (None, None) => {
                let lattice = PlanarParticles::lattice(
                    &domain,
                    nx,
                    ny,
                    self.lattice,
                    &self.jitter,
                    self.seed,
                )?;
                (lattice, domain.length(0) / T::from_int(nx as i64))
            }
        };
        let particles = match self.volumes {
            PlanarVolumes::Uniform => particles,
            PlanarVolumes::Voronoi => {
                let volumes = voronoi_volumes(&particles, &domain)?;
                particles.with_volumes(volumes)?
            }
        };
        // The bottom first: a terrain that fails at a particle fails before the pairs.
        let bottom = (particles.positions().iter().enumerate())
            .map(|(index, p)| {
                bottom(p).map_err(|e| ModelError::Bottom {
                    index,
                    reason: e.to_string(),
                })
            })
            .collect::<Result<Vec<T>, ModelError>>()?;
        let planar = PlanarKernel::<T, K>::new(kernel);
        let (cloud, mut pairs, ell) = match particles.smoothing_lengths() {
            Some(lengths) => {
                let support = planar.kernel().support::<T>();
                let cloud = PlanarCloud::graded(&particles, &domain, &support)?;
                let pairs = build_graded_planar_pairs(&cloud, &planar)?;
                let longest = (lengths.iter()).fold(lengths[0].clone(), |m, l| m.max(l.clone()));
                (cloud, pairs, longest)
            }
            None => {
                let ell = self.smoothing_ratio.clone() * spacing;
                let cloud = PlanarCloud::new(&particles, &domain, &planar.reach(&ell))?;
                let pairs = build_planar_pairs(&cloud, &planar, &ell)?;
                (cloud, pairs, ell)
            }
        };
        let correction = match self.weights {
            WeightKind::Kernel => None,
            WeightKind::Corrected => Some(correct_planar_weights(&cloud, &mut pairs)?),
            WeightKind::Consistent => {
                normalize_planar_moments(&cloud, &mut pairs);
                Some(correct_planar_weights(&cloud, &mut pairs)?)
            }
            WeightKind::Normalized => {
                normalize_planar_moments(&cloud, &mut pairs);
                None
            }
        };
        let operator = PairOperator::with_pairs(cloud, pairs, scheme, self.gravity.clone())?;
        let model = ShallowWater::planar(operator, bottom, ell)?;
        let mut model = match case.side_conditions::<T>() {
            Some((axis, lower, upper)) => model.with_side_conditions(axis, lower, upper)?,
            None => model,
        };
        for (axis, lower, upper) in &self.sides {
            model = model.with_side_conditions(*axis, lower.clone(), upper.clone())?;
        }
        Ok(PlanarModel { model, correction })
    }
}
