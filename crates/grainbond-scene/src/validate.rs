//! Checking a scene before it runs: every number finite and in its physical range, every name
//! known. Each refusal names the field, the bad value and the accepted range.
//!
//! The ranges are the constants of `values`: wide enough for any granular experiment, narrow
//! enough that what the engine derives from them (masses, inertias, stiffnesses, time steps,
//! grids, step counts) stays finite and non-zero. The checks of the generated particle sources
//! are in `packings`, those of the stage sequence in `stages`.

mod diameters;
mod imported;
mod packings;
mod stages;
mod values;
mod walls;

use crate::SceneError;
use crate::scene::{ParticleSource, ParticleSpec, Probe, Region, Scene, Stage, TimeStep};
pub(crate) use diameters::check_diameters;
use grainbond_contact::{ContactMaterial, NormalDamping};
use grainbond_geom::InvalidParameter;
use grainbond_geom::math::Real;
use packings::{check_axisymmetric, check_box, check_cylinder, check_lattice};
use values::{
    DENSITY, DURATION, DURATION_OR_ZERO, MAX_GRAVITY, MAX_SKIN_DIAMETERS, MAX_SPEED, MAX_SPIN, RADIUS, Range,
    STEP_FRACTION, TIME_STEP, bounded, check_region, coordinates, in_range, motion,
};

/// A refused field, before the scene's source is added: its path and why.
pub(crate) struct Fault {
    /// The path of the field, e.g. `particles[0][3].radius`.
    pub(crate) field: String,
    /// Why its value is refused, with the value and the accepted range.
    pub(crate) reason: String,
}

/// A material name the scene does not define.
#[derive(Debug, thiserror::Error)]
#[error("unknown material `{name}` (known: {known})")]
pub(crate) struct UnknownMaterial {
    /// The name given.
    name: String,
    /// The scene's materials, comma-separated in index order.
    known: String,
}

/// The outcome of one check.
type Checked = Result<(), Fault>;

/// The refusal of `field` for `reason`.
fn fault(field: impl Into<String>, reason: impl Into<String>) -> Fault {
    Fault { field: field.into(), reason: reason.into() }
}

/// The refusal of a lower crate's parameter `error`, its field nested under `parent`.
fn nested(parent: String, error: InvalidParameter) -> Fault {
    fault(format!("{parent}.{}", error.field), format!("must be {} (got {})", error.accepted, error.value))
}

impl Scene {
    /// Checks every field; an error names the scene's [`source`](Self::source), the field,
    /// the bad value and the accepted range.
    pub fn validate(&self) -> Result<(), SceneError> {
        self.check_fields().map_err(|f| self.invalid(f.field, f.reason))
    }

    /// The index of a material, or why there is none.
    pub(crate) fn find_material(&self, name: &str) -> Result<usize, UnknownMaterial> {
        self.materials
            .keys()
            .position(|k| k == name)
            .ok_or_else(|| UnknownMaterial { name: name.to_string(), known: self.material_names().join(", ") })
    }

    /// That `name`, given in `field`, is a material.
    fn known_material(&self, name: &str, field: &str) -> Checked {
        self.find_material(name).map(|_| ()).map_err(|error| fault(field, error.to_string()))
    }

    /// Every check, in the order of the file's fields.
    fn check_fields(&self) -> Checked {
        self.check_materials()?;
        self.check_particles()?;
        self.check_walls()?;
        self.check_settings()?;
        if self.stages.is_empty() {
            return Err(fault("stages", "at least one stage is needed (got none)"));
        }
        self.check_stages()?;
        self.check_record()?;
        if let Some(interval) = self.output.vtk_interval {
            in_range("output.vtk_interval", interval, DURATION)?;
        }
        if let Some(interval) = self.output.checkpoint_interval {
            in_range("output.checkpoint_interval", interval, DURATION)?;
        }
        Ok(())
    }

    /// Every particle source, and their total count.
    fn check_particles(&self) -> Checked {
        if self.particles.is_empty() {
            return Err(fault("particles", "at least one particle source is needed (got none)"));
        }
        for (s, source) in self.particles.iter().enumerate() {
            self.check_source(source, &format!("particles[{s}]"))?;
        }
        match self.count_particles()? {
            0 => Err(fault("particles", "the sources give no particle (accepted: at least one)")),
            _ => self.check_ids(),
        }
    }

