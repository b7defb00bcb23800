//! The `grainbond` command line.

// A panic is no answer to bad input: errors are returned, and the few invariants left
// carry their reason (`#[expect(clippy::expect_used, reason = ...)]`).
#![deny(clippy::unwrap_used, clippy::expect_used)]

mod cli_calibrate;
mod cli_example;
mod cli_export;
mod cli_study;
mod cli_sweep;

use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand};
use grainbond::{
    AwakeWorkers, CheckOptions, Checkpoint, ProgressMode, RunControl, RunError, StopReason, check_scene, resume_with,
    run_scene_with,
};
use grainbond_scene::Scene;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;
use std::time::Duration;

/// grainbond: discrete element simulation of cemented granular materials.
#[derive(Parser)]
#[command(version, about, long_about = None, after_help = SCENES_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// What `--help` says of scene files.
const SCENES_HELP: &str = "A scene file (RON, `//` comments allowed) is the whole experiment: materials, particles, \
walls, time step, what is recorded, which files are written and the stages run in order (Run, Settle, Bond, Assign, \
Remove, Load, Hold). docs/scenes.md is its reference: every field with its unit, default and accepted range. \
`grainbond example` lists the built-in tests; `grainbond example NAME --out FILE` writes one, commented, to start \
a new test from; `grainbond check FILE` judges it.";

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write its results into the output folder: series.csv, summary.json,
    /// broken_bonds.csv, force.svg/png of load stages, ParaView files if the scene asks, and
    /// checkpoint.ron. Without a scene, runs the built-in hourglass traction test
    /// (data/scenes/hourglass.ron). Ctrl-C (SIGINT) or SIGTERM stops it after the step in
    /// progress with a checkpoint and the partial results (exit status 130 or 143).
    Run {
        /// The scene file (RON); omit it for the built-in hourglass traction test.
        scene: Option<PathBuf>,
        /// Output folder (created if missing).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        #[command(flatten)]
        options: RunOptions,
    },
    /// Continue a run from its checkpoint (checkpoint.ron) to bitwise the same results as an
    /// uninterrupted run; writes into the checkpoint's folder unless --out says otherwise.
    Resume {
        /// The checkpoint file.
        checkpoint: PathBuf,
        /// Output folder; default: the checkpoint's folder.
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        options: RunOptions,
    },
    /// Check a scene and give the verdict `run` will give, without writing anything: particle
    /// count, masses, the critical and the chosen time step at the start and, after a dry run
    /// of the stages up to the Bond stage (the pour of a packing, say), on the bonds it makes;
    /// then the number of steps and the wall time of the run, at most. Exits non-zero where
    /// `run` would refuse.
    Check {
        /// The scene file (RON).
        scene: PathBuf,
        /// No dry run: judge the bonded step on bonds made on the initial configuration (an
        /// estimate where the particles move before the Bond stage).
        #[arg(long)]
        quick: bool,
        /// Stop the dry run after this many steps and judge the bonded step on the
        /// configuration reached (an estimate).
        #[arg(long, value_name = "STEPS")]
        dry_run_steps: Option<u64>,
        /// No progress lines on stderr.
        #[arg(long)]
        quiet: bool,
        #[command(flatten)]
        workers: Workers,
    },
    /// Export a scene's bonded state: its stages up to and including its Bond stage run dry (as
    /// `check` runs them), then the particles and bonds written into DIR, as CSV tables the
    /// scene importers read (--csv: particles.csv, bonds.csv) or as a LAMMPS run (--lammps:
    /// sample.data, coeffs.in and the input script in.sample, whose opening comment states the
    /// mapping and where the codes differ).
    Export(cli_export::ExportArgs),
    /// Run a scene over a grid of values of its fields, a parametric study: every combination
    /// of the --set values (and --seeds), the runs in parallel, each on one thread, into
    /// --out: the runs' outputs in runs/<name>/, one row per run in sweep.csv (its values and
    /// every number of its summary.json), the main quantities plotted against each swept
    /// field in plots/. Runs that differ only in the bond material or the stages from the
    /// first Bond stage on share their pour: it runs once into pours/<hash>/ and each run
    /// continues from it (bitwise the run alone). Every path and value is checked before
    /// anything runs. Interrupted
    /// (Ctrl-C stops the runs in progress with checkpoints) and run again with the same
    /// arguments, it redoes only the runs that are not complete.
    Sweep(cli_sweep::SweepArgs),
    /// Back-analyse the bond strength: search the C of the Bond stage's material
    /// (FromStrength thresholds) at which the mean sigma_M of the Load stage over the pour seeds
    /// reaches --target-kpa. The first evaluation is the scene's own C, the first guess scales
    /// it by the missing factor, then secant steps until the target is bracketed and regula
    /// falsi (Illinois) until it is within --tolerance. At strength C the pull's Driven
    /// velocity and the Load end's travels are scaled by C over the scene's own strength, so
    /// that every evaluation pulls at the scene's own dimensionless rate (v sqrt(k m)/C): the
    /// scene's rate is taken as given (to calibrate at another rate, change the scene's Driven
    /// velocity and its travel limit). Each seed's pour (the stages before the Bond stage) runs
    /// once into pours/<hash>/; each evaluation continues it once per seed, in parallel, each
    /// run on one thread (bitwise the same whatever --jobs). Prints each
    /// evaluation as it ends and the answer; interrupted and run again, it continues.
    Calibrate(cli_calibrate::CalibrateArgs),
    /// Print the commented scene file of a built-in test (`grainbond example hourglass`), or
    /// write it to --out: a starting point for a new test, each section explained
    /// (docs/scenes.md is the reference of every field). Without a name, lists the tests.
    Example(cli_example::ExampleArgs),
}

