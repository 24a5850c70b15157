//! A fine 1D reference for radially symmetric flows on a flat bottom (the radial dam break),
//! generic in the float type.
//!
//! With h(r, t) and the radial velocity u(r, t), the planar shallow-water equations reduce to
//!
//! ∂_t (r h) + ∂_r (r h u) = 0,   ∂_t (r h u) + ∂_r (r (h u² + g h²/2)) = g h²/2,
//!
//! (Toro, *Shock-capturing methods for free-surface shallow flows*, 2001, §12.2). They are
//! solved by finite volumes on the cells [r_{i−½}, r_{i+½}] of [0, R], of volume
//! V_i = (r²_{i+½} − r²_{i−½})/2 = r_i Δr, in this conservative form: each face carries the
//! 1D numerical flux of its two reconstructed states times r_{i±½}, and the momentum gets the
//! source g h_i²/2 · Δr. Mass Σ V_i h_i is conserved to round-off; a state at rest stays at
//! rest exactly (the faces' pressure g h²/2 times r_{i+½} − r_{i−½} is the source). The face
//! r = 0 has weight 0 (no flux through the centre); the outer face is transmissive. Second
//! order: minmod slopes of h and u (Van Leer's MUSCL), SSP-RK2 (Shu & Osher 1988).

use crate::ModelError;
use wbsph_real::Real;
use wbsph_riemann::{Flux, FluxScratch, NumericalFlux, State};

/// A circular dam on a flat bottom: depth `inside` for r < `radius`, `outside` beyond, at
/// rest, gravity `gravity`.
#[derive(Debug, Clone, PartialEq)]
pub struct RadialDamBreak<T> {
    /// The dam's radius r₀.
    pub radius: T,
    /// Depth for r < r₀.
    pub inside: T,
    /// Depth for r > r₀.
    pub outside: T,
    /// g.
    pub gravity: T,
}

/// A radial solution at one time: cell averages of h and of the radial discharge q = h u on
/// [0, R].
#[derive(Debug, Clone, PartialEq)]
pub struct RadialSolution<T> {
    /// Δr.
    pub spacing: T,
    /// h_i.
    pub depth: Vec<T>,
    /// q_i = h_i u_i (radial).
    pub discharge: Vec<T>,
    /// Steps taken.
    pub steps: u64,
}

impl<T: Real> RadialSolution<T> {
    /// (h, q_r) at radius `r`, linear between cell centres (constant beyond the outer one,
    /// even about the centre).
    pub fn at(&self, r: &T) -> (T, T) {
        let n = self.depth.len();
        let s = r.clone().abs() / &self.spacing - T::from_ratio(1, 2);
        if !s.gt_zero() {
            // q is odd in r: linear from 0 at the centre to q_0 at Δr/2.
            let share = r.clone().abs() / &self.spacing * T::from_int(2);
            return (self.depth[0].clone(), self.discharge[0].clone() * share);
        }
        // The cell below, from f64 (a rounding there only moves t slightly outside [0, 1]).
        let i = s.as_f64().floor() as usize;
        if i + 1 >= n {
            return (self.depth[n - 1].clone(), self.discharge[n - 1].clone());
        }
        let t = s - T::from_int(i as i64);
        let lerp = |v: &[T]| v[i].clone() + (v[i + 1].clone() - &v[i]) * &t;
        (lerp(&self.depth), lerp(&self.discharge))
    }
}

