//! The parts the intact bonds hold together: which particles a chain of bonds joins, whether a
//! driven group still hangs on the held particles, and what it carries once it does not.

use super::{Group, World};
use grainbond_geom::math::Real;
use grainbond_integrate::Motion;

impl World {
    /// A label for each particle (by slot), the same for two particles that a chain of intact
    /// bonds joins: the smallest slot of its part.
    pub fn bonded_parts(&self) -> Vec<usize> {
        let n = self.particles.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        if let Some(bonds) = &self.bonds {
            for k in (0..bonds.store.len()).filter(|&k| !bonds.store.is_broken(k)) {
                let (i, j) = bonds.store.pair(k);
                let (ri, rj) = (root(&mut parent, i as usize), root(&mut parent, j as usize));
                parent[ri.max(rj)] = ri.min(rj);
            }
        }
        (0..n).map(|i| root(&mut parent, i)).collect()
    }

    /// The weight (N, the true one) of the particles the bonds hang on `group` once no chain of
    /// intact bonds joins it to a fixed particle outside it (the sample has parted): the load a
    /// grip carries after the failure but for contacts. None while a chain still joins them.
    pub fn hanging_weight(&self, group: &Group) -> Option<Real> {
        let parts = self.bonded_parts();
        let p = &self.particles;
        let mut on_group = vec![false; p.len()];
        let mut in_group = vec![false; p.len()];
        for i in self.member_slots(group) {
            on_group[parts[i]] = true;
            in_group[i] = true;
        }
        let held = |i: usize| p.motion[i] == Motion::Fixed && !in_group[i];
        if (0..p.len()).any(|i| held(i) && on_group[parts[i]]) {
            return None;
        }
        let weight = (0..p.len()).filter(|&i| on_group[parts[i]]).map(|i| p.mass[i]).sum::<Real>();
        Some(weight * self.applied_gravity().norm())
    }
}
