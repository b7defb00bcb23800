//! How the pieces of a decomposed world talk: a [`Transport`] delivers messages between ranks
//! in lockstep (every rank makes the same sequence of calls); [`Threads`] runs the ranks as
//! threads of one process, MPI runs them as processes (`grainbond-mpi`).

use std::sync::mpsc::{Receiver, Sender, channel};

/// The collective operations a decomposed world needs. Every rank calls them in the same
/// order; each returns once every rank has made its call.
pub trait Transport {
    /// This rank, `0..size`.
    fn rank(&self) -> usize;

    /// The number of ranks.
    fn size(&self) -> usize;

    /// Sends `outgoing[r]` to every rank `r` (this one included; empty to send nothing) and
    /// returns what every rank sent this one, by rank.
    fn all_to_all(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>>;

    /// Replaces every entry of `values` by its largest over the ranks.
    fn max(&self, values: &mut [f64]) {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let all = self.all_to_all(vec![bytes; self.size()]);
        for (k, value) in values.iter_mut().enumerate() {
            *value = all.iter().map(|b| f64_at(b, k)).fold(f64::NEG_INFINITY, f64::max);
        }
    }

    /// Replaces every entry of `values` by its sum over the ranks (exact: integers).
    fn sum(&self, values: &mut [u64]) {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let all = self.all_to_all(vec![bytes; self.size()]);
        for (k, value) in values.iter_mut().enumerate() {
            *value = all.iter().map(|b| u64_at(b, k)).sum();
        }
    }
}

/// Returns `result` on every rank, or on all of them an error where any failed (this rank's
/// own, else `other_rank(r)` of the first rank `r` that failed): a rank never goes on to a
/// collective call that a failed one will not make. Every rank must call it.
pub fn agree<T, E>(
    transport: &impl Transport,
    result: Result<T, E>,
    other_rank: impl FnOnce(usize) -> E,
) -> Result<T, E> {
    let mut failed = vec![0.0; transport.size()];
    failed[transport.rank()] = if result.is_err() { 1.0 } else { 0.0 };
    transport.max(&mut failed);
    let value = result?;
    match failed.iter().position(|&f| f > 0.0) {
        Some(rank) => Err(other_rank(rank)),
        None => Ok(value),
    }
}

/// Entry `k` of a little-endian array of `f64`.
pub(crate) fn f64_at(bytes: &[u8], k: usize) -> f64 {
    let mut word = [0; 8];
    word.copy_from_slice(&bytes[8 * k..8 * k + 8]);
    f64::from_le_bytes(word)
}

/// Entry `k` of a little-endian array of `u64`.
fn u64_at(bytes: &[u8], k: usize) -> u64 {
    let mut word = [0; 8];
    word.copy_from_slice(&bytes[8 * k..8 * k + 8]);
    u64::from_le_bytes(word)
}

/// One rank of [`Threads`]: a channel to every rank and one from every rank.
pub struct ThreadRank {
    rank: usize,
    to: Vec<Sender<Vec<u8>>>,
    from: Vec<Receiver<Vec<u8>>>,
}

impl Transport for ThreadRank {
    fn rank(&self) -> usize {
        self.rank
    }

    fn size(&self) -> usize {
        self.to.len()
    }

    #[expect(clippy::expect_used, reason = "a rank's thread ends only after its last call; a dead peer panicked")]
    fn all_to_all(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        assert_eq!(outgoing.len(), self.size(), "one message a rank");
        for (to, message) in self.to.iter().zip(outgoing) {
            to.send(message).expect("every rank's thread lives until the last call");
        }
        self.from.iter().map(|from| from.recv().expect("every rank's thread lives until the last call")).collect()
    }
}

/// Ranks as threads of one process: what the tests decompose worlds on, and a decomposition
/// run without MPI.
pub struct Threads;

impl Threads {
    /// Runs `job` on `size` ranks, each on a thread of its own, and returns their results by
    /// rank; a rank that panics is re-raised here.
    pub fn run<R: Send>(size: usize, job: impl Fn(&ThreadRank) -> R + Sync) -> Vec<R> {
        let mut to: Vec<Vec<Sender<Vec<u8>>>> = (0..size).map(|_| Vec::with_capacity(size)).collect();
        let mut from: Vec<Vec<Receiver<Vec<u8>>>> = (0..size).map(|_| Vec::with_capacity(size)).collect();
        // Channel (s, r) carries rank s's messages to rank r; every rank reads its peers in order.
        for sender in to.iter_mut() {
            for receiver in from.iter_mut() {
                let (tx, rx) = channel();
                sender.push(tx);
                receiver.push(rx);
            }
        }
        let ranks: Vec<ThreadRank> =
            to.into_iter().zip(from).enumerate().map(|(rank, (to, from))| ThreadRank { rank, to, from }).collect();
        let job = &job;
        std::thread::scope(|scope| {
            let handles: Vec<_> = ranks.into_iter().map(|rank| scope.spawn(move || job(&rank))).collect();
            handles.into_iter().map(|h| h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))).collect()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_rank_gets_what_every_rank_sent_it() {
        let received = Threads::run(3, |t| {
            let outgoing = (0..3).map(|r| vec![(10 * t.rank() + r) as u8]).collect();
            t.all_to_all(outgoing)
        });
        for (r, got) in received.iter().enumerate() {
            assert_eq!(got, &(0..3).map(|s| vec![(10 * s + r) as u8]).collect::<Vec<_>>());
        }
    }

    #[test]
    fn reductions_agree_on_every_rank() {
        let results = Threads::run(4, |t| {
            let mut largest = [t.rank() as f64, -(t.rank() as f64)];
            t.max(&mut largest);
            let mut total = [t.rank() as u64 + 1];
            t.sum(&mut total);
            (largest, total)
        });
        assert!(results.iter().all(|r| *r == ([3.0, 0.0], [10])));
    }
}
