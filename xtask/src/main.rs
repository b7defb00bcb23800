//! `cargo xtask`: project chores that need more than `cargo` itself.
//!
//! `cargo xtask bench` measures whole-engine throughput on bonded and unbonded lattices, next
//! to LAMMPS, and writes `target/bench/report.md`, `results.json` and a throughput chart.
//! `cargo xtask validate` checks the physics against analytic solutions, docs/model.md and the seed
//! paper's data, and writes `target/validate/report.md`, `results.json` and figures.

// A panic is no answer to bad input: errors are returned, and the few invariants left
// carry their reason (`#[expect(clippy::expect_used, reason = ...)]`).
#![deny(clippy::unwrap_used, clippy::expect_used)]

mod bench;
mod bench_mpi;
mod case;
#[allow(unsafe_code, reason = "sched_getaffinity and sched_setaffinity through libc")]
mod cpus;
mod fuzz;
mod hourglass_case;
mod lammps;
mod lammps_export;
mod machine;
mod paired;
mod report;
mod validate;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Project tasks of the grainbond workspace.
#[derive(Parser)]
#[command(name = "xtask", bin_name = "cargo xtask", about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Whole-engine throughput (particle-steps/s) and memory on simple-cubic lattices of 4 mm
    /// beads, bonded and unbonded, for each thread count, with LAMMPS side by side. Runs every
    /// case in its own release-built process; writes target/bench/report.md, results.json,
    /// throughput.svg and throughput.png.
    Bench(bench::BenchArgs),
    /// One case of `bench`, in a process of its own so its peak RSS is its own; prints one
    /// JSON line.
    #[command(hide = true)]
    BenchCase(case::CaseArgs),
    /// The hourglass case of `bench` (the built-in sample's packing and traction stage), in a
    /// process of its own; prints one JSON line.
    #[command(hide = true)]
    BenchHourglass(hourglass_case::HourglassArgs),
    /// Fuzz test of scene and checkpoint input: thousands of mutants of the example scenes
    /// (for `grainbond check`) and of checkpoints (for `grainbond resume`), each bounded in
    /// time and run in a child process; every one must get an answer, never a panic, abort,
    /// hang or NaN. Prints a table of outcomes and the failures with a case id each, writes
    /// target/fuzz/report.md, and fails if any case failed. `--case ID` runs one case alone.
    Fuzz(fuzz::FuzzArgs),
    /// A batch of `fuzz` cases, in a process of its own; prints one JSON record a case.
    #[command(hide = true)]
    FuzzBatch(fuzz::BatchArgs),
    /// Validation against analytic solutions, docs/model.md and the seed paper's data, in a release
    /// build: contact laws, one bond, the hourglass against pull rate, the absolute stiffness
    /// reading, the time step, the strength scatter and the failure criteria. Prints a verdict
    /// per check, writes target/validate/report.md, results.json and figures, and fails if a
    /// check fails a tolerance. `cargo xtask validate CHECK` runs one check.
    Validate(validate::ValidateArgs),
}

/// Errors of every task, reported as text.
pub type Result<T> = std::result::Result<T, Box<dyn std::error::Error + Send + Sync>>;

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Bench(args) => bench::run(&args),
        Command::BenchCase(args) => case::run(&args),
        Command::BenchHourglass(args) => hourglass_case::run(&args),
        Command::Fuzz(args) => fuzz::run(&args),
        Command::FuzzBatch(args) => fuzz::batch(&args),
        Command::Validate(args) => validate::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}