impl<T: Real> RadialDamBreak<T> {
    /// The solution at `t_end` on `cells` cells of [0, `extent`], with `flux` and CFL
    /// number `cfl` (Δt = CFL Δr / max |λ|, ≤ ½ for the MUSCL scheme's positivity).
    pub fn solve<F: NumericalFlux>(
        &self,
        extent: &T,
        cells: usize,
        t_end: &T,
        cfl: &T,
        flux: F,
    ) -> Result<RadialSolution<T>, ModelError> {
        if !(cfl.is_finite() && cfl.gt_zero() && *cfl <= T::one()) {
            return Err(ModelError::Cfl(cfl.to_string()));
        }
        for (field, value) in [
            ("radius", &self.radius),
            ("inside", &self.inside),
            ("outside", &self.outside),
            ("extent", extent),
        ] {
            if !(value.is_finite() && value.gt_zero()) {
                return Err(ModelError::InvalidValue {
                    field,
                    index: 0,
                    x: "radial dam break".to_owned(),
                    value: value.to_string(),
                    requirement: "must be positive and finite",
                });
            }
        }
        let dr = extent.clone() / T::from_int(cells.max(2) as i64);
        let half = T::from_ratio(1, 2);
        let centre = |i: usize| (T::from_int(i as i64) + &half) * &dr;
        let mut h: Vec<T> = (0..cells)
            .map(|i| {
                if centre(i) < self.radius {
                    self.inside.clone()
                } else {
                    self.outside.clone()
                }
            })
            .collect();
        let mut q = vec![T::zero(); cells];
        let mut time = T::zero();
        let mut steps = 0;
        while time < *t_end {
            let (dh, dq, speed) = self.rates(&h, &q, &dr, flux);
            if !(speed.is_finite() && speed.gt_zero()) {
                return Err(ModelError::InvalidValue {
                    field: "speed",
                    index: 0,
                    x: "radial dam break".to_owned(),
                    value: speed.to_string(),
                    requirement: "must be positive and finite",
                });
            }
            let mut dt = cfl.clone() * &dr / speed;
            let remaining = t_end.clone() - &time;
            if remaining < dt {
                dt = remaining;
            }
            let h1: Vec<T> = (0..cells)
                .map(|i| h[i].clone() + dh[i].clone() * &dt)
                .collect();
            let q1: Vec<T> = (0..cells)
                .map(|i| q[i].clone() + dq[i].clone() * &dt)
                .collect();
            let (dh1, dq1, _) = self.rates(&h1, &q1, &dr, flux);
            for i in 0..cells {
                h[i] = (h[i].clone() + &h1[i] + dh1[i].clone() * &dt) * &half;
                q[i] = (q[i].clone() + &q1[i] + dq1[i].clone() * &dt) * &half;
                if !(h[i].is_finite() && h[i].gt_zero() && q[i].is_finite()) {
                    return Err(ModelError::InvalidValue {
                        field: "h",
                        index: i,
                        x: format!("r = {} at t = {}", centre(i), time),
                        value: h[i].to_string(),
                        requirement: "must stay positive and finite",
                    });
                }
            }
            time += &dt;
            steps += 1;
        }
        Ok(RadialSolution {
            spacing: dr,
            depth: h,
            discharge: q,
            steps,
        })
    }

    /// (dh/dt, dq/dt, max |λ|) of the cell averages.
    fn rates<F: NumericalFlux>(&self, h: &[T], q: &[T], dr: &T, flux: F) -> (Vec<T>, Vec<T>, T) {
        let n = h.len();
        let g = &self.gravity;
        let u: Vec<T> = (0..n).map(|i| q[i].clone() / &h[i]).collect();
        // Ghosts: the mirror at r = 0 (h, −u), a copy beyond R.
        let value = |v: &[T], k: isize, odd: bool| -> T {
            if k < 0 {
                let m = v[(-k - 1) as usize].clone();
                if odd {
                    -m
                } else {
                    m
                }
            } else {
                v[(k as usize).min(n - 1)].clone()
            }
        };
        let slope = |v: &[T], i: usize, odd: bool| {
            let k = i as isize;
            let (left, mid, right) = (value(v, k - 1, odd), &v[i], value(v, k + 1, odd));
            minmod(mid.clone() - &left, right - mid)
        };
        let half = T::from_ratio(1, 2);
        let sh: Vec<T> = (0..n).map(|i| slope(h, i, false) * &half).collect();
        let su: Vec<T> = (0..n).map(|i| slope(&u, i, true) * &half).collect();
        let mut dh = vec![T::zero(); n];
        let mut dq = vec![T::zero(); n];
        let mut speed = T::zero();
        let mut scratch = FluxScratch::new();
        let mut f = Flux {
            mass: T::zero(),
            momentum: T::zero(),
            max_speed: T::zero(),
        };
        // Face i + ½ between cells i and i + 1, for i = 0 .. n − 1 (the last one transmissive).
        let mut previous: Option<(T, T)> = None;
        for i in 0..n {
            let left = State::from_depth_velocity(h[i].clone() + &sh[i], u[i].clone() + &su[i]);
            let right = if i + 1 < n {
                State::from_depth_velocity(
                    h[i + 1].clone() - &sh[i + 1],
                    u[i + 1].clone() - &su[i + 1],
                )
            } else {
                left.clone()
            };
            // In place, the temporaries reused: the bits of `flux.flux` (NumericalFlux's
            // contract), without its per-face allocations and constant conversions.
            flux.flux_into(&left, &right, g, &mut scratch, &mut f);
            speed = speed.max(f.max_speed.clone());
            let r_face = T::from_int(i as i64 + 1) * dr;
            let (mass, momentum) = (f.mass.clone() * &r_face, f.momentum.clone() * &r_face);
            let (in_mass, in_momentum) = previous.take().unwrap_or((T::zero(), T::zero()));
            let volume = (T::from_int(i as i64) + &half) * dr * dr;
            let pressure = g.clone() * h[i].square() * &half * dr;
            dh[i] = (in_mass - &mass) / &volume;
            dq[i] = (in_momentum - &momentum + pressure) / &volume;
            previous = Some((mass, momentum));
        }
        (dh, dq, speed)
    }
}

