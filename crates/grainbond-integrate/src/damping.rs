//! Damping of the free particles' motion, for answers at rest or at the quasi-static limit
//! (docs/model.md section 5, "Damping"): Cundall's local non-viscous damping and global
//! viscous damping, applied to the forces and torques between their evaluation and the kicks.

use crate::motion::Motions;
use crate::verlet::same_lengths;
use grainbond_geom::math::{Real, Vector};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How much of the free particles' motion is damped. The default damps nothing.
///
/// ```
/// use grainbond_integrate::{Damping, Motion, Motions, damp};
/// use grainbond_geom::math::Vector;
///
/// // A particle moving along +x pushed along +x: local damping takes 70 % of the push away.
/// let (mut force, mut torque) = (vec![Vector::new(2.0, 0.0, 0.0)], vec![Vector::zeros()]);
/// let (velocity, spin) = (vec![Vector::new(1.0, 0.0, 0.0)], vec![Vector::zeros()]);
/// let motion = Motions::from(vec![Motion::Free]);
/// let damping = Damping { local: 0.7, viscous: 0.0 };
/// damp(&mut force, &mut torque, &velocity, &spin, &[1.0], &[1.0], &motion, Vector::zeros(), damping);
/// assert!((force[0].x - 0.6).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Damping {
    /// Cundall's local damping `alpha`, in `[0, 1)`: each component of a free particle's net
    /// force (gravity's weight with the rest) and torque loses `alpha` of its size against the
    /// sign of its velocity (spin) component, `F_k -= alpha |F_k + m g_k| sign(v_k)`. It
    /// vanishes where the forces balance.
    pub local: Real,
    /// Global viscous damping `c` (1/s): `F -= c m v`, `T -= c I w`.
    pub viscous: Real,
}

impl Damping {
    /// Whether it damps anything.
    pub fn is_active(&self) -> bool {
        self.local != 0.0 || self.viscous != 0.0
    }
}

/// `x`'s sign, 0 for 0: a particle at rest is not damped either way.
fn sign(x: Real) -> Real {
    if x == 0.0 { 0.0 } else { x.signum() }
}

/// `load` damped against the motion `rate` of a body of inertia `1/inv_inertia`, whose net load
/// is `load + weight`.
fn damped(load: Vector, weight: Vector, rate: Vector, inv_inertia: Real, damping: Damping) -> Vector {
    let net = load + weight;
    let local = Vector::from_fn(|k, _| damping.local * net[k].abs() * sign(rate[k]));
    load - local - rate * (damping.viscous / inv_inertia)
}

