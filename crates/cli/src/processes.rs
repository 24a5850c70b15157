//! The processes a run is shared by: one without the feature `mpi` or outside `mpirun`;
//! with it, `MPI_COMM_WORLD`. Process 0 writes every output and prints; the others step
//! their parts and write nothing.

use std::sync::atomic::{AtomicUsize, Ordering};

static RANK: AtomicUsize = AtomicUsize::new(0);
static SIZE: AtomicUsize = AtomicUsize::new(1);

/// This process's number (0 alone).
pub fn rank() -> usize {
    RANK.load(Ordering::Relaxed)
}

/// The number of processes (1 alone).
pub fn size() -> usize {
    SIZE.load(Ordering::Relaxed)
}

/// Whether this process writes outputs and prints (process 0).
pub fn writes() -> bool {
    rank() == 0
}

/// MPI for the run's lifetime (finalized when dropped), if the tool has it.
#[cfg(feature = "mpi")]
pub struct Processes(#[allow(dead_code)] Option<mpi::environment::Universe>);
/// Nothing to keep without MPI.
#[cfg(not(feature = "mpi"))]
pub struct Processes;

/// Starts MPI (the run calls it from a worker thread, one at a time: `Serialized`).
pub fn start() -> Processes {
    #[cfg(feature = "mpi")]
    {
        use mpi::topology::Communicator as _;
        let universe = mpi::initialize_with_threading(mpi::Threading::Serialized)
            .map(|(universe, _level)| universe);
        if let Some(universe) = &universe {
            let world = universe.world();
            RANK.store(world.rank() as usize, Ordering::Relaxed);
            SIZE.store(world.size() as usize, Ordering::Relaxed);
        }
        Processes(universe)
    }
    #[cfg(not(feature = "mpi"))]
    Processes
}

/// Ends the processes after `message` on this one: alone, nothing; shared, an error every
/// process met at once (`agreed`: a run's failed step, an interruption) is printed by
/// process 0 and each process ends by itself; any other is printed by the process that met
/// it (named, unless it is process 0) and every process is stopped (`MPI_Abort`), since the
/// others may wait for this one in a collective.
pub fn fail(message: &str, agreed: bool) {
    if size() == 1 || (agreed && rank() == 0) {
        eprintln!("error: {message}");
        return;
    }
    if agreed {
        return;
    }
    if rank() == 0 {
        eprintln!("error: {message}");
    } else {
        eprintln!("error: process {} of {}: {message}", rank(), size());
    }
    #[cfg(feature = "mpi")]
    {
        use mpi::topology::Communicator as _;
        mpi::topology::SimpleCommunicator::world().abort(1);
    }
}

/// The communicator of a shared run (`None` alone).
#[cfg(feature = "mpi")]
pub fn communicator() -> Option<wbsph::swe::distributed::MpiComm> {
    (size() > 1)
        .then(|| wbsph::swe::distributed::MpiComm::new(mpi::topology::SimpleCommunicator::world()))
}