    /// Every wall: its shape, velocity and material.
    fn check_walls(&self) -> Checked {
        for (name, wall) in &self.walls {
            wall.shape.validate().map_err(|e| nested(format!("walls.{name}.shape"), e))?;
            bounded(&format!("walls.{name}.velocity"), &wall.velocity, MAX_SPEED, "m/s")?;
            self.known_material(&wall.material, &format!("walls.{name}.material"))?;
        }
        Ok(())
    }

    /// Gravity, the time step, the neighbour search and the domain.
    fn check_settings(&self) -> Checked {
        bounded("gravity", &self.gravity, MAX_GRAVITY, "m/s^2")?;
        match self.time_step {
            TimeStep::Fixed(dt) => in_range("time_step.Fixed", dt, TIME_STEP)?,
            TimeStep::Auto(f) => in_range("time_step.Auto", f, STEP_FRACTION)?,
        }
        in_range("dt_safety", self.dt_safety, STEP_FRACTION)?;
        if let Some(skin) = self.neighbor.skin {
            let range = Range::above(0.0, MAX_SKIN_DIAMETERS * self.largest_diameter(), "m");
            in_range("neighbor.skin", skin, range).map_err(|f| explain(f, "ten diameters of the largest particle"))?;
        }
        match &self.domain {
            Some(domain) => check_region(domain, "domain"),
            None => Ok(()),
        }
    }

