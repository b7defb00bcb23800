//! A world decomposed into pieces, one a rank: each rank steps the particles it owns with
//! ghost copies of the others within reach, exchanged after every drift; the pieces are cut
//! again (the particles migrating with their bonds and contact histories) before the moves
//! since the last cut could outrun the ghost layers.
//!
//! A piece stores its particles in id order and holds every partner of every particle it
//! owns, so each owned particle sums bitwise the forces it sums in the whole world stored in
//! id order. An interaction with an owned end is evaluated by every piece that owns one of
//! its ends, from the same bits: a bond across a cut breaks on both sides at the same step,
//! and is logged by the owner of its lower id alone.

use crate::boxes::Boxes;
use crate::rcb::{self, Cuts, Solo};
use crate::transport::{Transport, agree, f64_at};
use grainbond::{Halo, MotionState, Piece, PieceError, World};
use grainbond_bond::BrokenBond;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{Motion, ParticleId};

/// The modelled work of a particle, of each bond end and of each candidate contact pair end at
/// it, in the units of the driver's block cut (a sixteenth of a contact pair apart).
const WORK_PARTICLE: u64 = 2;
const WORK_BOND: u64 = 48;
const WORK_PAIR: u64 = 8;

/// The pieces are cut again once the moves since the last cut, plus this many times the last
/// step's, reach half the skin: the ghost layers cover every interaction until they reach it.
const LOOKAHEAD_STEPS: Real = 4.0;

/// The values of a particle's motion a ghost receives each step (position, velocity, spin and
/// their predictions: five vectors).
const GHOST_VALUES: usize = 15;

/// Why a world could not be decomposed or stepped in pieces.
#[derive(Debug, thiserror::Error)]
pub enum DomainError {
    /// The world has walls, whose forces are not summed across pieces yet.
    #[error("the world has {0} walls: a decomposed world has none yet (run it in one process)")]
    Walls(usize),
    /// A bond would join a particle to one its new piece does not hold.
    #[error(
        "the bond ({a}, {b}) is longer than the ghost layer of rank {rank} ({width:.4e} m) reaches: it cannot be evaluated there"
    )]
    BondOutOfReach {
        /// Its lower id.
        a: ParticleId,
        /// Its higher id.
        b: ParticleId,
        /// The rank that owns one of its ends.
        rank: usize,
        /// The ghost layer's width (m).
        width: Real,
    },
    /// One step moved the particles so far that the ghost layers may have missed a contact.
    #[error(
        "the particles moved up to {moved:.4e} m since the pieces were cut, beyond half the skin ({half:.4e} m): the ghost layers may miss a contact (a time step too long for the speeds?)"
    )]
    HaloOutrun {
        /// The moves since the cut, at most (m).
        moved: Real,
        /// Half the skin (m).
        half: Real,
    },
    /// Rows could not make a piece.
    #[error("a piece could not be built: {0}")]
    Piece(#[from] PieceError),
    /// A message between ranks could not be read.
    #[error("a message from rank {rank} could not be read: {reason}")]
    Message {
        /// The sender.
        rank: usize,
        /// What went wrong.
        reason: String,
    },
    /// Another rank failed (its own error says why).
    #[error("rank {0} failed; its error says why")]
    OtherRank(usize),
}

/// The per-step ghost exchange of a piece: which owned slots go to each rank, which ghost
/// slots come from each, and the moves since the pieces were cut.
struct GhostExchange<'t, T> {
    transport: &'t T,
    sends: Vec<Vec<u32>>,
    receives: Vec<Vec<u32>>,
    /// The drift bounds of the steps since the last cut, summed (m): every particle moved less.
    moved: Real,
    /// The last step's drift bound (m).
    last: Real,
    /// Wall time spent in exchanges, waiting for the other ranks included (s).
    seconds: f64,
}

