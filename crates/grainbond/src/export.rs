//! Exporting a scene's bonded state (`grainbond export`): the world after the scene's stages up
//! to and including its `Bond` stage, written as the CSV tables grainbond's importers read
//! (`particles.csv`, `bonds.csv`: export then import gives the same positions to the bit and the
//! same bonds) or as a LAMMPS data file and input script ([`lammps`], [`script`]).

pub mod lammps;
pub mod script;

use crate::error::RunError;
use crate::run::dry_run;
use crate::{RunControl, World};
use grainbond_geom::{ParticleId, Slot};
use grainbond_scene::{ImportedParticle, MotionSpec, Scene, Stage, bond_list_csv, packing_csv};
use std::path::Path;

/// Why a world cannot be exported, in words.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ExportError(pub String);

impl From<String> for ExportError {
    fn from(reason: String) -> Self {
        ExportError(reason)
    }
}

impl From<&str> for ExportError {
    fn from(reason: &str) -> Self {
        ExportError(reason.to_string())
    }
}

impl From<std::fmt::Error> for ExportError {
    fn from(_: std::fmt::Error) -> Self {
        ExportError("cannot format the exported text".to_string())
    }
}

/// The result of an export step.
pub type Result<T> = std::result::Result<T, ExportError>;

/// The world of `scene` after its stages up to and including its first `Bond` stage (all of
/// them dry: nothing is written), as `grainbond check` runs them; the world as built where the
/// scene has no `Bond` stage.
pub fn bonded_state(scene: &Scene) -> std::result::Result<World, RunError> {
    let world = World::from_scene(scene)?;
    let Some(bond) = scene.stages.iter().position(|s| matches!(s, Stage::Bond(_))) else {
        return Ok(world);
    };
    let (world, result) = dry_run(scene, world, &RunControl::default(), bond + 1)?;
    result.map(|()| world)
}

/// The particles of `world` as the CSV importer reads them, in increasing id order (material
/// names from `scene`), and its intact bonds as pairs of ids, the smaller first, sorted. A
/// particle in more than one group, or driven, is refused: the table has one group column and
/// free or fixed motion.
pub fn packing(world: &World, scene: &Scene) -> Result<(Vec<ImportedParticle>, Vec<[ParticleId; 2]>)> {
    let names = scene.material_names();
    let p = &world.particles;
    let mut particles = Vec::with_capacity(p.len());
    for id in world.particle_ids() {
        let s = world.slot_index(id);
        let mut groups = world.groups.iter().filter(|g| g.members.binary_search(&id).is_ok());
        let group = groups.next().map(|g| g.name.clone());
        if let Some(other) = groups.next() {
            return Err(format!(
                "particle {id} is in the groups `{}` and `{}`: the table's group column holds one",
                group.unwrap_or_default(),
                other.name
            )
            .into());
        }
        let motion = match p.motion[s] {
            grainbond_integrate::Motion::Free => MotionSpec::Free,
            grainbond_integrate::Motion::Fixed => MotionSpec::Fixed,
            grainbond_integrate::Motion::Driven(_) => {
                return Err(format!("particle {id} is driven: the table's motion is free or fixed").into());
            }
        };
        particles.push(ImportedParticle {
            id,
            position: p.position[s],
            radius: p.radius[s],
            material: names.get(p.material[s]).map_or_else(String::new, |n| n.to_string()),
            group,
            motion,
            velocity: grainbond_geom::math::Vector::zeros(),
            spin: grainbond_geom::math::Vector::zeros(),
        });
    }
    let mut bonds = Vec::new();
    if let Some(b) = &world.bonds {
        for k in (0..b.store.len()).filter(|&k| !b.store.is_broken(k)) {
            let (i, j) = b.store.pair(k);
            let (i, j) = (world.id(Slot(i)), world.id(Slot(j)));
            bonds.push([i.min(j), i.max(j)]);
        }
    }
    bonds.sort_unstable();
    Ok((particles, bonds))
}

/// Writes `particles.csv` and `bonds.csv` of `world` into `dir` (made if missing), atomically.
pub fn write_csv(world: &World, scene: &Scene, dir: &Path) -> std::result::Result<(), RunError> {
    let (particles, bonds) = packing(world, scene).map_err(|e| RunError::Export(e.0))?;
    let table = packing_csv(&particles).map_err(RunError::Export)?;
    write_files(dir, &[("particles.csv", &table), ("bonds.csv", &bond_list_csv(&bonds))])
}

/// Writes each `(name, text)` into `dir` (made if missing), atomically.
pub(crate) fn write_files(dir: &Path, files: &[(&str, &str)]) -> std::result::Result<(), RunError> {
    std::fs::create_dir_all(dir).map_err(|source| grainbond_io::IoError::Io { path: dir.to_path_buf(), source })?;
    for (name, text) in files {
        grainbond_io::write_atomically(&dir.join(name), |out| out.write_all(text.as_bytes()))?;
    }
    Ok(())
}
