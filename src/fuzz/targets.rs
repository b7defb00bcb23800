//! The two commands under fuzz, in process: what `grainbond check` and `grainbond resume` do
//! with a text, returning what they would print (`Ok`) or their refusal (`Err`). Each bounds
//! its own work (the dry run of `check`, the steps of `resume`); the harness bounds the wall
//! time besides.

use grainbond::{CheckOptions, Checkpoint, RunControl, RunError, StopReason, check_scene as check, resume_with};
use grainbond_scene::Scene;
use std::time::Duration;

/// The file name refusals quote.
const MUTANT_FILE: &str = "mutant.ron";

/// The most steps of `check`'s dry run: the pour of the built-in scene takes some 48,000, so
/// mutants of it are judged on the configuration reached, as `--dry-run-steps` does.
const DRY_RUN_STEPS: u64 = 200;

/// The most steps a resumed mutant takes; beyond them it stops as a signal would stop it.
const RESUME_STEPS: u64 = 20_000;

/// `grainbond check` on a scene text: the lines it prints, or the reason it refuses the scene.
pub fn check_scene(text: &str) -> Result<String, String> {
    let scene = Scene::from_ron(text, MUTANT_FILE).map_err(|e| e.to_string())?;
    let options =
        CheckOptions { dry_run_steps: Some(DRY_RUN_STEPS), speed_sample: Duration::ZERO, ..CheckOptions::default() };
    let report = check(&scene, &options).map_err(|e| format!("REFUSED: {e}"))?;
    Ok(report.lines(&scene))
}

/// `grainbond resume` on a checkpoint text, writing no files: the lines it prints (where it
/// resumes, the run's summary; a run stopped at `RESUME_STEPS` says so), or the reason it
/// refuses the checkpoint or stops the run.
pub fn resume_checkpoint(text: &str) -> Result<String, String> {
    let checkpoint = Checkpoint::from_ron(text, MUTANT_FILE).map_err(|e| e.to_string())?;
    let mut out = format!(
        "resuming {} at step {} (t = {:.4e} s) from {MUTANT_FILE}\n",
        checkpoint.scene.name, checkpoint.world.step, checkpoint.world.time
    );
    let control = RunControl { max_steps: Some(RESUME_STEPS), ..RunControl::default() };
    match resume_with(checkpoint, None, &control) {
        Ok(outcome) => out.push_str(&outcome.summary.to_string()),
        Err(stopped @ RunError::Stopped { reason: StopReason::StepLimit(_), .. }) => {
            out.push_str(&format!("{stopped}\n"));
        }
        Err(error) => return Err(error.to_string()),
    }
    Ok(out)
}
