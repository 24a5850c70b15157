//! The space the particles live in: the [`Line`] (the paper's setting) or the plane
//! ([`Plane`](crate::plane::Plane)). A [`Geometry`] says what a point, a cloud and a pair
//! are there, how a pair's flux is solved in the pair's frame (the identity on the line,
//! the rotation onto n_ij in the plane) and in which order a particle adds its pairs' terms
//! (its sweep). The schemes ([`PairScheme`](crate::PairScheme)) are written once against it.

use crate::sweep::{LineSweep, Link};
use crate::{Cloud, Pair};
use core::fmt::Debug;
use core::ops::Range;
use wbsph_real::Real;
use wbsph_riemann::{Flux, FluxScratch, NumericalFlux, State, StateTerms};

/// A fixed number of components, one per axis of a geometry (`[E; 1]` on the line,
/// `[E; 2]` in the plane): velocities, discharges and the vector lanes of a scheme.
pub trait Components<E>: Sized {
    /// Components made by `f(axis)`.
    fn from_fn(f: impl FnMut(usize) -> E) -> Self;
    /// The components, axis by axis.
    fn as_slice(&self) -> &[E];
    /// The components, axis by axis, mutably.
    fn as_mut_slice(&mut self) -> &mut [E];
}

// One impl per dimension rather than one over `[E; N]`: `core::array::from_fn` goes
// through a fallible, erased builder that the tool instantiated 1 700 times (200 000 lines
// of LLVM IR, 5 % of the CLI's).
impl<E> Components<E> for [E; 1] {
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> E) -> Self {
        [f(0)]
    }
    #[inline(always)]
    fn as_slice(&self) -> &[E] {
        self
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [E] {
        self
    }
}

impl<E> Components<E> for [E; 2] {
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> E) -> Self {
        let x = f(0);
        [x, f(1)]
    }
    #[inline(always)]
    fn as_slice(&self) -> &[E] {
        self
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [E] {
        self
    }
}

/// What every cloud of particles offers the pair loop and the time stepping: positions,
/// volumes ω_i, and which indices are real particles (a contiguous range; the others are
/// ghosts whose states the caller sets).
pub trait ParticleSet<T: Real>: Clone + Debug + Send + Sync {
    /// A position: x on the line, (x, y) in the plane.
    type Point: Clone + Debug + Send + Sync + PartialEq;
    /// Particles, ghosts included.
    fn len(&self) -> usize;
    /// Never true: a cloud has real particles.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Positions, ghosts included.
    fn positions(&self) -> &[Self::Point];
    /// Volumes ω_i, ghosts included.
    fn volumes(&self) -> &[T];
    /// The indices of the real particles.
    fn real(&self) -> Range<usize>;
    /// Whether index `i` is a real particle.
    fn is_real(&self, i: usize) -> bool {
        self.real().contains(&i)
    }
    /// Position `i` as text, for error messages: `x` or `(x, y)`.
    fn position_text(&self, i: usize) -> String;
    /// One smoothing length ℓ_i per index of a graded cloud (`None`: one ℓ for all).
    fn smoothing_lengths(&self) -> Option<&[T]> {
        None
    }
}

/// What every pair list offers: its two particles and its weight.
pub trait PairOf<T>: Clone + Debug + Send + Sync {
    /// The left particle L (the one the pair's normal starts from).
    fn left(&self) -> usize;
    /// The right particle R.
    fn right(&self) -> usize;
    /// The weight: a_LR = 2 ω_L ω_R W'_LR on the line, c_LR = ω_L ω_R |∂W₂/∂r| in the plane.
    fn weight(&self) -> &T;
}

impl<T: Real> PairOf<T> for Pair<T> {
    fn left(&self) -> usize {
        self.left
    }
    fn right(&self) -> usize {
        self.right
    }
    fn weight(&self) -> &T {
        &self.weight
    }
}

