//! Running a scene's stages, with the watchdog, and writing its outputs.

use crate::error::{RunError, StopReason};
use crate::output::{Snapshots, write_broken_bonds, write_force_plot};
use crate::progress::ProgressMode;
use crate::record::Recorder;
use crate::run_length::{RunLength, stage_name};
use crate::traction::{LoadCurve, TractionResult};
use crate::world::World;
use grainbond_bond::BrokenCounts;
use grainbond_geom::math::Real;
use grainbond_geom::math::Vector;
use grainbond_io::IoError;
use grainbond_scene::{BondStage, LoadEnd, LoadStage, Probe, Scene, SettleStage, Stage};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Steps between two watchdog checks (and settling checks).
const CHECK_INTERVAL: u64 = 10;
/// The kinetic energy may not exceed this multiple of the energy the system received.
const RUNAWAY_FACTOR: Real = 10.0;

/// How one stage went.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StageReport {
    /// `stages[k] (Kind)`.
    pub stage: String,
    /// Simulated time at its end (s).
    pub end_time_s: Real,
    /// Steps it took.
    pub steps: u64,
    /// What it did or found.
    pub note: String,
}

/// Bond counts of the run.
#[derive(Clone, Debug, Serialize)]
pub struct BondSummary {
    /// Bonds created by the `Bond` stage.
    pub created: usize,
    /// Bonds intact at the end.
    pub intact: usize,
    /// Bonds broken, by the mode that dominated `g`.
    pub broken: BrokenCounts,
}

/// What `summary.json` holds.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// The scene's name.
    pub scene: String,
    /// Number of particles.
    pub particles: usize,
    /// Time step (s).
    pub time_step_s: Real,
    /// Critical time step estimate at the start of the run (s), the same after a resume.
    pub critical_time_step_s: Real,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub simulated_time_s: Real,
    /// The step a resumed run continued from; `None` for a run from its start.
    pub resumed_from_step: Option<u64>,
    /// Steps taken by this invocation: `steps` less `resumed_from_step`.
    pub steps_timed: u64,
    /// Wall-clock time of this invocation's stepping (s): of the resumed part only after a resume.
    pub wall_time_s: Real,
    /// Particles times `steps_timed` per wall-clock second.
    pub particle_steps_per_second: Real,
    /// Kinetic energy of the free particles at the end (J).
    pub final_kinetic_energy_j: Real,
    /// One report per stage run.
    pub stages: Vec<StageReport>,
    /// Bond counts, once cohesion was activated.
    pub bonds: Option<BondSummary>,
    /// The result of each load stage.
    pub traction: Vec<TractionResult>,
    /// Free particles held because they left the scene's domain.
    pub particles_lost: usize,
    /// Things the user should know (a settle stage that hit its time limit, ...).
    pub warnings: Vec<String>,
    /// Why the run stopped early, if it did.
    pub error: Option<String>,
}

impl std::fmt::Display for Summary {
    /// The lines the command line prints after a run: steps and throughput, each load stage's
    /// result, the bonds, the warnings.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let timed = match self.resumed_from_step {
            Some(from) => format!(" ({} resumed from step {from})", self.steps_timed),
            None => String::new(),
        };
        writeln!(
            f,
            "{} particles, {} steps{timed} of {:.3e} s ({:.4e} s simulated) in {:.2} s: {:.3e} particle-steps/s",
            self.particles,
            self.steps,
            self.time_step_s,
            self.simulated_time_s,
            self.wall_time_s,
            self.particle_steps_per_second
        )?;
        for t in &self.traction {
            writeln!(
                f,
                "traction of `{}`: peak {:.4} N at {:.3e} m, residual {:.4} N, F_M {:.4} N{}",
                t.group,
                t.peak_force_n,
                t.displacement_at_peak_m,
                t.residual_force_n,
                t.strength_force_n,
                t.sigma_m_kpa.map_or(String::new(), |s| format!(", sigma_M {s:.2} kPa"))
            )?;
        }
        if let Some(b) = &self.bonds {
            writeln!(f, "bonds: {} created, {} intact, broken {:?}", b.created, b.intact, b.broken)?;
        }
        for w in &self.warnings {
            writeln!(f, "warning: {w}")?;
        }
        Ok(())
    }
}

