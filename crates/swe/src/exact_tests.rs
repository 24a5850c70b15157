//! The exact solutions against hand-checkable facts (Froude 1 at the crest, a conserved
//! Bernoulli head, the jump conditions) and against SWASHES (Delestre et al. 2013).

use crate::exact::{bernoulli_depths, critical_depth, momentum_flux, Regime};
use crate::{ExactCase, PaperCase};
use wbsph_real::Real;

fn head<T: Real>(h: &T, q: &T, g: &T) -> T {
    q.square() / (g.clone() * h * h * T::from_int(2)) + h
}

fn steady<T: Real>(case: PaperCase) -> crate::exact::BumpFlow<T> {
    match case.exact::<T>(&T::from_ratio(981, 100)) {
        ExactCase::Steady(flow) => flow,
        _ => unreachable!(),
    }
}

/// Both Bernoulli roots reproduce the head to a few ε, straddle h_c, and are sub/supercritical.
fn roots_are_accurate<T: Real>() {
    let g = T::from_ratio(981, 100);
    for (a, q) in [(2.2f64, 4.42f64), (1.0, 1.53), (0.34, 0.18), (5.0, 0.1)] {
        let (a, q) = (T::from_f64_rounded(a), T::from_f64_rounded(q));
        let (sub, sup) = bernoulli_depths(&a, &q, &g).unwrap();
        for h in [&sub, &sup] {
            let err = (head(h, &q, &g) - &a).abs();
            assert!(
                err <= a.clone() * T::epsilon() * T::from_int(8),
                "head error {err}"
            );
        }
        let h_c = critical_depth(&q, &g);
        assert!(sub > h_c && h_c > sup);
        let froude = |h: &T| q.clone() / h / (g.clone() * h).sqrt();
        assert!(froude(&sub) < T::one() && froude(&sup) > T::one());
    }
    assert!(
        bernoulli_depths(&T::from_ratio(1, 10), &T::from_int(1), &g).is_none(),
        "head below critical"
    );
}

/// G1: critical (Froude 1) at the crest, subcritical before, supercritical after, and one
/// Bernoulli head everywhere.
fn g1_facts<T: Real>() {
    let g = T::from_ratio(981, 100);
    let flow = steady::<T>(PaperCase::G1);
    let Regime::Transcritical { energy } = flow.regime.clone() else {
        panic!()
    };
    let q = flow.discharge.clone();
    let h_crest = flow.depth(&T::from_int(10));
    let froude = q.clone() / &h_crest / (g.clone() * &h_crest).sqrt();
    assert!(
        (froude - T::one()).abs() <= T::epsilon().sqrt() * T::from_int(4),
        "Froude at the crest"
    );
    let topo = PaperCase::G1.topography::<T>();
    for i in 0..=100 {
        let x = T::from_ratio(i, 4);
        let h = flow.depth(&x);
        let err = (head(&h, &q, &g) + topo.elevation(&x) - &energy).abs();
        assert!(
            err <= T::epsilon().sqrt() * T::from_int(4),
            "head at x = {x}: {err}"
        );
        let fr = q.clone() / &h / (g.clone() * &h).sqrt();
        if i < 39 {
            assert!(fr < T::one());
        }
        if i > 41 {
            assert!(fr > T::one());
        }
    }
}

/// G2: the jump conserves q²/h + g h²/2 (Rankine–Hugoniot), lies at x ≈ 11.666
/// (shared/paper/NOTES.md), and the outflow depth is 0.33.
fn g2_facts<T: Real>() {
    let g = T::from_ratio(981, 100);
    let flow = steady::<T>(PaperCase::G2);
    let q = flow.discharge.clone();
    let jump = flow.jump().unwrap().clone();
    assert!((jump.as_f64() - 11.666).abs() < 1e-3, "jump at {jump}");
    let before = flow.depth(&(jump.clone() - T::epsilon() * T::from_int(64)));
    let after = flow.depth(&jump);
    assert!(
        after > before.clone() * T::from_int(2),
        "a jump: {before} → {after}"
    );
    let mismatch = (momentum_flux(&before, &q, &g) - momentum_flux(&after, &q, &g)).abs();
    assert!(
        mismatch <= T::epsilon().sqrt() * T::from_int(16),
        "RH mismatch {mismatch}"
    );
    let out = flow.depth(&T::from_int(25));
    assert!((out - T::from_ratio(33, 100)).abs() <= T::epsilon() * T::from_int(8));
}

