//! Velocity Verlet kernels over structure-of-arrays particle state.
//!
//! Each kernel reads and writes only the slices it takes; all slices have one entry per
//! particle. Kernels run in parallel (rayon) over particles: each entry depends on its own
//! particle only, so results are the same for any thread count.

use crate::motion::Motion;
use grainbond_geom::math::{Real, Vector};
use rayon::prelude::*;

/// Below this many particles a kernel runs on one thread: splitting costs more.
const PARALLEL_GRAIN: usize = 1024;

/// Half kick: `v += (F/m + g) h`, `w += T/I h` for free particles; prescribed velocity and
/// zero spin for fixed and driven ones. Reads `force`, `torque`, `inv_mass`, `inv_inertia`,
/// `motion`; writes `velocity`, `spin`.
#[allow(clippy::too_many_arguments)]
pub fn kick(
    velocity: &mut [Vector],
    spin: &mut [Vector],
    force: &[Vector],
    torque: &[Vector],
    inv_mass: &[Real],
    inv_inertia: &[Real],
    motion: &[Motion],
    gravity: Vector,
    h: Real,
) {
    velocity.par_iter_mut().zip(spin.par_iter_mut()).enumerate().with_min_len(PARALLEL_GRAIN).for_each(
        |(i, (v, w))| match motion[i].prescribed_velocity() {
            None => {
                *v += (force[i] * inv_mass[i] + gravity) * h;
                *w += torque[i] * (inv_inertia[i] * h);
            }
            Some(prescribed) => {
                *v = prescribed;
                *w = Vector::zeros();
            }
        },
    );
}

/// Drift: `x += v dt`. Reads `velocity`; writes `position`.
pub fn drift(position: &mut [Vector], velocity: &[Vector], dt: Real) {
    position.par_iter_mut().zip(velocity).with_min_len(PARALLEL_GRAIN).for_each(|(x, v)| *x += v * dt);
}

/// The velocities predicted for the end of the step, `v + (F_old/m + g) h` and `w + T_old/I h`
/// (prescribed ones unchanged), at which the next forces are evaluated. Reads `velocity`,
/// `spin`, the previous `force` and `torque`, `inv_mass`, `inv_inertia`, `motion`; writes
/// `predicted_velocity`, `predicted_spin`.
#[allow(clippy::too_many_arguments)]
pub fn predict_velocities(
    predicted_velocity: &mut [Vector],
    predicted_spin: &mut [Vector],
    velocity: &[Vector],
    spin: &[Vector],
    force: &[Vector],
    torque: &[Vector],
    inv_mass: &[Real],
    inv_inertia: &[Real],
    motion: &[Motion],
    gravity: Vector,
    h: Real,
) {
    predicted_velocity.copy_from_slice(velocity);
    predicted_spin.copy_from_slice(spin);
    kick(predicted_velocity, predicted_spin, force, torque, inv_mass, inv_inertia, motion, gravity, h);
}
