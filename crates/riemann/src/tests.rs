//! Generic flux checks, one body per property, run in f64 and 113-bit MPFR (and f32 where
//! the property does not need many digits).

use crate::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use wbsph_real::Real;

/// A proptest runner with a fixed seed, so CI runs the same cases every time.
fn runner(cases: u32) -> TestRunner {
    let config = Config::with_cases(cases);
    let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
}

fn g<T: Real>() -> T {
    T::from_ratio(981, 100)
}

fn state<T: Real>(h: f64, u: f64) -> State<T> {
    State::from_depth_velocity(T::from_f64_rounded(h), T::from_f64_rounded(u))
}

fn fluxes() -> [FluxKind; 5] {
    FluxKind::ALL
}

/// Fluxes whose formula gives F(U) and the mirror image bit for bit.
fn is_exactly_symmetric(kind: FluxKind) -> bool {
    kind != FluxKind::Godunov
}

/// The paper's (10): f(U, U) = F(U). Bitwise for the central-form fluxes; for Godunov h_* is
/// an iterate, so a few ε of the flux's magnitude.
fn consistency<T: Real>(h: f64, u: f64) {
    let s = state::<T>(h, u);
    let g = g::<T>();
    let (mass, momentum) = physical_flux(&s, &g);
    for kind in fluxes() {
        let f = kind.flux(&s, &s, &g);
        if is_exactly_symmetric(kind) {
            assert!(f.mass == mass && f.momentum == momentum, "{kind}: {f:?}");
        } else {
            let scale = momentum.abs() + s.h.clone() * s.celerity(&g);
            let tol = scale * T::epsilon() * T::from_int(16);
            assert!((f.mass.clone() - &mass).abs() <= tol, "{kind}: {f:?}");
            assert!(
                (f.momentum.clone() - &momentum).abs() <= tol,
                "{kind}: {f:?}"
            );
        }
        let expected_speed = s.u.abs() + s.celerity(&g);
        let speed_tol = expected_speed.clone() * T::epsilon() * T::from_int(16);
        assert!((f.max_speed - expected_speed).abs() <= speed_tol, "{kind}");
    }
}

/// Mirror symmetry: f(M U_R, M U_L) = (−f_mass, f_momentum)(U_L, U_R).
fn mirror_symmetry<T: Real>(hl: f64, ul: f64, hr: f64, ur: f64) {
    let (l, r) = (state::<T>(hl, ul), state::<T>(hr, ur));
    let g = g::<T>();
    for kind in fluxes() {
        let f = kind.flux(&l, &r, &g);
        let m = kind.flux(&r.mirrored(), &l.mirrored(), &g);
        if is_exactly_symmetric(kind) {
            assert!(m.mass == -f.mass.clone(), "{kind}: {f:?} vs {m:?}");
            assert!(m.momentum == f.momentum, "{kind}: {f:?} vs {m:?}");
        } else {
            let scale = f.mass.abs() + f.momentum.abs() + T::one();
            let tol = scale * T::epsilon() * T::from_int(64);
            assert!((m.mass + &f.mass).abs() <= tol, "{kind}");
            assert!((m.momentum - &f.momentum).abs() <= tol, "{kind}");
        }
    }
}

/// One explicit step of a three-cell problem, CFL ½: HLL and Rusanov keep h ≥ 0, even next
/// to a nearly dry cell (Bouchut 2004, §2.1).
fn positivity<T: Real>(states: [(f64, f64); 3]) {
    let [a, b, c] = states.map(|(h, u)| state::<T>(h, u));
    let g = g::<T>();
    for kind in [FluxKind::Rusanov, FluxKind::Hll, FluxKind::HllEinfeldt] {
        let fl = kind.flux(&a, &b, &g);
        let fr = kind.flux(&b, &c, &g);
        let speed = fl.max_speed.clone().max(fr.max_speed.clone());
        if speed == T::zero() {
            continue;
        }
        let dt_over_dx = T::from_ratio(1, 2) / speed;
        let h_new = b.h.clone() - dt_over_dx * (fr.mass - fl.mass);
        let tol = b.h.clone() * T::epsilon() * T::from_int(8);
        assert!(h_new >= -tol, "{kind}: h = {h_new}");
    }
}

