//! Force sums by particle block: each interaction's forces go to its two particles as it is
//! evaluated, with no slot to write and gather back but for the few that cross blocks, and
//! each particle's sum is bitwise that of a gather of every slot in index order.
//!
//! Particles are cut into blocks of consecutive indices. An interaction `(i, j)` (`i < j`, the
//! list sorted) belongs to the block of `i`; it *crosses* when `j` lies in a later block. A
//! pass runs in two rounds:
//! 1. the crossing interactions are evaluated into their slots, cut into as many pieces of
//!    equal count as there are blocks. Not by block: the last block has none of its own, so
//!    its thread would wait out the round; and a crossing interaction's time is mostly that
//!    of fetching its far particle, touching or not;
//! 2. each block, on a thread of its own, starts every particle's sum with the slots of the
//!    crossing interactions whose second particle it is (first particles of earlier blocks:
//!    sorted before all the block's own interactions), then evaluates its other interactions
//!    in order, adding each to both particles, and the slot of each crossing one to its first
//!    particle.
//!
//! So every particle adds its interactions in index order, as a gather does, however the
//! particles are cut: the cut only decides who computes what, so it may follow the thread
//! count (one block on one thread: nothing crosses) and the work each interaction is expected
//! to take: blocks are cut to about equal work ([`Work`]), one a thread, so that the threads of
//! a round finish together. A gather adds the zero slots of pairs apart too; skipping them
//! changes no bit, since a sum that starts at `+0` is never `-0`, and adding a zero to anything
//! else leaves it as it is.

use crate::awake::wait_awake;
use crate::world::resize_to_fit;
use grainbond_geom::PairForces;
use grainbond_geom::isa::widest;
use grainbond_geom::math::Vector;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

/// The fewest particles a block holds on average: a pass cuts at most `n / MIN_BLOCK` blocks.
const MIN_BLOCK: usize = 256;

/// The work a pass is expected to spend on a particle and on each kind of interaction: what
/// blocks are balanced by. An interaction's work is counted at both its ends (its particles):
/// round 2 of a block evaluates the interactions with both ends in it, and none of those with
/// one end on either side of a cut (round 1 does), so two blocks that count the same work do
/// the same in round 2, whatever crosses between them (counted at the first particle alone,
/// each block but the last carried its upper cut's crossing pairs; on the unbonded 1e5 lattice
/// those are 0.4 % of a block's work, more in small samples). Units of a sixteenth of a contact
/// pair apart (eight at each end): a touching pair costs
/// four pairs apart, a bond six; a particle, its share of the sums, an eighth of a pair apart.
/// Fitted to the four blocks' times of the unbonded 1e5 lattice on 2 threads, where a touching
/// pair at a particle's weight of one apart pair left the bottom block 10 % heavier.
pub(crate) struct Work;

impl Work {
    pub const PARTICLE: u32 = 2;
    /// At each end, as the other weights of interactions.
    pub const PAIR_APART: u32 = 8;
    pub const PAIR_TOUCHING: u32 = 32;
    pub const BOND: u32 = 48;

    /// The work of a contact pair at each of its ends, touching or apart.
    pub fn pair(touching: bool) -> u32 {
        if touching { Self::PAIR_TOUCHING } else { Self::PAIR_APART }
    }

    /// The work of a block of contact pairs: its `particles`, and the `ends` of pairs among
    /// them, `touching` of those of pairs that touch; what the cut counts for the same block.
    pub fn contact_block(particles: usize, ends: usize, touching: usize) -> u64 {
        let count = |n: usize, work: u32| n as u64 * u64::from(work);
        count(particles, Self::PARTICLE)
            + count(ends - touching, Self::PAIR_APART)
            + count(touching, Self::PAIR_TOUCHING)
    }
}

/// What a new cut of the pair blocks costs, as a fraction of a pass: about a half (1.4 ms
/// against a pass of 2.5-3 ms, unbonded 1e5 lattice on 2 threads; the cut is serial). With one
/// block a thread, a pass waits for its heaviest block, so the blocks are cut anew once the
/// passes since the last cut have waited that long on the heaviest over the mean
/// ([`Layout::is_uneven_after`]): soon after a large change, later after a small one.
const CUT_COST_DIVISOR: u64 = 2;

