//! `cargo xtask fuzz`: thousands of mutants of the example scenes (for `grainbond check`) and of
//! checkpoints of short runs (for `grainbond resume`), each of which must get an answer: a
//! result with finite numbers, or a refusal that says why.
//!
//! The cases run in batches in a child process (this binary again, `fuzz-batch`), one case at
//! a time on a worker thread (`grainbond_suite::fuzz::harness`). The child writes each case's
//! number to `target/fuzz/progress` before it runs it and prints one JSON record per case.
//! Bounds: a case still running after `--timeout-ms` (default 5 s; the bases answer in
//! milliseconds, the hourglass check in tens, the slowest mutants that end, resumes with a
//! shorter time step, in under 2 s) is a hang: the child records it and exits, which stops the
//! stuck thread, and the parent starts a new child at the next case. The child's address space
//! is limited to 4 GiB, so that a case asking for absurd memory fails its allocation instead
//! of pressing the machine; a child that dies (an abort: failed allocation, stack overflow)
//! has its case in progress recorded as aborted, with the first line the child wrote to stderr
//! and the first workspace frame of its backtrace, and the parent goes on after it. A run
//! takes a few milliseconds a case (a resume up to a second or two) plus the bound per hang:
//! about 70 s for the default 10,000 scenes and 1,000 checkpoints on 2 cores, each hang adding
//! 5 s.
//!
//! Prints a table of outcomes per base and class and the distinct failures, each with a case id
//! (`base@seed:index`) that reproduces it (`--case ID` runs it alone and writes its mutant to
//! `target/fuzz/cases/`); writes `target/fuzz/report.md`; fails if any case panicked, aborted,
//! hung, printed a NaN or infinity, or was refused with an empty message.

use crate::Result;
use crate::machine::{Layout, Machine};
use clap::{Args, ValueEnum};
use grainbond_suite::fuzz::bases::{read_checkpoint_bases, scene_bases, write_checkpoint_bases};
use grainbond_suite::fuzz::harness::{
    Base, CaseId, DEFAULT_SEED, Outcome, PanicCapture, Record, Target, limit_address_space, plan, run_case,
};
use grainbond_suite::fuzz::mutate::mutant;
use grainbond_suite::fuzz::report::{detail, failure_list, frequent_refusals, outcome_table};
use std::fmt::Write as _;
use std::io::{BufRead, BufReader, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// Options of `cargo xtask fuzz`.
#[derive(Args, Clone, Debug)]
pub struct FuzzArgs {
    /// Scene mutants, for `grainbond check`.
    #[arg(long, default_value_t = 10_000)]
    scenes: usize,
    /// Checkpoint mutants, for `grainbond resume`.
    #[arg(long, default_value_t = 1_000)]
    checkpoints: usize,
    /// The seed every mutant is drawn from.
    #[arg(long, default_value_t = DEFAULT_SEED)]
    seed: u64,
    /// A case's wall-clock bound (ms): a case still running after it is a hang.
    #[arg(long, default_value_t = 5_000)]
    timeout_ms: u64,
    /// Run one case (`base@seed:index`) alone, in this process, print what it did and write
    /// its mutant to target/fuzz/cases/.
    #[arg(long)]
    case: Option<CaseId>,
}

/// Which bases a batch runs.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum BatchTarget {
    /// The example scenes, through `check`.
    Check,
    /// The checkpoints in `--bases`, through `resume`.
    Resume,
}

impl BatchTarget {
    /// Its name on the command line.
    fn name(self) -> &'static str {
        match self {
            BatchTarget::Check => "check",
            BatchTarget::Resume => "resume",
        }
    }
}

/// Options of the hidden `fuzz-batch`: cases `from..count` of a plan, one JSON record a line
/// (after [`RECORD_PREFIX`]).
#[derive(Args, Clone, Debug)]
pub struct BatchArgs {
    /// The bases.
    #[arg(long, value_enum)]
    target: BatchTarget,
    /// The folder the checkpoint bases were written into.
    #[arg(long)]
    bases: PathBuf,
    /// The plan's number of cases.
    #[arg(long)]
    count: usize,
    /// The first case to run.
    #[arg(long)]
    from: usize,
    /// The seed.
    #[arg(long)]
    seed: u64,
    /// A case's bound (ms).
    #[arg(long)]
    timeout_ms: u64,
    /// The file the number of the case in progress is written to.
    #[arg(long)]
    progress: PathBuf,
}

/// What starts a record's line in a batch's output.
const RECORD_PREFIX: &str = "fuzz-record ";

/// The exit status of a batch that stopped at a hung case (after printing its record).
const HANG_EXIT: i32 = 75;

/// A batch's address space: a case asking for more fails its allocation (an abort).
const BATCH_ADDRESS_SPACE_BYTES: u64 = 4 << 30;