/// minmod(a, b): the one of smaller magnitude if they have the same sign, else 0.
fn minmod<T: Real>(a: T, b: T) -> T {
    if a.gt_zero() && b.gt_zero() {
        a.min(b)
    } else if a < T::zero() && b < T::zero() {
        a.max(b)
    } else {
        T::zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wbsph_riemann::HllDavis;

    fn dam<T: Real>(inside: i64) -> RadialDamBreak<T> {
        RadialDamBreak {
            radius: T::from_ratio(1, 2),
            inside: T::from_int(inside),
            outside: T::one(),
            gravity: T::from_ratio(981, 100),
        }
    }

    /// Σ V_i h_i with V_i = r_i Δr.
    fn mass<T: Real>(s: &RadialSolution<T>) -> T {
        (s.depth.iter().enumerate()).fold(T::zero(), |m, (i, h)| {
            let r = (T::from_int(i as i64) + T::from_ratio(1, 2)) * &s.spacing;
            m + r * &s.spacing * h
        })
    }

    /// Mass is conserved to round-off while no wave has reached r = R (a few ε per step on
    /// the total), and water at rest stays at rest to round-off (the faces' pressure and the
    /// source cancel up to the rounding of r_{i±½}: 16 ε of g h²/2).
    fn conserves_and_rests<T: Real>() {
        let (extent, t) = (T::from_int(3), T::from_ratio(1, 5));
        let cfl = T::from_ratio(1, 2);
        let start = dam::<T>(2)
            .solve(&extent, 300, &T::from_ratio(1, 1_000_000), &cfl, HllDavis)
            .unwrap();
        let end = dam::<T>(2).solve(&extent, 300, &t, &cfl, HllDavis).unwrap();
        let (m0, m1) = (mass(&start), mass(&end));
        let drift = ((m1 - &m0) / &m0).abs();
        let bound = T::epsilon() * T::from_int(8 * end.steps as i64);
        assert!(drift <= bound, "mass drift {drift} > {bound}");
        let rest = dam::<T>(1).solve(&extent, 300, &t, &cfl, HllDavis).unwrap();
        let scale = T::from_ratio(981, 200) * T::from_int(16) * T::epsilon();
        for (i, q) in rest.discharge.iter().enumerate() {
            assert!(q.clone().abs() <= scale, "cell {i}: q = {q}");
        }
    }

    #[test]
    fn radial_reference_conserves_mass_and_rest_f64() {
        conserves_and_rests::<f64>();
    }

    #[test]
    fn radial_reference_conserves_mass_and_rest_quad() {
        conserves_and_rests::<wbsph_real::Quad>();
    }

    /// The plane's L1 distance Σ 2π r Δr |h_N(r) − h_8000(r)| (m³, as the planar errors are
    /// measured) on [0, 2√2] at t = 0.2 s falls by a factor ≥ 1.4 per doubling of N
    /// (measured factors 2.2 … 2.6, orders 1.1 … 1.4), and is below 3e-3 at 4000 cells
    /// (measured 2.0e-3): a 4000-cell reference, the CLI's, is far finer than the planar
    /// clouds' errors (0.28 m³ at 200 × 200).
    #[test]
    fn radial_reference_converges() {
        let (extent, t, cfl) = (3.0, 0.2, 0.5);
        let fine = dam::<f64>(2)
            .solve(&extent, 8000, &t, &cfl, HllDavis)
            .unwrap();
        let mut previous: Option<f64> = None;
        for n in [500, 1000, 2000, 4000] {
            let coarse = dam::<f64>(2).solve(&extent, n, &t, &cfl, HllDavis).unwrap();
            let samples = 20000;
            let dr = 2.0 * 2f64.sqrt() / samples as f64;
            let distance: f64 = (0..samples)
                .map(|k| {
                    let r = (k as f64 + 0.5) * dr;
                    2.0 * core::f64::consts::PI * r * dr * (coarse.at(&r).0 - fine.at(&r).0).abs()
                })
                .sum();
            if let Some(p) = previous {
                eprintln!(
                    "N = {n}: L1 distance {distance:.3e}, order {:.2}",
                    (p / distance).log2()
                );
                assert!(distance * 1.4 <= p, "N = {n}: {distance} after {p}");
            } else {
                eprintln!("N = {n}: L1 distance {distance:.3e}");
            }
            previous = Some(distance);
        }
        assert!(previous.unwrap() <= 3e-3, "{previous:?}");
    }
}
