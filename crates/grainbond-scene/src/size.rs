//! How large a scene is before it is built: its particle count, every product and sum checked,
//! and an estimate of the memory a run of it takes, so that a packing too large for the machine
//! is refused before anything is allocated.

use crate::SceneError;
use crate::particles::ParticleInit;
use crate::scene::{ParticleSource, Scene, Stage};
use crate::validate::Fault;

/// The most particles a scene may hold: particle ids are `u32`.
const MAX_PARTICLES: u64 = u32::MAX as u64;

/// Bytes a particle takes in a running world without bonds: the engine's bench measured
/// 436 B a particle (peak resident memory over the count) for an unbonded lattice of 1e6.
const BYTES_PER_PARTICLE: u64 = 436;

/// Bytes a bond takes: the bench's bonded lattice of 1e6 measured 812 B a particle, at three
/// bonds a particle (a simple-cubic lattice), so (812 - 436) / 3, about 125 B a bond.
const BYTES_PER_BOND: u64 = 125;

/// Bonds a particle is counted with when a `Bond` stage runs: three, half the coordination
/// of six of a dense packing (or a simple-cubic lattice).
const BONDS_PER_PARTICLE: u64 = 3;

/// Bytes a particle's initial state takes while the world is built from it (held beside the
/// world's arrays until they are filled).
const BYTES_PER_INITIAL_STATE: u64 = std::mem::size_of::<ParticleInit>() as u64;

/// Bytes a sphere of a random packing takes while it is generated, beyond its initial state:
/// its centre and radius (32 B), its entry in the insertion grid (4 B) and up to two of the
/// grid's cells (48 B), its Morton key and the copy of its centre the ordering reads (40 B), and
/// the reordered copy (32 B).
const BYTES_PER_INSERTED_SPHERE: u64 = 156;

/// Refuses the lattice of source `s` of `counts` spheres a side, holding `count`
/// ([`ParticleSource::count`]), beyond [`MAX_PARTICLES`].
fn check_lattice((nx, ny, nz): (u32, u32, u32), count: Option<u64>, s: usize) -> Result<(), Fault> {
    match count {
        Some(n) if n <= MAX_PARTICLES => Ok(()),
        _ => Err(Fault {
            field: format!("particles[{s}].counts"),
            reason: format!(
                "the lattice holds {} particles ({nx} x {ny} x {nz}), more than the {MAX_PARTICLES} particle ids \
                 (u32) allow",
                count.map_or("more than 2^64".to_string(), |n| n.to_string())
            ),
        }),
    }
}

/// A byte count as people read it: `2.9 TB`, `24 GB`, `640 kB` (powers of 1000).
fn bytes(n: u64) -> String {
    let units = ["B", "kB", "MB", "GB", "TB", "PB", "EB"];
    let mut value = n as f64;
    let mut unit = 0;
    while value >= 999.5 && unit + 1 < units.len() {
        value /= 1000.0;
        unit += 1;
    }
    match value < 9.95 && unit > 0 {
        true => format!("{value:.1} {}", units[unit]),
        false => format!("{value:.0} {}", units[unit]),
    }
}

impl Scene {
    /// The number of particles the scene's sources give, every product (a lattice's
    /// `nx * ny * nz`) and sum computed without overflow. A total above `u32::MAX` (particle
    /// ids are `u32`) is refused, naming the source that takes it there (`particles[2].counts`).
    pub fn particle_count(&self) -> Result<u64, SceneError> {
        self.count_particles().map_err(|f| self.invalid(f.field, f.reason))
    }

    /// [`particle_count`](Self::particle_count), its refusal before the source is added.
    pub(crate) fn count_particles(&self) -> Result<u64, Fault> {
        let mut total: u64 = 0;
        for (s, source) in self.particles.iter().enumerate() {
            let count = source.count();
            let field = match source {
                ParticleSource::Explicit(_) => format!("particles[{s}]"),
                ParticleSource::Lattice(l) => {
                    check_lattice(l.counts, count, s)?;
                    format!("particles[{s}].counts")
                }
                _ => format!("particles[{s}].count"),
            };
            let sum = count.and_then(|n| total.checked_add(n)).filter(|&n| n <= MAX_PARTICLES);
            total = sum.ok_or_else(|| Fault {
                field,
                reason: format!(
                    "with its {} particles the scene holds more than the {MAX_PARTICLES} particle ids (u32) allow \
                     (the sources before it hold {total})",
                    count.map_or("uncountable".to_string(), |n| n.to_string())
                ),
            })?;
        }
        Ok(total)
    }

    /// An estimate of the memory (bytes) a run of the scene takes at its peak: it is not a
    /// measurement, and errs on the large side.
    ///
    /// Each particle counts 436 B (what the engine's bench measured for an unbonded lattice of
    /// 1e6 particles) plus its initial state while the world is built (120 B on 64-bit
    /// targets); when a `Bond` stage runs, three bonds a particle at 125 B each (the bench's
    /// bonded lattice measured 812 B a particle); each sphere of a random packing 156 B more
    /// while it is generated (its centre, grid entry and cells, Morton key and reordered copy).
    /// Refused as [`particle_count`](Self::particle_count) refuses.
    pub fn memory_estimate(&self) -> Result<u64, SceneError> {
        let total = self.particle_count()?;
        let inserted: u64 = self
            .particles
            .iter()
            .map(|source| match source {
                ParticleSource::Explicit(_)
                | ParticleSource::Lattice(_)
                | ParticleSource::Csv(_)
                | ParticleSource::LammpsData(_) => 0,
                ParticleSource::RandomBox(b) => u64::from(b.count),
                ParticleSource::RandomCylinder(c) => u64::from(c.count),
                ParticleSource::RandomAxisymmetric(a) => u64::from(a.count),
            })
            .sum();
        let bonds = match self.stages.iter().any(|s| matches!(s, Stage::Bond(_))) {
            true => BONDS_PER_PARTICLE * BYTES_PER_BOND,
            false => 0,
        };
        // At most u32::MAX particles at under 1 kB each, and as many inserted: no overflow.
        Ok(total * (BYTES_PER_PARTICLE + BYTES_PER_INITIAL_STATE + bonds) + inserted * BYTES_PER_INSERTED_SPHERE)
    }

    /// Refuses a scene whose [`memory_estimate`](Self::memory_estimate) exceeds
    /// `available_bytes` (the machine's memory), before anything is allocated: "this packing
    /// would need 2.9 TB (4294967295 particles at about 700 B each); the machine has 24 GB".
    pub fn check_memory(&self, available_bytes: u64) -> Result<(), SceneError> {
        let need = self.memory_estimate()?;
        if need <= available_bytes {
            return Ok(());
        }
        let count = self.particle_count()?;
        let each = need / count.max(1);
        Err(self.invalid(
            "particles",
            format!(
                "this packing would need {} ({count} particles at about {} each); the machine has {}",
                bytes(need),
                bytes(each),
                bytes(available_bytes)
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::bytes;

    #[test]
    fn byte_counts_read_in_powers_of_a_thousand() {
        assert_eq!(bytes(0), "0 B");
        assert_eq!(bytes(700), "700 B");
        assert_eq!(bytes(2_900_000_000_000), "2.9 TB");
        assert_eq!(bytes(24_000_000_000), "24 GB");
        assert_eq!(bytes(999_999), "1.0 MB");
        assert_eq!(bytes(u64::MAX), "18 EB");
    }
}
