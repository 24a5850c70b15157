//! Thacker's two exact solutions in a paraboloid (W. C. Thacker, J. Fluid Mech. 107, 1981),
//! in the float type `T`: the planar surface that turns around the bowl's axis (the SWASHES
//! benchmark “planar surface in a paraboloid”, Delestre et al. 2013; GeoClaw's
//! `bowl-slosh`), and the radially symmetric curved surface that breathes in and out
//! (SWASHES' “radially symmetrical paraboloid”). Both have a moving circular shoreline.

use nalgebra::Vector2;
use wbsph_real::Real;

/// The bowl Z = h₀ (r²/a² − 1) (r the distance to `centre`) and the planar surface
///
/// h(x, t) = max(0, (η h₀/a²)(2 x′ cos ωt + 2 y′ sin ωt − η) − Z),
/// u(t) = −η ω sin ωt,   v(t) = η ω cos ωt   (where h > 0),
///
/// with (x′, y′) = x − centre and ω = √(2 g h₀)/a: the exact solution of the shallow-water
/// equations without friction, periodic of period 2π/ω. SWASHES' case: [0, 4]², a = 1,
/// h₀ = 0.1, η = 0.5, centre (2, 2).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarThacker<T> {
    /// a: the bowl's radius at Z = 0.
    pub radius: T,
    /// h₀: the depth at the centre at rest.
    pub depth: T,
    /// η: the amplitude of the motion.
    pub amplitude: T,
    /// The bowl's axis.
    pub centre: [T; 2],
    /// g.
    pub gravity: T,
}

impl<T: Real> PlanarThacker<T> {
    /// SWASHES' case: a = 1, h₀ = 0.1, η = 0.5, centre (2, 2) in [0, 4]², g = `gravity`.
    pub fn swashes(gravity: &T) -> Self {
        Self {
            radius: T::one(),
            depth: T::from_ratio(1, 10),
            amplitude: T::from_ratio(1, 2),
            centre: [T::from_int(2), T::from_int(2)],
            gravity: gravity.clone(),
        }
    }

    /// ω = √(2 g h₀)/a.
    pub fn frequency(&self) -> T {
        (T::from_int(2) * &self.gravity * &self.depth).sqrt() / &self.radius
    }

    /// The period 2π/ω.
    pub fn period(&self) -> T {
        T::pi() * T::from_int(2) / self.frequency()
    }

    /// (x′, y′) = x − centre.
    fn offset(&self, p: &Vector2<T>) -> [T; 2] {
        [p.x.clone() - &self.centre[0], p.y.clone() - &self.centre[1]]
    }

    /// Z = h₀ (r²/a² − 1).
    pub fn bottom(&self, p: &Vector2<T>) -> T {
        let [dx, dy] = self.offset(p);
        let r2 = dx.square() + dy.square();
        self.depth.clone() * (r2 / self.radius.square() - T::one())
    }

    /// The free surface's plane at t: (η h₀/a²)(2 x′ cos ωt + 2 y′ sin ωt − η) (above the
    /// bowl where wet).
    pub fn surface(&self, p: &Vector2<T>, t: &T) -> T {
        let [dx, dy] = self.offset(p);
        let phase = self.frequency() * t;
        let tilt = (dx * phase.cos() + dy * phase.sin()) * T::from_int(2) - &self.amplitude;
        self.amplitude.clone() * &self.depth / self.radius.square() * tilt
    }

    /// (u, v)(t) = (−η ω sin ωt, η ω cos ωt): the velocity of the wet region.
    pub fn velocity(&self, t: &T) -> [T; 2] {
        let phase = self.frequency() * t;
        let speed = self.amplitude.clone() * self.frequency();
        [-(speed.clone() * phase.sin()), speed * phase.cos()]
    }

    /// h(x, t) and (u, v)(t) where wet, (0, (0, 0)) where dry.
    pub fn state(&self, p: &Vector2<T>, t: &T) -> (T, [T; 2]) {
        let h = self.surface(p, t) - self.bottom(p);
        if !h.gt_zero() {
            return (T::zero(), [T::zero(), T::zero()]);
        }
        (h, self.velocity(t))
    }
}

/// The same bowl Z = h₀ (r²/a² − 1) and the radially symmetric surface
///
/// H(r, t) = h₀ (√(1 − A²)/(1 − A cos ωt) − 1 − (r²/a²)((1 − A²)/(1 − A cos ωt)² − 1)),
/// h = max(0, H − Z),   (u, v) = ω A sin ωt / (2 (1 − A cos ωt)) (x′, y′)   (where h > 0),
///
/// with A = (a² − r₀²)/(a² + r₀²), ω = √(8 g h₀)/a and r₀ the shoreline's radius at t = 0,
/// when the water is at rest: periodic of period 2π/ω. SWASHES' case: [0, 4]², a = 1,
/// r₀ = 0.8, h₀ = 0.1, centre (2, 2).
#[derive(Debug, Clone, PartialEq)]
pub struct RadialThacker<T> {
    /// a.
    pub radius: T,
    /// h₀.
    pub depth: T,
    /// r₀: the shoreline's radius at t = 0.
    pub shoreline: T,
    /// The bowl's axis.
    pub centre: [T; 2],
    /// g.
    pub gravity: T,
}