/// How one kind of interaction (bonds or contact pairs) falls into particle blocks, and the
/// slots of its crossing interactions.
#[derive(Clone, Debug, Default)]
pub(crate) struct Layout {
    /// The block tables.
    pub table: BlockTable,
    /// The forces of every crossing interaction, by its position in [`BlockTable::crossing`].
    pub out: Vec<PairForces>,
    /// The least excess work of the heaviest block in a pass since the last build, in units of
    /// [`Work`] times the block count (what even blocks would do less): the best this cut
    /// does, which a new one would do no better at.
    least_excess: u64,
    /// The excess work of the passes since the last build above `least_excess`, summed.
    waited: u64,
    /// How many times a pass was found uneven ([`Layout::is_uneven_after`]).
    pub uneven_passes: u64,
    /// The size of the rayon pool the blocks were cut for (zero: never cut).
    threads: usize,
}

/// Which interactions each particle block owns, which of them cross, and which crossing ones
/// each particle receives.
#[derive(Clone, Debug, Default)]
pub(crate) struct BlockTable {
    /// The first particle of every block, then the particle count (`blocks + 1` entries).
    bounds: Vec<u32>,
    /// The first interaction of every block, then their count (`blocks + 1` entries).
    starts: Vec<usize>,
    /// The index of every crossing interaction, increasing.
    pub crossing: Vec<u32>,
    /// The first position in `crossing` of every block, then its length.
    crossing_starts: Vec<usize>,
    /// For particle `x`, `incoming[incoming_offsets[x]..incoming_offsets[x + 1]]` are the
    /// positions in `crossing` of the crossing interactions whose second particle it is.
    incoming_offsets: Vec<u32>,
    incoming: Vec<u32>,
    /// A number a particle while building (kept to build without allocating): its work while
    /// the blocks are cut, then its fill position in `incoming`.
    cursor: Vec<u32>,
}

impl Layout {
    /// Lays out the interactions `pairs` (`(i, j)`, `i < j`, sorted) of `n` particles for the
    /// threads of the current rayon pool, a block of about equal work for each (fewer where a
    /// block would be smaller than [`MIN_BLOCK`]), `work(i, j)` that of an interaction (in
    /// units of [`Work`]). One a thread, since each cut adds crossing interactions (a crossing
    /// pair takes round 1 two to four times an inside one's time: its far particle is fetched);
    /// finer blocks, which let a fast thread take some of a slow one's, measured ahead on some
    /// hosts and behind on others (docs/decisions.md).
    pub fn build(&mut self, n: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone, work: impl Fn(u32, u32) -> u32) {
        self.threads = rayon::current_num_threads();
        self.table.build(n, self.threads, pairs, work);
        resize_to_fit(&mut self.out, self.table.crossing.len(), PairForces::default());
        (self.least_excess, self.waited) = (u64::MAX, 0);
    }

    /// Whether the blocks were cut for a pool of the current one's size. A world built in one
    /// pool and stepped in another (or outside any, on the global pool) would otherwise run
    /// one block on many threads, or many on one.
    pub fn fits_current_pool(&self) -> bool {
        self.threads == rayon::current_num_threads()
    }

    /// Counts a pass that reported `tally`; says whether the passes since the last cut waited so
    /// long on their heaviest blocks that a new cut would pay for itself: when their excess work
    /// (the heaviest block's over the mean), less the least any of them had, adds up to
    /// [`CUT_COST_DIVISOR`]th of a pass's work.
    pub fn is_uneven_after(&mut self, tally: &Tally) -> bool {
        let excess = (tally.heaviest * self.table.blocks() as u64).saturating_sub(tally.total);
        self.least_excess = self.least_excess.min(excess);
        self.waited += excess - self.least_excess;
        let uneven = self.waited * CUT_COST_DIVISOR >= tally.total.max(1);
        self.uneven_passes += u64::from(uneven);
        uneven
    }
}

/// What a block of a pass reports, combined over blocks: its interactions that touch, and the
/// work it did (in units of [`Work`]), heaviest block and all.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Tally {
    pub touching: usize,
    pub heaviest: u64,
    pub total: u64,
}

impl Tally {
    /// The tally of one block that did `work`, `touching` of its interactions touching.
    pub fn block(touching: usize, work: u64) -> Tally {
        Tally { touching, heaviest: work, total: work }
    }

