//! Pieces of a world, for a domain decomposition: the rows of some particles with the
//! interactions among them ([`Piece`]), a world made of such rows ([`World::with_piece`]), and
//! the hook a step gives the halo exchange between its drift and its forces ([`Halo`]).
//!
//! A piece world stores its particles in increasing order of id, so each particle sums its
//! interactions in the order of its partners' ids, as a whole world stored in id order does:
//! a particle whose partners are all in the piece (its owner's piece holds them, owned or as
//! ghosts) gets bitwise the force it gets in the whole world.

use super::{Bonds, Scratch, World, id_of, unbuilt_neighbor_list};
use crate::pairs::{PairList, PairSprings};
use crate::particles::Particles;
use grainbond_bond::{BondState, BondStore, StoreError};
use grainbond_contact::ContactHistory;
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::Motion;
use serde::{Deserialize, Serialize};

/// One particle's whole state, as a piece carries it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParticleRow {
    /// Its id.
    pub id: ParticleId,
    /// Centre (m).
    pub position: Vector,
    /// Velocity (m/s).
    pub velocity: Vector,
    /// Angular velocity (rad/s).
    pub spin: Vector,
    /// The velocity the last step predicted for the velocity-dependent forces (m/s).
    pub predicted_velocity: Vector,
    /// The spin the last step predicted (rad/s).
    pub predicted_spin: Vector,
    /// Interaction force of the last evaluation (N).
    pub force: Vector,
    /// Interaction torque of the last evaluation (N m).
    pub torque: Vector,
    /// Radius (m).
    pub radius: Real,
    /// Mass (kg).
    pub mass: Real,
    /// Inverse mass (1/kg).
    pub inv_mass: Real,
    /// Inverse moment of inertia.
    pub inv_inertia: Real,
    /// Material index.
    pub material: usize,
    /// Free, fixed or driven.
    pub motion: Motion,
    /// Its contact history against each wall, in the world's order of walls.
    pub wall_histories: Vec<ContactHistory>,
}

/// An intact bond, by the ids of its particles (the lower first).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BondRow {
    /// Its particles, `ids[0] < ids[1]`.
    pub ids: [ParticleId; 2],
    /// Its springs, reference overlap, thresholds and damage.
    pub state: BondState,
}

/// A candidate contact pair and its history, by the ids of its particles (the lower first).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairRow {
    /// Its particles, `ids[0] < ids[1]`.
    pub ids: [ParticleId; 2],
    /// Its springs (zero while it does not touch).
    pub history: ContactHistory,
}

/// Some particles of a world and interactions among them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Piece {
    /// The particles, in any order.
    pub particles: Vec<ParticleRow>,
    /// Intact bonds whose two particles the piece holds.
    pub bonds: Vec<BondRow>,
    /// Contact pairs whose two particles the piece holds.
    pub pairs: Vec<PairRow>,
}

/// Why rows could not make a world ([`World::with_piece`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PieceError {
    /// Two rows give the same particle.
    #[error("particle {0} is given twice")]
    DuplicateParticle(ParticleId),
    /// A bond or pair names a particle the piece does not hold, or is given twice.
    #[error("the {kind} ({a}, {b}) joins a particle the piece does not hold, or is given twice")]
    Interaction {
        /// "bond" or "contact pair".
        kind: &'static str,
        /// Its lower id.
        a: ParticleId,
        /// Its higher id.
        b: ParticleId,
    },
    /// A row's wall histories are not one a wall of the world.
    #[error("particle {id} carries {given} wall histories for {walls} walls")]
    WallHistories {
        /// The row's particle.
        id: ParticleId,
        /// Histories it carries.
        given: usize,
        /// Walls of the world.
        walls: usize,
    },
    /// The rows carry bonds but the world has none, or the store refused them.
    #[error("bonds: {0}")]
    Bonds(String),
}

impl From<StoreError> for PieceError {
    fn from(error: StoreError) -> Self {
        PieceError::Bonds(error.to_string())
    }
}