/// How the idle worker threads wait.
#[derive(Args)]
struct Workers {
    /// Keep every idle worker thread polling for work through the run instead of sleeping
    /// between the joins of a step (`grainbond::AwakeWorkers`): a join never waits for a
    /// thread to wake, but every CPU of the pool stays busy for the whole run, taken from other
    /// work. Measured on the built-in hourglass test, 2 threads, a 2-core machine shared with
    /// other work: no gain beyond the runs' spread (median 17.0 s against 16.5 s sleeping, runs
    /// from 16.1 to 17.5 s), for 19.4 s of CPU time against 16.7 s (up to 29.4 s). The results
    /// are bitwise the same either way.
    #[arg(long)]
    spin_workers: bool,
}

impl Workers {
    /// Runs `job` in a rayon pool of the default size (`RAYON_NUM_THREADS`, or a thread a
    /// CPU). Its idle workers sleep, as rayon's do, unless `--spin-workers`: spinning ones
    /// answer a join within microseconds but keep every CPU of the pool busy for the whole run,
    /// CPUs that a shared node or a laptop needs for other work.
    fn run_in_pool<T: Send>(&self, job: impl FnOnce() -> T + Send) -> Result<T, String> {
        let pool =
            rayon::ThreadPoolBuilder::new().build().map_err(|e| format!("cannot start the worker threads: {e}"))?;
        Ok(if self.spin_workers { AwakeWorkers::install(&pool, job) } else { pool.install(job) })
    }
}

/// The options of a run and a resume.
#[derive(Args)]
struct RunOptions {
    /// Write into an output folder that holds another run's outputs, removing those first
    /// (grainbond's own files only: summary.json, series.csv, broken_bonds.csv,
    /// checkpoint.ron, force*.svg/png, vtk/*.pvd/vtu; nothing else is touched).
    #[arg(long)]
    force: bool,
    /// No progress lines on stderr (by default: a line redrawn on a terminal, a plain line
    /// every 5 s elsewhere).
    #[arg(long)]
    quiet: bool,
    /// Wall-clock seconds between two checkpoints, so that a killed run can be resumed
    /// (0: only the scene's own checkpoints).
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0)]
    checkpoint_every: f64,
    #[command(flatten)]
    workers: Workers,
}

impl RunOptions {
    fn progress(&self) -> ProgressMode {
        if self.quiet { ProgressMode::Quiet } else { ProgressMode::Shown }
    }

    /// The run's control, stopped by SIGINT and SIGTERM.
    fn control(&self) -> Result<RunControl, String> {
        let every = self.checkpoint_every;
        if !(every >= 0.0 && every.is_finite()) {
            return Err(format!("--checkpoint-every: {every} is not a number of seconds (accepted: 0 or more)"));
        }
        Ok(RunControl {
            stop: Some(stop_on_signals()?),
            checkpoint_every: (every > 0.0).then(|| Duration::from_secs_f64(every)),
            progress: self.progress(),
            ..RunControl::default()
        })
    }
}

/// A flag that SIGINT sets to 2 and SIGTERM to 15.
fn stop_on_signals() -> Result<Arc<AtomicUsize>, String> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let stop = Arc::new(AtomicUsize::new(0));
    for signal in [SIGINT, SIGTERM] {
        signal_hook::flag::register_usize(signal, Arc::clone(&stop), signal as usize)
            .map_err(|e| format!("cannot watch for signal {signal}: {e}"))?;
    }
    Ok(stop)
}

/// Why the command failed: its message and exit status.
struct Failure {
    message: String,
    status: u8,
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure { message, status: 1 }
    }
}

