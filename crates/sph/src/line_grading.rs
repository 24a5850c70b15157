//! Graded particles on the line: fine in the intervals one names, coarse elsewhere, the
//! spacing growing by a bounded ratio from one particle to the next.

use crate::{ParticleError, Particles};
use wbsph_real::Real;

/// A graded line's rule: the spacing s(x) = min(coarsest, min_r (s_r + γ dist(x, [lo_r,
/// hi_r]))) with γ = ratio − 1, so that a neighbour one spacing away has at most `ratio`
/// times the spacing. The particles are the centres of cells [e_k, e_{k+1}] that
/// equidistribute 1/s (∫ 1/s over each cell is the same, about 1), with the cells' widths
/// as volumes: ω_k = e_{k+1} − e_k, Σ ω_k = b − a. Laid in f64 (geometry), held exactly in
/// the run's type.
#[derive(Debug, Clone, PartialEq)]
pub struct LineGrading {
    /// The spacing far from every region.
    pub coarsest: f64,
    /// (lo, hi, spacing) of each refined interval.
    pub regions: Vec<(f64, f64, f64)>,
    /// The largest ratio of neighbouring spacings, in (1, 2].
    pub ratio: f64,
}

impl LineGrading {
    /// The spacing s(x).
    pub fn spacing(&self, x: f64) -> f64 {
        let slope = self.ratio - 1.0;
        (self.regions.iter()).fold(self.coarsest, |s, &(lo, hi, spacing)| {
            let distance = (lo - x).max(x - hi).max(0.0);
            s.min(spacing + slope * distance)
        })
    }

    /// The particles of the rule on [a, b] (see the type's documentation). Errors name the
    /// value out of range.
    pub fn particles<T: Real>(&self, a: &T, b: &T) -> Result<Particles<T>, ParticleError> {
        let bad = |field, value: f64, requirement| ParticleError::Grading {
            field,
            value: value.to_string(),
            requirement,
        };
        if !(self.coarsest.is_finite() && self.coarsest > 0.0) {
            return Err(bad("coarsest", self.coarsest, "must be positive"));
        }
        if !(self.ratio > 1.0 && self.ratio <= 2.0) {
            return Err(bad("ratio", self.ratio, "must be in (1, 2]"));
        }
        for &(lo, hi, spacing) in &self.regions {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(bad(
                    "region",
                    lo,
                    "must be the finite lower end of [lo, hi]",
                ));
            }
            if !(spacing.is_finite() && spacing > 0.0) {
                return Err(bad("spacing", spacing, "must be positive"));
            }
        }
        let (a64, b64) = (a.as_f64(), b.as_f64());
        let finest = (self.regions.iter()).fold(self.coarsest, |m, r| m.min(r.2));
        // ∫ 1/s on a raster of an eighth of the finest spacing (midpoint rule).
        let steps = (((b64 - a64) / (finest / 8.0)).ceil() as usize).max(16);
        let h = (b64 - a64) / steps as f64;
        let mut cumulative = Vec::with_capacity(steps + 1);
        cumulative.push(0.0);
        for k in 0..steps {
            let mid = a64 + (k as f64 + 0.5) * h;
            cumulative.push(cumulative[k] + h / self.spacing(mid));
        }
        let total = cumulative[steps];
        let cells = (total.round() as usize).max(2);
        // Edge k where the cumulative density reaches k total/cells (linear between raster
        // points); the end edges exactly a and b.
        let mut edges = Vec::with_capacity(cells + 1);
        edges.push(a.clone());
        let mut raster = 0;
        for k in 1..cells {
            let target = total * k as f64 / cells as f64;
            while cumulative[raster + 1] < target {
                raster += 1;
            }
            let (c0, c1) = (cumulative[raster], cumulative[raster + 1]);
            let x = a64 + (raster as f64 + (target - c0) / (c1 - c0)) * h;
            edges.push(T::from_f64_rounded(x));
        }
        edges.push(b.clone());
        let half = T::from_ratio(1, 2);
        let positions = (edges.windows(2))
            .map(|e| (e[0].clone() + &e[1]) * &half)
            .collect();
        let volumes = edges.windows(2).map(|e| e[1].clone() - &e[0]).collect();
        Particles::new(positions, volumes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cells tile [a, b], the refined interval gets its spacing, the coarse part the
    /// coarsest, and neighbouring volumes differ by at most the ratio (plus the raster's
    /// and the rounding of the count's share, 2 %).
    #[test]
    fn graded_lines_keep_their_ratio() {
        let rule = LineGrading {
            coarsest: 0.05,
            regions: vec![(7.0, 8.6, 0.0125)],
            ratio: 1.1,
        };
        let p = rule.particles(&0.0f64, &10.0).unwrap();
        let w = p.volumes();
        let total: f64 = w.iter().sum();
        assert!((total - 10.0).abs() < 1e-12, "{total}");
        let worst = (w.windows(2))
            .map(|v| (v[1] / v[0]).max(v[0] / v[1]))
            .fold(1.0, f64::max);
        assert!(worst <= 1.1 * 1.02, "neighbour ratio {worst}");
        let at = |x: f64| {
            let i = p.positions().iter().position(|&p| p > x).unwrap();
            w[i]
        };
        assert!((at(7.8) / 0.0125 - 1.0).abs() < 0.05, "{}", at(7.8));
        assert!((at(2.0) / 0.05 - 1.0).abs() < 0.05, "{}", at(2.0));
    }
}
