//! grainbond across MPI ranks: [`Mpi`], the [`Transport`](grainbond_domain::Transport) of a
//! [`Decomposed`](grainbond_domain::Decomposed) world over rsmpi, and the scenes the
//! `grainbond-mpi` command steps in pieces ([`distributed_scene`]).
//!
//! ```no_run
//! use grainbond_domain::Decomposed;
//! use grainbond_mpi::Mpi;
//! # fn world() -> grainbond::World { unimplemented!() }
//! let universe = mpi::initialize().expect("MPI starts once");
//! let transport = Mpi::new(universe.world());
//! let mut pieces = Decomposed::new(&transport, world()).unwrap();
//! pieces.step().unwrap();
//! let whole = pieces.gather().unwrap(); // Some(world) on rank 0
//! ```

mod scene;

pub use scene::{DistributedScene, SceneError, distributed_scene};

use grainbond_domain::Transport;
use mpi::datatype::{Partition, PartitionMut};
use mpi::topology::SimpleCommunicator;
use mpi::traits::{Communicator, CommunicatorCollectives};
use mpi::{Count, collective::SystemOperation};

/// The ranks of an MPI communicator.
pub struct Mpi {
    comm: SimpleCommunicator,
}

impl Mpi {
    /// The transport over `comm` (the universe's world, usually).
    pub fn new(comm: SimpleCommunicator) -> Mpi {
        Mpi { comm }
    }
}

/// The displacements of consecutive blocks of `counts`.
fn displacements(counts: &[Count]) -> Vec<Count> {
    counts.iter().scan(0, |at, &c| Some(std::mem::replace(at, *at + c))).collect()
}

impl Transport for Mpi {
    fn rank(&self) -> usize {
        self.comm.rank() as usize
    }

    fn size(&self) -> usize {
        self.comm.size() as usize
    }

    #[expect(clippy::expect_used, reason = "a message over 2 GiB to one rank is beyond MPI's counts")]
    fn all_to_all(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        let send_counts: Vec<Count> =
            outgoing.iter().map(|m| Count::try_from(m.len()).expect("a message under 2 GiB")).collect();
        let mut receive_counts = vec![0 as Count; self.size()];
        self.comm.all_to_all_into(&send_counts[..], &mut receive_counts[..]);
        // Never an empty buffer: its dangling pointer (address 1) reads as MPI_IN_PLACE in OpenMPI.
        let mut send: Vec<u8> = outgoing.concat();
        send.push(0);
        let total: usize = receive_counts.iter().map(|&c| c as usize).sum();
        let mut received = vec![0u8; total + 1];
        let (send_at, receive_at) = (displacements(&send_counts), displacements(&receive_counts));
        {
            let send = Partition::new(&send[..], &send_counts[..], &send_at[..]);
            let mut receive = PartitionMut::new(&mut received[..], &receive_counts[..], &receive_at[..]);
            self.comm.all_to_all_varcount_into(&send, &mut receive);
        }
        receive_counts
            .iter()
            .zip(&receive_at)
            .map(|(&count, &at)| received[at as usize..(at + count) as usize].to_vec())
            .collect()
    }

    fn max(&self, values: &mut [f64]) {
        let mine = values.to_vec();
        self.comm.all_reduce_into(&mine[..], values, SystemOperation::max());
    }

    fn sum(&self, values: &mut [u64]) {
        let mine = values.to_vec();
        self.comm.all_reduce_into(&mine[..], values, SystemOperation::sum());
    }
}
