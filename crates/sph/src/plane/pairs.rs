//! Planar pairs: neighbour search by cell lists (once, in f64: particles are fixed), the
//! pair geometry and weights then computed in the run's type.

use super::cloud::PlanarCloud;
use super::geometry::GeometryError;
use nalgebra::Vector2;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use wbsph_kernels::{Kernel, PlanarKernel};
use wbsph_real::Real;

/// One interacting pair (L, R) of a planar cloud: L is real; R is real (L < R) or a ghost.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarPair<T: Real> {
    /// The real particle L.
    pub left: usize,
    /// R: a real particle (> L) or a ghost.
    pub right: usize,
    /// The unit vector n_LR = (x_R − x_L)/r_LR (minimum image across periodic sides).
    pub normal: Vector2<T>,
    /// The offset x_R − x_L (minimum image), exactly as computed: r and n derive from it.
    pub offset: Vector2<T>,
    /// r_LR = |x_R − x_L|.
    pub distance: T,
    /// The scalar weight c_LR = ω_L ω_R |∂W₂/∂r (r_LR)| ≥ 0 (TWO-D.md), or corrected.
    pub weight: T,
}

/// Every pair of `cloud` closer than the support κℓ of `kernel`, with the kernel weights
/// c_LR = ω_L ω_R |∂W₂/∂r|. Candidates come from a cell list on f64 positions (cells of at
/// least κℓ, wrapped along periodic axes); r, n and c are then computed in `T` (a candidate
/// at exactly κℓ has weight 0 and is dropped). Pairs are sorted by (L, R). Coincident
/// particles are an error.
pub fn build_planar_pairs<T: Real, K: Kernel>(
    cloud: &PlanarCloud<T>,
    kernel: &PlanarKernel<T, K>,
    ell: &T,
) -> Result<Vec<PlanarPair<T>>, GeometryError> {
    let reach64 = kernel.reach(ell).as_f64() * (1.0 + 1e-9);
    // Cells per periodic axis: ⌊L/κℓ⌋ ≥ 3 (PlanarCloud checked L ≥ 3κℓ), so the 3 × 3 cells
    // around a particle are distinct.
    let list = CellList::new(cloud, reach64, 3);
    let mut pairs = Vec::new();
    let mut candidates = Vec::new();
    for i in 0..cloud.real_len() {
        candidates.clear();
        list.gather(&cloud.positions()[i], [1, 1], &mut candidates, |j| j > i);
        candidates.sort_unstable();
        for &j in &candidates {
            pairs.extend(planar_pair(cloud, kernel, (i, j), reach64, ell)?);
        }
    }
    Ok(pairs)
}

