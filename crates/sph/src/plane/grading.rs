//! Graded clouds: particles fine where the water needs them (near a shore, over steep
//! ground, in a region one names) and coarse elsewhere, with a bounded spacing ratio
//! between neighbours.
//!
//! A [`GradingRule`] gives a target spacing s(x): the coarsest spacing, lowered inside each
//! [`RefinementRegion`] to its own spacing, then limited so that it grows at most by a
//! factor `ratio` from one particle to its nearest neighbours: s(x) ≤ s(y) + γ |x − y| with
//! γ = (ratio − 1)/1.5 (the nearest neighbours stand up to 1.3 s apart, ≈ 1.07 s on a
//! hexagonal arrangement, and the chamfer distance errs by up to 8 %). s is held on a
//! raster of half the finest spacing, limited by a two-pass chamfer transform (exact min-plus
//! propagation along the raster's 8 directions) and read bilinearly.
//!
//! [`GradingRule::generate`] places particles at the density 1/s² (one particle per s² of
//! area, a square lattice's density, so that s is √ω): a hexagonal lattice at the finest
//! spacing thinned with the probability (s_min/s)² (seeded, reproducible), then relaxed as
//! in Persson & Strang's DistMesh (SIAM Review 46, 2004): each pair closer than its rest
//! length L_ij = 1.2 σ a_ij, a_ij the mean of the two particles' hexagonal spacings, pushes
//! its particles apart by (L_ij − d)/5 each step; sides push as mirror images (so a particle
//! settles about half a spacing from a wall, as on a lattice), periodic sides wrap. σ scales
//! the spacings so that the particles' target areas Σ σ² s_i² fill the rectangle. All of it
//! is in f64 (a cloud is geometry, fixed before the run): the same cloud at every precision.

use super::geometry::{AxisBoundary, GeometryError, PlanarParticles, Rectangle};
use super::voronoi::voronoi_volumes;
use crate::jitter::SplitMix64;
use nalgebra::Vector2;
use std::collections::HashMap;
use thiserror::Error;
use wbsph_real::Real;

/// Where a [`RefinementRegion`] applies.
#[derive(Debug, Clone, PartialEq)]
pub enum Refinement {
    /// The disc |x − centre| ≤ radius.
    Disc {
        /// Its centre.
        centre: [f64; 2],
        /// Its radius.
        radius: f64,
    },
    /// The rectangle [lower, upper].
    Rectangle {
        /// (x₀, y₀).
        lower: [f64; 2],
        /// (x₁, y₁).
        upper: [f64; 2],
    },
    /// A simple polygon (even–odd rule), at least three vertices.
    Polygon {
        /// Its vertices in order.
        vertices: Vec<[f64; 2]>,
    },
    /// The shore: where the still water is shallower than `depth` and the ground rises at
    /// most `height` above the still `level`, i.e. −`height` < `level` − Z < `depth` (the
    /// bottom Z comes with [`GradingRule::generate`]).
    Shore {
        /// The still water level (m).
        level: f64,
        /// Still water shallower than this (m).
        depth: f64,
        /// Ground at most this high above the still level (m).
        height: f64,
    },
}

impl Refinement {
    /// Whether the point p lies in the region (`bottom` is Z).
    fn holds(&self, p: [f64; 2], bottom: &dyn Fn([f64; 2]) -> f64) -> bool {
        match self {
            Refinement::Disc { centre, radius } => {
                (p[0] - centre[0]).hypot(p[1] - centre[1]) <= *radius
            }
            Refinement::Rectangle { lower, upper } => {
                (0..2).all(|a| p[a] >= lower[a] && p[a] <= upper[a])
            }
            Refinement::Polygon { vertices } => {
                let mut inside = false;
                let n = vertices.len();
                for k in 0..n {
                    let (a, b) = (vertices[k], vertices[(k + 1) % n]);
                    if (a[1] > p[1]) != (b[1] > p[1])
                        && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
                    {
                        inside = !inside;
                    }
                }
                inside
            }
            Refinement::Shore {
                level,
                depth,
                height,
            } => {
                let d = level - bottom(p);
                d < *depth && d > -height
            }
        }
    }