    /// The record: its interval, and the walls and groups its probes name.
    fn check_record(&self) -> Checked {
        in_range("record.interval", self.record.interval, DURATION_OR_ZERO)?;
        for (k, probe) in self.record.probes.iter().enumerate() {
            let field = format!("record.probes[{k}]");
            match probe {
                Probe::WallForce(wall) if !self.walls.contains_key(wall) => {
                    return Err(fault(field, format!("unknown wall `{wall}`")));
                }
                Probe::WallPosition(wall) if !self.walls.contains_key(wall) => {
                    return Err(fault(field, format!("unknown wall `{wall}`")));
                }
                Probe::WallStress(wall, area) => {
                    let walls: Vec<&str> = self.walls.keys().map(String::as_str).collect();
                    self.check_plane(wall, &walls, &field)?;
                    self.check_area(area, &walls, &field)?;
                }
                Probe::WallStrain(a, b) => {
                    let walls: Vec<&str> = self.walls.keys().map(String::as_str).collect();
                    self.check_plane(a, &walls, &field)?;
                    self.check_plane(b, &walls, &field)?;
                }
                Probe::Stress(region) | Probe::Porosity(region) => {
                    check_region(region, &field)?;
                    if matches!(region, Region::HalfSpace { .. }) {
                        return Err(fault(field, "needs a region of finite volume, a Box or a Ball (got a HalfSpace)"));
                    }
                }
                Probe::Coordination(region) => check_region(region, &field)?,
                Probe::GroupForce(group) | Probe::GroupDisplacement(group) | Probe::GroupStrain(group)
                    if !self.stages.iter().any(|s| matches!(s, Stage::Assign(a) if &a.group == group))
                        && !self.imported_particles().any(|p| p.group.as_ref() == Some(group)) =>
                {
                    return Err(fault(field, format!("no stage assigns the group `{group}`, nor an imported file")));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The materials: density, contact and bond constants, and the constants all materials
    /// must share.
    fn check_materials(&self) -> Checked {
        let Some((first_name, first)) = self.materials.iter().next().map(|(name, m)| (name, &m.contact)) else {
            return Err(fault("materials", "at least one material is needed (got none)"));
        };
        for (name, m) in &self.materials {
            in_range(&format!("materials.{name}.density"), m.density, DENSITY)?;
            m.contact.validate().map_err(|e| nested(format!("materials.{name}.contact"), e))?;
            if let Some(bond) = &m.bond {
                bond.validate().map_err(|e| nested(format!("materials.{name}.bond"), e))?;
            }
            if m.bond_strength_file.is_some() && m.bond.is_none() {
                return Err(fault(
                    format!("materials.{name}.bond_strength_file"),
                    "needs the material's `bond` properties",
                ));
            }
            let shared = m.contact.stiffness == first.stiffness
                && std::mem::discriminant(&m.contact.normal_damping) == std::mem::discriminant(&first.normal_damping)
                && m.contact.normal_law == first.normal_law;
            if !shared {
                let kinds = |c: &ContactMaterial| {
                    let damping = match c.normal_damping {
                        NormalDamping::Restitution(_) => "Restitution",
                        NormalDamping::Coefficient(_) => "Coefficient",
                    };
                    format!("{:?}, {damping}, {:?}", c.stiffness, c.normal_law)
                };
                return Err(fault(
                    format!("materials.{name}.contact"),
                    format!(
                        "all materials must share the stiffness reading, the normal damping kind and the normal law \
                         (mixed pairs average the constants): got {}, where `{first_name}` has {}",
                        kinds(&m.contact),
                        kinds(first)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The diameter of the largest particle any source gives (m); 0 without particles.
    fn largest_diameter(&self) -> Real {
        let source = |s: &ParticleSource| match s {
            ParticleSource::Explicit(list) => 2.0 * list.iter().map(|p| p.radius).fold(0.0, Real::max),
            ParticleSource::Lattice(l) => 2.0 * l.radius,
            ParticleSource::RandomBox(b) => b.diameters.max(),
            ParticleSource::RandomCylinder(c) => c.diameters.max(),
            ParticleSource::RandomAxisymmetric(a) => a.diameters.max(),
            ParticleSource::Csv(c) => 2.0 * c.imported.particles.iter().map(|p| p.radius).fold(0.0, Real::max),
            ParticleSource::LammpsData(l) => 2.0 * l.imported.particles.iter().map(|p| p.radius).fold(0.0, Real::max),
        };
        self.particles.iter().map(source).fold(0.0, Real::max)
    }

    /// One particle source, its fields under `at` (`particles[2]`).
    fn check_source(&self, source: &ParticleSource, at: &str) -> Checked {
        let material = match source {
            ParticleSource::Explicit(list) => {
                for (k, p) in list.iter().enumerate() {
                    self.check_particle(p, &format!("{at}[{k}]"))?;
                }
                return Ok(());
            }
            ParticleSource::Lattice(l) => {
                check_lattice(l, at)?;
                &l.material
            }
            ParticleSource::RandomBox(b) => {
                check_box(b, at)?;
                &b.material
            }
            ParticleSource::RandomCylinder(c) => {
                check_cylinder(c, at)?;
                &c.material
            }
            ParticleSource::RandomAxisymmetric(a) => {
                check_axisymmetric(a, at)?;
                &a.material
            }
            ParticleSource::Csv(c) => {
                self.check_imported(&c.imported, at)?;
                &c.material
            }
            ParticleSource::LammpsData(l) => {
                for (atom_type, material) in &l.types {
                    self.known_material(material, &format!("{at}.types[{atom_type}]"))?;
                }
                self.check_imported(&l.imported, at)?;
                &l.material
            }
        };
        self.known_material(material, &format!("{at}.material"))
    }

    /// One particle given explicitly, its fields under `at` (`particles[0][3]`).
    fn check_particle(&self, p: &ParticleSpec, at: &str) -> Checked {
        coordinates(&format!("{at}.position"), &p.position)?;
        in_range(&format!("{at}.radius"), p.radius, RADIUS)?;
        bounded(&format!("{at}.velocity"), &p.velocity, MAX_SPEED, "m/s")?;
        bounded(&format!("{at}.spin"), &p.spin, MAX_SPIN, "rad/s")?;
        motion(&format!("{at}.motion"), &p.motion)?;
        self.known_material(&p.material, &format!("{at}.material"))
    }
}

/// Adds to a range refusal what the bound is.
fn explain(f: Fault, bound: &str) -> Fault {
    Fault { reason: format!("{}: at most {bound}", f.reason), ..f }
}