fn main() -> ExitCode {
    let matches = Cli::command().get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    let result = match cli.command {
        Command::Run { scene, out, options } => run(scene.as_deref(), &out, &options),
        Command::Check { scene, quick, dry_run_steps, quiet, workers } => {
            let progress = if quiet { ProgressMode::Quiet } else { ProgressMode::Shown };
            let dry_run_steps = if quick { Some(0) } else { dry_run_steps };
            let options = CheckOptions { dry_run_steps, progress, ..CheckOptions::default() };
            check(&scene, &options, &workers).map_err(Failure::from)
        }
        Command::Resume { checkpoint, out, options } => resume_run(&checkpoint, out.as_deref(), &options),
        Command::Export(args) => cli_export::export(&args).map_err(Failure::from),
        Command::Sweep(args) => stop_on_signals().map_err(Failure::from).and_then(|stop| {
            let matches = matches.subcommand_matches("sweep").unwrap_or(&matches);
            cli_sweep::sweep(&args, matches, stop).map_err(|(message, status)| Failure { message, status })
        }),
        Command::Calibrate(args) => stop_on_signals().map_err(Failure::from).and_then(|stop| {
            cli_calibrate::calibrate(&args, stop).map_err(|(message, status)| Failure { message, status })
        }),
        Command::Example(args) => cli_example::example(&args, say).map_err(Failure::from),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("error: {}", failure.message);
            ExitCode::from(failure.status)
        }
    }
}

/// The hourglass traction test the binary carries built in.
const BUILT_IN_HOURGLASS: &str = cli_example::HOURGLASS;
const BUILT_IN_NAME: &str = "the built-in data/scenes/hourglass.ron";

fn run(path: Option<&Path>, out: &Path, options: &RunOptions) -> Result<(), Failure> {
    let scene = match path {
        Some(path) => Scene::from_file(path),
        None => Scene::from_ron(BUILT_IN_HOURGLASS, BUILT_IN_NAME),
    }
    .map_err(|e| e.to_string())?;
    let control = options.control()?;
    grainbond::prepare_output(out, options.force, None)?;
    say(format_args!("running {} ({}) into {}\n", scene.name, scene.source(), out.display()));
    let outcome = options.workers.run_in_pool(|| run_scene_with(&scene, Some(out), &control))?;
    finish(outcome, out)
}

fn resume_run(path: &Path, out: Option<&Path>, options: &RunOptions) -> Result<(), Failure> {
    let checkpoint = Checkpoint::read(path).map_err(|e| e.to_string())?;
    let home = path.parent().map_or_else(|| PathBuf::from("."), PathBuf::from);
    let home = if home.as_os_str().is_empty() { PathBuf::from(".") } else { home };
    let out = out.map_or_else(|| home.clone(), Path::to_path_buf);
    let control = options.control()?;
    grainbond::prepare_output(&out, options.force, Some(&home))?;
    say(format_args!(
        "resuming {} at step {} (t = {:.4e} s) from {} into {}\n",
        checkpoint.scene.name,
        checkpoint.world.step,
        checkpoint.world.time,
        path.display(),
        out.display()
    ));
    let outcome = options.workers.run_in_pool(|| resume_with(checkpoint, Some(&out), &control))?;
    finish(outcome, &out)
}

/// Reports a run's end; a stopped run's exit status is that of a process the signal ended.
fn finish(outcome: Result<grainbond::RunOutcome, RunError>, out: &Path) -> Result<(), Failure> {
    let written = out.join("summary.json").is_file();
    match outcome {
        Ok(outcome) => {
            report(&outcome.summary, out);
            Ok(())
        }
        Err(error @ RunError::Stopped { .. }) => {
            let checkpoint = out.join("checkpoint.ron");
            // A shell reports a process a signal ended as 128 plus the signal.
            let status = match error {
                RunError::Stopped { reason: StopReason::Signal(signal), .. } => 128 + signal.min(127) as u8,
                _ => 1,
            };
            Err(Failure {
                message: format!(
                    "{error}; partial results and a checkpoint in {}: continue with `grainbond resume {}`",
                    out.display(),
                    checkpoint.display()
                ),
                status,
            })
        }
        Err(error) if written => Err(format!("{error} (partial results in {})", out.display()).into()),
        Err(error) => Err(error.to_string().into()),
    }
}

fn report(summary: &grainbond::Summary, out: &Path) {
    say(format_args!("{summary}wrote the results into {}\n", out.display()));
}

/// Writes `text` to stdout. The messages there only tell what the files hold: a reader that
/// went away (`grainbond run | head -1`, a closed pipe) must not stop the run, so a failed
/// write is dropped where `print!` would panic.
fn say(text: std::fmt::Arguments) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_fmt(text);
}

/// Checks a scene; its dry run, which times the steps for the run's wall time, waits as the run
/// will (`workers`).
fn check(path: &Path, options: &CheckOptions, workers: &Workers) -> Result<(), String> {
    let scene = Scene::from_file(path).map_err(|e| e.to_string())?;
    let report = workers.run_in_pool(|| check_scene(&scene, options))?.map_err(|e| format!("REFUSED: {e}"))?;
    say(format_args!("{}", report.lines(&scene)));
    Ok(())
}