/// Runs `cargo xtask fuzz`.
pub fn run(args: &FuzzArgs) -> Result<()> {
    let layout = Layout::from_cargo()?;
    let out = layout.target.join("fuzz");
    let bases_dir = out.join("bases");
    std::fs::create_dir_all(&out)?;
    let checkpoints = write_checkpoint_bases(&bases_dir)?;
    if let Some(id) = &args.case {
        return run_one(id, &[scene_bases(), checkpoints].concat(), &out, args.timeout_ms);
    }
    let started = Instant::now();
    let mut sections = Vec::new();
    for (target, count) in [(BatchTarget::Check, args.scenes), (BatchTarget::Resume, args.checkpoints)] {
        let bases = match target {
            BatchTarget::Check => scene_bases(),
            BatchTarget::Resume => checkpoints.clone(),
        };
        let records = run_batches(target, &bases, count, args, &out)?;
        sections.push((target, records));
    }
    let report = report(args, &sections, started.elapsed(), &layout.workspace);
    std::fs::write(out.join("report.md"), &report)?;
    let failures: usize = sections.iter().flat_map(|(_, r)| r).filter(|r| r.outcome.class().is_failure()).count();
    for (target, records) in &sections {
        println!("\n{target:?}:\n{}", outcome_table(records));
        print!("{}", failure_list(records));
    }
    println!("\nwrote {}", out.join("report.md").display());
    if failures > 0 {
        return Err(format!("{failures} cases did not get an answer (see target/fuzz/report.md)").into());
    }
    Ok(())
}

/// Runs the `count` cases of `bases` in child batches, starting a new batch after each hang
/// or abort, and returns their records in plan order.
fn run_batches(target: BatchTarget, bases: &[Base], count: usize, args: &FuzzArgs, out: &Path) -> Result<Vec<Record>> {
    let progress = out.join("progress");
    let stderr_path = out.join("batch-stderr.txt");
    let mut records: Vec<Record> = Vec::with_capacity(count);
    let mut report_at = 1000;
    while records.len() < count {
        let from = records.len();
        let _ = std::fs::remove_file(&progress);
        let mut child = Command::new(std::env::current_exe()?)
            .arg("fuzz-batch")
            .args(["--target", target.name()])
            .arg("--bases")
            .arg(out.join("bases"))
            .args(["--count", &count.to_string(), "--from", &from.to_string()])
            .args(["--seed", &args.seed.to_string(), "--timeout-ms", &args.timeout_ms.to_string()])
            .arg("--progress")
            .arg(&progress)
            .env("RUST_BACKTRACE", "1")
            .stdout(Stdio::piped())
            .stderr(std::fs::File::create(&stderr_path)?)
            .spawn()?;
        let stdout = child.stdout.take().ok_or("the batch has no stdout")?;
        for line in BufReader::new(stdout).lines() {
            // Anything else the engine may print is not a record.
            let Some(json) = line?.strip_prefix(RECORD_PREFIX).map(str::to_owned) else { continue };
            records.push(serde_json::from_str(&json)?);
            if records.len() >= report_at {
                println!("{target:?}: {} of {count} cases, {} failed", records.len(), failed(&records));
                report_at += 1000;
            }
        }
        let status = child.wait()?;
        if status.success() || status.code() == Some(HANG_EXIT) {
            if records.len() == from {
                return Err(format!("a fuzz batch ended ({status}) without running a case").into());
            }
            continue;
        }
        let died = Batch { bases, count, seed: args.seed, status };
        records.push(died.aborted_case(&records, &progress, &stderr_path)?);
    }
    Ok(records)
}

/// The failing records among `records`.
fn failed(records: &[Record]) -> usize {
    records.iter().filter(|r| r.outcome.class().is_failure()).count()
}

/// A batch that died: its plan and how it ended.
struct Batch<'a> {
    bases: &'a [Base],
    count: usize,
    seed: u64,
    status: ExitStatus,
}

impl Batch<'_> {
    /// The record of the case the batch died in: the one its progress file names, which must
    /// be the next one the parent has no record of.
    fn aborted_case(&self, records: &[Record], progress: &Path, stderr_path: &Path) -> Result<Record> {
        let stderr = std::fs::read_to_string(stderr_path).unwrap_or_default();
        let in_progress: Option<usize> = std::fs::read_to_string(progress).ok().and_then(|s| s.trim().parse().ok());
        if in_progress != Some(records.len()) {
            return Err(format!("a fuzz batch died ({}) outside a case: {stderr}", self.status).into());
        }
        let (base, index) = plan(self.bases, self.count).nth(records.len()).ok_or("the plan has no such case")?;
        Ok(Record {
            id: CaseId { base: base.name.clone(), seed: self.seed, index },
            mutations: mutant(&base.text, self.seed, index).mutations,
            outcome: Outcome::Aborted(format!("{}: {}", self.status, last_words(&stderr))),
            millis: 0,
        })
    }
}