/// G3: subcritical everywhere, outflow depth 2, one head.
fn g3_facts<T: Real>() {
    let g = T::from_ratio(981, 100);
    let flow = steady::<T>(PaperCase::G3);
    let q = flow.discharge.clone();
    assert!((flow.depth(&T::from_int(25)) - T::from_int(2)).abs() <= T::epsilon() * T::from_int(8));
    let Regime::Subcritical { energy } = flow.regime.clone() else {
        panic!()
    };
    let topo = PaperCase::G3.topography::<T>();
    for i in 0..=50 {
        let x = T::from_ratio(i, 2);
        let h = flow.depth(&x);
        assert!(
            (head(&h, &q, &g) + topo.elevation(&x) - &energy).abs()
                <= T::epsilon() * T::from_int(16)
        );
    }
}

#[test]
fn exact_solutions_f64() {
    roots_are_accurate::<f64>();
    g1_facts::<f64>();
    g2_facts::<f64>();
    g3_facts::<f64>();
}

#[cfg(feature = "mpfr")]
#[test]
fn exact_solutions_quad() {
    roots_are_accurate::<wbsph_real::Quad>();
    g1_facts::<wbsph_real::Quad>();
    g2_facts::<wbsph_real::Quad>();
    g3_facts::<wbsph_real::Quad>();
}

/// SWASHES's bump solutions at its 200 cell centres, printed to 7 significant digits: half
/// a unit of the 7th digit is up to 5e-7 relative; measured worst 4.1e-7 (G2), so 1e-6. The
/// G2 cell holding the jump is skipped (its centre may fall on the other side of a jump that
/// SWASHES locates only to its own tolerance).
#[test]
fn bump_flows_match_swashes() {
    for (case, file) in [
        (
            PaperCase::G1,
            include_str!("../../../data/reference/swashes/bump_transcritical_200.txt"),
        ),
        (
            PaperCase::G2,
            include_str!("../../../data/reference/swashes/bump_transcritical_shock_200.txt"),
        ),
        (
            PaperCase::G3,
            include_str!("../../../data/reference/swashes/bump_subcritical_200.txt"),
        ),
    ] {
        let flow = steady::<f64>(case);
        let mut worst = 0.0f64;
        for line in file
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        {
            let v: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            let (x, h_ref) = (v[0], v[1]);
            if let Some(jump) = flow.jump() {
                if (x - jump).abs() < 0.125 {
                    continue;
                }
            }
            let rel = (flow.depth(&x) - h_ref).abs() / h_ref;
            worst = worst.max(rel);
        }
        println!("{case}: worst relative depth difference to SWASHES {worst:e}");
        assert!(worst <= 1e-6, "{case}: {worst:e}");
    }
}

/// Rows (x, h, u) of a SWASHES file (`NaN` fields read as NaN).
fn swashes_rows(file: &str) -> Vec<(f64, f64, f64)> {
    (file.lines())
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = (l.split_whitespace())
                .map(|t| t.parse().unwrap_or(f64::NAN))
                .collect();
            (v[0], v[1], v[2])
        })
        .collect()
}

