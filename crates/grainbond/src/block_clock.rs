//! Block shares by measured speed: the blocks of a pass are cut to equal modelled work, but
//! the threads that run them need not be equally fast (on a shared host one CPU can run a
//! fifth slower than the other for minutes, and the thread that joins a pass was measured
//! 5-40 % slower than the one that steals its other half). So the second round of each pass
//! times its blocks, and the next cut gives each block a share of the work in proportion to
//! the speed its position ran at (work per second since the last cut): the blocks then take
//! about equal time. When the measured speeds say that a cut by them would save, over the
//! passes since the last cut, what a cut costs, the pass is cut anew.
//!
//! Which thread computes what does not change a bit of the results (see the `blocks`
//! module), so reading a clock here leaves every run bitwise reproducible; only how long it
//! takes depends on the host.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The share of a block at even speeds; shares are in these units.
pub(crate) const EVEN_SHARE: u64 = 1 << 16;

/// The fewest passes a cut's speeds are averaged over before they are trusted: a pass of a
/// few milliseconds is often lengthened by a tenth by the host, on one thread and not the other.
const MIN_TIMED_PASSES: u64 = 16;

/// The least a new cut must save to be worth making: a fiftieth of a pass (less is about the
/// spread that noise leaves in speeds averaged over [`MIN_TIMED_PASSES`]).
const LEAST_SAVING_DIVISOR: f64 = 50.0;

/// The most a block's speed may differ from the mean one in a cut, either way: a factor two
/// (a thread stalled for a while reads as slow, and must not take all the work away from it).
const MOST_SPEED_RATIO: f64 = 2.0;

/// The times the blocks of a pass's second round took, since the blocks were last cut.
#[derive(Debug, Default)]
pub(crate) struct BlockClock {
    /// Nanoseconds each block took in the pass just run, written by the thread that ran it.
    lap: Vec<AtomicU64>,
    /// Nanoseconds each block spent in the passes since the last cut.
    spent: Vec<u64>,
    passes: u64,
    /// How long the last cut took.
    cut_cost: Duration,
}

impl Clone for BlockClock {
    fn clone(&self) -> Self {
        let lap = self.lap.iter().map(|t| AtomicU64::new(t.load(Ordering::Relaxed))).collect();
        Self { lap, spent: self.spent.clone(), passes: self.passes, cut_cost: self.cut_cost }
    }
}

impl BlockClock {
    /// Starts timing a new cut of `blocks` blocks, which took `cut_cost` to make.
    pub fn restart(&mut self, blocks: usize, cut_cost: Duration) {
        let timed = if blocks > 1 { blocks } else { 0 }; // one block waits on no other
        self.lap.clear();
        self.lap.resize_with(timed, AtomicU64::default);
        self.spent.clear();
        self.spent.resize(timed, 0);
        self.passes = 0;
        self.cut_cost = cut_cost;
    }

    /// Runs block `b`'s `job`, timing it where the blocks are timed.
    #[inline(always)]
    pub fn time<R>(&self, b: usize, job: impl FnOnce() -> R) -> R {
        let Some(lap) = self.lap.get(b) else {
            return job();
        };
        let started = Instant::now();
        let result = job();
        lap.store(started.elapsed().as_nanos() as u64, Ordering::Relaxed);
        result
    }

    /// Adds the pass just run (its blocks' laps) to the times since the last cut, whose blocks
    /// hold the modelled work `block_work`; says whether a cut by the speeds measured so far
    /// would have saved, over these passes, what the last cut cost, and at least a
    /// [`LEAST_SAVING_DIVISOR`]th of a pass.
    pub fn is_slow_after_pass(&mut self, block_work: &[u64]) -> bool {
        if self.lap.is_empty() || self.lap.len() != block_work.len() {
            return false; // untimed: a single block
        }
        for (spent, lap) in self.spent.iter_mut().zip(&self.lap) {
            *spent += lap.load(Ordering::Relaxed);
        }
        self.passes += 1;
        if !self.is_trusted(block_work) {
            return false;
        }
        // A pass waits on its slowest block; at shares by speed, each would take the same.
        let now = self.spent.iter().map(|&t| t as f64 / self.passes as f64).fold(0.0, f64::max);
        let total_work: f64 = block_work.iter().map(|&w| w as f64).sum();
        let balanced = total_work / self.speeds(block_work).sum::<f64>();
        let saving = now - balanced;
        saving * LEAST_SAVING_DIVISOR >= balanced && saving * self.passes as f64 >= self.cut_cost.as_nanos() as f64
    }

    /// Whether the speeds since the last cut, whose blocks hold `block_work`, were measured
    /// long enough to go by: [`MIN_TIMED_PASSES`], every block timed.
    fn is_trusted(&self, block_work: &[u64]) -> bool {
        self.passes >= MIN_TIMED_PASSES && self.spent.len() == block_work.len() && !self.spent.contains(&0)
    }

    /// Each block's speed since the last cut: its work a pass over its nanoseconds a pass.
    fn speeds<'a>(&'a self, block_work: &'a [u64]) -> impl Iterator<Item = f64> + 'a {
        let passes = self.passes as f64;
        block_work.iter().zip(&self.spent).map(move |(&w, &t)| w as f64 * passes / t as f64)
    }

