//! Exact solutions of the paper's test cases, generic in the float type.

use crate::Topography;
use wbsph_real::Real;
use wbsph_riemann::{solve_exact, ExactSolution, State};

/// The two positive roots of the Bernoulli relation q²/(2g h²) + h = A (A = E − Z, the head
/// above the bed), i.e. of h³ − A h² + q²/(2g) = 0: `(subcritical, supercritical)`, equal at
/// the critical depth h_c = (q²/g)^{1/3} (A = 3h_c/2). `None` if A < 3h_c/2 (no steady flow).
///
/// Trigonometric form: with cos 3θ = 1 − 27 q²/(4 g A³), θ ∈ [0, π/3],
/// h_sub = A/3 (1 + 2 cos θ), h_sup = A/3 (1 + 2 cos(θ + 4π/3)); each root is then polished
/// by Newton steps while they reduce the residual, so away from the critical point it is
/// correct to a few ε (near it the root is ill-conditioned: a double root).
pub fn bernoulli_depths<T: Real>(head: &T, discharge: &T, g: &T) -> Option<(T, T)> {
    let c = discharge.square() / (g.clone() * T::from_int(2));
    let a3 = head.clone() * head * head;
    let mut cos3 = T::one() - c.clone() * T::from_int(27) / (a3 * T::from_int(2));
    let minus_one = -T::one();
    if cos3 < minus_one {
        let slack = T::epsilon() * T::from_int(64);
        if cos3 < minus_one.clone() - slack {
            return None;
        }
        cos3 = minus_one;
    }
    let theta = cos3.acos() / T::from_int(3);
    let third = head.clone() / T::from_int(3);
    let root = |angle: T| third.clone() * (T::one() + angle.cos() * T::from_int(2));
    let four_thirds_pi = T::pi() * T::from_int(4) / T::from_int(3);
    let polish = |mut h: T| {
        let residual = |h: &T| h.square() * (h.clone() - head) + &c;
        for _ in 0..8 {
            let slope = h.square() * T::from_int(3) - h.clone() * head * T::from_int(2);
            if slope == T::zero() {
                break;
            }
            let next = h.clone() - residual(&h) / slope;
            if !(residual(&next).abs() < residual(&h).abs()) {
                break;
            }
            h = next;
        }
        h
    };
    Some((
        polish(root(theta.clone())),
        polish(root(theta + four_thirds_pi)),
    ))
}

/// Critical depth h_c = (q²/g)^{1/3}, where the Froude number u/√(g h) is 1.
pub fn critical_depth<T: Real>(discharge: &T, g: &T) -> T {
    (discharge.square() / g).cbrt()
}

/// Momentum flux q²/h + g h²/2, continuous across a hydraulic jump (Rankine–Hugoniot with
/// the same bottom on both sides).
pub fn momentum_flux<T: Real>(depth: &T, discharge: &T, g: &T) -> T {
    discharge.square() / depth + g.clone() * depth * depth / T::from_int(2)
}

/// The flow regime of a steady flow over a bump.
#[derive(Debug, Clone, PartialEq)]
pub enum Regime<T> {
    /// Subcritical everywhere, head E.
    Subcritical {
        /// Bernoulli head E.
        energy: T,
    },
    /// Subcritical upstream of the crest, critical on it, supercritical downstream.
    Transcritical {
        /// E = Z_crest + 3h_c/2.
        energy: T,
    },
    /// As `Transcritical` up to a hydraulic jump, subcritical with head `downstream` after it.
    TranscriticalWithShock {
        /// E upstream of the jump.
        upstream: T,
        /// E downstream of the jump (fixed by the outflow depth).
        downstream: T,
        /// Jump position.
        jump: T,
    },
}

/// The exact steady flow with constant discharge q over a bump: depth from Bernoulli,
/// critical flow at the crest for transcritical cases, and a hydraulic jump located by the
/// Rankine–Hugoniot condition (Goutal & Maurel 1997; SWASHES, Delestre et al. 2013).
#[derive(Debug, Clone, PartialEq)]
pub struct BumpFlow<T> {
    /// Discharge q.
    pub discharge: T,
    /// Gravity g.
    pub gravity: T,
    /// Crest position.
    pub crest: T,
    /// Regime and its parameters.
    pub regime: Regime<T>,
    topography: Topography<T>,
}

impl<T: Real> BumpFlow<T> {
    /// Subcritical flow with outflow depth `h_out` where the bottom is `z_out`.
    pub fn subcritical(
        discharge: T,
        h_out: &T,
        z_out: &T,
        topography: Topography<T>,
        crest: T,
        gravity: T,
    ) -> Self {
        let energy =
            discharge.square() / (gravity.clone() * h_out * h_out * T::from_int(2)) + h_out + z_out;
        Self {
            discharge,
            gravity,
            crest,
            regime: Regime::Subcritical { energy },
            topography,
        }
    }

