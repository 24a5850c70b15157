//! HR and HU keep the lake at rest to round-off and conserve mass (and momentum on a
//! periodic flat bottom), for every flux, in f64 and at 113 bits.

use crate::{HydrostaticReconstruction, HydrostaticReconstruction2, HydrostaticUpwind};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use wbsph_real::Real;
use wbsph_riemann::{FluxKind, HllDavis};
use wbsph_sph::{Line, Rates, SpatialOperator};
use wbsph_swe::{Boundary, ModelError, ModelSpec, ShallowWater};

/// A proptest runner with a fixed seed, so CI runs the same cases every time.
fn runner(cases: u32) -> TestRunner {
    let config = Config::with_cases(cases);
    let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
}

/// The model on uniform cells of [0, 1]; `ghosts` cells of ghosts per side (hr2 needs 2).
fn model<T: Real, O: SpatialOperator<T, Geometry = Line>>(
    bottom: &[f64],
    periodic: bool,
    ghosts: i64,
    make: impl FnOnce(wbsph_sph::Cloud<T>, T) -> Result<O, crate::FvError>,
) -> ShallowWater<T, O> {
    let b = if periodic {
        (Boundary::Periodic, Boundary::Periodic)
    } else {
        (Boundary::Wall, Boundary::Wall)
    };
    let spec = ModelSpec::uniform(T::zero(), T::one(), bottom.len()).with_boundaries(b.0, b.1);
    let z = bottom.iter().map(|v| T::from_f64_rounded(*v)).collect();
    spec.build_operator(z, &T::from_int(ghosts), |cloud, _, g| {
        make(cloud, g).map_err(|e| ModelError::Scheme(e.to_string()))
    })
    .unwrap()
}

/// Evaluates at real (h, q) after filling the ghosts; returns (dh, dq) of the real cells.
fn rates<T: Real, O: SpatialOperator<T, Geometry = Line>>(
    m: &ShallowWater<T, O>,
    h: &[T],
    q: &[T],
) -> (Vec<T>, Vec<T>, T) {
    let n = m.operator().cloud().len();
    let real = m.operator().cloud().real();
    let (mut hc, mut qc) = (vec![T::zero(); n], vec![T::zero(); n]);
    for (k, i) in real.clone().enumerate() {
        hc[i] = h[k].clone();
        qc[i] = q[k].clone();
    }
    m.fill_ghosts(&T::zero(), &mut hc, core::slice::from_mut(&mut qc));
    let mut ws = m.operator().workspace();
    m.operator().evaluate(&hc, [&qc], m.cloud_bottom(), &mut ws);
    (
        ws.dh()[real.clone()].to_vec(),
        ws.dq(0)[real].to_vec(),
        ws.max_speed().clone(),
    )
}

/// Lake at rest: |dh|, |dq| ≤ 16 ε (g H² + H λ)/Δx: every term is of that size and a
/// handful of them cancel.
fn lake_at_rest<T: Real, O: SpatialOperator<T, Geometry = Line>>(
    m: ShallowWater<T, O>,
    level: f64,
) {
    let level = T::from_f64_rounded(level);
    let h = m.lake_at_rest_depth(&level).unwrap();
    let q = vec![T::zero(); h.len()];
    let (dh, dq, speed) = rates(&m, &h, &q);
    let dx = m.volumes()[0].clone();
    let g = m.gravity().clone();
    let scale = (g * &level * &level + level.clone() * speed) / dx * T::epsilon() * T::from_int(16);
    for i in 0..h.len() {
        assert!(
            dh[i].abs() <= scale && dq[i].abs() <= scale,
            "{}: dh {} dq {} at {i}",
            m.operator().name(),
            dh[i],
            dq[i]
        );
    }
}