    /// What is wrong with the region, if anything.
    fn check(&self) -> Result<(), String> {
        let finite = |v: &[f64]| v.iter().all(|v| v.is_finite());
        match self {
            Refinement::Disc { centre, radius } => {
                if !(finite(centre) && radius.is_finite() && *radius > 0.0) {
                    return Err(format!(
                        "disc: centre ({}, {}) must be finite and radius {radius} positive",
                        centre[0], centre[1]
                    ));
                }
            }
            Refinement::Rectangle { lower, upper } => {
                if !(finite(lower) && finite(upper) && lower[0] < upper[0] && lower[1] < upper[1]) {
                    return Err(format!(
                        "rectangle: lower ({}, {}) must be below upper ({}, {}), all finite",
                        lower[0], lower[1], upper[0], upper[1]
                    ));
                }
            }
            Refinement::Polygon { vertices } => {
                if vertices.len() < 3 || !vertices.iter().all(|v| finite(v)) {
                    return Err(format!(
                        "polygon: needs at least 3 finite vertices, got {}",
                        vertices.len()
                    ));
                }
            }
            Refinement::Shore {
                level,
                depth,
                height,
            } => {
                if !(level.is_finite()
                    && depth.is_finite()
                    && height.is_finite()
                    && *depth > 0.0
                    && *height >= 0.0)
                {
                    return Err(format!(
                        "shore: level {level} must be finite, depth {depth} positive and height {height} at least 0"
                    ));
                }
            }
        }
        Ok(())
    }
}

/// A region and the spacing wanted in it.
#[derive(Debug, Clone, PartialEq)]
pub struct RefinementRegion {
    /// Where.
    pub region: Refinement,
    /// The spacing there (m), below the coarsest.
    pub spacing: f64,
}

/// How a graded cloud is laid: see the module's documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct GradingRule {
    /// The spacing far from every region (m).
    pub coarsest: f64,
    /// The refinement regions (the finest spacing wins where they overlap).
    pub regions: Vec<RefinementRegion>,
    /// The largest spacing ratio between neighbours, in (1, 2]; 1.25 by default.
    pub ratio: f64,
    /// The seed of the thinning.
    pub seed: u64,
    /// Relaxation steps; 60 by default.
    pub iterations: usize,
}

/// Why a graded cloud could not be laid.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum GradingError {
    /// A spacing, the ratio or a region is out of range.
    #[error("graded cloud: {0}")]
    Rule(String),
    /// More particles than `limit` (the rule asks for `wanted`).
    #[error("graded cloud: the rule asks for about {wanted} particles, more than the limit {limit}: coarsen the spacings")]
    TooMany {
        /// Particles the rule asks for.
        wanted: usize,
        /// The limit.
        limit: usize,
    },
    /// The particles' geometry (their Voronoi cells).
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

impl GradingRule {
    /// A rule of `coarsest` spacing and `regions`, ratio 1.25, seed 1, 60 relaxation steps.
    pub fn new(coarsest: f64, regions: Vec<RefinementRegion>) -> Self {
        Self {
            coarsest,
            regions,
            ratio: 1.25,
            seed: 1,
            iterations: 60,
        }
    }

    /// The finest spacing of the rule.
    pub fn finest(&self) -> f64 {
        (self.regions.iter()).fold(self.coarsest, |m, r| m.min(r.spacing))
    }

    fn check(&self) -> Result<(), GradingError> {
        let fail = |m: String| Err(GradingError::Rule(m));
        if !(self.coarsest.is_finite() && self.coarsest > 0.0) {
            return fail(format!("coarsest = {} must be positive", self.coarsest));
        }
        if !(self.ratio > 1.0 && self.ratio <= 2.0) {
            return fail(format!("ratio = {} must be in (1, 2]", self.ratio));
        }
        for (k, r) in self.regions.iter().enumerate() {
            if !(r.spacing.is_finite() && r.spacing > 0.0 && r.spacing <= self.coarsest) {
                return fail(format!(
                    "region {k}: spacing = {} must be positive and at most coarsest = {}",
                    r.spacing, self.coarsest
                ));
            }
            r.region
                .check()
                .map_err(|m| GradingError::Rule(format!("region {k}: {m}")))?;
        }
        Ok(())
    }

