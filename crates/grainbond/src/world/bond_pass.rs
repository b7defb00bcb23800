//! The bond pass: every intact bond advanced by the step and summed into its particles'
//! forces in the two rounds of the `blocks` module, and the bonds that broke logged.

use super::{World, id_of};
use crate::blocks::{BlockTable, Layout, add_both_shares, add_first_share, in_blocks, list_inside};
use grainbond_bond::{BondPass, BondSlice, Breakage, BrokenBond};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{Bodies, PairForces, sphere_sphere};

/// Bonds a round of the bond pass lists at a time, evaluated into a buffer it then sums (a
/// multiple of the four lanes: where all are intact and inside the block, none is left over
/// for the scalar law); 256 gave 1 % fewer instructions than 64 on the bonded lattice.
const BOND_CHUNK: usize = 256;

/// The bonds that broke in a run of blocks (store index and how), in index order.
type Broke = Vec<(usize, Breakage)>;

/// Round 1's work on a run of pieces: their crossing bonds' columns and slots.
type CrossingBonds<'w> = (BondSlice<'w>, &'w mut [PairForces]);

/// Round 2's work on a run of blocks: their bonds' columns and their particles' forces and
/// torques.
type BlockBonds<'w> = (BondSlice<'w>, &'w mut [Vector], &'w mut [Vector]);

/// The breakages of two runs of blocks, the first's first.
fn concatenate(mut first: Broke, second: Broke) -> Broke {
    first.extend(second);
    first
}

/// Cuts round 1's work of pieces `first..` before piece `middle`.
fn split_crossing<'w>(
    table: &BlockTable,
    (slice, out): CrossingBonds<'w>,
    first: usize,
    middle: usize,
) -> (CrossingBonds<'w>, CrossingBonds<'w>) {
    let (a, b) = slice.split_at(table.piece_start(middle));
    let (out_a, out_b) = out.split_at_mut(table.piece_cut(first, middle).crossing);
    ((a, out_a), (b, out_b))
}

/// Round 1 on piece `p`: advances its crossing bonds into their slots.
#[inline(always)]
fn advance_crossing(table: &BlockTable, pass: &BondPass, p: usize, (mut slice, out): CrossingBonds) -> Broke {
    slice.advance(&table.crossing[table.piece(p)], pass, out)
}

/// Cuts round 2's work of blocks `first..` before block `middle`.
fn split_blocks<'w>(
    table: &BlockTable,
    (slice, force, torque): BlockBonds<'w>,
    first: usize,
    middle: usize,
) -> (BlockBonds<'w>, BlockBonds<'w>) {
    let (a, b) = slice.split_at(table.start(middle));
    let at = table.cut(first, middle).particles;
    let ((force_a, force_b), (torque_a, torque_b)) = (force.split_at_mut(at), torque.split_at_mut(at));
    ((a, force_a, torque_a), (b, force_b, torque_b))
}

/// Round 2 on block `b`: starts its particles' sums with the crossing bonds' slots `out`
/// whose second particle they are, then advances its other bonds a chunk at a time and adds
/// every bond to its particles in index order (a crossing one's slot to its first).
#[inline(always)]
fn sum_block(
    table: &BlockTable,
    pass: &BondPass,
    out: &[PairForces],
    b: usize,
    (mut slice, force, torque): BlockBonds,
) -> Broke {
    let torque = &mut torque[..force.len()]; // one bounds check serves both
    table.add_incoming(b, out, force, torque);
    let (first, bound) = (table.particles(b).start, table.bound(b));
    let mut crossing = out[table.crossing_of(b)].iter();
    let crossing_bonds = &table.crossing[table.crossing_of(b)];
    let bonds = table.interactions(b);
    let (mut listed, mut evaluated) = ([0u32; BOND_CHUNK], [PairForces::default(); BOND_CHUNK]);
    let mut broke = Vec::new();
    for start in bonds.clone().step_by(BOND_CHUNK) {
        let range = start..(start + BOND_CHUNK).min(bonds.end);
        let inside = list_inside(range.clone(), crossing_bonds, &mut listed);
        broke.extend(slice.advance(inside, pass, &mut evaluated[..inside.len()]));
        let mut inside = evaluated.iter();
        #[expect(clippy::expect_used, reason = "the block table gives a slot to every bond it lists")]
        for k in range {
            let (i, j) = slice.pair(k);
            let i = i as usize - first;
            if j >= bound {
                let slot = crossing.next().expect("a slot for every crossing bond");
                add_first_share(&mut force[i], &mut torque[i], slot);
            } else {
                let slot = inside.next().expect("a slot for every inside bond");
                add_both_shares(force, torque, [i, j as usize - first], slot);
            }
        }
    }
    broke
}

