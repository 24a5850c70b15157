use crate::graph::PairGraph;
use crate::{build_pairs, Cloud, Pair, Rates, SpatialOperator};
use rayon::prelude::*;
use thiserror::Error;
use wbsph_kernels::Kernel;
use wbsph_real::Real;
use wbsph_riemann::{Flux, FluxScratch, NumericalFlux, State};

/// Why a [`HybridSph`] operator could not be built.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum OperatorError {
    /// ℓ ≤ 0 or not finite.
    #[error("smoothing length ℓ = {0} must be positive and finite")]
    SmoothingLength(String),
    /// g ≤ 0 or not finite.
    #[error("gravity g = {0} must be positive and finite")]
    Gravity(String),
    /// A real particle has no neighbour: it would never evolve.
    #[error("particle {index} at x = {x} has no neighbour within the kernel support {reach}")]
    Isolated {
        /// Index in the cloud.
        index: usize,
        /// Its position.
        x: String,
        /// κℓ.
        reach: String,
    },
}

/// The hybrid SPH operator: the right-hand side of the paper's (7) with the source (8) and
/// the corrected (9), for a fixed [`Cloud`], generic over the float `T` and the flux `F`
/// (statically dispatched in the pair loop). See the crate documentation for the formulas.
///
/// The source (8) is evaluated in the algebraically identical form
///
/// g/2 Σ_j a_ij X_ij H_ij Z_ij − g H̄_i X̄_i Σ_j a_ij (Z_ij − Z_i),
///
/// using H_ij (1 − X_ij) = Z_ij (the upwind particle's bottom) and H̄_i (1 − X̃_i) = Z_i. On a
/// flat bottom the X̄_i part is then exactly zero in floating point, whatever X̄_i is. Written
/// as printed, it is a difference of two rounded products times X̄_i; where X is nearly (not
/// exactly) constant on a stencil the denominator of (9) is round-off, X̄_i is huge, and the
/// product is O(1) garbage: a dam break over Z = 1 then reached negative depths in 4 steps.
///
/// ```
/// use wbsph_kernels::CubicSpline;
/// use wbsph_riemann::HllDavis;
/// use wbsph_sph::{Cloud, HybridSph, Particles};
///
/// // A lake at rest over a parabolic bottom, 8 particles, no ghosts: the interior particles
/// // (which have neighbours on both sides) are balanced.
/// let particles = Particles::<f64>::uniform(&0.0, &1.0, 8).unwrap();
/// let cloud = Cloud::without_ghosts(&particles);
/// let op = HybridSph::new(cloud, &CubicSpline, &0.125, HllDavis, 9.81).unwrap();
/// let z: Vec<f64> = particles.positions().iter().map(|x| 0.1 * x * x).collect();
/// let h: Vec<f64> = z.iter().map(|z| 0.5 - z).collect();
/// let mut eval = op.evaluation();
/// op.evaluate(&h, &vec![0.0; 8], &z, &mut eval);
/// // Interior particles: balanced to round-off.
/// assert!(eval.dq()[3].abs() < 1e-13 && eval.dh()[3] == 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct HybridSph<T, F> {
    graph: PairGraph<T>,
    /// Evaluate on rayon's current pool once there are at least this many pairs.
    parallel_from: Option<usize>,
    flux: F,
    gravity: T,
}

/// Per-particle sums of one evaluation, each Σ_j over the particle's pairs with the signed
/// weight a_ij (= +a for the left particle of a pair, −a for the right one).
#[derive(Debug, Clone)]
struct Sums<T> {
    /// Σ a X_ij (Hu)_ij.
    mass_flux: T,
    /// Σ a X_ij (Hu² + gH²/2)_ij.
    momentum_flux: T,
    /// Σ a X_ij²: numerator of (9), up to the factor 2ω_i.
    fraction_squared: T,
    /// Σ a (X_ij − X̃_i): denominator of (9), up to 2ω_i; exactly 0 if X_ij = X̃_i for all j.
    fraction_excess: T,
    /// Σ a X_ij H_ij Z_ij: the centred part of (8).
    source_upwind: T,
    /// Σ a (Z_ij − Z_i): what multiplies X̄_i in (8); exactly 0 on a flat bottom.
    bottom_excess: T,
}

