//! [`Communicator`] over MPI (rsmpi): halo messages by non-blocking sends and probed
//! receives, the gathers by `MPI_Allgather` of the sizes then `MPI_Allgatherv`.

use super::Communicator;
use mpi::point_to_point::{Destination, Source};
use mpi::topology::{Communicator as _, SimpleCommunicator};
use mpi::traits::*;

/// The halo messages' tag.
const HALO_TAG: i32 = 38;

/// The processes of `MPI_COMM_WORLD` (or any communicator), seen from one of them.
pub struct MpiComm {
    world: SimpleCommunicator,
}

impl MpiComm {
    /// Over `world` (e.g. `universe.world()`).
    pub fn new(world: SimpleCommunicator) -> Self {
        Self { world }
    }

    /// Stops every process of the run with `code` (`MPI_Abort`): for an error one process
    /// meets alone, which the others would wait for forever.
    pub fn abort(&self, code: i32) -> ! {
        self.world.abort(code)
    }
}

// SAFETY: a communicator's handle may move to another thread; the run makes its MPI calls
// from one thread at a time (initialize MPI with at least `Threading::Serialized` when that
// thread is not the one that initialized it).
unsafe impl Send for MpiComm {}

impl Communicator for MpiComm {
    fn rank(&self) -> usize {
        self.world.rank() as usize
    }

    fn size(&self) -> usize {
        self.world.size() as usize
    }

    fn exchange(&mut self, sends: &[(usize, Vec<u8>)], from: &[usize]) -> Vec<Vec<u8>> {
        let world = &self.world;
        mpi::request::scope(|scope| {
            let requests: Vec<_> = (sends.iter())
                .map(|(to, bytes)| {
                    (world.process_at_rank(*to as i32)).immediate_send_with_tag(
                        scope,
                        &bytes[..],
                        HALO_TAG,
                    )
                })
                .collect();
            let received = (from.iter())
                .map(|&f| {
                    let (bytes, _status) =
                        (world.process_at_rank(f as i32)).receive_vec_with_tag::<u8>(HALO_TAG);
                    bytes
                })
                .collect();
            for request in requests {
                request.wait();
            }
            received
        })
    }

    fn all_gather(&mut self, mine: &[u8]) -> Vec<Vec<u8>> {
        let size = self.size();
        let mut counts = vec![0i32; size];
        let count = i32::try_from(mine.len()).expect("a gathered message fits 2³¹ bytes");
        self.world.all_gather_into(&count, &mut counts[..]);
        let displacements: Vec<i32> = (counts.iter())
            .scan(0i32, |at, &c| {
                let start = *at;
                *at += c;
                Some(start)
            })
            .collect();
        let total: usize = counts.iter().map(|&c| c as usize).sum();
        let mut all = vec![0u8; total];
        {
            let mut partition =
                mpi::datatype::PartitionMut::new(&mut all[..], &counts[..], &displacements[..]);
            self.world.all_gather_varcount_into(mine, &mut partition);
        }
        (counts.iter().zip(&displacements))
            .map(|(&c, &d)| all[d as usize..(d + c) as usize].to_vec())
            .collect()
    }
}
