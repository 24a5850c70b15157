//! `sph`: the paper's scheme (7)–(9) with the corrected (9), on the line and in the plane:
//! the free-surface flux of [`SurfaceScheme`] with the paper's source (8)–(9).

use super::surface::source_kit::*;

/// The paper's scheme (Berthon, de Leffe & Michel-Dansac 2014, (7)–(8) with (9)
/// corrected as in NOTES.md §1), for any [`Geometry`]. With the pair weight 2 c_ij n_ij
/// (a_ij = 2 ω_i ω_j W'_ij on the line, where n = +1 from left to right), the flux F on the
/// free-surface states V = (H, H u) in the pair's frame, X = h/H, and X_ij, H_ij, Z_ij the
/// upwind particle's for the pair's mass flux (ties to the left):
///
/// ω_i dh_i/dt = −Σ_j 2c_ij X_ij F_H,ij,
///
/// ω_i dq_i/dt = −Σ_j 2c_ij X_ij F_Q,ij + g/2 Σ_j 2c_ij X_ij H_ij Z_ij n_ij
///             − g H_i X̄_i ⊙ Σ_j 2c_ij (Z_ij − Z_i) n_ij,
///
/// (8) in the form H_ij (1 − X_ij) = Z_ij, H_i (1 − X̃_i) = Z_i, with the corrected (9) per
/// axis a,
///
/// X̄_i^a = ½ Σ_j c_ij X_ij² n_ij^a / Σ_j c_ij (X_ij − X̃_i) n_ij^a,
///
/// and X̄_i^a = X̃_i where the denominator is exactly zero (NOTES.md §2). On the line this is
/// the paper's scheme as printed, with (9) corrected; in the plane, one X̄ per axis (a scalar
/// X̄ cannot cancel both components of the lake-at-rest residual, TWO-D.md).
///
/// **Why (8) is evaluated in this form.** The X̄ part is then exactly zero in floating point
/// on a flat bottom (Σ_j 2c_ij (Z_ij − Z_i) n_ij = 0), whatever X̄ is. Written as printed, it
/// is a difference of two rounded products times X̄_i; where X is nearly (not exactly)
/// constant on a stencil the denominator of (9) is round-off, X̄_i is huge, and the product
/// is O(1) garbage: a dam break over Z = 1 then reached negative depths in 4 steps.
///
/// Where it is exact:
/// - **lake at rest** (u = 0, H constant): the residual of axis a is
///   g H² [−Σ_j 2c_ij X_ij² n_ij^a + 2 X̄_i^a Σ_j 2c_ij (X_ij − X̃_i) n_ij^a], which X̄_i^a
///   cancels wherever its denominator is not zero, on any particles. Where it is exactly
///   zero (X constant on the stencil, or a particle upwind of all its pairs) the residual is
///   −g H² X̃_i² 2 S_i^a with S_i = Σ_j c_ij n_ij: zero on uniform particles with mirror
///   ghosts (the line), on lattices (the plane), and with corrected weights.
/// - **mass** Σ_i ω_i h_i is conserved: every pair term is added to one particle and
///   subtracted from the other.
/// - **momentum** Σ_i ω_i q_i is conserved over a flat bottom (Z ≡ c) with periodic
///   particles: the X̄ part is exactly zero and the rest are pair terms.
///
/// Caveats: where a denominator of (9) is nearly zero, X̄ is large; on the line that made
/// the scheme unstable on jittered particles (NOTES.md §6). In the plane the per-axis X̄
/// ties the scheme to the axes: a quarter turn gives the rotated bits, other rotations are
/// not symmetries of it.
pub type Sph<F> = SurfaceScheme<F, PaperSource>;

/// The paper's source (8) with the corrected (9), per axis (see [`Sph`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PaperSource;

/// What the source adds of one pair (L, R) besides the flux: computed once per pair,
/// gathered by both particles.
#[derive(Debug, Clone)]
pub struct PaperTerms<T: Real, G: Geometry> {
    /// 2c X_up H_up Z_up n: the centred part of (8).
    upwind: G::Vector<T>,
    /// 2c X_up² n: (9)'s numerator, up to the factor ½.
    squared: G::Vector<T>,
    /// 2c (X̃_R − X̃_L) n and 2c (Z_R − Z_L) n: the downwind particle's 2c (X_ij − X̃_i) n_ij
    /// and 2c (Z_ij − Z_i) n_ij, from L (n_LR) and from R (n_RL = −n_LR, X̃_L − X̃_R) alike;
    /// at the upwind particle they are a difference of equal values, zero.
    fraction_jump: G::Vector<T>,
    bottom_jump: G::Vector<T>,
}

/// The finish's temporaries: the source, its centred part and X̄.
#[derive(Debug, Clone)]
pub struct PaperScratch<T> {
    source: T,
    centred: T,
    quotient: T,
}

/// Σ 2c X F_H; Σ 2c X F_Q, Σ 2c X H Z n, Σ 2c X² n, Σ 2c (X_ij − X̃_i) n and
/// Σ 2c (Z_ij − Z_i) n (the last two exactly 0 where X, Z are constant on the stencil).
type PaperSums<T, G> = Lanes<T, G, 1, 5>;

