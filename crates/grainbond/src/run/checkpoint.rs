//! A whole run at one instant, as `checkpoint.ron` stores it, read back and checked; and how a
//! run is watched and stopped from outside.

use super::{CompressionCurve, CompressionResult, HoldResult, Progress, RunnerState};
use crate::error::RunError;
use crate::progress::ProgressMode;
use crate::record::Recorder;
use crate::traction::{LoadCurve, TractionResult};
use crate::world::World;
use grainbond_geom::math::Real;
use grainbond_scene::{Scene, Stage};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;
use std::time::Duration;

/// A whole run at one instant: `grainbond resume` continues from it to bitwise the same
/// results as the uninterrupted run. Random draws happen only when particles and bonds are
/// made, so no generator state is needed.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The file format's version.
    pub format: u32,
    /// The scene being run.
    pub scene: Scene,
    /// The state of the simulation.
    pub world: World,
    pub(super) runner: RunnerState,
}

/// The checkpoint format this build writes and reads.
pub(super) const CHECKPOINT_FORMAT: u32 = 2;

/// How a run is watched and stopped from outside; the default watches nothing and is quiet.
#[derive(Clone, Debug, Default)]
pub struct RunControl {
    /// Stops the run after the step it is in once it holds a value other than 0 (a signal
    /// handler sets it): the run writes `checkpoint.ron` and its partial outputs and returns
    /// [`RunError::Stopped`].
    pub stop: Option<Arc<AtomicUsize>>,
    /// Stops the run, as `stop` does, once this invocation has taken this many steps.
    pub max_steps: Option<u64>,
    /// Writes `checkpoint.ron` whenever this much wall-clock time has passed since the last
    /// one, so that a run killed outright can be resumed.
    pub checkpoint_every: Option<Duration>,
    /// Whether progress is reported on stderr.
    pub progress: ProgressMode,
}

