//! What the line's reconstruction schemes (`sph-fwb`, `sph-hr`, `sph-hr2`) share: a pair
//! gives the mass a_LR F_h to R and takes it from L, and each side has its own momentum
//! term; the rates are −Σ/ω_i.

use crate::lanes::{Lanes, Share};
use crate::scheme::{minus, plus, NodeInput, ParticleRates, Volume};
use crate::space::Line;
use wbsph_real::Real;

/// A particle's (h_i, q_i, Z_i) as given.
#[derive(Debug, Clone)]
pub struct PointNode<T> {
    /// h_i.
    pub depth: T,
    /// q_i.
    pub discharge: T,
    /// Z_i.
    pub bottom: T,
}

impl<T: Real> PointNode<T> {
    /// A node to be overwritten.
    pub fn zero() -> Self {
        Self {
            depth: T::zero(),
            discharge: T::zero(),
            bottom: T::zero(),
        }
    }

    /// Copies (h_i, q_i, Z_i).
    #[inline(always)]
    pub fn copy_from(&mut self, input: NodeInput<'_, T, Line>) {
        self.depth.clone_from(input.depth);
        self.discharge.clone_from(input.discharge[0]);
        self.bottom.clone_from(input.bottom);
    }
}

/// One pair's terms: a_LR F_h, what L loses and R gains of momentum, and the wave speed.
#[derive(Debug, Clone)]
pub struct LineTerms<T> {
    /// a_LR F_h.
    pub mass: T,
    /// a_LR (F_q + L's own terms): what the left particle loses.
    pub momentum_left: T,
    /// a_LR (F_q + R's own terms): what the right particle gains.
    pub momentum_right: T,
    /// The flux's wave speed.
    pub speed: T,
}

impl<T: Real> LineTerms<T> {
    /// Terms to be overwritten.
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            momentum_left: T::zero(),
            momentum_right: T::zero(),
            speed: T::zero(),
        }
    }

    /// L adds +mass and +its momentum; R adds −mass and −its momentum.
    #[inline(always)]
    pub fn share(&self, left: bool) -> Share<'_, T, Line, 1, 1> {
        if left {
            Lanes {
                scalars: [plus(&self.mass)],
                vectors: [[plus(&self.momentum_left)]],
            }
        } else {
            Lanes {
                scalars: [minus(&self.mass)],
                vectors: [[minus(&self.momentum_right)]],
            }
        }
    }
}

/// dh_i/dt = −Σ mass/ω_i, dq_i/dt = −Σ momentum/ω_i.
#[inline(always)]
pub fn finish_divided<T: Real>(
    sums: &Lanes<T, Line, 1, 1>,
    volume: Volume<'_, T>,
    out: &mut ParticleRates<T, Line>,
) {
    let ([mass], [[momentum]]) = (&sums.scalars, &sums.vectors);
    out.dh.assign_div(mass, volume.volume);
    out.dh.negate();
    out.dq[0].assign_div(momentum, volume.volume);
    out.dq[0].negate();
}