/// The line or the plane: what a scheme's pair physics needs to run in either.
///
/// On the line a pair (L, R), x_L < x_R, has the weight a_LR and the normal +1 (the flux is
/// solved left to right as it is); in the plane it has the weight c_LR and the unit normal
/// n_LR, and the flux is solved on the normal components and rotated back. Written with
/// these, `sph` and `sph-hu` are one piece of code in both: with a_ij = 2 c_ij n_ij on the
/// line, their planar formulas (TWO-D.md) are the paper's.
pub trait Geometry: Copy + Clone + Debug + Default + PartialEq + Send + Sync + 'static {
    /// Axes: 1 or 2.
    const DIM: usize;
    /// `line` or `plane`.
    const NAME: &'static str;
    /// Values per axis (`[E; DIM]`).
    type Vector<E: Clone + Debug + Send + Sync>: Components<E> + Clone + Debug + Send + Sync;
    /// The particle clouds.
    type Cloud<T: Real>: ParticleSet<T>;
    /// The pairs as built and corrected (public: [`Pair`] or
    /// [`PlanarPair`](crate::plane::PlanarPair)).
    type Pair<T: Real>: PairOf<T>;
    /// A pair as the pair loop streams it: 32-bit indices, the weight, and the frame.
    type Link<T: Real>: Clone + Debug + Send + Sync;
    /// A particle's state as a flux takes it, on V = (H, H u).
    type State<T: Real>: Clone + Debug + Send + Sync;
    /// A pair's flux: mass, momentum per axis, wave speed.
    type Flux<T: Real>: Clone + Debug + Send + Sync;
    /// The flux's temporaries.
    type FluxScratch<T: Real>: Clone + Debug + Send;
    /// The order in which particles add their pairs' terms, and the storage that takes.
    type Sweep<T: Real>: crate::sweep::Sweep<T, Self>;
    /// A pair's frame: nothing on the line (n = +1), the unit normal n_LR in the plane.
    type Frame<T: Real>: Clone + Debug + Send + Sync;
    /// What a per-particle pass that reads neighbours ([`PairScheme::complete`]) sees of
    /// them: on the line whether the run of nodes starts and ends at the cloud's ends (the
    /// neighbours are the adjacent nodes), in the plane every real particle's pairs
    /// ([`PlaneAround`](crate::plane::PlaneAround)).
    ///
    /// [`PairScheme::complete`]: crate::PairScheme::complete
    type Around<'a, T: Real + 'a>: Copy;
    /// What turns two positions into a pair's offset x_R − x_L: nothing on the line, the
    /// periods in the plane (the minimum image across periodic sides).
    type Wrap<T: Real>: Clone + Debug + Send + Sync;

    /// Checks that every pair names particles of `cloud` as the geometry's pairs must.
    fn check_pairs<T: Real>(
        cloud: &Self::Cloud<T>,
        pairs: &[Self::Pair<T>],
    ) -> Result<(), crate::OperatorError>;
    /// The compact form of a pair (for the loop); `None` if an index does not fit 32 bits.
    fn link<T: Real>(pair: &Self::Pair<T>) -> Option<Self::Link<T>>;
    /// A state to be overwritten.
    fn zero_state<T: Real>() -> Self::State<T>;
    /// Sets a free-surface state: H = h + z, u = q/h (0 where h ≤ 0) per axis, H u, and
    /// what the flux needs of it once per particle (`tmp` a temporary).
    fn set_state<T: Real>(
        state: &mut Self::State<T>,
        input: (&T, Self::Vector<&T>, &T),
        constants: (&T, &T),
        tmp: &mut T,
    );
    /// H of a state.
    fn state_depth<T: Real>(state: &Self::State<T>) -> &T;
    /// A zero flux, storage for [`flux_into`](Self::flux_into).
    fn zero_flux<T: Real>() -> Self::Flux<T>;
    /// Fresh temporaries for [`flux_into`](Self::flux_into).
    fn flux_scratch<T: Real>() -> Self::FluxScratch<T>;
    /// The flux of the pair `link` between its states, in its frame, into `out`.
    fn flux_into<T: Real, F: NumericalFlux>(
        flux: &F,
        states: (&Self::State<T>, &Self::State<T>),
        link: &Self::Link<T>,
        g: &T,
        scratch: &mut Self::FluxScratch<T>,
        out: &mut Self::Flux<T>,
    );
    /// The pair's frame.
    fn frame<T: Real>(link: &Self::Link<T>) -> &Self::Frame<T>;
    /// The origin, a position to be overwritten.
    fn origin<T: Real>() -> <Self::Cloud<T> as ParticleSet<T>>::Point;
    /// The [`Wrap`](Self::Wrap) of `cloud`.
    fn wrap<T: Real>(cloud: &Self::Cloud<T>) -> Self::Wrap<T>;
    /// Half the offset, (x_R − x_L)/2 per axis (the minimum image in the plane): from a
    /// particle to the middle of its pair.
    fn half_offset<T: Real>(
        left: &<Self::Cloud<T> as ParticleSet<T>>::Point,
        right: &<Self::Cloud<T> as ParticleSet<T>>::Point,
        wrap: &Self::Wrap<T>,
    ) -> Self::Vector<T>;
    /// The flux between the depth states (h_L, h_L u_L) and (h_R, h_R u_R) (velocities per
    /// axis) in the frame `frame`: on the line the flux itself, in the plane the flux on the
    /// normal components with the tangential velocity upwinded, rotated back
    /// ([`flux_rotated`](wbsph_riemann::flux_rotated)), as (F_h, F_q per axis, wave speed).
    /// For the reconstructions, whose states are made per pair (`sph-hr`).
    #[allow(clippy::type_complexity)]
    fn depth_flux<T: Real, F: NumericalFlux>(
        flux: &F,
        left: (T, &Self::Vector<T>),
        right: (T, &Self::Vector<T>),
        frame: &Self::Frame<T>,
        g: &T,
    ) -> (T, Self::Vector<T>, T);
    /// v ← v + s n (v + s on the line: no product by n = +1).
    fn add_along_normal<T: Real>(v: &mut Self::Vector<T>, s: &T, frame: &Self::Frame<T>);
    /// The mass flux F_H.
    fn flux_mass<T: Real>(flux: &Self::Flux<T>) -> &T;
    /// Component `axis` of the momentum flux F_Q.
    fn flux_momentum<T: Real>(flux: &Self::Flux<T>, axis: usize) -> &T;
    /// The flux's wave speed.
    fn flux_speed<T: Real>(flux: &Self::Flux<T>) -> &T;
    /// 2 c_LR = a_LR n_LR: the pair weight of the flux terms (`tmp` holds it where it has to
    /// be computed).
    fn doubled_weight<'a, T: Real>(link: &'a Self::Link<T>, tmp: &'a mut T) -> &'a T;
    /// v ← s n_LR for a vector lane whose first component holds the scalar s (nothing on
    /// the line, where n = +1).
    fn orient<T: Real>(v: &mut Self::Vector<T>, link: &Self::Link<T>);
    /// The CFL length δ of the weights (δ = min 2ω_i / Σ_j |a_ij| on the line,
    /// min ω_i / Σ_j c_ij in the plane): Δt = CFL δ / λ; `Err(i)` for a real particle i
    /// whose weights sum to zero.
    fn cfl_length<T: Real>(
        cloud: &Self::Cloud<T>,
        pairs: &[Self::Pair<T>],
        sweep: &Self::Sweep<T>,
    ) -> Result<T, usize>;
}