/// The motion state of a step in progress, by slot: what the halo exchange overwrites for the
/// ghosts ([`Halo::exchange`]).
pub struct MotionState<'a> {
    /// Centres (m).
    pub position: &'a mut [Vector],
    /// Velocities (m/s), half-step.
    pub velocity: &'a mut [Vector],
    /// Spins (rad/s), half-step.
    pub spin: &'a mut [Vector],
    /// The velocities predicted for the velocity-dependent forces (m/s).
    pub predicted_velocity: &'a mut [Vector],
    /// The spins predicted (rad/s).
    pub predicted_spin: &'a mut [Vector],
}

/// What a piece of a decomposed world does between a step's drift and its forces
/// ([`World::step_deferring_kick_with`]).
pub trait Halo {
    /// Brings every ghost's motion up to date with its owner's and returns the drift bound the
    /// neighbour list is to take: at least `drifted` (this piece's, m) and every ghost's move.
    fn exchange(&mut self, state: MotionState<'_>, drifted: Real) -> Real;
}

/// The halo of a whole world: nothing to exchange.
pub(super) struct Whole;

impl Halo for Whole {
    #[inline(always)]
    fn exchange(&mut self, _: MotionState<'_>, drifted: Real) -> Real {
        drifted
    }
}

impl World {
    /// The piece of the particles `keep` takes, with their intact bonds and contact pairs that
    /// `interaction` takes (called with the lower id first) among them. An interaction stored
    /// the other way round by slot (in a world re-sorted along the Morton curve) is turned
    /// round, as a re-sort turns it: its shear (tangential) and torsion springs change sign.
    pub fn piece(
        &self,
        keep: impl Fn(ParticleId) -> bool,
        interaction: impl Fn(ParticleId, ParticleId) -> bool,
    ) -> Piece {
        let p = &self.particles;
        let walls = self.walls.len();
        let kept: Vec<bool> = (0..p.len()).map(|s| keep(id_of(&self.ids, s))).collect();
        let particles = (0..p.len())
            .filter(|&s| kept[s])
            .map(|s| ParticleRow {
                id: id_of(&self.ids, s),
                position: p.position[s],
                velocity: p.velocity[s],
                spin: p.spin[s],
                predicted_velocity: self.predicted_velocity[s],
                predicted_spin: self.predicted_spin[s],
                force: p.force[s],
                torque: p.torque[s],
                radius: p.radius[s],
                mass: p.mass[s],
                inv_mass: p.inv_mass[s],
                inv_inertia: p.inv_inertia[s],
                material: p.material[s],
                motion: p.motion[s],
                wall_histories: self.wall_histories[s * walls..(s + 1) * walls].to_vec(),
            })
            .collect();
        // The ids of a kept interaction, the lower first, and whether that turns it round.
        let taken = |i: u32, j: u32| {
            let (i, j) = (i as usize, j as usize);
            let (a, b) = (id_of(&self.ids, i), id_of(&self.ids, j));
            let (ids, turned) = if a < b { ([a, b], false) } else { ([b, a], true) };
            (kept[i] && kept[j] && interaction(ids[0], ids[1])).then_some((ids, turned))
        };
        let bonds = self.bonds.as_ref().map_or_else(Vec::new, |bonds| {
            let store = &bonds.store;
            let row = |k: usize, (ids, turned): ([ParticleId; 2], bool)| {
                let state = store.state(k);
                let state = if turned { BondState { xi_s: -state.xi_s, xi_o: -state.xi_o, ..state } } else { state };
                BondRow { ids, state }
            };
            (0..store.len())
                .filter(|&k| !store.is_broken(k))
                .filter_map(|k| taken(store.i()[k], store.j()[k]).map(|t| row(k, t)))
                .collect()
        });
        let pair_row = |k: usize, (ids, turned): ([ParticleId; 2], bool)| {
            let h = self.pairs.springs.history(k);
            let history =
                if turned { ContactHistory { tangential: -h.tangential, torsion: -h.torsion, ..h } } else { h };
            PairRow { ids, history }
        };
        let pairs = self
            .pairs
            .pairs
            .iter()
            .enumerate()
            .filter_map(|(k, &[i, j])| taken(i, j).map(|t| pair_row(k, t)))
            .collect();
        Piece { particles, bonds, pairs }
    }