/// Every pair of a graded `cloud` ([`PlanarCloud::graded`]: one ℓ_i per particle, ghosts
/// included) that interacts under the symmetric pair length ℓ_LR = (ℓ_L + ℓ_R)/2: r_LR < κ
/// ℓ_LR, with the kernel weight c_LR = ω_L ω_R |∂W₂/∂r (r_LR, ℓ_LR)|.
///
/// Why a mean length and not a mean of the two kernels: one kernel a pair keeps c_LR = c_RL
/// (so every pair term stays antisymmetric and mass is conserved pair by pair) with one
/// evaluation, the support stays κ ℓ_LR on both sides, and where ℓ_L = ℓ_R the pair is the
/// uniform cloud's bit for bit ((ℓ + ℓ)/2 = ℓ exactly): a cloud whose lengths are all equal
/// gives the pairs of [`build_planar_pairs`] at that ℓ, in the same order.
///
/// Since r < κ ℓ_LR ≤ κ max(ℓ_L, ℓ_R), each pair is found from its member of the larger ℓ
/// (ties: the lower index) searching within its own support, on a cell list of the
/// smallest support; ghosts search too (a coarse ghost next to a fine particle). Pairs are
/// sorted by (L, R); coincident particles are an error.
pub fn build_graded_planar_pairs<T: Real, K: Kernel>(
    cloud: &PlanarCloud<T>,
    kernel: &PlanarKernel<T, K>,
) -> Result<Vec<PlanarPair<T>>, GeometryError> {
    let lengths = cloud.smoothing_lengths().ok_or(GeometryError::NotGraded)?;
    let reach64: Vec<f64> = (lengths.iter())
        .map(|l| kernel.reach(l).as_f64() * (1.0 + 1e-9))
        .collect();
    let shortest = reach64.iter().copied().fold(f64::INFINITY, f64::min);
    let list = CellList::new(cloud, shortest, 1);
    let real = cloud.real_len();
    let half = T::from_ratio(1, 2);
    let mut pairs = Vec::new();
    let mut candidates = Vec::new();
    for i in 0..cloud.len() {
        // Cells within the support along each axis (a periodic axis at most once round).
        let span = list.span(reach64[i]);
        candidates.clear();
        // The pair's owner: the larger ℓ, ties to the lower index; never two ghosts.
        list.gather(&cloud.positions()[i], span, &mut candidates, |j| {
            (i < real || j < real)
                && (lengths[i] > lengths[j] || (lengths[i] == lengths[j] && i < j))
        });
        candidates.sort_unstable();
        candidates.dedup();
        for &j in &candidates {
            let (left, right) = (i.min(j), i.max(j));
            let ell = (lengths[left].clone() + &lengths[right]) * &half;
            pairs.extend(planar_pair(cloud, kernel, (left, right), reach64[i], &ell)?);
        }
    }
    pairs.sort_unstable_by_key(|p| (p.left, p.right));
    Ok(pairs)
}

/// The pair (L, R) of `cloud` under the length ℓ if it interacts: the offset x_R − x_L
/// (minimum image across periodic sides, decided in f64 and applied in `T`), r, n and the
/// kernel weight c_LR = ω_L ω_R |∂W₂/∂r (r, ℓ)|; `None` beyond κℓ (or with a zero weight).
/// Candidates farther than `reach64` along an axis are skipped before any `T` arithmetic.
fn planar_pair<T: Real, K: Kernel>(
    cloud: &PlanarCloud<T>,
    kernel: &PlanarKernel<T, K>,
    (left, right): (usize, usize),
    reach64: f64,
    ell: &T,
) -> Result<Option<PlanarPair<T>>, GeometryError> {
    let positions = cloud.positions();
    let mut d = [
        positions[right].x.clone() - &positions[left].x,
        positions[right].y.clone() - &positions[left].y,
    ];
    for (a, period) in cloud.periods().iter().enumerate() {
        if let Some(l) = period {
            let (d64, l64) = (d[a].as_f64(), l.as_f64());
            if d64 > l64 / 2.0 {
                d[a] -= l;
            } else if d64 < -l64 / 2.0 {
                d[a] += l;
            }
        }
    }
    let [dx, dy] = d;
    if dx.as_f64().abs() > reach64 || dy.as_f64().abs() > reach64 {
        return Ok(None);
    }
    let distance = (dx.square() + dy.square()).sqrt();
    if distance.le_zero() {
        return Err(GeometryError::Coincident {
            first: left,
            second: right,
            x: positions[left].x.to_string(),
            y: positions[left].y.to_string(),
        });
    }
    if !(distance < kernel.reach(ell)) {
        return Ok(None);
    }
    let slope = kernel.radial_derivative(&distance, ell).abs();
    let volumes = cloud.volumes();
    let weight = volumes[left].clone() * &volumes[right] * slope;
    if !weight.gt_zero() {
        return Ok(None);
    }
    let normal = Vector2::new(dx.clone() / &distance, dy.clone() / &distance);
    Ok(Some(PlanarPair {
        left,
        right,
        normal,
        offset: Vector2::new(dx, dy),
        distance,
        weight,
    }))
}

/// A cell list of a cloud's f64 positions (real particles and ghosts): cells of at least
/// `side` (a periodic axis is cut into whole cells, at least `least` of them), the
/// particles of each cell in increasing index.
struct CellList {
    lower: [f64; 2],
    size: [f64; 2],
    /// Cells along each periodic axis (`None` along walls and open sides).
    cells: [Option<i64>; 2],
    grid: HashMap<[i64; 2], Vec<usize>, BuildHasherDefault<CellHasher>>,
}