impl Checkpoint {
    /// Reads a checkpoint file and checks it ([`Checkpoint::from_ron`]).
    pub fn read(path: &Path) -> Result<Checkpoint, RunError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| grainbond_scene::SceneError::Read { file: file.clone(), reason: e.to_string() })?;
        Self::from_ron(&text, &file)
    }

    /// Reads a checkpoint from RON text (`file` names it in errors) and checks it as strictly
    /// as a scene: its format, its scene, the world against that scene (counts, materials,
    /// ids, groups, walls, interactions, a finite state) and where the run stands.
    pub fn from_ron(text: &str, file: &str) -> Result<Checkpoint, RunError> {
        let invalid = |field: &str, reason: String| -> RunError {
            grainbond_scene::SceneError::Invalid { file: file.to_string(), field: field.to_string(), reason }.into()
        };
        let mut checkpoint: Checkpoint =
            ron::from_str(text).map_err(|e| grainbond_scene::SceneError::parse(text, file, &e))?;
        if checkpoint.format != CHECKPOINT_FORMAT {
            let reason = format!("checkpoint format {} is not this build's {CHECKPOINT_FORMAT}", checkpoint.format);
            return Err(invalid("format", reason));
        }
        checkpoint.scene.set_source(format!("{file} (its scene)"));
        checkpoint.checked(file)
    }

    /// The checkpoint with `scene` in place of its own, checked against it as
    /// [`Checkpoint::from_ron`] checks (`file` names it in errors): a run of `scene` goes on
    /// from here. Meant for a scene whose stages so far are the checkpoint's own, and that
    /// differs only in what they do not read (a study's runs from their shared pour).
    pub(crate) fn with_scene(self, scene: Scene, file: &str) -> Result<Checkpoint, RunError> {
        Checkpoint { scene, ..self }.checked(file)
    }

    /// Where the run stands: the index of the stage in progress (the stages before it done).
    pub(crate) fn stage(&self) -> usize {
        self.runner.stage
    }

    /// Checks the scene, the world against it (counts, materials, ids, groups, walls,
    /// interactions, a finite state) and where the run stands.
    fn checked(mut self, file: &str) -> Result<Checkpoint, RunError> {
        let invalid = |field: &str, reason: String| -> RunError {
            grainbond_scene::SceneError::Invalid { file: file.to_string(), field: field.to_string(), reason }.into()
        };
        self.scene.validate()?;
        self.world.check_against(&self.scene).map_err(|(field, reason)| invalid(&field, reason))?;
        self.world.index_ids();
        self.check_runner().map_err(|(field, reason)| invalid(&field, reason))?;
        // The stability limit was judged where the run judges it; a resumed run goes on as
        // the uninterrupted one would.
        self.world.check_length(&self.scene, self.runner.stage)?;
        Ok(self)
    }

    /// Checks where the run stands against its scene and world.
    fn check_runner(&self) -> Result<(), (String, String)> {
        let (r, scene, world) = (&self.runner, &self.scene, &self.world);
        let refuse = |field: &str, reason: String| Err((format!("runner.{field}"), reason));
        let stages = scene.stages.len();
        if r.stage > stages || r.reports.len() != r.stage || !r.reports.iter().all(|s| s.end_time_s.is_finite()) {
            return refuse("stage", format!("stage {} with {} reports of {stages} stages", r.stage, r.reports.len()));
        }
        let stage = scene.stages.get(r.stage);
        let finite = |x: Real| x.is_finite();
        let matches = match (&r.progress, stage) {
            (Progress::Start, _) => true,
            // A run stage ends at most its duration from now (its steps are counted so).
            (Progress::Run { until }, Some(Stage::Run(run))) => finite(*until) && *until - world.time <= run.duration,
            (Progress::Settle { start }, Some(Stage::Settle(_))) => finite(*start) && *start <= world.time,
            (Progress::Load { start, origin, curve, .. }, Some(Stage::Load(_))) => {
                finite(*start) && *start <= world.time && origin.iter().all(|c| c.is_finite()) && curve.is_finite()
            }
            (Progress::Hold(holding), Some(Stage::Hold(_))) => holding.fits(world.time),
            (Progress::Compress(curve), Some(Stage::Compress(_))) => curve.is_finite(),
            _ => false,
        };
        if !matches {
            return refuse("progress", format!("does not fit stage {} or is not finite", r.stage));
        }
        if r.stage_first_step > world.step {
            return refuse("stage_first_step", format!("{} lies after step {}", r.stage_first_step, world.step));
        }
        let loads = scene.stages[..r.stage].iter().filter(|s| matches!(s, Stage::Load(_))).count();
        let finite_results =
            r.curves.iter().all(LoadCurve::is_finite) && r.traction.iter().all(TractionResult::is_finite);
        if r.curves.len() != loads || r.traction.len() != loads || !finite_results {
            return refuse("curves", format!("{} curves for {loads} load stages done", r.curves.len()));
        }
        let holds = scene.stages[..r.stage].iter().filter(|s| matches!(s, Stage::Hold(_))).count();
        if r.holds.len() != holds || !r.holds.iter().all(HoldResult::is_finite) {
            return refuse("holds", format!("{} results for {holds} hold stages done", r.holds.len()));
        }
        let compressions = scene.stages[..r.stage].iter().filter(|s| matches!(s, Stage::Compress(_))).count();
        let finite = r.compression_curves.iter().all(CompressionCurve::is_finite)
            && r.compressions.iter().all(CompressionResult::is_finite);
        if r.compression_curves.len() != compressions || r.compressions.len() != compressions || !finite {
            return refuse(
                "compressions",
                format!("{} results for {compressions} compression stages done", r.compressions.len()),
            );
        }
        let columns = Recorder::new(&scene.record.probes, scene.record.interval).table.columns().len();
        if let Some(k) = r.rows.iter().position(|row| row.len() != columns || !row.iter().all(|x| x.is_finite())) {
            return refuse(&format!("rows[{k}]"), format!("is not {columns} finite values"));
        }
        let times = [r.recorder_next_time, r.next_snapshot, r.watchdog.budget];
        if !times.iter().all(|t| t.is_finite()) || r.next_checkpoint.is_nan() || r.critical_time_step_s.is_nan() {
            return refuse("next_times", "the times of the next row, snapshot, checkpoint or the energy budget".into());
        }
        let frames = |entries: &[(Real, String)], kind: &str| {
            entries
                .iter()
                .enumerate()
                .all(|(k, (time, file))| time.is_finite() && *file == format!("{kind}_{k:05}.vtu"))
        };
        if !frames(&r.particle_snapshots, "particles") || !frames(&r.bond_snapshots, "bonds") {
            return refuse("particle_snapshots", "the ParaView frames are not the run's own files".into());
        }
        // Each wall's frames: some of the snapshots', in order, while the wall was there.
        let wall_frames = |k: usize, entries: &[(Real, String)]| {
            let mut snapshots = r.particle_snapshots.iter().enumerate();
            entries
                .iter()
                .all(|(time, file)| snapshots.any(|(n, (t, _))| t == time && *file == crate::output::wall_frame(k, n)))
        };
        let walls_fit = r.wall_snapshots.is_empty() || r.wall_snapshots.len() == scene.walls.len();
        if !walls_fit || !r.wall_snapshots.iter().enumerate().all(|(k, e)| wall_frames(k, e)) {
            return refuse("wall_snapshots", "the ParaView frames of the walls are not the run's own files".into());
        }
        Ok(())
    }
}
