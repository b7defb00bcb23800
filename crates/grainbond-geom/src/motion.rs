//! How a body moves.

use crate::math::Vector;
use serde::{Deserialize, Serialize};

/// The kinematic state of a particle (docs/model.md section 1): free, held at rest, or driven. It
/// lives here, below the integrator that acts on it, so that a scene can say how its particles
/// move without depending on the integrator.
///
/// ```
/// use grainbond_geom::{Motion, math::Vector};
/// assert_eq!(Motion::Free.prescribed_velocity(), None);
/// assert_eq!(Motion::Fixed.prescribed_velocity(), Some(Vector::zeros()));
/// assert_eq!(Motion::Driven(Vector::x()).prescribed_velocity(), Some(Vector::x()));
/// ```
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
