//! A planar simulation shared by several processes, bit for bit the one-process run.
//!
//! Each process steps the part of the model made of the particles it owns and their halo
//! ([`ShallowWater::part`]). After every stage's update it sends the new states of its own
//! particles that other processes' halos hold and receives its halo's; the step's Δt takes the
//! largest wave speed over all processes (a maximum is exact in any order); a failed step is
//! agreed on by all, naming the particle of the least index, as the one-process run does.
//! When the run is read ([`gather`](PartedSimulation::gather): by a gauge, a snapshot, the
//! end) every process gathers the whole state in the whole cloud's order, so that whatever
//! reads the run (diagnostics, gauges, maxima, outputs) reads the one-process run's values,
//! summed in its order.

use super::comm::Communicator;
use super::encode::{put, put_text, put_u64, Reader};
use super::partition::{bisect, LinkGraph};
use crate::{ModelError, Simulation, SimulationError};
use wbsph_real::Real;
use wbsph_sph::plane::Plane;
use wbsph_sph::{PairOperator, PairScheme};

/// A planar operator of the scheme `S`.
type PlaneOp<T, S> = PairOperator<T, Plane, S>;

/// The fewest real particles a process may own.
pub const MIN_PARTICLES_PER_PROCESS: usize = 16;

/// Why a run could not be shared.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PartError {
    /// Too many processes for the cloud.
    #[error("processes: {processes} processes for {particles} particles; each process needs at least {MIN_PARTICLES_PER_PROCESS} (use at most {most} processes)")]
    TooManyProcesses {
        /// Processes asked for.
        processes: usize,
        /// Real particles.
        particles: usize,
        /// The most processes the cloud feeds.
        most: usize,
    },
    /// The part's model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// What a process sends and receives per evaluation, and over the run.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct HaloTraffic {
    /// Real particles this process owns.
    pub owned: usize,
    /// Halo particles it receives every stage.
    pub halo: usize,
    /// Particle states it sends every stage (to all its neighbours).
    pub sent_per_stage: usize,
    /// Messages it sends every stage.
    pub messages_per_stage: usize,
    /// Bytes its halo exchanges have sent so far.
    pub bytes_sent: u64,
    /// Halo exchanges so far (one per stage).
    pub exchanges: u64,
}

/// The communication of a part: its plans, its traffic, its communicator.
struct Link<C> {
    comm: C,
    /// Per destination, the part's indices of the particles sent.
    sends: Vec<(usize, Vec<usize>)>,
    /// Per source, the part's indices of the halo particles received, and the sources.
    receives: Vec<Vec<usize>>,
    sources: Vec<usize>,
    /// The whole cloud's index of each of the part's real particles.
    whole_index: Vec<usize>,
    /// The part's indices of its own particles.
    own: Vec<usize>,
    /// The owner of every real particle.
    owner: Vec<u32>,
    traffic: HaloTraffic,
}

/// A planar [`Simulation`] shared by the processes of a [`Communicator`] (see the module
/// documentation): [`whole`](Self::whole) reads the whole state after every step.
pub struct PartedSimulation<T: Real, S: PairScheme<T, Plane>, C: Communicator> {
    whole: Simulation<T, PlaneOp<T, S>>,
    part: Simulation<T, PlaneOp<T, S>>,
    link: Link<C>,
    /// A step was taken since the last gather.
    stale: bool,
}

impl<T: Real, S: PairScheme<T, Plane>, C: Communicator> core::fmt::Debug
    for PartedSimulation<T, S, C>
{
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("PartedSimulation")
            .field("rank", &self.link.comm.rank())
            .field("size", &self.link.comm.size())
            .field("traffic", &self.link.traffic)
            .finish()
    }
}

/// Links of the [`LinkGraph`] a process's halo spans: its particles' pairs (1), their
/// ghosts' sources and anchors (2), and as much again for a scheme that reads its
/// neighbours' neighbours (slopes).
pub fn halo_depth(halo: usize) -> usize {
    2 * halo + 2
}

