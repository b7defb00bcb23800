//! A fuzz test of scene and checkpoint input: every input must get an answer (a result with
//! finite numbers, or a refusal that says why), never a panic, an abort, a hang or a NaN.
//!
//! [`mutate`] makes deterministic mutants of RON text, [`targets`] runs `grainbond check` and
//! `grainbond resume` in process, [`harness`] runs and classifies bounded cases, [`bases`]
//! holds the inputs mutants start from and [`report`] tabulates the outcomes. `tests/fuzz.rs`
//! runs a few hundred cases in process; `cargo xtask fuzz` runs thousands in child processes,
//! so that aborts are seen too.

pub mod bases;
pub mod harness;
pub mod mutate;
pub mod report;
pub mod targets;
