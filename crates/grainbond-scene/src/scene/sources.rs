//! Where a scene's particles come from: particles listed one by one, lattices and random
//! packings, and how each particle moves.

use super::Diameters;
use crate::import::{CsvSource, LammpsDataSource};
use grainbond_geom::math::{Real, Vector};
use serde::{Deserialize, Serialize};

/// One source of particles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ParticleSource {
    /// Particles listed one by one.
    Explicit(Vec<ParticleSpec>),
    /// A simple-cubic lattice.
    Lattice(LatticeSpec),
    /// Random non-overlapping spheres in a box.
    RandomBox(RandomBoxSpec),
    /// Random non-overlapping spheres in an upright cylinder (axis along z).
    RandomCylinder(RandomCylinderSpec),
    /// Random non-overlapping spheres in an upright solid of revolution (axis along z) with a
    /// piecewise-linear radius profile: cones, hourglasses, funnels.
    RandomAxisymmetric(RandomAxisymmetricSpec),
    /// Particles read from a CSV table, their ids kept (see [`CsvSource`]).
    Csv(CsvSource),
    /// Particles and bonds read from a LAMMPS data file, their ids kept (see
    /// [`LammpsDataSource`]).
    LammpsData(LammpsDataSource),
}

impl ParticleSource {
    /// How many particles the source gives (an imported source: those its file gave when the
    /// scene was read); `None` for a lattice whose count overflows `u64`.
    pub fn count(&self) -> Option<u64> {
        match self {
            ParticleSource::Explicit(list) => u64::try_from(list.len()).ok(),
            ParticleSource::Lattice(l) => {
                let (nx, ny, nz) = l.counts;
                u64::from(nx).checked_mul(u64::from(ny)).and_then(|n| n.checked_mul(u64::from(nz)))
            }
            ParticleSource::RandomBox(b) => Some(u64::from(b.count)),
            ParticleSource::RandomCylinder(c) => Some(u64::from(c.count)),
            ParticleSource::RandomAxisymmetric(a) => Some(u64::from(a.count)),
            ParticleSource::Csv(c) => u64::try_from(c.imported.particles.len()).ok(),
            ParticleSource::LammpsData(l) => u64::try_from(l.imported.particles.len()).ok(),
        }
    }
}

/// One particle given explicitly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    /// Centre (m).
    pub position: Vector,
    /// Radius (m).
    pub radius: Real,
    /// Material name.
    pub material: String,
    /// Initial velocity (m/s).
    #[serde(default = "Vector::zeros")]
    pub velocity: Vector,
    /// Initial angular velocity (rad/s).
    #[serde(default = "Vector::zeros")]
    pub spin: Vector,
    /// Free, fixed or driven.
    #[serde(default)]
    pub motion: MotionSpec,
}

/// A simple-cubic lattice of equal spheres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeSpec {
    /// Centre of the first sphere (m).
    pub origin: Vector,
    /// Centre-to-centre spacing (m).
    pub spacing: Real,
    /// Number of spheres along x, y and z.
    pub counts: (u32, u32, u32),
    /// Radius (m).
    pub radius: Real,
    /// Material name.
    pub material: String,
}

/// Random non-overlapping spheres in an axis-aligned box (sequential random insertion).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomBoxSpec {
    /// Lower corner of the region the spheres lie in entirely (m).
    pub min: Vector,
    /// Upper corner (m).
    pub max: Vector,
    /// Number of spheres.
    pub count: u32,
    /// Their diameters.
    pub diameters: Diameters,
    /// Material name.
    pub material: String,
    /// Random seed: the same seed gives the same packing.
    #[serde(default)]
    pub seed: u64,
}

/// Random non-overlapping spheres in an upright cylinder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomCylinderSpec {
    /// Centre of the cylinder's base (m).
    pub base: Vector,
    /// Radius of the region the spheres lie in entirely (m).
    pub radius: Real,
    /// Height (m).
    pub height: Real,
    /// Number of spheres.
    pub count: u32,
    /// Their diameters.
    pub diameters: Diameters,
    /// Material name.
    pub material: String,
    /// Random seed.
    #[serde(default)]
    pub seed: u64,
}

/// Random non-overlapping spheres inside an upright solid of revolution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomAxisymmetricSpec {
    /// The point of the axis where heights start (m).
    pub base: Vector,
    /// The radius profile: `(height above base, radius)` points (m), heights increasing; the
    /// radius is linear in between.
    pub profile: Vec<(Real, Real)>,
    /// Number of spheres.
    pub count: u32,
    /// Their diameters.
    pub diameters: Diameters,
    /// Material name.
    pub material: String,
    /// Random seed.
    #[serde(default)]
    pub seed: u64,
}

impl RandomAxisymmetricSpec {
    /// The smallest radius of the profile over heights `[lo, hi]`, or `None` outside it (or
    /// for a profile of fewer than two points).
    pub fn min_radius(&self, lo: Real, hi: Real) -> Option<Real> {
        let (first, last) = (self.profile.first()?.0, self.profile.last()?.0);
        if self.profile.len() < 2 || lo < first || hi > last {
            return None;
        }
        let at = |z: Real| {
            let k = self.profile.partition_point(|&(h, _)| h <= z).clamp(1, self.profile.len() - 1);
            let ((z0, r0), (z1, r1)) = (self.profile[k - 1], self.profile[k]);
            if z1 > z0 { r0 + (r1 - r0) * (z - z0) / (z1 - z0) } else { r0.min(r1) }
        };
        let inner = self.profile.iter().filter(|(h, _)| *h > lo && *h < hi).map(|(_, r)| *r);
        Some(inner.fold(at(lo).min(at(hi)), Real::min))
    }
}

/// How a particle moves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum MotionSpec {
    /// Under forces and gravity.
    #[default]
    Free,
    /// Held at rest.
    Fixed,
    /// At this velocity (m/s), without spin.
    Driven(Vector),
}
