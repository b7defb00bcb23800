//! The World: particle state, walls, the pair list with contact histories, and the clock.

mod check;

use crate::blocks::{Layout, Tally, Work, add_both_shares, add_first_share, in_blocks, list_inside};
use crate::contacts::{CONTACT_CHUNK, Consecutive, Contacts};
use crate::error::RunError;
use crate::mixing::mix;
use crate::pairs::{PairList, SpringsMut, unbonded};
use crate::particles::{Particles, permute};
use grainbond_bond::{
    BondForces, BondMaterial, BondPass, BondSite, BondSlice, BondStore, Breakage, BrokenBond, bond_single,
};
use grainbond_contact::{
    ContactHistory, ContactMaterial, PreparedMaterial, StiffnessReading, frictional_contact_over_step, pair_stiffness,
};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{Bodies, PairForces, ParticleId, Slot, Wall, sphere_sphere, spheres_touch, touching_spheres};
use grainbond_integrate::{Motion, kick, kick_drift_predict};
use grainbond_neighbor::{VerletList, linked_cell_pairs, morton_order};
use grainbond_scene::{Region, Scene, Selection, TimeStep};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A wall taking part in the run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct WorldWall {
    /// Its name in the scene.
    pub name: String,
    /// Its current shape and position.
    pub shape: Wall,
    /// Material index.
    pub material: usize,
    /// Prescribed translation velocity (m/s).
    pub velocity: Vector,
    /// Force the particles exerted on it in the last evaluation (N).
    pub force: Vector,
}

/// A named set of particles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Group {
    /// Its name in the scene.
    pub name: String,
    /// Member particle ids, increasing.
    pub members: Vec<ParticleId>,
    /// Mean position of the members when the group was made (m).
    pub reference_position: Vector,
}

/// The bonds of the run and the law they follow.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Bonds {
    /// Every bond, sorted by pair.
    pub store: BondStore,
    /// Their material.
    pub material: BondMaterial,
    /// The stiffness reading of that material.
    pub reading: StiffnessReading,
    /// Every bond that broke, in order.
    pub broken: Vec<BrokenBond>,
}

/// The critical time step estimate and what it was computed from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityEstimate {
    /// `dt_crit = 2/omega_max` (s), see [`World::stability`].
    pub critical: Real,
    /// Stiffest pair spring `k` (N/m).
    pub stiffness: Real,
    /// Lightest free particle `m` (kg).
    pub mass: Real,
    /// Largest coordination `z` (at least 1).
    pub coordination: usize,
}

/// Below this many items a parallel loop runs on one thread: splitting costs more.
const PARALLEL_GRAIN: usize = 512;

/// The fewest particles whose order [`World::is_scattered`] checks: below it the arrays stay
/// in the caches whatever the order.
const REORDER_MIN_PARTICLES: usize = 4096;

/// How scattered, in units of `N^(2/3)`, the mean index distance of candidate pairs may grow
/// before the particles are reordered (see [`World::is_scattered`]).
const REORDER_SCATTER: Real = 2.0;

/// The id of the particle in slot `slot`, given the slots' ids (empty: every particle in its own).
fn id_of(ids: &[ParticleId], slot: usize) -> ParticleId {
    ids.get(slot).copied().unwrap_or(ParticleId(slot as u32))
}

/// The slot of particle `id`, given the ids' slots (empty: every particle in its own).
fn slot_of(slots: &[Slot], id: ParticleId) -> usize {
    slots.get(id.index()).map_or(id.index(), |s| s.index())
}

/// The contact materials of every pair of the scene's materials, `[a * n + b]`, and `n`.
fn contact_table(scene: &Scene) -> (Vec<PreparedMaterial>, usize) {
    let materials: Vec<&ContactMaterial> = scene.materials.values().map(|m| &m.contact).collect();
    let n = materials.len();
    let table = (0..n * n).map(|k| PreparedMaterial::new(mix(materials[k / n], materials[k % n]))).collect();
    (table, n)
}

/// The slot of each id, given the id of each slot (empty: every particle in its own).
fn inverse(ids: &[ParticleId]) -> Vec<Slot> {
    let mut slots = vec![Slot(0); ids.len()];
    for (slot, id) in ids.iter().enumerate() {
        slots[id.index()] = Slot(slot as u32);
    }
    slots
}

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

/// Bonds a round of the bond pass lists at a time, evaluated into a buffer it then sums (a
/// multiple of the four lanes: where all are intact and inside the block, none is left over
/// for the scalar law); 256 gave 1 % fewer instructions than 64 on the bonded lattice.
const BOND_CHUNK: usize = 256;

/// Resizes a work array to `len`, giving memory back when it would keep more than twice what it
/// needs (after bonding, a sample's contact pairs become bonds and its pair arrays shrink).
pub(crate) fn resize_to_fit<T: Clone>(array: &mut Vec<T>, len: usize, value: T) {
    array.resize(len, value);
    if array.capacity() > 2 * len {
        array.shrink_to_fit();
    }
}

