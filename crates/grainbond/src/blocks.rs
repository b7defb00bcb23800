//! Force sums by particle block: each interaction's forces go to its two particles as it is
//! evaluated, with no slot to write and gather back but for the few that cross blocks, and
//! each particle's sum is bitwise that of a gather of every slot in index order.
//!
//! Particles are cut into blocks of consecutive indices. An interaction `(i, j)` (`i < j`, the
//! list sorted) belongs to the block of `i`; it *crosses* when `j` lies in a later block. A
//! pass runs in two rounds, every block on a thread of its own:
//! 1. each block evaluates its crossing interactions into their slots;
//! 2. each block starts every particle's sum with the slots of the crossing interactions whose
//!    second particle it is (first particles of earlier blocks: sorted before all the
//!    block's own interactions), then evaluates its other interactions in order, adding each
//!    to both particles, and the slot of each crossing one to its first particle.
//!
//! So every particle adds its interactions in index order, as a gather does, however the
//! particles are cut: the cut only decides who computes what, so it may follow the thread
//! count (one block on one thread: nothing crosses). A gather adds the
//! zero slots of pairs apart too; skipping them changes no bit, since a sum that starts at
//! `+0` is never `-0`, and adding a zero to anything else leaves it as it is.

use crate::world::resize_to_fit;
use grainbond_geom::PairForces;
use grainbond_geom::isa::widest;
use grainbond_geom::math::Vector;
use std::ops::Range;

/// Particle blocks a pass cuts the particles into for each of rayon's threads, where it has
/// more than one (fewer where a block would be smaller than [`MIN_BLOCK`]): enough to even
/// out the threads' shares, few enough that most pairs stay inside a block.
const BLOCKS_A_THREAD: usize = 2;

/// The fewest particles a block holds.
const MIN_BLOCK: usize = 256;

/// How one kind of interaction (bonds or contact pairs) falls into particle blocks, and the
/// slots of its crossing interactions.
#[derive(Clone, Debug, Default)]
pub(crate) struct Layout {
    /// The block tables.
    pub table: BlockTable,
    /// The forces of every crossing interaction, by its position in [`BlockTable::crossing`].
    pub out: Vec<PairForces>,
}

/// Which interactions each particle block owns, which of them cross, and which crossing ones
/// each particle receives.
#[derive(Clone, Debug, Default)]
pub(crate) struct BlockTable {
    /// Particles in all.
    particles: usize,
    /// Particles a block (the last one may hold fewer).
    size: usize,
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
    /// Fill position of each particle while building (kept to build without allocating).
    cursor: Vec<u32>,
}

impl Layout {
    /// Lays out the interactions `pairs` (`(i, j)`, `i < j`, sorted) of `n` particles for the
    /// threads of the current rayon pool.
    pub fn build(&mut self, n: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) {
        self.table.build(n, pairs);
        resize_to_fit(&mut self.out, self.table.crossing.len(), PairForces::default());
    }
}