impl<T: Real> Sums<T> {
    /// All zero, built from a zero made on the calling thread.
    fn zero_like(zero: &T) -> Self {
        Self {
            mass_flux: zero.clone(),
            momentum_flux: zero.clone(),
            fraction_squared: zero.clone(),
            fraction_excess: zero.clone(),
            source_upwind: zero.clone(),
            bottom_excess: zero.clone(),
        }
    }
}

impl<T: Real> Sums<T> {
    /// Sets every sum to zero in place.
    fn reset(&mut self, zero: &T) {
        for v in [
            &mut self.mass_flux,
            &mut self.momentum_flux,
            &mut self.fraction_squared,
            &mut self.fraction_excess,
            &mut self.source_upwind,
            &mut self.bottom_excess,
        ] {
            v.clone_from(zero);
        }
    }

    /// Adds one pair's terms, seen from its left (`+a`) or right (`−a`) particle.
    fn add(&mut self, t: &PairTerms<T>, left: bool) {
        if left {
            self.mass_flux += &t.mass;
            self.momentum_flux += &t.momentum;
            self.fraction_squared += &t.fraction_squared;
            self.fraction_excess += &t.excess_left;
            self.source_upwind += &t.source_upwind;
            self.bottom_excess += &t.bottom_left;
        } else {
            self.mass_flux -= &t.mass;
            self.momentum_flux -= &t.momentum;
            self.fraction_squared -= &t.fraction_squared;
            self.fraction_excess -= &t.excess_right;
            self.source_upwind -= &t.source_upwind;
            self.bottom_excess -= &t.bottom_right;
        }
    }
}

/// What one pair (L, R) adds: computed once per pair, gathered by both particles.
#[derive(Debug, Clone)]
struct PairTerms<T> {
    /// a X_ij (Hu)_ij.
    mass: T,
    /// a X_ij (Hu² + gH²/2)_ij.
    momentum: T,
    /// a X_ij².
    fraction_squared: T,
    /// a X_ij H_ij Z_ij.
    source_upwind: T,
    /// a (X_ij − X̃_L), a (X_ij − X̃_R).
    excess_left: T,
    excess_right: T,
    /// a (Z_ij − Z_L), a (Z_ij − Z_R).
    bottom_left: T,
    bottom_right: T,
    /// The flux's wave speed.
    max_speed: T,
}

impl<T: Real> PairTerms<T> {
    /// All zero, built from a zero made on the calling thread.
    fn zero_like(zero: &T) -> Self {
        Self {
            mass: zero.clone(),
            momentum: zero.clone(),
            fraction_squared: zero.clone(),
            source_upwind: zero.clone(),
            excess_left: zero.clone(),
            excess_right: zero.clone(),
            bottom_left: zero.clone(),
            bottom_right: zero.clone(),
            max_speed: zero.clone(),
        }
    }
}

/// The largest wave speed of the pairs' fluxes (max is exact: any order gives the same).
fn max_speed<'a, T: Real>(terms: impl Iterator<Item = &'a PairTerms<T>>, zero: &T) -> T {
    terms.fold(zero.clone(), |m, t| {
        if t.max_speed > m {
            t.max_speed.clone()
        } else {
            m
        }
    })
}

/// Constants of an evaluation, made once on the thread that made the workspace.
#[derive(Debug, Clone)]
struct Constants<T> {
    half_g: T,
    half: T,
    zero: T,
}

/// What the pair loop reads of one particle.
#[derive(Debug, Clone)]
struct Node<T> {
    /// V_i = (H_i, u_i, H_i u_i): the flux argument.
    surface: State<T>,
    /// X̃_i = h_i/H_i.
    fraction: T,
    /// √(g H_i): the flux's celerity, once per particle rather than twice per pair.
    celerity: T,
    /// Z_i.
    bottom: T,
}

/// What the serial pair loop computes one pair at a time.
#[derive(Debug, Clone)]
struct PairScratch<T> {
    terms: PairTerms<T>,
    flux: Flux<T>,
    flux_scratch: FluxScratch<T>,
}

