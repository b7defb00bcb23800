//! Domain decomposition of a grainbond [`World`](grainbond::World): the particles cut into one
//! piece a rank by recursive coordinate bisection of their modelled work ([`rcb`]), every
//! piece stepped with ghost copies of the particles within reach of its own, the pieces cut
//! again as the particles move, and the whole world gathered on rank 0: bitwise the states
//! of the whole world stepped in one process, stored in id order, on any number of ranks.
//!
//! The ranks talk through a [`Transport`]: [`Threads`] runs them as threads of one process;
//! the `grainbond-mpi` crate runs them as MPI processes.
//!
//! The driver and the scene format it builds worlds from are re-exported
//! ([`grainbond`], [`scene`]), so the crate is all a program needs:
//!
//! ```
//! use grainbond_domain::grainbond::{World, run_scene};
//! use grainbond_domain::scene::Scene;
//! use grainbond_domain::{Decomposed, Threads};
//!
//! // A bonded column of ten beads, cut into three pieces and stepped under gravity.
//! let scene = Scene::from_ron(r#"Scene(
//!     name: "column",
//!     materials: { "glass": (density: 2600.0,
//!         contact: (stiffness: Scaled, k_n: 5.1e7, k_t: 5.1e7, mu_s: 0.3, mu_d: 0.3),
//!         bond: Some((k_n: 5.1e7, k_s: 5.1e7, k_r: 5.1e6, k_o: 5.1e6, criterion: Paraboloid,
//!             thresholds: FromStrength(strength: 0.42, d_mean: 0.004)))) },
//!     particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: (1, 1, 10),
//!         radius: 0.002, material: "glass"))],
//!     gravity: (0.0, 0.0, -9.81),
//!     time_step: Fixed(1e-7),
//!     stages: [Bond((material: "glass", tolerance: 1e-9))],
//!     output: (final_checkpoint: false, plot: false),
//! )"#, "column.ron").unwrap();
//! let whole: World = run_scene(&scene, None).unwrap().world;
//! let gathered = Threads::run(3, |rank| {
//!     let mut pieces = Decomposed::new(rank, whole.clone()).unwrap();
//!     for _ in 0..100 {
//!         pieces.step().unwrap();
//!     }
//!     pieces.gather().unwrap()
//! });
//! let mut alone = whole.clone();
//! for _ in 0..100 {
//!     alone.step();
//! }
//! let together = gathered[0].as_ref().unwrap();
//! assert_eq!(together.particles.position, alone.particles.position);
//! ```

mod boxes;
mod decomposed;
pub mod rcb;
mod transport;

pub use decomposed::{Balance, Decomposed, DomainError};
pub use grainbond;
pub use grainbond_scene as scene;
pub use transport::{ThreadRank, Threads, Transport, agree};
