//! Running a study's runs in parallel, each alone on a one-thread pool, the complete ones
//! skipped; for a sweep, its grid, then `sweep.csv` and the plots.

use super::error::SweepError;
use super::folder::{COMPLETE, Completion, SCENE, SweepDefinition, completion, prepare, run_dir};
use super::grid::{Sweep, SweepRun};
use crate::{
    Checkpoint, ProgressMode, RunControl, RunError, remove_run_outputs, remove_temporaries, resume_with, run_scene_with,
};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How the runs of a study (a sweep, a calibration) go.
#[derive(Clone, Debug)]
pub struct StudyOptions {
    /// Runs at once; default: one a CPU.
    pub jobs: Option<usize>,
    /// Take a folder that holds another study, removing that study's own files first.
    pub force: bool,
    /// Stops every run in progress after its step (with a checkpoint) and starts no more, once
    /// it holds a value other than 0 (a signal handler sets it).
    pub stop: Option<Arc<AtomicUsize>>,
    /// A line on stderr as each run starts and ends.
    pub progress: bool,
    /// Wall-clock time between two checkpoints of a run, so that a killed study resumes its
    /// runs where they were.
    pub checkpoint_every: Option<Duration>,
}

impl Default for StudyOptions {
    fn default() -> Self {
        StudyOptions {
            jobs: None,
            force: false,
            stop: None,
            progress: false,
            checkpoint_every: Some(Duration::from_secs(60)),
        }
    }
}

/// How a sweep runs.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// How its runs go.
    pub runs: StudyOptions,
    /// The summary quantities to plot against each axis (flattened names).
    pub plots: Vec<String>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            runs: StudyOptions::default(),
            plots: super::DEFAULT_PLOTS.iter().map(|s| s.to_string()).collect(),
        }
    }
}

/// Where a run stands after the sweep.
#[derive(Clone, Debug, PartialEq)]
pub enum RunStatus {
    /// Finished.
    Done,
    /// Finished on an error of the run itself (the watchdog, a refused time step): complete.
    Failed(String),
    /// Not complete: stopped from outside, not started, or kept from writing its outputs.
    Incomplete(String),
}

/// One run of the sweep as it ended.
#[derive(Clone, Debug)]
pub struct RunRecord {
    /// Its name (its folder under `runs/`).
    pub name: String,
    /// `(label, value)` of every field, as [`SweepRun::values`].
    pub values: Vec<(String, String)>,
    /// Its pour seed, when the sweep sets seeds.
    pub seed: Option<u64>,
    /// How it ended.
    pub status: RunStatus,
    /// Whether this invocation ran it (false: it was complete already).
    pub ran: bool,
    /// Its `summary.json`, where it wrote one, every number as the file spells it.
    pub summary: Option<serde_json::Value>,
}

impl RunRecord {
    /// The value of the field labelled `label`.
    pub fn value(&self, label: &str) -> Option<&String> {
        self.values.iter().find(|(l, _)| l == label).map(|(_, v)| v)
    }

    /// The number of its summary under a flattened name ([`flatten_numbers`](super::flatten_numbers)).
    pub fn number(&self, name: &str) -> Option<f64> {
        let summary = self.summary.as_ref()?;
        super::flatten_numbers(summary).into_iter().find(|(n, _)| n == name).map(|(_, x)| x)
    }
}

/// What a sweep did.
#[derive(Clone, Debug)]
pub struct SweepReport {
    /// Every run, in the grid's order.
    pub runs: Vec<RunRecord>,
    /// `sweep.csv`.
    pub table: PathBuf,
    /// The plots' stems (each an `.svg` and a `.png`).
    pub plots: Vec<PathBuf>,
    /// The signal that stopped the sweep, if one did.
    pub stopped: Option<usize>,
}

impl Sweep {
    /// Runs the grid into `out` (see the [module documentation](super)).
    pub fn run(&self, out: &Path, options: &SweepOptions) -> Result<SweepReport, SweepError> {
        prepare(out, &SweepDefinition::of(self), options.runs.force)?;
        let records = run_all(&self.runs, out, &options.runs);
        let table = out.join("sweep.csv");
        super::table::write(&table, &records)?;
        let plots = super::plots::write(&out.join("plots"), self, &records, &options.plots)?;
        Ok(SweepReport { runs: records, table, plots, stopped: stopped(&options.runs) })
    }
}

/// The signal that stopped the runs, if one did.
pub(crate) fn stopped(options: &StudyOptions) -> Option<usize> {
    options.stop.as_ref().map(|s| s.load(Ordering::Relaxed)).filter(|&s| s != 0)
}

