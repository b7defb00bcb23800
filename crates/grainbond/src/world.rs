//! The World: particle state, walls, the pair list with contact histories, and the clock.
//!
//! This file keeps the struct, the step and the glue between the parts, which live in the
//! modules below: building ([`World::build`]), the stability bound, the Morton re-sort,
//! groups and selections, bonds, the three force passes (bonds, walls, contacts), the energy
//! balance, and the check of a world read from a checkpoint.

mod bond_pass;
mod bonded_parts;
mod bonds;
mod build;
mod check;
mod contact_pass;
mod energy;
mod groups;
mod ids;
mod mass_scale;
mod piece;
mod quasi_static;
mod resort;
mod stability;
mod stability_exact;
mod stress;
mod wall_motion;
mod walls;

pub use bonds::Bonds;
pub use groups::Group;
pub use piece::{BondRow, Halo, MotionState, PairRow, ParticleRow, Piece, PieceError};
pub use quasi_static::{BondYield, QuasiStaticError, QuasiStaticSettings, QuasiStaticSolve};
pub use stability::StabilityEstimate;
pub use stability_exact::{EXACT_MAX_DOF, ExactStability};
pub use stress::voigt;
pub use walls::{WallDrive, WorldWall};

use crate::blocks::{Layout, Work};
use crate::pairs::{PairList, unbonded};
use crate::particles::Particles;
use grainbond_contact::{ContactHistory, PreparedMaterial};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{PairForces, ParticleId, spheres_touch};
use grainbond_integrate::{Damping, Motion, TangentPattern, damp, kick, kick_drift_predict};
use grainbond_neighbor::VerletList;
use grainbond_scene::Region;
use ids::{IdIndex, id_of};
use serde::{Deserialize, Serialize};

/// One particle's state, looked up by id ([`World::particle`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleState {
    /// Centre (m).
    pub position: Vector,
    /// Velocity (m/s).
    pub velocity: Vector,
    /// Angular velocity (rad/s).
    pub spin: Vector,
    /// Radius (m).
    pub radius: Real,
}

/// Resizes a work array to `len`, giving memory back when it would keep more than twice what it
/// needs (after bonding, a sample's contact pairs become bonds and its pair arrays shrink).
pub(crate) fn resize_to_fit<T: Clone>(array: &mut Vec<T>, len: usize, value: T) {
    array.resize(len, value);
    if array.capacity() > 2 * len {
        array.shrink_to_fit();
    }
}

/// Work arrays of the force evaluation, rebuilt rather than stored in checkpoints.
#[derive(Clone, Debug, Default)]
struct Scratch {
    bond_blocks: Layout,
    pair_blocks: Layout,
    /// Whether each crossing pair touched in round 1 of the last pass.
    crossing_touched: Vec<bool>,
    wall_out: Vec<PairForces>,
    /// The particles that push one wall and their forces, to be summed in id order.
    pushing_wall: Vec<(ParticleId, Vector)>,
}

