//! Particle ids and storage slots: which id each slot holds, where each id is stored, and the
//! ids in increasing order.
//!
//! A scene's ids are its particles' names (`grainbond_scene::Scene::particle_ids`): `0..N-1`
//! in source order unless the scene imports particles with ids of their own, which may leave
//! gaps. The world keeps the id of each slot (`World::ids`, empty while every particle `k` is
//! id `k` in slot `k`) and, rebuilt from it, the slot of each id by its rank among the ids.

use super::World;
use crate::error::SelectionError;
use grainbond_geom::{ParticleId, Slot};

/// The id of the particle in slot `slot`, given the slots' ids (empty: every particle in its own).
pub(super) fn id_of(ids: &[ParticleId], slot: usize) -> ParticleId {
    ids.get(slot).copied().unwrap_or(ParticleId(slot as u32))
}

/// Where each id is stored: the ids in increasing order where they are not `0..N-1`, and the
/// slot of each id by its rank.
#[derive(Clone, Debug, Default)]
pub(super) struct IdIndex {
    /// The ids, increasing; empty where they are `0..N-1` (the rank of an id is then the id).
    sorted: Vec<ParticleId>,
    /// The slot of each id by its rank; empty while every particle is in the slot of its rank.
    slots: Vec<Slot>,
}

impl IdIndex {
    /// The index of the slots' ids `ids` (empty: every particle `k` is id `k` in slot `k`).
    pub(super) fn new(ids: &[ParticleId]) -> IdIndex {
        let n = ids.len();
        if ids.iter().all(|id| id.index() < n) {
            // A permutation of 0..N-1 (a world read from a checkpoint is checked to hold one).
            let mut slots = vec![Slot(0); n];
            for (slot, id) in ids.iter().enumerate() {
                slots[id.index()] = Slot(slot as u32);
            }
            return IdIndex { sorted: Vec::new(), slots };
        }
        let mut by_id: Vec<(ParticleId, Slot)> =
            ids.iter().enumerate().map(|(slot, &id)| (id, Slot(slot as u32))).collect();
        by_id.sort_unstable();
        IdIndex { sorted: by_id.iter().map(|&(id, _)| id).collect(), slots: by_id.iter().map(|&(_, s)| s).collect() }
    }

    /// The slot of `id` among `n` particles; `None` for an id they do not hold.
    pub(super) fn slot(&self, id: ParticleId, n: usize) -> Option<usize> {
        self.rank(id, n).map(|rank| self.slot_of_rank(rank))
    }

    /// The rank of `id` among the `n` ids; `None` for an id the world does not hold.
    fn rank(&self, id: ParticleId, n: usize) -> Option<usize> {
        match self.sorted.is_empty() {
            true => (id.index() < n).then_some(id.index()),
            false => self.sorted.binary_search(&id).ok(),
        }
    }

    /// The slot of the id of rank `rank`.
    pub(super) fn slot_of_rank(&self, rank: usize) -> usize {
        self.slots.get(rank).map_or(rank, |s| s.index())
    }
}

impl World {
    /// Rebuilds where each id is stored from the slots' ids (a world read from a checkpoint,
    /// checked against its scene, before it answers by id).
    pub(crate) fn index_ids(&mut self) {
        self.index = IdIndex::new(&self.ids);
    }

    /// The id of the particle in slot `slot`.
    pub fn id(&self, slot: Slot) -> ParticleId {
        id_of(&self.ids, slot.index())
    }

    /// The slot particle `id` is stored in now; `None` for an id the scene does not have.
    pub fn slot(&self, id: ParticleId) -> Option<Slot> {
        self.index.slot(id, self.particles.len()).map(|s| Slot(s as u32))
    }

    /// The slot of particle `id`, one of the world's own (its groups' members, its logs' pairs:
    /// a world read from a checkpoint is checked against its scene first); an id it does not
    /// hold reads as the slot of its number, which the callers never ask for.
    pub(crate) fn slot_index(&self, id: ParticleId) -> usize {
        self.slot(id).map_or(id.index(), |s| s.index())
    }

    /// The ids of the particles, increasing.
    pub fn particle_ids(&self) -> impl Iterator<Item = ParticleId> + '_ {
        let dense = self.index.sorted.is_empty();
        let n = if dense { self.particles.len() } else { 0 };
        (0..n as u32).map(ParticleId).chain(self.index.sorted.iter().copied())
    }

    /// The slots of the particles in increasing order of their ids.
    pub(super) fn slots_by_id(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.particles.len()).map(|rank| self.index.slot_of_rank(rank))
    }

    /// The refusal of `id`, which the world does not hold.
    pub(crate) fn unknown_particle(&self, id: ParticleId) -> SelectionError {
        let mut ids = self.particle_ids();
        let first = ids.next().unwrap_or(ParticleId(0));
        let last = self.particle_ids().last().unwrap_or(first);
        let gaps = (last.index() - first.index() + 1) != self.particles.len();
        SelectionError::UnknownParticle { id, first, last, gaps }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_with_gaps_are_found_by_rank() {
        // Slots hold ids 30, 4, 17.
        let index = IdIndex::new(&[ParticleId(30), ParticleId(4), ParticleId(17)]);
        assert_eq!(index.sorted, [ParticleId(4), ParticleId(17), ParticleId(30)]);
        let slot = |id: u32| index.rank(ParticleId(id), 3).map(|r| index.slot_of_rank(r));
        assert_eq!([slot(4), slot(17), slot(30), slot(2), slot(31)], [Some(1), Some(2), Some(0), None, None]);
    }

    #[test]
    fn a_permutation_of_the_first_ids_keeps_the_identity_ranks() {
        let index = IdIndex::new(&[ParticleId(2), ParticleId(0), ParticleId(1)]);
        assert!(index.sorted.is_empty());
        assert_eq!((0..3).map(|r| index.slot_of_rank(r)).collect::<Vec<_>>(), [1, 2, 0]);
        let empty = IdIndex::new(&[]);
        assert_eq!((empty.rank(ParticleId(5), 9), empty.slot_of_rank(5)), (Some(5), 5));
    }
}
