//! The contact pass: every candidate pair's contact law, advanced by the step and summed into
//! its particles' forces in the two rounds of the `blocks` module, the walls' slots added last.

use super::{World, resize_to_fit};
use crate::blocks::{BlockTable, Layout, Tally, add_both_shares, add_first_share, in_blocks, list_inside};
use crate::contacts::{CONTACT_CHUNK, Consecutive, Contacts};
use crate::pairs::SpringsMut;
use grainbond_geom::PairForces;
use grainbond_geom::math::{Real, Vector};

/// Round 1's work on a run of pieces: their crossing pairs' springs, slots, and whether each
/// touched.
type Crossing<'w> = (SpringsMut<'w>, &'w mut [PairForces], &'w mut [bool]);

/// Round 2's work on a run of blocks: their pairs' springs and their particles' forces and
/// torques.
type Columns<'w> = (SpringsMut<'w>, &'w mut [Vector], &'w mut [Vector]);

/// What a block of round 2 reads besides its own columns.
#[derive(Clone, Copy)]
struct BlockInputs<'a> {
    table: &'a BlockTable,
    contacts: &'a Contacts<'a>,
    pairs: &'a [[u32; 2]],
    /// Round 1's slots of the crossing pairs.
    out: &'a [PairForces],
    /// Whether each crossing pair touched in round 1.
    crossing_touched: &'a [bool],
    /// The wall pass's slots, `wall_out[i * wall_count + w]`.
    wall_out: &'a [PairForces],
    wall_count: usize,
}

/// Cuts round 1's work of pieces `first..` before piece `middle`.
fn split_crossing<'w>(
    table: &BlockTable,
    (springs, out, touched): Crossing<'w>,
    first: usize,
    middle: usize,
) -> (Crossing<'w>, Crossing<'w>) {
    let cut = table.piece_cut(first, middle);
    let (a, b) = springs.split_at(cut.interactions);
    let (out_a, out_b) = out.split_at_mut(cut.crossing);
    let (touched_a, touched_b) = touched.split_at_mut(cut.crossing);
    ((a, out_a, touched_a), (b, out_b, touched_b))
}

/// Round 1 on piece `p`: evaluates its crossing pairs into their slots (zero for pairs
/// apart), marking those that touch.
#[inline(always)]
fn evaluate_crossing(
    table: &BlockTable,
    contacts: &Contacts,
    pairs: &[[u32; 2]],
    p: usize,
    (mut springs, out, touched): Crossing,
) {
    let start = table.piece_start(p);
    let mut touching = [0; CONTACT_CHUNK];
    let crossing = table.crossing[table.piece(p)].chunks(CONTACT_CHUNK);
    for ((listed, out), touched) in crossing.zip(out.chunks_mut(CONTACT_CHUNK)).zip(touched.chunks_mut(CONTACT_CHUNK)) {
        out.fill(PairForces::default()); // the slots of pairs apart are read too
        touched.fill(false);
        let mut sink = |m: u8, _, forces: &PairForces| out[m as usize] = *forces;
        for &m in contacts.evaluate_listed(pairs, listed, &mut springs, start, &mut touching, &mut sink) {
            touched[m as usize] = true;
        }
    }
}

/// Cuts round 2's work of blocks `first..` before block `middle`.
fn split_blocks<'w>(
    table: &BlockTable,
    (springs, force, torque): Columns<'w>,
    first: usize,
    middle: usize,
) -> (Columns<'w>, Columns<'w>) {
    let cut = table.cut(first, middle);
    let (a, b) = springs.split_at(cut.interactions);
    let at = cut.particles;
    let ((force_a, force_b), (torque_a, torque_b)) = (force.split_at_mut(at), torque.split_at_mut(at));
    ((a, force_a, torque_a), (b, force_b, torque_b))
}

