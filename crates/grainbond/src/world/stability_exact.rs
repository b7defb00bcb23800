//! The exact critical time step of a World (docs/model.md section 5): the interactions that
//! [`World::stability`]'s Gershgorin bound reads ([`World::interactions`]), assembled into the
//! mass-scaled stiffness matrix of `grainbond_integrate` ([`NetworkStiffness`]), and its
//! largest eigenvalue.

use super::World;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::sphere_sphere;
use grainbond_integrate::{DENSE_DOF, Interaction, Motion, Motions, NetworkStiffness, Spheres, time_step_of};

/// The most degrees of freedom the exact limit is sought for, 200,000 free particles (a bonded
/// lattice of 1e5 beads, 622,938 degrees of freedom, takes 21 s and 1.1 GB on 2 cores; twice
/// as many, about twice that); beyond, the Gershgorin bound stands.
pub const EXACT_MAX_DOF: usize = 1_200_000;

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
    /// one pair of the stiffest springs between two lightest free particles. `None` without a
    /// free particle or spring, where the network has more than [`EXACT_MAX_DOF`] degrees of
    /// freedom or where the eigensolver found no finite answer (the Gershgorin bound then
    /// stands).
    pub fn exact_stability(&self) -> Option<ExactStability> {
        let dof = 6 * self.particles.free_count();
        if dof == 0 || dof > EXACT_MAX_DOF {
            return None;
        }
        let spheres = self.spheres();
        let mut network = NetworkStiffness::mass_scaled(&spheres);
        self.interactions().iter().for_each(|s| network.add(s));
        let omega_squared = network.largest_eigenvalue()?;
        let floor = self.floor_eigenvalue()?;
        let dense = dof <= DENSE_DOF;
        let critical = time_step_of(omega_squared.max(floor));
        // No spring at all (an infinite step) tells the guard nothing.
        critical.is_finite().then_some(ExactStability { critical, omega_squared, floor, dof, dense })
    }

    /// `omega_max^2` of two free copies of the lightest free particle touching on the stiffest
    /// springs (zero without a free particle).
    fn floor_eigenvalue(&self) -> Option<Real> {
        let p = &self.particles;
        let lightest = self.lightest_free();
        if lightest >= p.len() || p.motion[lightest] != Motion::Free {
            return Some(0.0);
        }
        let (m, inv_inertia, a) = (p.mass[lightest], p.inv_inertia[lightest], p.radius[lightest]);
        let motion = Motions::from(vec![Motion::Free; 2]);
        let spheres = Spheres { mass: &[m, m], inv_inertia: &[inv_inertia; 2], radius: &[a, a], motion: &motion };
        let geometry = sphere_sphere(Vector::zeros(), a, Vector::new(0.0, 0.0, 2.0 * a), a)?;
        let mut pair = NetworkStiffness::mass_scaled(&spheres);
        pair.add(&Interaction { i: 0, j: Some(1), springs: self.stiffest_springs(), geometry });
        pair.largest_eigenvalue()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_scene::Scene;

    const K: Real = 5.1e7 * 4e-3;

    fn bead_mass() -> Real {
        2600.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.002f64.powi(3)
    }

    fn world(particles: &str, walls: &str, stages: &str) -> World {
        let text = format!(
            r#"Scene(
            name: "exact stability",
            materials: {{ "glass": (density: 2600.0, contact: (stiffness: Scaled, k_n: 5.1e7, k_t: 5.1e7, mu_s: 0.3, mu_d: 0.3),
                bond: Some((k_n: 5.1e7, k_s: 5.1e7, k_r: 5.1e6, k_o: 5.1e6, criterion: Paraboloid,
                    thresholds: FromStrength(strength: 0.42, d_mean: 0.004)))) }},
            particles: [{particles}],
            walls: {{ {walls} }},
            gravity: (0.0, 0.0, 0.0),
            time_step: Fixed(1e-7),
            stages: [{stages}],
            output: (final_checkpoint: false, plot: false),
        )"#
        );
        let scene = Scene::from_ron(&text, "exact.ron").unwrap();
        crate::run_scene(&scene, None).unwrap().world
    }

    /// A bonded pair of 4 mm beads: `omega^2 = 7 k_s/m`, the shear coupled with the rotations
    /// (the bending and torsion modes, `1.25 k_r/m`, and the normal one, `2 k_n/m`, are
    /// slower); the Gershgorin bound lies below it.
    #[test]
    fn a_bonded_pair_has_its_closed_form() {
        let pair = r#"Explicit([(position: (0.0, 0.0, 0.0), radius: 0.002, material: "glass"),
            (position: (0.0, 0.0, 0.004), radius: 0.002, material: "glass")])"#;
        let world = world(pair, "", r#"Bond((material: "glass", tolerance: 1e-9))"#);
        let exact = world.exact_stability().unwrap();
        let expected = 2.0 / (7.0 * K / bead_mass()).sqrt();
        assert!((exact.critical / expected - 1.0).abs() < 1e-9, "{} against {expected}", exact.critical);
        assert!(exact.dense && exact.dof == 12);
        assert!(world.stability().critical < exact.critical);
    }

    /// A bead pressed 1e-7 m into a floor: sliding coupled with rolling, `omega^2 = k_t (1/m +
    /// a'^2/I)` = 3.5 k_t/m for `k_t = 4 k a` (to the overlap's correction of the lever).
    #[test]
    fn a_bead_on_a_wall_slides_and_rolls() {
        let bead = r#"Explicit([(position: (0.0, 0.0, 0.0019999), radius: 0.002, material: "glass")])"#;
        let floor = r#""floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass")"#;
        let world = world(bead, floor, "Run((duration: 1e-7))");
        let expected = 2.0 / (3.5 * 4.0 * 5.1e7 * 0.002 / bead_mass()).sqrt();
        // The floor (two free beads on a pair spring, 7 k_pair/m = 3.5 k_t/m) is the same.
        let exact = world.exact_stability().unwrap();
        assert!((exact.critical / expected - 1.0).abs() < 1e-4, "{} against {expected}", exact.critical);
        assert!((time_step_of(exact.omega_squared) / expected - 1.0).abs() < 1e-4);
    }

    /// A bonded 5x5x5 lattice (750 degrees of freedom, solved by the Krylov iteration): its
    /// limit is the dense decomposition's of the same interactions, above the Gershgorin bound.
    #[test]
    fn a_bonded_lattice_by_krylov_is_the_dense_answer() {
        let lattice = r#"Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: (5, 5, 5), radius: 0.002, material: "glass"))"#;
        let world = world(lattice, "", r#"Bond((material: "glass", tolerance: 1e-9))"#);
        let exact = world.exact_stability().unwrap();
        assert!(!exact.dense && exact.dof == 750);
        let mut network = NetworkStiffness::mass_scaled(&world.spheres());
        world.interactions().iter().for_each(|s| network.add(s));
        let dense = network.dense_largest_eigenvalue().unwrap();
        assert!((exact.omega_squared / dense - 1.0).abs() < 1e-9, "{} against {dense}", exact.omega_squared);
        assert!(world.stability().critical < exact.critical);
    }
}
