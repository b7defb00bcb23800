//! The checks of what a scene imported from files: each particle's values and material, the ids
//! (none twice), and the bonds a `Bond` stage takes from a list.

use super::values::{MAX_SPEED, MAX_SPIN, RADIUS, bounded, coordinates, in_range};
use super::{Checked, Fault, fault};
use crate::import::{BondPairs, IdAssigner, Imported, ImportedParticle};
use crate::scene::{MotionSpec, ParticleSource, Scene};
use grainbond_geom::ParticleId;
use grainbond_geom::math::Real;
use std::collections::HashSet;

/// The largest relative difference accepted between a LAMMPS atom's density and its material's.
const DENSITY_TOLERANCE: Real = 1e-6;

impl Scene {
    /// One imported particle, and its density where its file gives one; the refusal names the
    /// field of the particle (`radius`) and why.
    pub(crate) fn check_imported_particle(&self, p: &ImportedParticle, density: Option<Real>) -> Result<(), String> {
        let checked = |result: Checked| result.map_err(|f| format!("id {}: {}: {}", p.id, f.field, f.reason));
        checked(coordinates("position", &p.position))?;
        checked(in_range("radius", p.radius, RADIUS))?;
        checked(bounded("velocity", &p.velocity, MAX_SPEED, "m/s"))?;
        checked(bounded("spin", &p.spin, MAX_SPIN, "rad/s"))?;
        if let MotionSpec::Driven(_) = p.motion {
            return checked(Err(fault("motion", "an imported particle is free or fixed (an Assign stage drives)")));
        }
        if p.group.as_deref() == Some("") {
            return checked(Err(fault("group", "needs a name (got an empty one)")));
        }
        let material = self.find_material(&p.material).map_err(|e| format!("id {}: material: {e}", p.id))?;
        let expected = self.materials.values().nth(material).map_or(Real::NAN, |m| m.density);
        match density {
            Some(density) if (density - expected).abs() > DENSITY_TOLERANCE * expected => Err(format!(
                "id {}: density {density:?} kg/m^3 is not the {expected:?} kg/m^3 of its material `{}` (grainbond \
                 takes densities from materials; accepted: within a relative {DENSITY_TOLERANCE:e})",
                p.id, p.material
            )),
            _ => Ok(()),
        }
    }

    /// What a source imported, its fields under `at` (`particles[2]`).
    pub(super) fn check_imported(&self, imported: &Imported, at: &str) -> Checked {
        for (k, p) in imported.particles.iter().enumerate() {
            self.check_imported_particle(p, None)
                .map_err(|reason| fault(format!("{at}.imported.particles[{k}]"), reason))?;
        }
        let ids: HashSet<ParticleId> = imported.particles.iter().map(|p| p.id).collect();
        check_pairs(&imported.bonds, &|id| ids.contains(&id), &format!("{at}.imported.bonds"))
    }

    /// That no id is given twice and the ids stay within `u32`.
    pub(super) fn check_ids(&self) -> Checked {
        let mut ids = IdAssigner::default();
        for (s, source) in self.particles.iter().enumerate() {
            let (ParticleSource::Csv(_) | ParticleSource::LammpsData(_)) = source else {
                ids.run(source.count().unwrap_or(0)).map_err(|reason| fault(format!("particles[{s}]"), reason))?;
                continue;
            };
            for (k, p) in self.imported_of(source).iter().enumerate() {
                ids.take(p.id).map_err(|reason| fault(format!("particles[{s}].imported.particles[{k}].id"), reason))?;
            }
        }
        Ok(())
    }

    /// The particles a source imported (none for a source without a file).
    fn imported_of<'a>(&self, source: &'a ParticleSource) -> &'a [ImportedParticle] {
        match source {
            ParticleSource::Csv(c) => &c.imported.particles,
            ParticleSource::LammpsData(l) => &l.imported.particles,
            _ => &[],
        }
    }

    /// The pairs a `Bond` stage takes, its field `at`.
    pub(super) fn check_bond_pairs(&self, pairs: &BondPairs, at: &str) -> Checked {
        match pairs {
            BondPairs::Touching => Ok(()),
            BondPairs::LammpsData => match self.particles.iter().any(|s| matches!(s, ParticleSource::LammpsData(_))) {
                true => Ok(()),
                false => Err(fault(at, "takes the bonds of the scene's LammpsData sources, and it has none")),
            },
            BondPairs::Csv(list) => {
                let ids: HashSet<ParticleId> =
                    self.particle_ids().map_err(|e| fault(at, e.to_string()))?.into_iter().collect();
                check_pairs(&list.listed, &|id| ids.contains(&id), &format!("{at}.listed"))
            }
        }
    }
}

/// Pairs of known ids, each the smaller first, increasing (so none twice).
fn check_pairs(pairs: &[[ParticleId; 2]], known: &dyn Fn(ParticleId) -> bool, at: &str) -> Result<(), Fault> {
    for (k, &[i, j]) in pairs.iter().enumerate() {
        if !(known(i) && known(j)) || i >= j || (k > 0 && pairs[k - 1] >= [i, j]) {
            return Err(fault(
                format!("{at}[{k}]"),
                format!(
                    "the pair {i},{j} is not one of two ids of the scene, the smaller first, after the pair before"
                ),
            ));
        }
    }
    Ok(())
}