    /// The target spacing s(x) over `domain`, `bottom(p)` being Z at p (for
    /// [`Refinement::Shore`]).
    pub fn spacing_field(
        &self,
        domain: &Rectangle<f64>,
        bottom: &dyn Fn([f64; 2]) -> f64,
    ) -> Result<SpacingField, GradingError> {
        self.check()?;
        let cell = self.finest() / 2.0;
        let counts: [usize; 2] =
            core::array::from_fn(|a| ((domain.length(a) / cell).ceil() as usize).max(1) + 1);
        if counts[0].saturating_mul(counts[1]) > 50_000_000 {
            return Err(GradingError::Rule(format!(
                "the finest spacing {} is too fine for the rectangle (a raster of {} × {} points)",
                self.finest(),
                counts[0],
                counts[1]
            )));
        }
        let step: [f64; 2] = core::array::from_fn(|a| domain.length(a) / (counts[a] - 1) as f64);
        let mut values = vec![self.coarsest; counts[0] * counts[1]];
        for j in 0..counts[1] {
            for i in 0..counts[0] {
                let p = [
                    domain.lower[0] + i as f64 * step[0],
                    domain.lower[1] + j as f64 * step[1],
                ];
                for r in &self.regions {
                    if r.spacing < values[j * counts[0] + i] && r.region.holds(p, bottom) {
                        values[j * counts[0] + i] = r.spacing;
                    }
                }
            }
        }
        let slope = (self.ratio - 1.0) / 1.5;
        limit_growth(&mut values, counts, step, slope);
        Ok(SpacingField {
            lower: domain.lower,
            step,
            counts,
            values,
        })
    }

    /// Lays the cloud of this rule in `domain` (see the module's documentation); `bottom(p)`
    /// is Z at p, used by [`Refinement::Shore`]. At most `limit` particles.
    pub fn generate(
        &self,
        domain: &Rectangle<f64>,
        bottom: &dyn Fn([f64; 2]) -> f64,
        limit: usize,
    ) -> Result<GradedCloud, GradingError> {
        let field = self.spacing_field(domain, bottom)?;
        let wanted = field.particles();
        if wanted > limit as f64 {
            return Err(GradingError::TooMany {
                wanted: wanted as usize,
                limit,
            });
        }
        let mut points = seed_points(&field, domain, self.finest(), self.seed);
        relax(&mut points, &field, domain, self.iterations);
        let scale = area_scale(&points, &field, domain);
        let spacings = points.iter().map(|p| field.at(*p) * scale).collect();
        Ok(GradedCloud {
            positions: points,
            spacings,
        })
    }
}

/// The target spacing on a raster (see [`GradingRule::spacing_field`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SpacingField {
    lower: [f64; 2],
    step: [f64; 2],
    counts: [usize; 2],
    values: Vec<f64>,
}

impl SpacingField {
    /// s at p, bilinear between raster points (clamped to the raster).
    pub fn at(&self, p: [f64; 2]) -> f64 {
        let mut base = [0usize; 2];
        let mut frac = [0.0; 2];
        for a in 0..2 {
            let t = ((p[a] - self.lower[a]) / self.step[a]).clamp(0.0, (self.counts[a] - 1) as f64);
            let k = (t.floor() as usize).min(self.counts[a].saturating_sub(2));
            base[a] = k;
            frac[a] = t - k as f64;
        }
        let v = |i: usize, j: usize| {
            let i = (base[0] + i).min(self.counts[0] - 1);
            let j = (base[1] + j).min(self.counts[1] - 1);
            self.values[j * self.counts[0] + i]
        };
        let low = v(0, 0) * (1.0 - frac[0]) + v(1, 0) * frac[0];
        let high = v(0, 1) * (1.0 - frac[0]) + v(1, 1) * frac[0];
        low * (1.0 - frac[1]) + high * frac[1]
    }

    /// ∫ 1/s² over the raster: the number of particles the field asks for.
    pub fn particles(&self) -> f64 {
        let cell = self.step[0] * self.step[1];
        self.values.iter().map(|s| cell / (s * s)).sum()
    }
}