    /// A world like this one (materials, walls, groups, clock, bond law; none of its particles)
    /// that holds the rows of `piece`, stored in id order, its neighbour list built. Its
    /// broken-bond log starts empty; it never reorders its particles.
    pub fn with_piece(&self, piece: Piece) -> Result<World, PieceError> {
        let Piece { particles: mut rows, bonds: mut bond_rows, pairs: mut pair_rows } = piece;
        rows.sort_unstable_by_key(|r| r.id);
        if let Some(twice) = rows.windows(2).find(|w| w[0].id == w[1].id) {
            return Err(PieceError::DuplicateParticle(twice[0].id));
        }
        let walls = self.walls.len();
        if let Some(row) = rows.iter().find(|r| r.wall_histories.len() != walls) {
            return Err(PieceError::WallHistories { id: row.id, given: row.wall_histories.len(), walls });
        }
        let ids: Vec<ParticleId> = rows.iter().map(|r| r.id).collect();
        let slot = |id: ParticleId| ids.binary_search(&id).ok().map(|s| s as u32);
        let slots = |kind, [a, b]: [ParticleId; 2]| match (slot(a), slot(b)) {
            (Some(i), Some(j)) if a < b => Ok((i, j)),
            _ => Err(PieceError::Interaction { kind, a, b }),
        };
        bond_rows.sort_unstable_by_key(|b| b.ids);
        pair_rows.sort_unstable_by_key(|p| p.ids);
        let bonds = match (&self.bonds, bond_rows.is_empty()) {
            (None, true) => None,
            (None, false) => return Err(PieceError::Bonds("the world has no bonds".into())),
            (Some(bonds), _) => {
                if let Some(twice) = bond_rows.windows(2).find(|w| w[0].ids == w[1].ids) {
                    let [a, b] = twice[0].ids;
                    return Err(PieceError::Interaction { kind: "bond", a, b });
                }
                let mut listed = Vec::with_capacity(bond_rows.len());
                for row in &bond_rows {
                    let (i, j) = slots("bond", row.ids)?;
                    listed.push((i, j, row.state));
                }
                let store = BondStore::from_pairs(listed)?;
                Some(Bonds { store, material: bonds.material.clone(), reading: bonds.reading, broken: Vec::new() })
            }
        };
        let mut pairs = Vec::with_capacity(pair_rows.len());
        for row in &pair_rows {
            let (i, j) = slots("contact pair", row.ids)?;
            pairs.push([i, j]);
        }
        if let Some(w) = pairs.windows(2).find(|w| w[0] == w[1]) {
            let [a, b] = w[0].map(|s| ids[s as usize]);
            return Err(PieceError::Interaction { kind: "contact pair", a, b });
        }
        let with_moments =
            pair_rows.iter().any(|p| p.history.rolling != Vector::zeros() || p.history.torsion != Vector::zeros());
        let springs = PairSprings::from_histories(pair_rows.iter().map(|p| p.history), with_moments);
        let column = |field: fn(&ParticleRow) -> Vector| rows.iter().map(field).collect::<Vec<_>>();
        let scalar = |field: fn(&ParticleRow) -> Real| rows.iter().map(field).collect::<Vec<_>>();
        let particles = Particles {
            position: column(|r| r.position),
            velocity: column(|r| r.velocity),
            spin: column(|r| r.spin),
            force: column(|r| r.force),
            torque: column(|r| r.torque),
            radius: scalar(|r| r.radius),
            mass: scalar(|r| r.mass),
            inv_mass: scalar(|r| r.inv_mass),
            inv_inertia: scalar(|r| r.inv_inertia),
            material: rows.iter().map(|r| r.material).collect(),
            motion: rows.iter().map(|r| r.motion).collect(),
        };
        let dense = ids.iter().enumerate().all(|(s, id)| id.index() == s);
        let mut world = World {
            particles,
            walls: self.walls.clone(),
            gravity: self.gravity,
            dt: self.dt,
            time: self.time,
            step: self.step,
            contact: self.contact.clone(),
            material_count: self.material_count,
            neighbors: unbuilt_neighbor_list(),
            pairs: PairList { pairs, springs },
            wall_histories: rows.iter().flat_map(|r| r.wall_histories.iter().copied()).collect(),
            predicted_velocity: column(|r| r.predicted_velocity),
            predicted_spin: column(|r| r.predicted_spin),
            skin: self.skin,
            reorder: false,
            scratch: Scratch::default(),
            contact_count: 0,
            bonds,
            groups: self.groups.clone(),
            domain: self.domain.clone(),
            lost: self.lost.clone(),
            ids: if dense { Vec::new() } else { ids },
            index: Default::default(),
            damping: self.damping,
            kick_pending: self.kick_pending,
            holding_bonds: false,
            tangent_pattern: None,
            ghosts: Vec::new(),
            mass_scale: self.mass_scale,
        };
        world.restore();
        Ok(world)
    }