/// A finished run: its summary, recorded series, load curves and final state.
#[derive(Debug)]
pub struct RunOutcome {
    /// The summary.
    pub summary: Summary,
    /// The recorded time series.
    pub recorder: Recorder,
    /// The force-displacement curve of each load stage.
    pub curves: Vec<LoadCurve>,
    /// The final state.
    pub world: World,
}

/// Guards against blow-ups: non-finite state, or kinetic energy beyond what the system
/// received (initial kinetic and elastic energy plus the work of gravity, driven particles
/// and moving walls).
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Watchdog {
    budget: Real,
    steps_since_check: u64,
}

impl Watchdog {
    fn new(world: &World) -> Self {
        Self { budget: world.kinetic_energy() + world.elastic_energy(), steps_since_check: 0 }
    }

    fn check(&mut self, world: &World) -> Result<(), RunError> {
        self.budget += world.input_power().abs() * world.dt * self.steps_since_check as Real;
        self.steps_since_check = 0;
        let kinetic = world.kinetic_energy();
        let diverged = |reason: String| RunError::Diverged { step: world.step, time: world.time, reason };
        if !kinetic.is_finite() || !world.state_is_finite() {
            return Err(diverged("non-finite positions or velocities".into()));
        }
        if kinetic > RUNAWAY_FACTOR * self.budget + Real::EPSILON {
            return Err(diverged(format!(
                "kinetic energy {kinetic:e} J exceeds {RUNAWAY_FACTOR} x the {:e} J the system received: the \
                 integration is unstable (time step too large?)",
                self.budget
            )));
        }
        Ok(())
    }
}

/// Where the stage in progress stands.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
enum Progress {
    /// Not started.
    #[default]
    Start,
    /// A run stage, until this time (s).
    Run { until: Real },
    /// A settle stage started at this time (s).
    Settle { start: Real },
    /// A load stage started at this time (s) with the group's displacement then (m).
    Load { start: Real, origin: Vector, curve: LoadCurve },
}

/// Everything of a run but the world, as a checkpoint stores it.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct RunnerState {
    /// Index of the stage in progress.
    stage: usize,
    progress: Progress,
    /// Step at which the stage in progress began.
    stage_first_step: u64,
    recorder_next_time: Real,
    rows: Vec<Vec<Real>>,
    watchdog: Watchdog,
    next_snapshot: Real,
    next_checkpoint: Real,
    particle_snapshots: Vec<(Real, String)>,
    bond_snapshots: Vec<(Real, String)>,
    reports: Vec<StageReport>,
    curves: Vec<LoadCurve>,
    traction: Vec<TractionResult>,
    warnings: Vec<String>,
    bonds_created: usize,
    /// Critical time step estimate at the start of the run (s).
    critical_time_step_s: Real,
}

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
    runner: RunnerState,
}

/// The checkpoint format this build writes and reads.
const CHECKPOINT_FORMAT: u32 = 2;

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
        checkpoint.scene.validate()?;
        checkpoint.world.check_against(&checkpoint.scene).map_err(|(field, reason)| invalid(&field, reason))?;
        checkpoint.check_runner().map_err(|(field, reason)| invalid(&field, reason))?;
        // The stability limit was judged where the run judges it; a resumed run goes on as
        // the uninterrupted one would.
        checkpoint.world.check_length(&checkpoint.scene, checkpoint.runner.stage)?;
        Ok(checkpoint)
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
            (Progress::Load { start, origin, curve }, Some(Stage::Load(_))) => {
                finite(*start) && *start <= world.time && origin.iter().all(|c| c.is_finite()) && curve.is_finite()
            }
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
        Ok(())
    }
}

/// Everything a run keeps besides the world.
struct Runner<'a> {
    scene: &'a Scene,
    out: Option<&'a Path>,
    control: &'a RunControl,
    progress: crate::progress::Progress,
    recorder: Recorder,
    snapshots: Option<Snapshots>,
    state: RunnerState,
    /// Steps taken by this invocation.
    steps_taken: u64,
    /// When the last checkpoint was written (or the run began).
    last_checkpoint: Instant,
}

