//! The paper's test cases (Section 4), generic in the float type: geometry, bottom,
//! boundary conditions, initial state and exact solution.

use crate::exact::{BumpFlow, DamBreak, ThackerPlanar};
use crate::{Boundary, ModelSpec, Topography};
use core::fmt;
use core::str::FromStr;
use wbsph_real::Real;

/// A test case of the paper (plus a dam break for convergence studies).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PaperCase {
    /// Figure 1: Z = 0.4 e^{sin x − 1} on [0, 25], h + Z = 0.5, u = 0, walls, t = 600 s.
    LakeAtRest,
    /// Goutal–Maurel transcritical flow without shock: q = 1.53 in, free outflow
    /// (h + Z = 0.66 only in the initial state and while the outflow is subcritical).
    G1,
    /// Goutal–Maurel transcritical flow with shock: q = 0.18 in, h = 0.33 out.
    G2,
    /// Goutal–Maurel subcritical flow: q = 4.42 in, h = 2 out.
    G3,
    /// Dam break on a flat bottom (SWASHES' Stoker case): [0, 10], h = 0.005 | 0.001 at
    /// x = 5, transmissive ends, t = 6 s.
    DamBreak,
    /// Ritter's dam break onto a dry bed: [0, 10], h = 1 | 0 at x = 5, flat, walls,
    /// t = 0.5 s (the wave has not reached the walls). Dry particles: `hr` and `sph-hr` only.
    Ritter,
    /// Stoker's dam break onto a wet bed, for comparison with Ritter's: the same dam with
    /// h = 1 | 0.2 (SWASHES' depth ratio), walls, t = 0.5 s.
    Stoker,
    /// Thacker's planar surface oscillating in a parabolic bowl (SWASHES §4.2.1): [0, 4],
    /// Z = 0.5 ((x − 2)² − 1), η = 0.5, walls, one period t = 2π/ω, ω = √(2 g h₀)/a. Two moving
    /// shorelines; `hr` and `sph-hr` only.
    Thacker,
    /// SWASHES' lake at rest with an emerged bump: the Goutal–Maurel bump (crest 0.2) under
    /// h + Z = 0.1, dry over the crest, walls, t = 100 s. `hr` and `sph-hr` only.
    LakeEmerged,
}

/// The exact solution of a case.
#[derive(Debug, Clone)]
pub enum ExactCase<T> {
    /// Lake at rest at this level.
    Rest(T),
    /// A steady flow over the bump.
    Steady(BumpFlow<T>),
    /// A dam break (wet or dry bed).
    DamBreak(DamBreak<T>),
    /// Thacker's oscillation in a parabolic bowl.
    Thacker(ThackerPlanar<T>),
}

impl<T: Real> ExactCase<T> {
    /// (h, q) at particle position x with bottom z, at time t.
    pub fn at(&self, x: &T, z: &T, t: &T) -> (T, T) {
        match self {
            ExactCase::Rest(level) => ((level.clone() - z).max(T::zero()), T::zero()),
            ExactCase::Steady(flow) => (flow.depth(x), flow.discharge.clone()),
            ExactCase::DamBreak(dam) => dam.at(x, t),
            ExactCase::Thacker(thacker) => thacker.at(x, t),
        }
    }
}

impl PaperCase {
    /// Every case.
    pub const ALL: [PaperCase; 9] = [
        PaperCase::LakeAtRest,
        PaperCase::G1,
        PaperCase::G2,
        PaperCase::G3,
        PaperCase::DamBreak,
        PaperCase::Ritter,
        PaperCase::Stoker,
        PaperCase::Thacker,
        PaperCase::LakeEmerged,
    ];

