//! `cargo xtask bench`: every case in a child process of a release build, LAMMPS beside it,
//! then the report.
//!
//! `cargo xtask` is a dev build (the alias runs `cargo run -p xtask`), but figures must come
//! from optimised code with no debug assertions: a dev-built `bench` first builds
//! `xtask` with `--release` and runs the cases with that binary; a release-built one
//! (`cargo run --release -p xtask -- bench`) runs them with itself.

use crate::Result;
use crate::case::{Case, CaseResult};
use crate::cpus;
use crate::hourglass_case::HourglassResult;
use crate::lammps::{self, LammpsResult};
use crate::machine::{Layout, Machine, cargo};
use crate::paired::{self, Paired};
use crate::report::{self, Results};
use clap::Args;
use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Options of `cargo xtask bench`.
#[derive(Args, Clone, Debug)]
pub struct BenchArgs {
    /// Lattice sizes (about this many particles each), comma-separated; default 1000, 10000,
    /// 100000.
    #[arg(long, value_delimiter = ',')]
    sizes: Option<Vec<u32>>,
    /// Add the million-particle lattice to the default sizes (a few more minutes, ~1 GiB).
    #[arg(long, conflicts_with = "sizes")]
    pub(crate) full: bool,
    /// Rayon pool sizes to run every case with, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    threads: Vec<usize>,
    /// Untimed steps before each measurement.
    #[arg(long, default_value_t = 20)]
    pub(crate) warmup: u64,
    /// Least wall time of the timed steps of each case, grainbond and LAMMPS (s).
    #[arg(long, default_value_t = 2.0)]
    pub(crate) seconds: f64,
    /// Skip the LAMMPS runs.
    #[arg(long)]
    no_lammps: bool,
    /// Skip the hourglass case (its pour takes about half a minute a thread count).
    #[arg(long)]
    no_hourglass: bool,
    /// Lattice sizes LAMMPS runs, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "10000,100000")]
    lammps_sizes: Vec<u32>,
    /// The LAMMPS runner; default `benches/lammps/run.sh` in the workspace.
    #[arg(long)]
    lammps_script: Option<PathBuf>,
    /// Paired rounds for the targets at N = 1e5: grainbond on 1 and 2 threads and LAMMPS back
    /// to back, bonded then unbonded, ratios taken within each round (0: none).
    #[arg(long, default_value_t = 3)]
    pub(crate) rounds: usize,
    /// Measure the distributed runs instead: the bonded 1e5 lattice (and 1e6 with `--full`) on
    /// 1 and 2 ranks of `grainbond-mpi` beside 2 threads and LAMMPS on 2 ranks, in `--rounds`
    /// paired rounds; the break log on 1 to 8 ranks against `grainbond run`; the scaling
    /// model. Needs OpenMPI; writes target/bench/mpi/report.md.
    #[arg(long)]
    mpi: bool,
}

/// Default lattice sizes, and the one `--full` adds.
const DEFAULT_SIZES: [u32; 3] = [1_000, 10_000, 100_000];
const FULL_SIZE: u32 = 1_000_000;
/// The size of the paired rounds: the targets' N = 1e5.
const PAIRED_SIZE: u32 = 100_000;

/// A near-cubic lattice of about `n` spheres: `s x s x round(n / s^2)` with `s = round(n^(1/3))`
/// (1000 -> 10x10x10, 10000 -> 22x22x21, 100000 -> 46x46x47, as in the LAMMPS examples).
pub(crate) fn lattice_counts(n: u32) -> [u32; 3] {
    let side = (f64::from(n).cbrt().round() as u32).max(1);
    let layers = ((f64::from(n) / f64::from(side * side)).round() as u32).max(1);
    [side, side, layers]
}