impl Runner<'_> {
    /// One step with the watchdog, the probes, the snapshots and the checkpoints. The step's
    /// closing half kick is left to the next one ([`World::step_deferring_kick`]) unless one of
    /// them reads the velocities now.
    fn step(&mut self, world: &mut World) -> Result<(), RunError> {
        world.step_deferring_kick();
        self.steps_taken += 1;
        self.state.watchdog.steps_since_check += 1;
        let due = self.recorder.is_due(world);
        let check = due || self.state.watchdog.steps_since_check >= CHECK_INTERVAL;
        let snapshot = self.snapshot_is_due(world);
        let checkpoint =
            self.scene.output.checkpoint_interval.filter(|_| world.has_reached(self.state.next_checkpoint));
        // The wall clock is read at the watchdog's checks only.
        let timed = check && self.control.checkpoint_every.is_some_and(|every| self.last_checkpoint.elapsed() >= every);
        let stop = self.stop_reason();
        if check || snapshot || checkpoint.is_some() || timed || stop.is_some() {
            world.finish_kick();
        }
        if check {
            self.state.watchdog.check(world)?;
        }
        if due {
            self.recorder.sample(world, true)?;
        }
        if snapshot {
            self.write_snapshot(world)?;
        }
        self.progress.update(world.time, world.step);
        if let Some(interval) = checkpoint {
            self.state.next_checkpoint = world.time + interval;
        }
        if checkpoint.is_some() || timed || stop.is_some() {
            self.write_checkpoint(world)?;
        }
        match stop {
            Some(reason) => Err(RunError::Stopped { step: world.step, time: world.time, reason }),
            None => Ok(()),
        }
    }

    /// Why the run must stop after this step, if it must.
    fn stop_reason(&self) -> Option<StopReason> {
        if let Some(signal) = self.control.stop.as_ref().map(|s| s.load(Ordering::Relaxed)).filter(|&s| s != 0) {
            return Some(StopReason::Signal(signal));
        }
        self.control.max_steps.filter(|&most| self.steps_taken >= most).map(StopReason::StepLimit)
    }

    fn snapshot_is_due(&self, world: &World) -> bool {
        self.snapshots.is_some()
            && self.scene.output.vtk_interval.is_some()
            && world.has_reached(self.state.next_snapshot)
    }

    fn write_snapshot(&mut self, world: &World) -> Result<(), RunError> {
        if let (Some(snapshots), Some(interval)) = (&mut self.snapshots, self.scene.output.vtk_interval) {
            snapshots.write(world)?;
            self.state.next_snapshot = world.time + interval;
        }
        Ok(())
    }

    /// Writes `checkpoint.ron` into the output folder (atomically).
    fn write_checkpoint(&mut self, world: &World) -> Result<(), RunError> {
        let Some(dir) = self.out else {
            return Ok(());
        };
        (self.state.recorder_next_time, self.state.rows) = self.recorder.state();
        if let Some(snapshots) = &self.snapshots {
            (self.state.particle_snapshots, self.state.bond_snapshots) = snapshots.entries();
        }
        let checkpoint = Checkpoint {
            format: CHECKPOINT_FORMAT,
            scene: self.scene.clone(),
            world: world.clone(),
            runner: self.state.clone(),
        };
        let path = dir.join("checkpoint.ron");
        let text =
            ron::to_string(&checkpoint).map_err(|e| IoError::Invalid { path: path.clone(), reason: e.to_string() })?;
        grainbond_io::write_atomically(&path, |w| w.write_all(text.as_bytes()))?;
        self.last_checkpoint = Instant::now();
        Ok(())
    }

    /// Runs (or continues) stage `k`.
    fn run_stage(&mut self, k: usize, stage: &Stage, world: &mut World) -> Result<(), RunError> {
        let name = stage_name(k, stage);
        let failed = |reason: String| RunError::Stage { file: self.scene.source().into(), stage: name.clone(), reason };
        if matches!(self.state.progress, Progress::Start) {
            self.state.stage_first_step = world.step;
        }
        let latest_end = match stage {
            Stage::Run(run) => Some(run.duration),
            Stage::Settle(settle) => Some(settle.max_time),
            Stage::Load(load) => match load.until {
                LoadEnd::Time(t) => Some(t),
                LoadEnd::Displacement(d) | LoadEnd::Failure { max_displacement: d, .. } => {
                    world.group(&load.group).and_then(|g| world.group_velocity(g)).map(|v| d / v.norm())
                }
            },
            _ => None,
        };
        self.progress.start(&name, latest_end.map(|d| (world.time, world.time + d)), world.step);
        let note = match stage {
            Stage::Run(run) => {
                if matches!(self.state.progress, Progress::Start) {
                    self.state.progress = Progress::Run { until: world.time + run.duration };
                }
                while let Progress::Run { until } = self.state.progress
                    && !world.has_reached(until)
                {
                    self.step(world)?;
                }
                format!("ran {} s", run.duration)
            }
            Stage::Settle(settle) => self.settle(world, settle, &name)?,
            Stage::Bond(bond) => {
                let (count, _) = bond_stage(self.scene, k, bond, world)?;
                self.state.bonds_created = count;
                let z = world.coordination();
                let mean = z.iter().sum::<usize>() as Real / z.len().max(1) as Real;
                format!("{count} bonds, mean coordination {mean:.2}, time step {:.4e} s", world.dt)
            }
            Stage::Assign(assign) => {
                let mut members = world.select(&assign.select).map_err(&failed)?;
                for excluded in &assign.exclude {
                    let group = world.group(excluded).ok_or_else(|| failed(format!("no group `{excluded}`")))?;
                    members.retain(|i| group.members.binary_search(i).is_err());
                }
                if let Some(motion) = assign.motion {
                    world.set_motion(&members, motion.motion());
                }
                let note = format!("{} particles in `{}`", members.len(), assign.group);
                world.assign_group(&assign.group, members);
                note
            }
            Stage::Remove(remove) => {
                world.remove_walls(&remove.walls);
                format!("removed {}", remove.walls.join(", "))
            }
            Stage::Load(load) => self.load(world, load, &name)?,
        };
        world.finish_kick();
        self.progress.finish();
        let steps = world.step - self.state.stage_first_step;
        self.state.reports.push(StageReport { stage: name, end_time_s: world.time, steps, note });
        self.state.progress = Progress::Start;
        self.state.stage = k + 1;
        Ok(())
    }

    fn settle(&mut self, world: &mut World, settle: &SettleStage, name: &str) -> Result<String, RunError> {
        if matches!(self.state.progress, Progress::Start) {
            self.state.progress = Progress::Settle { start: world.time };
        }
        let Progress::Settle { start } = self.state.progress else { return Err(mismatched(self.scene, name)) };
        let per_particle = |world: &World| world.kinetic_energy() / world.particles.free_count().max(1) as Real;
        // Check, then step: a run resumed from a checkpoint written after a step makes the
        // same checks.
        loop {
            let elapsed = world.time - start;
            if world.step.is_multiple_of(CHECK_INTERVAL) && elapsed >= settle.min_time {
                world.finish_kick();
                let energy = per_particle(world);
                if energy < settle.kinetic_energy_per_particle {
                    return Ok(format!("settled after {elapsed:.4} s ({energy:.3e} J per particle)"));
                }
            }
            if elapsed >= settle.max_time {
                world.finish_kick();
                let energy = per_particle(world);
                self.state.warnings.push(format!(
                    "{name}: not settled after max_time = {} s ({energy:.3e} J per particle, threshold {:.3e})",
                    settle.max_time, settle.kinetic_energy_per_particle
                ));
                return Ok(format!("stopped at max_time, {energy:.3e} J per particle"));
            }
            self.step(world)?;
        }
    }

    fn load(&mut self, world: &mut World, load: &LoadStage, name: &str) -> Result<String, RunError> {
        let group = world
            .group(&load.group)
            .ok_or_else(|| RunError::Stage {
                file: self.scene.source().into(),
                stage: name.to_string(),
                reason: format!("no group `{}` has been made", load.group),
            })?
            .clone();
        let velocity = world.group_velocity(&group).filter(|v| v.norm() > 0.0).ok_or_else(|| RunError::Stage {
            file: self.scene.source().into(),
            stage: name.to_string(),
            reason: format!("the group `{}` is empty or not driven", load.group),
        })?;
        let direction = velocity.normalize();
        let drop_fraction = match load.until {
            LoadEnd::Failure { drop_fraction, .. } => Some(drop_fraction),
            _ => None,
        };
        if matches!(self.state.progress, Progress::Start) {
            let origin = world.group_displacement(&group);
            self.state.progress = Progress::Load { start: world.time, origin, curve: LoadCurve::default() };
        }
        loop {
            let Progress::Load { start, origin, curve } = &mut self.state.progress else {
                return Err(mismatched(self.scene, name));
            };
            let displacement = (world.group_displacement(&group) - *origin).dot(&direction);
            let time = world.time - *start;
            curve.push(displacement, time, world.group_force(&group).dot(&direction), drop_fraction);
            if curve.finished(&load.until, displacement, time) {
                break;
            }
            self.step(world)?;
        }
        let Progress::Load { curve, .. } = std::mem::take(&mut self.state.progress) else {
            return Err(mismatched(self.scene, name));
        };
        let result = curve.result(&load.group, load.section_diameter, &load.until);
        let note = format!(
            "peak {:.4} N at {:.3e} m, residual {:.4} N{}",
            result.peak_force_n,
            result.displacement_at_peak_m,
            result.residual_force_n,
            result.sigma_m_kpa.map_or(String::new(), |s| format!(", sigma_M {s:.2} kPa"))
        );
        self.state.curves.push(curve);
        self.state.traction.push(result);
        Ok(note)
    }
}

