//! `--scheme`: which space discretization runs.

use core::fmt;
use core::str::FromStr;

/// Why a scheme is refused in a planar case: the ones that have a planar form.
pub const PLANAR_SCHEMES: &str = "planar cases run sph-hu (the division-free pairwise source, the default), sph (the paper's (8)–(9) with one X̄ per axis) sph-hr (the pairwise hydrostatic reconstruction: dry land and shorelines) or sph-hr2 (sph-hr at second order in space); the others have no planar form yet";

/// A space discretization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// The paper's well-balanced hybrid SPH scheme (7)–(9).
    Sph,
    /// Hydrostatic reconstruction (Audusse et al. 2004), finite volumes.
    Hr,
    /// Hydrostatic upwind (after Berthon & Foucher 2012), finite volumes.
    Hu,
    /// Hybrid SPH with the division-free pairwise source (BEYOND.md §A).
    SphHu,
    /// Hybrid SPH with the pairwise hydrodynamic reconstruction (BEYOND.md §B): moving
    /// steady states to round-off.
    SphFwb,
    /// Hybrid SPH with a pairwise hydrostatic reconstruction: dry particles, shorelines.
    SphHr,
    /// Hydrostatic reconstruction at second order in space (MUSCL, minmod), finite volumes.
    Hr2,
    /// Hybrid SPH with the pairwise hydrostatic reconstruction at second order in space
    /// (minmod slopes, face states per pair).
    SphHr2,
}

impl Scheme {
    /// Every scheme.
    pub const ALL: [Scheme; 8] = [
        Scheme::Sph,
        Scheme::Hr,
        Scheme::Hu,
        Scheme::SphHu,
        Scheme::SphFwb,
        Scheme::SphHr,
        Scheme::Hr2,
        Scheme::SphHr2,
    ];

    /// Whether the scheme takes dry particles (h = 0) with a positivity preserving flux:
    /// `hr`, `hr2`, `sph-hr` and `sph-hr2`.
    pub fn takes_dry_states(&self) -> bool {
        matches!(
            self,
            Scheme::Hr | Scheme::Hr2 | Scheme::SphHr | Scheme::SphHr2
        )
    }

    /// Whether the scheme has a planar form: `sph`, `sph-hu`, `sph-hr` and `sph-hr2`.
    pub fn has_planar_form(&self) -> bool {
        matches!(
            self,
            Scheme::Sph | Scheme::SphHu | Scheme::SphHr | Scheme::SphHr2
        )
    }

    /// Whether the scheme is a particle (SPH) scheme: kernels, weights and jitter apply.
    pub fn is_particle(&self) -> bool {
        !matches!(self, Scheme::Hr | Scheme::Hr2 | Scheme::Hu)
    }

    /// Name on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Scheme::Sph => "sph",
            Scheme::Hr => "hr",
            Scheme::Hu => "hu",
            Scheme::SphHu => "sph-hu",
            Scheme::SphFwb => "sph-fwb",
            Scheme::SphHr => "sph-hr",
            Scheme::Hr2 => "hr2",
            Scheme::SphHr2 => "sph-hr2",
        }
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Scheme {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        Scheme::ALL
            .into_iter()
            .find(|s| s.name() == text)
            .ok_or_else(|| {
                format!("unknown scheme `{text}` (expected one of: sph, hr, hr2, hu, sph-hu, sph-fwb, sph-hr, sph-hr2)")
            })
    }
}
