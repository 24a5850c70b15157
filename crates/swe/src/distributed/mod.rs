//! One planar run on several processes, bit for bit the one-process run: a
//! [`Communicator`] (MPI with the feature `mpi`, or threads of one program), the split of the
//! cloud ([`bisect`], [`LinkGraph`]) and the [`PartedSimulation`] each process steps.
//!
//! Why the bits are the one-process run's: a particle's rates depend on the states of its
//! neighbours (and, for `sph-hr2`, of theirs) and on its pairs, which a part keeps with their
//! weights exactly; its gather adds its pairs' terms in an order set by their offsets alone;
//! Δt takes a maximum, exact in any order; and whatever sums over the particles (mass,
//! norms) reads the whole state gathered in the whole cloud's order.
//!
//! Each process builds the whole model (the corrected weights solve one system over the whole
//! cloud), so a process holds the whole cloud's geometry besides its part's: this spreads the
//! work of the steps, not yet the memory of the model.

mod comm;
mod encode;
#[cfg(feature = "mpi")]
mod mpi;
mod parted;
mod partition;

pub use comm::{Communicator, ThreadComm, ThreadWorld};
#[cfg(feature = "mpi")]
pub use mpi::MpiComm;
pub use parted::{halo_depth, HaloTraffic, PartError, PartedSimulation, MIN_PARTICLES_PER_PROCESS};
pub use partition::{bisect, LinkGraph};

#[cfg(test)]
mod tests;