/// `flux_into` (in place, reused storage), also with the celerities or all of [`StateTerms`]
/// given, gives the bits of `flux`, for every flux, with
/// the storage reused across calls (a stale value must not leak into the next pair).
fn in_place_matches<T: Real>(states: [(f64, f64); 3]) {
    let states = states.map(|(h, u)| state::<T>(h, u));
    let g = g::<T>();
    let celerity: Vec<T> = states.iter().map(|s| s.celerity(&g)).collect();
    let terms: Vec<StateTerms<T>> = states
        .iter()
        .map(|s| {
            let mut terms = StateTerms::new();
            terms.compute(s, &g, &mut T::zero());
            terms
        })
        .collect();
    for kind in fluxes() {
        with_flux!(kind, f => {
            let mut scratch = FluxScratch::new();
            let mut out = Flux::zero();
            for (l, r) in [(0, 1), (1, 2), (2, 0), (1, 1)] {
                let value = f.flux(&states[l], &states[r], &g);
                f.flux_into(&states[l], &states[r], &g, &mut scratch, &mut out);
                assert_eq!(out, value, "{kind} {l} {r}");
                let c = (&celerity[l], &celerity[r]);
                f.flux_into_with_celerities(&states[l], &states[r], c, &g, &mut scratch, &mut out);
                assert_eq!(out, value, "{kind} {l} {r}, celerities given");
                let t = (&terms[l], &terms[r]);
                f.flux_into_with_terms(&states[l], &states[r], t, &g, &mut scratch, &mut out);
                assert_eq!(out, value, "{kind} {l} {r}, state terms given");
            }
        })
    }
}

fn depth() -> impl Strategy<Value = f64> {
    prop_oneof![1e-3f64..10.0, 1e-8f64..1e-3]
}

macro_rules! generic_flux_tests {
    ($($module:ident: $t:ty,)*) => {$(
        mod $module {
            use super::*;
            type T = $t;
            /// Runs a case inside a 113-bit scope, so that `MpDyn` has a precision.
            fn run(body: impl Fn() -> Result<(), TestCaseError>) -> Result<(), TestCaseError> {
                #[cfg(feature = "mpfr")]
                return wbsph_real::with_precision(113, body).unwrap();
                #[cfg(not(feature = "mpfr"))]
                body()
            }
            #[test]
            fn consistent() {
                runner(128)
                    .run(&(depth(), -8.0f64..8.0), |(h, u)| run(|| { consistency::<T>(h, u); Ok(()) }))
                    .unwrap();
            }
            #[test]
            fn mirror_symmetric() {
                runner(128)
                    .run(&(depth(), -8.0f64..8.0, depth(), -8.0f64..8.0), |(a, b, c, d)| {
                        run(|| { mirror_symmetry::<T>(a, b, c, d); Ok(()) })
                    })
                    .unwrap();
            }
            #[test]
            fn in_place_is_bitwise_the_same() {
                let s = (prop_oneof![Just(0.0f64), depth()], -8.0f64..8.0);
                runner(256)
                    .run(&[s.clone(), s.clone(), s], |states| {
                        run(|| { in_place_matches::<T>(states); Ok(()) })
                    })
                    .unwrap();
            }
            #[test]
            fn positive() {
                let s = (prop_oneof![Just(0.0f64), depth()], -6.0f64..6.0);
                runner(256)
                    .run(&[s.clone(), s.clone(), s], |states| {
                        run(|| { positivity::<T>(states); Ok(()) })
                    })
                    .unwrap();
            }
        }
    )*};
}

generic_flux_tests! {
    for_f64: f64,
}

#[cfg(feature = "mpfr")]
generic_flux_tests! {
    for_quad: wbsph_real::Quad,
    for_mp_dyn: wbsph_real::MpDyn,
}

/// Rows (x, h, u) of a SWASHES output file.
fn swashes_rows(text: &str) -> Vec<(f64, f64, f64)> {
    text.lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|t| t.parse().unwrap_or(f64::NAN))
                .collect();
            (v[0], v[1], v[2])
        })
        .collect()
}

