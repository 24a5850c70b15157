//! The exact Riemann solver for the shallow-water equations (Toro, *Shock-capturing methods
//! for free-surface shallow flows*, Wiley 2001, chapters 5 and 6), at the precision of the
//! float type.

use crate::{physical_flux, Flux, NumericalFlux, State};
use wbsph_real::Real;

/// The kind of one of the two nonlinear waves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wave {
    /// Discontinuity obeying the Rankine–Hugoniot conditions (h_* > h_K).
    Shock,
    /// Centred expansion fan (h_* ≤ h_K), possibly ending at a dry front.
    Rarefaction,
}

/// The self-similar solution U(x/t) of a shallow-water Riemann problem.
///
/// Wet–wet problems have a star state (h_*, u_*) between a 1-wave and a 2-wave, h_* the root
/// of f(h) = f_L(h) + f_R(h) + u_R − u_L with
/// f_K(h) = 2(√(g h) − √(g h_K)) for h ≤ h_K (rarefaction) and
/// f_K(h) = (h − h_K) √(g (h + h_K)/(2 h h_K)) for h > h_K (shock), and
/// u_* = (u_L + u_R)/2 + (f_R(h_*) − f_L(h_*))/2.
/// A dry side, or u_R − u_L ≥ 2(c_L + c_R), gives rarefactions to a dry region instead.
#[derive(Debug, Clone)]
pub struct ExactSolution<T> {
    left: State<T>,
    right: State<T>,
    g: T,
    /// (h_*, u_*), or `None` when a dry region separates the waves.
    star: Option<(T, T)>,
    /// Newton iterations used for h_*.
    pub iterations: u32,
}

/// Solves the Riemann problem (`left`, `right`) exactly; h_* is converged by safeguarded
/// Newton iteration until the step is below 4ε h_* or the residual is at round-off level
/// for the type, not to a fixed tolerance.
pub fn solve_exact<T: Real>(left: &State<T>, right: &State<T>, g: &T) -> ExactSolution<T> {
    let zero = T::zero();
    let mut solution = ExactSolution {
        left: left.clone(),
        right: right.clone(),
        g: g.clone(),
        star: None,
        iterations: 0,
    };
    if left.h <= zero || right.h <= zero {
        return solution;
    }
    let cl = left.celerity(g);
    let cr = right.celerity(g);
    let du = right.u.clone() - &left.u;
    if du >= (cl.clone() + &cr) * T::from_int(2) {
        return solution;
    }
    // Two-rarefaction guess (Toro 2001, ch. 5): positive since no dry region forms.
    let guess = (cl.clone() + &cr) / T::from_int(2) - du.clone() / T::from_int(4);
    let mut h = guess.square() / g;
    let eps = T::epsilon();
    for iteration in 1..=200 {
        solution.iterations = iteration;
        let (fl, dfl) = wave_function(&h, &left.h, &cl, g);
        let (fr, dfr) = wave_function(&h, &right.h, &cr, g);
        let noise = (fl.abs() + fr.abs() + du.abs()) * &eps * T::from_int(4);
        let residual = fl + fr + &du;
        let step = residual.clone() / (dfl + dfr);
        let mut next = h.clone() - &step;
        if next <= zero {
            // f is increasing and concave: never needed from the guess, kept as a safeguard.
            next = h.clone() / T::from_int(2);
        }
        let done = step.abs() <= next.clone() * &eps * T::from_int(4) || residual.abs() <= noise;
        h = next;
        if done {
            break;
        }
    }
    let (fl, _) = wave_function(&h, &left.h, &cl, g);
    let (fr, _) = wave_function(&h, &right.h, &cr, g);
    let u = (left.u.clone() + &right.u + fr - fl) / T::from_int(2);
    solution.star = Some((h, u));
    solution
}

/// f_K(h) and f_K'(h) of [`ExactSolution`].
fn wave_function<T: Real>(h: &T, h_k: &T, c_k: &T, g: &T) -> (T, T) {
    if h <= h_k {
        let c = (g.clone() * h).sqrt();
        let value = (c.clone() - c_k) * T::from_int(2);
        (value, g.clone() / c)
    } else {
        let s = (g.clone() * (h.clone() + h_k) / (h.clone() * h_k * T::from_int(2))).sqrt();
        let jump = h.clone() - h_k;
        let derivative = s.clone() - jump.clone() * g / (h.square() * &s * T::from_int(4));
        (jump * s, derivative)
    }
}

impl<T: Real> ExactSolution<T> {
    /// The star state (h_*, u_*), if the waves are not separated by a dry region.
    pub fn star(&self) -> Option<(&T, &T)> {
        self.star.as_ref().map(|(h, u)| (h, u))
    }

    /// Kind of the 1-wave (left) and 2-wave (right).
    pub fn waves(&self) -> (Wave, Wave) {
        match &self.star {
            Some((h, _)) => (
                if *h > self.left.h {
                    Wave::Shock
                } else {
                    Wave::Rarefaction
                },
                if *h > self.right.h {
                    Wave::Shock
                } else {
                    Wave::Rarefaction
                },
            ),
            None => (Wave::Rarefaction, Wave::Rarefaction),
        }
    }

    fn dry() -> State<T> {
        State::from_depth_velocity(T::zero(), T::zero())
    }

