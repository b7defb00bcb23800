//! `grainbond export`: a scene's bonded state as CSV tables or a LAMMPS run.

use clap::Args;
use grainbond::export::{bonded_state, script::write_lammps, write_csv};
use grainbond_scene::Scene;
use std::io::Write;
use std::path::PathBuf;

/// The arguments of `grainbond export`.
#[derive(Args)]
#[command(group = clap::ArgGroup::new("format").required(true).args(["csv", "lammps"]))]
pub(crate) struct ExportArgs {
    /// Write particles.csv (id,x,y,z,radius,material,group,motion) and bonds.csv (i,j), the
    /// format of the scene sources `Csv((file: ..., material: ...))` and of the Bond stage's
    /// `pairs: Csv((file: ...))`: read back, the same positions to the bit and the same bonds.
    #[arg(long)]
    csv: bool,
    /// Write a LAMMPS data file (atom_style bpm/sphere), its bond coefficients and an input
    /// script (bond_style bpm/rotational, pair_style gran/hooke/history).
    #[arg(long)]
    lammps: bool,
    /// The scene file (RON).
    scene: PathBuf,
    /// The folder the files go into (made if missing; files of the same names are replaced).
    dir: PathBuf,
}

/// Runs the scene's stages up to its Bond stage and writes the files `args` asks for.
pub(crate) fn export(args: &ExportArgs) -> Result<(), String> {
    let scene = Scene::from_file(&args.scene).map_err(|e| e.to_string())?;
    let world = bonded_state(&scene).map_err(|e| e.to_string())?;
    let written = match args.lammps {
        true => write_lammps(&world, &scene, &args.dir).map(|()| "sample.data, coeffs.in, in.sample"),
        false => write_csv(&world, &scene, &args.dir).map(|()| "particles.csv, bonds.csv"),
    };
    let written = written.map_err(|e| e.to_string())?;
    let bonds = world.bonds.as_ref().map_or(0, |b| b.store.intact());
    // As `say` in main.rs: a reader that went away must not turn the export into a panic.
    let _ = writeln!(
        std::io::stdout().lock(),
        "exported {} particles and {bonds} bonds of {} at t = {:e} s into {}: {written}",
        world.particles.len(),
        scene.name,
        world.time,
        args.dir.display()
    );
    Ok(())
}
