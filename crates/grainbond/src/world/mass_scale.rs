//! Mass scaling (docs/model.md section 5, Mass scaling): every particle's mass and moment of
//! inertia times one factor `s`, gravity's acceleration divided by it, so that each particle
//! still weighs its true weight and every equilibrium stays where it was, while the
//! stability limit grows by `sqrt(s)`.

use super::World;
use grainbond_geom::math::{Real, Vector};

impl World {
    /// The factor on every particle's true mass and moment of inertia (1: the true ones).
    pub fn mass_scale(&self) -> Real {
        self.mass_scale
    }

    /// The acceleration gravity gives the (scaled) masses: `g / s`, each particle's true
    /// weight over its scaled mass.
    pub fn applied_gravity(&self) -> Vector {
        self.gravity / self.mass_scale
    }

    /// Scales every particle's mass and moment of inertia to `scale` times the true ones
    /// (from whatever scale they carry), for [`World::applied_gravity`] to keep the weights.
    /// Dashpots set by a restitution take the scaled masses and keep their restitution.
    pub fn set_mass_scale(&mut self, scale: Real) {
        let ratio = scale / self.mass_scale;
        let p = &mut self.particles;
        for ((m, inv_m), inv_i) in p.mass.iter_mut().zip(&mut p.inv_mass).zip(&mut p.inv_inertia) {
            *m *= ratio;
            *inv_m /= ratio;
            *inv_i /= ratio;
        }
        self.mass_scale = scale;
    }
}

#[cfg(test)]
mod tests {
    use grainbond_scene::Scene;

    /// A bead resting on a fixed one under gravity: scaling its mass by 100 keeps the weight
    /// it presses with, multiplies the stability limit by 10, and scaling back restores the
    /// masses to within rounding.
    #[test]
    fn scaled_masses_keep_the_weights_and_lengthen_the_stable_step() {
        let text = r#"Scene(
            name: "pair",
            materials: { "glass": (density: 2600.0, contact: (stiffness: Scaled, k_n: 5.1e7, k_t: 5.1e7, mu_s: 0.3, mu_d: 0.3)) },
            particles: [Explicit([(position: (0.0, 0.0, 0.0), radius: 0.002, material: "glass"),
                (position: (0.0, 0.0, 0.003999), radius: 0.002, material: "glass")])],
            gravity: (0.0, 0.0, -9.81),
            time_step: Fixed(1e-7),
            stages: [Assign((group: "base", select: Ids([0]), motion: Some(Fixed)))],
            output: (final_checkpoint: false, plot: false),
        )"#;
        let scene = Scene::from_ron(text, "pair.ron").unwrap();
        let mut world = crate::run_scene(&scene, None).unwrap().world;
        let true_mass = world.particles.mass[1];
        let weight = true_mass * 9.81;
        let critical = world.exact_stability().unwrap().critical;
        world.set_mass_scale(100.0);
        assert_eq!(world.mass_scale(), 100.0);
        let scaled = world.particles.mass[1];
        assert!((scaled / true_mass - 100.0).abs() < 1e-12);
        assert!((scaled * -world.applied_gravity().z - weight).abs() < 1e-12 * weight);
        let scaled_critical = world.exact_stability().unwrap().critical;
        assert!((scaled_critical / critical - 10.0).abs() < 1e-9, "{scaled_critical} against {critical}");
        world.set_mass_scale(1.0);
        assert!((world.particles.mass[1] / true_mass - 1.0).abs() < 1e-15);
        assert!((world.particles.inv_inertia[1] * 0.4 * true_mass * 4e-6 - 1.0).abs() < 1e-14);
    }
}