    /// The tally of contact block `b` of `table`, whose inside pairs (round 2's) touched
    /// `inside_touching` times, and whose crossing pairs touched as `crossing_touched` says (a
    /// flag by position in [`BlockTable::crossing`], from round 1): its touching pairs, and its
    /// work as the cut counts it, both ends of its inside pairs, one of the crossing pairs it
    /// is an end of.
    pub fn contact_block(table: &BlockTable, b: usize, inside_touching: usize, crossing_touched: &[bool]) -> Tally {
        let (own, incoming) = (table.crossing_of(b), table.incoming_of(b));
        let inside = table.interactions(b).len() - own.len();
        let own_touching = crossing_touched[own.clone()].iter().filter(|&&t| t).count();
        let incoming_touching = incoming.iter().filter(|&&c| crossing_touched[c as usize]).count();
        let ends = 2 * inside + own.len() + incoming.len();
        let touching_ends = 2 * inside_touching + own_touching + incoming_touching;
        let particles = table.particles(b).len();
        Tally::block(inside_touching + own_touching, Work::contact_block(particles, ends, touching_ends))
    }

    /// Two tallies as one.
    pub fn combine(a: Tally, b: Tally) -> Tally {
        Tally { touching: a.touching + b.touching, heaviest: a.heaviest.max(b.heaviest), total: a.total + b.total }
    }
}

