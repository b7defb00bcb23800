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
    let loads = Loads { force, torque, inv_mass, inv_inertia, motion, gravity }.checked(velocity.len());
    same_lengths(velocity.len(), &[spin.len()]);
    velocity.par_chunks_mut(PARALLEL_GRAIN).zip(spin.par_chunks_mut(PARALLEL_GRAIN)).enumerate().for_each(
        |(c, (velocity, spin))| {
            let loads = loads.chunk(c, velocity.len());
            widest(
                #[inline(always)]
                move || {
                    for (i, (v, w)) in velocity.iter_mut().zip(spin.iter_mut()).enumerate() {
                        loads.kick(i, v, w, h);
                    }
                },
            )
        },
    );
}

/// Panics unless every one of `lengths` is `n`: per-particle slices of different lengths are a
/// caller's bug, not a state of the run.
fn same_lengths(n: usize, lengths: &[usize]) {
    assert!(lengths.iter().all(|&len| len == n), "per-particle slices of different lengths: {n} and {lengths:?}");
}

/// What a kick reads of every particle, and gravity.
#[derive(Clone, Copy)]
struct Loads<'a> {
    force: &'a [Vector],
    torque: &'a [Vector],
    inv_mass: &'a [Real],
    inv_inertia: &'a [Real],
    motion: &'a [Motion],
    gravity: Vector,
}

impl Loads<'_> {
    /// Itself, checked to hold `n` entries a slice.
    fn checked(self, n: usize) -> Self {
        let lengths =
            [self.force.len(), self.torque.len(), self.inv_mass.len(), self.inv_inertia.len(), self.motion.len()];
        same_lengths(n, &lengths);
        self
    }

    /// The entries of chunk `c` (of [`PARALLEL_GRAIN`] particles), `len` of them.
    fn chunk(&self, c: usize, len: usize) -> Self {
        let at = c * PARALLEL_GRAIN..c * PARALLEL_GRAIN + len;
        Self {
            force: &self.force[at.clone()],
            torque: &self.torque[at.clone()],
            inv_mass: &self.inv_mass[at.clone()],
            inv_inertia: &self.inv_inertia[at.clone()],
            motion: &self.motion[at],
            gravity: self.gravity,
        }
    }

    /// Kicks particle `i`'s velocity `v` and spin `w` by `h`: `v += (F/m + g) h`,
    /// `w += T/I h` if it is free, else sets its prescribed velocity and zero spin.
    #[inline(always)]
    fn kick(&self, i: usize, v: &mut Vector, w: &mut Vector, h: Real) {
        match self.motion[i].prescribed_velocity() {
            None => {
                *v += (self.force[i] * self.inv_mass[i] + self.gravity) * h;
                *w += self.torque[i] * (self.inv_inertia[i] * h);
            }
            Some(prescribed) => {
                *v = prescribed;
                *w = Vector::zeros();
            }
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
    let loads = Loads { force, torque, inv_mass, inv_inertia, motion, gravity }.checked(n);
    same_lengths(n, &[velocity.len(), spin.len(), predicted_velocity.len(), predicted_spin.len()]);
    position
        .par_chunks_mut(PARALLEL_GRAIN)
        .zip(velocity.par_chunks_mut(PARALLEL_GRAIN))
        .zip(spin.par_chunks_mut(PARALLEL_GRAIN))
        .zip(predicted_velocity.par_chunks_mut(PARALLEL_GRAIN).zip(predicted_spin.par_chunks_mut(PARALLEL_GRAIN)))
        .enumerate()
        .for_each(|(c, (((position, velocity), spin), (predicted_velocity, predicted_spin)))| {
            let loads = loads.chunk(c, position.len());
            widest(
                #[inline(always)]
                move || {
                    for i in 0..position.len() {
                        let (v, w) = (&mut velocity[i], &mut spin[i]);
                        loads.kick(i, v, w, h);
                        position[i] += *v * dt;
                        let (pv, pw) = (&mut predicted_velocity[i], &mut predicted_spin[i]);
                        (*pv, *pw) = (*v, *w);
                        loads.kick(i, pv, pw, h);
                    }
                },
            )
        });
}