/// The line: particles x_i on an interval, pairs (L, R) with x_L < x_R and a_LR.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct Line;

/// A line particle's state as the flux takes it, with what the flux needs of it once per
/// particle rather than twice per pair ([`StateTerms`]: √(g H) and H u² + g H²/2).
#[derive(Debug, Clone)]
pub struct LineState<T> {
    /// V = (H, u, H u).
    pub state: State<T>,
    /// √(g H) and H u² + g H²/2.
    pub terms: StateTerms<T>,
}

impl<T: Real> ParticleSet<T> for Cloud<T> {
    type Point = T;
    fn len(&self) -> usize {
        Cloud::len(self)
    }
    fn positions(&self) -> &[T] {
        Cloud::positions(self)
    }
    fn volumes(&self) -> &[T] {
        Cloud::volumes(self)
    }
    fn real(&self) -> Range<usize> {
        Cloud::real(self)
    }
    fn is_real(&self, i: usize) -> bool {
        Cloud::is_real(self, i)
    }
    fn position_text(&self, i: usize) -> String {
        Cloud::positions(self)[i].to_string()
    }
}

impl Geometry for Line {
    const DIM: usize = 1;
    const NAME: &'static str = "line";
    type Vector<E: Clone + Debug + Send + Sync> = [E; 1];
    type Cloud<T: Real> = Cloud<T>;
    type Pair<T: Real> = Pair<T>;
    type Link<T: Real> = Link<T>;
    type State<T: Real> = LineState<T>;
    type Flux<T: Real> = Flux<T>;
    type FluxScratch<T: Real> = FluxScratch<T>;
    type Sweep<T: Real> = LineSweep;
    type Frame<T: Real> = ();
    /// (run starts at the cloud's first particle, run ends at its last).
    type Around<'a, T: Real + 'a> = (bool, bool);
    type Wrap<T: Real> = ();

    fn check_pairs<T: Real>(
        cloud: &Cloud<T>,
        pairs: &[Pair<T>],
    ) -> Result<(), crate::OperatorError> {
        crate::operator::check_line_pairs(cloud, pairs)
    }

    fn link<T: Real>(pair: &Pair<T>) -> Option<Link<T>> {
        Some(Link {
            left: u32::try_from(pair.left).ok()?,
            right: u32::try_from(pair.right).ok()?,
            weight: pair.weight.clone(),
        })
    }