impl BlockTable {
    /// Cuts `wanted` blocks (fewer where a block would be smaller than [`MIN_BLOCK`]) and lists
    /// the crossing interactions and each particle's incoming ones.
    fn build(
        &mut self,
        n: usize,
        wanted: usize,
        pairs: impl Iterator<Item = (u32, u32)> + Clone,
        work: impl Fn(u32, u32) -> u32,
    ) {
        self.cut_by_work(n, wanted.min(n / MIN_BLOCK).max(1), pairs.clone(), work);
        let blocks = self.blocks();
        self.starts.clear();
        self.crossing.clear();
        self.crossing_starts.clear();
        self.incoming_offsets.clear();
        self.incoming_offsets.resize(n + 1, 0);
        let mut count = 0;
        let mut block = 0;
        for (k, (i, j)) in pairs.clone().enumerate() {
            while i >= self.bounds[block + 1] {
                block += 1;
            }
            while self.starts.len() <= block {
                self.starts.push(k);
                self.crossing_starts.push(self.crossing.len());
            }
            if j >= self.bound(block) {
                assert!(self.crossing.len() < u32::MAX as usize, "more crossing interactions than a table can index");
                self.crossing.push(k as u32);
                self.incoming_offsets[j as usize + 1] += 1;
            }
            count = k + 1;
        }
        while self.starts.len() <= blocks {
            self.starts.push(count);
            self.crossing_starts.push(self.crossing.len());
        }
        for x in 0..n {
            self.incoming_offsets[x + 1] += self.incoming_offsets[x];
        }
        self.incoming.clear();
        self.incoming.resize(self.crossing.len(), 0);
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.incoming_offsets[..n]);
        let mut position = 0;
        for (k, (_, j)) in pairs.enumerate() {
            if self.crossing.get(position) == Some(&(k as u32)) {
                let slot = &mut self.cursor[j as usize];
                self.incoming[*slot as usize] = position as u32;
                *slot += 1;
                position += 1;
            }
        }
    }

    /// Sets the bounds of `blocks` blocks of consecutive particles, each starting where the
    /// work of the particles before it (theirs and that of the interactions they are an end
    /// of) reaches its share of the whole.
    fn cut_by_work(
        &mut self,
        n: usize,
        blocks: usize,
        pairs: impl Iterator<Item = (u32, u32)>,
        work: impl Fn(u32, u32) -> u32,
    ) {
        assert!(n < u32::MAX as usize, "more particles than a table can index");
        let particle_work = &mut self.cursor;
        particle_work.clear();
        particle_work.resize(n, Work::PARTICLE);
        for (i, j) in pairs {
            let w = work(i, j);
            particle_work[i as usize] += w;
            particle_work[j as usize] += w;
        }
        let total: u64 = particle_work.iter().map(|&w| u64::from(w)).sum();
        let blocks = blocks as u64;
        self.bounds.clear();
        self.bounds.push(0);
        let mut done = 0; // work of the particles before `x`
        for (x, &w) in particle_work.iter().enumerate() {
            if (self.bounds.len() as u64) < blocks && done * blocks >= total * self.bounds.len() as u64 {
                self.bounds.push(x as u32);
            }
            done += u64::from(w);
        }
        self.bounds.resize(blocks as usize, n as u32);
        self.bounds.push(n as u32);
    }

    /// How many blocks there are (at least one).
    pub fn blocks(&self) -> usize {
        self.bounds.len().saturating_sub(1).max(1)
    }

    /// The particles of block `b`.
    pub fn particles(&self, b: usize) -> Range<usize> {
        self.bounds.get(b).map_or(0, |&first| first as usize)..self.bound(b) as usize
    }

    /// The first particle past block `b`: its interactions with a second particle from there on
    /// cross.
    pub fn bound(&self, b: usize) -> u32 {
        self.bounds.get(b + 1).copied().unwrap_or(0)
    }

    /// The interactions of block `b`.
    pub fn interactions(&self, b: usize) -> Range<usize> {
        self.starts[b]..self.starts[b + 1]
    }

    /// The positions in `crossing` of block `b`'s crossing interactions.
    pub fn crossing_of(&self, b: usize) -> Range<usize> {
        self.crossing_starts[b]..self.crossing_starts[b + 1]
    }

    /// The first interaction of block `b`, for cutting per-interaction arrays.
    pub fn start(&self, b: usize) -> usize {
        self.starts[b]
    }

    /// How many pieces round 1 cuts the crossing interactions into: one a block.
    pub fn pieces(&self) -> usize {
        self.blocks()
    }

    /// The positions in `crossing` of piece `p`: its equal share.
    pub fn piece(&self, p: usize) -> Range<usize> {
        let (pieces, crossing) = (self.pieces(), self.crossing.len());
        p * crossing / pieces..(p + 1) * crossing / pieces
    }

    /// The first interaction of the run piece `p` cuts per-interaction arrays at: that of its
    /// first crossing interaction (zero for the first piece, the count past the last).
    pub fn piece_start(&self, p: usize) -> usize {
        if p == 0 {
            return 0;
        }
        self.crossing.get(self.piece(p).start).map_or(self.starts[self.blocks()], |&k| k as usize)
    }

    /// Where the work of pieces `first..` is cut before piece `middle`, relative to its start.
    pub fn piece_cut(&self, first: usize, middle: usize) -> PieceCut {
        PieceCut {
            interactions: self.piece_start(middle) - self.piece_start(first),
            crossing: self.piece(middle).start - self.piece(first).start,
        }
    }

    /// Where the work of blocks `first..` is cut before block `middle`, relative to its start.
    pub fn cut(&self, first: usize, middle: usize) -> Cut {
        Cut {
            interactions: self.start(middle) - self.start(first),
            particles: self.particles(middle).start - self.particles(first).start,
        }
    }

    /// The positions in `crossing` of the crossing interactions whose second particle lies in
    /// block `b`.
    pub fn incoming_of(&self, b: usize) -> &[u32] {
        let particles = self.particles(b);
        &self.incoming[self.incoming_offsets[particles.start] as usize..self.incoming_offsets[particles.end] as usize]
    }

    /// Starts the sums `force`, `torque` of block `b`'s particles (the slices hold just them)
    /// with the shares of the crossing interactions they are the second particle of.
    pub fn add_incoming(&self, b: usize, out: &[PairForces], force: &mut [Vector], torque: &mut [Vector]) {
        if self.incoming_of(b).is_empty() {
            return; // nothing crosses into this block (always so for the first, or a lone one)
        }
        let first = self.particles(b).start;
        for (x, (f, t)) in force.iter_mut().zip(torque.iter_mut()).enumerate() {
            let (start, end) = (self.incoming_offsets[first + x], self.incoming_offsets[first + x + 1]);
            for &c in &self.incoming[start as usize..end as usize] {
                add_second_share(f, t, &out[c as usize]);
            }
        }
    }
}

/// Where [`BlockTable::cut`] cuts the work of a run of blocks: its interactions and its
/// particles, each counted from the run's start.
pub(crate) struct Cut {
    pub interactions: usize,
    pub particles: usize,
}