/// Carries out `bond`, stage `k` of `scene`, on `world`: bonds as its material says, takes the
/// time step the bonded network asks for (an automatic step follows, a fixed one is judged)
/// and judges the rest of the run at it. Returns the bonds made and the steps left.
pub(crate) fn bond_stage(
    scene: &Scene,
    k: usize,
    bond: &BondStage,
    world: &mut World,
) -> Result<(usize, RunLength), RunError> {
    let failed = |reason: String| RunError::Stage {
        file: scene.source().into(),
        stage: stage_name(k, &scene.stages[k]),
        reason,
    };
    let material = scene.materials.get(&bond.material);
    let (properties, reading) = material
        .and_then(|m| m.bond.as_ref().map(|b| (b, m.contact.stiffness)))
        .ok_or_else(|| failed(format!("the material `{}` has no bond properties", bond.material)))?;
    let count = world.activate_bonds(properties, reading, bond.tolerance).map_err(failed)?;
    world.dt = world.time_step_for(scene);
    Ok((count, world.check_run(scene, k + 1)?))
}

/// The error of a stage whose progress is another kind's (a checkpoint's own check refuses one).
fn mismatched(scene: &Scene, stage: &str) -> RunError {
    let reason = "its progress belongs to another kind of stage".into();
    RunError::Stage { file: scene.source().into(), stage: stage.to_string(), reason }
}