    /// Moves `shares` (in units of [`EVEN_SHARE`], even where they are not one a block) half
    /// way to those that a cut into as many blocks should give them by the speeds measured
    /// since the last cut (bounded by [`MOST_SPEED_RATIO`] of the mean): half way, since the
    /// speeds of a few passes are noisy, and a share that moved too far would be moved back at
    /// the cost of another cut. Leaves them as they are where too little was measured.
    pub fn share_out(&self, block_work: &[u64], shares: &mut Vec<u64>) {
        if !self.is_trusted(block_work) {
            return;
        }
        if shares.len() != block_work.len() {
            shares.clear();
            shares.resize(block_work.len(), EVEN_SHARE);
        }
        let mean = self.speeds(block_work).sum::<f64>() / block_work.len() as f64;
        for (share, speed) in shares.iter_mut().zip(self.speeds(block_work)) {
            let measured = (speed / mean).clamp(1.0 / MOST_SPEED_RATIO, MOST_SPEED_RATIO) * EVEN_SHARE as f64;
            *share = ((*share as f64 + measured) / 2.0).round() as u64;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A clock of `laps.len()` blocks whose passes all took `laps` (ns), the last cut `cut`.
    fn clock_with(laps: &[u64], cut: Duration) -> BlockClock {
        let mut clock = BlockClock::default();
        clock.restart(laps.len(), cut);
        for (timed, &lap) in clock.lap.iter().zip(laps) {
            timed.store(lap, Ordering::Relaxed);
        }
        clock
    }

    /// The shares `clock` gives from even ones, `None` where it leaves them as they are.
    fn shares_of(clock: &BlockClock, work: &[u64]) -> Option<Vec<u64>> {
        let mut shares = Vec::new();
        clock.share_out(work, &mut shares);
        (!shares.is_empty()).then_some(shares)
    }

    /// `ratios` of an even share.
    fn shares(ratios: &[f64]) -> Vec<u64> {
        ratios.iter().map(|r| (r * EVEN_SHARE as f64).round() as u64).collect()
    }

    #[test]
    fn a_block_a_fifth_slower_is_cut_anew_once_it_has_waited_what_a_cut_costs() {
        // Equal work, the second block 25 % slower: 1 ms against 1.25 ms a pass. At shares by
        // speed (1 and 0.8 over their mean 0.9) each would take 2 / 1.8 = 1.111 ms, so a cut
        // saves 0.139 ms a pass; one that costs 3 ms pays once 22 passes have waited.
        let work = [1_000_000, 1_000_000];
        let mut clock = clock_with(&[1_000_000, 1_250_000], Duration::from_millis(3));
        for pass in 1..22 {
            assert!(!clock.is_slow_after_pass(&work), "pass {pass}: has not waited 3 ms yet");
        }
        assert!(clock.is_slow_after_pass(&work), "pass 22: waited 22 x 0.139 ms");
        // The shares move half way from even to those by speed.
        assert_eq!(shares_of(&clock, &work), Some(shares(&[(1.0 + 1.0 / 0.9) / 2.0, (1.0 + 0.8 / 0.9) / 2.0])));
        let mut by_speed = shares(&[1.0 / 0.9, 0.8 / 0.9]);
        let before = by_speed.clone();
        clock.share_out(&work, &mut by_speed);
        assert_eq!(by_speed, before, "shares by speed are kept");
        // At those shares, both blocks take the same time.
        let time = |b: usize| by_speed[b] as f64 / (work[b] as f64 / [1e6, 1.25e6][b]);
        assert!((time(0) / time(1) - 1.0).abs() < 1e-4);
    }

    #[test]
    fn blocks_within_noise_of_each_other_are_left_as_they_are() {
        let work = [500, 500, 500, 500];
        // 1 % apart: a new cut would save less than a fiftieth of a pass, however long.
        let mut clock = clock_with(&[1_000_000, 1_010_000, 1_000_000, 995_000], Duration::ZERO);
        for pass in 0..10_000 {
            assert!(!clock.is_slow_after_pass(&work), "pass {pass}");
        }
    }

    #[test]
    fn too_few_passes_or_a_single_block_give_no_speeds() {
        let work = [10, 10];
        let mut clock = clock_with(&[1, 1_000_000], Duration::ZERO);
        for _ in 1..MIN_TIMED_PASSES {
            assert!(!clock.is_slow_after_pass(&work));
            assert_eq!(shares_of(&clock, &work), None, "not yet trusted");
        }
        assert!(clock.is_slow_after_pass(&work));
        // A million times slower is taken as four: a stalled thread keeps half a share (the
        // cut moves half way there, to three quarters).
        assert_eq!(shares_of(&clock, &work), Some(shares(&[1.5, 0.75])));

        let mut single = clock_with(&[5], Duration::ZERO);
        assert!(single.lap.is_empty(), "one block is not timed");
        assert_eq!(single.time(0, || 7), 7);
        for _ in 0..100 {
            assert!(!single.is_slow_after_pass(&[10]));
        }
        assert_eq!(shares_of(&single, &[10]), None);
    }

    #[test]
    fn a_timed_block_records_its_lap() {
        let mut clock = BlockClock::default();
        clock.restart(2, Duration::ZERO);
        let waited = Duration::from_millis(2);
        clock.time(1, || std::thread::sleep(waited));
        assert!(clock.lap[1].load(Ordering::Relaxed) >= waited.as_nanos() as u64);
        assert_eq!(clock.lap[0].load(Ordering::Relaxed), 0, "block 0 did not run");
        assert_eq!(clock.clone().lap[1].load(Ordering::Relaxed), clock.lap[1].load(Ordering::Relaxed));
    }
}
