//! Checks of the rotated fluxes, one generic body per property, in f64 and 113-bit MPFR.

use crate::*;
use nalgebra::Vector2;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use wbsph_real::Real;

fn runner(cases: u32) -> TestRunner {
    let config = Config::with_cases(cases);
    let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
}

fn g<T: Real>() -> T {
    T::from_ratio(981, 100)
}

fn planar<T: Real>(h: f64, u: f64, v: f64) -> PlanarState<T> {
    let r = |x: f64| T::from_f64_rounded(x);
    PlanarState::from_depth_velocity(r(h), Vector2::new(r(u), r(v)))
}

/// The unit normal at `angle`, as a pair geometry computes it: d/|d| in the type.
fn normal<T: Real>(angle: f64) -> Vector2<T> {
    let (x, y) = (
        T::from_f64_rounded(angle.cos()),
        T::from_f64_rounded(angle.sin()),
    );
    let r = (x.square() + y.square()).sqrt();
    Vector2::new(x / &r, y / &r)
}

/// (x, y) ↦ (−y, x).
fn quarter_turn<T: Real>(v: &Vector2<T>) -> Vector2<T> {
    Vector2::new(-v.y.clone(), v.x.clone())
}

fn turned<T: Real>(s: &PlanarState<T>) -> PlanarState<T> {
    PlanarState {
        h: s.h.clone(),
        velocity: quarter_turn(&s.velocity),
        discharge: quarter_turn(&s.discharge),
    }
}

/// F(U, U; n) is the physical flux through n, to a few ε of its size (the rotation rounds).
fn consistency<T: Real>(s: (f64, f64, f64), angle: f64) {
    let state = planar::<T>(s.0, s.1, s.2);
    let (n, g) = (normal::<T>(angle), g::<T>());
    let (mass, momentum) = physical_flux_planar(&state, &n, &g);
    let scale =
        state.h.clone() * (state.velocity.norm_squared_real() + g.clone() * &state.h) + T::one();
    let tol = scale * T::epsilon() * T::from_int(64);
    for kind in FluxKind::ALL {
        let f = flux_rotated(&kind, &state, &state, &n, &g);
        assert!(
            (f.mass.clone() - &mass).abs() <= tol,
            "{kind}: {f:?} vs {mass}"
        );
        for k in 0..2 {
            let err = (f.momentum[k].clone() - &momentum[k]).abs();
            assert!(err <= tol, "{kind}: {f:?} vs {momentum:?}");
        }
    }
}

/// A quarter turn of both states and the normal turns the flux, bit for bit: u·n and u·t
/// are the same two products summed in the other order.
fn quarter_turn_invariance<T: Real>(l: (f64, f64, f64), r: (f64, f64, f64), angle: f64) {
    let (sl, sr) = (planar::<T>(l.0, l.1, l.2), planar::<T>(r.0, r.1, r.2));
    let (n, g) = (normal::<T>(angle), g::<T>());
    for kind in FluxKind::ALL {
        let f = flux_rotated(&kind, &sl, &sr, &n, &g);
        let t = flux_rotated(&kind, &turned(&sl), &turned(&sr), &quarter_turn(&n), &g);
        assert!(t.mass == f.mass, "{kind}: {f:?} vs {t:?}");
        assert!(
            t.momentum == quarter_turn(&f.momentum),
            "{kind}: {f:?} vs {t:?}"
        );
        assert!(t.max_speed == f.max_speed, "{kind}");
    }
}

/// F(U_R, U_L; −n) = −F(U_L, U_R; n): bit for bit for every flux mirror symmetric bit for
/// bit in 1D (all but Godunov), to a few ε for Godunov.
fn antisymmetry<T: Real>(l: (f64, f64, f64), r: (f64, f64, f64), angle: f64) {
    let (sl, sr) = (planar::<T>(l.0, l.1, l.2), planar::<T>(r.0, r.1, r.2));
    let (n, g) = (normal::<T>(angle), g::<T>());
    let minus_n = -n.clone();
    for kind in FluxKind::ALL {
        let f = flux_rotated(&kind, &sl, &sr, &n, &g);
        let b = flux_rotated(&kind, &sr, &sl, &minus_n, &g);
        if kind != FluxKind::Godunov {
            assert!(b.mass == -f.mass.clone(), "{kind}: {f:?} vs {b:?}");
            assert!(b.momentum == -f.momentum.clone(), "{kind}: {f:?} vs {b:?}");
        } else {
            let scale = f.mass.abs() + f.momentum.x.abs() + f.momentum.y.abs() + T::one();
            let tol = scale * T::epsilon() * T::from_int(64);
            assert!((b.mass + &f.mass).abs() <= tol, "{kind}");
            for k in 0..2 {
                assert!(
                    (b.momentum[k].clone() + &f.momentum[k]).abs() <= tol,
                    "{kind}"
                );
            }
        }
    }
}

