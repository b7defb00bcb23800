//! The grainbond driver: the [`World`] that glues geometry, contact laws, neighbour search and
//! integrator into a running simulation, the stages of a scene, and the `grainbond` binary.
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

mod awake;
mod blocks;
mod contacts;
mod error;
mod mixing;
mod output;
mod pairs;
mod particles;
mod progress;
mod record;
mod run;
mod traction;
mod world;

pub use awake::AwakeWorkers;
pub use error::RunError;
pub use particles::Particles;
pub use record::Recorder;
pub use run::{BondSummary, Checkpoint, RunOutcome, StageReport, Summary, resume, run_scene};
pub use traction::{LoadCurve, TractionResult};
pub use world::{Bonds, Group, StabilityEstimate, World, WorldWall};