    /// Name: `lake-at-rest`, `g1`, `g2`, `g3`, `dam-break`, `ritter`, `stoker`, `thacker`,
    /// `lake-emerged`.
    pub fn name(&self) -> &'static str {
        match self {
            PaperCase::LakeAtRest => "lake-at-rest",
            PaperCase::G1 => "g1",
            PaperCase::G2 => "g2",
            PaperCase::G3 => "g3",
            PaperCase::DamBreak => "dam-break",
            PaperCase::Ritter => "ritter",
            PaperCase::Stoker => "stoker",
            PaperCase::Thacker => "thacker",
            PaperCase::LakeEmerged => "lake-emerged",
        }
    }

    /// Whether the case has dry particles, which only `hr` and `sph-hr` take.
    pub fn has_dry_land(&self) -> bool {
        matches!(
            self,
            PaperCase::Ritter | PaperCase::Thacker | PaperCase::LakeEmerged
        )
    }

    /// The dam of the Ritter and Stoker cases: (left depth, right depth).
    fn dam<T: Real>(&self) -> Option<(T, T)> {
        match self {
            PaperCase::DamBreak => Some((T::from_ratio(5, 1000), T::from_ratio(1, 1000))),
            PaperCase::Ritter => Some((T::one(), T::zero())),
            PaperCase::Stoker => Some((T::one(), T::from_ratio(1, 5))),
            _ => None,
        }
    }

    fn inflow_outflow<T: Real>(&self) -> Option<(T, T)> {
        match self {
            PaperCase::G1 => Some((T::from_ratio(153, 100), T::from_ratio(66, 100))),
            PaperCase::G2 => Some((T::from_ratio(18, 100), T::from_ratio(33, 100))),
            PaperCase::G3 => Some((T::from_ratio(442, 100), T::from_int(2))),
            _ => None,
        }
    }

    /// The imposed inflow discharge of the bump cases: the exact discharge everywhere.
    pub fn inflow_discharge<T: Real>(&self) -> Option<T> {
        self.inflow_outflow().map(|(q, _)| q)
    }

    /// Domain, `particles` uniform particles and boundary conditions.
    pub fn spec<T: Real>(&self, particles: usize) -> ModelSpec<T> {
        let (a, b) = match self {
            PaperCase::DamBreak | PaperCase::Ritter | PaperCase::Stoker => {
                (T::zero(), T::from_int(10))
            }
            PaperCase::Thacker => (T::zero(), T::from_int(4)),
            _ => (T::zero(), T::from_int(25)),
        };
        let spec = ModelSpec::uniform(a, b, particles);
        match (self, self.inflow_outflow::<T>()) {
            (_, Some((q, h))) => spec.with_boundaries(
                Boundary::Inflow { discharge: q },
                Boundary::Outflow { depth: h },
            ),
            (PaperCase::DamBreak, _) => {
                spec.with_boundaries(Boundary::Transmissive, Boundary::Transmissive)
            }
            _ => spec.with_boundaries(Boundary::Wall, Boundary::Wall),
        }
    }

    /// The bottom.
    pub fn topography<T: Real>(&self) -> Topography<T> {
        match self {
            PaperCase::LakeAtRest => Topography::paper_sine_exponential(),
            PaperCase::DamBreak | PaperCase::Ritter | PaperCase::Stoker => {
                Topography::Flat(T::zero())
            }
            PaperCase::Thacker => ThackerPlanar::swashes(&T::from_ratio(981, 100)).topography(),
            _ => Topography::goutal_maurel_bump(),
        }
    }

    /// The end time: the paper's 600 s; 6 s for the dam break, 0.5 s for Ritter's and
    /// Stoker's, one period for Thacker's (at g = 9.81), 100 s for the emerged lake.
    pub fn end_time<T: Real>(&self) -> T {
        match self {
            PaperCase::DamBreak => T::from_int(6),
            PaperCase::Ritter | PaperCase::Stoker => T::from_ratio(1, 2),
            PaperCase::Thacker => ThackerPlanar::swashes(&T::from_ratio(981, 100)).period(),
            PaperCase::LakeEmerged => T::from_int(100),
            _ => T::from_int(600),
        }
    }

    /// Initial (h, q) at particles `x` with bottom `z`: at rest at the outflow level for the
    /// bump cases, h + Z = 0.5 for the lake (0.1, dry over the crest, for the emerged one),
    /// the two depths of a dam, Thacker's plane at t = 0.
    pub fn initial_state<T: Real>(&self, x: &[T], z: &[T]) -> (Vec<T>, Vec<T>) {
        let level = match (self, self.inflow_outflow::<T>()) {
            (_, Some((_, h_out))) => h_out,
            (PaperCase::LakeAtRest, _) => T::from_ratio(1, 2),
            (PaperCase::LakeEmerged, _) => T::from_ratio(1, 10),
            _ => T::zero(),
        };
        let h = match (self, self.dam::<T>()) {
            (_, Some((left, right))) => {
                let dam = T::from_int(5);
                x.iter()
                    .map(|x| {
                        if *x < dam {
                            left.clone()
                        } else {
                            right.clone()
                        }
                    })
                    .collect()
            }
            (PaperCase::Thacker, _) => {
                let thacker = ThackerPlanar::swashes(&T::from_ratio(981, 100));
                return (x.iter()).map(|x| thacker.at(x, &T::zero())).unzip();
            }
            (PaperCase::LakeEmerged, _) => (z.iter())
                .map(|z| (level.clone() - z).max(T::zero()))
                .collect(),
            _ => z.iter().map(|z| level.clone() - z).collect(),
        };
        (h, vec![T::zero(); x.len()])
    }

    /// The exact solution (steady, at rest, or self-similar for the dam break).
    pub fn exact<T: Real>(&self, gravity: &T) -> ExactCase<T> {
        let bump = || Topography::goutal_maurel_bump();
        let crest = T::from_int(10);
        let (q, h_out) = self.inflow_outflow::<T>().unwrap_or((T::zero(), T::zero()));
        match self {
            PaperCase::LakeAtRest => ExactCase::Rest(T::from_ratio(1, 2)),
            PaperCase::G1 => {
                ExactCase::Steady(BumpFlow::transcritical(q, bump(), crest, gravity.clone()))
            }
            PaperCase::G2 => ExactCase::Steady(
                BumpFlow::transcritical_with_shock(
                    q,
                    &h_out,
                    &T::zero(),
                    bump(),
                    crest,
                    T::from_int(12),
                    gravity.clone(),
                )
                .expect("the G2 jump lies on the bump"),
            ),
            PaperCase::G3 => ExactCase::Steady(BumpFlow::subcritical(
                q,
                &h_out,
                &T::zero(),
                bump(),
                crest,
                gravity.clone(),
            )),
            PaperCase::DamBreak | PaperCase::Ritter | PaperCase::Stoker => {
                let (left, right) = self.dam::<T>().expect("a dam");
                ExactCase::DamBreak(DamBreak::new(left, right, T::from_int(5), gravity))
            }
            PaperCase::Thacker => ExactCase::Thacker(ThackerPlanar::swashes(gravity)),
            PaperCase::LakeEmerged => ExactCase::Rest(T::from_ratio(1, 10)),
        }
    }
}

impl fmt::Display for PaperCase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PaperCase {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        PaperCase::ALL
            .into_iter()
            .find(|c| c.name() == text)
            .ok_or_else(|| {
                format!(
                    "unknown case `{text}` (expected one of: lake-at-rest, g1, g2, g3, dam-break, ritter, stoker, thacker, lake-emerged)"
                )
            })
    }
}