/// Mass always, momentum on a periodic flat bottom: Σ Δx (dh, dq) = 0 to round-off.
fn conservation<T: Real, O: SpatialOperator<T, Geometry = Line>>(
    m: ShallowWater<T, O>,
    h: &[f64],
    u: &[f64],
    periodic: bool,
) {
    let h: Vec<T> = h.iter().map(|v| T::from_f64_rounded(*v)).collect();
    let q: Vec<T> = h
        .iter()
        .zip(u)
        .map(|(h, u)| h.clone() * T::from_f64_rounded(*u))
        .collect();
    let (dh, dq, speed) = rates(&m, &h, &q);
    let dx = m.volumes()[0].clone();
    let sum = |v: &[T]| v.iter().fold(T::zero(), |s, x| s + x.clone() * &dx);
    let scale = T::from_int(h.len() as i64)
        * T::from_int(64)
        * T::epsilon()
        * (m.gravity().clone() * T::from_int(16) + speed * T::from_int(4));
    assert!(
        sum(&dh).abs() <= scale,
        "{}: mass {}",
        m.operator().name(),
        sum(&dh)
    );
    if periodic {
        assert!(
            sum(&dq).abs() <= scale,
            "{}: momentum {}",
            m.operator().name(),
            sum(&dq)
        );
    }
}

macro_rules! fv_tests {
    ($($module:ident: $t:ty, $cases:expr;)*) => {$(
        mod $module {
            use super::*;
            type T = $t;
            fn scoped(body: impl FnOnce()) {
                #[cfg(feature = "mpfr")]
                wbsph_real::with_precision(113, body).unwrap();
                #[cfg(not(feature = "mpfr"))]
                body();
            }
            #[test]
            fn lake_at_rest_is_kept() {
                let case = (prop::collection::vec(0.0f64..0.4, 8..40), 0.41f64..1.5, any::<bool>());
                runner($cases).run(&case, |(bottom, level, periodic)| {
                    scoped(|| for kind in FluxKind::ALL {
                        wbsph_riemann::with_flux!(kind, f => {
                            lake_at_rest(model::<T, _>(&bottom, periodic, 1, |c, g| HydrostaticReconstruction::new(c, f, g)), level);
                            lake_at_rest(model::<T, _>(&bottom, periodic, 1, |c, g| HydrostaticUpwind::new(c, f, g)), level);
                            lake_at_rest(model::<T, _>(&bottom, periodic, 2, |c, g| HydrostaticReconstruction2::new(c, f, g)), level);
                        });
                    });
                    Ok(())
                }).unwrap();
            }
            #[test]
            fn mass_and_periodic_flat_momentum_are_conserved() {
                let case = (8usize..40, prop::collection::vec(0.05f64..2.0, 40), prop::collection::vec(-2.0f64..2.0, 40), prop::collection::vec(0.0f64..0.4, 40), any::<bool>());
                runner($cases).run(&case, |(n, h, u, bottom, periodic)| {
                    let bottom: Vec<f64> = if periodic { vec![0.3; n] } else { bottom[..n].to_vec() };
                    scoped(|| for kind in FluxKind::ALL {
                        wbsph_riemann::with_flux!(kind, f => {
                            conservation(model::<T, _>(&bottom, periodic, 1, |c, g| HydrostaticReconstruction::new(c, f, g)), &h[..n], &u[..n], periodic);
                            conservation(model::<T, _>(&bottom, periodic, 1, |c, g| HydrostaticUpwind::new(c, f, g)), &h[..n], &u[..n], periodic);
                            conservation(model::<T, _>(&bottom, periodic, 2, |c, g| HydrostaticReconstruction2::new(c, f, g)), &h[..n], &u[..n], periodic);
                        });
                    });
                    Ok(())
                }).unwrap();
            }
        }
    )*};
}

fv_tests! {
    for_f64: f64, 32;
}

#[cfg(feature = "mpfr")]
fv_tests! {
    for_quad: wbsph_real::Quad, 4;
}

#[test]
fn a_cloud_without_ghosts_is_an_error() {
    let p = wbsph_sph::Particles::<f64>::uniform(&0.0, &1.0, 4).unwrap();
    let e =
        HydrostaticUpwind::new(wbsph_sph::Cloud::without_ghosts(&p), HllDavis, 9.81).unwrap_err();
    assert!(e.to_string().contains("ghost"), "{e}");
}

/// hr2's MUSCL stencil needs two ghost cells per side, and says so.
#[test]
fn hr2_with_one_ghost_cell_is_an_error() {
    let spec = ModelSpec::uniform(0.0, 1.0, 10);
    let e = spec
        .build_operator(vec![0.0; 10], &1.0, |cloud, _, g| {
            HydrostaticReconstruction2::new(cloud, HllDavis, g)
                .map_err(|e| ModelError::Scheme(e.to_string()))
        })
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("hr2 needs 2 ghost cells on each side") && e.contains("1 on the left"),
        "{e}"
    );
}