/// Reusable storage for [`HybridSph::evaluate`] and its results, sized for one cloud.
#[derive(Debug, Clone)]
pub struct Evaluation<T> {
    /// Per-particle inputs of the pair loop, packed so a pair reads two records.
    nodes: Vec<Node<T>>,
    /// Per-pair terms (parallel evaluation only, else empty) and per-particle sums (serial).
    terms: Vec<PairTerms<T>>,
    sums: Vec<Sums<T>>,
    /// The serial loop's pair terms, flux and flux temporaries, reused so that an MPFR
    /// evaluation allocates nothing. The loop borrows them as a local (moved out and back,
    /// no allocation), so that in f64 they stay in registers: as fields of the workspace
    /// every temporary was stored to memory, and reloaded across failed store forwarding.
    pair_scratch: Option<PairScratch<T>>,
    /// Two temporaries for the finish.
    temporaries: [T; 2],
    constants: Constants<T>,
    dh: Vec<T>,
    dq: Vec<T>,
    x_bar: Vec<T>,
    max_speed: T,
}

impl<T: Real> Evaluation<T> {
    /// Storage for `len` particles and `pairs` per-pair records (0 for serial evaluation).
    fn new(len: usize, pairs: usize, gravity: &T) -> Self {
        let node = Node {
            surface: State::from_depth_velocity(T::zero(), T::zero()),
            fraction: T::zero(),
            celerity: T::zero(),
            bottom: T::zero(),
        };
        let terms = PairTerms::zero_like(&T::zero());
        Self {
            nodes: vec![node; len],
            sums: vec![Sums::zero_like(&terms.mass); len],
            terms: vec![terms.clone(); pairs],
            pair_scratch: Some(PairScratch {
                terms,
                flux: Flux::zero(),
                flux_scratch: FluxScratch::new(),
            }),
            dh: vec![T::zero(); len],
            dq: vec![T::zero(); len],
            x_bar: vec![T::zero(); len],
            max_speed: T::zero(),
            temporaries: [T::zero(), T::zero()],
            constants: Constants {
                half_g: gravity.clone() / T::from_int(2),
                half: T::from_ratio(1, 2),
                zero: T::zero(),
            },
        }
    }

    /// dh_i/dt for every cloud index (0 at ghosts).
    pub fn dh(&self) -> &[T] {
        &self.dh
    }

    /// dq_i/dt for every cloud index (0 at ghosts).
    pub fn dq(&self) -> &[T] {
        &self.dq
    }

    /// X̄_i of (9) as used (X̃_i where the denominator vanished; 0 at ghosts).
    pub fn x_bar(&self) -> &[T] {
        &self.x_bar
    }

    /// The largest wave speed any pair's flux reported: the CFL speed.
    pub fn max_speed(&self) -> &T {
        &self.max_speed
    }
}

impl<T: Real> Rates<T> for Evaluation<T> {
    fn dh(&self) -> &[T] {
        &self.dh
    }
    fn dq(&self) -> &[T] {
        &self.dq
    }
    fn max_speed(&self) -> &T {
        &self.max_speed
    }
}

impl<T: Real, F: NumericalFlux> SpatialOperator<T> for HybridSph<T, F> {
    type Workspace = Evaluation<T>;
    fn name(&self) -> &'static str {
        "sph"
    }
    fn cloud(&self) -> &Cloud<T> {
        &self.graph.cloud
    }
    fn gravity(&self) -> &T {
        &self.gravity
    }
    fn cfl_length(&self) -> &T {
        &self.graph.cfl_length
    }
    fn workspace(&self) -> Evaluation<T> {
        self.evaluation()
    }
    fn evaluate(&self, h: &[T], q: &[T], z: &[T], workspace: &mut Evaluation<T>) {
        HybridSph::evaluate(self, h, q, z, workspace)
    }
}

impl<T: Real, F: NumericalFlux> HybridSph<T, F> {
    /// Builds the pair list of `cloud` for `kernel` with smoothing length `ell` (W is
    /// evaluated here, once), for the flux `flux` and gravity `gravity`.
    pub fn new<K: Kernel>(
        cloud: Cloud<T>,
        kernel: &K,
        ell: &T,
        flux: F,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        Ok(Self {
            graph: kernel_graph(cloud, kernel, ell, &gravity)?,
            parallel_from: None,
            flux,
            gravity,
        })
    }