    /// Shock speed of the wave on side K: u_K ∓ c_K √((h_* + h_K) h_* / (2 h_K²)).
    fn shock_speed(&self, side: &State<T>, h_star: &T, sign: i64) -> T {
        let ratio = (h_star.clone() + &side.h) * h_star / (side.h.square() * T::from_int(2));
        side.u.clone() + side.celerity(&self.g) * ratio.sqrt() * T::from_int(sign)
    }

    /// The leftmost and rightmost wave speeds (shock speeds, fan heads or dry fronts).
    pub fn extreme_speeds(&self) -> (T, T) {
        let (l, r, g) = (&self.left, &self.right, &self.g);
        let zero = T::zero();
        let two = T::from_int(2);
        let leftmost = if l.h > zero {
            match &self.star {
                Some((h, _)) if *h > l.h => self.shock_speed(l, h, -1),
                _ => l.u.clone() - l.celerity(g),
            }
        } else if r.h > zero {
            r.u.clone() - r.celerity(g) * &two
        } else {
            zero.clone()
        };
        let rightmost = if r.h > zero {
            match &self.star {
                Some((h, _)) if *h > r.h => self.shock_speed(r, h, 1),
                _ => r.u.clone() + r.celerity(g),
            }
        } else if l.h > zero {
            l.u.clone() + l.celerity(g) * &two
        } else {
            zero
        };
        (leftmost, rightmost)
    }

    /// max |λ| over the waves: the CFL speed.
    pub fn max_speed(&self) -> T {
        let (a, b) = self.extreme_speeds();
        a.abs().max(b.abs())
    }

    /// State in a left fan at ξ: u = (u_L + 2c_L + 2ξ)/3, c = (u_L + 2c_L − ξ)/3.
    fn left_fan(&self, xi: &T) -> State<T> {
        let invariant = self.left.u.clone() + self.left.celerity(&self.g) * T::from_int(2);
        let three = T::from_int(3);
        let u = (invariant.clone() + xi.clone() * T::from_int(2)) / &three;
        let c = (invariant - xi) / three;
        State::from_depth_velocity(c.square() / &self.g, u)
    }

    /// State in a right fan at ξ: u = (u_R − 2c_R + 2ξ)/3, c = (−u_R + 2c_R + ξ)/3.
    fn right_fan(&self, xi: &T) -> State<T> {
        let invariant = self.right.u.clone() - self.right.celerity(&self.g) * T::from_int(2);
        let three = T::from_int(3);
        let u = (invariant.clone() + xi.clone() * T::from_int(2)) / &three;
        let c = (xi.clone() - invariant) / three;
        State::from_depth_velocity(c.square() / &self.g, u)
    }

    /// U(ξ), ξ = x/t.
    pub fn sample(&self, xi: &T) -> State<T> {
        let (l, r, g) = (&self.left, &self.right, &self.g);
        let zero = T::zero();
        let two = T::from_int(2);
        let Some((h_star, u_star)) = &self.star else {
            // Dry region in the middle (or a dry side): fans to dry fronts.
            if l.h > zero {
                if *xi <= l.u.clone() - l.celerity(g) {
                    return l.clone();
                }
                if *xi < l.u.clone() + l.celerity(g) * &two {
                    return self.left_fan(xi);
                }
            }
            if r.h > zero {
                if *xi >= r.u.clone() + r.celerity(g) {
                    return r.clone();
                }
                if *xi > r.u.clone() - r.celerity(g) * &two {
                    return self.right_fan(xi);
                }
            }
            return Self::dry();
        };
        let star = || State::from_depth_velocity(h_star.clone(), u_star.clone());
        let c_star = (g.clone() * h_star).sqrt();
        if xi <= u_star {
            if *h_star > l.h {
                if *xi <= self.shock_speed(l, h_star, -1) {
                    l.clone()
                } else {
                    star()
                }
            } else if *xi <= l.u.clone() - l.celerity(g) {
                l.clone()
            } else if *xi >= u_star.clone() - &c_star {
                star()
            } else {
                self.left_fan(xi)
            }
        } else if *h_star > r.h {
            if *xi >= self.shock_speed(r, h_star, 1) {
                r.clone()
            } else {
                star()
            }
        } else if *xi >= r.u.clone() + r.celerity(g) {
            r.clone()
        } else if *xi <= u_star.clone() + &c_star {
            star()
        } else {
            self.right_fan(xi)
        }
    }
}

/// Godunov's flux: the physical flux of the exact solution at x/t = 0,
/// f = F(U(0; U_L, U_R)), from [`solve_exact`].
pub fn flux_godunov<T: Real>(left: &State<T>, right: &State<T>, g: &T) -> Flux<T> {
    let solution = solve_exact(left, right, g);
    let (mass, momentum) = physical_flux(&solution.sample(&T::zero()), g);
    Flux {
        mass,
        momentum,
        max_speed: solution.max_speed(),
    }
}

/// [`flux_godunov`] as a [`NumericalFlux`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Godunov;

impl NumericalFlux for Godunov {
    fn name(&self) -> &'static str {
        "godunov"
    }
    fn positivity_preserving(&self) -> bool {
        true
    }
    fn flux<T: Real>(&self, left: &State<T>, right: &State<T>, g: &T) -> Flux<T> {
        flux_godunov(left, right, g)
    }
}