impl BlockTable {
    fn build(&mut self, n: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) {
        self.particles = n;
        let threads = rayon::current_num_threads();
        let wanted = if threads > 1 { BLOCKS_A_THREAD * threads } else { 1 };
        self.size = n.div_ceil(wanted).max(MIN_BLOCK);
        let blocks = self.blocks();
        self.starts.clear();
        self.crossing.clear();
        self.crossing_starts.clear();
        self.incoming_offsets.clear();
        self.incoming_offsets.resize(n + 1, 0);
        let mut count = 0;
        for (k, (i, j)) in pairs.clone().enumerate() {
            let block = i as usize / self.size;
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

    /// How many blocks there are (at least one).
    pub fn blocks(&self) -> usize {
        self.particles.div_ceil(self.size.max(1)).max(1)
    }

    /// The particles of block `b`.
    pub fn particles(&self, b: usize) -> Range<usize> {
        (b * self.size).min(self.particles)..self.bound(b) as usize
    }

    /// The first particle past block `b`: its interactions with a second particle from there on
    /// cross.
    pub fn bound(&self, b: usize) -> u32 {
        ((b + 1) * self.size).min(self.particles) as u32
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

    /// Where the work of blocks `first..` is cut before block `middle`, relative to its start.
    pub fn cut(&self, first: usize, middle: usize) -> Cut {
        Cut {
            interactions: self.start(middle) - self.start(first),
            crossing: self.crossing_of(middle).start - self.crossing_of(first).start,
            particles: self.particles(middle).start - self.particles(first).start,
        }
    }

    /// Starts the sums `force`, `torque` of block `b`'s particles (the slices hold just them)
    /// with the shares of the crossing interactions they are the second particle of.
    pub fn add_incoming(&self, b: usize, out: &[PairForces], force: &mut [Vector], torque: &mut [Vector]) {
        let particles = self.particles(b);
        if self.incoming_offsets[particles.start] == self.incoming_offsets[particles.end] {
            return; // nothing crosses into this block (always so for the first, or a lone one)
        }
        let first = particles.start;
        for (x, (f, t)) in force.iter_mut().zip(torque.iter_mut()).enumerate() {
            let (start, end) = (self.incoming_offsets[first + x], self.incoming_offsets[first + x + 1]);
            for &c in &self.incoming[start as usize..end as usize] {
                add_second_share(f, t, &out[c as usize]);
            }
        }
    }
}

/// Where [`BlockTable::cut`] cuts the work of a run of blocks: its interactions, its crossing
/// slots and its particles, each counted from the run's start.
pub(crate) struct Cut {
    pub interactions: usize,
    pub crossing: usize,
    pub particles: usize,
}

/// Lists into `listed` the interactions of `chunk` (at most `listed.len()`) whose second
/// particle, `second(k)`, lies below `bound`: those inside the block, which round 2 evaluates
/// (the crossing ones were, in round 1).
#[inline(always)]
pub(crate) fn list_inside(
    chunk: Range<usize>,
    bound: u32,
    second: impl Fn(usize) -> u32,
    listed: &mut [u32],
) -> &[u32] {
    let mut inside = 0;
    for k in chunk {
        listed[inside] = k as u32;
        inside += usize::from(second(k) < bound);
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

/// Runs `run` on every block of `blocks` with its share of `work`, which `split(work, first,
/// middle)` cuts before block `middle` (the work of blocks `first..`), halving across rayon's
/// threads; the results are combined in block order. Each block runs through [`widest`]: pass
/// `run` marked `#[inline(always)]` so that its body is compiled for AVX2 with it.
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
    let (a, b) = rayon::join(
        || halving(blocks.start..middle, first, split, run, combine),
        || halving(middle..blocks.end, second, split, run, combine),
    );
    combine(a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_interaction_is_owned_once_and_crossings_reach_their_second_particle() {
        let n = 1000;
        let pairs: Vec<(u32, u32)> = (0..n as u32)
            .flat_map(|i| [1, 7, 300].into_iter().map(move |d| (i, i + d)))
            .filter(|&(_, j)| j < n as u32)
            .collect();
        let mut layout = Layout::default();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        pool.install(|| layout.build(n, pairs.iter().copied()));
        let table = &layout.table;
        assert_eq!(table.blocks(), 4, "1000 particles in blocks of 256");
        let mut owned = 0;
        for b in 0..table.blocks() {
            for k in table.interactions(b) {
                assert!(table.particles(b).contains(&(pairs[k].0 as usize)));
                owned += 1;
            }
            for c in table.crossing_of(b) {
                let (i, j) = pairs[table.crossing[c] as usize];
                assert!(table.particles(b).contains(&(i as usize)) && j >= table.bound(b));
            }
        }
        assert_eq!(owned, pairs.len());
        let crossing = pairs.iter().filter(|(i, j)| i / 256 != j / 256).count();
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
