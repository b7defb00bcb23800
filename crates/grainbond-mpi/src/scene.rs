//! The scenes a decomposed run steps: setup stages that step nothing (Bond, Assign, Remove,
//! Damping), applied to the whole world on every rank, then `Run` stages, stepped in pieces.

use grainbond::{RunError, World, run_scene, stage_name};
use grainbond_scene::{Probe, Scene, Stage};

/// Why a scene cannot run in pieces.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A stage other than a setup stage or `Run`, or a setup stage after a `Run`.
    #[error(
        "{file}: {stage} is not run in pieces yet: a distributed run takes setup stages (Bond, Assign, Remove, Damping), then Run stages; run this scene with `grainbond run`"
    )]
    Stage {
        /// The scene file.
        file: String,
        /// The stage, `stages[k] (Kind)`.
        stage: String,
    },
    /// A probe `series.csv` cannot take from the gathered world yet.
    #[error(
        "{file}: record.probes: {probe} is not recorded in pieces yet (it reads the last force evaluation's contacts, or walls); a distributed run records KineticEnergy, BondsIntact, BondsBroken, GroupForce, GroupDisplacement, ParticlePosition, ParticleVelocity and ParticleSpin"
    )]
    Probe {
        /// The scene file.
        file: String,
        /// The probe, as the scene names it.
        probe: String,
    },
    /// The setup stages failed.
    #[error(transparent)]
    Setup(#[from] RunError),
}

/// A scene cut for a distributed run: the world before and after its setup stages, and the
/// simulated times to run after them (s).
pub struct DistributedScene {
    /// The world as the scene builds it, before any stage: `series.csv`'s first row.
    pub initial: World,
    /// The world once the setup stages are applied, the same on every rank.
    pub world: World,
    /// The `Run` stages' durations, in order (s).
    pub runs: Vec<f64>,
}

/// Applies the setup stages of `scene` and lists its `Run` stages; refuses a scene with any
/// other stage, naming it.
pub fn distributed_scene(scene: &Scene) -> Result<DistributedScene, SceneError> {
    if let Some(probe) = scene.record.probes.iter().find(|p| !is_recorded(p)) {
        return Err(SceneError::Probe { file: scene.source().to_string(), probe: format!("{probe:?}") });
    }
    let setup = scene.stages.iter().take_while(|s| is_setup(s)).count();
    let mut runs = Vec::new();
    for (index, stage) in scene.stages.iter().enumerate().skip(setup) {
        match stage {
            Stage::Run(run) => runs.push(run.duration),
            other => {
                return Err(SceneError::Stage { file: scene.source().to_string(), stage: stage_name(index, other) });
            }
        }
    }
    let mut setup_scene = scene.clone();
    setup_scene.stages.truncate(setup);
    let initial = World::from_scene(scene)?;
    Ok(DistributedScene { initial, world: run_scene(&setup_scene, None)?.world, runs })
}

/// Whether a stage steps nothing.
fn is_setup(stage: &Stage) -> bool {
    matches!(stage, Stage::Bond(_) | Stage::Assign(_) | Stage::Remove(_) | Stage::Damping(_))
}

/// Whether a probe reads only what the gathered world holds (states, forces, bonds, groups).
fn is_recorded(probe: &Probe) -> bool {
    matches!(
        probe,
        Probe::KineticEnergy
            | Probe::BondsIntact
            | Probe::BondsBroken
            | Probe::GroupForce(_)
            | Probe::GroupDisplacement(_)
            | Probe::ParticlePosition(_)
            | Probe::ParticleVelocity(_)
            | Probe::ParticleSpin(_)
    )
}
