//! Velocity Verlet kernels over structure-of-arrays particle state.
//!
//! Each kernel reads and writes only the slices it takes; all slices have one entry per
//! particle. Kernels run in parallel (rayon) over particles: each entry depends on its own
//! particle only, so results are the same for any thread count.

use crate::motion::Motion;
use grainbond_geom::math::{Real, Vector};
use rayon::prelude::*;

/// Below this many particles a kernel runs on one thread: splitting costs more.
const PARALLEL_GRAIN: usize = 512;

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
        |(i, (v, w))| kick_one(v, w, &force[i], &torque[i], inv_mass[i], inv_inertia[i], &motion[i], gravity, h),
    );
}

/// The half kick of one particle (see [`kick`]).
#[allow(clippy::too_many_arguments)]
#[inline]
fn kick_one(
    v: &mut Vector,
    w: &mut Vector,
    force: &Vector,
    torque: &Vector,
    inv_mass: Real,
    inv_inertia: Real,
    motion: &Motion,
    gravity: Vector,
    h: Real,
) {
    match motion.prescribed_velocity() {
        None => {
            *v += (force * inv_mass + gravity) * h;
            *w += torque * (inv_inertia * h);
        }
        Some(prescribed) => {
            *v = prescribed;
            *w = Vector::zeros();
        }
    }
}

/// Drift: `x += v dt`. Reads `velocity`; writes `position`.
pub fn drift(position: &mut [Vector], velocity: &[Vector], dt: Real) {
    position.par_iter_mut().zip(velocity).with_min_len(PARALLEL_GRAIN).for_each(|(x, v)| *x += v * dt);
}

/// The opening of a step in one pass over the particles: the half [`kick`] with the forces of
/// the last evaluation, the [`drift`] by `dt`, and the velocities predicted for the end of
/// the step, `v + (F_old/m + g) dt/2` and `w + T_old/I dt/2` (prescribed ones unchanged), at
/// which the next forces are evaluated. The same arithmetic as the three kernels one after
/// the other, bitwise. Writes `position`, `velocity`, `spin`, `predicted_velocity`,
/// `predicted_spin`.
#[allow(clippy::too_many_arguments)]
pub fn kick_drift_predict(
    position: &mut [Vector],
    velocity: &mut [Vector],
    spin: &mut [Vector],
    predicted_velocity: &mut [Vector],
    predicted_spin: &mut [Vector],
    force: &[Vector],
    torque: &[Vector],
    inv_mass: &[Real],
    inv_inertia: &[Real],
    motion: &[Motion],
    gravity: Vector,
    dt: Real,
) {
    let h = 0.5 * dt;
    position
        .par_iter_mut()
        .zip(velocity.par_iter_mut())
        .zip(spin.par_iter_mut())
        .zip(predicted_velocity.par_iter_mut().zip(predicted_spin.par_iter_mut()))
        .enumerate()
        .with_min_len(PARALLEL_GRAIN)
        .for_each(|(i, (((x, v), w), (pv, pw)))| {
            let (f, t, m, inertia, motion) = (&force[i], &torque[i], inv_mass[i], inv_inertia[i], &motion[i]);
            kick_one(v, w, f, t, m, inertia, motion, gravity, h);
            *x += *v * dt;
            (*pv, *pw) = (*v, *w);
            kick_one(pv, pw, f, t, m, inertia, motion, gravity, h);
        });
}
