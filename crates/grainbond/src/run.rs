//! Running a scene's stages, with the watchdog, and writing its outputs.

use crate::error::RunError;
use crate::output::{Snapshots, write_broken_bonds, write_force_plot, write_stress_strain, write_stress_strain_plot};
use crate::record::Recorder;
use crate::run_length::{RunLength, stage_name};
use crate::traction::{LoadCurve, TractionResult};
use crate::world::World;
use grainbond_geom::ParticleId;
use grainbond_geom::math::Real;
use grainbond_geom::math::Vector;
use grainbond_io::IoError;
use grainbond_scene::{BondPairs, BondStage, Probe, Scene};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

/// Steps between two watchdog checks (and settling checks).
const CHECK_INTERVAL: u64 = 10;
/// The kinetic energy may not exceed this multiple of the energy the system received.
const RUNAWAY_FACTOR: Real = 10.0;
/// The time step is judged again once the touching pairs have grown by this fraction (and by
/// [`REJUDGE_MIN_CONTACTS`]) over the fewest since it was last judged: new contacts stiffen the
/// network, broken bonds only soften it.
const REJUDGE_GROWTH: Real = 0.25;
const REJUDGE_MIN_CONTACTS: usize = 16;

mod checkpoint;
mod compress;
mod hold;
mod inertia;
mod parting;
mod quasi_static;
mod runner;
mod summary;

use runner::Runner;

use checkpoint::CHECKPOINT_FORMAT;
pub use checkpoint::{Checkpoint, RunControl};
pub use compress::{CompressionCurve, CompressionResult};
pub use hold::HoldResult;
pub use summary::{BondSummary, RunOutcome, StageReport, Summary};

/// Guards against blow-ups: non-finite state, or kinetic energy beyond what the system
/// received (initial kinetic and elastic energy plus the work of gravity, driven particles
/// and moving walls); and judges the time step again as contacts form.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Watchdog {
    budget: Real,
    steps_since_check: u64,
    /// The fewest touching pairs since the time step was last judged.
    #[serde(default)]
    judged_contacts: usize,
}

impl Watchdog {
    fn new(world: &World) -> Self {
        Self {
            budget: world.kinetic_energy() + world.elastic_energy(),
            steps_since_check: 0,
            judged_contacts: world.contact_count(),
        }
    }

