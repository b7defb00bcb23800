//! What the records read of a World's energy balance: kinetic and elastic energy, and the
//! power its surroundings put in.

use super::World;
use grainbond_geom::math::Real;
use grainbond_geom::touching_spheres;
use grainbond_integrate::Motion;

impl World {
    /// Kinetic energy (translation and rotation) of the free particles (J), summed in id order
    /// so that it does not depend on where the particles are stored.
    pub fn kinetic_energy(&self) -> Real {
        self.particles.kinetic_energy_of(self.slots_by_id())
    }

    /// Elastic energy stored in the normal springs of touching unbonded pairs and wall contacts (J).
    pub fn elastic_energy(&self) -> Real {
        let p = &self.particles;
        let mut energy = 0.0;
        for &[i, j] in &self.pairs.pairs {
            let (i, j) = (i as usize, j as usize);
            if let Some(g) = touching_spheres(p.position[i], p.radius[i], p.position[j], p.radius[j]) {
                let m = self.contact[p.material[i] * self.material_count + p.material[j]].material();
                energy += m.normal_energy(p.radius[i], Some(p.radius[j]), &g);
            }
        }
        for wall in &self.walls {
            for i in 0..p.len() {
                if let Some(g) = wall.shape.sphere_touching(p.position[i], p.radius[i]) {
                    let m = self.contact[p.material[i] * self.material_count + wall.material].material();
                    energy += m.normal_energy(p.radius[i], None, &g);
                }
            }
        }
        energy
    }

    /// Power the surroundings put into the particles (W): gravity on free particles, the
    /// prescribed motion of fixed and driven particles, and moving walls.
    pub fn input_power(&self) -> Real {
        let (p, g) = (&self.particles, self.applied_gravity());
        let particles: Real = (0..p.len())
            .map(|i| match p.motion[i] {
                Motion::Free => p.mass[i] * g.dot(&p.velocity[i]),
                _ => -p.force[i].dot(&p.velocity[i]),
            })
            .sum();
        particles - self.walls.iter().map(|w| w.force.dot(&w.velocity)).sum::<Real>()
    }
}
