//! Running a scene's stages, with the watchdog, and writing its outputs.

use crate::error::RunError;
use crate::record::Recorder;
use crate::world::World;
use grainbond_geom::math::Real;
use grainbond_scene::{Probe, Scene, Stage};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// Steps between two watchdog checks.
const WATCHDOG_INTERVAL: u64 = 10;
/// The kinetic energy may not exceed this multiple of the energy the system received.
const RUNAWAY_FACTOR: Real = 10.0;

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
    /// Why the run stopped early, if it did.
    pub error: Option<String>,
}

/// A finished (or stopped) run: its summary and recorded series.
#[derive(Debug)]
pub struct RunOutcome {
    /// The summary.
    pub summary: Summary,
    /// The recorded time series.
    pub recorder: Recorder,
    /// The final state.
    pub world: World,
}

/// Guards against blow-ups: non-finite state, or kinetic energy beyond what the system
/// received (initial kinetic and elastic energy plus the work of gravity, driven particles
/// and moving walls).
struct Watchdog {
    budget: Real,
}

impl Watchdog {
    fn new(world: &World) -> Self {
        Self {
            budget: world.particles.kinetic_energy() + world.elastic_energy(),
        }
    }

    fn check(&mut self, world: &World, steps_since_check: u64) -> Result<(), RunError> {
        self.budget += world.input_power().abs() * world.dt * steps_since_check as Real;
        let kinetic = world.particles.kinetic_energy();
        let diverged = |reason: String| RunError::Diverged {
            step: world.step,
            time: world.time,
            reason,
        };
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

/// Runs every stage of `scene`; writes `series.csv` and `summary.json` into `out` (if given),
/// also when the watchdog stops the run.
pub fn run_scene(scene: &Scene, out: Option<&Path>) -> Result<RunOutcome, RunError> {
    let mut world = World::from_scene(scene)?;
    let critical = world.stability().critical;
    let mut recorder = Recorder::new(&scene.record.probes, scene.record.interval);
    check_probes(scene, &world)?;
    recorder.sample(&world, true)?;
    let mut watchdog = Watchdog::new(&world);
    let started = Instant::now();
    let mut result = Ok(());
    for stage in &scene.stages {
        result = match stage {
            Stage::Run(run) => {
                let until = world.time + run.duration;
                advance(&mut world, &mut recorder, &mut watchdog, until)
            }
        };
        if result.is_err() {
            break;
        }
    }
    if result.is_ok() {
        recorder.sample(&world, true)?;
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
        particle_steps_per_second: world.particles.len() as Real * world.step as Real
            / wall_time.max(1e-9),
        final_kinetic_energy_j: match &result {
            Ok(()) => world.particles.kinetic_energy(),
            Err(_) => 0.0,
        },
        error: result.as_ref().err().map(|e| e.to_string()),
    };
    if let Some(dir) = out {
        std::fs::create_dir_all(dir).map_err(|e| grainbond_io::IoError::Io {
            path: dir.to_path_buf(),
            source: e,
        })?;
        recorder.table.write(&dir.join("series.csv"))?;
        grainbond_io::write_json(&dir.join("summary.json"), &summary)?;
    }
    result?;
    Ok(RunOutcome {
        summary,
        recorder,
        world,
    })
}

fn check_probes(scene: &Scene, world: &World) -> Result<(), RunError> {
    for (k, probe) in scene.record.probes.iter().enumerate() {
        if let Probe::ParticlePosition(i) | Probe::ParticleVelocity(i) | Probe::ParticleSpin(i) =
            probe
            && *i as usize >= world.particles.len()
        {
            return Err(grainbond_scene::SceneError::Invalid {
                file: scene.name.clone(),
                field: format!("record.probes[{k}]"),
                reason: format!(
                    "particle {i} does not exist (the scene has {})",
                    world.particles.len()
                ),
            }
            .into());
        }
    }
    Ok(())
}

/// Steps until simulated time `until`, sampling and watching.
fn advance(
    world: &mut World,
    recorder: &mut Recorder,
    watchdog: &mut Watchdog,
    until: Real,
) -> Result<(), RunError> {
    let mut since_check = 0;
    while world.time + 0.5 * world.dt < until {
        world.step();
        since_check += 1;
        if since_check == WATCHDOG_INTERVAL {
            watchdog.check(world, since_check)?;
            since_check = 0;
        }
        if recorder.is_due(world) {
            watchdog.check(world, since_check)?;
            since_check = 0;
            recorder.sample(world, true)?;
        }
    }
    watchdog.check(world, since_check)
}
