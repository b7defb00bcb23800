//! The Morton re-sort: when the particles lie scattered in memory, storing them along the
//! Morton curve and carrying everything kept by slot along, ids unchanged.

use super::{IdIndex, World, id_of};
use crate::particles::permute;
use grainbond_geom::math::Real;
use grainbond_neighbor::{VerletList, morton_order};

/// The fewest particles whose order [`World::is_scattered`] checks: below it the arrays stay
/// in the caches whatever the order.
const REORDER_MIN_PARTICLES: usize = 4096;

/// How scattered, in units of `N^(2/3)`, the mean index distance of candidate pairs may grow
/// before the particles are reordered (see [`World::is_scattered`]).
const REORDER_SCATTER: Real = 2.0;

impl World {
    /// Whether the particles lie so scattered in memory that reordering them pays: a sample
    /// of at least [`REORDER_MIN_PARTICLES`] whose candidate pairs lie further apart in index,
    /// on average, than [`REORDER_SCATTER`] times `N^(2/3)` (a lattice stored row by row, or
    /// along the Morton curve, gives about 0.4; particles in random order `N^(1/3)/3`).
    pub(super) fn is_scattered(&self) -> bool {
        let n = self.particles.len();
        let pairs = self.neighbors.pairs();
        if n < REORDER_MIN_PARTICLES || pairs.is_empty() {
            return false;
        }
        let spread: u64 = pairs.iter().map(|&[i, j]| u64::from(j - i)).sum();
        spread as Real / pairs.len() as Real > REORDER_SCATTER * (n as Real).powf(2.0 / 3.0)
    }

    /// Stores the particles in the order of the Morton curve (cells of a diameter), ids
    /// unchanged.
    pub(super) fn reorder_along_morton_curve(&mut self) {
        let diameter = 2.0 * self.particles.largest_radius();
        let order = morton_order(&self.particles.position, diameter);
        self.reorder(&order);
    }

    /// Stores in slot `k` the particle slot `order[k]` holds, carrying along everything kept
    /// by particle index: state, walls' histories, bonds and contact springs (turned round
    /// where a pair's order flips), groups; then rebuilds the neighbour list for the new
    /// indices. Ids ([`World::id`]) stay those of the scene.
    pub(super) fn reorder(&mut self, order: &[u32]) {
        let n = self.particles.len();
        if order.iter().enumerate().all(|(slot, &old)| slot == old as usize) {
            return;
        }
        let mut new_index = vec![0u32; n];
        for (slot, &old) in order.iter().enumerate() {
            new_index[old as usize] = slot as u32;
        }
        self.particles.permute(order);
        permute(&mut self.predicted_velocity, order);
        permute(&mut self.predicted_spin, order);
        let walls = self.walls.len();
        self.wall_histories = order
            .iter()
            .flat_map(|&old| self.wall_histories[old as usize * walls..(old as usize + 1) * walls].iter().copied())
            .collect();
        self.ids = order.iter().map(|&old| id_of(&self.ids, old as usize)).collect();
        self.index = IdIndex::new(&self.ids);
        if let Some(bonds) = &mut self.bonds {
            bonds.store.renumber(&new_index);
        }
        self.rebuild_bond_table();
        self.pairs.renumber(&new_index);
        self.neighbors = VerletList::new(self.skin);
        self.neighbors.update(&self.particles.position, &self.particles.radius);
    }
}