/// The simulated system. It serialises completely but for its neighbour list and scratch
/// arrays, which [`World::restore`] rebuilds: forces come only from touching pairs, bonds and
/// walls, visited in sorted order whatever the list's candidate set, so a restored world steps
/// on to bitwise the same states.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct World {
    /// Particle state.
    pub particles: Particles,
    /// Walls taking part.
    pub walls: Vec<WorldWall>,
    /// Gravitational acceleration (m/s^2).
    pub gravity: Vector,
    /// Time step (s).
    pub dt: Real,
    /// Simulated time (s).
    pub time: Real,
    /// Steps taken.
    pub step: u64,
    /// Contact materials of every material pair, `contact[a * n + b]`.
    contact: Vec<PreparedMaterial>,
    material_count: usize,
    #[serde(skip, default = "unbuilt_neighbor_list")]
    neighbors: VerletList,
    /// Candidate contact pairs (intact bonds left out) and their histories.
    pairs: PairList,
    /// Contact histories against walls, `wall_histories[i * walls + w]`.
    wall_histories: Vec<ContactHistory>,
    /// The velocities and spins the last step predicted for the velocity-dependent forces:
    /// kept, since a force evaluation between steps (bonding at a stage's start) reads them.
    /// Empty in a checkpoint written without them: the velocities stand in.
    #[serde(default)]
    predicted_velocity: Vec<Vector>,
    #[serde(default)]
    predicted_spin: Vec<Vector>,
    /// The Verlet skin (m).
    skin: Real,
    /// Whether scattered particles are reordered at rebuilds ([`World::is_scattered`]).
    #[serde(default = "reorder_by_default")]
    reorder: bool,
    #[serde(skip)]
    scratch: Scratch,
    /// Touching unbonded pairs (walls included) in the last force evaluation.
    contact_count: usize,
    /// The bonds, once cohesion is activated.
    pub bonds: Option<Bonds>,
    /// Groups in the order they were made.
    pub groups: Vec<Group>,
    /// The scene's domain: free particles that leave it are held (`Scene::domain`).
    #[serde(default)]
    domain: Option<Region>,
    /// Particles held because they left the domain (their ids), in the order they left.
    #[serde(default)]
    pub lost: Vec<ParticleId>,
    /// The id (name in the scene) of the particle in each slot, once the particles have been
    /// reordered along the Morton curve or where the scene's ids are not `0..N-1`; empty while
    /// every particle `k` is id `k` in slot `k`.
    #[serde(default)]
    ids: Vec<ParticleId>,
    /// Where each id is stored, rebuilt from `ids`.
    #[serde(skip)]
    index: IdIndex,
    /// How the free particles' motion is damped (the scene's Damping stages); written only
    /// where it damps, so other checkpoints read as before.
    #[serde(default, skip_serializing_if = "is_undamped")]
    pub damping: Damping,
    /// Whether the velocities and spins wait for the last step's closing half kick
    /// ([`World::step_deferring_kick`]); written only then, so other checkpoints read as before.
    #[serde(default, skip_serializing_if = "is_false")]
    kick_pending: bool,
    /// Whether every bond holds whatever its yield function (a quasi-static trial state,
    /// [`World::quasi_static_increment`]).
    #[serde(skip)]
    holding_bonds: bool,
    /// The sparsity pattern of the last quasi-static equilibrium's tangent, kept for the next
    /// increment to reuse where it has the same blocks ([`World::quasi_static_increment`]).
    #[serde(skip)]
    tangent_pattern: Option<TangentPattern>,
    /// The particles another process owns, in a piece of a decomposed world
    /// ([`World::set_ghosts`]): their contact pairs among themselves are left out, since
    /// nothing here needs their forces. Empty in a whole world.
    #[serde(skip)]
    ghosts: Vec<bool>,
    /// The factor on every particle's true mass and moment of inertia ([`World::set_mass_scale`]);
    /// written only where it is not 1, so other checkpoints read as before.
    #[serde(default = "unit_mass_scale", skip_serializing_if = "is_unit_mass_scale")]
    mass_scale: Real,
}

/// Checkpoints without `mass_scale` hold the true masses.
fn unit_mass_scale() -> Real {
    1.0
}

/// Serde's test to leave `mass_scale` out while the masses are the true ones.
fn is_unit_mass_scale(scale: &Real) -> bool {
    *scale == 1.0
}

/// Serde's test to leave `damping` out while it damps nothing.
fn is_undamped(damping: &Damping) -> bool {
    !damping.is_active()
}

/// Serde's test to leave `kick_pending` out while false.
fn is_false(b: &bool) -> bool {
    !b
}

/// Checkpoints written before `reorder` existed read as reordering.
fn reorder_by_default() -> bool {
    true
}

/// The neighbour list of a deserialised world, until [`World::restore`] builds it.
fn unbuilt_neighbor_list() -> VerletList {
    VerletList::new(0.0)
}

impl World {
    /// Rebuilds what a deserialised world does not carry: the neighbour list (the contact
    /// histories are kept by pair) and the scratch arrays.
    pub fn restore(&mut self) {
        self.index_ids();
        self.neighbors = VerletList::new(self.skin);
        let n = self.particles.len();
        if self.predicted_velocity.len() != n || self.predicted_spin.len() != n {
            self.predicted_velocity = self.particles.velocity.clone();
            self.predicted_spin = self.particles.spin.clone();
        }
        self.update_neighbors(None);
        self.rebuild_bond_table();
    }