/// Compares the exact solver with SWASHES (printed to 7 significant digits) for the dam break
/// on [0, 10], dam at x = 5, t = 6 s; cells whose centre lies within `skip` of a wave
/// are tested too: SWASHES samples the same self-similar solution at the centres.
fn dam_break_against_swashes<T: Real>(file: &str, hl: f64, hr: f64) {
    let g = g::<T>();
    let solution = solve_exact(&state::<T>(hl, 0.0), &state::<T>(hr, 0.0), &g);
    for (x, h_ref, u_ref) in swashes_rows(file) {
        let xi = T::from_f64_rounded((x - 5.0) / 6.0);
        let s = solution.sample(&xi);
        // SWASHES prints 7 digits but its own iteration for the star state stops early: its
        // h_* = 0.002539365 is 3.1e-6 (relative) above the root of its equation (mpmath, 40
        // digits: 0.00253935717228). Hence 5e-6 relative, not half a unit of the 7th digit.
        assert!(
            (s.h.as_f64() - h_ref).abs() <= 5e-6 * hl.max(h_ref),
            "x = {x}: h {} vs {h_ref}",
            s.h
        );
        if h_ref > 0.0 {
            assert!(
                (s.u.as_f64() - u_ref).abs() <= 5e-6 * u_ref.abs().max(1e-2),
                "x = {x}: u {} vs {u_ref}",
                s.u
            );
        }
    }
}

#[test]
fn exact_solver_matches_swashes_stoker() {
    let file = include_str!("../../../data/reference/swashes/stoker_wet_dam_break_400.txt");
    dam_break_against_swashes::<f64>(file, 0.005, 0.001);
    let solution = solve_exact(&state::<f64>(0.005, 0.0), &state(0.001, 0.0), &9.81);
    let (h, u) = solution.star().unwrap();
    // Independent reference: mpmath at 40 digits, findroot on f_L + f_R = 0 for this problem,
    // h_* = 0.0025393571722833351308628588351, u_* = 0.12727971839310221254552123091.
    assert!(
        (h - 0.002_539_357_172_283_335).abs() <= 4.0 * f64::EPSILON * h,
        "{h}"
    );
    assert!(
        (u - 0.127_279_718_393_102_2).abs() <= 16.0 * f64::EPSILON * u,
        "{u}"
    );
    assert_eq!(solution.waves(), (Wave::Rarefaction, Wave::Shock));
}

#[test]
fn exact_solver_matches_swashes_ritter() {
    let file = include_str!("../../../data/reference/swashes/ritter_dry_dam_break_400.txt");
    dam_break_against_swashes::<f64>(file, 0.005, 0.0);
}

#[cfg(feature = "mpfr")]
#[test]
fn exact_solver_matches_swashes_in_quad() {
    let file = include_str!("../../../data/reference/swashes/stoker_wet_dam_break_400.txt");
    dam_break_against_swashes::<wbsph_real::Quad>(file, 0.005, 0.001);
}

/// h_* is converged to the type's precision: the residual of f(h_*) = 0 is at the level of
/// ε times the sizes of its terms, at 53, 113 and 1000 bits, for shocks and rarefactions.
fn star_state_converges<T: Real>() {
    let g = g::<T>();
    for (hl, ul, hr, ur) in [
        (1.0, 0.0, 0.1, 0.0),
        (1.0, 2.5, 0.1, 0.0),
        (1.0, -5.0, 1.0, 5.0),
        (0.1, 3.0, 3.0, -1.0),
        (2.0, 0.0, 2.0, 0.0),
    ] {
        let (l, r) = (state::<T>(hl, ul), state::<T>(hr, ur));
        let solution = solve_exact(&l, &r, &g);
        let (h, u) = solution.star().unwrap();
        // Residual via the Rankine–Hugoniot / Riemann-invariant relations on both sides.
        let sum = |k: &State<T>| -> T {
            if *h <= k.h {
                ((g.clone() * h).sqrt() - k.celerity(&g)) * T::from_int(2)
            } else {
                (h.clone() - &k.h)
                    * (g.clone() * (h.clone() + &k.h) / (h.clone() * &k.h * T::from_int(2))).sqrt()
            }
        };
        let residual = sum(&l) + sum(&r) + (r.u.clone() - &l.u);
        let scale = l.celerity(&g) + r.celerity(&g) + l.u.abs() + r.u.abs();
        assert!(
            residual.abs() <= scale.clone() * T::epsilon() * T::from_int(16),
            "{hl},{ul},{hr},{ur}: {residual}"
        );
        assert!(
            solution.iterations < 40,
            "{} iterations",
            solution.iterations
        );
        // The mass flux is continuous across a shock moving at speed S: S [h] = [h u].
        let (_, right_wave) = solution.waves();
        if right_wave == Wave::Shock {
            let (_, s) = solution.extreme_speeds();
            let jump = s.clone() * (h.clone() - &r.h) - (h.clone() * u - r.h.clone() * &r.u);
            assert!(
                jump.abs() <= scale * h * T::epsilon() * T::from_int(64),
                "RH: {jump}"
            );
        }
    }
}

