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

    /// Asks the processor to fetch body `i`'s state into the cache, for a kernel that will read
    /// it a little later at an index the hardware cannot guess. Changes no result; does
    /// nothing where `i` is out of range.
    #[inline(always)]
    pub fn prefetch(&self, i: usize) {
        if i < self.position.len() {
            prefetch(&self.position[i]);
            prefetch(&self.radius[i]);
            prefetch(&self.drift_velocity[i]);
            prefetch(&self.drift_spin[i]);
            prefetch(&self.velocity[i]);
            prefetch(&self.spin[i]);
        }
    }
}

/// A hint to bring the cache line of `value` in.
#[inline(always)]
fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch of a valid reference reads nothing the program sees and cannot fault.
    unsafe {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>((value as *const T).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}
