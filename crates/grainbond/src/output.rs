//! Files a run writes beside `series.csv` and `summary.json`: ParaView snapshots of
//! particles and bonds, the broken-bond log, and the force-displacement plot.

use crate::traction::{LoadCurve, TractionResult};
use crate::world::World;
use grainbond_bond::FailureMode;
use grainbond_geom::Slot;
use grainbond_io::{CsvValue, DataValues, IoError, PvdCollection, VtuFile, write_csv};
use std::path::{Path, PathBuf};

/// The name of a failure mode in files.
pub fn mode_name(mode: FailureMode) -> &'static str {
    match mode {
        FailureMode::Tension => "tension",
        FailureMode::Shear => "shear",
        FailureMode::Bending => "bending",
        FailureMode::Torsion => "torsion",
    }
}

/// The `(time, file)` entries of a ParaView collection.
pub type CollectionEntries = Vec<(f64, String)>;

/// ParaView time series of particles (`particles.pvd`) and bonds (`bonds.pvd`).
#[derive(Debug)]
pub struct Snapshots {
    dir: PathBuf,
    particles: PvdCollection,
    bonds: PvdCollection,
}

impl Snapshots {
    /// Starts both collections in `dir/vtk`.
    pub fn create(dir: &Path) -> Result<Self, IoError> {
        let dir = dir.join("vtk");
        std::fs::create_dir_all(&dir).map_err(|source| IoError::Io { path: dir.clone(), source })?;
        Ok(Self {
            particles: PvdCollection::create(dir.join("particles.pvd"))?,
            bonds: PvdCollection::create(dir.join("bonds.pvd"))?,
            dir,
        })
    }

    /// Continues collections in `dir/vtk` that already list these `(time, file)` entries (a
    /// resumed run); with no entries, starts them afresh.
    pub fn resume(dir: &Path, particles: &[(f64, String)], bonds: &[(f64, String)]) -> Result<Self, IoError> {
        let mut snapshots = Self::create(dir)?;
        for (time, file) in particles {
            snapshots.particles.add(*time, &snapshots.dir.join(file))?;
        }
        for (time, file) in bonds {
            snapshots.bonds.add(*time, &snapshots.dir.join(file))?;
        }
        Ok(snapshots)
    }

    /// The entries of both collections, for a checkpoint.
    pub fn entries(&self) -> (CollectionEntries, CollectionEntries) {
        let list = |c: &PvdCollection| c.entries().map(|(t, f)| (t, f.to_string())).collect();
        (list(&self.particles), list(&self.bonds))
    }

    /// Writes one snapshot: particles (id, radius, velocity, group, broken-bond count) as vertices,
    /// intact bonds as lines with their normal force (positive in tension), shear force and g.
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
        let (mut lines, mut normal, mut shear, mut g) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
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
            }
        }
        let file = self.dir.join(format!("particles_{frame:05}.vtu"));
        VtuFile::new(&points)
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
            .lines(&lines)
            .cell_data("normal_force_n", DataValues::F64(&normal))
            .cell_data("shear_force_n", DataValues::F64(&shear))
            .cell_data("g", DataValues::F64(&g))
            .write(&file)?;
        self.bonds.add(world.time, &file)
    }
}

/// Writes `broken_bonds.csv`: one row per broken bond, in the order they broke.
pub fn write_broken_bonds(world: &World, path: &Path) -> Result<(), IoError> {
    let header = [
        "step",
        "time_s",
        "i",
        "j",
        "x_m",
        "y_m",
        "z_m",
        "mode",
        "g",
        "normal_n",
        "shear_n",
        "bending_nm",
        "torsion_nm",
    ];
    let broken = world.bonds.as_ref().map_or(&[][..], |b| &b.broken[..]);
    let rows = broken.iter().map(|b| -> Vec<CsvValue> {
        vec![
            b.step.into(),
            b.time.into(),
            b.i.0.into(),
            b.j.0.into(),
            b.position[0].into(),
            b.position[1].into(),
            b.position[2].into(),
            mode_name(b.mode).into(),
            b.g.into(),
            b.loads.normal.into(),
            b.loads.shear.into(),
            b.loads.bending.into(),
            b.loads.torsion.into(),
        ]
    });
    write_csv(path, &header, rows)
}

/// Writes `stem.svg` and `stem.png`: the force-displacement curve of a load stage with its
/// peak and residual marked.
pub fn write_force_plot(title: &str, curve: &LoadCurve, result: &TractionResult, stem: &Path) -> Result<(), IoError> {
    let chart = grainbond_io::force_displacement_chart(
        title,
        &curve.displacement,
        &curve.force,
        (result.displacement_at_peak_m, result.peak_force_n),
        result.residual_force_n,
    )?;
    grainbond_io::write_svg_and_png(&chart, stem)
}