impl<T: Real> RadialThacker<T> {
    /// SWASHES' case: a = 1, r₀ = 0.8, h₀ = 0.1, centre (2, 2) in [0, 4]², g = `gravity`.
    pub fn swashes(gravity: &T) -> Self {
        Self {
            radius: T::one(),
            depth: T::from_ratio(1, 10),
            shoreline: T::from_ratio(4, 5),
            centre: [T::from_int(2), T::from_int(2)],
            gravity: gravity.clone(),
        }
    }

    /// ω = √(8 g h₀)/a.
    pub fn frequency(&self) -> T {
        (T::from_int(8) * &self.gravity * &self.depth).sqrt() / &self.radius
    }

    /// The period 2π/ω.
    pub fn period(&self) -> T {
        T::pi() * T::from_int(2) / self.frequency()
    }

    /// A = (a² − r₀²)/(a² + r₀²).
    fn eccentricity(&self) -> T {
        let (a2, r2) = (self.radius.square(), self.shoreline.square());
        (a2.clone() - &r2) / (a2 + r2)
    }

    /// Z = h₀ (r²/a² − 1).
    pub fn bottom(&self, p: &Vector2<T>) -> T {
        self.bowl().bottom(p)
    }

    /// The planar solution's bowl (the same Z).
    fn bowl(&self) -> PlanarThacker<T> {
        PlanarThacker {
            radius: self.radius.clone(),
            depth: self.depth.clone(),
            amplitude: T::zero(),
            centre: self.centre.clone(),
            gravity: self.gravity.clone(),
        }
    }

    /// H(r, t) (above the bowl where wet).
    pub fn surface(&self, p: &Vector2<T>, t: &T) -> T {
        let a = self.eccentricity();
        let denominator = T::one() - a.clone() * (self.frequency() * t).cos();
        let one_minus_a2 = T::one() - a.square();
        let [dx, dy] = self.bowl().offset(p);
        let r2 = (dx.square() + dy.square()) / self.radius.square();
        let first = one_minus_a2.sqrt() / &denominator;
        let second = one_minus_a2 / denominator.square() - T::one();
        self.depth.clone() * (first - T::one() - r2 * second)
    }

    /// (u, v) at `p` and `t` where wet.
    pub fn velocity(&self, p: &Vector2<T>, t: &T) -> [T; 2] {
        let a = self.eccentricity();
        let phase = self.frequency() * t;
        let rate =
            self.frequency() * &a * phase.sin() / ((T::one() - a * phase.cos()) * T::from_int(2));
        self.bowl().offset(p).map(|d| d * &rate)
    }

    /// h(x, t) and (u, v) where wet, (0, (0, 0)) where dry.
    pub fn state(&self, p: &Vector2<T>, t: &T) -> (T, [T; 2]) {
        let h = self.surface(p, t) - self.bottom(p);
        if !h.gt_zero() {
            return (T::zero(), [T::zero(), T::zero()]);
        }
        (h, self.velocity(p, t))
    }
}

/// One of Thacker's solutions in the plane.
#[derive(Debug, Clone, PartialEq)]
pub enum Thacker2d<T> {
    /// The planar surface ([`PlanarThacker`]).
    Planar(PlanarThacker<T>),
    /// The radially symmetric surface ([`RadialThacker`]).
    Radial(RadialThacker<T>),
}

impl<T: Real> Thacker2d<T> {
    /// h(x, t) and (u, v) where wet, (0, (0, 0)) where dry.
    pub fn state(&self, p: &Vector2<T>, t: &T) -> (T, [T; 2]) {
        match self {
            Thacker2d::Planar(s) => s.state(p, t),
            Thacker2d::Radial(s) => s.state(p, t),
        }
    }

    /// Z.
    pub fn bottom(&self, p: &Vector2<T>) -> T {
        match self {
            Thacker2d::Planar(s) => s.bottom(p),
            Thacker2d::Radial(s) => s.bottom(p),
        }
    }

    /// The free surface (above the bowl where wet).
    pub fn surface(&self, p: &Vector2<T>, t: &T) -> T {
        match self {
            Thacker2d::Planar(s) => s.surface(p, t),
            Thacker2d::Radial(s) => s.surface(p, t),
        }
    }

    /// The period.
    pub fn period(&self) -> T {
        match self {
            Thacker2d::Planar(s) => s.period(),
            Thacker2d::Radial(s) => s.period(),
        }
    }

    /// g.
    pub fn gravity(&self) -> &T {
        match self {
            Thacker2d::Planar(s) => &s.gravity,
            Thacker2d::Radial(s) => &s.gravity,
        }
    }

