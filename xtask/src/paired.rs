//! Paired rounds for the performance targets at N = 1e5.
//!
//! On a shared machine whose speed wanders (the same binary has measured anything from 6.2e6
//! to 1.07e7 particle-steps/s within an hour), a ratio of two figures taken minutes apart says
//! little. Each round therefore runs, back to back, grainbond on 1 and on 2 threads and
//! LAMMPS on one rank, for the bonded and then the unbonded lattice; a ratio is taken within a
//! round, and the report quotes every round's ratios and their median.
//!
//! Within a round the runs go in a palindrome, 1 thread, 2 threads, LAMMPS, 2 threads,
//! 1 thread (and the halves below), and each grainbond figure is the geometric mean of its two
//! runs: both means then stand at LAMMPS's time, so a machine that speeds up or slows down steadily through the
//! round leaves the ratios as they are. Run once each in that order, the last runs paid for
//! the first's speed: a host that slowed by a tenth a run lowered 2 threads / 1 by a tenth.
//!
//! Each round starts by measuring the speed of every CPU ([`crate::cpus`]), alone and all at
//! once: the single-thread runs of the round go to the fastest, and the round records the
//! bounds the CPUs set on 2 threads over 1. Those come from a loop in registers; the case
//! itself, cut in two independent halves stepped at once (`bench-case --split`), gives the
//! bound with this workload's use of the caches and memory the CPUs share, also at LAMMPS's
//! time: the palindrome is 1 thread, 2 threads, halves, LAMMPS, halves, 2 threads, 1 thread.

use crate::Result;
use crate::case::Case;
use serde::Serialize;
use statrs::statistics::{Data, Median};

/// One round of one case: the figures taken back to back (particle-steps/s).
#[derive(Clone, Debug, Serialize)]
pub struct Round {
    /// Bonded or unbonded.
    pub case: Case,
    /// grainbond, 1 thread: the first and the last run of the round.
    pub one_thread_runs: [f64; 2],
    /// grainbond, 2 threads: the second run and the one after LAMMPS.
    pub two_threads_runs: [f64; 2],
    /// The lattice as two independent halves stepped at once, one a thread: the third run and
    /// the one after LAMMPS.
    pub halves_runs: [f64; 2],
    /// LAMMPS, one rank, in the middle of the round (absent when LAMMPS is not run).
    pub lammps: Option<f64>,
    /// The speed of each CPU at the start of the round (operations per second; empty where
    /// they are not measured).
    pub cpu_speeds: Vec<f64>,
    /// The speed of each CPU while all of them run at once, measured right after.
    pub cpu_speeds_together: Vec<f64>,
}

impl Round {
    /// grainbond on 1 thread, at the round's middle: the geometric mean of its runs.
    pub fn one_thread(&self) -> f64 {
        geometric_mean(self.one_thread_runs)
    }

    /// grainbond on 2 threads, at the round's middle.
    pub fn two_threads(&self) -> f64 {
        geometric_mean(self.two_threads_runs)
    }

    /// grainbond on 1 thread over LAMMPS.
    pub fn over_lammps(&self) -> Option<f64> {
        self.lammps.map(|l| self.one_thread() / l)
    }

    /// 2 threads over 1.
    pub fn thread_speedup(&self) -> f64 {
        self.two_threads() / self.one_thread()
    }

    /// Two independent halves over 1 thread: what the CPUs give this case with no work shared
    /// between threads.
    pub fn halves_bound(&self) -> f64 {
        geometric_mean(self.halves_runs) / self.one_thread()
    }

    /// The most 2 threads over 1 could be on the round's CPUs ([`crate::cpus::thread_bound`]).
    pub fn thread_bound(&self) -> Option<f64> {
        crate::cpus::thread_bound(&self.cpu_speeds)
    }

    /// The most 2 threads over 1 could be with the CPUs at their speeds together
    /// ([`crate::cpus::together_bound`]).
    pub fn together_bound(&self) -> Option<f64> {
        crate::cpus::together_bound(&self.cpu_speeds, &self.cpu_speeds_together)
    }
}

fn geometric_mean([a, b]: [f64; 2]) -> f64 {
    (a * b).sqrt()
}

/// The paired rounds of a benchmark run.
#[derive(Clone, Debug, Serialize)]
pub struct Paired {
    /// Lattice spheres along x, y and z.
    pub counts: [u32; 3],
    /// Every round of both cases, in the order run.
    pub rounds: Vec<Round>,
}

