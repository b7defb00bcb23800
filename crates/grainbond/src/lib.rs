//! The grainbond driver: the [`World`] that glues geometry, contact laws, neighbour search and
//! integrator into a running simulation, the stages of a scene, and the `grainbond` binary.
//!
//! The binary is the feature `cli`, on by default, which brings the command line's own
//! dependencies (clap, signal-hook). A program that uses this crate as a library can take
//! `grainbond = { version = "...", default-features = false }` and get the World, the stages
//! and the runs without them: `cargo tree -p grainbond --no-default-features -e normal` lists
//! no clap.
//!
//! ```
//! use grainbond::World;
//! use grainbond_scene::Scene;
//!
//! // A bead dropped on a floor, no damping: it bounces back to (almost) its height.
//! let scene = Scene::from_ron(r#"Scene(
//!     name: "drop",
//!     materials: { "glass": (density: 2600.0) },
//!     particles: [Explicit([(position: (0.0, 0.0, 0.004), radius: 0.002, material: "glass")])],
//!     walls: { "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") },
//!     time_step: Auto(0.02),
//!     stages: [Run((duration: 0.05))],
//! )"#, "drop.ron").unwrap();
//! let mut world = World::from_scene(&scene).unwrap();
//! let mut highest_after_bounce: f64 = 0.0;
//! while world.time < 0.05 {
//!     world.step();
//!     if world.particles.velocity[0].z > 0.0 {
//!         highest_after_bounce = highest_after_bounce.max(world.particles.position[0].z);
//!     }
//! }
//! assert!((highest_after_bounce - 0.004).abs() < 1e-5);
//! ```

// A panic is no answer to bad input: errors are returned, and the few invariants left
// carry their reason (`#[expect(clippy::expect_used, reason = ...)]`).
#![deny(clippy::unwrap_used, clippy::expect_used)]
// No unsafe code here: the SIMD and prefetch intrinsics live in grainbond-geom.
#![forbid(unsafe_code)]

mod awake;
mod blocks;
pub mod calibrate;
mod check;
mod contacts;
mod error;
pub mod export;
mod machine;
mod mixing;
mod output;
mod pairs;
mod particles;
mod progress;
mod record;
mod run;
mod run_length;
pub mod sweep;
mod traction;
mod world;

pub use awake::AwakeWorkers;
pub use check::{CheckOptions, CheckReport, TimeStepVerdict, check_scene};
pub use error::{BondingError, RunError, SelectionError, StopReason};
pub use output::{prepare_output, remove_run_outputs, remove_temporaries, run_outputs, write_broken_bonds};
pub use particles::Particles;
pub use progress::ProgressMode;
pub use record::Recorder;
pub use run::{
    BondSummary, Checkpoint, CompressionCurve, CompressionResult, HoldResult, RunControl, RunOutcome, StageReport,
    Summary, resume, resume_with, run_scene, run_scene_with,
};
pub use run_length::{MAX_STEPS, RunLength, stage_name};
pub use traction::{LoadCurve, TractionResult};
pub use world::{
    BondRow, BondYield, Bonds, EXACT_MAX_DOF, ExactStability, Group, Halo, MotionState, PairRow, ParticleRow,
    ParticleState, Piece, PieceError, QuasiStaticError, QuasiStaticSettings, QuasiStaticSolve, StabilityEstimate,
    WallDrive, World, WorldWall, voigt,
};
