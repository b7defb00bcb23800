//! Running a scene's stages, with the watchdog, and writing its outputs.

use crate::error::RunError;
use crate::output::{Snapshots, write_broken_bonds, write_force_plot};
use crate::record::Recorder;
use crate::traction::{LoadCurve, TractionResult};
use crate::world::World;
use grainbond_bond::BrokenCounts;
use grainbond_geom::math::Real;
use grainbond_io::IoError;
use grainbond_scene::{LoadEnd, LoadStage, Probe, Scene, SettleStage, Stage};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// Steps between two watchdog checks (and settling checks).
const CHECK_INTERVAL: u64 = 10;
/// The kinetic energy may not exceed this multiple of the energy the system received.
const RUNAWAY_FACTOR: Real = 10.0;

/// How one stage went.
#[derive(Clone, Debug, Serialize)]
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
    /// Critical time step estimate at the start (s).
    pub critical_time_step_s: Real,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub simulated_time_s: Real,
    /// Wall-clock time of the stepping (s).
    pub wall_time_s: Real,
    /// Particles times steps per wall-clock second.
    pub particle_steps_per_second: Real,
    /// Kinetic energy of the free particles at the end (J).
    pub final_kinetic_energy_j: Real,
    /// One report per stage run.
    pub stages: Vec<StageReport>,
    /// Bond counts, once cohesion was activated.
    pub bonds: Option<BondSummary>,
    /// The result of each load stage.
    pub traction: Vec<TractionResult>,
    /// Things the user should know (a settle stage that hit its time limit, ...).
    pub warnings: Vec<String>,
    /// Why the run stopped early, if it did.
    pub error: Option<String>,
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
#[derive(Debug)]
struct Watchdog {
    budget: Real,
    steps_since_check: u64,
}

impl Watchdog {
    fn new(world: &World) -> Self {
        Self { budget: world.particles.kinetic_energy() + world.elastic_energy(), steps_since_check: 0 }
    }

    fn check(&mut self, world: &World) -> Result<(), RunError> {
        self.budget += world.input_power().abs() * world.dt * self.steps_since_check as Real;
        self.steps_since_check = 0;
        let kinetic = world.particles.kinetic_energy();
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

/// Everything a run keeps besides the world.
struct Runner<'a> {
    scene: &'a Scene,
    recorder: Recorder,
    watchdog: Watchdog,
    snapshots: Option<Snapshots>,
    next_snapshot: Real,
    reports: Vec<StageReport>,
    curves: Vec<LoadCurve>,
    traction: Vec<TractionResult>,
    warnings: Vec<String>,
    bonds_created: usize,
}

impl Runner<'_> {
    /// One step with the watchdog, the probes and the snapshots.
    fn step(&mut self, world: &mut World) -> Result<(), RunError> {
        world.step();
        self.watchdog.steps_since_check += 1;
        let due = self.recorder.is_due(world);
        if due || self.watchdog.steps_since_check >= CHECK_INTERVAL {
            self.watchdog.check(world)?;
        }
        if due {
            self.recorder.sample(world, true)?;
        }
        self.snapshot_if_due(world)
    }

    fn snapshot_if_due(&mut self, world: &World) -> Result<(), RunError> {
        if let (Some(snapshots), Some(interval)) = (&mut self.snapshots, self.scene.output.vtk_interval)
            && world.time + 0.5 * world.dt >= self.next_snapshot
        {
            snapshots.write(world)?;
            self.next_snapshot = world.time + interval;
        }
        Ok(())
    }

