//! The fuzz test of the issue "Every input gets an answer": a few hundred mutants of the
//! example scenes (for `grainbond check`) and of checkpoints of short runs (for `grainbond
//! resume`), each bounded in wall time, must each get an answer: a result with finite
//! numbers or a refusal that says why; no panic, no hang, no NaN.
//!
//! The cases run in this process (see `grainbond_suite::fuzz::harness`), so an abort (a failed
//! allocation, a stack overflow) kills the test binary without naming its case: `cargo xtask
//! fuzz --scenes 300 --checkpoints 100` runs the same cases (same seed, same plan) in child
//! processes and names it. `cargo xtask fuzz --case ID` runs one case again.

use grainbond_suite::fuzz::bases::{scene_bases, write_checkpoint_bases};
use grainbond_suite::fuzz::harness::{Base, DEFAULT_SEED, limit_address_space, run_in_process};
use grainbond_suite::fuzz::report::{failure_list, outcome_table};
use std::time::Duration;

/// Scene mutants.
const SCENE_CASES: usize = 300;
/// Checkpoint mutants.
const CHECKPOINT_CASES: usize = 100;
/// A case's bound: the bases answer in milliseconds, the slowest mutants that end (a resume
/// with a shorter time step) in under 2 s; the margin is for a loaded machine.
const BOUND: Duration = Duration::from_secs(5);
/// The run stops after this many hangs (each keeps a core busy until the binary exits).
const MAX_HANGS: usize = 3;
/// The address space of this test binary: a case asking for more fails its allocation.
const ADDRESS_SPACE_BYTES: u64 = 8 << 30;

/// Runs `count` mutants of `bases`, prints the table of outcomes, and fails with the distinct
/// failures (each with a reproducing case id) if any case did not get an answer.
fn assert_every_case_answered(bases: &[Base], count: usize) {
    limit_address_space(ADDRESS_SPACE_BYTES).unwrap();
    let run = run_in_process(bases, count, DEFAULT_SEED, BOUND, MAX_HANGS).unwrap();
    eprintln!("{}", outcome_table(&run.records));
    let failures = run.records.iter().filter(|r| r.outcome.class().is_failure()).count();
    let not_run =
        if run.not_run > 0 { format!(" ({} not run after {MAX_HANGS} hangs)", run.not_run) } else { String::new() };
    assert!(
        failures == 0 && run.not_run == 0,
        "{failures} of {} cases did not get an answer{not_run} (outcomes above):\n{}",
        run.records.len(),
        failure_list(&run.records)
    );
}

#[test]
fn mutated_scenes_get_an_answer() {
    assert_every_case_answered(&scene_bases(), SCENE_CASES);
}

#[test]
fn mutated_checkpoints_get_an_answer() {
    let dir = tempfile::tempdir().unwrap();
    let bases = write_checkpoint_bases(dir.path()).unwrap();
    assert_every_case_answered(&bases, CHECKPOINT_CASES);
}