/// Runs the benchmark and writes the report.
pub fn run(args: &BenchArgs) -> Result<()> {
    if !(args.seconds > 0.0 && args.seconds.is_finite()) {
        return Err(format!("--seconds must be positive (got {})", args.seconds).into());
    }
    let layout = Layout::from_cargo()?;
    let machine = Machine::describe(&layout.workspace);
    let exe = case_binary(&layout)?;
    if args.mpi {
        return crate::bench_mpi::run(args, &layout, machine, &exe);
    }
    let mut sizes = args.sizes.clone().unwrap_or_else(|| DEFAULT_SIZES.to_vec());
    if args.full {
        sizes.push(FULL_SIZE);
    }
    let mut cases = Vec::new();
    let mut failures = Vec::new();
    for &n in &sizes {
        for case in [Case::Bonded, Case::Unbonded] {
            for &threads in &args.threads {
                let counts = lattice_counts(n);
                match run_case(&exe, case, counts, threads, args) {
                    Ok(result) => {
                        eprintln!(
                            "  {:>8} {:>9} particles, {threads} thread(s): {:.3e} particle-steps/s",
                            case.name(),
                            result.particles,
                            result.particle_steps_per_s
                        );
                        cases.push(result);
                    }
                    Err(e) => failures.push(format!("{} {counts:?}, {threads} thread(s): {e}", case.name())),
                }
            }
        }
    }
    let mut hourglass = Vec::new();
    if !args.no_hourglass {
        for &threads in &args.threads {
            match run_hourglass(&exe, threads, args) {
                Ok(result) => {
                    eprintln!(
                        "  hourglass {} particles, {threads} thread(s): packing {:.0} steps/s, traction {:.0} steps/s",
                        result.particles, result.packing_steps_per_s, result.traction_steps_per_s
                    );
                    hourglass.push(result);
                }
                Err(e) => failures.push(format!("hourglass, {threads} thread(s): {e}")),
            }
        }
    }
    let (lammps, lammps_note) = run_lammps(args, &layout.workspace);
    let paired = match run_paired(&exe, args, &layout.workspace, &lammps) {
        Ok(paired) => paired,
        Err(e) => {
            failures.push(format!("paired rounds: {e}"));
            None
        }
    };
    let out = layout.target.join("bench");
    std::fs::create_dir_all(&out)?;
    let results = Results {
        machine,
        dt_s: crate::case::DT,
        warmup_steps: args.warmup,
        min_seconds: args.seconds,
        cases,
        hourglass,
        lammps,
        lammps_note,
        paired,
        failures,
    };
    report::write(&results, &out)?;
    eprintln!("wrote {}", out.join("report.md").display());
    if !results.failures.is_empty() {
        return Err(format!("{} case(s) failed: {}", results.failures.len(), results.failures.join("; ")).into());
    }
    Ok(())
}

/// The binary that runs the cases: this one if it is a release build, else a fresh release
/// build of xtask.
pub(crate) fn case_binary(layout: &Layout) -> Result<PathBuf> {
    if !cfg!(debug_assertions) {
        return Ok(std::env::current_exe()?);
    }
    eprintln!("building xtask --release for the measurements");
    let status =
        Command::new(cargo()).args(["build", "--release", "-p", "xtask"]).current_dir(&layout.workspace).status()?;
    if !status.success() {
        return Err(format!("cargo build --release -p xtask failed ({status})").into());
    }
    Ok(layout.target.join("release").join(format!("xtask{}", std::env::consts::EXE_SUFFIX)))
}

fn run_case(exe: &Path, case: Case, counts: [u32; 3], threads: usize, args: &BenchArgs) -> Result<CaseResult> {
    last_json_line(case_command(exe, case, counts, threads, args))
}

/// The case cut into `threads` independent parts stepped at once (`bench-case --split`).
fn run_split_case(exe: &Path, case: Case, counts: [u32; 3], threads: usize, args: &BenchArgs) -> Result<CaseResult> {
    let mut command = case_command(exe, case, counts, threads, args);
    command.arg("--split");
    last_json_line(command)
}

pub(crate) fn case_command(exe: &Path, case: Case, counts: [u32; 3], threads: usize, args: &BenchArgs) -> Command {
    let mut command = Command::new(exe);
    command
        .arg("bench-case")
        .args(["--case", case.name()])
        .arg("--counts")
        .args(counts.map(|c| c.to_string()))
        .args(["--threads", &threads.to_string()])
        .args(["--warmup", &args.warmup.to_string()])
        .args(["--seconds", &args.seconds.to_string()]);
    command
}

fn run_hourglass(exe: &Path, threads: usize, args: &BenchArgs) -> Result<HourglassResult> {
    let mut command = Command::new(exe);
    command
        .arg("bench-hourglass")
        .args(["--threads", &threads.to_string()])
        .args(["--seconds", &args.seconds.to_string()]);
    last_json_line(command)
}

