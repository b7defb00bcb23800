//! Runs the scenes of the lab check in `runs/lab/<label>/`, as the other checks do: a finished
//! run of the same engine state and scene is reused (its record read back). A scene whose first
//! stages are another's (the pour and bonding of a sample, shared by the runs at several rates
//! or confinements) continues from the final checkpoint of that preparation, run once.

use crate::Result;
use crate::validate::Context;
use crate::validate::cache;
use grainbond::{Checkpoint, ProgressMode, RunControl, RunOutcome, resume_with, run_scene_with};
use grainbond_scene::{OutputSettings, Scene};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::PathBuf;

/// The outputs of every lab run: a final checkpoint (a preparation's continues from it), no
/// plots or snapshots.
pub fn lab_output() -> OutputSettings {
    OutputSettings { final_checkpoint: true, plot: false, ..OutputSettings::default() }
}

/// The folder a run `label` of the check runs in.
fn run_dir(ctx: &Context, label: &str) -> PathBuf {
    ctx.out.join("runs").join(ctx.check_name()).join(label)
}

/// The run's key for this engine state, `version` of its record and what it runs.
fn key(ctx: &Context, what: &impl Serialize) -> Result<Option<String>> {
    ctx.engine_key.as_deref().map(|k| cache::run_key(k, what)).transpose()
}

/// Whether `dir` holds a run of `key` this invocation may reuse (with `--fresh`, only its own).
fn reusable(ctx: &Context, dir: &PathBuf, key: Option<&str>) -> bool {
    let fresh_enough = !ctx.fresh || ctx.ran.borrow().contains(dir);
    key.is_some_and(|k| fresh_enough && cache::matches(dir, k))
}

/// The final checkpoint of `prep` (a scene of the first stages of others), run as `label` once
/// per engine state and scene.
pub fn prepared(ctx: &Context, label: &str, prep: &Scene) -> Result<PathBuf> {
    let dir = run_dir(ctx, label);
    let key = key(ctx, prep)?;
    let checkpoint = dir.join("checkpoint.ron");
    if reusable(ctx, &dir, key.as_deref()) && checkpoint.is_file() {
        ctx.progress(format!("{label}: reusing the prepared sample in {}", dir.display()));
        return Ok(checkpoint);
    }
    ctx.progress(format!("{label}: preparing the sample"));
    cache::claim(&dir, key.as_deref())?;
    let outcome = run_scene_with(prep, Some(&dir), &shown())?;
    ctx.ran.borrow_mut().insert(dir);
    ctx.progress(format!("{label}: prepared ({} steps, {:.0} s)", outcome.summary.steps, outcome.summary.wall_time_s));
    Ok(checkpoint)
}

/// Runs `scene` as `label` (from the start, or on from the checkpoint `from` of its first
/// stages' preparation) and derives its record with `derive`, stored as `record.json`; or reads
/// the record of a finished run of the same engine state, scene and record `version`.
pub fn cached<R: Serialize + DeserializeOwned>(
    ctx: &Context,
    label: &str,
    scene: &Scene,
    from: Option<&PathBuf>,
    version: u32,
    derive: impl FnOnce(&RunOutcome) -> Result<R>,
) -> Result<R> {
    let dir = run_dir(ctx, label);
    let key = key(ctx, &(version, scene))?;
    let record = dir.join("record.json");
    if reusable(ctx, &dir, key.as_deref())
        && let Some(r) = std::fs::read_to_string(&record).ok().and_then(|t| serde_json::from_str::<R>(&t).ok())
    {
        ctx.progress(format!("{label}: reusing the finished run in {}", dir.display()));
        return Ok(r);
    }
    ctx.progress(format!("{label}: running"));
    cache::claim(&dir, key.as_deref())?;
    let outcome = match from {
        Some(checkpoint) => {
            let mut c = Checkpoint::read(checkpoint)?;
            if c.scene.stages.len() > scene.stages.len() || c.scene.stages[..] != scene.stages[..c.scene.stages.len()] {
                return Err(
                    format!("{label}: the scene does not begin with the stages of {}", checkpoint.display()).into()
                );
            }
            c.scene = scene.clone();
            resume_with(c, Some(&dir), &shown())?
        }
        None => run_scene_with(scene, Some(&dir), &shown())?,
    };
    let r = derive(&outcome)?;
    grainbond_io::write_json(&record, &r)?;
    std::fs::remove_file(dir.join("checkpoint.ron")).ok();
    ctx.ran.borrow_mut().insert(dir);
    let last = outcome.summary.stages.last().map_or(String::new(), |s| s.note.clone());
    ctx.progress(format!("{label}: {last} ({} steps, {:.0} s)", outcome.summary.steps, outcome.summary.wall_time_s));
    Ok(r)
}

/// The lab runs show their progress (on a terminal, or every 5 s in a log).
fn shown() -> RunControl {
    RunControl { progress: ProgressMode::Shown, ..RunControl::default() }
}
