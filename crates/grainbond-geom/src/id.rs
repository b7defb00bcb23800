//! Particle identities and storage slots, as distinct types so that no API can mix them up.
//!
//! A [`ParticleId`] is a particle's name in its scene: the name scene files, selections,
//! probes and outputs use, fixed for the whole run. A scene numbers its particles `0..N-1` in
//! the order of its sources, but for particles imported from a file, which keep the ids the file
//! gives (gaps allowed; the sources after them continue past the largest id). A [`Slot`] is where the particle is stored now; a driver may store the particles
//! again in another order (along a space-filling curve, say), which moves slots, never ids.
//!
//! ```
//! use grainbond_geom::{ParticleId, Slot};
//!
//! let id = ParticleId(7);
//! let slot = Slot(3);
//! assert_eq!(id.index(), 7);
//! assert_eq!(slot.index(), 3);
//! // A scene file writes an id as a plain number.
//! assert_eq!(id.to_string(), "7");
//! ```

use serde::{Deserialize, Serialize};
use std::fmt;

/// A particle's name in its scene: stable for the whole run, whatever the storage order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ParticleId(pub u32);

/// Where a particle is stored now: an index into the driver's particle arrays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Slot(pub u32);

impl ParticleId {
    /// The id as a number (an index into per-particle arrays only where the ids are `0..N-1`).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl Slot {
    /// The slot as an index into the particle arrays.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for ParticleId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}
