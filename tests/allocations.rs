//! The 113-bit time loop allocates nothing: every MPFR value it needs (fluxes, pair terms,
//! sums, the step's temporaries) is made once and reused, arithmetic is in place.
//!
//! Counted: Rust's global allocator (a counting wrapper) and GMP/MPFR's own allocations
//! (their memory functions, wrapped to count and forward to the previous ones). One test in
//! this binary, so nothing else allocates MPFR values while it counts. Rust allocations are
//! counted on the threads that opt in (the test's own and its pool's workers): the test
//! harness's main thread allocates lazily on its first wait for the test (a channel's
//! waiting context), which on a loaded machine can fall inside a counted window.
#![cfg(feature = "mpfr")]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::c_void;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;
use wbsph::prelude::*;
use wbsph::sph::SpatialOperator;

static RUST_ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static GMP_ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Whether this thread's Rust allocations are counted (const-initialized without a
    /// destructor: reading it allocates nothing).
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

/// Counts this thread's Rust allocations from now on.
fn count_this_thread() {
    COUNTED.with(|c| c.set(true));
}

fn count_rust_allocation() {
    if COUNTED.try_with(Cell::get).unwrap_or(false) {
        RUST_ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

struct Counting;

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_rust_allocation();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_rust_allocation();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

type Alloc = extern "C" fn(usize) -> *mut c_void;
type Realloc = unsafe extern "C" fn(*mut c_void, usize, usize) -> *mut c_void;
type Free = unsafe extern "C" fn(*mut c_void, usize);

/// GMP's memory functions before ours.
static PREVIOUS: OnceLock<(Alloc, Realloc, Free)> = OnceLock::new();

extern "C" fn counting_alloc(size: usize) -> *mut c_void {
    GMP_ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    (PREVIOUS.get().expect("installed").0)(size)
}

unsafe extern "C" fn counting_realloc(ptr: *mut c_void, old: usize, new: usize) -> *mut c_void {
    GMP_ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    unsafe { (PREVIOUS.get().expect("installed").1)(ptr, old, new) }
}

unsafe extern "C" fn counting_free(ptr: *mut c_void, size: usize) {
    unsafe { (PREVIOUS.get().expect("installed").2)(ptr, size) }
}

fn install_gmp_counter() {
    use gmp_mpfr_sys::gmp;
    let (mut a, mut r, mut f) = (None, None, None);
    unsafe { gmp::get_memory_functions(&mut a, &mut r, &mut f) };
    PREVIOUS
        .set((a.unwrap(), r.unwrap(), f.unwrap()))
        .unwrap_or_else(|_| panic!("installed twice"));
    unsafe {
        gmp::set_memory_functions(
            Some(counting_alloc),
            Some(counting_realloc),
            Some(counting_free),
        )
    };
}

/// Allocations (Rust, GMP/MPFR) of `steps` steps after `warm_up` steps.
fn count<O: SpatialOperator<Quad>>(mut sim: Simulation<Quad, O>, steps: usize) -> (usize, usize) {
    let end = Quad::from_int(600);
    for _ in 0..3 {
        sim.step(&end).unwrap();
    }
    let (rust, gmp) = (
        RUST_ALLOCATIONS.load(Ordering::SeqCst),
        GMP_ALLOCATIONS.load(Ordering::SeqCst),
    );
    for _ in 0..steps {
        sim.advance(&end).unwrap();
    }
    (
        RUST_ALLOCATIONS.load(Ordering::SeqCst) - rust,
        GMP_ALLOCATIONS.load(Ordering::SeqCst) - gmp,
    )
}

fn figure1<F: NumericalFlux>(
    flux: F,
    integrator: Integrator,
) -> Simulation<Quad, HybridSph<Quad, F>> {
    let spec = ModelSpec::uniform(Quad::zero(), Quad::from_int(25), 200);
    let model = spec
        .build(&Topography::paper_sine_exponential(), &CubicSpline, flux)
        .unwrap();
    let h = model.lake_at_rest_depth(&Quad::from_ratio(1, 2)).unwrap();
    Simulation::new(model, h, None, Quad::from_ratio(1, 2), integrator).unwrap()
}

#[test]
fn the_113_bit_time_loop_allocates_nothing() {
    install_gmp_counter();
    count_this_thread();
    // The counters see allocations at all (else a zero below would prove nothing).
    let before = GMP_ALLOCATIONS.load(Ordering::SeqCst);
    let probe = Quad::from_ratio(1, 3) * Quad::from_int(3);
    assert!(GMP_ALLOCATIONS.load(Ordering::SeqCst) > before, "{probe}");
    let before = RUST_ALLOCATIONS.load(Ordering::SeqCst);
    let boxed = std::hint::black_box(Box::new(7u64));
    assert!(RUST_ALLOCATIONS.load(Ordering::SeqCst) > before, "{boxed}");
    for (name, counts) in [
        (
            "hll, euler",
            count(figure1(HllDavis, Integrator::Euler), 200),
        ),
        (
            "rusanov, ssp-rk3",
            count(figure1(Rusanov, Integrator::SspRk3), 100),
        ),
    ] {
        assert_eq!(
            counts,
            (0, 0),
            "{name}: (Rust, GMP) allocations in the time loop"
        );
    }
    // On 2 threads with 40 000 particles the evaluation and the update are parallel (tasks
    // of blocks, update chunks): still nothing allocated, on any thread.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .start_handler(|_| count_this_thread())
        .build()
        .unwrap();
    let counts = pool.install(|| count(figure1_parallel(40_000), 3));
    assert_eq!(counts, (0, 0), "2 threads: (Rust, GMP) allocations");
    // A flux without an in-place form still works, allocating.
    let (_, gmp) = count(figure1(Roe, Integrator::Euler), 10);
    assert!(gmp > 0);
}

/// Figure 1's lake at rest with `n` particles, evaluated in parallel from the first pair.
fn figure1_parallel(n: usize) -> Simulation<Quad, HybridSph<Quad, HllDavis>> {
    let spec = ModelSpec::uniform(Quad::zero(), Quad::from_int(25), n);
    let bottom = spec
        .bottom_at_particles(&Topography::paper_sine_exponential())
        .unwrap();
    let support = CubicSpline.support::<Quad>();
    let model = spec
        .build_operator(bottom, &support, |cloud, ell, g| {
            Ok(
                HybridSph::new(cloud, &CubicSpline, ell, Sph::new(HllDavis), g)
                    .unwrap()
                    .parallel_above(0),
            )
        })
        .unwrap();
    let h = model.lake_at_rest_depth(&Quad::from_ratio(1, 2)).unwrap();
    Simulation::new(model, h, None, Quad::from_ratio(1, 2), Integrator::Euler).unwrap()
}
