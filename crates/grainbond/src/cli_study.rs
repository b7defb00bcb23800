//! The options `grainbond sweep` and `grainbond calibrate` share: how their runs go.

use clap::Args;
use grainbond::sweep::StudyOptions;
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;
use std::time::Duration;

/// How a study's runs go.
#[derive(Args)]
pub struct StudyArgs {
    /// Runs at once (each on one thread; their outputs are bitwise the same whatever this is,
    /// wall times aside); default: one a CPU.
    #[arg(long, value_name = "N")]
    jobs: Option<usize>,
    /// Take a folder that holds another study (a sweep or a calibration of other arguments),
    /// removing that study's own files (its definition and tables, plots, the runs' outputs)
    /// first; nothing else is touched.
    #[arg(long)]
    force: bool,
    /// Wall-clock seconds between two checkpoints of each run (0: only the scene's own).
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0)]
    checkpoint_every: f64,
    /// No progress lines on stderr.
    #[arg(long)]
    pub quiet: bool,
}

impl StudyArgs {
    /// The options, the runs stopped once `stop` holds a signal; 0 jobs and a checkpoint
    /// interval that is not a number of seconds are refused.
    pub fn options(&self, stop: Arc<AtomicUsize>) -> Result<StudyOptions, String> {
        let every = self.checkpoint_every;
        if !(every >= 0.0 && every.is_finite()) {
            return Err(format!("--checkpoint-every: {every} is not a number of seconds (accepted: 0 or more)"));
        }
        if self.jobs == Some(0) {
            return Err("--jobs: 0 runs at once (accepted: 1 or more)".into());
        }
        Ok(StudyOptions {
            jobs: self.jobs,
            force: self.force,
            stop: Some(stop),
            progress: !self.quiet,
            checkpoint_every: (every > 0.0).then(|| Duration::from_secs_f64(every)),
        })
    }
}