impl<T: Real, G: Geometry> SurfaceSource<T, G> for PaperSource {
    const NAME: &'static str = "sph";
    const READS_DEPTH: bool = false;
    type Terms = PaperTerms<T, G>;
    type Sums = PaperSums<T, G>;
    type Scratch = PaperScratch<T>;

    fn terms() -> Self::Terms {
        let vector = || G::Vector::from_fn(|_| T::zero());
        PaperTerms {
            upwind: vector(),
            squared: vector(),
            fraction_jump: vector(),
            bottom_jump: vector(),
        }
    }

    fn scratch() -> Self::Scratch {
        PaperScratch {
            source: T::zero(),
            centred: T::zero(),
            quotient: T::zero(),
        }
    }

    #[inline(always)]
    fn pair(pair: UpwindPair<'_, T, G>, _scratch: &mut PaperScratch<T>, out: &mut Self::Terms) {
        let (up, (l, r), link) = (pair.up(), pair.nodes, pair.link);
        let s = &mut out.upwind.as_mut_slice()[0];
        s.assign_mul(pair.weighted, up.surface_height());
        *s *= &up.bottom;
        G::orient(&mut out.upwind, link);
        out.squared.as_mut_slice()[0].assign_mul(pair.weighted, &up.fraction);
        G::orient(&mut out.squared, link);
        for (target, right, left) in [
            (&mut out.fraction_jump, &r.fraction, &l.fraction),
            (&mut out.bottom_jump, &r.bottom, &l.bottom),
        ] {
            // 2c (v_R − v_L) n
            let s = &mut target.as_mut_slice()[0];
            s.assign_sub(right, left);
            *s *= pair.weight;
            G::orient(target, link);
        }
    }

    #[inline(always)]
    fn share<'a>(
        flux: &'a FluxTerms<T, G>,
        t: &'a Self::Terms,
        left: bool,
    ) -> Share<'a, T, G, 1, 5> {
        let signed_vector = |v: &'a G::Vector<T>| {
            let v = v.as_slice();
            G::Vector::from_fn(|a| signed(&v[a], left))
        };
        // The jumps go to the downwind particle only, unsigned (see `PaperTerms`).
        let downwind = left != flux.left_upwind;
        let jump = |v: &'a G::Vector<T>| {
            let v = v.as_slice();
            G::Vector::from_fn(|a| downwind.then_some((&v[a], false)))
        };
        let (mass, momentum) = flux.signed(left);
        Lanes {
            scalars: [mass],
            vectors: [
                momentum,
                signed_vector(&t.upwind),
                signed_vector(&t.squared),
                jump(&t.fraction_jump),
                jump(&t.bottom_jump),
            ],
        }
    }

    #[inline(always)]
    fn finish(
        c: &GravityConstants<T>,
        particle: Particle<'_, T, SurfaceNode<T, G>, Self::Sums>,
        scratch: &mut PaperScratch<T>,
        out: &mut ParticleRates<T, G>,
    ) {
        let PaperScratch {
            source,
            centred,
            quotient,
        } = scratch;
        let Particle {
            node,
            sums,
            volume,
            record,
        } = particle;
        let [mass] = &sums.scalars;
        let [momentum, upwind, squared, excess, bottom] = &sums.vectors;
        let h_bar = node.surface_height();
        // × 1/ω_i (rounded once, when the operator was built) rather than ÷ ω_i on the
        // line: within an ulp of it, and two divisions fewer per particle (a fifth of MPFR's
        // time was divisions); where ω_i is a power of 2, as on the paper's uniform
        // particles, the bits are the division's. The plane divides (as it always has: the
        // line's and the plane's results keep their bits).
        let scale = |out: &mut T, value: &T| {
            if G::DIM == 1 {
                out.assign_mul(value, volume.inverse);
            } else {
                out.assign_div(value, volume.volume);
            }
        };
        let axes = momentum.as_slice().iter().zip(upwind.as_slice());
        let axes = axes.zip(squared.as_slice().iter().zip(excess.as_slice()));
        let axes = axes.zip(bottom.as_slice()).zip(out.dq.as_mut_slice());
        for (axis, ((((momentum, upwind), (squared, excess)), bottom), dq)) in axes.enumerate() {
            source.assign_mul(&c.half_g, upwind);
            // Where Σ 2c (Z_ij − Z_i) n^a = 0 (a flat stencil) the X̄ part is ±0 and `source`
            // (a product of g/2 > 0 and a sum started at +0) is not −0 (barring an
            // underflow of that product): subtracting it would change no bit. Skipped: four
            // MPFR operations fewer on flat ground.
            let flat = bottom.is_zero();
            let recorded = record && axis == 0;
            if !flat || recorded {
                // Corrected (9); a zero denominator leaves X̄ free (NOTES.md §2): take X̃_i.
                let x_bar: &T = if excess.is_zero() {
                    T::borrow_or_copy(&node.fraction, quotient)
                } else {
                    quotient.assign_div(squared, excess);
                    // The value of a division by 2, cheaper.
                    quotient.halve();
                    quotient
                };
                if recorded {
                    out.record.clone_from(x_bar);
                }
                if !flat {
                    centred.assign_mul(&c.g, h_bar);
                    *centred *= x_bar;
                    *centred *= bottom;
                    *source -= &*centred;
                }
            }
            *source -= momentum;
            scale(dq, source);
        }
        scale(&mut out.dh, mass);
        out.dh.negate();
    }
}