impl World {
    /// Adds every particle's bond forces to `force` and `torque`, advancing the bonds by `dt`;
    /// logs and marks the bonds that broke, and says whether one did.
    pub(super) fn sum_bond_forces(&mut self, force: &mut [Vector], torque: &mut [Vector], dt: Real) -> bool {
        let Some(bonds) = &mut self.bonds else {
            return false;
        };
        let p = &self.particles;
        let bodies = Bodies {
            position: &p.position,
            radius: &p.radius,
            drift_velocity: &p.velocity,
            drift_spin: &p.spin,
            velocity: &self.predicted_velocity,
            spin: &self.predicted_spin,
        };
        let pass = BondPass { bodies, material: &bonds.material, reading: bonds.reading, dt, hold: self.holding_bonds };
        let Layout { table, out, .. } = &mut self.scratch.bond_blocks;
        let table: &BlockTable = table;
        // Round 1: the crossing bonds, into their slots, piece by piece.
        let mut broke = in_blocks(
            0..table.pieces(),
            (bonds.store.slice_mut(), out.as_mut_slice()),
            &|work, first, middle| split_crossing(table, work, first, middle),
            #[inline(always)]
            |p, work| advance_crossing(table, &pass, p, work),
            concatenate,
        );

        // Round 2: every other bond, summed as it goes.
        let out: &[PairForces] = out;
        let broke_inside = in_blocks(
            0..table.blocks(),
            (bonds.store.slice_mut(), force, torque),
            &|work, first, middle| split_blocks(table, work, first, middle),
            #[inline(always)]
            |b, work| sum_block(table, &pass, out, b, work),
            concatenate,
        );
        if broke.is_empty() && broke_inside.is_empty() {
            return false;
        }
        broke.extend(broke_inside);
        broke.sort_by_key(|(k, _)| *k);
        self.record_breaks(&broke);
        true
    }

    /// Marks the bonds that broke at this step (store index and how, in index order) and logs
    /// them by pair of ids.
    pub(super) fn record_breaks(&mut self, broke: &[(usize, Breakage)]) {
        let Some(bonds) = &mut self.bonds else {
            return;
        };
        let p = &self.particles;
        for (k, breakage) in broke {
            bonds.store.mark_broken(*k, breakage.mode);
            let (i, j) = bonds.store.pair(*k);
            let (a, b) = (i as usize, j as usize);
            #[expect(clippy::expect_used, reason = "the law broke it on this geometry, at these positions")]
            let geometry = sphere_sphere(p.position[a], p.radius[a], p.position[b], p.radius[b])
                .expect("a bond that broke had a geometry");
            let (id_a, id_b) = (id_of(&self.ids, a), id_of(&self.ids, b));
            let ids = (id_a.min(id_b), id_a.max(id_b));
            bonds.broken.push(BrokenBond::new(self.step, self.time, ids, &p.position[a], &geometry, breakage));
        }
        // The bonds of one step are logged by pair of ids, whatever the particles' slots.
        let first_of_step = bonds.broken.len() - broke.len();
        bonds.broken[first_of_step..].sort_by_key(|b| (b.i, b.j));
    }
}