    /// Number of touching unbonded pairs (walls included) in the last force evaluation.
    pub fn contact_count(&self) -> usize {
        self.contact_count
    }

    /// True while every position, velocity and spin is finite.
    pub fn state_is_finite(&self) -> bool {
        let p = &self.particles;
        [&p.position, &p.velocity, &p.spin].iter().all(|a| a.iter().all(|v| v.iter().all(|c| c.is_finite())))
    }

    /// Advances the world by one velocity Verlet step.
    pub fn step(&mut self) {
        self.step_deferring_kick();
        self.finish_kick();
    }

    /// [`World::step`] but for its closing half kick, which the next step fuses into its own
    /// opening one (both take the same forces, so the velocities come out bitwise the same,
    /// for one pass over the particles less a step) or [`World::finish_kick`] gives. Until
    /// then the positions, forces and torques are those of the end of the step, the velocities
    /// and spins those of its middle.
    pub fn step_deferring_kick(&mut self) {
        self.step_deferring_kick_with(&mut piece::Whole);
    }

    /// [`World::step_deferring_kick`] of a piece of a decomposed world: `halo` brings the
    /// ghosts' motion up to date after the drift, before the forces ([`Halo`]).
    pub fn step_deferring_kick_with(&mut self, halo: &mut impl Halo) {
        let g = self.applied_gravity();
        let p = &mut self.particles;
        let (pv, pw) = (&mut self.predicted_velocity, &mut self.predicted_spin);
        let (x, v, w) = (&mut p.position, &mut p.velocity, &mut p.spin);
        let (f, t, dt) = (&mut p.force, &mut p.torque, self.dt);
        let (m, i, motion, closing) = (&p.inv_mass, &p.inv_inertia, &p.motion, self.kick_pending);
        let drifted = kick_drift_predict(x, v, w, pv, pw, f, t, m, i, motion, g, dt, closing);
        let state = MotionState { position: x, velocity: v, spin: w, predicted_velocity: pv, predicted_spin: pw };
        let drifted = halo.exchange(state, drifted);
        self.drive_walls();
        self.time += self.dt;
        self.step += 1;
        self.update_neighbors(Some(drifted));
        self.compute_forces(self.dt);
        if self.damping.is_active() {
            let p = &mut self.particles;
            let (f, t, v, w) = (&mut p.force, &mut p.torque, &p.velocity, &p.spin);
            damp(f, t, v, w, &p.inv_mass, &p.inv_inertia, &p.motion, g, self.damping);
        }
        self.kick_pending = true;
    }

    /// Gives the velocities and spins the closing half kick a [`World::step_deferring_kick`]
    /// left pending (none: nothing to do), `v += (F/m + g) dt/2`, `w += T/I dt/2` with the
    /// forces of the last evaluation.
    pub fn finish_kick(&mut self) {
        if !std::mem::take(&mut self.kick_pending) {
            return;
        }
        let g = self.applied_gravity();
        let p = &mut self.particles;
        let (v, w) = (&mut p.velocity, &mut p.spin);
        kick(v, w, &p.force, &p.torque, &p.inv_mass, &p.inv_inertia, &p.motion, g, 0.5 * self.dt);
    }

    /// Whether the simulated time has reached `time`, to within half a step (steps add up
    /// `dt` with rounding).
    pub fn has_reached(&self, time: Real) -> bool {
        self.time + 0.5 * self.dt >= time
    }

    /// Whether the velocities and spins wait for the closing half kick of the last step
    /// ([`World::step_deferring_kick`]).
    pub fn kick_pending(&self) -> bool {
        self.kick_pending
    }

    /// The state of particle `id`; `None` for an id the scene does not have.
    pub fn particle(&self, id: ParticleId) -> Option<ParticleState> {
        let p = &self.particles;
        self.slot(id).map(|s| {
            let s = s.index();
            ParticleState { position: p.position[s], velocity: p.velocity[s], spin: p.spin[s], radius: p.radius[s] }
        })
    }

    /// Rebuilds the neighbour list where the particles may have moved half its skin: where
    /// `drifted` says how far they drifted at most since the last update, only as the moves add
    /// up to a quarter skin does it look at where they are.
    fn update_neighbors(&mut self, drifted: Option<Real>) {
        let (position, radius) = (&self.particles.position, &self.particles.radius);
        let rebuilt = match drifted {
            Some(moved) => self.neighbors.update_moved(position, radius, moved),
            None => self.neighbors.update(position, radius),
        };
        if rebuilt {
            self.hold_lost_particles();
            if self.reorder && self.is_scattered() {
                self.reorder_along_morton_curve();
            }
            self.refresh_pairs();
        }
    }