#[test]
fn star_state_converges_f64() {
    star_state_converges::<f64>();
}

#[cfg(feature = "mpfr")]
#[test]
fn star_state_converges_at_high_precision() {
    star_state_converges::<wbsph_real::Quad>();
    star_state_converges::<wbsph_real::Mp<1000>>();
    // And the 113-bit star state agrees with f64's to f64 round-off.
    let g = wbsph_real::Quad::from_ratio(981, 100);
    let q = solve_exact(&state(1.0, 2.5), &state(0.1, 0.0), &g);
    let f = solve_exact(&state(1.0, 2.5), &state(0.1, 0.0), &9.81);
    assert!((q.star().unwrap().0.as_f64() - f.star().unwrap().0).abs() <= 1e-14);
    // Stoker's problem against mpmath's 40-digit root (see exact_solver_matches_swashes_stoker).
    use wbsph_real::Quad;
    let s = solve_exact(
        &State::from_depth_velocity(Quad::parse_decimal("0.005").unwrap(), Quad::from_int(0)),
        &State::from_depth_velocity(Quad::parse_decimal("0.001").unwrap(), Quad::from_int(0)),
        &g,
    );
    let reference = Quad::parse_decimal("0.002539357172283335130862858835130082655601").unwrap();
    let err = (s.star().unwrap().0.clone() - &reference).abs() / &reference;
    assert!(
        err <= Quad::epsilon() * Quad::from_int(8),
        "relative error {err}"
    );
}

#[test]
fn vacuum_and_dry_sides() {
    let g = 9.81;
    // Strong expansion: a dry region opens between two fans.
    let s = solve_exact(&state(1.0, -10.0), &state(1.0, 10.0), &g);
    assert!(s.star().is_none());
    assert_eq!(s.sample(&0.0).h, 0.0);
    assert!(flux_godunov(&state(1.0, -10.0), &state(1.0, 10.0), &g).mass == 0.0);
    // Dry right side: the front runs at u_L + 2 c_L.
    let s = solve_exact(&state(1.0, 0.0), &state(0.0, 0.0), &g);
    let (_, front) = s.extreme_speeds();
    assert!((front - 2.0 * 9.81f64.sqrt()).abs() < 1e-14);
    // Critical point of the fan sits at ξ = 0 with c = 2c_L/3.
    let mid = s.sample(&0.0);
    assert!((mid.h - 4.0 / 9.0).abs() < 1e-14);
    for kind in FluxKind::ALL {
        let f = kind.flux(&state(0.0, 0.0), &state(0.0, 0.0), &g);
        assert!(f.mass == 0.0 && f.momentum == 0.0, "{kind}");
    }
}

/// Roe's flux without the entropy fix, written out here as the reference to improve on.
fn roe_unfixed_mass(l: &State<f64>, r: &State<f64>, g: f64) -> f64 {
    let (sl, sr) = (l.h.sqrt(), r.h.sqrt());
    let u = (sl * l.u + sr * r.u) / (sl + sr);
    let c = (g * (l.h + r.h) / 2.0).sqrt();
    let (dh, dq) = (r.h - l.h, r.q - l.q);
    let a1 = ((u + c) * dh - dq) / (2.0 * c);
    let a2 = (dq - (u - c) * dh) / (2.0 * c);
    0.5 * (l.q + r.q) - 0.5 * ((u - c).abs() * a1 + (u + c).abs() * a2)
}

