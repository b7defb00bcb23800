//! Checking a world read from a checkpoint against its scene before it steps: counts,
//! materials, ids, groups, walls, interactions, and a finite state, so that a corrupted
//! checkpoint, or one whose scene belongs to another run, is refused rather than run.

use super::build::contact_table;
use super::{IdIndex, World};
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::Motion;
use grainbond_scene::{Diameters, ParticleSource, Scene, Stage};
use std::f64::consts::PI;

/// A refusal: the field of the world and why.
type Refusal = (String, String);

fn refuse(field: impl Into<String>, reason: impl Into<String>) -> Refusal {
    (field.into(), reason.into())
}

fn finite(v: &Vector) -> bool {
    v.iter().all(|c| c.is_finite())
}

/// Whether `a` equals `b` to the last few bits (masses and inverses are recomputed).
fn close(a: Real, b: Real) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

/// What the scene says of the particle with a given id: its material and radius range.
struct Expected {
    material: usize,
    radius: (Real, Real),
}

/// The material and radius range of every particle id, source by source.
fn expected_particles(scene: &Scene) -> Result<Vec<Expected>, Refusal> {
    let mut expected = Vec::new();
    for (s, source) in scene.particles.iter().enumerate() {
        let material = |name: &str| {
            scene.material_index(name, &format!("particles[{s}].material")).map_err(|e| refuse("scene", e.to_string()))
        };
        let range = |d: &Diameters| (0.5 * d.min(), 0.5 * d.max());
        let (material, radius) = match source {
            ParticleSource::Explicit(list) => {
                for p in list {
                    expected.push(Expected { material: material(&p.material)?, radius: (p.radius, p.radius) });
                }
                continue;
            }
            ParticleSource::Csv(_) | ParticleSource::LammpsData(_) => {
                let imported = match source {
                    ParticleSource::Csv(c) => &c.imported.particles,
                    ParticleSource::LammpsData(l) => &l.imported.particles,
                    _ => continue,
                };
                for p in imported {
                    expected.push(Expected { material: material(&p.material)?, radius: (p.radius, p.radius) });
                }
                continue;
            }
            ParticleSource::Lattice(l) => (material(&l.material)?, (l.radius, l.radius)),
            ParticleSource::RandomBox(b) => (material(&b.material)?, range(&b.diameters)),
            ParticleSource::RandomCylinder(c) => (material(&c.material)?, range(&c.diameters)),
            ParticleSource::RandomAxisymmetric(a) => (material(&a.material)?, range(&a.diameters)),
        };
        // The scene's count was checked before (at most u32::MAX in all).
        for _ in 0..source.count().unwrap_or(0) {
            expected.push(Expected { material, radius });
        }
    }
    Ok(expected)
}

impl World {
    /// Checks a world read from a file against `scene` (see the module documentation); the
    /// refusal names the field of the world and the reason.
    pub(crate) fn check_against(&self, scene: &Scene) -> Result<(), Refusal> {
        let count = scene.particle_count().map_err(|e| refuse("scene", e.to_string()))?;
        let n = self.particles.len();
        if count != n as u64 {
            return Err(refuse("world.particles", format!("holds {n} particles, the scene {count}")));
        }
        let ids = scene.particle_ids().map_err(|e| refuse("scene", e.to_string()))?;
        self.check_ids(&ids)?;
        let index = IdIndex::new(&self.ids);
        let slot = |id: ParticleId| index.slot(id, n);
        self.check_particles(scene, &ids, &slot)?;
        self.check_walls(scene)?;
        self.check_interactions(scene, &slot)?;
        self.check_groups(scene, &slot)?;
        if !(self.dt > 0.0 && self.dt.is_finite()) {
            return Err(refuse("world.dt", format!("{:e} is not a positive, finite time step", self.dt)));
        }
        if !(self.time >= 0.0 && self.time.is_finite()) {
            return Err(refuse("world.time", format!("{:e} is not a time from 0 on", self.time)));
        }
        if !(self.skin > 0.0 && self.skin.is_finite()) {
            return Err(refuse("world.skin", format!("{:e} is not a positive, finite skin", self.skin)));
        }
        if self.gravity != scene.gravity {
            return Err(refuse("world.gravity", format!("{} is not the scene's {}", self.gravity, scene.gravity)));
        }
        if self.domain != scene.domain {
            return Err(refuse("world.domain", "is not the scene's domain"));
        }
        if !(self.mass_scale >= 1.0 && self.mass_scale.is_finite()) {
            return Err(refuse(
                "world.mass_scale",
                format!("{:e} is not a finite factor of 1 or more", self.mass_scale),
            ));
        }
        Ok(())
    }

