//! Velocity Verlet kernels over structure-of-arrays particle state.
//!
//! Each kernel reads and writes only the slices it takes; all slices have one entry per
//! particle. Kernels run in parallel (rayon) over particles: each entry depends on its own
//! particle only, so results are the same for any thread count.

use crate::motion::{Motion, Motions};
use grainbond_geom::isa::{Isa, widest};
use grainbond_geom::lanes::{F, LANES, Run};
use grainbond_geom::math::{Real, Vector};
use rayon::prelude::*;

/// The most particles a kernel hands a thread at a time.
const PARALLEL_GRAIN: usize = 512;

/// The fewest particles a kernel hands a thread at a time (below twice this many it runs on
/// one: splitting costs more).
const MIN_GRAIN: usize = 128;

/// Particles a kernel hands a thread at a time for `n` particles: four pieces a thread where
/// [`PARALLEL_GRAIN`] would give fewer (the 1,351 beads of the hourglass: 3 pieces of 512 leave
/// one thread of two twice the work of the other), a multiple of the lanes.
fn grain(n: usize) -> usize {
    n.div_ceil(4 * rayon::current_num_threads()).next_multiple_of(LANES).clamp(MIN_GRAIN, PARALLEL_GRAIN)
}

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
    motion: &Motions,
    gravity: Vector,
    h: Real,
) {
    let (motion, free) = motion.columns();
    let loads = Loads { force: &[], torque: &[], inv_mass, inv_inertia, motion, free, gravity }.checked(velocity.len());
    same_lengths(velocity.len(), &[spin.len(), force.len(), torque.len()]);
    let grain = grain(velocity.len());
    let forces = force.par_chunks(grain).zip(torque.par_chunks(grain));
    velocity.par_chunks_mut(grain).zip(spin.par_chunks_mut(grain)).zip(forces).enumerate().for_each(
        |(c, ((velocity, spin), (force, torque)))| {
            let loads = loads.chunk(c * grain, force, torque);
            widest(
                #[inline(always)]
                move || {
                    grainbond_geom::with_lanes!(|isa| {
                        let mut i = 0;
                        while i < velocity.len() {
                            if let (Some(v), Some(w)) = (velocity[i..].first_chunk_mut(), spin[i..].first_chunk_mut())
                                && loads.all_free(i)
                            {
                                let (kicked_v, kicked_w) =
                                    loads.kick_four(isa, i, Run::load(isa, v), Run::load(isa, w), h);
                                kicked_v.store(v);
                                kicked_w.store(w);
                                i += LANES;
                            } else {
                                loads.kick(i, &mut velocity[i], &mut spin[i], h);
                                i += 1;
                            }
                        }
                    })
                },
            )
        },
    );
}

/// Panics unless every one of `lengths` is `n`: per-particle slices of different lengths are a
/// caller's bug, not a state of the run.
pub(crate) fn same_lengths(n: usize, lengths: &[usize]) {
    assert!(lengths.iter().all(|&len| len == n), "per-particle slices of different lengths: {n} and {lengths:?}");
}

/// What a kick reads of every particle (of a chunk), and gravity.
#[derive(Clone, Copy)]
struct Loads<'a> {
    force: &'a [Vector],
    torque: &'a [Vector],
    inv_mass: &'a [Real],
    inv_inertia: &'a [Real],
    motion: &'a [Motion],
    /// Whether each particle is free (its `motion` is [`Motion::Free`]).
    free: &'a [bool],
    gravity: Vector,
}

