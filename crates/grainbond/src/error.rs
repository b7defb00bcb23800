//! Errors of the driver.

use grainbond_bond::BondError;
use grainbond_geom::ParticleId;
use grainbond_geom::math::Real;
use thiserror::Error;

/// What stopped a run from outside.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
pub enum StopReason {
    /// A signal (its number) set the run's stop flag.
    #[error("stopped by signal {0}")]
    Signal(usize),
    /// The invocation took the steps it was allowed.
    #[error("stopped after the {0} steps this invocation may take")]
    StepLimit(u64),
}

/// Why a run could not start or had to stop.
#[derive(Debug, Error)]
pub enum RunError {
    /// The scene is invalid.
    #[error(transparent)]
    Scene(#[from] grainbond_scene::SceneError),
    /// The time step exceeds the stability limit.
    #[error(
        "{file}: `time_step`: the time step {dt:e} s is above the stability limit {limit:e} s ({safety} x the \
         critical step {critical:e} s for stiffness {stiffness:e} N/m, mass {mass:e} kg, coordination \
         {coordination}); lower `time_step` or set `allow_unstable_dt: true`"
    )]
    UnstableTimeStep {
        /// The scene's file.
        file: String,
        /// The requested step (s).
        dt: f64,
        /// The largest accepted step (s).
        limit: f64,
        /// The critical step (s).
        critical: f64,
        /// `dt_safety`.
        safety: f64,
        /// Stiffest pair spring (N/m).
        stiffness: f64,
        /// Lightest particle (kg).
        mass: f64,
        /// Largest coordination used.
        coordination: usize,
    },
    /// A stage cannot be carried out.
    #[error("{file}: {stage}: {reason}")]
    Stage {
        /// The scene's file.
        file: String,
        /// The stage, as `stages[k] (Kind)`.
        stage: String,
        /// Why.
        reason: String,
    },
    /// The watchdog stopped the run.
    #[error("run stopped at step {step} (t = {time:e} s): {reason}")]
    Diverged {
        /// The step at which it stopped.
        step: u64,
        /// Simulated time (s).
        time: f64,
        /// What was wrong.
        reason: String,
    },
    /// A stop from outside (a signal, a bound on the steps) ended the run after a step; its
    /// checkpoint and partial outputs were written where it had an output folder.
    #[error("run stopped at step {step} (t = {time:e} s): {reason}")]
    Stopped {
        /// The last step taken.
        step: u64,
        /// Simulated time (s).
        time: f64,
        /// What stopped it.
        reason: StopReason,
    },
    /// An output file could not be written.
    #[error(transparent)]
    Output(#[from] grainbond_io::IoError),
    /// The scene's bonded state cannot be exported in the format asked for (the reason).
    #[error("cannot export: {0}")]
    Export(String),
}

/// Why [`World::select`](crate::World::select) could not take its particles.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum SelectionError {
    /// The selection names an id the run does not hold.
    #[error("particle {id} does not exist (ids run from {first} to {last}{})", if *.gaps { ", with gaps" } else { "" })]
    UnknownParticle {
        /// The id named.
        id: ParticleId,
        /// The smallest id of the run.
        first: ParticleId,
        /// The largest.
        last: ParticleId,
        /// Whether some ids between them are not the run's (imported ids may leave gaps).
        gaps: bool,
    },
    /// The selection takes the particles touching a wall (its name) that the run does not have.
    #[error("the wall `{0}` is not part of the run")]
    UnknownWall(String),
    /// The selection takes a group (its name) that no stage has assigned yet.
    #[error("no group `{0}` exists yet")]
    UnknownGroup(String),
}

/// Why [`World::activate_bonds`](crate::World::activate_bonds) made no bonds.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum BondingError {
    /// The world is bonded already: cohesion is activated once.
    #[error("cohesion is already active: bonds are created once")]
    AlreadyActive,
    /// The bond material refused to bond the pairs (its message, and the error as the source).
    #[error("{0}")]
    Bonds(#[from] BondError),
    /// A listed bond names a particle the world does not hold.
    #[error("the listed bond names particle {0}, which the run does not hold")]
    UnknownParticle(ParticleId),
    /// A listed pair lies farther apart than the stage's tolerance.
    #[error(
        "the listed pair {i},{j} lies {gap:e} m apart, beyond the Bond stage's tolerance of {tolerance:e} m \
         (accepted: an overlap above -tolerance, the gap the model bonds across, docs/model.md section 4)"
    )]
    TooFar {
        /// One particle's id.
        i: ParticleId,
        /// The other's.
        j: ParticleId,
        /// The gap between their surfaces (m).
        gap: Real,
        /// The stage's tolerance (m).
        tolerance: Real,
    },
}
