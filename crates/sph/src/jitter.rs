//! Disordered particle sets, reproducible from a seed (BEYOND.md §A's test sets).

use crate::{ParticleError, Particles};
use core::fmt;
use core::str::FromStr;
use wbsph_real::Real;

/// How the volumes of a jittered set are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum VolumeKind {
    /// The Voronoi cells of the positions, clipped to [a, b]:
    /// ω_i = (x_{i+1} − x_{i−1})/2, ω_0 = (x_0 + x_1)/2 − a, ω_{N−1} = b − (x_{N−2} + x_{N−1})/2.
    #[default]
    Voronoi,
    /// ω_i = Δx (1 + F s_i), s_i independent uniform in [−1, 1): prescribed volumes that do
    /// not match the positions.
    Random,
}

impl VolumeKind {
    /// Both kinds.
    pub const ALL: [VolumeKind; 2] = [VolumeKind::Voronoi, VolumeKind::Random];

    /// `voronoi` or `random`.
    pub fn name(&self) -> &'static str {
        match self {
            VolumeKind::Voronoi => "voronoi",
            VolumeKind::Random => "random",
        }
    }
}

impl fmt::Display for VolumeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for VolumeKind {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        VolumeKind::ALL
            .into_iter()
            .find(|v| v.name() == text)
            .ok_or_else(|| format!("unknown volumes `{text}` (expected voronoi or random)"))
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny generator whose sequence is fixed by this
/// code, not by a dependency's version, so a seed names the same particle set forever.
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64(pub(crate) u64);

impl SplitMix64 {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [−1, 1) as k/2⁵² − 1 with k < 2⁵³: exact in any type of ≥ 53 bits.
    pub(crate) fn symmetric<T: Real>(&mut self) -> T {
        let k = (self.next() >> 11) as i64;
        T::from_ratio(k - (1 << 52), 1 << 52)
    }
}

impl<T: Real> Particles<T> {
    /// `count` particles on [a, b] at x_i = a + (i + ½ + F r_i) Δx, Δx = (b − a)/count, with
    /// r_i uniform in [−1, 1) drawn from `seed`, and volumes of `kind` (random volumes use
    /// the next `count` draws). A seed gives the same draws r_i at every precision (they are
    /// dyadic, exact at ≥ 53 bits), so two precisions get the same positions up to their
    /// rounding of the formula. F must lie in [0, ½): each particle then stays
    /// in its own cell, so the set is sorted, has no coincident particles and lies strictly
    /// inside (a, b).
    pub fn jittered(
        a: &T,
        b: &T,
        count: usize,
        amplitude: &T,
        seed: u64,
        kind: VolumeKind,
    ) -> Result<Self, ParticleError> {
        if count < 2 {
            return Err(ParticleError::TooFew { count });
        }
        let half = T::from_ratio(1, 2);
        if !(amplitude.is_finite() && *amplitude >= T::zero() && *amplitude < half) {
            return Err(ParticleError::Jitter {
                value: amplitude.to_string(),
            });
        }
        let dx = (b.clone() - a) / T::from_int(count as i64);
        let mut random = SplitMix64(seed);
        let positions: Vec<T> = (0..count)
            .map(|i| {
                let offset = amplitude.clone() * random.symmetric::<T>();
                a.clone() + (T::from_int(i as i64) + &half + offset) * &dx
            })
            .collect();
        let volumes = match kind {
            VolumeKind::Voronoi => (0..count)
                .map(|i| {
                    let lower = if i == 0 {
                        a.clone()
                    } else {
                        (positions[i - 1].clone() + &positions[i]) * &half
                    };
                    let upper = if i + 1 == count {
                        b.clone()
                    } else {
                        (positions[i].clone() + &positions[i + 1]) * &half
                    };
                    upper - lower
                })
                .collect(),
            VolumeKind::Random => (0..count)
                .map(|_| dx.clone() * (T::one() + amplitude.clone() * random.symmetric::<T>()))
                .collect(),
        };
        Self::new(positions, volumes)
    }
}