impl<T: Transport> Halo for GhostExchange<'_, T> {
    fn exchange(&mut self, state: MotionState<'_>, drifted: Real) -> Real {
        let started = std::time::Instant::now();
        let mut bound = [drifted];
        self.transport.max(&mut bound);
        let MotionState { position, velocity, spin, predicted_velocity, predicted_spin } = state;
        let outgoing = self
            .sends
            .iter()
            .map(|slots| {
                let mut bytes = Vec::with_capacity(slots.len() * GHOST_VALUES * 8);
                for &s in slots {
                    let s = s as usize;
                    for v in [&position[s], &velocity[s], &spin[s], &predicted_velocity[s], &predicted_spin[s]] {
                        v.iter().for_each(|c| bytes.extend(c.to_le_bytes()));
                    }
                }
                bytes
            })
            .collect();
        let incoming = self.transport.all_to_all(outgoing);
        for (slots, bytes) in self.receives.iter().zip(&incoming) {
            assert_eq!(bytes.len(), slots.len() * GHOST_VALUES * 8, "a ghost message of the length listed at the cut");
            for (k, &s) in slots.iter().enumerate() {
                let vector = |v: usize| {
                    let at = |c: usize| f64_at(bytes, GHOST_VALUES * k + 3 * v + c);
                    Vector::new(at(0), at(1), at(2))
                };
                let s = s as usize;
                (position[s], velocity[s], spin[s]) = (vector(0), vector(1), vector(2));
                (predicted_velocity[s], predicted_spin[s]) = (vector(3), vector(4));
            }
        }
        self.moved += bound[0];
        self.last = bound[0];
        self.seconds += started.elapsed().as_secs_f64();
        bound[0]
    }
}

/// The messages of every rank, read.
fn read_all<M: serde::de::DeserializeOwned>(incoming: &[Vec<u8>]) -> Result<Vec<M>, DomainError> {
    incoming
        .iter()
        .enumerate()
        .map(|(rank, bytes)| {
            bincode::deserialize(bytes).map_err(|e| DomainError::Message { rank, reason: e.to_string() })
        })
        .collect()
}

/// The pieces as one.
fn merge(pieces: Vec<Piece>) -> Piece {
    let mut merged = Piece::default();
    for piece in pieces {
        merged.particles.extend(piece.particles);
        merged.bonds.extend(piece.bonds);
        merged.pairs.extend(piece.pairs);
    }
    merged
}

/// Where a piece's particles are to go: every particle's new owner (by slot), the new regions'
/// boxes and the ghost layer's width.
struct Routing<'a> {
    owner: &'a [usize],
    positions: &'a [Vector],
    boxes: &'a Boxes,
    width: Real,
}

impl Routing<'_> {
    /// Whether rank `r` is to hold slot `s`, as its owner or as a ghost.
    fn holds(&self, r: usize, s: usize) -> bool {
        self.owner[s] == r || self.boxes.near(r, &self.positions[s], self.width)
    }

    /// The pieces for ranks `destinations` of the particles of `world` this rank answers for
    /// (`answers(slot)`) and the interactions whose lower end it answers for: each particle to
    /// every rank that is to hold it, each interaction to the owners of its ends (where a bond
    /// cannot go, the error names it; a contact pair that cannot is apart, and dropped).
    fn route(
        &self,
        world: &World,
        answers: &dyn Fn(usize) -> bool,
        destinations: std::ops::Range<usize>,
    ) -> Result<Vec<Piece>, DomainError> {
        let slot = |id: ParticleId| world.slot(id).map_or(usize::MAX, |s| s.index());
        let all = world.piece(|_| true, |a, _| answers(slot(a)));
        let first = destinations.start;
        let mut pieces = vec![Piece::default(); destinations.len()];
        for (s, row) in all.particles.into_iter().enumerate() {
            if answers(s) {
                for r in destinations.clone().filter(|&r| self.holds(r, s)) {
                    pieces[r - first].particles.push(row.clone());
                }
            }
        }
        let owners = |[a, b]: [usize; 2]| {
            let (oa, ob) = (self.owner[a], self.owner[b]);
            [Some(oa), (ob != oa).then_some(ob)].into_iter().flatten().filter(|r| destinations.contains(r))
        };
        for bond in all.bonds {
            let ends = bond.ids.map(slot);
            for r in owners(ends) {
                if !(self.holds(r, ends[0]) && self.holds(r, ends[1])) {
                    let [a, b] = bond.ids;
                    return Err(DomainError::BondOutOfReach { a, b, rank: r, width: self.width });
                }
                pieces[r - first].bonds.push(bond.clone());
            }
        }
        for pair in all.pairs {
            let ends = pair.ids.map(slot);
            for r in owners(ends).filter(|&r| self.holds(r, ends[0]) && self.holds(r, ends[1])) {
                pieces[r - first].pairs.push(pair.clone());
            }
        }
        Ok(pieces)
    }
}