/// Through n = (1, 0) the planar flux is the 1D flux bit for bit, with the tangential
/// velocity of the upwind side carried by the mass flux.
fn reduces_to_1d<T: Real>(l: (f64, f64, f64), r: (f64, f64, f64)) {
    let (sl, sr) = (planar::<T>(l.0, l.1, l.2), planar::<T>(r.0, r.1, r.2));
    let n = Vector2::new(T::one(), T::zero());
    let g = g::<T>();
    for kind in FluxKind::ALL {
        let f = flux_rotated(&kind, &sl, &sr, &n, &g);
        let one_d = kind.flux(&sl.split(&n).0, &sr.split(&n).0, &g);
        assert!(
            f.mass == one_d.mass && f.momentum.x == one_d.momentum,
            "{kind}"
        );
        let upwind = if one_d.mass.ge_zero() { &sl } else { &sr };
        assert!(f.momentum.y == one_d.mass * &upwind.velocity.y, "{kind}");
    }
}

/// The in-place forms give the bits of the allocating one, for every flux, with one scratch
/// and one output reused across calls (so stale values would show): without the
/// celerities, and with c = √(g h) of each state computed once beforehand.
fn in_place_is_the_same<T: Real>(l: (f64, f64, f64), r: (f64, f64, f64), angle: f64) {
    let (sl, sr) = (planar::<T>(l.0, l.1, l.2), planar::<T>(r.0, r.1, r.2));
    let (n, g) = (normal::<T>(angle), g::<T>());
    let celerity = |s: &PlanarState<T>| (g.clone() * &s.h).sqrt();
    let (cl, cr) = (celerity(&sl), celerity(&sr));
    let mut scratch = RotatedScratch::new();
    let mut out = PlanarFlux::zero();
    for kind in FluxKind::ALL {
        for ((a, ca), (b, cb)) in [((&sl, &cl), (&sr, &cr)), ((&sr, &cr), (&sl, &cl))] {
            let f = flux_rotated(&kind, a, b, &n, &g);
            flux_rotated_into(&kind, (a, b), &n, &g, &mut scratch, &mut out);
            assert!(out == f, "{kind}: {out:?} vs {f:?}");
            out = PlanarFlux::zero();
            flux_rotated_into_with_celerities(
                &kind,
                (a, b),
                (ca, cb),
                &n,
                &g,
                &mut scratch,
                &mut out,
            );
            assert!(out == f, "{kind}, celerities given: {out:?} vs {f:?}");
        }
    }
}

trait NormSquared<T> {
    fn norm_squared_real(&self) -> T;
}
impl<T: Real> NormSquared<T> for Vector2<T> {
    fn norm_squared_real(&self) -> T {
        self.x.square() + self.y.square()
    }
}

fn depth() -> impl Strategy<Value = f64> {
    prop_oneof![1e-3f64..10.0, 1e-8f64..1e-3]
}

fn state() -> impl Strategy<Value = (f64, f64, f64)> {
    (depth(), -6.0f64..6.0, -6.0f64..6.0)
}

macro_rules! rotated_flux_tests {
    ($($module:ident: $t:ty,)*) => {$(
        mod $module {
            use super::*;
            type T = $t;
            fn run(body: impl Fn() -> Result<(), TestCaseError>) -> Result<(), TestCaseError> {
                #[cfg(feature = "mpfr")]
                return wbsph_real::with_precision(113, body).unwrap();
                #[cfg(not(feature = "mpfr"))]
                body()
            }
            const TURN: core::ops::Range<f64> = 0.0..std::f64::consts::TAU;
            #[test]
            fn consistent() {
                runner(128).run(&(state(), TURN), |(s, a)| run(|| { consistency::<T>(s, a); Ok(()) })).unwrap();
            }
            #[test]
            fn quarter_turn_is_exact() {
                runner(128).run(&(state(), state(), TURN), |(l, r, a)| {
                    run(|| { quarter_turn_invariance::<T>(l, r, a); Ok(()) })
                }).unwrap();
            }
            #[test]
            fn antisymmetric() {
                runner(128).run(&(state(), state(), TURN), |(l, r, a)| {
                    run(|| { antisymmetry::<T>(l, r, a); Ok(()) })
                }).unwrap();
            }
            #[test]
            fn in_place_form_is_bit_for_bit() {
                runner(128).run(&(state(), state(), TURN), |(l, r, a)| {
                    run(|| { in_place_is_the_same::<T>(l, r, a); Ok(()) })
                }).unwrap();
            }
            #[test]
            fn axis_normal_is_the_1d_flux() {
                runner(128).run(&(state(), state()), |(l, r)| run(|| { reduces_to_1d::<T>(l, r); Ok(()) })).unwrap();
            }
        }
    )*};
}

rotated_flux_tests! {
    for_f64: f64,
}

#[cfg(feature = "mpfr")]
rotated_flux_tests! {
    for_quad: wbsph_real::Quad,
    for_mp_dyn: wbsph_real::MpDyn,
}