    /// The operator on given `pairs` of `cloud` (each with its weight a_LR, e.g. from
    /// [`build_pairs`] then [`correct_weights`](crate::correct_weights)).
    pub fn with_pairs(
        cloud: Cloud<T>,
        pairs: Vec<Pair<T>>,
        flux: F,
        gravity: T,
    ) -> Result<Self, OperatorError> {
        Ok(Self {
            graph: checked_graph(cloud, pairs, &gravity, "the pairs given".to_owned())?,
            parallel_from: None,
            flux,
            gravity,
        })
    }

    /// The particles, ghosts included.
    pub fn cloud(&self) -> &Cloud<T> {
        &self.graph.cloud
    }

    /// The interacting pairs, built once.
    pub fn pairs(&self) -> &[Pair<T>] {
        &self.graph.pairs
    }

    /// The flux.
    pub fn flux(&self) -> &F {
        &self.flux
    }

    /// Gravity g.
    pub fn gravity(&self) -> &T {
        &self.gravity
    }

    /// The CFL length δ = min_i 2ω_i / Σ_j |a_ij| over real particles (Δx on uniform particles
    /// with ℓ = Δx and the cubic spline, where the scheme is a finite-volume scheme): a step
    /// Δt = CFL · δ / max λ keeps the explicit update within the CFL condition.
    pub fn cfl_length(&self) -> &T {
        &self.graph.cfl_length
    }

    /// Storage for [`evaluate`](Self::evaluate), sized for this cloud.
    pub fn evaluation(&self) -> Evaluation<T> {
        let per_pair = if self.parallel_from.is_some() {
            self.graph.pairs.len()
        } else {
            0
        };
        Evaluation::new(self.graph.cloud.len(), per_pair, &self.gravity)
    }

    /// Evaluates on rayon's current thread pool once there are at least `min_pairs` pairs
    /// (run inside `pool.install(..)` to choose the threads). The results are the same bits
    /// with any number of threads: each pair is solved once, and each particle adds its
    /// pairs in increasing pair order either way. For [`MpDyn`](wbsph_real::MpDyn), give the
    /// pool's threads their precision with
    /// [`set_thread_precision`](wbsph_real::set_thread_precision) in its start handler.
    pub fn parallel_above(mut self, min_pairs: usize) -> Self {
        self.parallel_from = Some(min_pairs);
        self
    }

