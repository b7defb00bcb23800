//! `grainbond export --lammps`: a scene's bonded state as a LAMMPS run, the data file
//! (`sample.data`), the bond coefficients (`coeffs.in`) and an input script (`in.sample`) that
//! reads them with the scene's time step, gravity and contact, and whose opening comment states
//! the mapping and where the two codes differ.

use super::lammps::{Sample, export_by_motion};
use super::write_files;
use crate::World;
use crate::error::RunError;
use grainbond_scene::{Scene, Stage};
use std::path::Path;

/// What the input script's opening comment says of the mapping, after its first line.
const MAPPING: &str = "\
# Units SI (LAMMPS `units si`): m, kg, s, N. Atom ids: grainbond's particle ids, plus one where
# the scene has particle 0 (LAMMPS ids start at 1). Atom types: 1 free, 2 fixed (grainbond's
# Fixed motion: left out of the integration). Molecule 1 for all.
#
# The mapping (docs/model.md sections 3 and 4; crates/grainbond/src/export/lammps.rs):
# - bonds: bond_style bpm/rotational, one bond type a bond, its coefficients in coeffs.in:
#   Kr = k_n^b, Ks = k_s^b (normalize no), Kb = a_ij a'_ij k_r^b, Kt = a_ij^2 k_o^b,
#   Fcr = C_n, Fcs = C_s, Tcb = C_r, Tct = C_o, no damping, smooth no. The export requires
#   grainbond's LinearSum criterion (bpm/rotational's break rule), the Midpoint contact point
#   (its shear arm), the Creation reference and undamped bonds.
# - contacts: pair_style gran/hooke/history, one Kn, Kt, gamma_n for every pair: grainbond's
#   pair values at the mean pair factor and reduced mass of the bonded pairs, repulsive only
#   (limit_damping), one friction coefficient, no tangential damping.
#
# Where the codes differ: grainbond's contact stiffness depends on each pair's radii (one value
# here); bpm/rotational takes the geometry of its first step as the bonds' stress-free state
# (grainbond's bonds are stress-free at creation: the export refuses loaded bonds); grainbond's
# walls are not exported (spheres only); velocities and spins are those of the bonded state.
";

/// The input script of `sample`, exported from the scene `name` at simulated time `time` (s),
/// with the neighbour skin `skin` (m; grainbond's Verlet skin).
pub fn input_script(sample: &Sample, name: &str, time: f64, skin: f64) -> String {
    let c = &sample.contact;
    let gravity = match sample.gravity {
        0.0 => String::new(),
        g => format!("fix             grav free gravity {g:e} vector 0 0 -1\n"),
    };
    format!(
        "# grainbond export --lammps: the bonded state of the scene `{name}` at t = {time:e} s.\n{MAPPING}
units           si
dimension       3
boundary        m m m
newton          on off
comm_modify     vel yes
atom_style      bpm/sphere
special_bonds   lj 0 1 1 coul 1 1 1
read_data       sample.data
bond_style      bpm/rotational break yes smooth no
include         coeffs.in

pair_style      gran/hooke/history {kn:e} {kt:e} {gn:e} 0.0 {mu:e} 0 limit_damping
pair_coeff      * *
neighbor        {skin:e} bin
neigh_modify    every 1 delay 0 check yes

group           free type 1
group           fixed type 2
{gravity}fix             integ free nve/bpm/sphere
timestep        {dt:e}
thermo_style    custom step time atoms bonds
thermo_modify   lost/bond ignore norm no
thermo          1000
# Add the loading here; `run 0` evaluates the exported state.
run             0
",
        kn = c.kn,
        kt = c.kt,
        gn = c.gamma_n,
        mu = c.mu,
        dt = sample.dt,
    )
}

/// Exports the bonded state `world` of `scene` into `dir`: `sample.data`, `coeffs.in` and
/// `in.sample`. The contact is the material of the scene's `Bond` stage, which every particle
/// must share (gran/hooke/history has one).
pub fn write_lammps(world: &World, scene: &Scene, dir: &Path) -> Result<(), RunError> {
    let failed = |reason: String| RunError::Export(reason);
    let name = scene
        .stages
        .iter()
        .find_map(|s| match s {
            Stage::Bond(b) => Some(b.material.as_str()),
            _ => None,
        })
        .ok_or_else(|| failed("the scene has no Bond stage: the LAMMPS export writes bonded samples".into()))?;
    let materials: Vec<&grainbond_scene::Material> = scene.materials.values().collect();
    let contact = &materials[scene.material_index(name, "stages (Bond).material")?].contact;
    if let Some(&m) = world.particles.material.iter().find(|&&m| materials[m].contact != *contact) {
        return Err(failed(format!(
            "particles of material `{}` have another contact than the Bond stage's `{name}`: gran/hooke/history has one",
            scene.material_names()[m]
        )));
    }
    let diameter = 2.0 * world.particles.largest_radius();
    let sample = export_by_motion(world, contact, diameter).map_err(|e| failed(e.0))?;
    let skin = scene.neighbor.skin.unwrap_or(0.1 * diameter);
    let script = input_script(&sample, &scene.name, world.time, skin);
    write_files(dir, &[("sample.data", sample.data()), ("coeffs.in", sample.coeffs()), ("in.sample", &script)])
}