    /// Marks the particles another process owns (`ghosts`, by slot) and leaves their contact
    /// pairs among themselves out of the pair list; an empty mask marks none.
    pub fn set_ghosts(&mut self, ghosts: Vec<bool>) {
        self.ghosts = ghosts;
        self.refresh_pairs();
    }

    /// The candidate contact pairs `[i, j]` by slot (`i < j`, sorted; intact bonds left out):
    /// with the bonds, what a step's work is counted by.
    pub fn contact_pairs(&self) -> &[[u32; 2]] {
        &self.pairs.pairs
    }

    /// The Verlet skin of the neighbour list (m): how far the particles may move, all told,
    /// before it is rebuilt is half of it.
    pub fn skin(&self) -> Real {
        self.skin
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_scene::Scene;

    /// A bonded chain of five beads along x, shaken so its springs hold shear and torsion.
    fn strained_chain() -> World {
        let scene = Scene::from_ron(
            r#"Scene(
    name: "chain",
    materials: { "glass": (density: 2600.0,
        contact: (stiffness: Scaled, k_n: 5.1e7, k_t: 5.1e7, mu_s: 0.3, mu_d: 0.3),
        bond: Some((k_n: 5.1e7, k_s: 5.1e7, k_r: 5.1e6, k_o: 5.1e6, criterion: Paraboloid,
            thresholds: FromStrength(strength: 10.0, d_mean: 0.004)))) },
    particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: (5, 1, 1), radius: 0.002, material: "glass"))],
    time_step: Fixed(1e-7),
    stages: [Run((duration: 1e-6))],
)"#,
            "chain.ron",
        )
        .unwrap();
        let mut world = World::from_scene(&scene).unwrap();
        let bond = scene.materials["glass"].bond.clone().unwrap();
        world.activate_bonds(&bond, Default::default(), 1e-9).unwrap();
        for (k, (v, w)) in world.particles.velocity.iter_mut().zip(&mut world.particles.spin).enumerate() {
            (*v, *w) = (Vector::new(0.0, 0.01 * k as Real, 0.0), Vector::new(3.0 * k as Real, 0.0, 1.0));
        }
        for _ in 0..50 {
            world.step();
        }
        world
    }

    #[test]
    fn a_piece_of_a_world_stored_out_of_id_order_reads_as_one_stored_in_order() {
        let world = strained_chain();
        let mut reversed = world.clone();
        reversed.reorder(&[4, 3, 2, 1, 0]);
        assert_eq!(reversed.id(grainbond_geom::Slot(0)), ParticleId(4));
        // Rows come in slot order: compared by id.
        let by_id = |mut piece: Piece| {
            piece.particles.sort_by_key(|r| r.id);
            piece.bonds.sort_by_key(|b| b.ids);
            piece.pairs.sort_by_key(|p| p.ids);
            piece
        };
        let (straight, turned) = (world.piece(|_| true, |_, _| true), by_id(reversed.piece(|_| true, |_, _| true)));
        assert!(straight.bonds.iter().any(|b| b.state.xi_s != Vector::zeros()), "the springs hold shear");
        assert_eq!(turned, straight);
        let rebuilt = world.with_piece(turned).unwrap();
        assert_eq!(rebuilt.piece(|_| true, |_, _| true), straight, "rows to a world and back");
    }
}