    /// Transcritical flow, critical at the crest.
    pub fn transcritical(discharge: T, topography: Topography<T>, crest: T, gravity: T) -> Self {
        let energy = Self::critical_energy(&discharge, &topography, &crest, &gravity);
        Self {
            discharge,
            gravity,
            crest,
            regime: Regime::Transcritical { energy },
            topography,
        }
    }

    /// Transcritical flow with a jump back to the subcritical branch set by `h_out` at `z_out`;
    /// the jump is searched between the crest and `search_end` by bisection to the type's
    /// precision. `None` if no jump satisfies Rankine–Hugoniot there.
    pub fn transcritical_with_shock(
        discharge: T,
        h_out: &T,
        z_out: &T,
        topography: Topography<T>,
        crest: T,
        search_end: T,
        gravity: T,
    ) -> Option<Self> {
        let upstream = Self::critical_energy(&discharge, &topography, &crest, &gravity);
        let downstream =
            discharge.square() / (gravity.clone() * h_out * h_out * T::from_int(2)) + h_out + z_out;
        // φ(x) = M(h_sub(x; E_down)) − M(h_sup(x; E_up)), M = q²/h + g h²/2. Near the crest the
        // downstream branch does not exist (its head is below critical) or is near critical,
        // where M is least: φ ≤ 0 there. Far downstream the supercritical stream has slowed
        // less than the subcritical one needs: φ > 0. The jump stands where φ = 0.
        let mismatch = |x: &T| -> Option<T> {
            let z = topography.elevation(x);
            let (_, sup) = bernoulli_depths(&(upstream.clone() - &z), &discharge, &gravity)?;
            let (sub, _) = bernoulli_depths(&(downstream.clone() - &z), &discharge, &gravity)?;
            Some(
                momentum_flux(&sub, &discharge, &gravity)
                    - momentum_flux(&sup, &discharge, &gravity),
            )
        };
        let (mut lo, mut hi) = (crest.clone(), search_end);
        if !(mismatch(&hi)? > T::zero()) {
            return None;
        }
        for _ in 0..T::precision() + 8 {
            let mid = (lo.clone() + &hi) / T::from_int(2);
            if mid == lo || mid == hi {
                break;
            }
            match mismatch(&mid) {
                Some(v) if v > T::zero() => hi = mid,
                _ => lo = mid,
            }
        }
        Some(Self {
            discharge,
            gravity,
            crest,
            regime: Regime::TranscriticalWithShock {
                upstream,
                downstream,
                jump: hi,
            },
            topography,
        })
    }

    fn critical_energy(discharge: &T, topography: &Topography<T>, crest: &T, gravity: &T) -> T {
        let h_c = critical_depth(discharge, gravity);
        topography.elevation(crest) + h_c * T::from_ratio(3, 2)
    }

    /// Depth at x.
    pub fn depth(&self, x: &T) -> T {
        let z = self.topography.elevation(x);
        let branch = |energy: &T, subcritical: bool| {
            let head = energy.clone() - &z;
            match bernoulli_depths(&head, &self.discharge, &self.gravity) {
                Some((sub, sup)) => {
                    if subcritical {
                        sub
                    } else {
                        sup
                    }
                }
                // Rounding at the crest itself: critical flow.
                None => critical_depth(&self.discharge, &self.gravity),
            }
        };
        match &self.regime {
            Regime::Subcritical { energy } => branch(energy, true),
            Regime::Transcritical { energy } => branch(energy, *x <= self.crest),
            Regime::TranscriticalWithShock {
                upstream,
                downstream,
                jump,
            } => {
                if *x <= self.crest {
                    branch(upstream, true)
                } else if x < jump {
                    branch(upstream, false)
                } else {
                    branch(downstream, true)
                }
            }
        }
    }

    /// The jump position, if any.
    pub fn jump(&self) -> Option<&T> {
        match &self.regime {
            Regime::TranscriticalWithShock { jump, .. } => Some(jump),
            _ => None,
        }
    }
}

/// The exact dam break on a flat bottom: the Riemann problem (h_L, 0 | h_R, 0) at x₀, from
/// the exact solver of `wbsph-riemann`.
#[derive(Debug, Clone)]
pub struct DamBreak<T> {
    /// Dam position x₀.
    pub position: T,
    solution: ExactSolution<T>,
}

impl<T: Real> DamBreak<T> {
    /// Depths `left` and `right` at rest either side of `position`.
    pub fn new(left: T, right: T, position: T, gravity: &T) -> Self {
        let l = State::from_depth_velocity(left, T::zero());
        let r = State::from_depth_velocity(right, T::zero());
        Self {
            position,
            solution: solve_exact(&l, &r, gravity),
        }
    }

