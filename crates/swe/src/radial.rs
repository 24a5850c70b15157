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
        let mut work = RadialWork::new(cells, &dr);
        // The first stage's state U¹ = Uⁿ + Δt L(Uⁿ).
        let (mut h1, mut q1) = (vec![T::zero(); cells], vec![T::zero(); cells]);
        let mut time = T::zero();
        let mut steps = 0;
        while time < *t_end {
            let speed = self.rates(&h, &q, flux, &mut work);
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
            let (dh, dq) = (&work.depth_rate, &work.discharge_rate);
            for i in 0..cells {
                h1[i].assign_mul(&dh[i], &dt);
                h1[i] += &h[i];
                q1[i].assign_mul(&dq[i], &dt);
                q1[i] += &q[i];
            }
            self.rates(&h1, &q1, flux, &mut work);
            let (dh1, dq1) = (&work.depth_rate, &work.discharge_rate);
            for i in 0..cells {
                h[i] = (h[i].clone() + &h1[i] + dh1[i].clone() * &dt) * &half;
                q[i] = (q[i].clone() + &q1[i] + dq1[i].clone() * &dt) * &half;
            }
            // Checked in a pass of its own, which leaves the update above branch-free, and
            // without early exits (f64 compares whole vectors); the cell found afterwards.
            let fine = |(h, q): (&T, &T)| h.is_finite() & h.gt_zero() & q.is_finite();
            let all_fine = h.iter().zip(&q).fold(true, |all, cell| all & fine(cell));
            if let Some(i) = (!all_fine)
                .then(|| h.iter().zip(&q).position(|cell| !fine(cell)))
                .flatten()
            {
                return Err(ModelError::InvalidValue {
                    field: "h",
                    index: i,
                    x: format!("r = {} at t = {}", centre(i), time),
                    value: h[i].to_string(),
                    requirement: "must stay positive and finite",
                });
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

    /// (dh/dt, dq/dt) of the cell averages into `work`'s rates; returns max |λ|.
    fn rates<F: NumericalFlux>(&self, h: &[T], q: &[T], flux: F, work: &mut RadialWork<T>) -> T {
        let n = h.len();
        let g = &self.gravity;
        let RadialWork {
            spacing: dr,
            face_radius,
            volume,
            velocity: u,
            depth_slope: sh,
            velocity_slope: su,
            depth_rate: dh,
            discharge_rate: dq,
        } = work;
        // Every slice cut to n: indices checked below n need no bounds checks.
        let (h, q) = (&h[..n], &q[..n]);
        let (u, sh, su) = (&mut u[..n], &mut sh[..n], &mut su[..n]);
        let (dh, dq) = (&mut dh[..n], &mut dq[..n]);
        let (face_radius, volume) = (&face_radius[..n], &volume[..n]);
        // Temporaries local to the call: in f64 they live in registers (held in `work`,
        // they were stored and reloaded every face); in MPFR, allocated once per stage.
        let zero = T::zero();
        let state = || State {
            h: zero.clone(),
            u: zero.clone(),
            q: zero.clone(),
        };
        let (mut left, mut right) = (state(), state());
        let mut scratch = FluxScratch::new();
        let mut f = Flux::zero();
        let [mut mass, mut momentum, mut pressure] = core::array::from_fn(|_| zero.clone());
        // No flux through the centre: the face r = 0 has weight 0.
        let (mut in_mass, mut in_momentum) = (zero.clone(), zero.clone());
        for ((u, q), h) in u.iter_mut().zip(q).zip(h) {
            u.assign_div(q, h);
        }
        half_slopes(h, false, sh);
        half_slopes(u, true, su);
        let mut speed = T::zero();
        // Face i + ½ between cells i and i + 1, for i = 0 .. n − 1 (the last one transmissive).
        for i in 0..n {
            left.h.assign_add(&h[i], &sh[i]);
            left.u.assign_add(&u[i], &su[i]);
            left.q.assign_mul(&left.h, &left.u);
            if i + 1 < n {
                right.h.assign_sub(&h[i + 1], &sh[i + 1]);
                right.u.assign_sub(&u[i + 1], &su[i + 1]);
                right.q.assign_mul(&right.h, &right.u);
            } else {
                right.clone_from(&left);
            }
            // In place, the temporaries reused: the bits of `flux.flux` (NumericalFlux's
            // contract), without its per-face allocations and constant conversions.
            flux.flux_into(&left, &right, g, &mut scratch, &mut f);
            if f.max_speed > speed {
                speed.clone_from(&f.max_speed);
            }
            mass.assign_mul(&f.mass, &face_radius[i]);
            momentum.assign_mul(&f.momentum, &face_radius[i]);
            // g h_i² ½ Δr
            pressure.assign_mul(&h[i], &h[i]);
            pressure *= g;
            pressure.halve();
            pressure *= &*dr;
            // The numerators here, the divisions by V_i in a pass of their own (which f64
            // vectorizes, two divisions an instruction).
            dh[i].assign_sub(&in_mass, &mass);
            dq[i].assign_sub(&in_momentum, &momentum);
            dq[i] += &pressure;
            core::mem::swap(&mut in_mass, &mut mass);
            core::mem::swap(&mut in_momentum, &mut momentum);
        }
        for ((dh, dq), volume) in dh.iter_mut().zip(dq.iter_mut()).zip(volume.iter()) {
            *dh /= volume;
            *dq /= volume;
        }
        speed
    }
}

/// Storage of one [`RadialDamBreak::solve`], made once: the geometry (Δr, r_{i+½}, V_i) and
/// the cells' velocities, slopes and rates.
struct RadialWork<T> {
    spacing: T,
    /// r_{i+½} = (i + 1) Δr.
    face_radius: Vec<T>,
    /// V_i = (i + ½) Δr Δr.
    volume: Vec<T>,
    velocity: Vec<T>,
    depth_slope: Vec<T>,
    velocity_slope: Vec<T>,
    depth_rate: Vec<T>,
    discharge_rate: Vec<T>,
}

impl<T: Real> RadialWork<T> {
    fn new(cells: usize, dr: &T) -> Self {
        let half = T::from_ratio(1, 2);
        let zeros = || vec![T::zero(); cells];
        Self {
            spacing: dr.clone(),
            face_radius: (0..cells).map(|i| T::from_int(i as i64 + 1) * dr).collect(),
            volume: (0..cells)
                .map(|i| (T::from_int(i as i64) + &half) * dr * dr)
                .collect(),
            velocity: zeros(),
            depth_slope: zeros(),
            velocity_slope: zeros(),
            depth_rate: zeros(),
            discharge_rate: zeros(),
        }
    }
}

/// slopes_i ← ½ minmod(v_i − v_{i−1}, v_{i+1} − v_i), with the ghosts of `rates`: the mirror
/// at r = 0 (v_{−1} = ±v_0, − for the `odd` velocity) and a copy beyond R (v_n = v_{n−1}).
/// The interior cells in a loop of their own, which f64 vectorizes; kept out of line, where
/// the slices are known not to overlap (inlined into `rates`, the loop stayed scalar).
#[inline(never)]
fn half_slopes<T: Real>(v: &[T], odd: bool, slopes: &mut [T]) {
    let n = v.len();
    if n == 0 {
        return;
    }
    let half = T::from_ratio(1, 2);
    let slope =
        |below: &T, mid: &T, above: &T| minmod(mid.clone() - below, above.clone() - mid) * &half;
    let ghost = if odd { -v[0].clone() } else { v[0].clone() };
    slopes[0] = slope(&ghost, &v[0], &v[1.min(n - 1)]);
    if n > 1 {
        for (s, w) in slopes[1..n - 1].iter_mut().zip(v.windows(3)) {
            *s = slope(&w[0], &w[1], &w[2]);
        }
        slopes[n - 1] = slope(&v[n - 2], &v[n - 1], &v[n - 1]);
    }
}

/// minmod(a, b): the one of smaller magnitude if they have the same sign, else 0 (and 0 if
/// either is NaN). Every choice hangs on one comparison made beforehand, and f64 makes each
/// a mask instead of a branch (these signs change with the data: the branches were
/// mispredicted 8.7 million times in a 4000-cell reference, by callgrind's branch
/// simulation, 0.35 million with the masks), and vectorizes the slopes' loop.
fn minmod<T: Real>(a: T, b: T) -> T {
    let zero = T::zero();
    let (a_positive, a_negative) = (a.gt_zero(), a < zero);
    let (b_positive, b_negative) = (b.gt_zero(), b < zero);
    // (lower, upper) = (min, max) as Real::min and Real::max pick them, where they are
    // used: on a tie the max would be `a`, not `b`, the same value but for ±0, and zeros
    // never reach the max (it is taken only if both are negative).
    let (lower, upper) = if b < a { (b, a) } else { (a, b) };
    let both_positive = if b_positive { lower } else { zero.clone() };
    let both_negative = if b_negative { upper } else { zero.clone() };
    let negative = if a_negative { both_negative } else { zero };
    if a_positive {
        both_positive
    } else {
        negative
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

    /// minmod picks what its definition picks, bit for bit: signed zeros, ties, infinities
    /// and NaN (0 when either is NaN) among the values.
    #[test]
    fn minmod_is_its_definition() {
        let definition = |a: f64, b: f64| {
            if a > 0.0 && b > 0.0 {
                a.min(b)
            } else if a < 0.0 && b < 0.0 {
                a.max(b)
            } else {
                0.0
            }
        };
        let values = [
            -f64::INFINITY,
            -2.0,
            -1.0,
            -1e-300,
            -0.0,
            0.0,
            5e-324,
            1.0,
            2.0,
            f64::INFINITY,
            f64::NAN,
        ];
        for a in values {
            for b in values {
                let (got, want) = (minmod(a, b), definition(a, b));
                assert_eq!(got.to_bits(), want.to_bits(), "minmod({a}, {b}) = {got}");
            }
        }
    }

    /// A solve whose values overflow (a dam of 1e300 m: g h²/2 is infinite) stops with an
    /// error naming the field, the cell and the time.
    #[test]
    fn radial_reference_reports_an_overflow() {
        let dam = RadialDamBreak {
            inside: 1e300,
            ..dam::<f64>(1)
        };
        let err = dam.solve(&3.0, 300, &0.2, &0.5, HllDavis).unwrap_err();
        let ModelError::InvalidValue {
            field, index, x, ..
        } = &err
        else {
            panic!("{err}")
        };
        // The first cell, in the first step: the dam's centre, where q/h is ∞/∞.
        assert_eq!((*field, *index), ("h", 0), "{err}");
        assert!(x.contains("r = 0.005 at t = 0"), "{err}");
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

    #[cfg(feature = "mpfr")]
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