impl CellList {
    fn new<T: Real>(cloud: &PlanarCloud<T>, side: f64, least: i64) -> Self {
        let domain = cloud.domain();
        let period64: [Option<f64>; 2] =
            core::array::from_fn(|a| cloud.periods()[a].as_ref().map(T::as_f64));
        let cells: [Option<i64>; 2] =
            core::array::from_fn(|a| period64[a].map(|l| ((l / side).floor() as i64).max(least)));
        let size: [f64; 2] = core::array::from_fn(|a| match (period64[a], cells[a]) {
            (Some(l), Some(n)) => l / n as f64,
            _ => side,
        });
        let mut list = Self {
            lower: [domain.lower[0].as_f64(), domain.lower[1].as_f64()],
            size,
            cells,
            grid: HashMap::default(),
        };
        for (i, p) in cloud.positions().iter().enumerate() {
            let cell = list.cell_of(p);
            list.grid.entry(cell).or_default().push(i);
        }
        list
    }

    fn cell_of<T: Real>(&self, p: &Vector2<T>) -> [i64; 2] {
        core::array::from_fn(|a| {
            let c = ((p[a].as_f64() - self.lower[a]) / self.size[a]).floor() as i64;
            match self.cells[a] {
                Some(n) => c.rem_euclid(n),
                None => c,
            }
        })
    }

    /// The cells each way that cover `reach` (along a periodic axis at most half round).
    fn span(&self, reach: f64) -> [i64; 2] {
        core::array::from_fn(|a| {
            let m = (reach / self.size[a]).ceil() as i64;
            self.cells[a].map_or(m, |n| m.min(n / 2))
        })
    }

    /// Appends to `out` the particles `keep` accepts in the cells within `span` of p's, by
    /// rows of the first axis' offset (a wrapped cell seen twice gives its particles twice).
    fn gather<T: Real>(
        &self,
        p: &Vector2<T>,
        span: [i64; 2],
        out: &mut Vec<usize>,
        keep: impl Fn(usize) -> bool,
    ) {
        let home = self.cell_of(p);
        for da in -span[0]..=span[0] {
            for db in -span[1]..=span[1] {
                let mut c = [home[0] + da, home[1] + db];
                for (c, cells) in c.iter_mut().zip(self.cells) {
                    if let Some(n) = cells {
                        *c = c.rem_euclid(n);
                    }
                }
                if let Some(list) = self.grid.get(&c) {
                    out.extend(list.iter().copied().filter(|&j| keep(j)));
                }
            }
        }
    }
}

/// A cell list's hasher: a cell key is two small integers, hashed by a multiply and a
/// rotate each (the default SipHash was most of a lookup, nine lookups a particle). The
/// map's contents and lookups are the same; only where it stores them changes.
#[derive(Debug, Default, Clone, Copy)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }
    fn write_u64(&mut self, value: u64) {
        self.0 = (self.0.rotate_left(26) ^ value).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
    fn write_i64(&mut self, value: i64) {
        self.write_u64(value as u64);
    }
    fn write_usize(&mut self, value: usize) {
        self.write_u64(value as u64);
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

/// The vector row sums S_i = Σ_j c_ij n_ij at the real particles (n_ij from i to j): the
/// lake at rest is kept exactly where they vanish (TWO-D.md).
pub fn planar_row_sums<T: Real>(cloud: &PlanarCloud<T>, pairs: &[PlanarPair<T>]) -> Vec<[T; 2]> {
    let mut sums = vec![[T::zero(), T::zero()]; cloud.real_len()];
    for p in pairs {
        let cx = p.weight.clone() * &p.normal.x;
        let cy = p.weight.clone() * &p.normal.y;
        sums[p.left][0] += &cx;
        sums[p.left][1] += &cy;
        if cloud.is_real(p.right) {
            sums[p.right][0] -= &cx;
            sums[p.right][1] -= &cy;
        }
    }
    sums
}
