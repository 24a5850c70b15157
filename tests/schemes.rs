//! The particle schemes against the finite-volume ones where they coincide: on uniform
//! particles with ℓ = Δx the cubic spline reaches the nearest neighbours only, with
//! a_{i,i±1} = 2 Δx² |W'(Δx)| = 1 = ω_i/Δx, and sph-hu is then the hydrostatic-upwind
//! finite-volume scheme. They round differently (a is 1 only up to an ulp), so they agree to
//! round-off: 2 ε times the size of the largest term, g H²/2 / Δx (measured 0.34 ε; the
//! paper’s scheme differs from HU by up to 1e12 ε there).

mod support;

use support::rates;
use wbsph::fv::HydrostaticUpwind;
use wbsph::prelude::*;
use wbsph::sph::SphHu;
use wbsph::swe::PaperCase;

#[test]
fn sph_hu_is_the_finite_volume_hu_scheme_on_uniform_particles() {
    for case in [PaperCase::LakeAtRest, PaperCase::G1, PaperCase::G3] {
        let spec = case.spec::<f64>(100);
        let bottom = spec.bottom_at_particles(&case.topography()).unwrap();
        let x = spec.particles().unwrap().positions().to_vec();
        // A moving state: a bump on the free surface and a varying discharge.
        let h: Vec<f64> = x
            .iter()
            .zip(&bottom)
            .map(|(x, z)| 2.0 + 0.2 * (-(x - 7.0) * (x - 7.0)).exp() - z)
            .collect();
        let q: Vec<f64> = x.iter().map(|x| 1.0 + 0.3 * (0.4 * x).sin()).collect();
        let sph = spec
            .build_pairwise(bottom.clone(), &CubicSpline, |c, p, g| {
                Ok(PairOperator::with_pairs(c, p, SphHu::new(HllDavis), g)?)
            })
            .unwrap();
        let fv = spec
            .build_operator(bottom, &1.0, |c, _, g| {
                HydrostaticUpwind::new(c, HllDavis, g)
                    .map_err(|e| wbsph::swe::ModelError::Scheme(e.to_string()))
            })
            .unwrap();
        let (dh_s, dq_s) = rates(&sph, &h, &q);
        let (dh_f, dq_f) = rates(&fv, &h, &q);
        let dx = 25.0 / 100.0;
        let scale = 9.81 * 2.2 * 2.2 / 2.0 / dx;
        let worst = (0..h.len())
            .map(|i| (dh_s[i] - dh_f[i]).abs().max((dq_s[i] - dq_f[i]).abs()))
            .fold(0.0, f64::max);
        eprintln!(
            "{case}: max difference {:.2} ε × g H²/(2Δx)",
            worst / f64::EPSILON / scale
        );
        for i in 0..h.len() {
            assert!(
                (dh_s[i] - dh_f[i]).abs() <= 2.0 * f64::EPSILON * scale,
                "{case} dh[{i}]"
            );
            assert!(
                (dq_s[i] - dq_f[i]).abs() <= 2.0 * f64::EPSILON * scale,
                "{case} dq[{i}]: {} {}",
                dq_s[i],
                dq_f[i]
            );
        }
    }
}
