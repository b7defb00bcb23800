//! Time integration of grainbond (docs/model.md section 5): velocity Verlet for the translation
//! and rotation of spheres, with fixed and driven particles, and the critical time step (a
//! Gershgorin bound, and the exact limit by faer's eigensolvers).
//!
//! One step of velocity Verlet, as the driver runs it:
//!
//! ```text
//! v += (F/m + g) dt/2,  w += T/I dt/2      (half kick, `kick`)
//! x += v dt                                 (drift, `drift`)
//! F, T = forces(x, v + (F_old/m + g) dt/2)  (forces at predicted velocities, `kick_drift_predict`)
//! v += (F/m + g) dt/2,  w += T/I dt/2      (half kick)
//! ```
//!
//! Velocity-dependent forces (dashpots) are evaluated at the velocity predicted for the end
//! of the step rather than at the half step: the restitution of a damped collision is then
//! second-order accurate in `dt` (docs/decisions.md). Fixed particles keep zero velocity and
//! spin, driven ones their prescribed velocity and zero spin; the forces on them are still
//! summed by the driver (that sum is the reaction a scene measures).
//!
//! `kick_drift_predict` does the first three lines in one pass, four free particles at a time
//! in the lanes of `grainbond_geom::lanes` (bitwise the scalar kick), then clears `F` and `T`
//! for the forces of the step to be summed into, and returns how far a particle drifted at most
//! (for a neighbour list to know when to look). Told that the last step's closing half kick is
//! still pending, it gives that kick first, in the same pass: it takes the same forces as the
//! opening one, so a run of steps needs one pass over the particles a step, not two, for
//! bitwise the same velocities.
//!
//! ```
//! use grainbond_integrate::{Motion, Motions, kick, drift, critical_time_step};
//! use grainbond_geom::math::Vector;
//!
//! // A free particle falling for 1 ms under gravity.
//! let (mut x, mut v, mut w) = (vec![Vector::zeros()], vec![Vector::zeros()], vec![Vector::zeros()]);
//! let (force, torque) = (vec![Vector::zeros()], vec![Vector::zeros()]);
//! let motion = Motions::from(vec![Motion::Free]);
//! let g = Vector::new(0.0, 0.0, -9.81);
//! let dt = 1e-4;
//! for _ in 0..10 {
//!     kick(&mut v, &mut w, &force, &torque, &[1.0], &[1.0], &motion, g, 0.5 * dt);
//!     drift(&mut x, &v, dt);
//!     kick(&mut v, &mut w, &force, &torque, &[1.0], &[1.0], &motion, g, 0.5 * dt);
//! }
//! assert!((x[0].z + 0.5 * 9.81 * 1e-6).abs() < 1e-15);
//!
//! // Two 4 mm glass beads on a 2.04e5 N/m spring: dt_crit = 2/sqrt(2 k / m).
//! let m = 2600.0 * 4.0 / 3.0 * std::f64::consts::PI * 2e-3f64.powi(3);
//! let dt_crit = critical_time_step(2.04e5, m, 1);
//! assert!((dt_crit - 2.0 / (2.0 * 2.04e5 / m).sqrt()).abs() < 1e-18);
//! ```

// A panic is no answer to bad input: errors are returned, and the few invariants left
// carry their reason (`#[expect(clippy::expect_used, reason = ...)]`).
#![deny(clippy::unwrap_used, clippy::expect_used)]
// No unsafe code here: the SIMD and prefetch intrinsics live in grainbond-geom.
#![forbid(unsafe_code)]

mod anderson;
mod critical;
mod critical_exact;
mod damping;
mod motion;
mod tangent;
mod tangent_pattern;
mod verlet;

pub use anderson::Anderson;
pub use critical::{Spheres, SpringConstants, StabilityRows, critical_time_step};
pub use critical_exact::{DENSE_DOF, Interaction, NetworkStiffness, time_step_of};
pub use damping::{Damping, damp};
pub use motion::{Motion, Motions};
pub use tangent::Tangent;
pub use tangent_pattern::TangentPattern;
pub use verlet::{drift, kick, kick_drift_predict};
