//! Packings made elsewhere: particles (and bonds) read from files a scene names, a CSV table
//! (`Csv`) or a LAMMPS data file (`LammpsData`), and bonds listed in a CSV file (the `Bond`
//! stage's `pairs`).
//!
//! A scene file names the file; reading the scene ([`Scene::from_file`], [`Scene::from_ron_in`])
//! reads it, relative to the scene file's folder, into the source's `imported` field, which a
//! checkpoint then carries: a resumed run does not read the file again. Every row is checked as
//! it is read, the refusal naming the file, the line, the column and the value.
//!
//! **Particle ids.** A [`ParticleId`] is a particle's name in its scene. Imported particles
//! keep the ids their file gives (gaps allowed); the particles of a source without ids (listed,
//! lattices, packings) take the ids after the largest id of the sources before it, so a scene
//! without imported ids numbers its particles `0..N-1` in source order, as before. An id given
//! twice is refused, naming the file, the line and the id.

mod csv;
mod ids;
mod lammps;

pub use csv::{PACKING_COLUMNS, bond_list_csv, packing_csv};
pub(crate) use ids::IdAssigner;

use crate::SceneError;
use crate::scene::{BondStage, MotionSpec, ParticleSource, Scene, Stage};
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashSet};
use std::path::Path;

/// Particles read from a CSV table: `Csv((file: "packing.csv", material: "glass"))`.
///
/// The file's first line that is not blank nor a comment (`#` to the end of the line) is its
/// header, naming its columns in any order: `id`, `x`, `y`, `z` (centre, m), `radius` (m),
/// and optionally `material` (a material's name; empty: the source's `material`), `group` (a
/// group the particle belongs to from the start of the run, as if an `Assign` stage had made
/// it; empty: none) and `motion` (`free` or `fixed`; empty: free). `grainbond export --csv`
/// writes this format. Units SI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CsvSource {
    /// The file, relative to the folder of the scene file (required).
    pub file: String,
    /// The material of rows that name none (required; a material of the scene).
    pub material: String,
    /// What the file held when the scene was read; a scene file leaves it out (reading the scene
    /// fills it from `file`), a checkpoint carries it.
    #[serde(default, skip_serializing_if = "Imported::is_empty")]
    pub imported: Imported,
}

/// Particles, and bonds, read from a LAMMPS data file (`read_data` format):
/// `LammpsData((file: "sample.data", material: "glass"))`.
///
/// The `Atoms` section's style comment tells its columns: `Atoms # sphere` (`atom-ID atom-type
/// diameter density x y z`) or `Atoms # bpm/sphere` (`atom-ID molecule-ID atom-type diameter
/// density x y z`), either optionally followed by three image flags, which must be zero (the
/// run has no periodic box). `Velocities` (`atom-ID vx vy vz wx wy wz`) is optional; `Bonds`
/// (`bond-ID bond-type atom-1 atom-2`) gives the bonds a `Bond` stage with `pairs: LammpsData`
/// makes. Other sections (`Masses`, `Bond Coeffs`, ...) are skipped; the box is ignored. The
/// file's units are taken as SI (LAMMPS `units si`): m, kg/m^3, m/s, rad/s. Each atom's
/// density must be its material's (within a relative 1e-6): grainbond takes densities from
/// materials. The molecule ids are ignored. Atom ids are kept as particle ids.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LammpsDataSource {
    /// The file, relative to the folder of the scene file (required).
    pub file: String,
    /// The material of atoms whose type `types` does not name (required; a material of the
    /// scene).
    pub material: String,
    /// The material of each atom type that takes another (default: none, every atom of
    /// `material`).
    #[serde(default)]
    pub types: BTreeMap<u32, String>,
    /// What the file held when the scene was read; a scene file leaves it out (reading the scene
    /// fills it from `file`), a checkpoint carries it.
    #[serde(default, skip_serializing_if = "Imported::is_empty")]
    pub imported: Imported,
}

/// What a file gave: its particles, in the file's order, and its bonds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Imported {
    /// The particles.
    #[serde(default)]
    pub particles: Vec<ImportedParticle>,
    /// The bonds (a LAMMPS data file's `Bonds`), each pair of ids once, the smaller first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bonds: Vec<[ParticleId; 2]>,
}

impl Imported {
    /// Whether nothing was read (a scene file as written).
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty() && self.bonds.is_empty()
    }
}