/// Runs every stage of `scene`; writes its outputs into `out` (if given), also when the
/// watchdog stops the run: `series.csv`, `summary.json`, `broken_bonds.csv`, the force
/// plots of load stages, `checkpoint.ron` and, if asked, ParaView snapshots.
pub fn run_scene(scene: &Scene, out: Option<&Path>) -> Result<RunOutcome, RunError> {
    run_scene_with(scene, out, &RunControl::default())
}

/// [`run_scene`], watched and stopped as `control` says.
pub fn run_scene_with(scene: &Scene, out: Option<&Path>, control: &RunControl) -> Result<RunOutcome, RunError> {
    let world = World::from_scene(scene)?;
    check_probes(scene, &world)?;
    let state = fresh_state(scene, &world);
    finish(scene, execute(scene, world, state, out, control, Start::Fresh, scene.stages.len())?, out, None)
}

/// The runner's state at the start of a run.
fn fresh_state(scene: &Scene, world: &World) -> RunnerState {
    RunnerState {
        stage: 0,
        progress: Progress::Start,
        stage_first_step: 0,
        recorder_next_time: 0.0,
        rows: Vec::new(),
        watchdog: Watchdog::new(world),
        next_snapshot: 0.0,
        next_checkpoint: scene.output.checkpoint_interval.unwrap_or(Real::INFINITY),
        particle_snapshots: Vec::new(),
        bond_snapshots: Vec::new(),
        reports: Vec::new(),
        curves: Vec::new(),
        traction: Vec::new(),
        warnings: Vec::new(),
        bonds_created: 0,
        critical_time_step_s: world.stability().critical,
    }
}