impl<T: Real, S: PairScheme<T, Plane>, C: Communicator> PartedSimulation<T, S, C> {
    /// Shares `whole` (a simulation every process built alike, at its start or resumed) by
    /// the processes of `comm`: the cloud is split by recursive coordinate bisection weighted
    /// by pairs, and this process steps its part.
    pub fn new(whole: Simulation<T, PlaneOp<T, S>>, mut comm: C) -> Result<Self, PartError> {
        let (rank, size) = (comm.rank(), comm.size());
        let model = whole.model();
        let operator = model.operator();
        let cloud = operator.cloud();
        let n = cloud.real_len();
        if n < MIN_PARTICLES_PER_PROCESS * size {
            return Err(PartError::TooManyProcesses {
                processes: size,
                particles: n,
                most: (n / MIN_PARTICLES_PER_PROCESS).max(1),
            });
        }
        let mut weights = vec![1u64; n];
        for p in operator.pairs() {
            weights[p.left] += 1;
            if cloud.is_real(p.right) {
                weights[p.right] += 1;
            }
        }
        let points: Vec<[f64; 2]> = (cloud.positions()[..n].iter())
            .map(|p| [p.x.as_f64(), p.y.as_f64()])
            .collect();
        let owner = bisect(&points, &weights, size);
        let owned: Vec<bool> = owner.iter().map(|&o| o as usize == rank).collect();
        let own_whole: Vec<usize> = (0..n).filter(|&i| owned[i]).collect();
        let ghosts: Vec<_> = model.ghost_dependencies().collect();
        let graph = LinkGraph::new(cloud, operator.pairs(), &ghosts);
        let keep = graph.within(&own_whole, halo_depth(S::HALO));
        let (part_model, indices) = model.part(&keep, &owned)?;
        let local = indices.inverse(cloud.len());
        // The halo, by owner, in the whole cloud's order; each owner is told what to send.
        let mut wanted: Vec<Vec<usize>> = vec![Vec::new(); size];
        for &i in &keep {
            if !owned[i] {
                wanted[owner[i] as usize].push(i);
            }
        }
        let mut request = Vec::new();
        for list in &wanted {
            put_u64(&mut request, list.len() as u64);
            for &i in list {
                put_u64(&mut request, i as u64);
            }
        }
        let requests = comm.all_gather(&request);
        let mut sends = Vec::new();
        for (from, bytes) in requests.iter().enumerate() {
            let mut reader = Reader::new(bytes);
            for to in 0..size {
                let count = reader.u64() as usize;
                let list: Vec<usize> = (0..count).map(|_| reader.u64() as usize).collect();
                if to == rank && from != rank && !list.is_empty() {
                    let part_indices: Vec<usize> = list
                        .iter()
                        .map(|&i| local[i].expect("a requested particle is owned here"))
                        .collect();
                    sends.push((from, part_indices));
                }
            }
        }
        let (sources, receives): (Vec<usize>, Vec<Vec<usize>>) = (wanted.iter().enumerate())
            .filter(|(from, list)| *from != rank && !list.is_empty())
            .map(|(from, list)| {
                let part_indices = list.iter().map(|&i| local[i].expect("kept")).collect();
                (from, part_indices)
            })
            .unzip();
        let whole_index = indices.cloud[..indices.real].to_vec();
        let own: Vec<usize> = (0..indices.real)
            .filter(|&k| owned[whole_index[k]])
            .collect();
        let pick = |values: &[T]| -> Vec<T> { keep.iter().map(|&i| values[i].clone()).collect() };
        let q = whole.discharge();
        let mut part = Simulation::resume(
            part_model,
            pick(whole.depth()),
            [pick(q[0]), pick(q[1])],
            pick(whole.initial_free_surface()),
            whole.time().clone(),
            whole.steps(),
            whole.cfl().clone(),
            whole.integrator(),
        )?;
        part.core.checked = Some((0..indices.real).map(|k| owned[whole_index[k]]).collect());
        let traffic = HaloTraffic {
            owned: own.len(),
            halo: receives.iter().map(Vec::len).sum(),
            sent_per_stage: sends.iter().map(|(_, l)| l.len()).sum(),
            messages_per_stage: sends.len(),
            bytes_sent: 0,
            exchanges: 0,
        };
        Ok(Self {
            whole,
            part,
            stale: false,
            link: Link {
                comm,
                sends,
                receives,
                sources,
                whole_index,
                own,
                owner,
                traffic,
            },
        })
    }

    /// The whole simulation: the model, and the whole state after the last step.
    pub fn whole(&self) -> &Simulation<T, PlaneOp<T, S>> {
        &self.whole
    }

    /// max |dh/dt| and max |dq/dt| of the whole state ([`Simulation::residual`]): every
    /// process evaluates the whole operator.
    pub fn whole_residual(&mut self) -> (T, T) {
        self.whole.residual()
    }

    /// This process's part.
    pub fn part(&self) -> &Simulation<T, PlaneOp<T, S>> {
        &self.part
    }

    /// The owner of every real particle.
    pub fn owners(&self) -> &[u32] {
        &self.link.owner
    }

    /// This process's halo traffic.
    pub fn traffic(&self) -> &HaloTraffic {
        &self.link.traffic
    }

