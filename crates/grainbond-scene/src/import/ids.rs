//! Giving a scene's particles their ids, source by source: imported ids kept, the others after
//! the largest id so far, and no id twice.

use crate::SceneError;
use crate::scene::{ParticleSource, Scene};
use grainbond_geom::ParticleId;
use std::collections::HashSet;

/// The ids given so far.
#[derive(Debug, Default)]
pub(crate) struct IdAssigner {
    /// The largest id given so far.
    largest: Option<u32>,
    /// The ids imported so far.
    imported: HashSet<u32>,
    /// The ranges `[start, end)` of the ids of the sources without ids so far.
    ranges: Vec<(u64, u64)>,
}

impl IdAssigner {
    /// Takes the imported id `id`; refused (with the reason) where it was given before.
    pub(crate) fn take(&mut self, id: ParticleId) -> Result<(), String> {
        let given = u64::from(id.0);
        if let Some((start, end)) = self.ranges.iter().find(|(start, end)| (*start..*end).contains(&given)) {
            return Err(format!(
                "id {id} is given twice: an earlier source without ids numbers its particles {start} to {}",
                end - 1
            ));
        }
        if !self.imported.insert(id.0) {
            return Err(format!("id {id} is given twice"));
        }
        self.largest = Some(self.largest.map_or(id.0, |m| m.max(id.0)));
        Ok(())
    }

    /// The first of `count` ids for a source without ids, after the largest so far; refused
    /// where they would run past `u32::MAX`.
    pub(crate) fn run(&mut self, count: u64) -> Result<u32, String> {
        let start = self.largest.map_or(0, |m| u64::from(m) + 1);
        let end = start.checked_add(count).filter(|&end| end <= u64::from(u32::MAX) + 1).ok_or_else(|| {
            format!("its {count} particles, numbered after id {start}, would take ids past {} (u32)", u32::MAX)
        })?;
        if count > 0 {
            self.ranges.push((start, end));
            self.largest = Some((end - 1) as u32);
        }
        Ok(start as u32)
    }

    /// Gives the ids of source `s` of `scene` (of `count` particles where it has no ids), each
    /// to `each` in the source's order.
    pub(crate) fn source(
        &mut self,
        scene: &Scene,
        s: usize,
        source: &ParticleSource,
        count: u64,
        mut each: impl FnMut(ParticleId),
    ) -> Result<(), SceneError> {
        let imported = match source {
            ParticleSource::Csv(c) => &c.imported.particles,
            ParticleSource::LammpsData(l) => &l.imported.particles,
            _ => {
                let start = self.run(count).map_err(|reason| scene.invalid(format!("particles[{s}]"), reason))?;
                for k in 0..count {
                    each(ParticleId(start + k as u32));
                }
                return Ok(());
            }
        };
        for (k, particle) in imported.iter().enumerate() {
            self.take(particle.id)
                .map_err(|reason| scene.invalid(format!("particles[{s}].imported.particles[{k}].id"), reason))?;
            each(particle.id);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sources_without_ids_continue_after_the_largest_and_duplicates_are_refused() {
        let mut ids = IdAssigner::default();
        assert_eq!(ids.run(3), Ok(0));
        assert_eq!(ids.take(ParticleId(10)), Ok(()));
        assert_eq!(ids.take(ParticleId(7)), Ok(()));
        assert_eq!(ids.run(2), Ok(11));
        assert_eq!(ids.take(ParticleId(7)), Err("id 7 is given twice".to_string()));
        let earlier = "id 12 is given twice: an earlier source without ids numbers its particles 11 to 12";
        assert_eq!(ids.take(ParticleId(12)), Err(earlier.to_string()));
        assert_eq!(ids.take(ParticleId(u32::MAX)), Ok(()));
        assert!(ids.run(1).is_err());
        assert_eq!(ids.run(0), Ok(0), "an empty source takes no id");
    }
}