/// s ← min(s, s(neighbour) + slope · distance) along the raster's 8 directions, forward then
/// backward: the min-plus (chamfer) transform, which makes s Lipschitz with constant `slope`
/// along every path of raster steps.
fn limit_growth(values: &mut [f64], counts: [usize; 2], step: [f64; 2], slope: f64) {
    let (nx, ny) = (counts[0] as isize, counts[1] as isize);
    let diagonal = step[0].hypot(step[1]);
    let cost = |di: isize, dj: isize| {
        slope
            * match (di != 0, dj != 0) {
                (true, true) => diagonal,
                (true, false) => step[0],
                _ => step[1],
            }
    };
    let forward = [(-1, 0), (-1, -1), (0, -1), (1, -1)];
    let backward = [(1, 0), (1, 1), (0, 1), (-1, 1)];
    let mut pass = |order: &mut dyn Iterator<Item = (isize, isize)>, taps: &[(isize, isize)]| {
        for (i, j) in order {
            let mut best = values[(j * nx + i) as usize];
            for &(di, dj) in taps {
                let (a, b) = (i + di, j + dj);
                if a >= 0 && a < nx && b >= 0 && b < ny {
                    best = best.min(values[(b * nx + a) as usize] + cost(di, dj));
                }
            }
            values[(j * nx + i) as usize] = best;
        }
    };
    pass(
        &mut (0..ny).flat_map(|j| (0..nx).map(move |i| (i, j))),
        &forward,
    );
    pass(
        &mut (0..ny)
            .rev()
            .flat_map(|j| (0..nx).rev().map(move |i| (i, j))),
        &backward,
    );
}

/// Hexagonal spacing of the density 1/s²: (√3/2) a² = s².
fn hexagonal(s: f64) -> f64 {
    s * (2.0 / 3f64.sqrt()).sqrt()
}

/// A hexagonal lattice at the finest spacing over `domain`, each point kept with the
/// probability (s_min/s)².
fn seed_points(
    field: &SpacingField,
    domain: &Rectangle<f64>,
    finest: f64,
    seed: u64,
) -> Vec<[f64; 2]> {
    let a = hexagonal(finest);
    let row = a * 3f64.sqrt() / 2.0;
    let rows = (domain.length(1) / row).floor().max(1.0) as usize;
    let columns = (domain.length(0) / a).floor().max(1.0) as usize;
    let (dx, dy) = (
        domain.length(0) / columns as f64,
        domain.length(1) / rows as f64,
    );
    let mut random = SplitMix64(seed);
    let mut points = Vec::new();
    for j in 0..rows {
        let shift = if j % 2 == 0 { 0.25 } else { 0.75 };
        for i in 0..columns {
            let p = [
                domain.lower[0] + (i as f64 + shift) * dx,
                domain.lower[1] + (j as f64 + 0.5) * dy,
            ];
            let keep = (finest / field.at(p)).powi(2);
            let draw = (random.next() >> 11) as f64 / (1u64 << 53) as f64;
            if draw < keep {
                points.push(p);
            }
        }
    }
    points
}

/// σ with Σ σ² s(x_i)² = the rectangle's area.
fn area_scale(points: &[[f64; 2]], field: &SpacingField, domain: &Rectangle<f64>) -> f64 {
    let total: f64 = points.iter().map(|p| field.at(*p).powi(2)).sum();
    (domain.area() / total).sqrt()
}

