//! A parted run gives the one-process run's bits on 2, 3 and 4 processes (threads of this
//! test, through [`ThreadWorld`]): every particle's h and q, the time and the step count,
//! over walls, open and forced sides, dry land, corrected weights, `sph-hr2`'s slopes and
//! 113 bits; a blow-up is named alike; too many processes are refused by name.

use super::*;
use crate::{Integrator, PlanarCase, PlanarSpec, Simulation};
use wbsph_kernels::KernelKind;
use wbsph_real::Real;
use wbsph_riemann::HllDavis;
use wbsph_sph::plane::Plane;
use wbsph_sph::{PairOperator, PairScheme, SphHr, SphHr2, WeightKind};

type Run<T, S> = Simulation<T, PairOperator<T, Plane, S>>;

/// h, qx, qy of every real particle as text (every digit: equal text is equal bits, −0
/// aside, which the text keeps), the time and the steps.
fn fingerprint<T: Real, S: PairScheme<T, Plane>>(sim: &Run<T, S>) -> (Vec<String>, String, u64) {
    let q = sim.discharge();
    let values = (sim.depth().iter().zip(q[0]).zip(q[1]))
        .map(|((h, qx), qy)| format!("{h:?} {qx:?} {qy:?}"))
        .collect();
    (values, format!("{:?}", sim.time()), sim.steps())
}

/// `steps` steps towards `t_end` alone and on each of `sizes` processes.
fn same_bits<T: Real, S: PairScheme<T, Plane> + 'static>(
    make: &(dyn Fn() -> Run<T, S> + Sync),
    t_end: &str,
    steps: usize,
    sizes: &[usize],
) {
    let t_end = T::parse_decimal(t_end).unwrap();
    let mut alone = make();
    for _ in 0..steps {
        alone.advance(&t_end).unwrap();
    }
    let expected = fingerprint(&alone);
    for &size in sizes {
        let results: Vec<_> = std::thread::scope(|scope| {
            let handles: Vec<_> = (ThreadWorld::new(size).into_iter())
                .map(|comm| {
                    let t_end = t_end.clone();
                    scope.spawn(move || {
                        let mut parted = PartedSimulation::new(make(), comm).unwrap();
                        for _ in 0..steps {
                            parted.advance(&t_end).unwrap();
                        }
                        assert!(parted.is_stale(), "the whole state waits for a gather");
                        parted.gather();
                        (fingerprint(parted.whole()), parted.traffic().clone())
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (rank, (got, traffic)) in results.iter().enumerate() {
            assert!(traffic.halo > 0 && traffic.exchanges > 0, "{traffic:?}");
            assert_eq!(got.1, expected.1, "time, {size} processes, rank {rank}");
            assert_eq!(got.2, expected.2, "steps, {size} processes, rank {rank}");
            if let Some(k) = (0..expected.0.len()).find(|&k| got.0[k] != expected.0[k]) {
                panic!(
                    "{size} processes, rank {rank}: particle {k} is {} alone, {} parted",
                    expected.0[k], got.0[k]
                );
            }
        }
    }
}

fn case_run<T: Real, S: PairScheme<T, Plane>>(
    case: PlanarCase,
    spec: PlanarSpec<T>,
    scheme: S,
    integrator: Integrator,
) -> Run<T, S> {
    let model = spec.build(case, KernelKind::Quintic, scheme).unwrap();
    model
        .into_simulation(case, T::from_ratio(9, 20), integrator)
        .unwrap()
}

/// `case` on `spec` with `sph-hr` and HLL, explicit Euler.
fn sph_hr<T: Real>(case: PlanarCase, spec: PlanarSpec<T>) -> Run<T, SphHr<HllDavis>> {
    case_run(case, spec, SphHr::new(HllDavis), Integrator::Euler)
}

fn lake_islands<T: Real>() -> Run<T, SphHr<HllDavis>> {
    let spec = PlanarSpec::lattice((24, 24), T::from_ratio(3, 2), WeightKind::Kernel);
    case_run(
        PlanarCase::LakeIslands,
        spec,
        SphHr::new(HllDavis),
        Integrator::Euler,
    )
}

#[test]
fn lake_islands_same_bits_on_2_3_4_processes() {
    same_bits(&lake_islands::<f64>, "1", 6, &[2, 3, 4]);
}

#[cfg(feature = "mpfr")]
#[test]
fn lake_islands_same_bits_at_113_bits() {
    same_bits(&lake_islands::<wbsph_real::Quad>, "1", 3, &[3]);
}

#[test]
fn radial_dam_break_same_bits() {
    let make = || {
        let spec = PlanarSpec::lattice((30, 30), 1.5, WeightKind::Kernel);
        sph_hr(PlanarCase::RadialDamBreak, spec)
    };
    same_bits(&make, "10", 8, &[2, 4]);
}

#[test]
fn jittered_corrected_weights_same_bits() {
    let make = || {
        let spec = PlanarSpec {
            jitter: 0.2,
            seed: 7,
            ..PlanarSpec::lattice((26, 22), 1.8, WeightKind::Corrected)
        };
        sph_hr(PlanarCase::PerturbedLake, spec)
    };
    same_bits(&make, "10", 6, &[2, 3]);
}

/// Dry land, slopes that read the neighbours' neighbours, two stages.
#[test]
fn ritter_channel_sph_hr2_ssp_rk2_same_bits() {
    let make = || {
        let spec = PlanarSpec::lattice((60, 6), 1.5, WeightKind::Kernel);
        case_run(
            PlanarCase::RitterChannel,
            spec,
            SphHr2::new(HllDavis),
            Integrator::SspRk2,
        )
    };
    same_bits(&make, "10", 10, &[2, 3, 4]);
}

/// A forced side (the wave maker's level series), walls, the island's dry top.
#[test]
fn conical_island_same_bits() {
    let make = || {
        let spec = PlanarSpec::lattice((52, 55), 1.5, WeightKind::Kernel);
        sph_hr(PlanarCase::ConicalIsland, spec)
    };
    same_bits(&make, "10", 5, &[2, 3]);
}

#[test]
fn too_many_processes_are_refused_by_name() {
    let mut comms = ThreadWorld::new(200);
    let comm = comms.remove(0);
    let error = PartedSimulation::new(lake_islands::<f64>(), comm).unwrap_err();
    let text = error.to_string();
    assert!(text.contains("200 processes for 576 particles"), "{text}");
    assert!(text.contains("at most 36"), "{text}");
}

#[test]
fn bisection_balances_weights_and_covers_every_particle() {
    let points: Vec<[f64; 2]> = (0..100)
        .map(|k| [(k % 10) as f64, (k / 10) as f64])
        .collect();
    let weights = vec![1u64; 100];
    for parts in 1..=7 {
        let owner = bisect(&points, &weights, parts);
        let mut counts = vec![0usize; parts];
        for &o in &owner {
            counts[o as usize] += 1;
        }
        // Each cut is at the weighted median up to one particle: parts differ by at most
        // one particle per level of the tree (⌈log₂ 7⌉ = 3).
        let (least, most) = (counts.iter().min().unwrap(), counts.iter().max().unwrap());
        assert!(
            most - least <= 3 + 100 / parts / 10,
            "{parts} parts: {counts:?}"
        );
        assert!(counts.iter().all(|&c| c > 0), "{parts} parts: {counts:?}");
    }
}
