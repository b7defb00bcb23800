//! The exact critical time step of a World (docs/model.md section 5): the interactions that
//! [`World::stability`]'s Gershgorin bound reads ([`World::interactions`]), assembled into the
//! mass-scaled stiffness matrix of `grainbond_integrate` ([`MassScaledStiffness`]), and its
//! largest eigenvalue.

use super::World;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::sphere_sphere;
use grainbond_integrate::{DENSE_DOF, Interaction, MassScaledStiffness, Motion, Motions, Spheres, time_step_of};

/// The exact critical time step and how it was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactStability {
    /// `dt_crit = 2/omega_max` (s): the network's, or the floor's where that is smaller.
    pub critical: Real,
    /// `omega_max^2` of the network (1/s^2).
    pub omega_squared: Real,
    /// `omega_max^2` of the floor, one pair of the stiffest springs between two copies of the
    /// lightest free particle (1/s^2).
    pub floor: Real,
    /// Degrees of freedom of the network (six a free particle).
    pub dof: usize,
    /// Whether the network was solved dense (else by the Krylov iteration).
    pub dense: bool,
}

impl World {
    /// The exact critical time step of the current configuration: `2/omega_max` for the largest
    /// eigenvalue `omega_max^2` of the mass-scaled stiffness of every touching pair, intact bond
    /// and wall contact (the springs [`World::stability`] bounds), with the same floor, exact:
    /// one pair of the stiffest springs between two lightest free particles. `None` where the
    /// eigensolver did not converge (the Gershgorin bound then stands).
    pub fn exact_stability(&self) -> Option<ExactStability> {
        let spheres = self.spheres();
        let mut network = MassScaledStiffness::new(&spheres);
        self.interactions().iter().for_each(|s| network.add(s));
        let omega_squared = network.largest_eigenvalue()?;
        let floor = self.floor_eigenvalue()?;
        let (dof, dense) = (network.dimension(), network.dimension() <= DENSE_DOF);
        Some(ExactStability { critical: time_step_of(omega_squared.max(floor)), omega_squared, floor, dof, dense })
    }

    /// `omega_max^2` of two free copies of the lightest free particle touching on the stiffest
    /// springs (zero without a free particle).
    fn floor_eigenvalue(&self) -> Option<Real> {
        let p = &self.particles;
        let lightest = self.lightest_free();
        if p.motion.get(lightest) != Some(&Motion::Free) {
            return Some(0.0);
        }
        let (m, inv_inertia, a) = (p.mass[lightest], p.inv_inertia[lightest], p.radius[lightest]);
        let motion = Motions::from(vec![Motion::Free; 2]);
        let spheres = Spheres { mass: &[m, m], inv_inertia: &[inv_inertia; 2], radius: &[a, a], motion: &motion };
        let geometry = sphere_sphere(Vector::zeros(), a, Vector::new(0.0, 0.0, 2.0 * a), a)?;
        let mut pair = MassScaledStiffness::new(&spheres);
        pair.add(&Interaction { i: 0, j: Some(1), springs: self.stiffest_springs(), geometry });
        pair.largest_eigenvalue()
    }
}