    /// Judges the time step again ([`World::check_time_step`]) where the touching pairs have
    /// grown by [`REJUDGE_GROWTH`] since it was last judged; a refusal names the stage `k`, the
    /// time and the contacts.
    fn rejudge(&mut self, world: &World, scene: &Scene, k: usize) -> Result<(), RunError> {
        let contacts = world.contact_count();
        self.judged_contacts = self.judged_contacts.min(contacts);
        let grown = (self.judged_contacts as Real * REJUDGE_GROWTH) as usize;
        if contacts < self.judged_contacts + grown.max(REJUDGE_MIN_CONTACTS) {
            return Ok(());
        }
        match world.check_time_step(scene) {
            Err(RunError::UnstableTimeStep { file, dt, limit, critical, safety, .. }) => Err(RunError::Stage {
                file,
                stage: stage_name(k, &scene.stages[k]),
                reason: format!(
                    "at t = {:e} s, with {contacts} touching pairs (the time step is judged again as contacts \
                     form), the time step {dt:e} s is above the stability limit {limit:e} s ({safety} x the \
                     critical step {critical:e} s); lower `time_step` or set `allow_unstable_dt: true`",
                    world.time
                ),
            }),
            Err(other) => Err(other),
            Ok(()) => {
                self.judged_contacts = contacts;
                Ok(())
            }
        }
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

/// Serde's test to leave a value out while it is its default.
fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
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
    Load {
        start: Real,
        origin: Vector,
        curve: LoadCurve,
        /// A quasi-static stage's increments (empty for the dynamics).
        #[serde(default, skip_serializing_if = "is_default")]
        increments: quasi_static::Increments,
        /// A mass-scaled stage's time step before it scaled the masses (s), restored at its end.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        unscaled_dt: Option<Real>,
        /// Where the parting of the failed sample began, once it has.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        parting: Option<parting::PartingStart>,
    },
    /// A hold stage.
    Hold(hold::Holding),
    /// A compression stage, its curve so far.
    Compress(CompressionCurve),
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
    /// The frames of each wall's collection (absent from a checkpoint from before walls were
    /// drawn).
    #[serde(default)]
    wall_snapshots: Vec<Vec<(Real, String)>>,
    reports: Vec<StageReport>,
    curves: Vec<LoadCurve>,
    traction: Vec<TractionResult>,
    /// The results of the hold stages done (absent from a checkpoint of a scene without any).
    #[serde(default)]
    holds: Vec<HoldResult>,
    /// The curves and results of the compression stages done (absent from a checkpoint of a
    /// scene without any).
    #[serde(default)]
    compression_curves: Vec<CompressionCurve>,
    #[serde(default)]
    compressions: Vec<CompressionResult>,
    warnings: Vec<String>,
    bonds_created: usize,
    /// Critical time step estimate at the start of the run (s).
    critical_time_step_s: Real,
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
    let listed = |pairs: &[[ParticleId; 2]], file: &str, world: &mut World| {
        world
            .activate_listed_bonds(properties, reading, pairs, bond.tolerance)
            .map_err(|e| failed(format!("{file}: {e}")))
    };
    let count = match &bond.pairs {
        BondPairs::Touching => {
            world.activate_bonds(properties, reading, bond.tolerance).map_err(|e| failed(e.to_string()))
        }
        BondPairs::Csv(list) => listed(&list.listed, &list.file, world),
        BondPairs::LammpsData => listed(&scene.lammps_bonds(), "the LAMMPS data files' bonds", world),
    }?;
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
/// plots of load stages, `checkpoint.ron` and, if asked, ParaView snapshots (the last at the
/// end of a complete run).
pub fn run_scene(scene: &Scene, out: Option<&Path>) -> Result<RunOutcome, RunError> {
    run_scene_with(scene, out, &RunControl::default())
}

/// [`run_scene`], watched and stopped as `control` says.
pub fn run_scene_with(scene: &Scene, out: Option<&Path>, control: &RunControl) -> Result<RunOutcome, RunError> {
    finish(scene, execute_fresh(scene, out, control, scene.stages.len())?, out, None)
}

/// Runs `scene`'s stages before `until` afresh from the scene.
fn execute_fresh(scene: &Scene, out: Option<&Path>, control: &RunControl, until: usize) -> Result<Execution, RunError> {
    let world = World::from_scene(scene)?;
    check_probes(scene, &world)?;
    let state = fresh_state(scene, &world);
    execute(scene, world, state, out, control, Start::Fresh, until)
}

/// Runs the stages before `until` of the run `checkpoint` holds, on from where it stands.
fn execute_resumed(
    checkpoint: Checkpoint,
    out: Option<&Path>,
    control: &RunControl,
    until: usize,
) -> Result<(Scene, Execution), RunError> {
    let Checkpoint { scene, mut world, runner, .. } = checkpoint;
    world.restore();
    let execution = execute(&scene, world, runner, out, control, Start::Resumed, until)?;
    Ok((scene, execution))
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
        wall_snapshots: Vec::new(),
        reports: Vec::new(),
        curves: Vec::new(),
        traction: Vec::new(),
        holds: Vec::new(),
        compression_curves: Vec::new(),
        compressions: Vec::new(),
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
    let (from, until) = (checkpoint.world.step, checkpoint.scene.stages.len());
    let (scene, execution) = execute_resumed(checkpoint, out, control, until)?;
    finish(&scene, execution, out, Some(from))
}

/// Runs the stages before `until` into `out` and writes `checkpoint.ron` there once they are
/// done: from `checkpoint` where given (the run stopped on its way there), else afresh from
/// `scene`. Later runs start from that checkpoint (a study's shared pour).
pub(crate) fn run_stages_before(
    scene: &Scene,
    checkpoint: Option<Checkpoint>,
    until: usize,
    out: &Path,
    control: &RunControl,
) -> Result<(), RunError> {
    let execution = match checkpoint {
        Some(checkpoint) => execute_resumed(checkpoint, Some(out), control, until)?.1,
        None => execute_fresh(scene, Some(out), control, until)?,
    };
    execution.result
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
/// written; a run that stops before the last stage writes its checkpoint there (into `out`, if
/// given). Fails only where the run cannot begin (its output folder).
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
        (Some(dir), Some(_)) => {
            let walls: Vec<String> = scene.walls.keys().cloned().collect();
            let (particles, bonds) = (&state.particle_snapshots, &state.bond_snapshots);
            Some(Snapshots::resume(dir, scene.output.vtk_format, &walls, particles, bonds, &state.wall_snapshots)?)
        }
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
        if result.is_ok() {
            result = runner.write_final_snapshot(&world);
        }
        if result.is_ok() && scene.output.final_checkpoint {
            result = runner.write_checkpoint(&world);
        }
    } else if result.is_ok() {
        result = runner.write_checkpoint(&world);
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
        holds: state.holds,
        compression: state.compressions,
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
        for (k, (curve, result)) in state.compression_curves.iter().zip(&summary.compression).enumerate() {
            let stem = if k == 0 { dir.join("stress_strain") } else { dir.join(format!("stress_strain_{k}")) };
            write_stress_strain(curve, &stem.with_extension("csv"))?;
            if scene.output.plot && curve.strain.len() >= 2 {
                write_stress_strain_plot(&scene.name, curve, result, &stem)?;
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
                reason: format!("{} (the scene has {} particles)", world.unknown_particle(*id), world.particles.len()),
            }
            .into());
        }
    }
    Ok(())
}