impl Loads<'_> {
    /// Itself, checked to hold `n` entries a slice but for the forces and torques, which
    /// [`Loads::chunk`] gives.
    fn checked(self, n: usize) -> Self {
        same_lengths(n, &[self.inv_mass.len(), self.inv_inertia.len(), self.motion.len(), self.free.len()]);
        self
    }

    /// The entries of the chunk of particles from `first` on, with their `force` and `torque`.
    fn chunk<'b>(&'b self, first: usize, force: &'b [Vector], torque: &'b [Vector]) -> Loads<'b> {
        let at = first..first + force.len();
        Loads {
            force,
            torque,
            inv_mass: &self.inv_mass[at.clone()],
            inv_inertia: &self.inv_inertia[at.clone()],
            motion: &self.motion[at.clone()],
            free: &self.free[at],
            gravity: self.gravity,
        }
    }

    /// Whether the four particles from `i` on are all free.
    #[inline(always)]
    fn all_free(&self, i: usize) -> bool {
        self.free[i..i + LANES] == [true; LANES]
    }

    /// [`Loads::kick`] of the four free particles from `i` on, their velocities `v` and spins
    /// `w`, in the lanes of `isa`: the same operations in the same order, bitwise.
    #[inline(always)]
    fn kick_four<S: Isa>(&self, isa: S, i: usize, v: Run<S>, w: Run<S>, h: Real) -> (Run<S>, Run<S>) {
        let (dv, dw) = self.increments_four(isa, i, h);
        (v + dv, w + dw)
    }

    /// What a kick by `h` adds to the velocities and spins of the four free particles from `i`
    /// on: `(F/m + g) h` and `T (h/I)`.
    #[inline(always)]
    #[expect(clippy::expect_used, reason = "callers pass an `i` with `i + LANES <= len`")]
    fn increments_four<S: Isa>(&self, isa: S, i: usize, h: Real) -> (Run<S>, Run<S>) {
        let vectors = |x: &[Vector]| Run::load(isa, x[i..].first_chunk().expect("four particles"));
        let numbers = |x: &[Real]| {
            let four: &[Real; LANES] = x[i..].first_chunk().expect("four particles");
            F::from_fn(isa, |l| four[l])
        };
        let inv_mass = Run::spread(numbers(self.inv_mass));
        let dv = (vectors(self.force) * inv_mass + Run::splat(isa, self.gravity)).scale(h);
        let dw = vectors(self.torque) * Run::spread(numbers(self.inv_inertia) * F::splat(isa, h));
        (dv, dw)
    }

    /// Kicks particle `i`'s velocity `v` and spin `w` by `h`: `v += (F/m + g) h`,
    /// `w += T/I h` if it is free, else sets its prescribed velocity and zero spin.
    #[inline(always)]
    fn kick(&self, i: usize, v: &mut Vector, w: &mut Vector, h: Real) {
        let prescribed = if self.free[i] { None } else { self.motion[i].prescribed_velocity() };
        match prescribed {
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
    let grain = grain(position.len());
    position.par_iter_mut().zip(velocity).with_min_len(grain).for_each(|(x, v)| *x += v * dt);
}

/// The opening of a step in one pass over the particles: the half [`kick`] with the forces of
/// the last evaluation, the [`drift`] by `dt`, and the velocities predicted for the end of
/// the step, `v + (F_old/m + g) dt/2` and `w + T_old/I dt/2` (prescribed ones unchanged), at
/// which the next forces are evaluated. The same arithmetic as the three kernels one after
/// the other, bitwise. Writes `position`, `velocity`, `spin`, `predicted_velocity`,
/// `predicted_spin`, then clears `force` and `torque` (read by then), which the evaluation of
/// the step's forces sums into: cleared here, while they are in cache, rather than in a pass
/// of their own. Returns how far a particle drifted at most, `sqrt(3) dt` times the largest
/// magnitude of a component of a velocity it drifted at (m), for a neighbour list to know.
/// With `closing_pending`, the velocities are those of the middle of the last step, whose
/// closing half kick (with the same forces) comes first, bitwise as a [`kick`] would give it.
#[allow(clippy::too_many_arguments)]
pub fn kick_drift_predict(
    position: &mut [Vector],
    velocity: &mut [Vector],
    spin: &mut [Vector],
    predicted_velocity: &mut [Vector],
    predicted_spin: &mut [Vector],
    force: &mut [Vector],
    torque: &mut [Vector],
    inv_mass: &[Real],
    inv_inertia: &[Real],
    motion: &Motions,
    gravity: Vector,
    dt: Real,
    closing_pending: bool,
) -> Real {
    let h = 0.5 * dt;
    let n = position.len();
    let (motion, free) = motion.columns();
    let loads = Loads { force: &[], torque: &[], inv_mass, inv_inertia, motion, free, gravity }.checked(n);
    let lengths =
        [velocity.len(), spin.len(), predicted_velocity.len(), predicted_spin.len(), force.len(), torque.len()];
    same_lengths(n, &lengths);
    let grain = grain(n);
    let forces = force.par_chunks_mut(grain).zip(torque.par_chunks_mut(grain));
    let fastest = position
        .par_chunks_mut(grain)
        .zip(velocity.par_chunks_mut(grain))
        .zip(spin.par_chunks_mut(grain))
        .zip(predicted_velocity.par_chunks_mut(grain).zip(predicted_spin.par_chunks_mut(grain)))
        .zip(forces)
        .enumerate()
        .map(|(c, ((((position, velocity), spin), (predicted_velocity, predicted_spin)), (force, torque)))| {
            let loads = loads.chunk(c * grain, force, torque);
            let fastest = widest(
                #[inline(always)]
                move || {
                    grainbond_geom::with_lanes!(|isa| {
                        let (mut fastest, mut fastest_lanes) = (0.0, F::splat(isa, 0.0));
                        let mut i = 0;
                        while i < position.len() {
                            if i + LANES <= position.len() && loads.all_free(i) {
                                #[expect(clippy::expect_used, reason = "`i + LANES <= len` was tested")]
                                let [x, v, w, pv, pw] = [
                                    &mut *position,
                                    &mut *velocity,
                                    &mut *spin,
                                    &mut *predicted_velocity,
                                    &mut *predicted_spin,
                                ]
                                .map(|x| x[i..].first_chunk_mut::<LANES>().expect("four particles"));
                                let (dv, dw) = loads.increments_four(isa, i, h);
                                let (mut kicked_v, mut kicked_w) = (Run::load(isa, v), Run::load(isa, w));
                                if closing_pending {
                                    (kicked_v, kicked_w) = (kicked_v + dv, kicked_w + dw);
                                }
                                let (kicked_v, kicked_w) = (kicked_v + dv, kicked_w + dw);
                                (Run::load(isa, x) + kicked_v.scale(dt)).store(x);
                                fastest_lanes = kicked_v.largest_magnitude(fastest_lanes);
                                kicked_v.store(v);
                                kicked_w.store(w);
                                (kicked_v + dv).store(pv);
                                (kicked_w + dw).store(pw);
                                i += LANES;
                            } else {
                                let (v, w) = (&mut velocity[i], &mut spin[i]);
                                if closing_pending {
                                    loads.kick(i, v, w, h);
                                }
                                loads.kick(i, v, w, h);
                                position[i] += *v * dt;
                                fastest = v.amax().max(fastest);
                                let (pv, pw) = (&mut predicted_velocity[i], &mut predicted_spin[i]);
                                (*pv, *pw) = (*v, *w);
                                loads.kick(i, pv, pw, h);
                                i += 1;
                            }
                        }
                        fastest_lanes.0.into_iter().fold(fastest, Real::max)
                    })
                },
            );
            force.fill(Vector::zeros());
            torque.fill(Vector::zeros());
            fastest
        })
        .reduce(|| 0.0, Real::max);
    // |v| <= sqrt(3) max |v_c|; the rounding of `x + v dt` is far below the bound's slack.
    3.0_f64.sqrt() * fastest * dt
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Particles in every position of the four-particle groups, some of them fixed or driven
    /// (a group of four free ones goes through the lanes, the others one by one).
    struct Sample {
        force: Vec<Vector>,
        torque: Vec<Vector>,
        inv_mass: Vec<Real>,
        inv_inertia: Vec<Real>,
        motion: Motions,
        velocity: Vec<Vector>,
        spin: Vec<Vector>,
    }

    fn sample(n: usize) -> Sample {
        let vector =
            |k: usize, s: Real| Vector::new(s * (k % 7) as Real - 0.3, s / (k + 1) as Real, -s * (k % 3) as Real);
        let motion = |k: usize| match k % 9 {
            5 => Motion::Fixed,
            7 => Motion::Driven(Vector::new(0.0, 0.0, 0.01)),
            _ => Motion::Free,
        };
        Sample {
            force: (0..n).map(|k| vector(k, 1e-3)).collect(),
            torque: (0..n).map(|k| vector(k + 2, 1e-6)).collect(),
            inv_mass: (0..n).map(|k| 1e4 / (1.0 + k as Real / 3.0)).collect(),
            inv_inertia: (0..n).map(|k| 1e9 / (1.0 + k as Real / 5.0)).collect(),
            motion: (0..n).map(motion).collect(),
            velocity: (0..n).map(|k| vector(k + 1, 0.01)).collect(),
            spin: (0..n).map(|k| vector(k + 4, 3.0)).collect(),
        }
    }

    /// What a step changes: positions, velocities, spins, their predictions and the sums.
    struct State {
        x: Vec<Vector>,
        v: Vec<Vector>,
        w: Vec<Vector>,
        pv: Vec<Vector>,
        pw: Vec<Vector>,
        force: Vec<Vector>,
        torque: Vec<Vector>,
    }

    impl State {
        /// The sample's velocities, spins and forces at positions `x`.
        fn of(s: &Sample, x: Vec<Vector>) -> State {
            let zeros = vec![Vector::zeros(); x.len()];
            let (v, w, force, torque) = (s.velocity.clone(), s.spin.clone(), s.force.clone(), s.torque.clone());
            State { x, v, w, pv: zeros.clone(), pw: zeros, force, torque }
        }

        /// [`kick_drift_predict`] of the sample's particles.
        fn open(&mut self, s: &Sample, g: Vector, dt: Real, closing_pending: bool) {
            let (x, v, w, pv, pw) = (&mut self.x, &mut self.v, &mut self.w, &mut self.pv, &mut self.pw);
            let (f, t) = (&mut self.force, &mut self.torque);
            kick_drift_predict(x, v, w, pv, pw, f, t, &s.inv_mass, &s.inv_inertia, &s.motion, g, dt, closing_pending);
        }
    }

    /// The half kick of docs/model.md section 5 for one particle, written out.
    fn kicked(s: &Sample, k: usize, v: Vector, w: Vector, g: Vector, h: Real) -> (Vector, Vector) {
        match s.motion[k] {
            Motion::Free => (v + (s.force[k] * s.inv_mass[k] + g) * h, w + s.torque[k] * (s.inv_inertia[k] * h)),
            Motion::Fixed => (Vector::zeros(), Vector::zeros()),
            Motion::Driven(u) => (u, Vector::zeros()),
        }
    }

    #[test]
    fn every_particle_gets_its_own_kick_bitwise() {
        let (g, dt) = (Vector::new(0.0, 0.0, -9.81), 1e-6);
        for n in [1, 3, 4, 9, 23, 1100] {
            let s = sample(n);
            let (mut v, mut w) = (s.velocity.clone(), s.spin.clone());
            kick(&mut v, &mut w, &s.force, &s.torque, &s.inv_mass, &s.inv_inertia, &s.motion, g, 0.5 * dt);
            let x0: Vec<Vector> = (0..n).map(|k| Vector::new(k as Real * 4e-3, 1e-3, -2e-3)).collect();
            // Opening a step, after a step closed by its own kick or with its closing kick left
            // pending (the same forces give it first).
            for closing_pending in [false, true] {
                let mut state = State::of(&s, x0.clone());
                state.open(&s, g, dt, closing_pending);
                for k in 0..n {
                    let (mut ev, mut ew) = (s.velocity[k], s.spin[k]);
                    if closing_pending {
                        (ev, ew) = kicked(&s, k, ev, ew, g, 0.5 * dt);
                    } else {
                        assert_eq!((v[k], w[k]), kicked(&s, k, ev, ew, g, 0.5 * dt), "kick of particle {k} of {n}");
                    }
                    let (ev, ew) = kicked(&s, k, ev, ew, g, 0.5 * dt);
                    let case = format!("particle {k} of {n}, closing kick pending: {closing_pending}");
                    assert_eq!((state.v[k], state.w[k]), (ev, ew), "opening kick of {case}");
                    assert_eq!(state.x[k], x0[k] + ev * dt, "drift of {case}");
                    let predicted = kicked(&s, k, ev, ew, g, 0.5 * dt);
                    assert_eq!((state.pv[k], state.pw[k]), predicted, "prediction of {case}");
                    let sums = (state.force[k], state.torque[k]);
                    assert_eq!(sums, (Vector::zeros(), Vector::zeros()), "sums of {case}");
                }
            }
        }
    }

    /// Velocity Verlet is exact for a constant acceleration: a free particle under a constant
    /// force and gravity follows `x0 + v0 t + (F/m + g) t^2 / 2` to rounding, whether every
    /// step closes with its own kick or leaves it to the next step's opening.
    #[test]
    fn a_constant_force_gives_the_parabola() {
        let (closed, fused) = (parabola(false), parabola(true));
        let bits = |v: &[Vector]| v.iter().map(|v| v.map(Real::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&closed.x), bits(&fused.x));
        assert_eq!(bits(&closed.v), bits(&fused.v));
        assert_eq!(bits(&closed.w), bits(&fused.w));
    }

    fn parabola(fused: bool) -> State {
        let n = 9;
        let s = sample(n);
        let (g, dt, steps) = (Vector::new(0.0, 0.0, -9.81), 1e-5, 1000);
        let mut state = State::of(&s, vec![Vector::zeros(); n]);
        for step in 0..steps {
            state.open(&s, g, dt, fused && step > 0);
            // The evaluation of the step's forces, which are constant.
            state.force.copy_from_slice(&s.force);
            state.torque.copy_from_slice(&s.torque);
            if !fused || step + 1 == steps {
                let (v, w, f, t) = (&mut state.v, &mut state.w, &state.force, &state.torque);
                kick(v, w, f, t, &s.inv_mass, &s.inv_inertia, &s.motion, g, 0.5 * dt);
            }
        }
        let State { x, v, w, .. } = &state;
        let t = steps as Real * dt;
        for k in (0..n).filter(|&k| s.motion[k] == Motion::Free) {
            let a = s.force[k] * s.inv_mass[k] + g;
            let expected = s.velocity[k] * t + a * (0.5 * t * t);
            assert!((x[k] - expected).norm() < 1e-12 * expected.norm(), "particle {k}: {} vs {expected}", x[k]);
            let velocity = s.velocity[k] + a * t;
            assert!((v[k] - velocity).norm() < 1e-12 * velocity.norm(), "particle {k}: {} vs {velocity}", v[k]);
            let spin = s.spin[k] + s.torque[k] * (s.inv_inertia[k] * t);
            assert!((w[k] - spin).norm() < 1e-9 * spin.norm(), "particle {k}: {} vs {spin}", w[k]);
        }
        assert_eq!(x[5], Vector::zeros(), "a fixed particle stays");
        let driven = Vector::new(0.0, 0.0, 0.01) * t;
        assert!((x[7] - driven).norm() < 1e-12 * driven.norm(), "a driven one moves at its velocity: {}", x[7]);
        state
    }
}
