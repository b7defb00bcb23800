//! The frictional contact: the four laws composed into forces and torques on both bodies.

use crate::history::ContactHistory;
use crate::material::PairParameters;
use crate::normal::normal_force;
use crate::rolling::rolling_spring;
use crate::tangential::tangential_spring;
use crate::torsion::torsion_spring;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{PairGeometry, PairKinematics};

/// Forces and torques of one pair interaction. The force on `j` is `-force_i`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForces {
    /// Total force on `i` (N).
    pub force_i: Vector,
    /// Torque on `i` (N m).
    pub torque_i: Vector,
    /// Torque on `j` (N m); unused for a wall.
    pub torque_j: Vector,
    /// Normal force magnitude, positive in compression (N).
    pub normal: Real,
    /// Tangential force on `i` (N).
    pub tangential: Vector,
}

/// Advances the springs of a touching pair (`geometry.overlap > 0`) by `dt` and returns its
/// forces and torques (docs/model.md section 3), for one relative motion of the pair over the step.
pub fn frictional_contact(
    geometry: &PairGeometry,
    kinematics: &PairKinematics,
    params: &PairParameters,
    history: &mut ContactHistory,
    dt: Real,
) -> ContactForces {
    frictional_contact_over_step(geometry, kinematics, kinematics, params, history, dt)
}

/// [`frictional_contact`] for an integrator that tells apart the relative motion `drift`
/// that moved the pair during the step (it stretches the springs) and the relative velocity
/// `current` at the end of the step (it drives the dashpots); see [`SpringLaw::update`].
///
/// [`SpringLaw::update`]: crate::SpringLaw::update
#[inline(always)]
pub fn frictional_contact_over_step(
    geometry: &PairGeometry,
    drift: &PairKinematics,
    current: &PairKinematics,
    params: &PairParameters,
    history: &mut ContactHistory,
    dt: Real,
) -> ContactForces {
    let n = geometry.normal;
    let f_n = normal_force(geometry.overlap, current.normal_speed, params);
    let f_t =
        tangential_spring(params, f_n).update(&mut history.tangential, &n, &drift.tangential, &current.tangential, dt);
    let mut torque_i = -geometry.corrected_radius_i * n.cross(&f_t);
    let mut torque_j = if geometry.is_wall() { Vector::zeros() } else { -geometry.corrected_radius_j * n.cross(&f_t) };
    // Rolling and torsion resistance are optional: a material with mu = 0 skips them.
    if params.mu_r > 0.0 {
        let f_r = rolling_spring(params, f_n).update(&mut history.rolling, &n, &drift.rolling, &current.rolling, dt);
        let moment = geometry.reduced_radius * n.cross(&f_r);
        torque_i += moment;
        torque_j -= moment;
    }
    if params.mu_o > 0.0 {
        let f_o = torsion_spring(params, f_n).update(&mut history.torsion, &n, &drift.torsion, &current.torsion, dt);
        let moment = geometry.reduced_radius * f_o;
        torque_i += moment;
        torque_j -= moment;
    }
    ContactForces { force_i: f_n * n + f_t, torque_i, torque_j, normal: f_n, tangential: f_t }
}
