//! Particle state as a structure of arrays (one vector per property).

use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::{Motion, Motions};
use grainbond_scene::ParticleInit;
use std::f64::consts::PI;

/// Every particle's state, by storage slot: index `i` of each vector belongs to the particle in
/// slot `i` (`World::id` tells which particle that is).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Particles {
    /// Centres (m).
    pub position: Vec<Vector>,
    /// Velocities (m/s).
    pub velocity: Vec<Vector>,
    /// Angular velocities (rad/s).
    pub spin: Vec<Vector>,
    /// Interaction forces of the last evaluation (N), gravity excluded.
    pub force: Vec<Vector>,
    /// Interaction torques of the last evaluation (N m).
    pub torque: Vec<Vector>,
    /// Radii (m).
    pub radius: Vec<Real>,
    /// Masses (kg).
    pub mass: Vec<Real>,
    /// Inverse masses (1/kg).
    pub inv_mass: Vec<Real>,
    /// Inverse moments of inertia `1/(2/5 m a^2)`.
    pub inv_inertia: Vec<Real>,
    /// Material index.
    pub material: Vec<usize>,
    /// Free, fixed or driven.
    pub motion: Motions,
}

/// Reorders `column`: entry `k` takes what entry `order[k]` held.
pub fn permute<T: Copy>(column: &mut Vec<T>, order: &[u32]) {
    *column = order.iter().map(|&old| column[old as usize]).collect();
}

impl Particles {
    /// The largest radius (m), zero without particles.
    pub fn largest_radius(&self) -> Real {
        self.radius.iter().cloned().fold(0.0, Real::max)
    }

    /// Reorders every property: slot `k` takes what slot `order[k]` held.
    pub fn permute(&mut self, order: &[u32]) {
        permute(&mut self.position, order);
        permute(&mut self.velocity, order);
        permute(&mut self.spin, order);
        permute(&mut self.force, order);
        permute(&mut self.torque, order);
        permute(&mut self.radius, order);
        permute(&mut self.mass, order);
        permute(&mut self.inv_mass, order);
        permute(&mut self.inv_inertia, order);
        permute(&mut self.material, order);
        self.motion = order.iter().map(|&old| self.motion[old as usize]).collect();
    }

    /// Particles from their initial states and the density of each material.
    pub fn new(init: &[ParticleInit], density: &[Real]) -> Self {
        let mass: Vec<Real> = init.iter().map(|q| density[q.material] * 4.0 / 3.0 * PI * q.radius.powi(3)).collect();
        Particles {
            position: init.iter().map(|q| q.position).collect(),
            velocity: init.iter().map(|q| q.velocity).collect(),
            spin: init.iter().map(|q| q.spin).collect(),
            force: vec![Vector::zeros(); init.len()],
            torque: vec![Vector::zeros(); init.len()],
            radius: init.iter().map(|q| q.radius).collect(),
            inv_mass: mass.iter().map(|m| 1.0 / m).collect(),
            inv_inertia: init.iter().zip(&mass).map(|(q, m)| 1.0 / (0.4 * m * q.radius * q.radius)).collect(),
            mass,
            material: init.iter().map(|q| q.material).collect(),
            motion: init.iter().map(|q| q.motion).collect(),
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True without particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Number of free particles.
    pub fn free_count(&self) -> usize {
        self.motion.iter().filter(|m| **m == Motion::Free).count()
    }

    /// Kinetic energy (translation and rotation) of the free particles among `slots` (J),
    /// summed in the order given.
    pub fn kinetic_energy_of(&self, slots: impl Iterator<Item = usize>) -> Real {
        slots
            .filter(|&i| self.motion[i] == Motion::Free)
            .map(|i| {
                0.5 * self.mass[i] * self.velocity[i].norm_squared()
                    + 0.5 / self.inv_inertia[i] * self.spin[i].norm_squared()
            })
            .fold(0.0, |total, e| total + e)
    }
}
