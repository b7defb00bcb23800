//! How a particle moves.

use grainbond_geom::math::Vector;
use serde::{Deserialize, Serialize};

/// The kinematic state of a particle (MODEL.md section 1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Motion {
    /// Moves under the forces on it and gravity.
    #[default]
    Free,
    /// Held at rest: zero velocity and spin.
    Fixed,
    /// Moves at a prescribed velocity (m/s) without spinning.
    Driven(Vector),
}

impl Motion {
    /// The prescribed velocity, or `None` for a free particle.
    pub fn prescribed_velocity(&self) -> Option<Vector> {
        match self {
            Motion::Free => None,
            Motion::Fixed => Some(Vector::zeros()),
            Motion::Driven(velocity) => Some(*velocity),
        }
    }
}
