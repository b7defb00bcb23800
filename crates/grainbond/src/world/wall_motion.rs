//! How the walls move each step: at a constant velocity, along a ramp, or by a servo that holds
//! the force or stress the particles exert on a plane (docs/model.md section 6, "Servo walls");
//! and what the walls measure: normal force, stress over an area, gaps and strain.

use super::World;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{ParticleId, Wall};
use grainbond_scene::{ServoSpec, ServoTarget, WallArea, WallMotion};
use serde::{Deserialize, Serialize};

/// What sets a wall's velocity each step.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum WallDrive {
    /// The wall keeps its velocity.
    #[default]
    Constant,
    /// The wall moves at its velocity until it has covered `remaining` (m), then rests.
    Ramp {
        /// The displacement still to cover (m).
        remaining: Vector,
    },
    /// A servo on the wall's normal force.
    Servo(ServoSpec),
}

/// The unit normal of a plane wall, pointing to the particles' side; `None` for a curved wall.
fn plane_normal(shape: &Wall) -> Option<Vector> {
    match shape {
        Wall::Plane(plane) => Some(plane.normal),
        _ => None,
    }
}

/// How the particles touching a wall answer its motion along its normal `n`.
#[derive(Clone, Copy, Default)]
struct ContactResponse {
    /// The summed normal contact stiffness `K` (N/m).
    stiffness: Real,
    /// The summed normal contact damping `Gamma` (N s/m).
    damping: Real,
    /// `sum_i k_n,i (v_i . n)` (N/s).
    stiffness_speed: Real,
}

impl ContactResponse {
    /// The stiffness-weighted mean speed of the particles along `n`, `v_c` (m/s): a wall moving
    /// at it keeps the force of its contacts' springs.
    fn contacts_speed(&self) -> Real {
        self.stiffness_speed / self.stiffness
    }
}

impl World {
    /// Moves every wall by one step as its drive says (the particles' positions are those at
    /// the start of the step, the walls' forces those of the last evaluation).
    pub(super) fn drive_walls(&mut self) {
        let dt = self.dt;
        for w in 0..self.walls.len() {
            let velocity = match &self.walls[w].drive {
                WallDrive::Constant => None,
                WallDrive::Ramp { remaining } => {
                    let remaining = *remaining;
                    let wall = &mut self.walls[w];
                    let step = wall.velocity * dt;
                    // The last step covers exactly what remains, so a ramp ends where it said.
                    if remaining.norm() <= step.norm() {
                        wall.shape.translate(remaining);
                        wall.velocity = Vector::zeros();
                        wall.drive = WallDrive::Constant;
                    } else {
                        wall.shape.translate(step);
                        wall.drive = WallDrive::Ramp { remaining: remaining - step };
                    }
                    continue;
                }
                WallDrive::Servo(servo) => Some(self.servo_velocity(w, servo)),
            };
            let wall = &mut self.walls[w];
            if let Some(v) = velocity {
                wall.velocity = v;
            }
            wall.shape.translate(wall.velocity * dt);
        }
    }

    /// The velocity the servo of wall `w` gives it this step.
    fn servo_velocity(&self, w: usize, servo: &ServoSpec) -> Vector {
        let wall = &self.walls[w];
        let Some(normal) = plane_normal(&wall.shape) else { return Vector::zeros() };
        let target = match &servo.target {
            ServoTarget::Force(f) => *f,
            ServoTarget::Stress { stress, area } => stress * self.wall_area(area).unwrap_or(0.0),
        };
        // Moving with its contacts (`v_c`) keeps the wall's force; an advance `v dt` beyond
        // them raises it by `K v dt` through the springs and by `Gamma v` through the dashpots
        // at once: both are in the correction's gain.
        let response = self.wall_contact_response(w, normal);
        let speed = if response.stiffness > 0.0 {
            let correction =
                servo.gain * (target - self.wall_normal_force(w)) / (response.stiffness * self.dt + response.damping);
            (response.contacts_speed() + correction).clamp(-servo.max_speed, servo.max_speed)
        } else {
            servo.max_speed
        };
        normal * speed
    }

    /// How the particles touching wall `w` (of unit normal `normal`) answer it, summed in slot
    /// order (the slots are the same on any number of threads and after a restart).
    fn wall_contact_response(&self, w: usize, normal: Vector) -> ContactResponse {
        let (p, wall) = (&self.particles, &self.walls[w]);
        (0..p.len())
            .filter(|&i| wall.shape.sphere_touching(p.position[i], p.radius[i]).is_some())
            .map(|i| {
                let material = &self.contact[p.material[i] * self.material_count + wall.material];
                let params = material.pair_parameters(p.radius[i], None, p.mass[i]);
                ContactResponse {
                    stiffness: params.k_n,
                    damping: params.gamma_n,
                    stiffness_speed: params.k_n * p.velocity[i].dot(&normal),
                }
            })
            .fold(ContactResponse::default(), |sum, c| ContactResponse {
                stiffness: sum.stiffness + c.stiffness,
                damping: sum.damping + c.damping,
                stiffness_speed: sum.stiffness_speed + c.stiffness_speed,
            })
    }

