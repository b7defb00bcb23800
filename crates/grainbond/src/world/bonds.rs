//! The bonds of a World: activating cohesion, the block table of the bond pass, and the bond
//! forces for output.

use super::{Scratch, World, id_of};
use crate::blocks::Work;
use crate::error::BondingError;
use grainbond_bond::{BondForces, BondMaterial, BondOutcome, BondSite, BondStore, BrokenBond, bond_single};
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::Real;
use grainbond_geom::{ParticleId, Slot};
use grainbond_neighbor::linked_cell_pairs;
use serde::{Deserialize, Serialize};

/// The bonds of the run and the law they follow.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Bonds {
    /// Every bond, sorted by pair.
    pub store: BondStore,
    /// Their material.
    pub material: BondMaterial,
    /// The stiffness reading of that material.
    pub reading: StiffnessReading,
    /// Every bond that broke, in order.
    pub broken: Vec<BrokenBond>,
}

impl World {
    /// Bonds every pair whose overlap exceeds `-tolerance` now (docs/model.md section 4), with
    /// `material` read under `reading`; returns the number of bonds. Cohesion is activated once:
    /// a second call is refused ([`BondingError::AlreadyActive`]), as is a material that cannot
    /// bond ([`BondingError::Bonds`]), the world left unbonded.
    pub fn activate_bonds(
        &mut self,
        material: &BondMaterial,
        reading: StiffnessReading,
        tolerance: Real,
    ) -> Result<usize, BondingError> {
        if self.bonds.is_some() {
            return Err(BondingError::AlreadyActive);
        }
        // The work arrays are rebuilt below for the bonded state; dropping the contact-sized
        // ones first keeps them from adding to the memory peak of bonding.
        self.scratch = Scratch::default();
        let p = &self.particles;
        let mut pairs = Vec::new();
        linked_cell_pairs(&p.position, &p.radius, tolerance, &mut pairs);
        let ids = &self.ids;
        let sites = pairs.iter().map(|&[i, j]| {
            let (a, b) = (i as usize, j as usize);
            BondSite { slots: (i, j), ids: (id_of(ids, a), id_of(ids, b)), overlap: self.overlap(a, b) }
        });
        let store = material.create_bonds(sites)?;
        Ok(self.install_bonds(store, material, reading))
    }

    /// Bonds the pairs of ids `pairs` (each once), every one of which must lie within
    /// `tolerance` (overlap above `-tolerance`, the rule [`World::activate_bonds`] bonds by), with
    /// `material` read under `reading`; returns the number of bonds. Refused, the world left
    /// unbonded, where cohesion is active, an id is not the world's, or a pair lies farther
    /// apart ([`BondingError::TooFar`]).
    pub fn activate_listed_bonds(
        &mut self,
        material: &BondMaterial,
        reading: StiffnessReading,
        pairs: &[[ParticleId; 2]],
        tolerance: Real,
    ) -> Result<usize, BondingError> {
        if self.bonds.is_some() {
            return Err(BondingError::AlreadyActive);
        }
        let mut sites = Vec::with_capacity(pairs.len());
        for &[i, j] in pairs {
            let slot = |id| self.slot(id).map(|s| s.0).ok_or(BondingError::UnknownParticle(id));
            let (a, b) = (slot(i)?, slot(j)?);
            let overlap = self.overlap(a as usize, b as usize);
            if overlap <= -tolerance {
                return Err(BondingError::TooFar { i, j, gap: -overlap, tolerance });
            }
            let ((a, i), (b, j)) = if a < b { ((a, i), (b, j)) } else { ((b, j), (a, i)) };
            sites.push(BondSite { slots: (a, b), ids: (i, j), overlap });
        }
        sites.sort_unstable_by_key(|site| site.slots);
        self.scratch = Scratch::default();
        let store = material.create_bonds(sites)?;
        Ok(self.install_bonds(store, material, reading))
    }

    /// The overlap of the particles in slots `a` and `b` (m), negative for a gap.
    fn overlap(&self, a: usize, b: usize) -> Real {
        let p = &self.particles;
        p.radius[a] + p.radius[b] - (p.position[a] - p.position[b]).norm()
    }

