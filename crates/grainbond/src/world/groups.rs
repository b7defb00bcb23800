//! Groups and selections: the particles a scene's selection takes, named groups of them,
//! their motion, and what a group measures (pulling force, displacement).

use super::{World, id_of};
use crate::error::SelectionError;
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use grainbond_integrate::Motion;
use grainbond_scene::Selection;
use serde::{Deserialize, Serialize};

/// A named set of particles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Group {
    /// Its name in the scene.
    pub name: String,
    /// Member particle ids, increasing.
    pub members: Vec<ParticleId>,
    /// Mean position of the members when the group was made (m).
    pub reference_position: Vector,
    /// Each member's position when the group was made, in the order of `members` (m); absent
    /// from older checkpoints, whose groups then measure no strain.
    #[serde(default)]
    pub reference_positions: Vec<Vector>,
}

impl World {
    /// The ids of the particles a selection takes, increasing; refused where it names a
    /// particle, wall or group the run does not have.
    pub fn select(&self, selection: &Selection) -> Result<Vec<ParticleId>, SelectionError> {
        let p = &self.particles;
        let ids_where = |keep: &dyn Fn(usize) -> bool| {
            let mut ids: Vec<ParticleId> = (0..p.len()).filter(|&s| keep(s)).map(|s| id_of(&self.ids, s)).collect();
            ids.sort_unstable();
            ids
        };
        Ok(match selection {
            Selection::All => self.particle_ids().collect(),
            Selection::Ids(ids) => {
                if let Some(&id) = ids.iter().find(|&&i| self.slot(i).is_none()) {
                    return Err(self.unknown_particle(id));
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
                    .ok_or_else(|| SelectionError::UnknownWall(wall.clone()))?;
                ids_where(&|i| {
                    wall.shape.sphere_contact(p.position[i], p.radius[i]).is_some_and(|c| c.overlap > -tolerance)
                })
            }
            Selection::Group(name) => {
                self.group(name).ok_or_else(|| SelectionError::UnknownGroup(name.clone()))?.members.clone()
            }
            Selection::Region(region) => ids_where(&|i| region.contains(&p.position[i])),
            Selection::AllOf(parts) => {
                let mut chosen: Vec<ParticleId> = self.particle_ids().collect();
                for part in parts {
                    let taken = self.select(part)?;
                    chosen.retain(|i| taken.binary_search(i).is_ok());
                }
                chosen
            }
        })
    }

    /// The slots of a group's members, in the order of their ids.
    pub(super) fn member_slots<'a>(&'a self, group: &'a Group) -> impl Iterator<Item = usize> + 'a {
        group.members.iter().map(|&id| self.slot_index(id))
    }

    /// Makes (or replaces) the group `name` of `members` (increasing ids).
    pub fn assign_group(&mut self, name: &str, members: Vec<ParticleId>) {
        let p = &self.particles;
        let reference_positions: Vec<Vector> = members.iter().map(|&id| p.position[self.slot_index(id)]).collect();
        let sum: Vector = reference_positions.iter().sum();
        let reference_position = if members.is_empty() { Vector::zeros() } else { sum / members.len() as Real };
        self.groups.retain(|g| g.name != name);
        self.groups.push(Group { name: name.to_string(), members, reference_position, reference_positions });
    }

    /// The group called `name`.
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// Sets the motion of particles, e.g. a group's.
    pub fn set_motion(&mut self, members: &[ParticleId], motion: Motion) {
        self.finish_kick();
        for &id in members {
            let i = self.slot_index(id);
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

    /// The pulling force of a group (docs/model.md section 6): minus the interaction forces on its
    /// members, plus their weight, `-sum(F_i) - sum(m_i) g` (N), summed in id order.
    pub fn group_force(&self, group: &Group) -> Vector {
        let (p, g) = (&self.particles, self.applied_gravity());
        self.member_slots(group).map(|i| -p.force[i] - p.mass[i] * g).sum()
    }

    /// The best-fit strain of a group's members since it was made, compression positive: the
    /// symmetric part of the displacement gradient `G` that minimises
    /// `sum |u_k - u_mean - G (X_k - X_mean)|^2` over their displacements `u_k` from their
    /// reference positions `X_k`, `G = (sum u' X'^T)(sum X' X'^T)^-1`. `None` where the
    /// reference positions span less than a volume (fewer than four members, or all in a plane).
    pub fn group_strain(&self, group: &Group) -> Option<nalgebra::Matrix3<Real>> {
        let reference = &group.reference_positions;
        if reference.len() != group.members.len() || reference.len() < 4 {
            return None;
        }
        let now: Vec<Vector> = self.member_slots(group).map(|i| self.particles.position[i]).collect();
        let count = reference.len() as Real;
        let x_mean: Vector = reference.iter().sum::<Vector>() / count;
        let u_mean: Vector = now.iter().zip(reference).map(|(x, x0)| x - x0).sum::<Vector>() / count;
        let (mut ux, mut xx) = (nalgebra::Matrix3::zeros(), nalgebra::Matrix3::zeros());
        for (x, x0) in now.iter().zip(reference) {
            let (u, r) = (x - x0 - u_mean, x0 - x_mean);
            ux += u * r.transpose();
            xx += r * r.transpose();
        }
        // A spread below a millionth of the largest direction's is taken as flat.
        let eigen = xx.symmetric_eigenvalues();
        if eigen.min() <= 1e-12 * eigen.max() {
            return None;
        }
        let gradient = ux * xx.try_inverse()?;
        Some((gradient + gradient.transpose()).map(|x| 0.0 - x) / 2.0)
    }

    /// Mean displacement of a group's members since it was made (m).
    pub fn group_displacement(&self, group: &Group) -> Vector {
        if group.members.is_empty() {
            return Vector::zeros();
        }
        let sum: Vector = self.member_slots(group).map(|i| self.particles.position[i]).sum();
        sum / group.members.len() as Real - group.reference_position
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_scene::Scene;

    /// Two beads on a floor, no group made.
    fn two_beads() -> World {
        let scene = Scene::from_ron(
            r#"Scene(
            name: "two beads",
            materials: { "glass": (density: 2600.0) },
            particles: [Explicit([
                (position: (0.0, 0.0, 0.002), radius: 0.002, material: "glass"),
                (position: (0.0, 0.0, 0.006), radius: 0.002, material: "glass"),
            ])],
            walls: { "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") },
            time_step: Fixed(1e-6),
            stages: [Run((duration: 1e-6))],
        )"#,
            "two.ron",
        )
        .unwrap();
        World::build(&scene).unwrap()
    }

    #[test]
    fn refused_selections_read_as_they_name_what_is_missing() {
        let world = two_beads();
        let refusal = |selection: Selection| world.select(&selection).unwrap_err().to_string();
        assert_eq!(
            refusal(Selection::Ids(vec![ParticleId(0), ParticleId(5)])),
            "particle 5 does not exist (ids run from 0 to 1)"
        );
        let roof = Selection::TouchingWall { wall: "roof".into(), tolerance: 0.0 };
        assert_eq!(refusal(roof), "the wall `roof` is not part of the run");
        assert_eq!(refusal(Selection::Group("top".into())), "no group `top` exists yet");
        let nested = Selection::AllOf(vec![Selection::All, Selection::Group("top".into())]);
        assert_eq!(world.select(&nested), Err(SelectionError::UnknownGroup("top".into())));
        let floor = Selection::TouchingWall { wall: "floor".into(), tolerance: 1e-9 };
        assert_eq!(world.select(&floor).unwrap(), [ParticleId(0)]);
    }
}