    /// Whether any process says `stop` (every process calls it at once).
    pub fn any(&mut self, stop: bool) -> bool {
        let all = self.link.comm.all_gather(&[u8::from(stop)]);
        all.iter().any(|b| b.first() == Some(&1))
    }

    /// Every process's halo traffic, in rank order (every process calls it at once).
    pub fn all_traffic(&mut self) -> Vec<HaloTraffic> {
        let t = &self.link.traffic;
        let mut mine = Vec::new();
        for v in [t.owned, t.halo, t.sent_per_stage, t.messages_per_stage] {
            put_u64(&mut mine, v as u64);
        }
        put_u64(&mut mine, t.bytes_sent);
        put_u64(&mut mine, t.exchanges);
        (self.link.comm.all_gather(&mine).iter())
            .map(|bytes| {
                let mut r = Reader::new(bytes);
                HaloTraffic {
                    owned: r.u64() as usize,
                    halo: r.u64() as usize,
                    sent_per_stage: r.u64() as usize,
                    messages_per_stage: r.u64() as usize,
                    bytes_sent: r.u64(),
                    exchanges: r.u64(),
                }
            })
            .collect()
    }

    /// This process's number and the number of processes.
    pub fn rank_and_size(&self) -> (usize, usize) {
        (self.link.comm.rank(), self.link.comm.size())
    }

    /// The communicator (for the caller's own reductions).
    pub fn communicator(&mut self) -> &mut C {
        &mut self.link.comm
    }

    /// One step on every process (see [`Simulation::advance`]). The whole simulation's
    /// time, step count and Δt follow at once; its state at the next [`gather`](Self::gather).
    pub fn advance(&mut self, t_end: &T) -> Result<(), SimulationError> {
        let stepped = self.part.advance_with(t_end, &mut self.link);
        let (whole, part) = (&mut self.whole.core, &self.part.core);
        whole.time.clone_from(&part.time);
        whole.steps = part.steps;
        whole.last_dt.clone_from(&part.last_dt);
        self.stale = true;
        stepped
    }

    /// Whether the whole state is behind the parts' (a step since the last gather).
    pub fn is_stale(&self) -> bool {
        self.stale
    }

    /// Every process's own states into the whole simulation's, in the whole cloud's order
    /// (every process calls it at once; nothing to do if no step was taken since the last).
    pub fn gather(&mut self) {
        if !self.stale {
            return;
        }
        self.stale = false;
        let mut mine = Vec::new();
        let (h, q) = (&self.part.core.h, &self.part.core.q);
        for &k in &self.link.own {
            put(&mut mine, &h[k]);
            put(&mut mine, &q[0][k]);
            put(&mut mine, &q[1][k]);
        }
        let all = self.link.comm.all_gather(&mine);
        let mut readers: Vec<Reader<'_>> = all.iter().map(|b| Reader::new(b)).collect();
        let core = &mut self.whole.core;
        for (i, &owner) in self.link.owner.iter().enumerate() {
            let reader = &mut readers[owner as usize];
            reader.value_into(&mut core.h[i]);
            reader.value_into(&mut core.q[0][i]);
            reader.value_into(&mut core.q[1][i]);
        }
    }
}

impl<C: Communicator> Link<C> {
    /// The largest of every process's `value`.
    fn largest<T: Real>(&mut self, value: &T) -> T {
        let mut mine = Vec::new();
        put(&mut mine, value);
        let all = self.comm.all_gather(&mine);
        (all.iter()).fold(value.clone(), |m, bytes| {
            let v: T = Reader::new(bytes).value();
            if v > m {
                v
            } else {
                m
            }
        })
    }
}

impl<T: Real, C: Communicator> crate::simulation::StepHooks<T> for Link<C> {
    fn fastest(&mut self, speed: &T) -> Option<T> {
        Some(self.largest(speed))
    }

    fn deepest(&mut self, deepest: T) -> T {
        self.largest(&deepest)
    }

    fn stage_done(&mut self, h: &mut [T], q: &mut [Vec<T>]) {
        let sends: Vec<(usize, Vec<u8>)> = (self.sends.iter())
            .map(|(to, list)| {
                let mut bytes = Vec::new();
                for &k in list {
                    put(&mut bytes, &h[k]);
                    put(&mut bytes, &q[0][k]);
                    put(&mut bytes, &q[1][k]);
                }
                (*to, bytes)
            })
            .collect();
        self.traffic.bytes_sent += sends.iter().map(|(_, b)| b.len() as u64).sum::<u64>();
        self.traffic.exchanges += 1;
        let received = self.comm.exchange(&sends, &self.sources);
        for (bytes, list) in received.iter().zip(&self.receives) {
            let mut reader = Reader::new(bytes);
            for &k in list {
                reader.value_into(&mut h[k]);
                reader.value_into(&mut q[0][k]);
                reader.value_into(&mut q[1][k]);
            }
        }
    }