/// Where [`BlockTable::piece_cut`] cuts the work of a run of pieces of round 1: its run of
/// interactions and its crossing slots, each counted from the run's start.
pub(crate) struct PieceCut {
    pub interactions: usize,
    pub crossing: usize,
}

/// Lists into `listed` the interactions of `chunk` (at most `listed.len()`) that are not in
/// `crossing` (a block's crossing interactions, increasing): those inside the block, which
/// round 2 evaluates (the crossing ones were, in round 1). Most chunks hold no crossing one,
/// and list every interaction without looking at a pair.
#[inline(always)]
pub(crate) fn list_inside<'l>(chunk: Range<usize>, crossing: &[u32], listed: &'l mut [u32]) -> &'l [u32] {
    let after_start = &crossing[crossing.partition_point(|&c| (c as usize) < chunk.start)..];
    let mut crossing_here = after_start[..after_start.partition_point(|&c| (c as usize) < chunk.end)].iter().peekable();
    if crossing_here.peek().is_none() {
        let listed = &mut listed[..chunk.len()];
        for (slot, k) in listed.iter_mut().zip(chunk) {
            *slot = k as u32;
        }
        return listed;
    }
    let mut inside = 0;
    for k in chunk {
        if crossing_here.next_if_eq(&&(k as u32)).is_none() {
            listed[inside] = k as u32;
            inside += 1;
        }
    }
    &listed[..inside]
}

/// Adds what an interaction's slot applies to its first particle to that particle's sums.
#[inline(always)]
pub(crate) fn add_first_share(force: &mut Vector, torque: &mut Vector, slot: &PairForces) {
    *force += slot.force_i;
    *torque += slot.torque_i;
}

/// Adds what an interaction's slot applies to its second particle (the opposite force, its own
/// torque) to that particle's sums.
#[inline(always)]
pub(crate) fn add_second_share(force: &mut Vector, torque: &mut Vector, slot: &PairForces) {
    *force -= slot.force_i;
    *torque += slot.torque_j;
}

/// Adds an inside interaction's slot to the sums of both its particles, `[i, j]` (indices into
/// `force` and `torque`), first particle first.
#[inline(always)]
pub(crate) fn add_both_shares(force: &mut [Vector], torque: &mut [Vector], [i, j]: [usize; 2], slot: &PairForces) {
    add_first_share(&mut force[i], &mut torque[i], slot);
    add_second_share(&mut force[j], &mut torque[j], slot);
}

/// Runs `run` on every block of `blocks` with its share of `work`, which `split(work, first,
/// middle)` cuts before block `middle` (the work of blocks `first..`), halving across rayon's
/// threads; the results are combined in block order. Each block runs through [`widest`]: pass
/// `run` marked `#[inline(always)]` so that its body is compiled for the widest build with it.
pub(crate) fn in_blocks<W: Send, R: Send>(
    blocks: Range<usize>,
    work: W,
    split: &(impl Fn(W, usize, usize) -> (W, W) + Sync),
    run: impl Fn(usize, W) -> R + Sync,
    combine: fn(R, R) -> R,
) -> R {
    halving(blocks, work, split, &run, combine)
}

