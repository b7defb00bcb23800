//! The walls of a World: their state, the wall pass (every particle's contacts with every
//! wall, into slots), the forces on the walls summed from those slots, and taking walls out.

pub use super::wall_motion::WallDrive;
use super::{World, id_of, resize_to_fit};
use crate::particles::Particles;
use grainbond_contact::{ContactHistory, PreparedMaterial, frictional_contact_over_step};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{PairForces, Wall};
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
    /// Translation velocity over the last step, as its drive set it (m/s).
    pub velocity: Vector,
    /// Force the particles exerted on it in the last evaluation (N).
    pub force: Vector,
    /// What sets its velocity each step (absent from older checkpoints: a constant velocity).
    #[serde(default)]
    pub drive: WallDrive,
    /// Its anchor (a plane's point, an axis origin) when the strain of the walls was last
    /// referred (m): at the start of the run and of each compression stage.
    #[serde(default)]
    pub reference: Vector,
}

/// Below this many items a parallel loop runs on one thread: splitting costs more.
const PARALLEL_GRAIN: usize = 512;

/// Clears the history of a pair that does not touch, writing only when it holds something.
fn forget(history: &mut ContactHistory) {
    if *history != ContactHistory::default() {
        *history = ContactHistory::default();
    }
}

/// What the wall contacts of every particle read.
#[derive(Clone, Copy)]
struct WallPass<'a> {
    particles: &'a Particles,
    /// The velocities and spins predicted at the end of the step.
    predicted: (&'a [Vector], &'a [Vector]),
    /// Contact materials of every material pair, `contact[a * material_count + b]`.
    contact: &'a [PreparedMaterial],
    material_count: usize,
    walls: &'a [WorldWall],
    dt: Real,
}

/// Evaluates particle `i`'s contacts with every wall into `outs` (zero where apart),
/// advancing their `histories`; returns how many touch.
fn particle_walls(pass: &WallPass, i: usize, histories: &mut [ContactHistory], outs: &mut [PairForces]) -> usize {
    let WallPass { particles: p, predicted: (v, w), contact, material_count, walls, dt } = *pass;
    let mut touching = 0;
    for ((wall, history), out) in walls.iter().zip(histories).zip(outs) {
        *out = PairForces::default();
        let geometry = match wall.shape.sphere_touching(p.position[i], p.radius[i]) {
            Some(g) => g,
            None => {
                forget(history);
                continue;
            }
        };
        let drift = geometry.kinematics(p.velocity[i], p.spin[i], wall.velocity, Vector::zeros());
        let current = geometry.kinematics(v[i], w[i], wall.velocity, Vector::zeros());
        let params =
            contact[p.material[i] * material_count + wall.material].pair_parameters(p.radius[i], None, p.mass[i]);
        let f = frictional_contact_over_step(&geometry, &drift, &current, &params, history, dt);
        *out = PairForces { force_i: f.force_i, torque_i: f.torque_i, torque_j: Vector::zeros() };
        touching += 1;
    }
    touching
}

impl World {
    /// Evaluates every particle's wall contacts into their slots; returns how many touch.
    pub(super) fn evaluate_walls(&mut self, dt: Real) -> usize {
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
        let pass = WallPass { particles: p, predicted: (v, w), contact, material_count, walls, dt };
        self.wall_histories
            .par_chunks_mut(wall_count)
            .zip(wall_out.par_chunks_mut(wall_count))
            .enumerate()
            .with_min_len(PARALLEL_GRAIN / 4)
            .map(|(i, (histories, outs))| particle_walls(&pass, i, histories, outs))
            .sum()
    }

    /// Sums the force on every wall from the wall pass's slots: minus the forces of the
    /// particles that push it.
    pub(super) fn sum_wall_forces(&mut self) {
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