    fn settle(&mut self, outcome: Result<(), SimulationError>) -> Result<(), SimulationError> {
        // Each process's failure (a blow-up of one of its own particles), named by the whole
        // cloud's index; all agree on the least index's, as one process would have named it.
        let mut mine = Vec::new();
        match &outcome {
            Err(SimulationError::Blowup {
                step,
                time,
                index,
                x,
                h,
                q,
                reason,
            }) => {
                put_u64(&mut mine, self.whole_index[*index] as u64);
                put_u64(&mut mine, *step);
                for text in [time, x, h, q, &(*reason).to_owned()] {
                    put_text(&mut mine, text);
                }
            }
            Err(other) => {
                // Not a particle's failure: every process meets it alike.
                put_u64(&mut mine, u64::MAX - 1);
                put_text(&mut mine, &other.to_string());
            }
            Ok(()) => put_u64(&mut mine, u64::MAX),
        }
        let all = self.comm.all_gather(&mine);
        let mut first: Option<(u64, Reader<'_>)> = None;
        for bytes in &all {
            let mut reader = Reader::new(bytes);
            let index = reader.u64();
            if index != u64::MAX && first.as_ref().is_none_or(|(least, _)| index < *least) {
                first = Some((index, reader));
            }
        }
        match first {
            None => Ok(()),
            Some((index, _)) if index == u64::MAX - 1 => outcome,
            Some((index, mut reader)) => {
                let step = reader.u64();
                let time = reader.text();
                let x = reader.text();
                let h = reader.text();
                let q = reader.text();
                let reason = reader.text();
                Err(SimulationError::Blowup {
                    step,
                    time,
                    index: index as usize,
                    x,
                    h,
                    q,
                    reason: blowup_reason(&reason),
                })
            }
        }
    }
}

/// The static text of a blow-up's reason, back from its copy.
fn blowup_reason(text: &str) -> &'static str {
    [
        "not finite",
        "negative depth",
        "free surface H = h + z not positive",
    ]
    .into_iter()
    .find(|r| *r == text)
    .unwrap_or("failed on another process")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::distributed::ThreadWorld;
    use crate::simulation::StepHooks;

    fn link(
        comm: crate::distributed::ThreadComm,
        whole_index: Vec<usize>,
    ) -> Link<crate::distributed::ThreadComm> {
        Link {
            comm,
            sends: Vec::new(),
            receives: Vec::new(),
            sources: Vec::new(),
            whole_index,
            own: Vec::new(),
            owner: Vec::new(),
            traffic: HaloTraffic::default(),
        }
    }

    fn blowup(index: usize, h: &str) -> SimulationError {
        SimulationError::Blowup {
            step: 7,
            time: "0.5".to_owned(),
            index,
            x: format!("(x of {index})"),
            h: h.to_owned(),
            q: "(0, 0)".to_owned(),
            reason: "negative depth",
        }
    }

    /// Every process returns the failure of the least whole-cloud index, whoever met it; a
    /// step that failed nowhere succeeds everywhere.
    #[test]
    fn a_failed_step_is_agreed_on_by_least_index() {
        let outcomes: Vec<Result<(), SimulationError>> =
            vec![Ok(()), Err(blowup(2, "-1")), Err(blowup(0, "-2"))];
        let indices = [vec![0, 1, 2], vec![30, 35, 40], vec![17, 18]];
        let results: Vec<_> = std::thread::scope(|scope| {
            let handles: Vec<_> = (ThreadWorld::new(3).into_iter())
                .zip(outcomes.into_iter().zip(indices))
                .map(|(comm, (outcome, whole))| {
                    scope.spawn(move || {
                        let mut link = link(comm, whole);
                        let failed = StepHooks::<f64>::settle(&mut link, outcome);
                        let fine = StepHooks::<f64>::settle(&mut link, Ok(()));
                        (failed, fine)
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        // Process 2's failure (its part's particle 0, the whole cloud's 17) under the whole
        // cloud's index.
        let expected = SimulationError::Blowup {
            step: 7,
            time: "0.5".to_owned(),
            index: 17,
            x: "(x of 0)".to_owned(),
            h: "-2".to_owned(),
            q: "(0, 0)".to_owned(),
            reason: "negative depth",
        };
        for (failed, fine) in results {
            assert_eq!(failed, Err(expected.clone()));
            assert_eq!(fine, Ok(()));
        }
    }
}