/// The modelled work of every slot of `world` (its particle, its bond and contact pair ends).
fn work(world: &World) -> Vec<u64> {
    let mut work = vec![WORK_PARTICLE; world.particles.len()];
    if let Some(bonds) = &world.bonds {
        let store = &bonds.store;
        for k in (0..store.len()).filter(|&k| !store.is_broken(k)) {
            work[store.i()[k] as usize] += WORK_BOND;
            work[store.j()[k] as usize] += WORK_BOND;
        }
    }
    for &[i, j] in world.contact_pairs() {
        work[i as usize] += WORK_PAIR;
        work[j as usize] += WORK_PAIR;
    }
    work
}

/// The ghost layer's width for the slots `answers` takes: the longest reach of a contact
/// (twice the largest radius) or of an intact bond at one of them, plus the skin (how far two
/// particles may approach before the pieces are cut again).
fn ghost_width(world: &World, answers: &dyn Fn(usize) -> bool) -> Real {
    let p = &world.particles;
    let mut reach = (0..p.len()).filter(|&s| answers(s)).map(|s| 2.0 * p.radius[s]).fold(0.0, Real::max);
    if let Some(bonds) = &world.bonds {
        let store = &bonds.store;
        for k in (0..store.len()).filter(|&k| !store.is_broken(k) && answers(store.i()[k] as usize)) {
            let (i, j) = store.pair(k);
            reach = reach.max((p.position[i as usize] - p.position[j as usize]).norm());
        }
    }
    reach + world.skin()
}

/// When the pieces are cut again for balance: every `interval` steps the ranks compare the
/// work they own (modelled, [`Decomposed::imbalance`]); where the heaviest's excess over the
/// mean has grown by more than `margin` since the last cut, they are cut again. Moves cut them
/// again too (the ghost layers), each cut by the work of its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Balance {
    /// Steps between two comparisons.
    pub interval: u64,
    /// The growth of the heaviest rank's excess work over the mean that calls for a cut, as a
    /// fraction of the mean.
    pub margin: f64,
}

impl Default for Balance {
    /// A comparison every 100 steps; a cut where the excess grew by a tenth of the mean.
    fn default() -> Self {
        Balance { interval: 100, margin: 0.1 }
    }
}

/// A world in pieces, one a rank of a [`Transport`]; see the module documentation.
pub struct Decomposed<'t, T> {
    world: World,
    exchange: GhostExchange<'t, T>,
    owned: Vec<bool>,
    width: Real,
    /// The breaks of bonds whose lower id this rank owned when they broke, in order.
    broken: Vec<BrokenBond>,
    cut_count: u64,
    balance: Balance,
    steps_since_comparison: u64,
    /// The heaviest rank's excess work over the mean right after the last cut (a fraction).
    imbalance_after_cut: f64,
}

impl<'t, T: Transport> Decomposed<'t, T> {
    /// Cuts `whole`, which every rank holds the same, into pieces by work, and keeps this
    /// rank's; they are cut again for balance as [`Balance::default`] says.
    pub fn new(transport: &'t T, whole: World) -> Result<Self, DomainError> {
        if !whole.walls.is_empty() {
            return Err(DomainError::Walls(whole.walls.len()));
        }
        let (size, me) = (transport.size(), transport.rank());
        let positions = &whole.particles.position;
        let cuts = rcb::bisect(&Solo, size, positions, &work(&whole));
        let owner: Vec<usize> = positions.iter().map(|x| cuts.owner(x)).collect();
        let boxes = Boxes::of(size, positions, &owner);
        let width = ghost_width(&whole, &|_| true);
        let routing = Routing { owner: &owner, positions, boxes: &boxes, width };
        let piece = routing.route(&whole, &|_| true, me..me + 1).map(|mut p| p.remove(0));
        let world = piece.and_then(|piece| Ok(whole.with_piece(piece)?));
        let world = agree(transport, world, DomainError::OtherRank)?;
        // The breaks before the cut, logged once: by rank 0.
        let earlier = match (&whole.bonds, me) {
            (Some(bonds), 0) => bonds.broken.clone(),
            _ => Vec::new(),
        };
        let exchange =
            GhostExchange { transport, sends: Vec::new(), receives: Vec::new(), moved: 0.0, last: 0.0, seconds: 0.0 };
        let mut pieces = Self {
            world,
            exchange,
            owned: Vec::new(),
            width,
            broken: earlier,
            cut_count: 0,
            balance: Balance::default(),
            steps_since_comparison: 0,
            imbalance_after_cut: 0.0,
        };
        pieces.install(&cuts, &boxes, width);
        Ok(pieces)
    }