/// Runs `runs` into `out/runs/`, `options.jobs` at once, each alone on a one-thread pool, the
/// complete ones skipped, each from its shared pour ([`super::pour`]) where it has one; returns
/// their records in the order of `runs`.
pub(crate) fn run_all(runs: &[SweepRun], out: &Path, options: &StudyOptions) -> Vec<RunRecord> {
    let incomplete: Vec<&SweepRun> = runs.iter().filter(|run| completion(out, run).is_none()).collect();
    super::pour::pour_all(&incomplete, out, options);
    let jobs = options.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    // Plain threads, each taking the next run: a rayon worker waiting on another pool would
    // take up more runs meanwhile, beyond `jobs`.
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let total = runs.len();
    let slots: Vec<Mutex<Option<RunRecord>>> = runs.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, total.max(1)) {
            scope.spawn(|| {
                loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let (Some(run), Some(slot)) = (runs.get(index), slots.get(index)) else { break };
                    let started = Instant::now();
                    let record = run_one(run, out, options);
                    let k = finished.fetch_add(1, Ordering::Relaxed) + 1;
                    if options.progress {
                        let took = if record.ran {
                            format!(" in {:.1} s", started.elapsed().as_secs_f64())
                        } else {
                            String::new()
                        };
                        eprintln!("  [{k}/{total}] {}: {}{took}", run.name, super::table::status_text(&record.status));
                    }
                    *slot.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(record);
                }
            });
        }
    });
    slots
        .into_iter()
        .zip(runs)
        .map(|(slot, run)| {
            slot.into_inner().unwrap_or_else(|poisoned| poisoned.into_inner()).unwrap_or_else(|| RunRecord {
                name: run.name.clone(),
                values: run.values.clone(),
                seed: run.seed,
                status: RunStatus::Incomplete("its worker thread ended early".into()),
                ran: false,
                summary: None,
            })
        })
        .collect()
}

/// Runs `run` unless it is complete, and reads its summary.
fn run_one(run: &SweepRun, out: &Path, options: &StudyOptions) -> RunRecord {
    let dir = run_dir(out, run);
    let (status, ran) = match completion(out, run) {
        Some(done) => (done.error.map_or(RunStatus::Done, RunStatus::Failed), false),
        None if stopped(options).is_some() => {
            (RunStatus::Incomplete("not started: the runs were stopped".into()), false)
        }
        None => {
            if options.progress {
                eprintln!("  {}: running", run.name);
            }
            (execute(run, out, &dir, options).unwrap_or_else(|e| RunStatus::Incomplete(e.to_string())), true)
        }
    };
    // Read exactly: serde_json's float reader may miss the last bit.
    let summary = std::fs::read_to_string(dir.join("summary.json")).ok().and_then(|t| super::json::read(&t).ok());
    RunRecord { name: run.name.clone(), values: run.values.clone(), seed: run.seed, status, ran, summary }
}

/// Runs `run` in `dir` on a pool of one thread: from its checkpoint where `dir` holds one of
/// the same scene, else from its pour where the study folder `out` holds it done, else afresh;
/// marks it complete unless it was stopped or could not write.
fn execute(run: &SweepRun, out: &Path, dir: &Path, options: &StudyOptions) -> Result<RunStatus, SweepError> {
    std::fs::create_dir_all(dir).map_err(|source| grainbond_io::IoError::Io { path: dir.to_path_buf(), source })?;
    remove_temporaries(dir)?;
    let control = RunControl {
        stop: options.stop.clone(),
        checkpoint_every: options.checkpoint_every,
        progress: ProgressMode::Quiet,
        max_steps: None,
    };
    let checkpoint = dir.join("checkpoint.ron");
    let mut resumable = checkpoint
        .is_file()
        .then(|| Checkpoint::read(&checkpoint).ok())
        .flatten()
        .filter(|c| c.scene == run.scene && dir.join(SCENE).is_file());
    if resumable.is_none() {
        remove_run_outputs(dir)?;
        grainbond_io::write_atomically(&dir.join(SCENE), |w| w.write_all(run.text.as_bytes()))?;
        // A pour that does not serve leaves the run to pour on its own, to the same bits.
        resumable = super::pour::start_from_pour(run, out, dir).ok().flatten();
        if resumable.is_none() {
            remove_run_outputs(dir)?;
        }
    }
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().map_err(|e| SweepError::Threads(e.to_string()))?;
    let result = one.install(|| match resumable {
        Some(checkpoint) => resume_with(checkpoint, Some(dir), &control),
        None => run_scene_with(&run.scene, Some(dir), &control),
    });
    let error = match result {
        Ok(_) => None,
        Err(e @ (RunError::Stopped { .. } | RunError::Output(_))) => return Ok(RunStatus::Incomplete(e.to_string())),
        Err(e) => Some(e.to_string()),
    };
    let record = Completion::new(run, error.clone());
    grainbond_io::write_json(&dir.join(COMPLETE), &record)?;
    Ok(error.map_or(RunStatus::Done, RunStatus::Failed))
}