    /// The particles' state against the scene's (`ids` its ids, `slot` where each is stored).
    fn check_particles(
        &self,
        scene: &Scene,
        ids: &[ParticleId],
        slot: &dyn Fn(ParticleId) -> Option<usize>,
    ) -> Result<(), Refusal> {
        let p = &self.particles;
        let n = p.len();
        let lengths = [
            ("velocity", p.velocity.len()),
            ("spin", p.spin.len()),
            ("force", p.force.len()),
            ("torque", p.torque.len()),
            ("radius", p.radius.len()),
            ("mass", p.mass.len()),
            ("inv_mass", p.inv_mass.len()),
            ("inv_inertia", p.inv_inertia.len()),
            ("material", p.material.len()),
            ("motion", p.motion.len()),
        ];
        if let Some((name, len)) = lengths.iter().find(|(_, len)| *len != n) {
            return Err(refuse(format!("world.particles.{name}"), format!("has {len} entries, `position` {n}")));
        }
        for (name, predicted) in
            [("predicted_velocity", &self.predicted_velocity), ("predicted_spin", &self.predicted_spin)]
        {
            if !(predicted.is_empty() || predicted.len() == n) {
                let reason = format!("has {} entries, `particles.position` {n} (or none)", predicted.len());
                return Err(refuse(format!("world.{name}"), reason));
            }
            if let Some(k) = predicted.iter().position(|v| !finite(v)) {
                return Err(refuse(format!("world.{name}[{k}]"), format!("{:?} is not finite", predicted[k])));
            }
        }
        let (contact, material_count) = contact_table(scene);
        if self.material_count != material_count || self.contact != contact {
            return Err(refuse("world.contact", "the contact materials are not those of the scene's materials"));
        }
        let expected = expected_particles(scene)?;
        let density: Vec<Real> = scene.materials.values().map(|m| m.density).collect();
        for (&id, expected) in ids.iter().zip(&expected) {
            let Some(i) = slot(id) else {
                return Err(refuse("world.ids", format!("holds no particle {id} of the scene")));
            };
            let at = |field: &str| format!("world.particles.{field}[{i}] (particle {id})");
            for (name, v) in [("position", &p.position[i]), ("velocity", &p.velocity[i]), ("spin", &p.spin[i])] {
                if !finite(v) {
                    return Err(refuse(at(name), format!("{v:?} is not finite")));
                }
            }
            if !finite(&p.force[i]) || !finite(&p.torque[i]) {
                return Err(refuse(at("force"), "the force or torque is not finite"));
            }
            if p.material[i] != expected.material {
                return Err(refuse(
                    at("material"),
                    format!("{} is not the scene's {}", p.material[i], expected.material),
                ));
            }
            let (a, (lo, hi)) = (p.radius[i], expected.radius);
            if !(a >= lo && a <= hi) {
                return Err(refuse(at("radius"), format!("{a:e} m lies outside the scene's [{lo:e}, {hi:e}] m")));
            }
            let mass = self.mass_scale * density[p.material[i]] * 4.0 / 3.0 * PI * a.powi(3);
            if !close(p.mass[i], mass) || !close(p.inv_mass[i], 1.0 / mass) {
                return Err(refuse(
                    at("mass"),
                    format!("{:e} kg is not the {mass:e} kg of its radius (mass scale {})", p.mass[i], self.mass_scale),
                ));
            }
            if !close(p.inv_inertia[i], 1.0 / (0.4 * mass * a * a)) {
                return Err(refuse(at("inv_inertia"), "is not that of a solid sphere of its mass and radius"));
            }
            if let Motion::Driven(v) = p.motion[i]
                && !finite(&v)
            {
                return Err(refuse(at("motion"), format!("the driven velocity {v:?} is not finite")));
            }
        }
        Ok(())
    }