    /// These pieces, cut again for balance as `balance` says.
    pub fn with_balance(mut self, balance: Balance) -> Self {
        self.balance = balance;
        self
    }

    /// Takes the piece world holds after a cut: marks what it owns, holds its ghosts still
    /// between exchanges, makes its exchange lists and notes the balance.
    fn install(&mut self, cuts: &Cuts, boxes: &Boxes, width: Real) {
        let transport = self.exchange.transport;
        let (size, me) = (transport.size(), transport.rank());
        let positions = &self.world.particles.position;
        let owner: Vec<usize> = positions.iter().map(|x| cuts.owner(x)).collect();
        let (mut sends, mut receives) = (vec![Vec::new(); size], vec![Vec::new(); size]);
        for (s, x) in positions.iter().enumerate() {
            if owner[s] == me {
                for r in (0..size).filter(|&r| r != me && boxes.near(r, x, width)) {
                    sends[r].push(s as u32);
                }
            } else {
                receives[owner[s]].push(s as u32);
            }
        }
        self.owned = owner.iter().map(|&o| o == me).collect();
        // A ghost's kicks would be from part of its forces: held still, it takes its owner's
        // motion at each exchange, and its own speed stays out of the drift bound.
        for s in (0..self.owned.len()).filter(|&s| !self.owned[s]) {
            self.world.particles.motion.set(s, Motion::Fixed);
        }
        self.world.set_ghosts(self.owned.iter().map(|&o| !o).collect());
        (self.exchange.sends, self.exchange.receives, self.exchange.moved) = (sends, receives, 0.0);
        self.width = width;
        self.cut_count += 1;
        self.steps_since_comparison = 0;
        self.imbalance_after_cut = self.imbalance();
    }

    /// The heaviest rank's excess of modelled work over the mean, as a fraction of the mean
    /// (exact integer sums: the same on every rank); every rank must call it.
    pub fn imbalance(&self) -> f64 {
        let transport = self.exchange.transport;
        let mut works = vec![0u64; transport.size()];
        works[transport.rank()] = self.work().0;
        transport.sum(&mut works);
        let total: u64 = works.iter().sum();
        let heaviest = works.iter().copied().max().unwrap_or(0);
        match total {
            0 => 0.0,
            _ => heaviest as f64 * works.len() as f64 / total as f64 - 1.0,
        }
    }

    /// This rank's modelled work: of the particles it owns, and of its ghosts (the ghosts'
    /// share of the crossing bonds and of their pairs with owned particles, and their own
    /// integration: what a piece computes beyond its owned particles' share of a whole world).
    pub fn work(&self) -> (u64, u64) {
        let all = work(&self.world);
        let (mut owned, mut ghosts) = (0, 0);
        for (s, w) in all.into_iter().enumerate() {
            if self.owned[s] { owned += w } else { ghosts += w }
        }
        (owned, ghosts)
    }

    /// Cuts the pieces again by the work they hold now and moves every particle, with its
    /// bonds and contact histories, to the ranks that are to hold it.
    pub fn redecompose(&mut self) -> Result<(), DomainError> {
        let transport = self.exchange.transport;
        let size = transport.size();
        let world = &self.world;
        let owned = &self.owned;
        let mine: Vec<usize> = (0..owned.len()).filter(|&s| owned[s]).collect();
        let all_work = work(world);
        let positions = &world.particles.position;
        let my_positions: Vec<Vector> = mine.iter().map(|&s| positions[s]).collect();
        let my_work: Vec<u64> = mine.iter().map(|&s| all_work[s]).collect();
        let cuts = rcb::bisect(transport, size, &my_positions, &my_work);
        let owner: Vec<usize> = positions.iter().map(|x| cuts.owner(x)).collect();
        let my_owners: Vec<usize> = mine.iter().map(|&s| owner[s]).collect();
        let boxes = Boxes::of(size, &my_positions, &my_owners).reduced(transport);
        let mut width = [ghost_width(world, &|s| owned[s])];
        transport.max(&mut width);
        let routing = Routing { owner: &owner, positions, boxes: &boxes, width: width[0] };
        let pieces = agree(transport, routing.route(world, &|s| owned[s], 0..size), DomainError::OtherRank)?;
        let outgoing = pieces.iter().map(|p| bincode::serialize(p).unwrap_or_default()).collect();
        let incoming = transport.all_to_all(outgoing);
        let world = read_all::<Piece>(&incoming).and_then(|pieces| Ok(self.world.with_piece(merge(pieces))?));
        self.world = agree(transport, world, DomainError::OtherRank)?;
        self.install(&cuts, &boxes, width[0]);
        Ok(())
    }

