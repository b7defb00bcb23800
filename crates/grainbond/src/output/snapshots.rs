//! [`Snapshots`]: the ParaView time series of a run, in `vtk/`: particles, bonds, and each
//! wall as a surface, with the legends of the group numbers and the walls.

use super::wall_surface::wall_surface;
use crate::world::World;
use grainbond_geom::Slot;
use grainbond_geom::math::Vector;
use grainbond_io::{CsvValue, DataValues, IoError, PvdCollection, VtkEncoding, VtuFile, write_csv};
use grainbond_scene::VtkFormat;
use std::path::{Path, PathBuf};

/// The `(time, file)` entries of a ParaView collection.
pub type CollectionEntries = Vec<(f64, String)>;

/// The legend of the `group` point field, beside the collections: `group,name` rows, 0 for
/// the particles in no group.
pub const GROUPS_FILE: &str = "groups.csv";

/// The legend of the wall collections: `wall,name,collection` rows.
pub const WALLS_FILE: &str = "walls.csv";

/// The collection of wall `k` (its index among the scene's walls, in name order).
pub fn wall_collection(k: usize) -> String {
    format!("wall_{k}.pvd")
}

/// The frame of wall `k` at snapshot `frame`.
pub fn wall_frame(k: usize, frame: usize) -> String {
    format!("wall_{k}_{frame:05}.vtu")
}

/// ParaView time series of particles (`particles.pvd`), bonds (`bonds.pvd`) and each wall
/// (`wall_<k>.pvd`, `k` the wall's index among the scene's walls, `walls.csv` naming them).
///
/// A snapshot writes, for frame `n`: `particles_<n>.vtu`, the particles as vertices with
/// their `id`, `radius_m`, `velocity_m_s`, `group` (the number of the last group, in the order
/// the stages made them, that the particle belongs to, 0 for none: `groups.csv` gives each
/// number's name) and `broken_bonds`; `bonds_<n>.vtu`, the intact bonds as lines with their
/// `normal_force_n` (positive in tension), `shear_force_n`, `g` and `damage`; and
/// `wall_<k>_<n>.vtu` for each wall still in the run, its surface where it is now (a plane as
/// a square over the particles, a cylinder or a cone faceted over its extent).
#[derive(Debug)]
pub struct Snapshots {
    dir: PathBuf,
    encoding: VtkEncoding,
    particles: PvdCollection,
    bonds: PvdCollection,
    /// The scene's walls by name, with their collections.
    walls: Vec<(String, PvdCollection)>,
}

impl Snapshots {
    /// Continues the collections in `dir/vtk` of a run whose scene has `walls` (names, in
    /// order), written in `format`, that already list these `(time, file)` entries (a resumed
    /// run; none for a fresh one, whose collections start empty). `wall_entries` holds one list
    /// a wall, or none at all (a checkpoint from before the walls were drawn).
    pub fn resume(
        dir: &Path,
        format: VtkFormat,
        walls: &[String],
        particles: &[(f64, String)],
        bonds: &[(f64, String)],
        wall_entries: &[CollectionEntries],
    ) -> Result<Self, IoError> {
        let dir = dir.join("vtk");
        std::fs::create_dir_all(&dir).map_err(|source| IoError::Io { path: dir.clone(), source })?;
        let collection = |name: &str, entries: &[(f64, String)]| -> Result<PvdCollection, IoError> {
            let mut c = PvdCollection::create(dir.join(name))?;
            for (time, file) in entries {
                c.add(*time, &dir.join(file))?;
            }
            Ok(c)
        };
        let mut wall_collections = Vec::with_capacity(walls.len());
        for (k, name) in walls.iter().enumerate() {
            let entries = wall_entries.get(k).map_or(&[][..], |e| &e[..]);
            wall_collections.push((name.clone(), collection(&wall_collection(k), entries)?));
        }
        let rows = walls
            .iter()
            .enumerate()
            .map(|(k, name)| -> Vec<CsvValue> { vec![k.into(), name.as_str().into(), wall_collection(k).into()] });
        write_csv(&dir.join(WALLS_FILE), &["wall", "name", "collection"], rows)?;
        let encoding = match format {
            VtkFormat::Binary => VtkEncoding::Base64,
            VtkFormat::Ascii => VtkEncoding::Ascii,
        };
        Ok(Self {
            particles: collection("particles.pvd", particles)?,
            bonds: collection("bonds.pvd", bonds)?,
            walls: wall_collections,
            encoding,
            dir,
        })
    }

