//! How the processes of a parted run talk: a [`Communicator`] moves bytes, point to point
//! and to all; [`ThreadWorld`] is one inside a process (threads and channels), for tests and
//! for the library's users without MPI; `MpiComm` (feature `mpi`) is MPI.

use std::sync::mpsc::{channel, Receiver, Sender};

/// The processes of one run, seen from one of them. Every process makes the same calls in the
/// same order (the run's steps are the same on all), so that messages need no tags besides
/// their kind.
pub trait Communicator: Send {
    /// This process's number, 0 ≤ rank < size.
    fn rank(&self) -> usize;
    /// The number of processes.
    fn size(&self) -> usize;
    /// Sends each `(to, bytes)` and receives one message from each process of `from`, returned
    /// in `from`'s order. The sends do not wait for the receives (non-blocking).
    fn exchange(&mut self, sends: &[(usize, Vec<u8>)], from: &[usize]) -> Vec<Vec<u8>>;
    /// Every process's `mine`, in rank order.
    fn all_gather(&mut self, mine: &[u8]) -> Vec<Vec<u8>>;
}

/// One process of a [`ThreadWorld`].
#[derive(Debug)]
pub struct ThreadComm {
    rank: usize,
    to: Vec<Sender<Message>>,
    inbox: Receiver<Message>,
    /// Messages received before they were asked for.
    early: Vec<Message>,
}

#[derive(Debug)]
struct Message {
    from: usize,
    gather: bool,
    bytes: Vec<u8>,
}

/// Processes as threads of one program: [`ThreadWorld::new`]`(n)` gives the `n`
/// communicators, one per thread to move into.
#[derive(Debug)]
pub struct ThreadWorld;

impl ThreadWorld {
    /// `size` connected communicators, rank k at index k.
    #[allow(clippy::new_ret_no_self)]
    pub fn new(size: usize) -> Vec<ThreadComm> {
        let (senders, receivers): (Vec<_>, Vec<_>) = (0..size).map(|_| channel()).unzip();
        (receivers.into_iter().enumerate())
            .map(|(rank, inbox)| ThreadComm {
                rank,
                to: senders.clone(),
                inbox,
                early: Vec::new(),
            })
            .collect()
    }
}

impl ThreadComm {
    fn receive(&mut self, from: usize, gather: bool) -> Vec<u8> {
        if let Some(k) = (self.early.iter()).position(|m| m.from == from && m.gather == gather) {
            return self.early.remove(k).bytes;
        }
        loop {
            let message = self
                .inbox
                .recv()
                .expect("a process of the thread world ended");
            if message.from == from && message.gather == gather {
                return message.bytes;
            }
            self.early.push(message);
        }
    }

    fn send(&self, to: usize, gather: bool, bytes: Vec<u8>) {
        let message = Message {
            from: self.rank,
            gather,
            bytes,
        };
        // A process that has ended cannot read it: nothing to do.
        let _ = self.to[to].send(message);
    }
}

impl Communicator for ThreadComm {
    fn rank(&self) -> usize {
        self.rank
    }
    fn size(&self) -> usize {
        self.to.len()
    }
    fn exchange(&mut self, sends: &[(usize, Vec<u8>)], from: &[usize]) -> Vec<Vec<u8>> {
        for (to, bytes) in sends {
            self.send(*to, false, bytes.clone());
        }
        from.iter().map(|&f| self.receive(f, false)).collect()
    }
    fn all_gather(&mut self, mine: &[u8]) -> Vec<Vec<u8>> {
        for to in (0..self.size()).filter(|&to| to != self.rank) {
            self.send(to, true, mine.to_vec());
        }
        (0..self.size())
            .map(|from| {
                if from == self.rank {
                    mine.to_vec()
                } else {
                    self.receive(from, true)
                }
            })
            .collect()
    }
}
