//! Turning a scene's particle sources into particles.

use crate::generate::{lattice_spheres, random_in_axisymmetric, random_in_box, random_in_cylinder};
use crate::scene::{MotionSpec, ParticleSource, Scene};
use crate::{PackingError, SceneError};
use grainbond_geom::Motion;
use grainbond_geom::math::{Real, Vector};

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

/// A sphere `(centre, radius)` of a generated packing at rest, of material `material`.
fn at_rest(material: usize) -> impl Fn((Vector, Real)) -> ParticleInit {
    move |(position, radius)| ParticleInit {
        position,
        radius,
        velocity: Vector::zeros(),
        spin: Vector::zeros(),
        material,
        motion: Motion::Free,
    }
}

impl Scene {
    /// The index of a material, or an error naming `field` (where the name was given) and the
    /// known materials.
    pub fn material_index(&self, name: &str, field: &str) -> Result<usize, SceneError> {
        self.find_material(name).map_err(|error| self.invalid(field, error.to_string()))
    }

    /// Generates every particle of the scene, in source order (the order of
    /// [`particle_ids`](Self::particle_ids), which gives their ids).
    ///
    /// It never panics nor aborts: it first counts the particles
    /// ([`particle_count`](Self::particle_count)), the generators refuse what they cannot do
    /// (a fill no packing reaches, before placing any sphere), and the memory of each source's
    /// particles is reserved before they are stored, refusing what cannot be allocated. Memory
    /// the system grants but does not have is another matter: call
    /// [`check_memory`](Self::check_memory) first.
    pub fn build_particles(&self) -> Result<Vec<ParticleInit>, SceneError> {
        self.particle_count()?;
        let mut out = Vec::new();
        for (s, source) in self.particles.iter().enumerate() {
            let material = |name: &str| self.material_index(name, &format!("particles[{s}].material"));
            let generated = |result: Result<Vec<(Vector, Real)>, PackingError>| {
                result.map_err(|error| self.invalid(format!("particles[{s}]"), error.to_string()))
            };
            match source {
                ParticleSource::Explicit(list) => {
                    self.reserve(&mut out, list.len(), s)?;
                    for (k, p) in list.iter().enumerate() {
                        out.push(ParticleInit {
                            position: p.position,
                            radius: p.radius,
                            velocity: p.velocity,
                            spin: p.spin,
                            material: self.material_index(&p.material, &format!("particles[{s}][{k}].material"))?,
                            motion: p.motion.motion(),
                        });
                    }
                }
                ParticleSource::Lattice(spec) => {
                    let material = material(&spec.material)?;
                    let (nx, ny, nz) = spec.counts;
                    let count = u64::from(nx).saturating_mul(u64::from(ny)).saturating_mul(u64::from(nz));
                    self.reserve(&mut out, usize::try_from(count).unwrap_or(usize::MAX), s)?;
                    out.extend(lattice_spheres(spec).map(at_rest(material)));
                }
                ParticleSource::Csv(c) => self.extend_imported(&mut out, &c.imported.particles, s)?,
                ParticleSource::LammpsData(l) => self.extend_imported(&mut out, &l.imported.particles, s)?,
                ParticleSource::RandomBox(spec) => {
                    let material = material(&spec.material)?;
                    self.extend_at_rest(&mut out, generated(random_in_box(spec))?, material, s)?;
                }
                ParticleSource::RandomAxisymmetric(spec) => {
                    let material = material(&spec.material)?;
                    self.extend_at_rest(&mut out, generated(random_in_axisymmetric(spec))?, material, s)?;
                }
                ParticleSource::RandomCylinder(spec) => {
                    let material = material(&spec.material)?;
                    self.extend_at_rest(&mut out, generated(random_in_cylinder(spec))?, material, s)?;
                }
            }
        }
        Ok(out)
    }

    /// Reserves room in `out` for the `more` particles of source `s`, or refuses it.
    fn reserve(&self, out: &mut Vec<ParticleInit>, more: usize, s: usize) -> Result<(), SceneError> {
        out.try_reserve_exact(more).map_err(|_| {
            self.invalid(format!("particles[{s}]"), format!("cannot allocate memory for its {more} particles"))
        })
    }

    /// Appends the generated `spheres` of source `s`, at rest, of `material`.
    fn extend_at_rest(
        &self,
        out: &mut Vec<ParticleInit>,
        spheres: Vec<(Vector, Real)>,
        material: usize,
        s: usize,
    ) -> Result<(), SceneError> {
        self.reserve(out, spheres.len(), s)?;
        out.extend(spheres.into_iter().map(at_rest(material)));
        Ok(())
    }

    /// Appends the imported `particles` of source `s`.
    fn extend_imported(
        &self,
        out: &mut Vec<ParticleInit>,
        particles: &[crate::ImportedParticle],
        s: usize,
    ) -> Result<(), SceneError> {
        self.reserve(out, particles.len(), s)?;
        for (k, p) in particles.iter().enumerate() {
            out.push(ParticleInit {
                position: p.position,
                radius: p.radius,
                velocity: p.velocity,
                spin: p.spin,
                material: self
                    .material_index(&p.material, &format!("particles[{s}].imported.particles[{k}].material"))?,
                motion: p.motion.motion(),
            });
        }
        Ok(())
    }
}