    /// Advances the world by one velocity Verlet step but for its closing half kick, which the
    /// next step fuses into its own or [`Decomposed::gather`] gives (as
    /// [`World::step_deferring_kick`]); cuts the pieces again first where the moves could
    /// otherwise outrun the ghost layers.
    pub fn step(&mut self) -> Result<(), DomainError> {
        // One piece holds the whole world: it has no ghosts to outrun.
        let half = if self.exchange.transport.size() > 1 { 0.5 * self.world.skin() } else { Real::INFINITY };
        let outrun = self.exchange.moved + LOOKAHEAD_STEPS * self.exchange.last >= half;
        if outrun || (half.is_finite() && self.is_unbalanced()) {
            self.redecompose()?;
        }
        self.world.step_deferring_kick_with(&mut self.exchange);
        if self.exchange.moved > half {
            return Err(DomainError::HaloOutrun { moved: self.exchange.moved, half });
        }
        if let Some(bonds) = &mut self.world.bonds
            && !bonds.broken.is_empty()
        {
            let world_slot = |id: ParticleId, w: &World| w.slot(id).map(|s| s.index());
            let logged = std::mem::take(&mut bonds.broken);
            let owned = &self.owned;
            let world = &self.world;
            self.broken.extend(logged.into_iter().filter(|b| world_slot(b.i, world).is_some_and(|s| owned[s])));
        }
        Ok(())
    }

    /// Whether the comparison due at this step finds the work unbalanced ([`Balance`]).
    fn is_unbalanced(&mut self) -> bool {
        self.steps_since_comparison += 1;
        if self.steps_since_comparison < self.balance.interval {
            return false;
        }
        self.steps_since_comparison = 0;
        self.imbalance() > self.imbalance_after_cut + self.balance.margin
    }

    /// The whole world on rank 0 (stored in id order, its broken-bond log complete), `None` on
    /// the others, the last step's closing half kick given; every rank must call it.
    pub fn gather(&mut self) -> Result<Option<World>, DomainError> {
        self.world.finish_kick();
        let transport = self.exchange.transport;
        let owned = &self.owned;
        let slot = |id: ParticleId| self.world.slot(id).map_or(usize::MAX, |s| s.index());
        let mut piece = self.world.piece(|_| true, |a, _| owned[slot(a)]);
        piece.particles.retain(|row| owned[slot(row.id)]);
        let message = bincode::serialize(&(piece, &self.broken)).unwrap_or_default();
        let mut outgoing = vec![Vec::new(); transport.size()];
        outgoing[0] = message;
        let incoming = transport.all_to_all(outgoing);
        if transport.rank() != 0 {
            return agree(transport, Ok(None), DomainError::OtherRank);
        }
        let whole = read_all::<(Piece, Vec<BrokenBond>)>(&incoming).and_then(|messages| {
            let (pieces, logs): (Vec<Piece>, Vec<Vec<BrokenBond>>) = messages.into_iter().unzip();
            let mut whole = self.world.with_piece(merge(pieces))?;
            let mut broken: Vec<BrokenBond> = logs.concat();
            broken.sort_by_key(|b| (b.step, b.i, b.j));
            if let Some(bonds) = &mut whole.bonds {
                bonds.broken = broken;
            }
            Ok(Some(whole))
        });
        agree(transport, whole, DomainError::OtherRank)
    }

    /// This rank's piece: the particles it owns and their ghosts.
    pub fn piece(&self) -> &World {
        &self.world
    }

    /// How many particles this rank owns.
    pub fn owned_count(&self) -> usize {
        self.owned.iter().filter(|&&o| o).count()
    }

    /// How many ghosts this rank holds.
    pub fn ghost_count(&self) -> usize {
        self.owned.len() - self.owned_count()
    }

    /// The ghost layer's width at the last cut (m).
    pub fn ghost_width(&self) -> Real {
        self.width
    }

    /// The wall time this rank spent in ghost exchanges, waiting for the others included (s).
    pub fn exchange_seconds(&self) -> f64 {
        self.exchange.seconds
    }

    /// How many times the pieces were cut, the first included.
    pub fn cut_count(&self) -> u64 {
        self.cut_count
    }
}
