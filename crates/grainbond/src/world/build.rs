//! Building a World from a scene: its particles, walls and contact materials, the neighbour
//! list and pairs of the first configuration, its time step and first forces.

use super::{IdIndex, Scratch, World, WorldWall, wall_motion::WallDrive};
use crate::error::RunError;
use crate::mixing::mix;
use crate::pairs::PairList;
use crate::particles::Particles;
use grainbond_contact::{ContactHistory, ContactMaterial, PreparedMaterial};
use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::Damping;
use grainbond_neighbor::VerletList;
use grainbond_scene::Scene;

/// The contact materials of every pair of the scene's materials, `[a * n + b]`, and `n`.
pub(super) fn contact_table(scene: &Scene) -> (Vec<PreparedMaterial>, usize) {
    let materials: Vec<&ContactMaterial> = scene.materials.values().map(|m| &m.contact).collect();
    let n = materials.len();
    let table = (0..n * n).map(|k| PreparedMaterial::new(mix(materials[k / n], materials[k % n]))).collect();
    (table, n)
}

impl World {
    /// Builds the world of a scene and judges its run ([`World::check_run`]): the time step
    /// against the stability limit, the number of steps, the coordinates' resolution.
    pub fn from_scene(scene: &Scene) -> Result<World, RunError> {
        let world = Self::build(scene)?;
        world.check_run(scene, 0)?;
        Ok(world)
    }

    /// Builds the world of a scene, with the time step it asks for, without judging it; a
    /// scene whose estimated memory exceeds the machine's is refused before anything is
    /// allocated. The groups its imported particles name are made, in the order they first
    /// appear, as Assign stages would make them.
    pub fn build(scene: &Scene) -> Result<World, RunError> {
        if let Some(memory) = crate::machine::memory() {
            scene.check_memory(memory)?;
        }
        let init = scene.build_particles()?;
        let mut ids = scene.particle_ids()?;
        if ids.iter().enumerate().all(|(k, id)| id.index() == k) {
            ids = Vec::new();
        }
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
                    drive: WallDrive::Constant,
                    reference: w.shape.anchor(),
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
            index: IdIndex::new(&ids),
            ids,
            damping: Damping::default(),
            kick_pending: false,
            holding_bonds: false,
            tangent_pattern: None,
            ghosts: Vec::new(),
            mass_scale: 1.0,
        };
        for (name, members) in scene.imported_groups() {
            world.assign_group(&name, members);
        }
        world.update_neighbors(None);
        world.dt = world.time_step_for(scene);
        world.evaluate_forces();
        Ok(world)
    }
}