/// [`in_blocks`], recursively.
fn halving<W: Send, R: Send>(
    blocks: Range<usize>,
    work: W,
    split: &(impl Fn(W, usize, usize) -> (W, W) + Sync),
    run: &(impl Fn(usize, W) -> R + Sync),
    combine: fn(R, R) -> R,
) -> R {
    if blocks.len() <= 1 {
        return widest(
            #[inline(always)]
            || run(blocks.start, work),
        );
    }
    let middle = blocks.start + blocks.len() / 2;
    let (first, second) = split(work, blocks.start, middle);
    let second_done = AtomicBool::new(false);
    let (a, b) = rayon::join(
        || {
            let a = halving(blocks.start..middle, first, split, run, combine);
            wait_awake(&second_done);
            a
        },
        || {
            let b = halving(middle..blocks.end, second, split, run, combine);
            second_done.store(true, Ordering::Release);
            b
        },
    );
    combine(a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pairs of a row of `n` particles with neighbours 1, 7 and 300 further on.
    fn row_pairs(n: usize) -> Vec<(u32, u32)> {
        (0..n as u32)
            .flat_map(|i| [1, 7, 300].into_iter().map(move |d| (i, i + d)))
            .filter(|&(_, j)| j < n as u32)
            .collect()
    }

    fn build_on_four_threads(n: usize, pairs: &[(u32, u32)], work: impl Fn(u32, u32) -> u32 + Send) -> Layout {
        let mut layout = Layout::default();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
        pool.install(|| layout.build(n, pairs.iter().copied(), work));
        layout
    }

    #[test]
    fn every_interaction_is_owned_once_and_crossings_reach_their_second_particle() {
        let n = 1100;
        let pairs = row_pairs(n);
        // The pairs of the first 200 particles work ten times as hard.
        let layout = build_on_four_threads(n, &pairs, |i, _| if i < 200 { 10 } else { 1 });
        let table = &layout.table;
        assert_eq!(table.blocks(), 4, "a block a thread, 1100 particles of at least 256 a block on average");
        let block_of = |x: u32| (0..table.blocks()).find(|&b| table.particles(b).contains(&(x as usize))).unwrap();
        let mut owned = 0;
        for b in 0..table.blocks() {
            assert_eq!(table.bound(b) as usize, table.particles(b).end);
            for k in table.interactions(b) {
                assert_eq!(block_of(pairs[k].0), b);
                owned += 1;
            }
            for c in table.crossing_of(b) {
                let (i, j) = pairs[table.crossing[c] as usize];
                assert!(table.particles(b).contains(&(i as usize)) && j >= table.bound(b));
            }
        }
        assert_eq!(owned, pairs.len());
        assert_eq!(table.particles(table.blocks() - 1).end, n, "every particle in a block");
        let crossing = pairs.iter().filter(|&&(i, j)| block_of(i) != block_of(j)).count();
        assert_eq!(table.crossing.len(), crossing);
        assert_eq!(layout.out.len(), crossing);
        for x in 0..n {
            let incoming = &table.incoming[table.incoming_offsets[x] as usize..table.incoming_offsets[x + 1] as usize];
            let expected: Vec<u32> = (0..table.crossing.len() as u32)
                .filter(|&c| pairs[table.crossing[c as usize] as usize].1 == x as u32)
                .collect();
            assert_eq!(incoming, expected.as_slice(), "particle {x}");
        }
    }

    #[test]
    fn blocks_share_the_work_evenly() {
        let n = 2000;
        let pairs = row_pairs(n);
        let work = |i: u32, _: u32| if i < 300 { 20 } else { 1 };
        let layout = build_on_four_threads(n, &pairs, work);
        let table = &layout.table;
        assert_eq!(table.blocks(), 4);
        let block_work = |b: usize| -> u64 {
            let particles = table.particles(b);
            let ends = |x: u32| u64::from(particles.contains(&(x as usize)));
            let pairs_work: u64 = pairs.iter().map(|&(i, j)| (ends(i) + ends(j)) * u64::from(work(i, j))).sum();
            particles.len() as u64 * u64::from(Work::PARTICLE) + pairs_work
        };
        let total: u64 = (0..4).map(block_work).sum();
        // Blocks are cut between particles: each may miss its share by one particle's work
        // (its own and that of the six pairs it is an end of, at most).
        let most = u64::from(Work::PARTICLE) + 6 * 20;
        for b in 0..4 {
            assert!(block_work(b).abs_diff(total / 4) <= most, "block {b}: {} of {total}", block_work(b));
        }
        // By particle count alone, the first block would do three quarters of the work.
        assert!(table.particles(0).len() < 150 && table.particles(3).len() > 1000);
    }

    #[test]
    fn a_chunk_lists_its_interactions_less_the_crossing_ones() {
        let crossing = [3, 12, 15, 25];
        let mut listed = [0; 16];
        assert_eq!(list_inside(10..20, &crossing, &mut listed), [10, 11, 13, 14, 16, 17, 18, 19]);
        assert_eq!(list_inside(4..9, &crossing, &mut listed), [4, 5, 6, 7, 8]);
        assert_eq!(list_inside(25..26, &crossing, &mut listed), [] as [u32; 0]);
        assert_eq!(list_inside(0..4, &[], &mut listed), [0, 1, 2, 3]);
    }

    #[test]
    fn round_one_pieces_share_the_crossing_interactions_equally() {
        let n = 2000;
        let pairs = row_pairs(n);
        let layout = build_on_four_threads(n, &pairs, |i, _| if i < 300 { 20 } else { 1 });
        let table = &layout.table;
        assert_eq!(table.pieces(), 4);
        let crossing = table.crossing.len();
        assert_eq!(table.piece(0).start, 0);
        assert_eq!(table.piece(3).end, crossing, "every crossing interaction in a piece");
        for p in 0..4 {
            assert!(table.piece(p).len().abs_diff(crossing / 4) <= 1, "piece {p}: {:?} of {crossing}", table.piece(p));
            if p > 0 {
                assert_eq!(table.piece(p).start, table.piece(p - 1).end, "pieces follow one another");
                assert_eq!(table.piece_start(p), table.crossing[table.piece(p).start] as usize);
            }
        }
        // By block, the last would have none.
        assert!(table.crossing_of(3).is_empty() && !table.crossing_of(2).is_empty());
        let cut = table.piece_cut(1, 3);
        assert_eq!(cut.crossing, table.piece(3).start - table.piece(1).start);
        assert_eq!(cut.interactions, table.piece_start(3) - table.piece_start(1));
    }

    #[test]
    fn blocks_are_cut_anew_once_the_passes_waited_what_a_cut_costs() {
        let mut layout = build_on_four_threads(1100, &row_pairs(1100), |_, _| 1);
        let even = Tally { touching: 0, heaviest: 1000, total: 4000 };
        let over = Tally { touching: 0, heaviest: 1050, total: 4000 }; // a twentieth of a pass waited
        for pass in 0..1000 {
            assert!(!layout.is_uneven_after(&even), "pass {pass}: even blocks");
        }
        let passes_a_cut_costs = 20 / CUT_COST_DIVISOR;
        for pass in 1..passes_a_cut_costs {
            assert!(!layout.is_uneven_after(&over), "pass {pass}: has not waited a cut's cost yet");
        }
        assert!(layout.is_uneven_after(&over), "waited what a cut costs");

        // A cut that is uneven from its first pass on (a particle too heavy to share, say) is
        // the best one to be had: it is never cut anew for that.
        let mut layout = build_on_four_threads(1100, &row_pairs(1100), |_, _| 1);
        for pass in 0..1000 {
            assert!(!layout.is_uneven_after(&over), "pass {pass}: no cut does better");
        }
    }

    /// Passes that share a pool, each waiting awake on its halves, all finish: a waiting thread
    /// runs the others' blocks rather than holding them up.
    #[test]
    fn passes_sharing_a_pool_wait_for_their_halves_without_deadlock() {
        fn block(seed: usize, b: usize) -> usize {
            (0..20_000).fold(b + seed, |x, k| x.wrapping_mul(31).wrapping_add(k))
        }
        fn pass(seed: usize) -> usize {
            in_blocks(0..8, (), &|(), _, _| ((), ()), |b, ()| block(seed, b), usize::wrapping_add)
        }
        let passes = |seeds: std::ops::Range<usize>| seeds.map(pass).fold(0, usize::wrapping_add);
        let (sent, received) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
            let (a, b) = pool.install(|| rayon::join(|| passes(0..50), || passes(50..100)));
            sent.send(a.wrapping_add(b)).unwrap();
        });
        let expected = (0..100).flat_map(|seed| (0..8).map(move |b| block(seed, b))).fold(0, usize::wrapping_add);
        let sums = received.recv_timeout(std::time::Duration::from_secs(60)).expect("the passes finish");
        assert_eq!(sums, expected);
    }

    #[test]
    fn blocks_run_in_order_whatever_the_threads() {
        let blocks: Vec<usize> = (0..37).collect();
        fn split(work: &[usize], first: usize, middle: usize) -> (&[usize], &[usize]) {
            work.split_at(middle - first)
        }
        let run = |b: usize, work: &[usize]| {
            assert_eq!(work, [b], "block {b} gets its own share");
            vec![b]
        };
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let seen = pool.install(|| {
                in_blocks(0..37, blocks.as_slice(), &split, run, |mut a, b| {
                    a.extend(b);
                    a
                })
            });
            assert_eq!(seen, blocks);
        }
    }
}