/// One particle read from a file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImportedParticle {
    /// Its id, as the file gives it.
    pub id: ParticleId,
    /// Centre (m).
    pub position: Vector,
    /// Radius (m).
    pub radius: Real,
    /// Its material's name.
    pub material: String,
    /// The group it belongs to from the start of the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
    /// Free or fixed.
    #[serde(default, skip_serializing_if = "is_free")]
    pub motion: MotionSpec,
    /// Initial velocity (m/s).
    #[serde(default = "Vector::zeros", skip_serializing_if = "is_zero")]
    pub velocity: Vector,
    /// Initial angular velocity (rad/s).
    #[serde(default = "Vector::zeros", skip_serializing_if = "is_zero")]
    pub spin: Vector,
}

fn is_free(motion: &MotionSpec) -> bool {
    *motion == MotionSpec::Free
}

fn is_zero(v: &Vector) -> bool {
    *v == Vector::zeros()
}

/// Which pairs a `Bond` stage bonds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum BondPairs {
    /// Every pair whose overlap exceeds `-tolerance` (docs/model.md section 4).
    #[default]
    Touching,
    /// The pairs a CSV file lists: `Csv((file: "bonds.csv"))`, header `i,j`, one pair of
    /// particle ids a line (`#` comments allowed). Each pair must lie within the stage's
    /// `tolerance` (overlap above `-tolerance`, the rule `Touching` bonds by): listing bonds
    /// chooses among the pairs the model would bond, so every bond's reference state and
    /// geometry are the ones section 4 defines.
    Csv(BondListFile),
    /// The bonds of the scene's `LammpsData` sources (their `Bonds` sections), each within the
    /// stage's `tolerance` as for `Csv`.
    LammpsData,
}

impl BondPairs {
    /// Whether the stage bonds the touching pairs (the default, left out when written).
    pub fn is_touching(&self) -> bool {
        *self == BondPairs::Touching
    }
}

/// A CSV file of bonded pairs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondListFile {
    /// The file, relative to the folder of the scene file (required).
    pub file: String,
    /// The pairs the file held when the scene was read, each once, the smaller id first; a
    /// scene file leaves it out, a checkpoint carries it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub listed: Vec<[ParticleId; 2]>,
}

impl Scene {
    /// Reads every file a particle source or a `Bond` stage names, relative to `base`, into
    /// the scene, checking each row (its values, its material, that no id is given twice).
    pub(crate) fn load_imports(&mut self, base: &Path) -> Result<(), SceneError> {
        let files = self.particles.iter().any(|s| matches!(s, ParticleSource::Csv(_) | ParticleSource::LammpsData(_)));
        let lists = self.stages.iter().any(|s| matches!(s, Stage::Bond(BondStage { pairs: BondPairs::Csv(_), .. })));
        if !(files || lists) {
            return Ok(());
        }
        // The generated sources' counts first, refused as the scene's check refuses them.
        self.count_particles().map_err(|f| self.invalid(f.field, f.reason))?;
        let mut ids = IdAssigner::default();
        let mut loaded = Vec::with_capacity(self.particles.len());
        for (s, source) in self.particles.iter().enumerate() {
            let field = format!("particles[{s}].file");
            let (path, parsed) = match source {
                ParticleSource::Csv(c) => {
                    let path = base.join(&c.file);
                    let text = read(self, &field, &path)?;
                    let parsed = csv::read_packing(&text, &path.display().to_string(), &c.material);
                    (path, parsed.map(|(imported, lines)| (imported, lines.into_iter().map(|l| (l, None)).collect())))
                }
                ParticleSource::LammpsData(l) => {
                    let path = base.join(&l.file);
                    let text = read(self, &field, &path)?;
                    let material = |atom_type| l.types.get(&atom_type).unwrap_or(&l.material).clone();
                    let parsed = lammps::read_data(&text, &path.display().to_string(), &material);
                    (
                        path,
                        parsed.map(|(imported, lines)| {
                            (imported, lines.into_iter().map(|(l, d)| (l, Some(d))).collect())
                        }),
                    )
                }
                _ => {
                    let count = source.count().unwrap_or(0);
                    ids.run(count).map_err(|reason| self.invalid(format!("particles[{s}]"), reason))?;
                    loaded.push(None);
                    continue;
                }
            };
            let (imported, lines): (Imported, Vec<(usize, Option<Real>)>) =
                parsed.map_err(|reason| self.invalid(&field, reason))?;
            for (particle, (line, density)) in imported.particles.iter().zip(lines) {
                let at = format!("{}:{line}", path.display());
                let refused = |reason: String| self.invalid(&field, format!("{at}: {reason}"));
                self.check_imported_particle(particle, density).map_err(refused)?;
                ids.take(particle.id).map_err(refused)?;
            }
            loaded.push(Some(imported));
        }
        for (source, imported) in self.particles.iter_mut().zip(loaded) {
            match (source, imported) {
                (ParticleSource::Csv(c), Some(imported)) => c.imported = imported,
                (ParticleSource::LammpsData(l), Some(imported)) => l.imported = imported,
                _ => {}
            }
        }
        self.load_bond_lists(base)
    }