/// Round 2 on block `b`: starts its particles' sums with the crossing pairs' slots whose
/// second particle they are, evaluates its other pairs a chunk at a time, adding every
/// touching pair to its particles in index order (a crossing one's slot to its first), then
/// adds each particle's wall slots; returns the block's tally.
#[inline(always)]
fn sum_block(inputs: &BlockInputs, b: usize, (mut springs, force, torque): Columns) -> Tally {
    let BlockInputs { table, contacts, pairs, out, crossing_touched, wall_out, wall_count } = *inputs;
    let torque = &mut torque[..force.len()]; // one bounds check serves both
    table.add_incoming(b, out, force, torque);
    let (first, start) = (table.particles(b).start, table.start(b));
    // The crossing pairs with their slots, merged by index with the touching
    // inside ones: each particle adds its pairs in index order.
    let crossing_of = table.crossing_of(b);
    let (crossing, slots) = (&table.crossing[crossing_of.clone()], &out[crossing_of]);
    let mut added = 0; // crossing pairs added so far
    let add_crossing = |upto: usize, added: &mut usize, force: &mut [Vector], torque: &mut [Vector]| {
        for (&c, slot) in crossing[*added..upto].iter().zip(&slots[*added..upto]) {
            let i = pairs[c as usize][0] as usize - first;
            add_first_share(&mut force[i], &mut torque[i], slot);
        }
        *added = upto;
    };
    let before = |k: usize, added: usize| added + crossing[added..].partition_point(|&c| (c as usize) < k);
    let (mut listed, mut touching_buffer) = ([0u32; CONTACT_CHUNK], [0u8; CONTACT_CHUNK]);
    let mut evaluated = [PairForces::default(); CONTACT_CHUNK];
    let mut count = 0;
    let interactions = table.interactions(b);
    for chunk_start in interactions.clone().step_by(CONTACT_CHUNK) {
        let chunk = chunk_start..(chunk_start + CONTACT_CHUNK).min(interactions.end);
        // A chunk without crossing pairs evaluates its run of pairs and adds each
        // touching one as it is evaluated (in index order); one with some lists
        // its inside pairs and keeps their forces to merge the crossing ones in.
        if before(chunk.end, added) == added {
            let run = Consecutive { start: chunk.start, len: chunk.len() };
            let mut add = |_, [i, j]: [usize; 2], slot: &PairForces| {
                add_both_shares(force, torque, [i - first, j - first], slot);
            };
            count += contacts.evaluate_listed(pairs, run, &mut springs, start, &mut touching_buffer, &mut add).len();
            continue;
        }
        let inside = list_inside(chunk.clone(), crossing, &mut listed);
        let mut keep = |m: u8, _, forces: &PairForces| evaluated[m as usize] = *forces;
        let touching = contacts.evaluate_listed(pairs, inside, &mut springs, start, &mut touching_buffer, &mut keep);
        count += touching.len();
        for &m in touching {
            let k = inside[m as usize] as usize;
            add_crossing(before(k, added), &mut added, force, torque);
            add_both_shares(force, torque, pairs[k].map(|x| x as usize - first), &evaluated[m as usize]);
        }
        add_crossing(before(chunk.end, added), &mut added, force, torque);
    }
    if wall_count > 0 {
        let walls = wall_out[first * wall_count..].chunks(wall_count);
        for ((f, t), slots) in force.iter_mut().zip(torque.iter_mut()).zip(walls) {
            for slot in slots {
                add_first_share(f, t, slot);
            }
        }
    }
    Tally::contact_block(table, b, count, crossing_touched)
}