    /// The entries of the particle and bond collections, for a checkpoint.
    pub fn entries(&self) -> (CollectionEntries, CollectionEntries) {
        (list(&self.particles), list(&self.bonds))
    }

    /// The entries of each wall's collection, for a checkpoint.
    pub fn wall_entries(&self) -> Vec<CollectionEntries> {
        self.walls.iter().map(|(_, c)| list(c)).collect()
    }

    /// The time of the last snapshot, if any.
    pub fn last_time(&self) -> Option<f64> {
        self.particles.entries().last().map(|(time, _)| time)
    }

    /// Writes one snapshot (see the type's documentation) and the legend of the groups.
    pub fn write(&mut self, world: &World) -> Result<(), IoError> {
        let p = &world.particles;
        let frame = self.particles.len();
        let points: Vec<[f64; 3]> = p.position.iter().map(|x| [x.x, x.y, x.z]).collect();
        let velocity: Vec<[f64; 3]> = p.velocity.iter().map(|v| [v.x, v.y, v.z]).collect();
        let mut group = vec![0u32; p.len()];
        for (g, members) in world.groups.iter().enumerate() {
            for &id in &members.members {
                group[world.slot_index(id)] = g as u32 + 1;
            }
        }
        let mut broken_count = vec![0u32; p.len()];
        let (mut lines, mut normal, mut shear, mut g, mut damage) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let ids: Vec<u32> = (0..p.len() as u32).map(|s| world.id(Slot(s)).0).collect();
        if let Some(bonds) = &world.bonds {
            for b in &bonds.broken {
                broken_count[world.slot_index(b.i)] += 1;
                broken_count[world.slot_index(b.j)] += 1;
            }
            for ([i, j], forces) in world.bond_forces() {
                lines.push([i.0, j.0]);
                normal.push(forces.normal);
                shear.push(forces.shear.norm());
                g.push(forces.g);
                damage.push(forces.damage);
            }
        }
        let none = std::iter::once(vec![CsvValue::from(0u32), "none".into()]);
        let named = world.groups.iter().enumerate().map(|(k, g)| vec![(k + 1).into(), g.name.as_str().into()]);
        write_csv(&self.dir.join(GROUPS_FILE), &["group", "name"], none.chain(named))?;
        let file = self.dir.join(format!("particles_{frame:05}.vtu"));
        VtuFile::new(&points)
            .encoding(self.encoding)
            .vertex_per_point()
            .point_data("id", DataValues::U32(&ids))
            .point_data("radius_m", DataValues::F64(&p.radius))
            .point_data("velocity_m_s", DataValues::Vec3(&velocity))
            .point_data("group", DataValues::U32(&group))
            .point_data("broken_bonds", DataValues::U32(&broken_count))
            .write(&file)?;
        self.particles.add(world.time, &file)?;
        let file = self.dir.join(format!("bonds_{frame:05}.vtu"));
        VtuFile::new(&points)
            .encoding(self.encoding)
            .lines(&lines)
            .cell_data("normal_force_n", DataValues::F64(&normal))
            .cell_data("shear_force_n", DataValues::F64(&shear))
            .cell_data("g", DataValues::F64(&g))
            .cell_data("damage", DataValues::F64(&damage))
            .write(&file)?;
        self.bonds.add(world.time, &file)?;
        let bounds = particle_bounds(world);
        for (k, (name, collection)) in self.walls.iter_mut().enumerate() {
            let Some(wall) = world.walls.iter().find(|w| w.name == *name) else { continue };
            let surface = wall_surface(&wall.shape, bounds);
            let file = self.dir.join(wall_frame(k, frame));
            VtuFile::new(&surface.points).encoding(self.encoding).triangles(&surface.triangles).write(&file)?;
            collection.add(world.time, &file)?;
        }
        Ok(())
    }
}

/// The entries of a collection, owned.
fn list(c: &PvdCollection) -> CollectionEntries {
    c.entries().map(|(t, f)| (t, f.to_string())).collect()
}

/// The box around every particle, radii included (m); a point at the origin without particles.
fn particle_bounds(world: &World) -> (Vector, Vector) {
    let p = &world.particles;
    let spheres = p.position.iter().zip(&p.radius);
    let lo = spheres.clone().map(|(x, r)| x - Vector::repeat(*r)).reduce(|a, b| a.inf(&b));
    let hi = spheres.map(|(x, r)| x + Vector::repeat(*r)).reduce(|a, b| a.sup(&b));
    (lo.unwrap_or_else(Vector::zeros), hi.unwrap_or_else(Vector::zeros))
}