/// Continues the run a checkpoint holds, writing into `out` (if given) as `run_scene` does.
pub fn resume(checkpoint: Checkpoint, out: Option<&Path>) -> Result<RunOutcome, RunError> {
    resume_with(checkpoint, out, &RunControl::default())
}

/// [`resume`], watched and stopped as `control` says.
pub fn resume_with(checkpoint: Checkpoint, out: Option<&Path>, control: &RunControl) -> Result<RunOutcome, RunError> {
    let Checkpoint { scene, mut world, runner, .. } = checkpoint;
    world.restore();
    let from = world.step;
    let execution = execute(&scene, world, runner, out, control, Start::Resumed, scene.stages.len())?;
    finish(&scene, execution, out, Some(from))
}

/// Runs `scene`'s stages before `until` on `world`, fresh from its scene, without outputs: the
/// world where it got to and how it ended (`check`'s dry run).
pub(crate) fn dry_run(
    scene: &Scene,
    world: World,
    control: &RunControl,
    until: usize,
) -> Result<(World, Result<(), RunError>), RunError> {
    let state = fresh_state(scene, &world);
    let execution = execute(scene, world, state, None, control, Start::Fresh, until)?;
    Ok((execution.world, execution.result))
}

/// Whether a run starts afresh (its first row and snapshot are recorded) or resumes.
#[derive(Clone, Copy, PartialEq)]
enum Start {
    Fresh,
    Resumed,
}

/// What stepping through the stages left.
struct Execution {
    world: World,
    state: RunnerState,
    recorder: Recorder,
    /// `Err` if a stage failed, the watchdog or a stop ended the run.
    result: Result<(), RunError>,
    /// Wall-clock time of the stepping (s).
    wall_time: Real,
    /// Steps this invocation took.
    steps_taken: u64,
}

/// Runs stages from the runner's own up to (not including) `until` on a thread of rayon's
/// pool: from there each parallel loop of a step starts with a cheap fork, while from outside
/// the pool every one of them is queued into it and waited for through a lock (the 1,351-bead
/// hourglass on 2 cores: pour 12.6 s against 10.2 s, 71,600 steps of pull 14.1 s against
/// 11.7 s). Once the last stage is done, the final row is recorded and the final checkpoint
/// written. Fails only where the run cannot begin (its output folder).
fn execute(
    scene: &Scene,
    world: World,
    state: RunnerState,
    out: Option<&Path>,
    control: &RunControl,
    start: Start,
    until: usize,
) -> Result<Execution, RunError> {
    rayon::scope(|_| execute_in_pool(scene, world, state, out, control, start, until))
}