/// A transonic rarefaction whose Roe speed û − ĉ is zero: plain Roe returns F(U_L), a
/// stationary expansion shock that never opens. The Harten–Hyman fix moves the flux off
/// F(U_L), in the direction of the exact (Godunov) flux. Elsewhere the fix stays out.
#[test]
fn roe_entropy_fix_acts_on_transonic_rarefactions_only() {
    let g = 9.81f64;
    for (hl, ul, hr) in [(1.0, 1.5, 0.5), (1.0, 2.0, 0.2), (2.0, 2.5, 0.3)] {
        // u_R such that the Roe average speed û equals ĉ.
        let c_roe = (g * (hl + hr) / 2.0).sqrt();
        let ur = (c_roe * (hl.sqrt() + hr.sqrt()) - hl.sqrt() * ul) / hr.sqrt();
        let (l, r) = (state::<f64>(hl, ul), state(hr, ur));
        assert!(l.u - l.celerity(&g) < 0.0 && r.u - r.celerity(&g) > 0.0);
        let plain = roe_unfixed_mass(&l, &r, g);
        assert!(
            (plain - l.q).abs() <= 1e-12,
            "plain Roe is the expansion shock"
        );
        let exact = flux_godunov(&l, &r, &g).mass;
        let fixed = flux_roe(&l, &r, &g).mass;
        assert!(
            (fixed - l.q) * (exact - l.q) > 0.0,
            "{fixed} {plain} {exact}"
        );
        assert!((fixed - l.q).abs() > 0.1 * (exact - l.q).abs());
    }
    // Subsonic expansion and a shock: no sonic point, the fix stays out.
    for (hl, ul, hr, ur) in [
        (1.0, 1.0, 0.5, 1.0),
        (0.5, 0.0, 1.0, 0.0),
        (1.0, 0.0, 0.1, 0.0),
    ] {
        let (l, r) = (state::<f64>(hl, ul), state(hr, ur));
        assert_eq!(flux_roe(&l, &r, &g).mass, roe_unfixed_mass(&l, &r, g));
    }
}

#[test]
fn flux_names_parse() {
    for kind in FluxKind::ALL {
        assert_eq!(kind.to_string().parse::<FluxKind>().unwrap(), kind);
    }
    assert!("hllc"
        .parse::<FluxKind>()
        .unwrap_err()
        .to_string()
        .contains("hllc"));
}

/// `FluxKind` is the flux it names in every form, the in-place ones too: the same bits as
/// the zero-sized flux type's `flux`, `flux_into`, `flux_into_with_celerities` and
/// `flux_into_with_terms` (the `wbsph` tool runs MPFR on `FluxKind`, f64 on the types).
fn kind_forwards_every_form<T: Real>() {
    let g = g::<T>();
    let pairs = [
        ((1.0, 0.3), (0.4, -0.2)),
        ((2.0, 0.0), (2.0, 0.0)),
        ((0.0, 0.0), (0.7, 0.5)),
    ];
    for ((hl, ul), (hr, ur)) in pairs {
        let (l, r) = (state::<T>(hl, ul), state::<T>(hr, ur));
        let (mut tl, mut tr, mut tmp) = (StateTerms::new(), StateTerms::new(), T::zero());
        tl.compute(&l, &g, &mut tmp);
        tr.compute(&r, &g, &mut tmp);
        for kind in FluxKind::ALL {
            let mut scratch = FluxScratch::new();
            let fresh = || kind.flux(&l, &r, &g);
            let (mut a, mut b, mut c) = (fresh(), fresh(), fresh());
            kind.flux_into(&l, &r, &g, &mut scratch, &mut a);
            let celerities = (&tl.celerity, &tr.celerity);
            kind.flux_into_with_celerities(&l, &r, celerities, &g, &mut scratch, &mut b);
            kind.flux_into_with_terms(&l, &r, (&tl, &tr), &g, &mut scratch, &mut c);
            let direct = with_flux!(kind, f => {
                // The type the macro picks is the one the kind names (or both sides of
                // this test would agree on a wrong flux).
                let named = match kind {
                    FluxKind::Rusanov => "rusanov",
                    FluxKind::Hll => "hll",
                    FluxKind::HllEinfeldt => "hll-einfeldt",
                    FluxKind::Roe => "roe",
                    FluxKind::Godunov => "godunov",
                };
                assert_eq!(f.name(), named);
                let mut out = [fresh(), fresh(), fresh()];
                f.flux_into(&l, &r, &g, &mut scratch, &mut out[0]);
                f.flux_into_with_celerities(&l, &r, celerities, &g, &mut scratch, &mut out[1]);
                f.flux_into_with_terms(&l, &r, (&tl, &tr), &g, &mut scratch, &mut out[2]);
                (f.flux(&l, &r, &g), out)
            });
            assert_eq!(fresh(), direct.0, "{kind}: flux");
            assert_eq!([a, b, c], direct.1, "{kind}: in-place forms");
        }
    }
}

#[test]
fn kind_forwards_every_form_f64() {
    kind_forwards_every_form::<f64>();
}

#[cfg(feature = "mpfr")]
#[test]
fn kind_forwards_every_form_in_quad() {
    kind_forwards_every_form::<wbsph_real::Quad>();
}
