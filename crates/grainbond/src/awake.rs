//! Keeps a rayon pool's other workers polling for work through a run, so that no join of a
//! step waits for a sleeping worker to wake.
//!
//! A step joins a few times (the integrator, the bond and contact rounds). Between two joins a
//! rayon worker with nothing to do goes to sleep after some 50 µs; the next join must wake it,
//! and on a virtual machine whose idle vCPU the host has descheduled that took 30-60 µs in calm
//! minutes and 0.6-1.9 ms at the 90th percentile in contended ones (2-vCPU KVM guest, 1.7 ms
//! halves of a join), which cost a 2-thread run most of its gain over one thread. A worker
//! kept polling steals each join's second half within a few µs instead.
//!
//! Which thread computes what changes no bit of a step (see the `blocks` module), so the
//! results are the same with or without [`AwakeWorkers`].
//!
//! The cost is the CPUs: the polling workers hold every CPU of the pool for the whole run
//! (each poll that finds nothing yields to any other thread waiting for the CPU, so on a loaded
//! machine they take little, but an idle CPU never rests). So the `grainbond` binary polls only
//! under `--spin-workers`, and sleeps by default; the xtask benchmarks poll, as they measure
//! peak throughput.

use rayon::Yield;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering::Acquire, Ordering::SeqCst};
use std::time::{Duration, Instant};

/// How long [`AwakeWorkers::start`] waits for the other workers to take up polling; a worker
/// busy elsewhere past it is left alone, and its poll, when it comes, returns at once.
const TAKE_UP: Duration = Duration::from_secs(1);

/// Pause instructions between two polls that found nothing, so that the polls do not keep
/// the cache lines of the busy worker's queue away from it. Each such pause ends in a yield
/// to the operating system, which gives the CPU to any other thread that waits for it (and
/// returns at once where none does, so the vCPU never halts).
const PAUSES_BETWEEN_POLLS: usize = 32;

/// While alive, every other worker of the current rayon pool polls for work (runs it, or spins)
/// instead of sleeping. Dropping it ends the polls and returns once they have ended.
///
/// Start it in a pool that serves this run alone (a pool of one's own, or the global pool of a
/// process that runs nothing else), from the thread that runs the steps, before the run's
/// first step. A poll never starts once `start` has returned, so it cannot begin on a thread
/// that is waiting on a join of the run below it; but a poll of one run could begin under a
/// join of another run that shares the pool, which would then wait for this one to end.
/// In a pool of one thread it does nothing.
///
/// ```
/// let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
/// let sum: u64 = grainbond::AwakeWorkers::install(&pool, || {
///     (0..100).map(|k| rayon::join(|| k, || 2 * k)).map(|(a, b)| a + b).sum()
/// });
/// assert_eq!(sum, 3 * 4950);
/// ```
pub struct AwakeWorkers {
    polls: Option<Arc<Polls>>,
}

/// What the polling workers and the guard share.
struct Polls {
    /// Set by the guard's drop: every poll ends.
    stop: AtomicBool,
    /// Set when `start` returns: a poll that starts later returns at once.
    closed: AtomicBool,
    /// Polls running now.
    running: AtomicUsize,
}

impl AwakeWorkers {
    /// Sets every worker of the current pool but the calling one polling; waits (at most
    /// `TAKE_UP`) until they all are.
    pub fn start() -> AwakeWorkers {
        let threads = rayon::current_num_threads();
        if threads < 2 {
            return AwakeWorkers { polls: None };
        }
        let caller = rayon::current_thread_index();
        let polls = Arc::new(Polls { stop: AtomicBool::new(false), closed: AtomicBool::new(false), running: 0.into() });
        let shared = Arc::clone(&polls);
        rayon::spawn_broadcast(move |worker| {
            if Some(worker.index()) != caller {
                shared.poll();
            }
        });
        let others = threads - usize::from(caller.is_some());
        let asked = Instant::now();
        while polls.running.load(SeqCst) < others && asked.elapsed() < TAKE_UP {
            std::thread::sleep(Duration::from_micros(20));
        }
        polls.closed.store(true, SeqCst);
        AwakeWorkers { polls: Some(polls) }
    }

    /// Runs `job` in `pool` with the pool's other workers polling through it: the use this
    /// guard is made for, when `pool` serves this job alone.
    pub fn install<T: Send>(pool: &rayon::ThreadPool, job: impl FnOnce() -> T + Send) -> T {
        pool.install(|| {
            let _awake = AwakeWorkers::start();
            job()
        })
    }

    /// How many workers poll now.
    pub fn polling(&self) -> usize {
        self.polls.as_ref().map_or(0, |p| p.running.load(SeqCst))
    }
}

impl Polls {
    /// Runs the pool's pending work, or pauses, until the guard drops; returns at once if
    /// `start` has returned already.
    fn poll(&self) {
        self.running.fetch_add(1, SeqCst);
        if !self.closed.load(SeqCst) {
            run_pool_work_until(&self.stop, || {
                (0..PAUSES_BETWEEN_POLLS).for_each(|_| std::hint::spin_loop());
                std::thread::yield_now();
            });
        }
        self.running.fetch_sub(1, SeqCst);
    }
}

/// Runs the current pool's pending work until `done` is set, calling `when_idle` each time
/// there is none.
fn run_pool_work_until(done: &AtomicBool, when_idle: impl Fn()) {
    while !done.load(Acquire) {
        if rayon::yield_now() == Some(Yield::Idle) {
            when_idle();
        }
    }
}

/// Waits until `done` is set, running the pool's pending work meanwhile (the other half of a
/// join itself, where no other thread took it) and pausing where there is none, but never
/// asleep, as rayon's join would fall after a few tens of microseconds. On a shared host, a
/// virtual CPU that falls idle is given to other guests, and taken back later: with the first
/// half's thread sleeping at every join the other half outlasted, the 1e5 lattice on 2 threads
/// lost 14-42 % of its CPU time to the host (steal, in `/proc/stat`), against 2-27 % waiting
/// awake, which ran 1.11-1.83 times as fast in eight paired rounds (docs/decisions.md). Running
/// pending work while waiting is what rayon's join does too, so a pool that serves several
/// passes at once cannot deadlock on it: every job a waiting thread runs depends only on jobs
/// of its own.
pub(crate) fn wait_awake(done: &AtomicBool) {
    run_pool_work_until(done, std::hint::spin_loop);
}

impl Drop for AwakeWorkers {
    fn drop(&mut self) {
        if let Some(polls) = &self.polls {
            polls.stop.store(true, SeqCst);
            while polls.running.load(SeqCst) > 0 {
                std::hint::spin_loop();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_other_workers_poll_until_the_guard_drops() {
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let awake = AwakeWorkers::start();
                assert_eq!(awake.polling(), threads - 1);
                let polls = awake.polls.clone();
                // The polling workers take the joins' second halves.
                let (a, b) = rayon::join(|| 1, || 2);
                assert_eq!(a + b, 3);
                drop(awake);
                assert!(polls.is_none_or(|p| p.running.load(SeqCst) == 0));
            });
        }
    }
}
