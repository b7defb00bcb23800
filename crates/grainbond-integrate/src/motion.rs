//! How the particles move: the motion of each, as the kernels read it.

// `Motion` lives in `grainbond-geom`, so that a scene can name it without the integrator;
// re-exported here, so that every path to it keeps working.
pub use grainbond_geom::Motion;
use serde::{Deserialize, Serialize};

/// The motion of every particle, with a byte a particle that says whether it is free: the
/// kernels read that (four particles in four bytes) and the motion itself only for the fixed
/// and driven ones, where a [`Motion`] takes 32 bytes. Indexed like a slice of [`Motion`], and
/// serialised as one.
///
/// ```
/// use grainbond_integrate::{Motion, Motions};
/// let mut motions = Motions::from(vec![Motion::Free; 3]);
/// motions.set(1, Motion::Fixed);
/// assert_eq!(motions[1], Motion::Fixed);
/// assert_eq!(motions.iter().filter(|m| **m == Motion::Free).count(), 2);
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(from = "Vec<Motion>", into = "Vec<Motion>")]
pub struct Motions {
    motion: Vec<Motion>,
    free: Vec<bool>,
}

impl Motions {
    /// Sets the motion of particle `i`.
    pub fn set(&mut self, i: usize, motion: Motion) {
        self.motion[i] = motion;
        self.free[i] = motion == Motion::Free;
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.motion.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.motion.is_empty()
    }

    /// Every particle's motion, in order.
    pub fn iter(&self) -> std::slice::Iter<'_, Motion> {
        self.motion.iter()
    }

    /// The motions and free flags, as the kernels read them.
    pub(crate) fn columns(&self) -> (&[Motion], &[bool]) {
        (&self.motion, &self.free)
    }
}

impl From<Vec<Motion>> for Motions {
    fn from(motion: Vec<Motion>) -> Self {
        let free = motion.iter().map(|m| *m == Motion::Free).collect();
        Motions { motion, free }
    }
}

impl From<Motions> for Vec<Motion> {
    fn from(motions: Motions) -> Self {
        motions.motion
    }
}

impl FromIterator<Motion> for Motions {
    fn from_iter<I: IntoIterator<Item = Motion>>(motion: I) -> Self {
        Motions::from(motion.into_iter().collect::<Vec<_>>())
    }
}

impl std::ops::Index<usize> for Motions {
    type Output = Motion;
    fn index(&self, i: usize) -> &Motion {
        &self.motion[i]
    }
}