    /// (h, q) at x and time t > 0.
    pub fn at(&self, x: &T, t: &T) -> (T, T) {
        let s = self.solution.sample(&((x.clone() - &self.position) / t));
        (s.h, s.q)
    }
}

/// Thacker's planar surface oscillating in a parabolic bowl (Thacker, "Some exact solutions
/// to the nonlinear shallow-water wave equations", JFM 107, 1981; SWASHES §4.2.1): over
/// Z = h₀ ((x − c)²/a² − 1), with ω = √(2 g h₀)/a and an amplitude η,
///
/// u(t) = η ω sin(ω t),   H(x, t) = −(η h₀/a²) (2 (x − c) cos(ω t) + η cos²(ω t)),
///
/// h = max(0, H − Z) = h₀ max(0, 1 − ((x − c + η cos ω t)/a)²): a free surface that stays a
/// plane, and two shorelines x_± = c ± a − η cos(ω t) moving with the water. Periodic in
/// time with period 2π/ω. Derived here from the ansatz H linear in x, u uniform: mass
/// gives α' = 2 h₀ u/a², β' = −u α; momentum gives u' = −g α, hence u'' = −ω² u.
#[derive(Debug, Clone, PartialEq)]
pub struct ThackerPlanar<T> {
    /// h₀.
    pub depth: T,
    /// a.
    pub half_width: T,
    /// c.
    pub centre: T,
    /// η.
    pub amplitude: T,
    /// ω = √(2 g h₀)/a.
    pub frequency: T,
}

impl<T: Real> ThackerPlanar<T> {
    /// The oscillation of amplitude `amplitude` (η) in the bowl (h₀, a, c), gravity `g`.
    pub fn new(depth: T, half_width: T, centre: T, amplitude: T, g: &T) -> Self {
        let frequency = (g.clone() * &depth * T::from_int(2)).sqrt() / &half_width;
        Self {
            depth,
            half_width,
            centre,
            amplitude,
            frequency,
        }
    }

    /// SWASHES' case: h₀ = 0.5, a = 1, c = 2 (domain [0, 4]), η = 0.5.
    pub fn swashes(g: &T) -> Self {
        Self::new(
            T::from_ratio(1, 2),
            T::one(),
            T::from_int(2),
            T::from_ratio(1, 2),
            g,
        )
    }

    /// The bowl Z(x).
    pub fn topography(&self) -> crate::Topography<T> {
        crate::Topography::Parabola {
            depth: self.depth.clone(),
            half_width: self.half_width.clone(),
            centre: self.centre.clone(),
        }
    }

    /// The period 2π/ω.
    pub fn period(&self) -> T {
        T::pi() * T::from_int(2) / &self.frequency
    }

    /// (h, q) at x and time t.
    pub fn at(&self, x: &T, t: &T) -> (T, T) {
        let phase = self.frequency.clone() * t;
        let s =
            (x.clone() - &self.centre + self.amplitude.clone() * phase.cos()) / &self.half_width;
        let h = (self.depth.clone() * (T::one() - s.square())).max(T::zero());
        let u = self.amplitude.clone() * &self.frequency * phase.sin();
        let q = h.clone() * u;
        (h, q)
    }

    /// The shorelines (x₋, x₊) = c ∓ a − η cos(ω t) at time t.
    pub fn shorelines(&self, t: &T) -> (T, T) {
        let shift =
            self.centre.clone() - self.amplitude.clone() * (self.frequency.clone() * t).cos();
        (shift.clone() - &self.half_width, shift + &self.half_width)
    }

    /// Where the depth equals `tolerance` τ at time t, for 0 ≤ τ < h₀:
    /// c − η cos(ω t) ∓ a √(1 − τ/h₀), the extent of the water deeper than τ (the
    /// shorelines at τ = 0). A numerical wet extent read at a dry tolerance τ compares with
    /// this rather than with the shorelines: at τ = 1e-2 it lies a/100 inside them here.
    /// `None` for τ outside [0, h₀).
    pub fn wet_extent(&self, t: &T, tolerance: &T) -> Option<(T, T)> {
        if !(*tolerance >= T::zero() && *tolerance < self.depth) {
            return None;
        }
        let shift =
            self.centre.clone() - self.amplitude.clone() * (self.frequency.clone() * t).cos();
        let reach = (T::one() - tolerance.clone() / &self.depth).sqrt() * &self.half_width;
        Some((shift.clone() - &reach, shift + reach))
    }

    /// The free surface at t = 0, H = −(η h₀/a²)(2 (x − c) + η) = level + slope (x − c):
    /// (level, slope) of the initial plane.
    pub fn initial_plane(&self) -> (T, T) {
        let k = self.amplitude.clone() * &self.depth / self.half_width.square();
        let slope = -(k.clone() * T::from_int(2));
        let level = -(k * &self.amplitude);
        (level, slope)
    }
}