    /// Evaluates dh/dt and dq/dt at every real particle from depths `h`, discharges `q`
    /// and bottom `z` given at every cloud index (ghost states set by the caller).
    ///
    /// # Panics
    /// If a slice length differs from the cloud's, or `eval` was made for another cloud.
    pub fn evaluate(&self, h: &[T], q: &[T], z: &[T], eval: &mut Evaluation<T>) {
        let n = self.graph.cloud.len();
        assert!(
            h.len() == n && q.len() == n && z.len() == n,
            "state length != cloud length"
        );
        assert!(eval.nodes.len() == n, "evaluation made for another cloud");
        let parallel = self
            .parallel_from
            .is_some_and(|min| self.graph.pairs.len() >= min)
            && rayon::current_num_threads() > 1;
        if parallel && eval.terms.len() != self.graph.pairs.len() {
            // Per-pair storage only for parallel evaluation, made on first use.
            eval.terms.resize(
                self.graph.pairs.len(),
                PairTerms::zero_like(&eval.constants.zero),
            );
        }
        // Constants were made with the workspace, on a thread with a precision (an `MpDyn`
        // worker thread may have none of its own). All storage is reused: a serial MPFR
        // evaluation allocates nothing.
        let Evaluation {
            nodes,
            terms,
            sums,
            pair_scratch,
            temporaries,
            constants,
            dh,
            dq,
            x_bar,
            max_speed,
        } = eval;
        let constants = &*constants;
        let zero = &constants.zero;

        // V_i = (H_i, u_i, H_i u_i), X̃_i = h_i/H_i, Z_i, computed in place.
        let prepare = |(i, node): (usize, &mut Node<T>)| {
            let surface = &mut node.surface;
            surface.h.clone_from(&h[i]);
            surface.h += &z[i];
            node.fraction.clone_from(&h[i]);
            node.fraction /= &surface.h;
            if h[i] > *zero {
                surface.u.clone_from(&q[i]);
                surface.u /= &h[i];
            } else {
                surface.u.clone_from(zero);
            }
            surface.q.clone_from(&surface.h);
            surface.q *= &surface.u;
            node.celerity.clone_from(&self.gravity);
            node.celerity *= &surface.h;
            node.celerity.sqrt_assign();
            node.bottom.clone_from(&z[i]);
        };
        if parallel {
            nodes.par_iter_mut().enumerate().for_each(prepare);
        } else {
            nodes.iter_mut().enumerate().for_each(prepare);
        }
        let nodes = &*nodes;

        if parallel {
            // Pass 1: every pair's flux and terms, once, in parallel.
            // Each worker reuses its own flux storage (made on the worker: an `MpDyn` pool
            // needs `set_thread_precision` in its start handler, as documented above).
            let pair_terms =
                |(scratch, flux): &mut (FluxScratch<T>, Flux<T>),
                 (pair, terms): (&Pair<T>, &mut PairTerms<T>)| {
                    let (l, r) = (&nodes[pair.left], &nodes[pair.right]);
                    self.flux.flux_into_with_celerities(
                        &l.surface,
                        &r.surface,
                        (&l.celerity, &r.celerity),
                        &self.gravity,
                        scratch,
                        flux,
                    );
                    self.pair_terms(pair, l, r, flux, zero, terms)
                };
            self.graph
                .pairs
                .par_iter()
                .zip(terms.par_iter_mut())
                .for_each_init(|| (FluxScratch::new(), Flux::zero()), pair_terms);
            *max_speed = self::max_speed(terms.iter(), zero);
            // Pass 2: each real particle gathers its pairs in increasing pair order, the
            // order in which the serial loop below adds them: the same bits either way.
            let terms = &*terms;
            let outputs = dh
                .par_iter_mut()
                .zip(dq.par_iter_mut())
                .zip(x_bar.par_iter_mut());
            outputs.enumerate().for_each(|(i, ((dh, dq), x_bar))| {
                let mut sums = Sums::zero_like(zero);
                for &(k, left) in self.graph.incident(i) {
                    sums.add(&terms[k], left);
                }
                let mut temporaries = [zero.clone(), zero.clone()];
                self.finish(i, &sums, nodes, constants, &mut temporaries, dh, dq, x_bar);
            });
        } else {
            // One pass: each pair's terms are added to its real particles as they come.
            for s in sums.iter_mut() {
                s.reset(zero);
            }
            max_speed.clone_from(zero);
            let mut local = pair_scratch
                .take()
                .expect("the pair scratch is always returned");
            let PairScratch {
                terms: pair_terms,
                flux,
                flux_scratch,
            } = &mut local;
            for pair in &self.graph.pairs {
                let (l, r) = (&nodes[pair.left], &nodes[pair.right]);
                self.flux.flux_into_with_celerities(
                    &l.surface,
                    &r.surface,
                    (&l.celerity, &r.celerity),
                    &self.gravity,
                    flux_scratch,
                    flux,
                );
                if flux.max_speed > *max_speed {
                    max_speed.clone_from(&flux.max_speed);
                }
                self.pair_terms(pair, l, r, flux, zero, pair_terms);
                // Ghosts' sums are added to as well (cheaper than a test per pair) and
                // never read.
                sums[pair.left].add(pair_terms, true);
                sums[pair.right].add(pair_terms, false);
            }
            *pair_scratch = Some(local);
            // Ghost entries stay 0 from the workspace's creation: only real ones are written.
            let real = self.graph.cloud.real();
            let outputs = dh[real.clone()]
                .iter_mut()
                .zip(&mut dq[real.clone()])
                .zip(&mut x_bar[real.clone()])
                .zip(&sums[real.clone()]);
            for (i, (((dh, dq), x_bar), sums)) in real.zip(outputs) {
                self.finish(i, sums, nodes, constants, temporaries, dh, dq, x_bar);
            }
        }
    }