/// What a round runs: `grainbond(case, threads)`, `halves(case)` (the case in two independent
/// halves at once) and, where given, `lammps(case)` return particle-steps/s; `cpus()`, called
/// at the start of each round, measures the CPUs' speeds, each alone and all at once (and pins
/// the single-thread runs that follow).
pub struct Engines<'a> {
    pub grainbond: &'a dyn Fn(Case, usize) -> Result<f64>,
    pub halves: &'a dyn Fn(Case) -> Result<f64>,
    pub lammps: Option<&'a dyn Fn(Case) -> Result<f64>>,
    pub cpus: &'a dyn Fn() -> Result<(Vec<f64>, Vec<f64>)>,
}

/// Runs `rounds` rounds of `engines` on the lattice `counts`, each case's runs in a
/// palindrome.
pub fn run(rounds: usize, counts: [u32; 3], engines: &Engines) -> Result<Paired> {
    let Engines { grainbond, halves, lammps, cpus } = engines;
    let mut all = Vec::with_capacity(2 * rounds);
    for round in 1..=rounds {
        for case in [Case::Bonded, Case::Unbonded] {
            eprintln!("  paired round {round}/{rounds}, {}", case.name());
            let (cpu_speeds, cpu_speeds_together) = cpus()?;
            let (one_thread, two_threads, first_halves) = (grainbond(case, 1)?, grainbond(case, 2)?, halves(case)?);
            let lammps = lammps.map(|measure| measure(case)).transpose()?;
            let halves_runs = [first_halves, halves(case)?];
            let two_threads_runs = [two_threads, grainbond(case, 2)?];
            let one_thread_runs = [one_thread, grainbond(case, 1)?];
            all.push(Round {
                case,
                one_thread_runs,
                two_threads_runs,
                halves_runs,
                lammps,
                cpu_speeds,
                cpu_speeds_together,
            });
        }
    }
    Ok(Paired { counts, rounds: all })
}

/// The median of `values` (the mean of the middle two for an even count); `None` if empty.
pub fn median(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let values: Vec<f64> = values.into_iter().collect();
    (!values.is_empty()).then(|| Data::new(values).median())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn the_median_of_odd_and_even_counts() {
        assert_eq!(median([3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median([4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(Vec::new()), None);
    }

    #[test]
    fn every_round_runs_both_cases_back_to_back_and_ratios_stay_in_their_round() {
        // A machine that slows down by 10 % a measurement: ratios within a round stay the
        // engines' true ratios (grainbond 3x LAMMPS, 2 threads 1.8x one, halves 1.9x), figures
        // do not.
        let clock = Cell::new(1.0);
        let tick = || {
            let speed = clock.get();
            clock.set(speed * 0.9);
            speed
        };
        let grainbond = |case: Case, threads: usize| {
            let base = if case == Case::Bonded { 3.0e6 } else { 1.2e7 };
            Ok(base * tick() * if threads == 2 { 1.8 } else { 1.0 })
        };
        let lammps = |case: Case| Ok(if case == Case::Bonded { 1.0e6 } else { 8.0e6 } * tick());
        let halves = |case: Case| Ok(if case == Case::Bonded { 3.0e6 } else { 1.2e7 } * 1.9 * tick());
        let cpus = || Ok((vec![4.0, 3.0], vec![3.0, 3.0]));
        let engines = Engines { grainbond: &grainbond, halves: &halves, lammps: Some(&lammps), cpus: &cpus };
        let paired = run(2, [46, 46, 47], &engines).unwrap();
        let cases: Vec<Case> = paired.rounds.iter().map(|r| r.case).collect();
        assert_eq!(cases, [Case::Bonded, Case::Unbonded, Case::Bonded, Case::Unbonded]);
        for round in &paired.rounds {
            let truth = if round.case == Case::Bonded { 3.0 } else { 1.5 };
            assert!((round.over_lammps().unwrap() - truth).abs() < 1e-9, "{round:?}");
            assert!((round.thread_speedup() - 1.8).abs() < 1e-9, "{round:?}");
            assert!((round.halves_bound() - 1.9).abs() < 1e-9, "{round:?}");
            assert_eq!(round.thread_bound(), Some(1.75), "CPUs at 4 and 3 allow 7/4");
            assert_eq!(round.together_bound(), Some(1.5), "at 3 each together, 6/4");
            // The runs themselves did slow down: the last 1-thread run is 0.9^6 of the first.
            let [first, last] = round.one_thread_runs;
            assert!((last / first - 0.9f64.powi(6)).abs() < 1e-9);
        }
    }
}