/// Thacker's planar oscillation and the emerged-bump lake against SWASHES (`swashes 1 4 1 1
/// 200` at t = 10.0303 s, printed to 6 digits, and `swashes 1 1 1 5 200`), generic in the type.
/// SWASHES prints 10.0303 for 5 periods (10.030333...), so the comparison is at 5 periods
/// of this implementation: the printed depths are 6 significant digits (≤ 5e-6 absolute
/// for h ≤ 0.5), hence 5e-6. The velocities SWASHES prints (|u| ≤ 6e-8) are sin(10π)
/// rounding: ours must be as small (≤ 1e-6).
fn wet_dry_exact_solutions_match_swashes<T: Real>() {
    let g = T::from_ratio(981, 100);
    let thacker = crate::exact::ThackerPlanar::swashes(&g);
    let t = thacker.period() * T::from_int(5);
    let file = include_str!("../../../data/reference/swashes/thacker_planar_200.txt");
    for (x, h_ref, u_ref) in swashes_rows(file) {
        let x = T::from_f64_rounded(x);
        let (h, q) = thacker.at(&x, &t);
        assert!(
            (h.as_f64() - h_ref).abs() <= 5e-6,
            "x = {x}: h {h} vs {h_ref}"
        );
        if h_ref > 0.0 {
            let u = q.as_f64() / h.as_f64();
            assert!((u - u_ref).abs() <= 1e-6, "x = {x}: u {u} vs {u_ref}");
        }
    }
    let (left, right) = thacker.shorelines(&t);
    assert!((left.as_f64() - 0.5).abs() < 1e-12 && (right.as_f64() - 2.5).abs() < 1e-12);

    let lake = crate::PaperCase::LakeEmerged;
    let exact = lake.exact::<T>(&g);
    let bump = lake.topography::<T>();
    let file = include_str!("../../../data/reference/swashes/lake_emerged_bump_200.txt");
    for (x, h_ref, u_ref) in swashes_rows(file) {
        let x = T::from_f64_rounded(x);
        let z = bump.elevation(&x);
        let (h, q) = exact.at(&x, &z, &T::zero());
        assert!(
            (h.as_f64() - h_ref).abs() <= 5e-7,
            "x = {x}: h {h} vs {h_ref}"
        );
        assert!(q == T::zero() && u_ref == 0.0);
    }
}

#[test]
fn wet_dry_exact_solutions_match_swashes_f64() {
    wet_dry_exact_solutions_match_swashes::<f64>();
}

#[cfg(feature = "mpfr")]
#[test]
fn wet_dry_exact_solutions_match_swashes_quad() {
    wet_dry_exact_solutions_match_swashes::<wbsph_real::Quad>();
}

/// Thacker's solution solves the equations: mass and momentum residuals of the formula by
/// central differences in x and t (step 1e-4, truncation ~1e-8) inside the wet region.
#[test]
fn thacker_solves_the_shallow_water_equations() {
    let g = 9.81f64;
    let th = crate::exact::ThackerPlanar::swashes(&g);
    let bowl = th.topography();
    let d = 1e-4;
    for k in 0..40 {
        let t = 0.05 * k as f64 + 0.013;
        let (xl, xr) = th.shorelines(&t);
        for j in 1..20 {
            let x = xl + (xr - xl) * j as f64 / 20.0;
            let (h, q) = th.at(&x, &t);
            let dh_dt = (th.at(&x, &(t + d)).0 - th.at(&x, &(t - d)).0) / (2.0 * d);
            let dq_dt = (th.at(&x, &(t + d)).1 - th.at(&x, &(t - d)).1) / (2.0 * d);
            let flux = |x: f64| {
                let (h, q) = th.at(&x, &t);
                (q, q * q / h + g * h * h / 2.0)
            };
            let (fp, fm) = (flux(x + d), flux(x - d));
            let dz = (bowl.elevation(&(x + d)) - bowl.elevation(&(x - d))) / (2.0 * d);
            let mass = dh_dt + (fp.0 - fm.0) / (2.0 * d);
            let momentum = dq_dt + (fp.1 - fm.1) / (2.0 * d) + g * h * dz;
            assert!(
                mass.abs() < 1e-6 && momentum.abs() < 1e-5,
                "t {t} x {x}: {mass:e} {momentum:e} (q {q})"
            );
        }
    }
}

/// Thacker's wet extent at τ is where the depth is τ, and at τ = 0 it is the shorelines.
#[test]
fn thacker_wet_extent_is_where_the_depth_is_the_tolerance() {
    let g = 9.81f64;
    let th = crate::exact::ThackerPlanar::swashes(&g);
    for k in 0..20 {
        let t = 0.1 * k as f64 + 0.03;
        assert_eq!(th.wet_extent(&t, &0.0), Some(th.shorelines(&t)));
        for tolerance in [1e-6, 1e-3, 1e-2, 0.3] {
            let (a, b) = th.wet_extent(&t, &tolerance).unwrap();
            for x in [a, b] {
                let (h, _) = th.at(&x, &t);
                assert!(
                    (h - tolerance).abs() <= 1e-14,
                    "t {t}, τ {tolerance}: h = {h}"
                );
            }
        }
    }
    assert_eq!(
        th.wet_extent(&0.0, &0.5),
        None,
        "τ = h₀: no water that deep"
    );
    assert_eq!(th.wet_extent(&0.0, &-1e-3), None);
}