    /// That the slots' ids are the scene's ids `ids`, each once (empty: the scene's ids are
    /// `0..N-1`, each in its own slot).
    fn check_ids(&self, ids: &[ParticleId]) -> Result<(), Refusal> {
        let n = self.particles.len();
        if self.ids.is_empty() {
            return match ids.iter().enumerate().all(|(k, id)| id.index() == k) {
                true => Ok(()),
                false => Err(refuse("world.ids", "is empty, but the scene's ids are not 0 to N-1")),
            };
        }
        if self.ids.len() != n {
            return Err(refuse("world.ids", format!("has {} entries for {n} particles", self.ids.len())));
        }
        let mut scene_ids = ids.to_vec();
        scene_ids.sort_unstable();
        let mut seen = vec![false; n];
        for (slot, id) in self.ids.iter().enumerate() {
            let rank = scene_ids.binary_search(id);
            if rank.map_or(true, |r| std::mem::replace(&mut seen[r], true)) {
                return Err(refuse(
                    format!("world.ids[{slot}]"),
                    format!("{id} is not an id of the scene or repeated"),
                ));
            }
        }
        Ok(())
    }

    fn check_walls(&self, scene: &Scene) -> Result<(), Refusal> {
        let names: Vec<&String> = scene.walls.keys().collect();
        let mut next = 0;
        for (w, wall) in self.walls.iter().enumerate() {
            let at = |field: &str| format!("world.walls[{w}].{field}");
            // The scene's walls, in its order, less those removed.
            let Some(k) = names[next..].iter().position(|name| **name == wall.name) else {
                return Err(refuse(at("name"), format!("`{}` is not a wall of the scene here", wall.name)));
            };
            next += k + 1;
            wall.shape.validate().map_err(|e| refuse(at("shape"), e))?;
            if wall.material >= self.material_count || !finite(&wall.velocity) || !finite(&wall.force) {
                return Err(refuse(at("material"), "a material index, velocity or force out of range"));
            }
        }
        let expected = self.particles.len() * self.walls.len();
        if self.wall_histories.len() != expected {
            return Err(refuse(
                "world.wall_histories",
                format!("has {} entries, not {expected}", self.wall_histories.len()),
            ));
        }
        if let Some(k) = self.wall_histories.iter().position(|h| !h.is_finite()) {
            return Err(refuse(format!("world.wall_histories[{k}]"), "is not finite"));
        }
        Ok(())
    }

    fn check_interactions(&self, scene: &Scene, slot: &dyn Fn(ParticleId) -> Option<usize>) -> Result<(), Refusal> {
        let n = self.particles.len();
        self.pairs.check(n).map_err(|e| refuse("world.pairs", e.to_string()))?;
        let Some(bonds) = &self.bonds else { return Ok(()) };
        bonds.store.check(n).map_err(|e| refuse("world.bonds.store", e))?;
        let bonded = scene.stages.iter().find_map(|s| match s {
            Stage::Bond(b) => scene.materials.get(&b.material),
            _ => None,
        });
        let same =
            bonded.is_some_and(|m| m.bond.as_ref() == Some(&bonds.material) && m.contact.stiffness == bonds.reading);
        if !same {
            return Err(refuse("world.bonds.material", "is not the bond material of the scene's Bond stage"));
        }
        if let Some(k) = bonds.broken.iter().position(|b| slot(b.i).is_none() || slot(b.j).is_none() || b.i >= b.j) {
            return Err(refuse(format!("world.bonds.broken[{k}]"), "names particles out of range"));
        }
        Ok(())
    }

    fn check_groups(&self, scene: &Scene, slot: &dyn Fn(ParticleId) -> Option<usize>) -> Result<(), Refusal> {
        let imported = scene.imported_groups();
        for (g, group) in self.groups.iter().enumerate() {
            let at = format!("world.groups[{g}] (`{}`)", group.name);
            let assigned = scene.stages.iter().any(|s| matches!(s, Stage::Assign(a) if a.group == group.name))
                || imported.iter().any(|(name, _)| *name == group.name);
            if !assigned || self.groups[..g].iter().any(|other| other.name == group.name) {
                return Err(refuse(at, "is not a group the scene assigns, or is listed twice"));
            }
            let increasing = group.members.windows(2).all(|w| w[0] < w[1]);
            if !increasing || group.members.iter().any(|&id| slot(id).is_none()) {
                return Err(refuse(at, "its members are not increasing ids of the scene's particles"));
            }
            if !finite(&group.reference_position) {
                return Err(refuse(at, "its reference position is not finite"));
            }
        }
        if let Some(k) = self.lost.iter().position(|&id| slot(id).is_none()) {
            return Err(refuse(format!("world.lost[{k}]"), "names a particle out of range"));
        }
        Ok(())
    }
}