    fn zero_state<T: Real>() -> LineState<T> {
        LineState {
            state: State::from_depth_velocity(T::zero(), T::zero()),
            terms: StateTerms::new(),
        }
    }

    #[inline(always)]
    fn set_state<T: Real>(
        s: &mut LineState<T>,
        (h, [q], z): (&T, [&T; 1], &T),
        (g, zero): (&T, &T),
        tmp: &mut T,
    ) {
        let surface = &mut s.state;
        surface.h.assign_add(h, z);
        // Divide, then overwrite where dry: f64 code then vectorizes the loop over the
        // nodes (a division under a condition does not), and an MPFR 0/0 at a dry particle
        // is discarded.
        surface.u.assign_div(q, h);
        if !(*h > *zero) {
            surface.u.clone_from(zero);
        }
        surface.q.assign_mul(&surface.h, &surface.u);
        s.terms.compute(surface, g, tmp);
    }

    #[inline(always)]
    fn state_depth<T: Real>(s: &LineState<T>) -> &T {
        &s.state.h
    }

    fn zero_flux<T: Real>() -> Flux<T> {
        Flux::zero()
    }

    fn flux_scratch<T: Real>() -> FluxScratch<T> {
        FluxScratch::new()
    }

    #[inline(always)]
    fn flux_into<T: Real, F: NumericalFlux>(
        flux: &F,
        (l, r): (&LineState<T>, &LineState<T>),
        _link: &Link<T>,
        g: &T,
        scratch: &mut FluxScratch<T>,
        out: &mut Flux<T>,
    ) {
        flux.flux_into_with_terms(&l.state, &r.state, (&l.terms, &r.terms), g, scratch, out);
    }

    #[inline(always)]
    fn frame<T: Real>(_link: &Link<T>) -> &() {
        &()
    }

    fn origin<T: Real>() -> T {
        T::zero()
    }

    fn wrap<T: Real>(_cloud: &Cloud<T>) {}

    #[inline(always)]
    fn half_offset<T: Real>(left: &T, right: &T, _wrap: &()) -> [T; 1] {
        let mut half = right.clone() - left;
        half.halve();
        [half]
    }

    #[inline(always)]
    fn depth_flux<T: Real, F: NumericalFlux>(
        flux: &F,
        (h_l, [u_l]): (T, &[T; 1]),
        (h_r, [u_r]): (T, &[T; 1]),
        _frame: &(),
        g: &T,
    ) -> (T, [T; 1], T) {
        let left = State::from_depth_velocity(h_l, u_l.clone());
        let right = State::from_depth_velocity(h_r, u_r.clone());
        let f = flux.flux(&left, &right, g);
        (f.mass, [f.momentum], f.max_speed)
    }

    #[inline(always)]
    fn add_along_normal<T: Real>([v]: &mut [T; 1], s: &T, _frame: &()) {
        *v += s;
    }

    #[inline(always)]
    fn flux_mass<T: Real>(flux: &Flux<T>) -> &T {
        &flux.mass
    }

    #[inline(always)]
    fn flux_momentum<T: Real>(flux: &Flux<T>, _axis: usize) -> &T {
        &flux.momentum
    }

    #[inline(always)]
    fn flux_speed<T: Real>(flux: &Flux<T>) -> &T {
        &flux.max_speed
    }

    #[inline(always)]
    fn doubled_weight<'a, T: Real>(link: &'a Link<T>, _tmp: &'a mut T) -> &'a T {
        // a_LR is 2 c_LR n_LR with n_LR = +1: the weight as stored.
        &link.weight
    }

    #[inline(always)]
    fn orient<T: Real>(_v: &mut [T; 1], _link: &Link<T>) {}

    fn cfl_length<T: Real>(
        cloud: &Cloud<T>,
        pairs: &[Pair<T>],
        _sweep: &LineSweep,
    ) -> Result<T, usize> {
        let mut reach_sum = vec![T::zero(); cloud.len()];
        for pair in pairs {
            let a = pair.weight.abs();
            reach_sum[pair.left] += &a;
            reach_sum[pair.right] += &a;
        }
        let mut cfl_length: Option<T> = None;
        for i in cloud.real() {
            if reach_sum[i] == T::zero() {
                return Err(i);
            }
            let length = cloud.volumes()[i].clone() * T::from_int(2) / &reach_sum[i];
            cfl_length = Some(match cfl_length {
                Some(current) => current.min(length),
                None => length,
            });
        }
        Ok(cfl_length.expect("a cloud has real particles"))
    }
}