    /// What one pair adds to its two particles, from its flux (in place).
    fn pair_terms(
        &self,
        pair: &Pair<T>,
        node_l: &Node<T>,
        node_r: &Node<T>,
        flux: &Flux<T>,
        zero: &T,
        out: &mut PairTerms<T>,
    ) {
        // Upwind particle for the pair's mass flux; a tie (lake at rest) goes left.
        let up = if flux.mass >= *zero { node_l } else { node_r };
        let (x_up, z_up) = (&up.fraction, &up.bottom);
        let a = &pair.weight;
        // a X_ij, held in `fraction_squared` until the last use.
        let ax = &mut out.fraction_squared;
        ax.clone_from(a);
        *ax *= x_up;
        out.mass.clone_from(ax);
        out.mass *= &flux.mass;
        out.momentum.clone_from(ax);
        out.momentum *= &flux.momentum;
        out.source_upwind.clone_from(ax);
        out.source_upwind *= &up.surface.h;
        out.source_upwind *= z_up;
        *ax *= x_up;
        for (target, value, own) in [
            (&mut out.excess_left, x_up, &node_l.fraction),
            (&mut out.excess_right, x_up, &node_r.fraction),
            (&mut out.bottom_left, z_up, &node_l.bottom),
            (&mut out.bottom_right, z_up, &node_r.bottom),
        ] {
            // a (v_ij − v_own)
            target.clone_from(value);
            *target -= own;
            *target *= a;
        }
        out.max_speed.clone_from(&flux.max_speed);
    }

    /// Turns particle `i`'s sums into dh_i/dt, dq_i/dt and X̄_i (0 at ghosts), in place.
    #[allow(clippy::too_many_arguments)]
    fn finish(
        &self,
        i: usize,
        s: &Sums<T>,
        nodes: &[Node<T>],
        c: &Constants<T>,
        [source, centred]: &mut [T; 2],
        dh: &mut T,
        dq: &mut T,
        x_bar: &mut T,
    ) {
        if !self.graph.cloud.is_real(i) {
            dh.clone_from(&c.zero);
            dq.clone_from(&c.zero);
            x_bar.clone_from(&c.zero);
            return;
        }
        let x_tilde = &nodes[i].fraction;
        let h_bar = &nodes[i].surface.h;
        // Corrected (9); a zero denominator leaves X̄ free (NOTES.md §2): take X̃_i.
        if s.fraction_excess == c.zero {
            x_bar.clone_from(x_tilde);
        } else {
            x_bar.clone_from(&s.fraction_squared);
            *x_bar /= &s.fraction_excess;
            // ½ by a multiplication: the value of a division by 2, cheaper.
            *x_bar *= &c.half;
        }
        // (8) as g/2 Σ a X H Z − g H̄ X̄ Σ a (Z_ij − Z_i): see the type's documentation.
        source.clone_from(&c.half_g);
        *source *= &s.source_upwind;
        centred.clone_from(&self.gravity);
        *centred *= h_bar;
        *centred *= &*x_bar;
        *centred *= &s.bottom_excess;
        *source -= &*centred;
        let volume = &self.graph.cloud.volumes()[i];
        dh.clone_from(&s.mass_flux);
        *dh /= volume;
        dh.negate();
        *source -= &s.momentum_flux;
        *source /= volume;
        dq.clone_from(source);
    }
}

/// The pairs of `cloud` with the paper's weights for `kernel` and ℓ = `ell`, checked as
/// [`checked_graph`] does: what every pair operator's `new` builds.
pub(crate) fn kernel_graph<T: Real, K: Kernel>(
    cloud: Cloud<T>,
    kernel: &K,
    ell: &T,
    gravity: &T,
) -> Result<PairGraph<T>, OperatorError> {
    if !(ell.is_finite() && *ell > T::zero()) {
        return Err(OperatorError::SmoothingLength(ell.to_string()));
    }
    let pairs = build_pairs(&cloud, kernel, ell);
    let reach = (kernel.support::<T>() * ell).to_string();
    checked_graph(cloud, pairs, gravity, reach)
}

/// Checks g and builds the pair graph; an isolated particle's error names `reach`, the
/// neighbourhood the pairs came from.
pub(crate) fn checked_graph<T: Real>(
    cloud: Cloud<T>,
    pairs: Vec<Pair<T>>,
    gravity: &T,
    reach: String,
) -> Result<PairGraph<T>, OperatorError> {
    if !(gravity.is_finite() && *gravity > T::zero()) {
        return Err(OperatorError::Gravity(gravity.to_string()));
    }
    let positions = cloud.positions().to_vec();
    PairGraph::new(cloud, pairs).map_err(|index| OperatorError::Isolated {
        index,
        x: positions[index].to_string(),
        reach,
    })
}
