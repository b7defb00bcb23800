//! Turning a scene's particle sources into particles.

use crate::SceneError;
use crate::generate::{lattice, random_in_axisymmetric, random_in_box, random_in_cylinder};
use crate::scene::{MotionSpec, ParticleSource, Scene};
use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::Motion;

/// The initial state of one particle.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleInit {
    /// Centre (m).
    pub position: Vector,
    /// Radius (m).
    pub radius: Real,
    /// Velocity (m/s).
    pub velocity: Vector,
    /// Angular velocity (rad/s).
    pub spin: Vector,
    /// Index of its material in [`Scene::material_names`].
    pub material: usize,
    /// How it moves.
    pub motion: Motion,
}

impl MotionSpec {
    /// The integrator's motion.
    pub fn motion(&self) -> Motion {
        match *self {
            MotionSpec::Free => Motion::Free,
            MotionSpec::Fixed => Motion::Fixed,
            MotionSpec::Driven(v) => Motion::Driven(v),
        }
    }
}

impl Scene {
    /// The index of a material, or an error naming `field`.
    pub fn material_index(&self, name: &str, field: &str) -> Result<usize, String> {
        self.materials
            .keys()
            .position(|k| k == name)
            .ok_or_else(|| format!("{field}: unknown material `{name}` (known: {})", self.material_names().join(", ")))
    }

    /// Generates every particle of the scene, in source order.
    pub fn build_particles(&self) -> Result<Vec<ParticleInit>, SceneError> {
        let invalid = |field: String, reason: String| SceneError::Invalid { file: self.name.clone(), field, reason };
        let mut out = Vec::new();
        for (s, source) in self.particles.iter().enumerate() {
            let at_rest = |material: usize| {
                move |(position, radius): (Vector, Real)| ParticleInit {
                    position,
                    radius,
                    velocity: Vector::zeros(),
                    spin: Vector::zeros(),
                    material,
                    motion: Motion::Free,
                }
            };
            match source {
                ParticleSource::Explicit(list) => {
                    for (k, p) in list.iter().enumerate() {
                        let field = format!("particles[{s}][{k}].material");
                        let material = self.material_index(&p.material, &field).map_err(|r| invalid(field, r))?;
                        out.push(ParticleInit {
                            position: p.position,
                            radius: p.radius,
                            velocity: p.velocity,
                            spin: p.spin,
                            material,
                            motion: p.motion.motion(),
                        });
                    }
                }
                ParticleSource::Lattice(spec) => {
                    let field = format!("particles[{s}].material");
                    let material = self.material_index(&spec.material, &field).map_err(|r| invalid(field, r))?;
                    out.extend(lattice(spec).into_iter().map(at_rest(material)));
                }
                ParticleSource::RandomBox(spec) => {
                    let field = format!("particles[{s}].material");
                    let material = self.material_index(&spec.material, &field).map_err(|r| invalid(field, r))?;
                    let spheres = random_in_box(spec).map_err(|r| invalid(format!("particles[{s}]"), r))?;
                    out.extend(spheres.into_iter().map(at_rest(material)));
                }
                ParticleSource::RandomAxisymmetric(spec) => {
                    let field = format!("particles[{s}].material");
                    let material = self.material_index(&spec.material, &field).map_err(|r| invalid(field, r))?;
                    let spheres = random_in_axisymmetric(spec).map_err(|r| invalid(format!("particles[{s}]"), r))?;
                    out.extend(spheres.into_iter().map(at_rest(material)));
                }
                ParticleSource::RandomCylinder(spec) => {
                    let field = format!("particles[{s}].material");
                    let material = self.material_index(&spec.material, &field).map_err(|r| invalid(field, r))?;
                    let spheres = random_in_cylinder(spec).map_err(|r| invalid(format!("particles[{s}]"), r))?;
                    out.extend(spheres.into_iter().map(at_rest(material)));
                }
            }
        }
        Ok(out)
    }
}