    /// h₀.
    pub fn depth(&self) -> &T {
        match self {
            Thacker2d::Planar(s) => &s.depth,
            Thacker2d::Radial(s) => &s.depth,
        }
    }
}

// Checked at 113 bits: MPFR's precisions need the feature `mpfr`.
#[cfg(all(test, feature = "mpfr"))]
mod tests {
    use super::*;
    use wbsph_real::Quad;

    /// Each solution solves the equations: by central differences of step δ in x, y and t,
    /// the residuals of mass and momentum at wet points are O(δ²) (checked at 113 bits with
    /// δ = 1e-6, where the truncation is 1e-12 and the round-off 1e-28: residual ≤ 1e-9 of
    /// the terms' size), and the motion is periodic to round-off.
    #[test]
    fn solves_the_shallow_water_equations() {
        type T = Quad;
        let g = T::from_ratio(981, 100);
        let planar = Thacker2d::Planar(PlanarThacker::<T>::swashes(&g));
        let radial = Thacker2d::Radial(RadialThacker::<T>::swashes(&g));
        let points = [
            (1.8, 2.3, 0.4),
            (1.6, 1.9, 1.9),
            (2.0, 2.0, 3.1),
            (2.5, 1.7, 0.7),
        ];
        for (th, (x, y, t)) in [&planar, &radial]
            .into_iter()
            .flat_map(|th| points.map(|p| (th, p)))
        {
            solves_at(th, (x, y, t));
        }
    }

    fn solves_at(th: &Thacker2d<Quad>, (x, y, t): (f64, f64, f64)) {
        type T = Quad;
        let d = T::parse_decimal("1e-6").unwrap();
        let two_d = d.clone() * T::from_int(2);
        {
            let p = Vector2::new(T::from_f64_rounded(x), T::from_f64_rounded(y));
            let t = T::from_f64_rounded(t);
            let at = |dx: i64, dy: i64, dt: i64| {
                let q = Vector2::new(
                    p.x.clone() + d.clone() * T::from_int(dx),
                    p.y.clone() + d.clone() * T::from_int(dy),
                );
                th.state(&q, &(t.clone() + d.clone() * T::from_int(dt)))
            };
            let (h, [u, v]) = at(0, 0, 0);
            assert!(h.gt_zero(), "({x}, {y}) is wet");
            let diff = |f: &dyn Fn(i64, i64, i64) -> T, axis: usize| {
                let (a, b) = match axis {
                    0 => (f(1, 0, 0), f(-1, 0, 0)),
                    1 => (f(0, 1, 0), f(0, -1, 0)),
                    _ => (f(0, 0, 1), f(0, 0, -1)),
                };
                (a - b) / &two_d
            };
            let g = th.gravity().clone();
            let hf = |a, b, c| at(a, b, c).0;
            let qx = |a, b, c| {
                let (h, [u, _]) = at(a, b, c);
                h * u
            };
            let qy = |a, b, c| {
                let (h, [_, v]) = at(a, b, c);
                h * v
            };
            let zf = |a: i64, b: i64, _: i64| {
                th.bottom(&Vector2::new(
                    p.x.clone() + d.clone() * T::from_int(a),
                    p.y.clone() + d.clone() * T::from_int(b),
                ))
            };
            // h_t + (hu)_x + (hv)_y = 0.
            let mass = diff(&hf, 2) + diff(&qx, 0) + diff(&qy, 1);
            // (hu)_t + (hu² + g h²/2)_x + (huv)_y = −g h Z_x, and likewise for v.
            let fxx = |a, b, c| {
                let (h, [u, _]) = at(a, b, c);
                h.clone() * &u * &u + g.clone() * &h * &h / T::from_int(2)
            };
            let fxy = |a, b, c| {
                let (h, [u, v]) = at(a, b, c);
                h * u * v
            };
            let fyy = |a, b, c| {
                let (h, [_, v]) = at(a, b, c);
                h.clone() * &v * &v + g.clone() * &h * &h / T::from_int(2)
            };
            let mom_x =
                diff(&qx, 2) + diff(&fxx, 0) + diff(&fxy, 1) + g.clone() * &h * diff(&zf, 0);
            let mom_y =
                diff(&qy, 2) + diff(&fxy, 0) + diff(&fyy, 1) + g.clone() * &h * diff(&zf, 1);
            let scale = g.clone() * &h * th.depth().clone();
            let tol = T::parse_decimal("1e-9").unwrap();
            for (name, r) in [("mass", mass), ("x", mom_x), ("y", mom_y)] {
                assert!(r.abs() <= tol.clone() * &scale, "{name} at ({x}, {y}): {r}");
            }
            let later = th.state(&p, &(t.clone() + th.period()));
            assert!(
                (later.0 - &h).abs() <= T::epsilon() * T::from_int(64),
                "period"
            );
            let _ = (u, v);
        }
    }
}
