//! Velocity Verlet kernels over structure-of-arrays particle state.
//!
//! Each kernel reads and writes only the slices it takes; all slices have one entry per
//! particle. Kernels run in parallel (rayon) over particles: each entry depends on its own
//! particle only, so results are the same for any thread count.

use crate::motion::Motion;
use grainbond_geom::isa::widest;
use grainbond_geom::math::{Real, Vector};
use rayon::prelude::*;

/// Particles a kernel hands a thread at a time (below this many it runs on one: splitting
/// costs more).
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
    let n = velocity.len();
    same_lengths(n, &[spin.len(), force.len(), torque.len(), inv_mass.len(), inv_inertia.len(), motion.len()]);
    velocity.par_chunks_mut(PARALLEL_GRAIN).zip(spin.par_chunks_mut(PARALLEL_GRAIN)).enumerate().for_each(
        |(c, (velocity, spin))| {
            let at = c * PARALLEL_GRAIN..c * PARALLEL_GRAIN + velocity.len();
            let (force, torque) = (&force[at.clone()], &torque[at.clone()]);
            let (inv_mass, inv_inertia, motion) = (&inv_mass[at.clone()], &inv_inertia[at.clone()], &motion[at]);
            widest(
                #[inline(always)]
                || {
                    for i in 0..velocity.len() {
                        let (v, w) = (&mut velocity[i], &mut spin[i]);
                        kick_one(v, w, &force[i], &torque[i], inv_mass[i], inv_inertia[i], &motion[i], gravity, h);
                    }
                },
            )
        },
    );
}

/// Panics unless every length in `others` is `n`: a caller's bug, not a state of the run.
fn same_lengths(n: usize, others: &[usize]) {
    assert!(others.iter().all(|&len| len == n), "per-particle slices of different lengths: {n} and {others:?}");
}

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
    let n = position.len();
    let lengths = [velocity.len(), spin.len(), predicted_velocity.len(), predicted_spin.len(), force.len()];
    same_lengths(n, &lengths);
    same_lengths(n, &[torque.len(), inv_mass.len(), inv_inertia.len(), motion.len()]);
    position
        .par_chunks_mut(PARALLEL_GRAIN)
        .zip(velocity.par_chunks_mut(PARALLEL_GRAIN))
        .zip(spin.par_chunks_mut(PARALLEL_GRAIN))
        .zip(predicted_velocity.par_chunks_mut(PARALLEL_GRAIN).zip(predicted_spin.par_chunks_mut(PARALLEL_GRAIN)))
        .enumerate()
        .for_each(|(c, (((position, velocity), spin), (predicted_velocity, predicted_spin)))| {
            let at = c * PARALLEL_GRAIN..c * PARALLEL_GRAIN + position.len();
            let (force, torque) = (&force[at.clone()], &torque[at.clone()]);
            let (inv_mass, inv_inertia, motion) = (&inv_mass[at.clone()], &inv_inertia[at.clone()], &motion[at]);
            widest(
                #[inline(always)]
                || {
                    for i in 0..position.len() {
                        let (f, t, m, inertia, motion) =
                            (&force[i], &torque[i], inv_mass[i], inv_inertia[i], &motion[i]);
                        let (v, w) = (&mut velocity[i], &mut spin[i]);
                        kick_one(v, w, f, t, m, inertia, motion, gravity, h);
                        position[i] += *v * dt;
                        let (pv, pw) = (&mut predicted_velocity[i], &mut predicted_spin[i]);
                        (*pv, *pw) = (*v, *w);
                        kick_one(pv, pw, f, t, m, inertia, motion, gravity, h);
                    }
                },
            )
        });
}
