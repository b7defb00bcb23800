//! The per-body arrays a pair kernel reads.

use crate::math::{Real, Vector};

/// Read access to the state of every body that pair kernels need, one slice per property
/// (index `i` of each belongs to body `i`), so a kernel over thousands of pairs takes one
/// accessor instead of a particle type it would have to know.
///
/// Velocity Verlet tells apart two velocities of a step: the `drift` ones moved the bodies
/// during the step (they stretch incremental springs), the `current` ones are those at its
/// end (they drive dashpots). A kernel evaluated at rest passes the same slices for both.
#[derive(Clone, Copy, Debug)]
pub struct Bodies<'a> {
    /// Centres (m).
    pub position: &'a [Vector],
    /// Radii (m).
    pub radius: &'a [Real],
    /// Velocities that moved the bodies during the step (m/s).
    pub drift_velocity: &'a [Vector],
    /// Angular velocities that turned them during the step (rad/s).
    pub drift_spin: &'a [Vector],
    /// Velocities at the end of the step (m/s).
    pub velocity: &'a [Vector],
    /// Angular velocities at the end of the step (rad/s).
    pub spin: &'a [Vector],
}

impl Bodies<'_> {
    /// The same bodies with every slice cut to the length of `position`, so that one bounds
    /// check of an index serves them all; panics where one is shorter.
    #[inline(always)]
    pub fn cut(self) -> Self {
        let n = self.position.len();
        Bodies {
            position: self.position,
            radius: &self.radius[..n],
            drift_velocity: &self.drift_velocity[..n],
            drift_spin: &self.drift_spin[..n],
            velocity: &self.velocity[..n],
            spin: &self.spin[..n],
        }
    }
}