/// Clears the history of a pair that does not touch, writing only when it holds something.
fn forget(history: &mut ContactHistory) {
    if *history != ContactHistory::default() {
        *history = ContactHistory::default();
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

/// The pair spring constants that set a pair's highest frequencies (N/m).
#[derive(Clone, Copy, Debug, Default)]
struct Springs {
    normal: Real,
    tangential: Real,
    /// The stiffer of the rolling and torsion springs (zero when switched off).
    rolling: Real,
}

impl Springs {
    fn max(self, other: Springs) -> Springs {
        Springs {
            normal: self.normal.max(other.normal),
            tangential: self.tangential.max(other.tangential),
            rolling: self.rolling.max(other.rolling),
        }
    }
}

/// Block Gershgorin row sums of the mass-scaled stiffness matrix `M^-1/2 K M^-1/2`, per free
/// particle, for its translation and its rotation (`omega^2` is at most the largest).
///
/// A pair spring couples: translation to translation through `max(k_n, k_t)`; translation to
/// rotation through `k_t` with the lever `a` (the force acts at the contact point);
/// rotation to rotation through `k_t a_i a_j` and the rolling or torsion spring `k_r a_ij^2`.
/// Each coupling enters a row scaled by `1/sqrt(mass_row mass_column)`; held particles and
/// walls have no degrees of freedom, so their columns drop out.
struct StabilityRows {
    translation: Vec<Real>,
    rotation: Vec<Real>,
}

impl StabilityRows {
    fn new(n: usize) -> Self {
        Self { translation: vec![0.0; n], rotation: vec![0.0; n] }
    }

    fn max(&self) -> Real {
        self.translation.iter().chain(&self.rotation).cloned().fold(0.0, Real::max)
    }

    /// Adds a pair of particles `i` and `j` (or `i` against a wall) with springs `k`.
    fn add(&mut self, p: &Particles, i: usize, j: Option<usize>, k: &Springs) {
        let free = |i: usize| p.motion[i] == Motion::Free;
        let mut row = |a: usize, b: Option<usize>| {
            let (m, inertia, r) = (p.mass[a], 1.0 / p.inv_inertia[a], p.radius[a]);
            let reduced = b.map_or(r, |b| r * p.radius[b] / (r + p.radius[b]));
            let moment = k.rolling * reduced * reduced;
            let mut translation = k.normal.max(k.tangential) / m + k.tangential * r / (m * inertia).sqrt();
            let mut rotation = (k.tangential * r * r + moment) / inertia + k.tangential * r / (inertia * m).sqrt();
            if let Some(b) = b.filter(|&b| free(b)) {
                let (m_b, inertia_b, r_b) = (p.mass[b], 1.0 / p.inv_inertia[b], p.radius[b]);
                translation +=
                    k.normal.max(k.tangential) / (m * m_b).sqrt() + k.tangential * r_b / (m * inertia_b).sqrt();
                rotation += (k.tangential * r * r_b + moment) / (inertia * inertia_b).sqrt()
                    + k.tangential * r / (inertia * m_b).sqrt();
            }
            self.translation[a] += translation;
            self.rotation[a] += rotation;
        };
        if free(i) {
            row(i, j);
        }
        if let Some(j) = j.filter(|&j| free(j)) {
            row(j, Some(i));
        }
    }

    /// Adds one pair between two copies of particle `i`, both free: the floor estimate.
    fn add_floor(&mut self, p: &Particles, i: usize, k: &Springs) {
        let (m, inertia, r) = (p.mass[i], 1.0 / p.inv_inertia[i], p.radius[i]);
        let moment = k.rolling * 0.25 * r * r;
        self.translation[i] += 2.0 * k.normal.max(k.tangential) / m + 2.0 * k.tangential * r / (m * inertia).sqrt();
        self.rotation[i] +=
            2.0 * (k.tangential * r * r + moment) / inertia + 2.0 * k.tangential * r / (inertia * m).sqrt();
    }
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
    #[serde(skip)]
    predicted_velocity: Vec<Vector>,
    #[serde(skip)]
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
    /// The id (index in the scene) of the particle in each slot, once the particles have been
    /// reordered along the Morton curve; empty while every particle is in its own slot.
    #[serde(default)]
    ids: Vec<ParticleId>,
    /// The slot of each particle id, the inverse of `ids` (empty with it).
    #[serde(skip)]
    slots: Vec<Slot>,
    /// Whether the velocities and spins wait for the last step's closing half kick
    /// ([`World::step_deferring_kick`]); written only then, so other checkpoints read as before.
    #[serde(default, skip_serializing_if = "is_false")]
    kick_pending: bool,
}

fn is_false(b: &bool) -> bool {
    !b
}

fn reorder_by_default() -> bool {
    true
}

fn unbuilt_neighbor_list() -> VerletList {
    VerletList::new(0.0)
}

impl World {
    /// Rebuilds what a deserialised world does not carry: the neighbour list (the contact
    /// histories are kept by pair) and the scratch arrays.
    pub fn restore(&mut self) {
        self.slots = inverse(&self.ids);
        self.neighbors = VerletList::new(self.skin);
        self.predicted_velocity = self.particles.velocity.clone();
        self.predicted_spin = self.particles.spin.clone();
        self.update_neighbors(None);
        self.rebuild_bond_table();
    }

    /// Builds the world of a scene and judges its run ([`World::check_run`]): the time step
    /// against the stability limit, the number of steps, the coordinates' resolution.
    pub fn from_scene(scene: &Scene) -> Result<World, RunError> {
        let world = Self::build(scene)?;
        world.check_run(scene, 0)?;
        Ok(world)
    }

    /// Builds the world of a scene, with the time step it asks for, without judging it; a
    /// scene whose estimated memory exceeds the machine's is refused before anything is
    /// allocated.
    pub fn build(scene: &Scene) -> Result<World, RunError> {
        if let Some(memory) = crate::machine::memory() {
            scene.check_memory(memory)?;
        }
        let init = scene.build_particles()?;
        let density: Vec<Real> = scene.materials.values().map(|m| m.density).collect();
        let particles = Particles::new(&init, &density);
        drop(init); // before the neighbour list and pair tables: it would add to the peak
        let (contact, material_count) = contact_table(scene);
        let walls = scene
            .walls
            .iter()
            .map(|(name, w)| {
                Ok(WorldWall {
                    name: name.clone(),
                    shape: w.shape.clone(),
                    material: scene.material_index(&w.material, &format!("walls.{name}.material"))?,
                    velocity: w.velocity,
                    force: Vector::zeros(),
                })
            })
            .collect::<Result<Vec<WorldWall>, grainbond_scene::SceneError>>()?;
        let max_diameter = 2.0 * particles.largest_radius();
        let skin = scene.neighbor.skin.unwrap_or(0.1 * max_diameter);
        let n = particles.len();
        let mut world = World {
            wall_histories: vec![ContactHistory::default(); n * walls.len()],
            predicted_velocity: particles.velocity.clone(),
            predicted_spin: particles.spin.clone(),
            particles,
            walls,
            gravity: scene.gravity,
            dt: 0.0,
            time: 0.0,
            step: 0,
            contact,
            material_count,
            neighbors: VerletList::new(skin),
            skin,
            reorder: scene.neighbor.reorder,
            scratch: Scratch::default(),
            pairs: PairList::default(),
            contact_count: 0,
            bonds: None,
            groups: Vec::new(),
            domain: scene.domain.clone(),
            lost: Vec::new(),
            ids: Vec::new(),
            slots: Vec::new(),
            kick_pending: false,
        };
        world.update_neighbors(None);
        world.dt = world.time_step_for(scene);
        world.evaluate_forces();
        Ok(world)
    }

    /// The time step the scene asks for in the current configuration: `Fixed(dt)`, or
    /// `Auto(f)` = `f` times the critical step now.
    pub fn time_step_for(&self, scene: &Scene) -> Real {
        match scene.time_step {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Auto(fraction) => fraction * self.stability().critical,
        }
    }

    /// Refuses a time step above `dt_safety` times the critical estimate, unless the scene
    /// allows it.
    pub fn check_time_step(&self, scene: &Scene) -> Result<(), RunError> {
        let estimate = self.stability();
        let limit = scene.dt_safety * estimate.critical;
        if self.dt > limit && !scene.allow_unstable_dt {
            return Err(RunError::UnstableTimeStep {
                file: scene.source().to_string(),
                dt: self.dt,
                limit,
                critical: estimate.critical,
                safety: scene.dt_safety,
                stiffness: estimate.stiffness,
                mass: estimate.mass,
                coordination: estimate.coordination,
            });
        }
        Ok(())
    }

    /// The critical time step of the current configuration (MODEL.md section 5).
    ///
    /// The highest frequency of the linearised network is bounded by block Gershgorin discs of
    /// the mass-scaled stiffness matrix, over the translation and the rotation of every free
    /// particle (see `StabilityRows`): the tangential spring acts at the contact point, so
    /// it couples each sphere's rotation (inertia `2/5 m a^2`) with a lever `a`, which makes the
    /// rotational mode the fastest (for one pair of equal spheres, `omega^2 = 7 k_t/m` against
    /// `2 k_n/m` for the normal mode). For equal spheres and normal springs only, the bound is
    /// MODEL.md's `2 k z/m`. A configuration with fewer contacts than it will have (a pour) is
    /// covered by a floor: one contact of the stiffest springs between two lightest particles.
    pub fn stability(&self) -> StabilityEstimate {
        let p = &self.particles;
        let a_max = p.largest_radius();
        let contact_springs = |m: &ContactMaterial, a_i: Real, a_j: Option<Real>| {
            let k = |c| pair_stiffness(c, m.stiffness, a_i, a_j);
            let moment = |c, mu: Real| if mu > 0.0 { k(c) } else { 0.0 };
            Springs {
                normal: k(m.k_n),
                tangential: k(m.k_t),
                rolling: moment(m.k_r, m.mu_r).max(moment(m.k_o, m.mu_o)),
            }
        };
        let bond_springs = |b: &Bonds, a_i: Real, a_j: Real| {
            let k = |c| pair_stiffness(c, b.reading, a_i, Some(a_j));
            Springs {
                normal: k(b.material.k_n),
                tangential: k(b.material.k_s),
                rolling: k(b.material.k_r).max(k(b.material.k_o)),
            }
        };
        let stiffness = self
            .contact
            .iter()
            .map(|m| contact_springs(m.material(), a_max, Some(a_max)))
            .chain(self.bonds.iter().map(|b| bond_springs(b, a_max, a_max)))
            .fold(Springs::default(), Springs::max);
        let free = |i: usize| p.motion[i] == Motion::Free;
        let lightest = (0..p.len()).filter(|&i| free(i)).min_by(|&a, &b| p.mass[a].total_cmp(&p.mass[b]));
        let lightest = lightest.unwrap_or(0);
        let mass = p.mass.get(lightest).copied().unwrap_or(1.0);

        let mut rows = StabilityRows::new(p.len());
        for &[i, j] in &self.pairs.pairs {
            let (a, b) = (i as usize, j as usize);
            if (p.position[a] - p.position[b]).norm() < p.radius[a] + p.radius[b] {
                let m = self.contact[p.material[a] * self.material_count + p.material[b]].material();
                rows.add(p, a, Some(b), &contact_springs(m, p.radius[a], Some(p.radius[b])));
            }
        }
        if let Some(bonds) = &self.bonds {
            for k in (0..bonds.store.len()).filter(|&k| !bonds.store.is_broken(k)) {
                let (i, j) = bonds.store.pair(k);
                let (a, b) = (i as usize, j as usize);
                rows.add(p, a, Some(b), &bond_springs(bonds, p.radius[a], p.radius[b]));
            }
        }
        for wall in &self.walls {
            for i in 0..p.len() {
                if wall.shape.sphere_contact(p.position[i], p.radius[i]).is_some_and(|c| c.overlap > 0.0) {
                    let m = self.contact[p.material[i] * self.material_count + wall.material].material();
                    rows.add(p, i, None, &contact_springs(m, p.radius[i], None));
                }
            }
        }
        let omega_squared = if p.is_empty() {
            0.0
        } else {
            let mut floor = StabilityRows::new(p.len());
            floor.add_floor(p, lightest, &stiffness);
            rows.max().max(floor.max())
        };
        let coordination = self.coordination().into_iter().max().unwrap_or(0).max(1);
        let critical = if omega_squared > 0.0 { 2.0 / omega_squared.sqrt() } else { Real::INFINITY };
        StabilityEstimate { critical, stiffness: stiffness.normal.max(stiffness.tangential), mass, coordination }
    }

    /// Interacting neighbours (touching particles, intact bonds and walls) of every particle.
    pub fn coordination(&self) -> Vec<usize> {
        let p = &self.particles;
        let mut z = vec![0; p.len()];
        for &[i, j] in &self.pairs.pairs {
            let touching =
                (p.position[i as usize] - p.position[j as usize]).norm() < p.radius[i as usize] + p.radius[j as usize];
            if touching {
                z[i as usize] += 1;
                z[j as usize] += 1;
            }
        }
        if let Some(bonds) = &self.bonds {
            for k in 0..bonds.store.len() {
                if !bonds.store.is_broken(k) {
                    let (i, j) = bonds.store.pair(k);
                    z[i as usize] += 1;
                    z[j as usize] += 1;
                }
            }
        }
        for wall in &self.walls {
            for (i, zi) in z.iter_mut().enumerate() {
                if wall.shape.sphere_contact(p.position[i], p.radius[i]).is_some_and(|c| c.overlap > 0.0) {
                    *zi += 1;
                }
            }
        }
        z
    }

    /// Number of touching unbonded pairs (walls included) in the last force evaluation.
    pub fn contact_count(&self) -> usize {
        self.contact_count
    }

    /// Elastic energy stored in the normal springs of touching unbonded pairs and wall contacts (J).
    pub fn elastic_energy(&self) -> Real {
        let p = &self.particles;
        let mut energy = 0.0;
        for &[i, j] in &self.pairs.pairs {
            let (i, j) = (i as usize, j as usize);
            if let Some(g) = touching_spheres(p.position[i], p.radius[i], p.position[j], p.radius[j]) {
                let m = self.contact[p.material[i] * self.material_count + p.material[j]].material();
                energy += 0.5 * pair_stiffness(m.k_n, m.stiffness, p.radius[i], Some(p.radius[j])) * g.overlap.powi(2);
            }
        }
        for wall in &self.walls {
            for i in 0..p.len() {
                if let Some(g) = wall.shape.sphere_contact(p.position[i], p.radius[i]).filter(|g| g.overlap > 0.0) {
                    let m = self.contact[p.material[i] * self.material_count + wall.material].material();
                    energy += 0.5 * pair_stiffness(m.k_n, m.stiffness, p.radius[i], None) * g.overlap.powi(2);
                }
            }
        }
        energy
    }

    /// Power the surroundings put into the particles (W): gravity on free particles, the
    /// prescribed motion of fixed and driven particles, and moving walls.
    pub fn input_power(&self) -> Real {
        let p = &self.particles;
        let particles: Real = (0..p.len())
            .map(|i| match p.motion[i] {
                Motion::Free => p.mass[i] * self.gravity.dot(&p.velocity[i]),
                _ => -p.force[i].dot(&p.velocity[i]),
            })
            .sum();
        particles - self.walls.iter().map(|w| w.force.dot(&w.velocity)).sum::<Real>()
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
        let p = &mut self.particles;
        let (pv, pw) = (&mut self.predicted_velocity, &mut self.predicted_spin);
        let (x, v, w) = (&mut p.position, &mut p.velocity, &mut p.spin);
        let (f, t, g, dt) = (&mut p.force, &mut p.torque, self.gravity, self.dt);
        let (m, i, motion, closing) = (&p.inv_mass, &p.inv_inertia, &p.motion, self.kick_pending);
        let drifted = kick_drift_predict(x, v, w, pv, pw, f, t, m, i, motion, g, dt, closing);
        for wall in &mut self.walls {
            wall.shape.translate(wall.velocity * self.dt);
        }
        self.time += self.dt;
        self.step += 1;
        self.update_neighbors(Some(drifted));
        self.compute_forces(self.dt);
        self.kick_pending = true;
    }

    /// Gives the velocities and spins the closing half kick a [`World::step_deferring_kick`]
    /// left pending (none: nothing to do), `v += (F/m + g) dt/2`, `w += T/I dt/2` with the
    /// forces of the last evaluation.
    pub fn finish_kick(&mut self) {
        if !std::mem::take(&mut self.kick_pending) {
            return;
        }
        let p = &mut self.particles;
        let (v, w) = (&mut p.velocity, &mut p.spin);
        kick(v, w, &p.force, &p.torque, &p.inv_mass, &p.inv_inertia, &p.motion, self.gravity, 0.5 * self.dt);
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

    /// The id (index in the scene) of the particle in slot `slot`.
    pub fn id(&self, slot: Slot) -> ParticleId {
        id_of(&self.ids, slot.index())
    }

    /// The slot particle `id` is stored in now; `None` for an id the scene does not have.
    pub fn slot(&self, id: ParticleId) -> Option<Slot> {
        (id.index() < self.particles.len()).then(|| Slot(slot_of(&self.slots, id) as u32))
    }

    /// The slot of particle `id`, one of the world's own (its groups' members, its logs' pairs:
    /// a world read from a checkpoint is checked against its scene first).
    pub(crate) fn slot_index(&self, id: ParticleId) -> usize {
        slot_of(&self.slots, id)
    }

    /// The state of particle `id`; `None` for an id the scene does not have.
    pub fn particle(&self, id: ParticleId) -> Option<ParticleState> {
        let p = &self.particles;
        self.slot(id).map(|s| {
            let s = s.index();
            ParticleState { position: p.position[s], velocity: p.velocity[s], spin: p.spin[s], radius: p.radius[s] }
        })
    }

    /// The slots of particles in id order.
    fn slots_by_id(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.particles.len() as u32).map(|id| slot_of(&self.slots, ParticleId(id)))
    }

    /// Kinetic energy (translation and rotation) of the free particles (J), summed in id order
    /// so that it does not depend on where the particles are stored.
    pub fn kinetic_energy(&self) -> Real {
        self.particles.kinetic_energy_of(self.slots_by_id())
    }

    /// Whether the particles lie so scattered in memory that reordering them pays: a sample
    /// of at least [`REORDER_MIN_PARTICLES`] whose candidate pairs lie further apart in index,
    /// on average, than [`REORDER_SCATTER`] times `N^(2/3)` (a lattice stored row by row, or
    /// along the Morton curve, gives about 0.4; particles in random order `N^(1/3)/3`).
    fn is_scattered(&self) -> bool {
        let n = self.particles.len();
        let pairs = self.neighbors.pairs();
        if n < REORDER_MIN_PARTICLES || pairs.is_empty() {
            return false;
        }
        let spread: u64 = pairs.iter().map(|&[i, j]| u64::from(j - i)).sum();
        spread as Real / pairs.len() as Real > REORDER_SCATTER * (n as Real).powf(2.0 / 3.0)
    }

    /// Stores the particles in the order of the Morton curve (cells of a diameter), carrying
    /// along everything kept by particle index: state, walls' histories, bonds and contact
    /// springs (turned round where a pair's order flips), groups; then rebuilds the
    /// neighbour list for the new indices. Ids ([`World::id`]) stay those of the scene.
    fn reorder_along_morton_curve(&mut self) {
        let n = self.particles.len();
        let diameter = 2.0 * self.particles.largest_radius();
        let order = morton_order(&self.particles.position, diameter);
        if order.iter().enumerate().all(|(slot, &old)| slot == old as usize) {
            return;
        }
        let mut new_index = vec![0u32; n];
        for (slot, &old) in order.iter().enumerate() {
            new_index[old as usize] = slot as u32;
        }
        self.particles.permute(&order);
        permute(&mut self.predicted_velocity, &order);
        permute(&mut self.predicted_spin, &order);
        let walls = self.walls.len();
        self.wall_histories = order
            .iter()
            .flat_map(|&old| self.wall_histories[old as usize * walls..(old as usize + 1) * walls].iter().copied())
            .collect();
        self.ids = order.iter().map(|&old| id_of(&self.ids, old as usize)).collect();
        self.slots = inverse(&self.ids);
        if let Some(bonds) = &mut self.bonds {
            bonds.store.renumber(&new_index);
        }
        self.rebuild_bond_table();
        self.pairs.renumber(&new_index);
        self.neighbors = VerletList::new(self.skin);
        self.neighbors.update(&self.particles.position, &self.particles.radius);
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
        self.pairs.rebuild(unbonded(self.neighbors.pairs(), self.bonds.as_ref().map(|b| &b.store)), with_moments);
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

    fn rebuild_bond_table(&mut self) {
        if let Some(bonds) = &self.bonds {
            let pairs = bonds.store.i().iter().copied().zip(bonds.store.j().iter().copied());
            self.scratch.bond_blocks.build(self.particles.len(), pairs, |_, _| Work::BOND);
        }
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
        let (wall_out, wall_count) = (&self.scratch.wall_out, self.walls.len());
        let pushing = &mut self.scratch.pushing_wall;
        for (w_index, wall) in self.walls.iter_mut().enumerate() {
            // The particles that push the wall, added in id order whatever their slots (the
            // slot of a particle apart holds zero, which would add nothing).
            pushing.clear();
            let forces = (0..self.particles.len()).map(|i| (i, wall_out[i * wall_count + w_index].force_i));
            pushing.extend(forces.filter(|(_, f)| *f != Vector::zeros()).map(|(i, f)| (id_of(&self.ids, i), f)));
            if !self.ids.is_empty() {
                pushing.sort_unstable_by_key(|(id, _)| *id);
            }
            wall.force = -pushing.iter().map(|(_, f)| *f).sum::<Vector>();
        }
        self.contact_count = pairs.touching + touching_walls;
        if let Some(bonds) = &mut self.bonds
            && bonds.store.compact()
        {
            self.rebuild_bond_table();
        }
    }

    /// Adds every particle's bond forces to `force` and `torque`, advancing the bonds by `dt`;
    /// logs and marks the bonds that broke, and says whether one did.
    fn sum_bond_forces(&mut self, force: &mut [Vector], torque: &mut [Vector], dt: Real) -> bool {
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
        let pass = BondPass { bodies, material: &bonds.material, reading: bonds.reading, dt };
        let Layout { table, out, .. } = &mut self.scratch.bond_blocks;
        let concatenate = |mut first: Vec<(usize, Breakage)>, second: Vec<(usize, Breakage)>| {
            first.extend(second);
            first
        };
        // Round 1: the crossing bonds, into their slots, piece by piece.
        let mut broke = in_blocks(
            0..table.pieces(),
            (bonds.store.slice_mut(), out.as_mut_slice()),
            &|(slice, out): (BondSlice, &mut [PairForces]), first, middle| {
                let (a, b) = slice.split_at(table.piece_start(middle));
                let (out_a, out_b) = out.split_at_mut(table.piece_cut(first, middle).crossing);
                ((a, out_a), (b, out_b))
            },
            #[inline(always)]
            |p, (mut slice, out): (BondSlice, &mut [PairForces])| {
                slice.advance(&table.crossing[table.piece(p)], &pass, out)
            },
            concatenate,
        );

        // Round 2: every other bond, summed as it goes.
        let out: &[PairForces] = out;
        let broke_inside = in_blocks(
            0..table.blocks(),
            (bonds.store.slice_mut(), force, torque),
            &|(slice, force, torque): (BondSlice, &mut [Vector], &mut [Vector]), first, middle| {
                let (a, b) = slice.split_at(table.start(middle));
                let at = table.cut(first, middle).particles;
                let ((force_a, force_b), (torque_a, torque_b)) = (force.split_at_mut(at), torque.split_at_mut(at));
                ((a, force_a, torque_a), (b, force_b, torque_b))
            },
            #[inline(always)]
            |b, (mut slice, force, torque): (BondSlice, &mut [Vector], &mut [Vector])| {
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
                    broke.extend(slice.advance(inside, &pass, &mut evaluated[..inside.len()]));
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
            },
            concatenate,
        );
        if broke.is_empty() && broke_inside.is_empty() {
            return false;
        }
        broke.extend(broke_inside);
        broke.sort_by_key(|(k, _)| *k);
        for (k, breakage) in &broke {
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
        true
    }

    /// Evaluates every particle's wall contacts into their slots; returns how many touch.
    fn evaluate_walls(&mut self, dt: Real) -> usize {
        let p = &self.particles;
        let (v, w) = (&self.predicted_velocity, &self.predicted_spin);
        let (contact, material_count) = (&self.contact, self.material_count);
        let walls = &self.walls;
        let wall_count = walls.len();
        let wall_out = &mut self.scratch.wall_out;
        resize_to_fit(wall_out, p.len() * wall_count, PairForces::default());
        if wall_count == 0 {
            return 0;
        }
        self.wall_histories
            .par_chunks_mut(wall_count)
            .zip(wall_out.par_chunks_mut(wall_count))
            .enumerate()
            .with_min_len(PARALLEL_GRAIN / 4)
            .map(|(i, (histories, outs))| {
                let mut touching = 0;
                for ((wall, history), out) in walls.iter().zip(histories).zip(outs) {
                    *out = PairForces::default();
                    let geometry = match wall.shape.sphere_contact(p.position[i], p.radius[i]) {
                        Some(g) if g.overlap > 0.0 => g,
                        _ => {
                            forget(history);
                            continue;
                        }
                    };
                    let drift = geometry.kinematics(p.velocity[i], p.spin[i], wall.velocity, Vector::zeros());
                    let current = geometry.kinematics(v[i], w[i], wall.velocity, Vector::zeros());
                    let params = contact[p.material[i] * material_count + wall.material].pair_parameters(
                        p.radius[i],
                        None,
                        p.mass[i],
                    );
                    let f = frictional_contact_over_step(&geometry, &drift, &current, &params, history, dt);
                    *out = PairForces { force_i: f.force_i, torque_i: f.torque_i, torque_j: Vector::zeros() };
                    touching += 1;
                }
                touching
            })
            .sum()
    }

    /// Adds every particle's contact forces (pairs, then walls from their slots) to `force` and
    /// `torque` (which hold its bond sums, or zero),
    /// advancing the contact springs by `dt`; returns how many pairs touch, and the work of the
    /// blocks.
    fn sum_contact_forces(&mut self, force: &mut [Vector], torque: &mut [Vector], dt: Real) -> Tally {
        let contacts = Contacts {
            particles: &self.particles,
            predicted: (&self.predicted_velocity, &self.predicted_spin),
            contact: &self.contact,
            material_count: self.material_count,
            dt,
        };
        let pairs = &self.pairs.pairs;
        let Layout { table, out, .. } = &mut self.scratch.pair_blocks;
        let (wall_out, wall_count) = (&self.scratch.wall_out, self.walls.len());
        let crossing_touched = &mut self.scratch.crossing_touched;
        resize_to_fit(crossing_touched, table.crossing.len(), false);
        // Round 1: the crossing pairs, into their slots, piece by piece.
        type Crossing<'w> = (SpringsMut<'w>, &'w mut [PairForces], &'w mut [bool]);
        in_blocks(
            0..table.pieces(),
            (self.pairs.springs.as_mut(), out.as_mut_slice(), crossing_touched.as_mut_slice()),
            &|(springs, out, touched): Crossing, first, middle| {
                let cut = table.piece_cut(first, middle);
                let (a, b) = springs.split_at(cut.interactions);
                let (out_a, out_b) = out.split_at_mut(cut.crossing);
                let (touched_a, touched_b) = touched.split_at_mut(cut.crossing);
                ((a, out_a, touched_a), (b, out_b, touched_b))
            },
            #[inline(always)]
            |p, (mut springs, out, touched): Crossing| {
                let start = table.piece_start(p);
                let mut touching = [0; CONTACT_CHUNK];
                let crossing = table.crossing[table.piece(p)].chunks(CONTACT_CHUNK);
                for ((listed, out), touched) in
                    crossing.zip(out.chunks_mut(CONTACT_CHUNK)).zip(touched.chunks_mut(CONTACT_CHUNK))
                {
                    out.fill(PairForces::default()); // the slots of pairs apart are read too
                    touched.fill(false);
                    let mut sink = |m: u8, _, forces: &PairForces| out[m as usize] = *forces;
                    for &m in contacts.evaluate_listed(pairs, listed, &mut springs, start, &mut touching, &mut sink) {
                        touched[m as usize] = true;
                    }
                }
            },
            |(), ()| (),
        );
        let crossing_touched: &[bool] = crossing_touched;

        // Round 2: every other pair, summed as it goes, then the walls.
        let out: &[PairForces] = out;
        type Columns<'w> = (SpringsMut<'w>, &'w mut [Vector], &'w mut [Vector]);
        in_blocks(
            0..table.blocks(),
            (self.pairs.springs.as_mut(), force, torque),
            &|(springs, force, torque): Columns, first, middle| {
                let cut = table.cut(first, middle);
                let (a, b) = springs.split_at(cut.interactions);
                let at = cut.particles;
                let ((force_a, force_b), (torque_a, torque_b)) = (force.split_at_mut(at), torque.split_at_mut(at));
                ((a, force_a, torque_a), (b, force_b, torque_b))
            },
            #[inline(always)]
            |b, (mut springs, force, torque): Columns| {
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
                        count += contacts
                            .evaluate_listed(pairs, run, &mut springs, start, &mut touching_buffer, &mut add)
                            .len();
                        continue;
                    }
                    let inside = list_inside(chunk.clone(), crossing, &mut listed);
                    let mut keep = |m: u8, _, forces: &PairForces| evaluated[m as usize] = *forces;
                    let touching =
                        contacts.evaluate_listed(pairs, inside, &mut springs, start, &mut touching_buffer, &mut keep);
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
            },
            Tally::combine,
        )
    }

    /// Bonds every pair whose overlap exceeds `-tolerance` now (MODEL.md section 4), with
    /// `material` read under `reading`; returns the number of bonds. Cohesion is activated once.
    pub fn activate_bonds(
        &mut self,
        material: &BondMaterial,
        reading: StiffnessReading,
        tolerance: Real,
    ) -> Result<usize, String> {
        if self.bonds.is_some() {
            return Err("cohesion is already active: bonds are created once".into());
        }
        // The work arrays are rebuilt below for the bonded state; dropping the contact-sized
        // ones first keeps them from adding to the memory peak of bonding.
        self.scratch = Scratch::default();
        let p = &self.particles;
        let mut pairs = Vec::new();
        linked_cell_pairs(&p.position, &p.radius, tolerance, &mut pairs);
        let ids = &self.ids;
        let sites = pairs.iter().map(|&[i, j]| {
            let (a, b) = (i as usize, j as usize);
            let overlap = p.radius[a] + p.radius[b] - (p.position[a] - p.position[b]).norm();
            BondSite { slots: (i, j), ids: (id_of(ids, a), id_of(ids, b)), overlap }
        });
        let store = material.create_bonds(sites)?;
        let count = store.len();
        self.bonds = Some(Bonds { store, material: material.clone(), reading, broken: Vec::new() });
        self.rebuild_bond_table();
        self.refresh_pairs();
        self.evaluate_forces();
        Ok(count)
    }

    /// The current forces of every intact bond, for output (evaluated without advancing it).
    pub fn bond_forces(&self) -> Vec<([Slot; 2], BondForces)> {
        let Some(bonds) = &self.bonds else {
            return Vec::new();
        };
        let p = &self.particles;
        (0..bonds.store.len())
            .filter(|&k| !bonds.store.is_broken(k))
            .filter_map(|k| {
                let (i, j) = bonds.store.pair(k);
                let (a, b) = (i as usize, j as usize);
                let geometry = sphere_sphere(p.position[a], p.radius[a], p.position[b], p.radius[b])?;
                let kinematics = geometry.kinematics(p.velocity[a], p.spin[a], p.velocity[b], p.spin[b]);
                let params = bonds.material.pair_parameters(bonds.reading, p.radius[a], p.radius[b]);
                let outcome = bond_single(&geometry, &kinematics, &params, &bonds.store.state(k), 0.0);
                outcome.forces().map(|f| ([Slot(i), Slot(j)], *f))
            })
            .collect()
    }

    /// The ids of the particles a selection takes, increasing.
    pub fn select(&self, selection: &Selection) -> Result<Vec<ParticleId>, String> {
        let p = &self.particles;
        let ids_where = |keep: &dyn Fn(usize) -> bool| {
            let mut ids: Vec<ParticleId> = (0..p.len()).filter(|&s| keep(s)).map(|s| id_of(&self.ids, s)).collect();
            ids.sort_unstable();
            ids
        };
        Ok(match selection {
            Selection::All => (0..p.len() as u32).map(ParticleId).collect(),
            Selection::Ids(ids) => {
                if let Some(bad) = ids.iter().find(|i| i.index() >= p.len()) {
                    return Err(format!(
                        "particle {bad} does not exist (ids run from 0 to {})",
                        p.len().saturating_sub(1)
                    ));
                }
                let mut chosen = ids.clone();
                chosen.sort_unstable();
                chosen.dedup();
                chosen
            }
            Selection::TouchingWall { wall, tolerance } => {
                let wall = self
                    .walls
                    .iter()
                    .find(|w| &w.name == wall)
                    .ok_or_else(|| format!("the wall `{wall}` is not part of the run"))?;
                ids_where(&|i| {
                    wall.shape.sphere_contact(p.position[i], p.radius[i]).is_some_and(|c| c.overlap > -tolerance)
                })
            }
            Selection::Group(name) => {
                self.group(name).ok_or_else(|| format!("no group `{name}` exists yet"))?.members.clone()
            }
            Selection::Region(region) => ids_where(&|i| region.contains(&p.position[i])),
            Selection::AllOf(parts) => {
                let mut chosen: Vec<ParticleId> = (0..p.len() as u32).map(ParticleId).collect();
                for part in parts {
                    let taken = self.select(part)?;
                    chosen.retain(|i| taken.binary_search(i).is_ok());
                }
                chosen
            }
        })
    }

    /// The slots of a group's members, in the order of their ids.
    fn member_slots<'a>(&'a self, group: &'a Group) -> impl Iterator<Item = usize> + 'a {
        group.members.iter().map(|&id| slot_of(&self.slots, id))
    }

    /// Makes (or replaces) the group `name` of `members` (increasing ids).
    pub fn assign_group(&mut self, name: &str, members: Vec<ParticleId>) {
        let p = &self.particles;
        let sum: Vector = members.iter().map(|&id| p.position[slot_of(&self.slots, id)]).sum();
        let reference_position = if members.is_empty() { Vector::zeros() } else { sum / members.len() as Real };
        self.groups.retain(|g| g.name != name);
        self.groups.push(Group { name: name.to_string(), members, reference_position });
    }

    /// The group called `name`.
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// Sets the motion of particles, e.g. a group's.
    pub fn set_motion(&mut self, members: &[ParticleId], motion: Motion) {
        self.finish_kick();
        for &id in members {
            let i = slot_of(&self.slots, id);
            self.particles.motion.set(i, motion);
            if let Some(v) = motion.prescribed_velocity() {
                self.particles.velocity[i] = v;
                self.particles.spin[i] = Vector::zeros();
            }
        }
    }

    /// The prescribed velocity of a group: that of its first member, if driven.
    pub fn group_velocity(&self, group: &Group) -> Option<Vector> {
        self.member_slots(group).next().and_then(|i| self.particles.motion[i].prescribed_velocity())
    }

    /// The pulling force of a group (MODEL.md section 6): minus the interaction forces on its
    /// members, plus their weight, `-sum(F_i) - sum(m_i) g` (N), summed in id order.
    pub fn group_force(&self, group: &Group) -> Vector {
        let p = &self.particles;
        self.member_slots(group).map(|i| -p.force[i] - p.mass[i] * self.gravity).sum()
    }

    /// Mean displacement of a group's members since it was made (m).
    pub fn group_displacement(&self, group: &Group) -> Vector {
        if group.members.is_empty() {
            return Vector::zeros();
        }
        let sum: Vector = self.member_slots(group).map(|i| self.particles.position[i]).sum();
        sum / group.members.len() as Real - group.reference_position
    }

    /// Takes the named walls out of the run.
    pub fn remove_walls(&mut self, names: &[String]) {
        let n = self.particles.len();
        let old = self.walls.len();
        let keep: Vec<bool> = self.walls.iter().map(|w| !names.contains(&w.name)).collect();
        let kept = keep.iter().filter(|k| **k).count();
        let mut histories = Vec::with_capacity(n * kept);
        for i in 0..n {
            for (w, keep) in keep.iter().enumerate() {
                if *keep {
                    histories.push(self.wall_histories[i * old + w]);
                }
            }
        }
        self.wall_histories = histories;
        self.walls.retain(|w| !names.contains(&w.name));
        self.evaluate_forces();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
