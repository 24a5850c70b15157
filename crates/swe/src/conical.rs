//! The conical island of Briggs, Synolakis, Harkins & Green (1995), "Laboratory experiments
//! of tsunami runup on a circular island", Pure Appl. Geophys. 144: a truncated cone in a
//! basin of still water, struck by a solitary wave; the standard 2D run-up benchmark
//! (NTHMP's benchmark 6, GeoClaw's and Basilisk's validation).

use crate::TimeSeries;
use nalgebra::Vector2;
use wbsph_real::Real;

/// The basin, the cone and the wave, every length in metres at the precision of `T`:
///
/// - still depth d = 0.32 over a flat bottom, the basin [0, 25.92] × [0, 27.6];
/// - the cone centred at (12.96, 13.80): toe radius 3.6, crest radius 1.1, height 0.625
///   (slope 1 : 4), so its top 0.305 m stands out of the water;
/// - a solitary wave of amplitude A = (H/d) d entering through x = 0 as the level
///   H_b(t) = d + A (sech²(k c (t − t₀)) − sech²(k c t₀)), k = √(3A / (4 d³)),
///   c = √(g (d + A)), the crest at x = 0 at t₀: the shallow-water solitary wave at the
///   wave maker, lowered by its own value at t = 0 and t = 2 t₀ so that it starts and ends
///   at the still level exactly.
///
/// Briggs et al.'s case B has H/d = 0.09 (A = 0.0288 m). Their gauges 6, 9, 16 and 22 stand
/// at (9.36, 13.80) (the cone's toe, in front), (10.36, 13.80) (on its front slope),
/// (12.96, 11.22) (its side) and (15.56, 13.80) (behind it), [`GAUGES`](Self::GAUGES).
#[derive(Debug, Clone, PartialEq)]
pub struct ConicalIsland<T> {
    /// d.
    pub depth: T,
    /// The cone's centre.
    pub centre: [T; 2],
    /// Radius of the cone's foot.
    pub toe_radius: T,
    /// Radius of its flat top.
    pub crest_radius: T,
    /// Its height above the basin's floor.
    pub height: T,
    /// The wave's amplitude A.
    pub amplitude: T,
    /// g.
    pub gravity: T,
    /// t₀: when the crest passes the wave maker.
    pub crest_time: T,
}

impl<T: Real> ConicalIsland<T> {
    /// Briggs et al.'s gauges 6, 9, 16 and 22 as (name, x, y) in decimals.
    pub const GAUGES: [(&'static str, &'static str, &'static str); 4] = [
        ("g6", "9.36", "13.80"),
        ("g9", "10.36", "13.80"),
        ("g16", "12.96", "11.22"),
        ("g22", "15.56", "13.80"),
    ];

    /// The basin's upper corner (25.92, 27.6); the lower one is the origin.
    pub fn basin() -> [T; 2] {
        [T::from_ratio(2592, 100), T::from_ratio(276, 10)]
    }

    /// Briggs et al.'s set-up with the wave of relative amplitude H/d = `relative` (a
    /// ratio: case B is (9, 100)), g = `gravity`, t₀ = 2.5 s.
    pub fn briggs(relative: (i64, i64), gravity: &T) -> Self {
        let depth = T::from_ratio(32, 100);
        let amplitude = T::from_ratio(relative.0, relative.1) * &depth;
        Self {
            centre: [T::from_ratio(1296, 100), T::from_ratio(1380, 100)],
            toe_radius: T::from_ratio(36, 10),
            crest_radius: T::from_ratio(11, 10),
            height: T::from_ratio(625, 1000),
            amplitude,
            depth,
            gravity: gravity.clone(),
            crest_time: T::from_ratio(5, 2),
        }
    }

    /// The bottom: the height on the crest (r ≤ crest radius), falling linearly to 0 at the
    /// toe, 0 beyond.
    pub fn bottom(&self, p: &Vector2<T>) -> T {
        let dx = p.x.clone() - &self.centre[0];
        let dy = p.y.clone() - &self.centre[1];
        let r = (dx.square() + dy.square()).sqrt();
        if r <= self.crest_radius {
            self.height.clone()
        } else if r < self.toe_radius {
            let fall = self.toe_radius.clone() - &self.crest_radius;
            self.height.clone() * (self.toe_radius.clone() - r) / fall
        } else {
            T::zero()
        }
    }

    /// k c, the solitary wave's rate in time at the wave maker (1/s).
    fn rate(&self) -> T {
        let four = T::from_int(4);
        let k = (T::from_int(3) * &self.amplitude / (four * self.depth.powi(3))).sqrt();
        let c = (self.gravity.clone() * (self.depth.clone() + &self.amplitude)).sqrt();
        k * c
    }

    /// The level H_b(t) of the wave maker (see [`ConicalIsland`]).
    pub fn wave_level(&self, t: &T) -> T {
        let rate = self.rate();
        let sech2 = |x: T| {
            let sum = x.exp() + (-x).exp();
            T::from_int(4) / sum.square()
        };
        let crest = sech2((t.clone() - &self.crest_time) * &rate);
        let foot = sech2(self.crest_time.clone() * &rate);
        self.depth.clone() + self.amplitude.clone() * (crest - foot)
    }

    /// The wave maker's level as a time series sampled every 1/`per_second` s from 0 to
    /// 2 t₀ (the still level d at both ends): what a case file's `t,level` table holds.
    pub fn wave_series(&self, per_second: i64) -> TimeSeries<T> {
        let samples = (self.crest_time.clone() * T::from_int(2 * per_second)).as_f64();
        let rows = (0..=samples.round() as i64)
            .map(|k| {
                let t = T::from_ratio(k, per_second);
                let level = self.wave_level(&t);
                (t, level)
            })
            .collect();
        TimeSeries::new(rows).expect("increasing times, finite levels")
    }
}
