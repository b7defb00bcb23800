//! Scenes of grainbond: a scene file is the whole experiment (materials, particles, walls,
//! time step, what to record and the sequence of stages), written in RON and read with serde.
//! This crate also generates particle packings (lattices, random non-overlapping spheres).
//!
//! Every field is documented on its type; unknown fields are rejected, and
//! [`Scene::validate`] checks every number (finite, in its physical range) and name, its
//! refusal naming the scene's [`source`](Scene::source), the field, the bad value and the
//! accepted range. [`Scene::particle_count`], [`Scene::memory_estimate`] and
//! [`Scene::check_memory`] size a scene before [`Scene::build_particles`] allocates it.
//!
//! ```
//! let text = r#"
//! Scene(
//!     name: "two beads",
//!     materials: { "glass": (density: 2600.0) },
//!     particles: [Explicit([
//!         (position: (0.0, 0.0, 0.0), radius: 0.002, material: "glass"),
//!         (position: (0.0, 0.0, 0.005), radius: 0.002, material: "glass", velocity: (0.0, 0.0, -0.1)),
//!     ])],
//!     gravity: (0.0, 0.0, 0.0),
//!     time_step: Auto(0.1),
//!     stages: [Run((duration: 0.01))],
//! )"#;
//! let scene = grainbond_scene::Scene::from_ron(text, "two_beads.ron").unwrap();
//! let particles = scene.build_particles().unwrap();
//! assert_eq!(particles.len(), 2);
//! ```

// A panic is no answer to bad input: errors are returned, and the few invariants left
// carry their reason (`#[expect(clippy::expect_used, reason = ...)]`).
#![deny(clippy::unwrap_used, clippy::expect_used)]
// No unsafe code here: the SIMD and prefetch intrinsics live in grainbond-geom.
#![forbid(unsafe_code)]

mod error;
mod generate;
mod hourglass;
mod import;
mod lab;
mod particles;
mod scene;
mod size;
mod validate;

pub use error::{PackingError, SceneError};
pub use generate::{lattice, random_in_axisymmetric, random_in_box, random_in_cylinder};
pub use grainbond_integrate::Damping;
pub use hourglass::{HOURGLASS_PARTING, HourglassSpec, failure_end};
pub use import::{
    BondListFile, BondPairs, CsvSource, Imported, ImportedParticle, LammpsDataSource, PACKING_COLUMNS, bond_list_csv,
    packing_csv,
};
pub use lab::{ChainSpec, UcsSpec};
pub use particles::ParticleInit;
pub use scene::*;