    /// Holds the free particles that have left the domain, at rest where they are. Checked at
    /// rebuilds only: between two, nothing moves more than half a skin.
    fn hold_lost_particles(&mut self) {
        let Some(domain) = &self.domain else { return };
        let p = &mut self.particles;
        for i in 0..p.len() {
            if p.motion[i] == Motion::Free && !domain.contains(&p.position[i]) {
                p.motion.set(i, Motion::Fixed);
                for v in
                    [&mut p.velocity[i], &mut p.spin[i], &mut self.predicted_velocity[i], &mut self.predicted_spin[i]]
                {
                    *v = Vector::zeros();
                }
                self.lost.push(id_of(&self.ids, i));
            }
        }
    }

    /// Rebuilds the pair list from the neighbour list's candidates less the intact bonds.
    fn refresh_pairs(&mut self) {
        let with_moments = self.contact.iter().any(|m| m.material().mu_r > 0.0 || m.material().mu_o > 0.0);
        let ghost = |k: u32| self.ghosts.get(k as usize).copied().unwrap_or(false);
        let candidates = unbonded(self.neighbors.pairs(), self.bonds.as_ref().map(|b| &b.store));
        self.pairs.rebuild(candidates.filter(|&[i, j]| !(ghost(i) && ghost(j))), with_moments);
        self.lay_out_pairs();
    }

    /// Cuts the pair list into blocks of about equal work, with the pairs that touch now.
    fn lay_out_pairs(&mut self) {
        let (x, a) = (&self.particles.position, &self.particles.radius);
        let work = |i: u32, j: u32| {
            let (i, j) = (i as usize, j as usize);
            Work::pair(spheres_touch(x[i], a[i], x[j], a[j]))
        };
        let pairs = self.pairs.pairs.iter().map(|&[i, j]| (i, j));
        self.scratch.pair_blocks.build(x.len(), pairs, work);
    }

    /// The forces of the present state, without advancing the springs (after bonding, say). A
    /// kick still pending is given first, with the forces it was due.
    fn evaluate_forces(&mut self) {
        self.finish_kick();
        self.particles.force.fill(Vector::zeros());
        self.particles.torque.fill(Vector::zeros());
        self.compute_forces(0.0);
    }

    /// Evaluates every interaction at the current positions and predicted velocities,
    /// stretching the incremental springs by the motion over `dt`, and sums them into the
    /// particles' forces and torques, which hold zero ([`kick_drift_predict`] clears them).
    ///
    /// Bitwise the same for any number of threads: every particle sums its interactions in a
    /// fixed order (its bonds, its pairs, its walls, each by index) whatever runs where (see
    /// the `blocks` module), and the forces on walls are summed over particles in index order.
    fn compute_forces(&mut self, dt: Real) {
        if !self.scratch.pair_blocks.fits_current_pool() {
            self.lay_out_pairs();
        }
        if self.bonds.is_some() && !self.scratch.bond_blocks.fits_current_pool() {
            self.rebuild_bond_table();
        }
        let mut force = std::mem::take(&mut self.particles.force);
        let mut torque = std::mem::take(&mut self.particles.torque);
        if self.sum_bond_forces(&mut force, &mut torque, dt) {
            // A pair whose bond broke at this step is a contact already, with fresh springs.
            self.refresh_pairs();
        }
        let touching_walls = self.evaluate_walls(dt);
        let pairs = self.sum_contact_forces(&mut force, &mut torque, dt);
        self.particles.force = force;
        self.particles.torque = torque;
        if self.scratch.pair_blocks.is_uneven_after(&pairs) {
            // Contacts came and went since the last cut: even the threads' work out again.
            self.lay_out_pairs();
        }
        self.sum_wall_forces();
        self.contact_count = pairs.touching + touching_walls;
        if let Some(bonds) = &mut self.bonds
            && bonds.store.compact()
        {
            self.rebuild_bond_table();
        }
    }
}