/// What a dead batch said: its first line on stderr (`memory allocation of N bytes failed`,
/// `thread 'fuzz-case' has overflowed its stack`) and, from the backtrace (`RUST_BACKTRACE`
/// is set for batches), the first frame in the workspace's own code.
fn last_words(stderr: &str) -> String {
    let first = stderr.lines().find(|l| !l.trim().is_empty()).unwrap_or("(nothing on stderr)");
    let frame = stderr.lines().map(str::trim).find_map(|l| l.strip_prefix("at ./"));
    frame.map_or_else(|| first.to_string(), |frame| format!("{first}, in {frame}"))
}

/// Runs `fuzz-batch`: the cases of the plan from `--from` on, stopping after a hang.
pub fn batch(args: &BatchArgs) -> Result<()> {
    limit_address_space(BATCH_ADDRESS_SPACE_BYTES)?;
    let bases = match args.target {
        BatchTarget::Check => scene_bases(),
        BatchTarget::Resume => read_checkpoint_bases(&args.bases)?,
    };
    let bound = Duration::from_millis(args.timeout_ms);
    let capture = PanicCapture::install();
    let mut stdout = std::io::stdout().lock();
    for (k, (base, index)) in plan(&bases, args.count).enumerate().skip(args.from) {
        std::fs::write(&args.progress, format!("{k}\n"))?;
        let record = run_case(&capture, base, args.seed, index, bound)?;
        writeln!(stdout, "{RECORD_PREFIX}{}", serde_json::to_string(&record)?)?;
        stdout.flush()?;
        if matches!(record.outcome, Outcome::Hung(_)) {
            // The hung case's thread cannot be stopped but with the process.
            std::process::exit(HANG_EXIT);
        }
    }
    Ok(())
}

/// `--case ID`: makes the case's mutant, writes it to `out/cases/`, runs it here and prints
/// what it did.
fn run_one(id: &CaseId, bases: &[Base], out: &Path, timeout_ms: u64) -> Result<()> {
    let base = bases.iter().find(|b| b.name == id.base).ok_or_else(|| {
        let names: Vec<&str> = bases.iter().map(|b| b.name.as_str()).collect();
        format!("no base `{}` (bases: {})", id.base, names.join(", "))
    })?;
    let cases = out.join("cases");
    std::fs::create_dir_all(&cases)?;
    let file = cases.join(format!("{}-{}-{}.ron", id.base, id.seed, id.index));
    std::fs::write(&file, mutant(&base.text, id.seed, id.index).text)?;
    let capture = PanicCapture::install();
    let record = run_case(&capture, base, id.seed, id.index, Duration::from_millis(timeout_ms))?;
    drop(capture);
    let command = match base.target {
        Target::Check => "check",
        Target::Resume => "resume",
    };
    println!("case {id} ({command}): {}", detail(&record.outcome));
    for m in &record.mutations {
        println!("  {m}");
    }
    println!("mutant written to {} (`grainbond {command}` it)", file.display());
    Ok(())
}

/// The Markdown report: conditions, one table per target, distinct failures, frequent refusals
/// and every failing case.
fn report(args: &FuzzArgs, sections: &[(BatchTarget, Vec<Record>)], took: Duration, workspace: &Path) -> String {
    let machine = Machine::describe(workspace);
    let mut out = String::from("# Fuzz report\n\n");
    let _ = writeln!(
        out,
        "`cargo xtask fuzz --scenes {} --checkpoints {} --seed {} --timeout-ms {}` at commit {}, {} \
         ({} CPUs, load {}): {:.0} s.\n",
        args.scenes,
        args.checkpoints,
        args.seed,
        args.timeout_ms,
        machine.commit,
        machine.date_utc,
        machine.nproc,
        machine.load_average,
        took.as_secs_f64()
    );
    for (target, records) in sections {
        let _ = writeln!(out, "## {target:?}\n\n{}", outcome_table(records));
        let _ = writeln!(out, "### Distinct failures\n\n{}", or_none(failure_list(records)));
        let _ = writeln!(out, "### Most frequent refusals\n\n{}", or_none(frequent_refusals(records, 15)));
        let failing: String = records
            .iter()
            .filter(|r| r.outcome.class().is_failure())
            .map(|r| format!("- `{}`: {} ({})\n", r.id, detail(&r.outcome), r.mutations.join("; ")))
            .collect();
        let _ = writeln!(out, "### Every failing case\n\n{}", or_none(failing));
    }
    out
}

/// `list`, or "None." if it is empty.
fn or_none(list: String) -> String {
    if list.is_empty() { "None.\n".to_string() } else { list }
}