    /// Makes `store` the world's bonds, of `material` read under `reading`; returns their number.
    fn install_bonds(&mut self, store: BondStore, material: &BondMaterial, reading: StiffnessReading) -> usize {
        let count = store.len();
        self.bonds = Some(Bonds { store, material: material.clone(), reading, broken: Vec::new() });
        self.rebuild_bond_table();
        self.refresh_pairs();
        self.evaluate_forces();
        count
    }

    /// The current forces of every intact bond, for output (evaluated without advancing it).
    pub fn bond_forces(&self) -> Vec<([Slot; 2], BondForces)> {
        let Some(bonds) = &self.bonds else {
            return Vec::new();
        };
        (0..bonds.store.len())
            .filter_map(|k| {
                let (i, j) = bonds.store.pair(k);
                self.bond_outcome_now(k)?.forces().map(|f| ([Slot(i), Slot(j)], *f))
            })
            .collect()
    }

    /// The law's verdict on intact bond `k` of the store at the present state, its springs as
    /// they are (not advanced); `None` for a broken bond or one whose centres coincide.
    pub(super) fn bond_outcome_now(&self, k: usize) -> Option<BondOutcome> {
        let bonds = self.bonds.as_ref().filter(|b| k < b.store.len() && !b.store.is_broken(k))?;
        let p = &self.particles;
        let (i, j) = bonds.store.pair(k);
        let (a, b) = (i as usize, j as usize);
        let geometry = bonds.material.bond_geometry(p.position[a], p.radius[a], p.position[b], p.radius[b])?;
        let kinematics = geometry.kinematics(p.velocity[a], p.spin[a], p.velocity[b], p.spin[b]);
        let params = bonds.material.pair_parameters(bonds.reading, p.radius[a], p.radius[b]);
        Some(bond_single(&geometry, &kinematics, &params, &bonds.store.state(k), 0.0))
    }

    pub(super) fn rebuild_bond_table(&mut self) {
        if let Some(bonds) = &self.bonds {
            let pairs = bonds.store.i().iter().copied().zip(bonds.store.j().iter().copied());
            self.scratch.bond_blocks.build(self.particles.len(), pairs, |_, _| Work::BOND);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_bond::BondError;
    use grainbond_scene::Scene;

    /// Two touching beads of a bonding glass, not yet bonded.
    fn two_beads() -> World {
        let scene = Scene::from_ron(
            r#"Scene(
            name: "two beads",
            materials: { "glass": (density: 2600.0, bond: Some(())) },
            particles: [Explicit([
                (position: (0.0, 0.0, 0.0), radius: 0.002, material: "glass"),
                (position: (0.004, 0.0, 0.0), radius: 0.002, material: "glass"),
            ])],
            time_step: Fixed(1e-7),
            stages: [Bond((material: "glass", tolerance: 1e-9))],
        )"#,
            "two.ron",
        )
        .unwrap();
        World::build(&scene).unwrap()
    }

    #[test]
    fn cohesion_is_activated_once() {
        let mut world = two_beads();
        let material = BondMaterial::default();
        assert_eq!(world.activate_bonds(&material, StiffnessReading::Scaled, 1e-9).unwrap(), 1);
        let again = world.activate_bonds(&material, StiffnessReading::Scaled, 1e-9).unwrap_err();
        assert_eq!(again.to_string(), "cohesion is already active: bonds are created once");
    }

    #[test]
    fn a_material_that_cannot_bond_is_refused_in_its_own_words() {
        let mut world = two_beads();
        let material = BondMaterial { k_n: -1.0, ..BondMaterial::default() };
        let expected = material.create_bonds(std::iter::empty::<BondSite>()).unwrap_err().to_string();
        let refused = world.activate_bonds(&material, StiffnessReading::Scaled, 1e-9).unwrap_err();
        assert_eq!(refused.to_string(), expected);
        let source = std::error::Error::source(&refused).and_then(|e| e.downcast_ref::<BondError>());
        assert!(matches!(source, Some(BondError::Material(_))), "{refused:?}");
        assert!(world.bonds.is_none());
    }
}