/// Runs a case process and reads the JSON line it prints last.
pub(crate) fn last_json_line<T: serde::de::DeserializeOwned>(mut command: Command) -> Result<T> {
    let output = command.output()?;
    if !output.status.success() {
        return Err(format!("{} ({})", String::from_utf8_lossy(&output.stderr).trim(), output.status).into());
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    let line = stdout.lines().last().ok_or("the case printed nothing")?;
    Ok(serde_json::from_str(line)?)
}

/// The LAMMPS runner, or why LAMMPS is not run.
pub(crate) fn lammps_script(args: &BenchArgs, workspace: &Path) -> std::result::Result<PathBuf, String> {
    if args.no_lammps {
        return Err("skipped (--no-lammps)".into());
    }
    let script = args.lammps_script.clone().unwrap_or_else(|| workspace.join("benches/lammps/run.sh"));
    match script.is_file() {
        true => Ok(script),
        false => Err(format!("not run: {} does not exist", script.display())),
    }
}

/// The paired rounds on the 1e5 lattice (LAMMPS in them where it runs, at the step counts of
/// `lammps`, the sweep's runs, where it has the lattice), if any are asked for.
fn run_paired(exe: &Path, args: &BenchArgs, workspace: &Path, lammps: &[LammpsResult]) -> Result<Option<Paired>> {
    if args.rounds == 0 {
        return Ok(None);
    }
    let counts = lattice_counts(PAIRED_SIZE);
    // The single-thread runs of a round go to its fastest CPU, the 2-thread ones to all.
    let all_cpus = cpus::allowed()?;
    let fastest = Cell::new(None);
    let pin_for = |threads: usize| match fastest.get() {
        Some(cpu) if threads == 1 => cpus::pin(&[cpu]),
        _ => cpus::pin(&all_cpus),
    };
    let measure_cpus = || {
        let speeds = cpus::speeds(&all_cpus)?;
        let best = (0..speeds.len()).max_by(|&a, &b| speeds[a].total_cmp(&speeds[b]));
        fastest.set(best.map(|k| all_cpus[k]));
        Ok((speeds, cpus::speeds_together(&all_cpus)?))
    };
    let grainbond = |case, threads| {
        pin_for(threads)?;
        Ok(run_case(exe, case, counts, threads, args)?.particle_steps_per_s)
    };
    let halves = |case| {
        pin_for(2)?;
        Ok(run_split_case(exe, case, counts, 2, args)?.particle_steps_per_s)
    };
    let script = lammps_script(args, workspace).ok();
    let steps = |case| lammps.iter().find(|l| l.case == case && l.counts == counts).map(|l| l.steps);
    let lammps = script.as_deref().map(|script| {
        move |case| {
            pin_for(1)?;
            Ok(lammps::measure(script, case, counts, args.seconds, steps(case), 1)?.particle_steps_per_s)
        }
    });
    let lammps = lammps.as_ref().map(|measure| measure as &dyn Fn(Case) -> Result<f64>);
    let engines = paired::Engines { grainbond: &grainbond, halves: &halves, lammps, cpus: &measure_cpus };
    let paired = paired::run(args.rounds, counts, &engines);
    cpus::pin(&all_cpus)?;
    Ok(Some(paired?))
}

/// The LAMMPS figures, or why there are none.
fn run_lammps(args: &BenchArgs, workspace: &Path) -> (Vec<LammpsResult>, Option<String>) {
    let script = match lammps_script(args, workspace) {
        Ok(script) => script,
        Err(why) => return (Vec::new(), Some(why)),
    };
    let mut results = Vec::new();
    let mut errors = Vec::new();
    for &n in &args.lammps_sizes {
        for case in [Case::Bonded, Case::Unbonded] {
            match lammps::measure(&script, case, lattice_counts(n), args.seconds, None, 1) {
                Ok(result) => results.push(result),
                Err(e) => errors.push(format!("{} N~{n}: {e}", case.name())),
            }
        }
    }
    let note = (!errors.is_empty()).then(|| format!("some runs failed: {}", errors.join("; ")));
    (results, note)
}

#[cfg(test)]
mod tests {
    use super::lattice_counts;

    #[test]
    fn lattice_counts_match_the_lammps_examples() {
        assert_eq!(lattice_counts(1_000), [10, 10, 10]);
        assert_eq!(lattice_counts(10_000), [22, 22, 21]);
        assert_eq!(lattice_counts(100_000), [46, 46, 47]);
        assert_eq!(lattice_counts(1_000_000), [100, 100, 100]);
    }
}