    fn run_stage(&mut self, k: usize, stage: &Stage, world: &mut World) -> Result<(), RunError> {
        let kind = match stage {
            Stage::Run(_) => "Run",
            Stage::Settle(_) => "Settle",
            Stage::Bond(_) => "Bond",
            Stage::Assign(_) => "Assign",
            Stage::Remove(_) => "Remove",
            Stage::Load(_) => "Load",
        };
        let name = format!("stages[{k}] ({kind})");
        let failed = |reason: String| RunError::Stage { stage: name.clone(), reason };
        let first_step = world.step;
        let note = match stage {
            Stage::Run(run) => {
                let until = world.time + run.duration;
                while world.time + 0.5 * world.dt < until {
                    self.step(world)?;
                }
                format!("ran {} s", run.duration)
            }
            Stage::Settle(settle) => self.settle(world, settle, &name)?,
            Stage::Bond(bond) => {
                let material = &self.scene.materials[&bond.material];
                let properties = material.bond.as_ref().expect("checked by Scene::validate");
                let count =
                    world.activate_bonds(properties, material.contact.stiffness, bond.tolerance).map_err(&failed)?;
                self.bonds_created = count;
                world.check_time_step(self.scene)?;
                let z = world.coordination();
                let mean = z.iter().sum::<usize>() as Real / z.len().max(1) as Real;
                format!("{count} bonds, mean coordination {mean:.2}")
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
        self.reports.push(StageReport { stage: name, end_time_s: world.time, steps: world.step - first_step, note });
        Ok(())
    }

    fn settle(&mut self, world: &mut World, settle: &SettleStage, name: &str) -> Result<String, RunError> {
        let start = world.time;
        loop {
            self.step(world)?;
            let elapsed = world.time - start;
            if world.step.is_multiple_of(CHECK_INTERVAL) && elapsed >= settle.min_time {
                let free = world.particles.free_count().max(1) as Real;
                let per_particle = world.particles.kinetic_energy() / free;
                if per_particle < settle.kinetic_energy_per_particle {
                    return Ok(format!("settled after {elapsed:.4} s ({per_particle:.3e} J per particle)"));
                }
            }
            if elapsed >= settle.max_time {
                let per_particle = world.particles.kinetic_energy() / world.particles.free_count().max(1) as Real;
                self.warnings.push(format!(
                    "{name}: not settled after max_time = {} s ({per_particle:.3e} J per particle, threshold {:.3e})",
                    settle.max_time, settle.kinetic_energy_per_particle
                ));
                return Ok(format!("stopped at max_time, {per_particle:.3e} J per particle"));
            }
        }
    }

    fn load(&mut self, world: &mut World, load: &LoadStage, name: &str) -> Result<String, RunError> {
        let group = world.group(&load.group).expect("checked by Scene::validate").clone();
        let velocity = group
            .members
            .first()
            .and_then(|&i| world.particles.motion[i as usize].prescribed_velocity())
            .filter(|v| v.norm() > 0.0)
            .ok_or_else(|| RunError::Stage {
                stage: name.to_string(),
                reason: format!("the group `{}` is empty or not driven", load.group),
            })?;
        let direction = velocity.normalize();
        let drop_fraction = match load.until {
            LoadEnd::Failure { drop_fraction, .. } => Some(drop_fraction),
            _ => None,
        };
        let (start, origin) = (world.time, world.group_displacement(&group));
        let mut curve = LoadCurve::default();
        loop {
            let displacement = (world.group_displacement(&group) - origin).dot(&direction);
            curve.push(displacement, world.group_force(&group).dot(&direction), drop_fraction);
            if curve.finished(&load.until, displacement, world.time - start) {
                break;
            }
            self.step(world)?;
        }
        let result = curve.result(&load.group, load.section_diameter, &load.until);
        let note = format!(
            "peak {:.4} N at {:.3e} m, residual {:.4} N{}",
            result.peak_force_n,
            result.displacement_at_peak_m,
            result.residual_force_n,
            result.sigma_m_kpa.map_or(String::new(), |s| format!(", sigma_M {s:.2} kPa"))
        );
        self.curves.push(curve);
        self.traction.push(result);
        Ok(note)
    }
}

/// Runs every stage of `scene`; writes its outputs into `out` (if given), also when the
/// watchdog stops the run: `series.csv`, `summary.json`, `broken_bonds.csv`, the force
/// plots of load stages and, if asked, ParaView snapshots.
pub fn run_scene(scene: &Scene, out: Option<&Path>) -> Result<RunOutcome, RunError> {
    let mut world = World::from_scene(scene)?;
    check_probes(scene, &world)?;
    let critical = world.stability().critical;
    if let Some(dir) = out {
        std::fs::create_dir_all(dir).map_err(|source| IoError::Io { path: dir.to_path_buf(), source })?;
    }
    let snapshots = match (out, scene.output.vtk_interval) {
        (Some(dir), Some(_)) => Some(Snapshots::create(dir)?),
        _ => None,
    };
    let mut runner = Runner {
        scene,
        recorder: Recorder::new(&scene.record.probes, scene.record.interval),
        watchdog: Watchdog::new(&world),
        snapshots,
        next_snapshot: 0.0,
        reports: Vec::new(),
        curves: Vec::new(),
        traction: Vec::new(),
        warnings: Vec::new(),
        bonds_created: 0,
    };
    runner.recorder.sample(&world, true)?;
    runner.snapshot_if_due(&world)?;
    let started = Instant::now();
    let mut result = Ok(());
    for (k, stage) in scene.stages.iter().enumerate() {
        result = runner.run_stage(k, stage, &mut world);
        if result.is_err() {
            break;
        }
    }
    if result.is_ok() {
        runner.recorder.sample(&world, true)?;
    }
    let wall_time = started.elapsed().as_secs_f64();
    let summary = Summary {
        scene: scene.name.clone(),
        particles: world.particles.len(),
        time_step_s: world.dt,
        critical_time_step_s: critical,
        steps: world.step,
        simulated_time_s: world.time,
        wall_time_s: wall_time,
        particle_steps_per_second: world.particles.len() as Real * world.step as Real / wall_time.max(1e-9),
        final_kinetic_energy_j: if result.is_ok() { world.particles.kinetic_energy() } else { 0.0 },
        stages: runner.reports,
        bonds: world.bonds.as_ref().map(|b| BondSummary {
            created: runner.bonds_created,
            intact: b.store.intact(),
            broken: b.store.broken_counts(),
        }),
        traction: runner.traction,
        warnings: runner.warnings,
        error: result.as_ref().err().map(|e| e.to_string()),
    };
    if let Some(dir) = out {
        runner.recorder.table.write(&dir.join("series.csv"))?;
        grainbond_io::write_json(&dir.join("summary.json"), &summary)?;
        if world.bonds.is_some() {
            write_broken_bonds(&world, &dir.join("broken_bonds.csv"))?;
        }
        if scene.output.plot {
            for (k, (curve, traction)) in runner.curves.iter().zip(&summary.traction).enumerate() {
                let stem = if k == 0 { dir.join("force") } else { dir.join(format!("force_{k}")) };
                if curve.force.len() >= 2 {
                    write_force_plot(&scene.name, curve, traction, &stem)?;
                }
            }
        }
    }
    result?;
    Ok(RunOutcome { summary, recorder: runner.recorder, curves: runner.curves, world })
}

fn check_probes(scene: &Scene, world: &World) -> Result<(), RunError> {
    for (k, probe) in scene.record.probes.iter().enumerate() {
        if let Probe::ParticlePosition(i) | Probe::ParticleVelocity(i) | Probe::ParticleSpin(i) = probe
            && *i as usize >= world.particles.len()
        {
            return Err(grainbond_scene::SceneError::Invalid {
                file: scene.name.clone(),
                field: format!("record.probes[{k}]"),
                reason: format!("particle {i} does not exist (the scene has {})", world.particles.len()),
            }
            .into());
        }
    }
    Ok(())
}