    /// Reads the bond list of every `Bond` stage that names one.
    fn load_bond_lists(&mut self, base: &Path) -> Result<(), SceneError> {
        let mut lists = Vec::new();
        let mut known: Option<HashSet<ParticleId>> = None;
        for (k, stage) in self.stages.iter().enumerate() {
            if let Stage::Bond(BondStage { pairs: BondPairs::Csv(list), .. }) = stage {
                let field = format!("stages[{k}] (Bond).pairs.file");
                let path = base.join(&list.file);
                let text = read(self, &field, &path)?;
                let known = match &mut known {
                    Some(known) => known,
                    None => known.insert(self.particle_ids()?.into_iter().collect()),
                };
                let pairs = csv::read_bond_list(&text, &path.display().to_string(), &|id| known.contains(&id))
                    .map_err(|reason| self.invalid(&field, reason))?;
                lists.push((k, pairs));
            }
        }
        for (k, pairs) in lists {
            if let Stage::Bond(BondStage { pairs: BondPairs::Csv(list), .. }) = &mut self.stages[k] {
                list.listed = pairs;
            }
        }
        Ok(())
    }

    /// The ids of the scene's particles, in source order (the order of
    /// [`build_particles`](Self::build_particles)); refused where an id is given twice or the
    /// ids run past `u32::MAX`.
    pub fn particle_ids(&self) -> Result<Vec<ParticleId>, SceneError> {
        let mut ids = IdAssigner::default();
        let mut out = Vec::new();
        for (s, source) in self.particles.iter().enumerate() {
            let count = source.count().unwrap_or(0);
            ids.source(self, s, source, count, |id| out.push(id))?;
        }
        Ok(out)
    }

    /// The path of the field that gives particle `id` (`particles[2][5]` of a listed particle,
    /// `particles[2]` of any other source), for error messages; `particles` for an id the scene
    /// does not have.
    pub fn particle_field(&self, id: ParticleId) -> String {
        let mut ids = IdAssigner::default();
        for (s, source) in self.particles.iter().enumerate() {
            let mut found = None;
            let mut k = 0usize;
            let count = source.count().unwrap_or(0);
            if ids
                .source(self, s, source, count, |given| {
                    if given == id && found.is_none() {
                        found = Some(k);
                    }
                    k += 1;
                })
                .is_err()
            {
                break;
            }
            if let Some(k) = found {
                return match source {
                    ParticleSource::Explicit(_) => format!("particles[{s}][{k}]"),
                    _ => format!("particles[{s}]"),
                };
            }
        }
        "particles".to_string()
    }

    /// The groups the scene's imported particles name, each with its members' ids, increasing,
    /// in the order the groups first appear.
    pub fn imported_groups(&self) -> Vec<(String, Vec<ParticleId>)> {
        let mut groups: Vec<(String, Vec<ParticleId>)> = Vec::new();
        for particle in self.imported_particles() {
            let Some(name) = &particle.group else { continue };
            match groups.iter_mut().find(|(g, _)| g == name) {
                Some((_, members)) => members.push(particle.id),
                None => groups.push((name.clone(), vec![particle.id])),
            }
        }
        for (_, members) in &mut groups {
            members.sort_unstable();
        }
        groups
    }

    /// Every imported particle, source by source.
    pub(crate) fn imported_particles(&self) -> impl Iterator<Item = &ImportedParticle> {
        self.particles.iter().flat_map(|source| match source {
            ParticleSource::Csv(c) => c.imported.particles.as_slice(),
            ParticleSource::LammpsData(l) => l.imported.particles.as_slice(),
            _ => &[],
        })
    }

    /// The bonds of the scene's LAMMPS data sources, each once, the smaller id first, sorted.
    pub fn lammps_bonds(&self) -> Vec<[ParticleId; 2]> {
        let mut bonds: Vec<[ParticleId; 2]> = self
            .particles
            .iter()
            .flat_map(|source| match source {
                ParticleSource::LammpsData(l) => l.imported.bonds.as_slice(),
                _ => &[],
            })
            .copied()
            .collect();
        bonds.sort_unstable();
        bonds
    }
}

/// Reads the file `path` that `field` names.
fn read(scene: &Scene, field: &str, path: &Path) -> Result<String, SceneError> {
    std::fs::read_to_string(path).map_err(|e| scene.invalid(field, format!("{}: cannot read: {e}", path.display())))
}