fn execute_in_pool(
    scene: &Scene,
    mut world: World,
    state: RunnerState,
    out: Option<&Path>,
    control: &RunControl,
    start: Start,
    until: usize,
) -> Result<Execution, RunError> {
    if let Some(dir) = out {
        std::fs::create_dir_all(dir).map_err(|source| IoError::Io { path: dir.to_path_buf(), source })?;
    }
    let snapshots = match (out, scene.output.vtk_interval) {
        (Some(dir), Some(_)) => Some(Snapshots::resume(dir, &state.particle_snapshots, &state.bond_snapshots)?),
        _ => None,
    };
    let recorder =
        Recorder::from_state(&scene.record.probes, scene.record.interval, state.recorder_next_time, &state.rows)?;
    let mut runner = Runner {
        scene,
        out,
        control,
        progress: crate::progress::Progress::new(control.progress),
        recorder,
        snapshots,
        state,
        steps_taken: 0,
        last_checkpoint: Instant::now(),
    };
    if start == Start::Fresh {
        runner.recorder.sample(&world, true)?;
        if runner.snapshot_is_due(&world) {
            runner.write_snapshot(&world)?;
        }
    }
    let started = Instant::now();
    let mut result = Ok(());
    let first = runner.state.stage;
    for (k, stage) in scene.stages.iter().enumerate().take(until).skip(first) {
        result = runner.run_stage(k, stage, &mut world);
        if result.is_err() {
            break;
        }
    }
    world.finish_kick();
    runner.progress.finish();
    if result.is_ok() && until == scene.stages.len() {
        result = runner.recorder.sample(&world, true).map_err(RunError::from);
        if result.is_ok() && scene.output.final_checkpoint {
            result = runner.write_checkpoint(&world);
        }
    }
    Ok(Execution {
        world,
        state: runner.state,
        recorder: runner.recorder,
        result,
        wall_time: started.elapsed().as_secs_f64(),
        steps_taken: runner.steps_taken,
    })
}

/// The summary of an execution; its outputs written into `out` (if given), also after a
/// failure, with what the run got to.
fn finish(
    scene: &Scene,
    execution: Execution,
    out: Option<&Path>,
    resumed_from: Option<u64>,
) -> Result<RunOutcome, RunError> {
    let Execution { world, state, recorder, result, wall_time, steps_taken } = execution;
    let particles = world.particles.len();
    let summary = Summary {
        scene: scene.name.clone(),
        particles,
        time_step_s: world.dt,
        critical_time_step_s: state.critical_time_step_s,
        steps: world.step,
        simulated_time_s: world.time,
        resumed_from_step: resumed_from,
        steps_timed: steps_taken,
        wall_time_s: wall_time,
        particle_steps_per_second: particles as Real * steps_taken as Real / wall_time.max(1e-9),
        final_kinetic_energy_j: if result.is_ok() { world.kinetic_energy() } else { 0.0 },
        stages: state.reports,
        bonds: world.bonds.as_ref().map(|b| BondSummary {
            created: state.bonds_created,
            intact: b.store.intact(),
            broken: b.store.broken_counts(),
        }),
        traction: state.traction,
        particles_lost: world.lost.len(),
        warnings: state.warnings,
        error: result.as_ref().err().map(|e| e.to_string()),
    };
    if let Some(dir) = out {
        recorder.table.write(&dir.join("series.csv"))?;
        grainbond_io::write_json(&dir.join("summary.json"), &summary)?;
        if world.bonds.is_some() {
            write_broken_bonds(&world, &dir.join("broken_bonds.csv"))?;
        }
        if scene.output.plot {
            for (k, (curve, traction)) in state.curves.iter().zip(&summary.traction).enumerate() {
                let stem = if k == 0 { dir.join("force") } else { dir.join(format!("force_{k}")) };
                if curve.force.len() >= 2 {
                    write_force_plot(&scene.name, curve, traction, &stem)?;
                }
            }
        }
    }
    result?;
    Ok(RunOutcome { summary, recorder, curves: state.curves, world })
}

pub(crate) fn check_probes(scene: &Scene, world: &World) -> Result<(), RunError> {
    for (k, probe) in scene.record.probes.iter().enumerate() {
        if let Probe::ParticlePosition(id) | Probe::ParticleVelocity(id) | Probe::ParticleSpin(id) = probe
            && world.slot(*id).is_none()
        {
            return Err(grainbond_scene::SceneError::Invalid {
                file: scene.source().to_string(),
                field: format!("record.probes[{k}]"),
                reason: format!(
                    "particle {id} does not exist (the scene has {}, ids 0 to {})",
                    world.particles.len(),
                    world.particles.len().saturating_sub(1)
                ),
            }
            .into());
        }
    }
    Ok(())
}