/// Damps the forces and torques of the free particles (fixed and driven ones keep theirs: they
/// are the reactions a scene measures) against their velocities and spins, under `gravity`.
/// Reads `velocity`, `spin`, `inv_mass`, `inv_inertia`, `motion`; writes `force`, `torque`.
#[allow(clippy::too_many_arguments)]
pub fn damp(
    force: &mut [Vector],
    torque: &mut [Vector],
    velocity: &[Vector],
    spin: &[Vector],
    inv_mass: &[Real],
    inv_inertia: &[Real],
    motion: &Motions,
    gravity: Vector,
    damping: Damping,
) {
    let (_, free) = motion.columns();
    same_lengths(
        force.len(),
        &[torque.len(), velocity.len(), spin.len(), inv_mass.len(), inv_inertia.len(), free.len()],
    );
    force.par_iter_mut().zip(torque.par_iter_mut()).enumerate().filter(|(i, _)| free[*i]).for_each(|(i, (f, t))| {
        *f = damped(*f, gravity / inv_mass[i], velocity[i], inv_mass[i], damping);
        *t = damped(*t, Vector::zeros(), spin[i], inv_inertia[i], damping);
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Motion, kick};

    /// A unit mass on a spring of stiffness `k` released from `x0` at rest, integrated by
    /// velocity Verlet with `damping`; the turning points' displacements, up to `cycles` of them.
    fn turning_points(k: Real, damping: Damping, cycles: usize) -> (Vec<Real>, Vec<Real>) {
        let motion = Motions::from(vec![Motion::Free]);
        let dt = 1e-3 * (1.0 / k).sqrt();
        let (mut x, mut v, mut w) = (1.0, vec![Vector::zeros()], vec![Vector::zeros()]);
        let mut force = vec![Vector::new(-k * x, 0.0, 0.0)];
        let mut torque = vec![Vector::zeros()];
        let (mut extremes, mut times) = (Vec::new(), Vec::new());
        let (mut step, mut last) = (0u64, 0.0);
        while extremes.len() < cycles {
            kick(&mut v, &mut w, &force, &torque, &[1.0], &[1.0], &motion, Vector::zeros(), 0.5 * dt);
            let before = last;
            x += v[0].x * dt;
            force[0] = Vector::new(-k * x, 0.0, 0.0);
            damp(&mut force, &mut torque, &v, &w, &[1.0], &[1.0], &motion, Vector::zeros(), damping);
            kick(&mut v, &mut w, &force, &torque, &[1.0], &[1.0], &motion, Vector::zeros(), 0.5 * dt);
            step += 1;
            last = v[0].x;
            if before != 0.0 && before.signum() != last.signum() {
                extremes.push(x.abs());
                times.push(step as Real * dt);
            }
        }
        (extremes, times)
    }

    #[test]
    fn local_damping_shrinks_each_swing_by_the_analytic_ratio() {
        // Out from the centre the damping stiffens the spring to k (1 + alpha), back towards it
        // softens it to k (1 - alpha): the energy of the two quarter swings gives amplitudes in
        // the ratio sqrt((1 - alpha)/(1 + alpha)) from one turning point to the next, and a half
        // period of (pi/2)(1/sqrt(1 + alpha) + 1/sqrt(1 - alpha))/omega.
        for alpha in [0.1, 0.3, 0.7] {
            let k: Real = 4.0;
            let (extremes, times) = turning_points(k, Damping { local: alpha, viscous: 0.0 }, 4);
            for pair in extremes.windows(2) {
                let ratio = pair[1] / pair[0];
                let expected = ((1.0 - alpha) / (1.0 + alpha)).sqrt();
                assert!((ratio / expected - 1.0).abs() < 1e-2, "alpha {alpha}: ratio {ratio}, expected {expected}");
            }
            let half_period =
                0.5 * std::f64::consts::PI / k.sqrt() * (1.0 / (1.0 + alpha).sqrt() + 1.0 / (1.0 - alpha).sqrt());
            let measured = times[2] - times[1];
            assert!(
                (measured / half_period - 1.0).abs() < 1e-2,
                "alpha {alpha}: {measured} s, expected {half_period} s"
            );
        }
    }

    #[test]
    fn viscous_damping_decays_as_the_damped_oscillator() {
        // x'' + c x' + k x = 0: turning points half a damped period apart, amplitudes in the
        // ratio exp(-c T_d / 4) with T_d = 2 pi / sqrt(k - c^2/4).
        let (k, c): (Real, Real) = (4.0, 0.4);
        let (extremes, times) = turning_points(k, Damping { local: 0.0, viscous: c }, 4);
        let period = 2.0 * std::f64::consts::PI / (k - 0.25 * c * c).sqrt();
        let expected = (-0.25 * c * period).exp();
        for pair in extremes.windows(2) {
            assert!(
                (pair[1] / pair[0] / expected - 1.0).abs() < 1e-2,
                "ratio {}, expected {expected}",
                pair[1] / pair[0]
            );
        }
        assert!(((times[3] - times[1]) / period - 1.0).abs() < 1e-2);
    }

    #[test]
    fn local_damping_brings_a_weight_on_a_spring_to_its_static_rest() {
        // The weight is part of the net force damped: the mass settles where the spring holds
        // it, x = -m g / k, not anywhere within a band of |k x + m g| < alpha k |x|.
        let (k, g, dt) = (4.0, Vector::new(-1.0, 0.0, 0.0), 1e-3);
        let motion = Motions::from(vec![Motion::Free]);
        let (mut x, mut v, mut w) = (0.0, vec![Vector::zeros()], vec![Vector::zeros()]);
        let (mut force, mut torque) = (vec![Vector::zeros()], vec![Vector::zeros()]);
        for _ in 0..200_000 {
            kick(&mut v, &mut w, &force, &torque, &[1.0], &[1.0], &motion, g, 0.5 * dt);
            x += v[0].x * dt;
            force[0] = Vector::new(-k * x, 0.0, 0.0);
            damp(&mut force, &mut torque, &v, &w, &[1.0], &[1.0], &motion, g, Damping { local: 0.7, viscous: 0.0 });
            kick(&mut v, &mut w, &force, &torque, &[1.0], &[1.0], &motion, g, 0.5 * dt);
        }
        assert!((x + 0.25).abs() < 1e-9, "at rest at {x} m, the spring holds the weight at -0.25 m");
    }

    #[test]
    fn fixed_particles_and_zero_damping_keep_their_forces() {
        let motion = Motions::from(vec![Motion::Fixed, Motion::Free]);
        let start = vec![Vector::new(1.0, -2.0, 3.0); 2];
        let (mut force, mut torque) = (start.clone(), start.clone());
        let rate = vec![Vector::new(1.0, 1.0, 1.0); 2];
        damp(&mut force, &mut torque, &rate, &rate, &[1.0; 2], &[1.0; 2], &motion, Vector::zeros(), Damping::default());
        assert_eq!((force.clone(), torque.clone()), (start.clone(), start.clone()));
        damp(
            &mut force,
            &mut torque,
            &rate,
            &rate,
            &[1.0; 2],
            &[1.0; 2],
            &motion,
            Vector::zeros(),
            Damping { local: 0.5, viscous: 1.0 },
        );
        assert_eq!(force[0], start[0]);
        assert_eq!(force[1], Vector::new(1.0 - 0.5 - 1.0, -2.0 - 1.0 - 1.0, 3.0 - 1.5 - 1.0));
    }
}