/// DistMesh's repulsive relaxation (see the module's documentation), `iterations` steps.
fn relax(
    points: &mut [[f64; 2]],
    field: &SpacingField,
    domain: &Rectangle<f64>,
    iterations: usize,
) {
    let periodic: [bool; 2] =
        core::array::from_fn(|a| domain.boundaries[a] == AxisBoundary::Periodic);
    let length: [f64; 2] = core::array::from_fn(|a| domain.length(a));
    let n = points.len();
    let mut moves = vec![[0.0f64; 2]; n];
    for _ in 0..iterations {
        let sigma = area_scale(points, field, domain);
        let rest: Vec<f64> = (points.iter())
            .map(|p| 1.2 * sigma * hexagonal(field.at(*p)))
            .collect();
        let shortest = rest.iter().copied().fold(f64::INFINITY, f64::min);
        let cell_of = |p: &[f64; 2]| -> [i64; 2] {
            core::array::from_fn(|a| ((p[a] - domain.lower[a]) / shortest).floor() as i64)
        };
        let cells: [i64; 2] = core::array::from_fn(|a| (length[a] / shortest).ceil() as i64);
        let mut grid: HashMap<[i64; 2], Vec<usize>> = HashMap::new();
        for (i, p) in points.iter().enumerate() {
            grid.entry(cell_of(p)).or_default().push(i);
        }
        moves.iter_mut().for_each(|m| *m = [0.0; 2]);
        for i in 0..n {
            let home = cell_of(&points[i]);
            // Cells within the rest length (along a periodic axis at most once each).
            let span: [i64; 2] = core::array::from_fn(|a| {
                let m = (rest[i] / shortest).ceil() as i64;
                if periodic[a] {
                    m.min((cells[a] - 1) / 2)
                } else {
                    m
                }
            });
            for da in -span[0]..=span[0] {
                for db in -span[1]..=span[1] {
                    let mut c = [home[0] + da, home[1] + db];
                    for a in 0..2 {
                        if periodic[a] {
                            c[a] = c[a].rem_euclid(cells[a]);
                        }
                    }
                    let Some(list) = grid.get(&c) else { continue };
                    for &j in list {
                        // Each pair once, from its member of the longer rest length.
                        if !(rest[i] > rest[j] || (rest[i] == rest[j] && i < j)) {
                            continue;
                        }
                        let mut d = [points[j][0] - points[i][0], points[j][1] - points[i][1]];
                        for a in 0..2 {
                            if periodic[a] {
                                d[a] -= length[a] * (d[a] / length[a]).round();
                            }
                        }
                        let r = d[0].hypot(d[1]);
                        let target = (rest[i] + rest[j]) / 2.0;
                        if r >= target || r == 0.0 {
                            continue;
                        }
                        let push = 0.2 * (target - r) / r;
                        for a in 0..2 {
                            moves[i][a] -= push * d[a];
                            moves[j][a] += push * d[a];
                        }
                    }
                }
            }
        }
        for (i, p) in points.iter_mut().enumerate() {
            for a in 0..2 {
                if !periodic[a] {
                    // The side's push: the mirror image at twice the distance.
                    for (side, sign) in [(domain.lower[a], 1.0), (domain.upper[a], -1.0)] {
                        let gap = 2.0 * (p[a] - side).abs();
                        if gap < rest[i] {
                            moves[i][a] += sign * 0.2 * (rest[i] - gap) / 2.0;
                        }
                    }
                }
                let mut v = p[a] + moves[i][a];
                if periodic[a] {
                    v = domain.lower[a] + (v - domain.lower[a]).rem_euclid(length[a]);
                    if v >= domain.upper[a] {
                        v = domain.lower[a];
                    }
                } else {
                    let margin = 1e-3 * rest[i];
                    v = v.clamp(domain.lower[a] + margin, domain.upper[a] - margin);
                }
                p[a] = v;
            }
        }
    }
}

/// A laid graded cloud: positions and each particle's spacing s_i (σ s(x_i): the square
/// root of the area it stands for).
#[derive(Debug, Clone, PartialEq)]
pub struct GradedCloud {
    /// The positions.
    pub positions: Vec<[f64; 2]>,
    /// The spacings s_i.
    pub spacings: Vec<f64>,
}

impl GradedCloud {
    /// The particles in `domain` at precision `T`: the positions, their Voronoi volumes
    /// (clipped to the rectangle) and ℓ_i = `smoothing_ratio` · s_i.
    pub fn particles<T: Real>(
        &self,
        domain: &Rectangle<T>,
        smoothing_ratio: &T,
    ) -> Result<PlanarParticles<T>, GeometryError> {
        let positions: Vec<Vector2<T>> = (self.positions.iter())
            .map(|p| Vector2::new(T::from_f64_rounded(p[0]), T::from_f64_rounded(p[1])))
            .collect();
        let n = positions.len();
        let uniform = PlanarParticles::new(positions, vec![T::one(); n], domain)?;
        let volumes = voronoi_volumes(&uniform, domain)?;
        let lengths = (self.spacings.iter())
            .map(|s| smoothing_ratio.clone() * T::from_f64_rounded(*s))
            .collect();
        uniform
            .with_volumes(volumes)?
            .with_smoothing_lengths(lengths)
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }
}