    /// Sets how the wall named `name` moves from now on; false if there is no such wall.
    pub fn set_wall_motion(&mut self, name: &str, motion: &WallMotion) -> bool {
        let Some(wall) = self.walls.iter_mut().find(|w| w.name == name) else { return false };
        match motion {
            WallMotion::Velocity(v) => {
                wall.velocity = *v;
                wall.drive = WallDrive::Constant;
            }
            WallMotion::Ramp { displacement, duration } => {
                wall.velocity = displacement / *duration;
                wall.drive = WallDrive::Ramp { remaining: *displacement };
            }
            WallMotion::Servo(servo) => {
                wall.velocity = Vector::zeros();
                wall.drive = WallDrive::Servo(servo.clone());
            }
        }
        true
    }

    /// Moves the plane wall named `name` along its normal until it stands `gap` from the
    /// nearest surface of `members` on its side, and stops it; returns how far it moved (m),
    /// `None` for no such plane or no members.
    pub fn place_wall(&mut self, name: &str, members: &[ParticleId], gap: Real) -> Option<Real> {
        let w = self.walls.iter().position(|w| w.name == name)?;
        let normal = plane_normal(&self.walls[w].shape)?;
        let p = &self.particles;
        let nearest = members
            .iter()
            .map(|&id| self.slot_index(id))
            .map(|i| {
                self.walls[w].shape.sphere_contact(p.position[i], p.radius[i]).map_or(Real::INFINITY, |g| -g.overlap)
            })
            .fold(Real::INFINITY, Real::min);
        if !nearest.is_finite() {
            return None;
        }
        let advance = nearest - gap;
        let wall = &mut self.walls[w];
        wall.shape.translate(normal * advance);
        wall.velocity = Vector::zeros();
        wall.drive = WallDrive::Constant;
        self.evaluate_forces();
        Some(advance)
    }

    /// The wall named `name`.
    pub fn wall(&self, name: &str) -> Option<&crate::world::WorldWall> {
        self.walls.iter().find(|w| w.name == name)
    }

    /// The compressive normal force the particles exert on plane wall `w` (N): minus the
    /// force on it along its normal; 0 for a curved wall.
    pub fn wall_normal_force(&self, w: usize) -> Real {
        let wall = &self.walls[w];
        // `0 - x` rather than `-x`: a wall no particle touches reads 0, not -0.
        plane_normal(&wall.shape).map_or(0.0, |n| 0.0 - wall.force.dot(&n))
    }

    /// The gap between two plane walls along the first one's normal (m), as they stand now or,
    /// with `referred`, as they stood when the strain was last referred.
    pub fn wall_gap(&self, a: &str, b: &str, referred: bool) -> Option<Real> {
        let (a, b) = (self.wall(a)?, self.wall(b)?);
        let normal = plane_normal(&a.shape)?;
        let (pa, pb) = if referred { (a.reference, b.reference) } else { (a.shape.anchor(), b.shape.anchor()) };
        Some((pb - pa).dot(&normal).abs())
    }

    /// The area `area` stands for now (m^2); `None` where it names a wall the run lacks.
    pub fn wall_area(&self, area: &WallArea) -> Option<Real> {
        match area {
            WallArea::Fixed(a) => Some(*a),
            WallArea::Disc(d) => Some(std::f64::consts::PI / 4.0 * d * d),
            WallArea::Between([a, b, c, d]) => Some(self.wall_gap(a, b, false)? * self.wall_gap(c, d, false)?),
        }
    }

    /// The normal stress the particles exert on the plane wall `name` over `area` (Pa,
    /// compression positive); `None` where a wall is missing.
    pub fn wall_stress(&self, name: &str, area: &WallArea) -> Option<Real> {
        let w = self.walls.iter().position(|w| w.name == name)?;
        Some(self.wall_normal_force(w) / self.wall_area(area)?)
    }

    /// The axial strain between two plane walls since the strain was last referred: the
    /// relative shortening of their gap, compression positive.
    pub fn wall_strain(&self, a: &str, b: &str) -> Option<Real> {
        Some(1.0 - self.wall_gap(a, b, false)? / self.wall_gap(a, b, true)?)
    }

    /// Refers the walls' strain to where they stand now.
    pub fn refer_wall_strain(&mut self) {
        for wall in &mut self.walls {
            wall.reference = wall.shape.anchor();
        }
    }
}