impl World {
    /// Adds every particle's contact forces (pairs, then walls from their slots) to `force` and
    /// `torque` (which hold its bond sums, or zero),
    /// advancing the contact springs by `dt`; returns how many pairs touch, and the work of the
    /// blocks.
    pub(super) fn sum_contact_forces(&mut self, force: &mut [Vector], torque: &mut [Vector], dt: Real) -> Tally {
        let contacts = Contacts {
            particles: &self.particles,
            predicted: (&self.predicted_velocity, &self.predicted_spin),
            contact: &self.contact,
            material_count: self.material_count,
            dt,
        };
        let pairs = &self.pairs.pairs;
        let Layout { table, out, .. } = &mut self.scratch.pair_blocks;
        let table: &BlockTable = table;
        let (wall_out, wall_count) = (&self.scratch.wall_out, self.walls.len());
        let crossing_touched = &mut self.scratch.crossing_touched;
        resize_to_fit(crossing_touched, table.crossing.len(), false);
        // Round 1: the crossing pairs, into their slots, piece by piece.
        in_blocks(
            0..table.pieces(),
            (self.pairs.springs.as_mut(), out.as_mut_slice(), crossing_touched.as_mut_slice()),
            &|work, first, middle| split_crossing(table, work, first, middle),
            #[inline(always)]
            |p, work| evaluate_crossing(table, &contacts, pairs, p, work),
            |(), ()| (),
        );
        let crossing_touched: &[bool] = crossing_touched;

        // Round 2: every other pair, summed as it goes, then the walls.
        let out: &[PairForces] = out;
        let inputs = BlockInputs { table, contacts: &contacts, pairs, out, crossing_touched, wall_out, wall_count };
        in_blocks(
            0..table.blocks(),
            (self.pairs.springs.as_mut(), force, torque),
            &|work, first, middle| split_blocks(table, work, first, middle),
            #[inline(always)]
            |b, work| sum_block(&inputs, b, work),
            Tally::combine,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_scene::Scene;

    /// A column of touching beads settling under gravity on its fixed bottom layer: the
    /// contacts come and go unevenly along it, so the pair blocks go uneven and are cut anew,
    /// while each thread count gives the same states to the bit.
    #[test]
    fn pair_blocks_cut_anew_as_contacts_come_change_no_bit() {
        let scene = Scene::from_ron(
            r#"Scene(
            name: "settling column",
            materials: { "glass": (density: 2600.0, contact: (stiffness: Scaled, k_n: 5.1e7, k_t: 5.1e7, mu_s: 0.3, mu_d: 0.3)) },
            particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: (10, 10, 40), radius: 0.002, material: "glass"))],
            gravity: (0.0, 0.0, -9.81),
            time_step: Fixed(1e-7),
            stages: [
                Assign((group: "bottom", select: Region(Box(min: (-1.0, -1.0, -1.0), max: (1.0, 1.0, 0.002))), motion: Some(Fixed))),
                Run((duration: 1e-4)),
            ],
            output: (final_checkpoint: false, plot: false),
        )"#,
            "column.ron",
        )
        .unwrap();
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let world = pool.install(|| crate::run_scene(&scene, None)).unwrap().world;
            assert!(world.contact_count() > 1000, "{} contacts", world.contact_count());
            (ron::to_string(&world).unwrap(), world.scratch.pair_blocks.uneven_passes)
        };
        let (one, _) = run(1);
        for threads in [2, 3] {
            let (state, uneven) = run(threads);
            assert!(uneven > 0, "{threads} threads: the blocks never went uneven");
            assert!(state == one, "{threads} threads differ from 1");
        }
    }

    /// A bonded block of beads built on one thread and stepped on three: its bond and pair
    /// blocks are cut anew for the three (not left as one block, run by one thread), to the
    /// same state as steps on one thread.
    #[test]
    fn blocks_are_cut_anew_for_the_pool_a_world_steps_in() {
        let scene = Scene::from_ron(
            r#"Scene(
            name: "bonded block",
            materials: { "glass": (density: 2600.0, contact: (stiffness: Scaled, k_n: 5.1e7, k_t: 5.1e7, mu_s: 0.3, mu_d: 0.3),
                bond: Some((k_n: 5.1e7, k_s: 5.1e7, k_r: 5.1e6, k_o: 5.1e6, criterion: Paraboloid,
                    thresholds: FromStrength(strength: 0.42, d_mean: 0.004)))) },
            particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: (12, 12, 12), radius: 0.002, material: "glass"))],
            gravity: (0.0, 0.0, -9.81),
            time_step: Fixed(1e-7),
            stages: [Bond((material: "glass", tolerance: 1e-9))],
            output: (final_checkpoint: false, plot: false),
        )"#,
            "block.ron",
        )
        .unwrap();
        let pool = |threads: usize| rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let built = || pool(1).install(|| crate::run_scene(&scene, None)).unwrap().world;
        let steps = |world: &mut World| (0..20).for_each(|_| world.step());
        let (mut on_one, mut on_three) = (built(), built());
        assert_eq!(on_three.scratch.bond_blocks.table.blocks(), 1);
        pool(1).install(|| steps(&mut on_one));
        pool(3).install(|| steps(&mut on_three));
        assert_eq!(on_three.scratch.bond_blocks.table.blocks(), 3);
        assert_eq!(on_three.scratch.pair_blocks.table.blocks(), 3);
        assert!(ron::to_string(&on_three).unwrap() == ron::to_string(&on_one).unwrap(), "3 threads differ from 1");
    }
}
