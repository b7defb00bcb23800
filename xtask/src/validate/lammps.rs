//! `lammps`: grainbond's LAMMPS export and import against LAMMPS itself. One bond, and a small
//! bonded packing that goes through both directions of the file format: a bonded lattice
//! written by `grainbond export --lammps` (`grainbond::export::script::write_lammps`), read back
//! by a scene's `LammpsData` source and `pairs: LammpsData` Bond stage, then pulled apart in
//! grainbond and, exported again, in LAMMPS. The pulls, the export to LAMMPS and the reading of
//! both force curves are the cross-code check's ([`super::cross_code::pull_both`]).

use super::Context;
use super::cross_code::{Side, pair_scene, pull_both, unavailable};
use super::hourglass::QUASI_STATIC;
use super::result::{Findings, Test, Verdict};
use crate::Result;
use crate::lammps_export::Lammps;
use grainbond::export::{bonded_state, script::write_lammps};
use grainbond_bond::Criterion;
use grainbond_geom::ContactPoint;
use grainbond_geom::math::Vector;
use grainbond_scene::{HourglassSpec, Material, Scene};
use serde_json::json;

/// Tolerance on the break force and the stiffness (relative).
const TOL: f64 = 0.03;
/// Bead radius (m) and the lattice of the packing: 2 x 2 beads a layer, 4 layers.
const A: f64 = 2e-3;
const COUNTS: (u32, u32, u32) = (2, 2, 4);

/// The hourglass material under the LAMMPS mapping (linear-sum criterion, midpoint arm), as RON.
fn material() -> Result<String> {
    let mut spec = HourglassSpec::default();
    spec.bond.criterion = Criterion::LinearSum;
    spec.bond.contact_point = ContactPoint::Midpoint;
    let material =
        Material { density: spec.density, contact: spec.contact, bond: Some(spec.bond), bond_strength_file: None };
    Ok(ron::to_string(&material)?)
}

/// The bonded lattice written by `grainbond export --lammps` into `dir`, and the scene that reads
/// it back: its bottom layer held, its top layer held then pulled up until it parts.
fn imported_column(ctx: &Context) -> Result<Scene> {
    let dir = ctx.out.join("runs").join(ctx.check_name()).join("column-export");
    let glass = material()?;
    let (nx, ny, nz) = COUNTS;
    let lattice = format!(
        r#"Scene(
    name: "lammps check column",
    materials: {{ "glass": {glass} }},
    particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: {:e}, counts: ({nx}, {ny}, {nz}), radius: {A:e}, material: "glass"))],
    time_step: Fixed(1e-7),
    stages: [Bond((material: "glass", tolerance: 1e-9))],
)"#,
        2.0 * A
    );
    let source = Scene::from_ron(&lattice, "lammps check column")?;
    write_lammps(&bonded_state(&source)?, &source, &dir)?;
    let top = 2.0 * A * f64::from(nz - 1);
    let text = format!(
        r#"Scene(
    name: "lammps check column, read from LAMMPS",
    materials: {{ "glass": {glass} }},
    particles: [LammpsData((file: "sample.data", material: "glass"))],
    time_step: Fixed(1e-7),
    record: (interval: 1.0, probes: []),
    stages: [
        Bond((material: "glass", tolerance: 1e-9, pairs: LammpsData)),
        Assign((group: "lower", select: Region(Box(min: (-1.0, -1.0, -1.0), max: (1.0, 1.0, {low:e}))), motion: Some(Fixed))),
        Assign((group: "upper", select: Region(Box(min: (-1.0, -1.0, {high:e}), max: (1.0, 1.0, 1.0))), motion: Some(Fixed))),
        Assign((group: "upper", select: Group("upper"), motion: Some(Driven((0.0, 0.0, {QUASI_STATIC:e}))))),
        Load((group: "upper", until: Failure(drop_fraction: 0.1, confirm_displacement: 2e-6, max_displacement: 1e-5))),
    ],
    output: (final_checkpoint: false, plot: false),
)"#,
        low = 0.5 * A,
        high = top - 0.5 * A,
    );
    Ok(Scene::from_ron_in(&text, "lammps check column", &dir)?)
}

/// The break force and stiffness of `g` (grainbond) against `l` (LAMMPS).
fn compare(name: &str, reference: &str, g: &Side, l: &Side) -> Vec<Test> {
    let mut tests = vec![Test::relative(
        format!("{name}: break force F_M"),
        reference,
        l.traction.strength_force_n,
        g.traction.strength_force_n,
        "N",
        TOL,
    )];
    if let (Some(kg), Some(kl)) = (g.slope, l.slope) {
        tests.push(Test::relative(format!("{name}: stiffness (slope of the rise)"), reference, kl, kg, "N/m", TOL));
    }
    tests
}

/// Runs the check.
pub fn run(ctx: &Context) -> Result<Findings> {
    let Some(lammps) = Lammps::locate()? else {
        return Ok(unavailable());
    };
    let reference =
        format!("LAMMPS ({}) on the same sample: gran/hooke/history + bpm/rotational", lammps.exe().display());
    let (g, l, _) = pull_both(ctx, &lammps, "bond", &pair_scene(Vector::z())?, Vector::z())?;
    let mut tests = compare("one bond in tension", &reference, &g, &l);
    let (gc, lc, sample) = pull_both(ctx, &lammps, "column", &imported_column(ctx)?, Vector::z())?;
    tests.extend(compare("bonded column read from a LAMMPS data file, in tension", &reference, &gc, &lc));
    let failed = tests.iter().filter(|t| t.verdict == Verdict::Fail).count();
    Ok(Findings {
        title: "LAMMPS export and import against LAMMPS".into(),
        summary: format!(
            "{} of {} quantities within {:.0} % of LAMMPS",
            tests.len() - failed,
            tests.len(),
            100.0 * TOL
        ),
        method: format!(
            "Two bonded 4 mm beads pulled apart, and a {}x{}x{} bonded lattice of them written by `grainbond export \
             --lammps`, read back by a `LammpsData` source (its bonds by `pairs: LammpsData`), its bottom layer held \
             and its top layer pulled at {QUASI_STATIC:e} m/s until it parts; each pull in grainbond and, exported \
             again (grainbond::export::lammps), in LAMMPS (data/lammps/pull.in), both force curves read by \
             grainbond's LoadCurve as in the cross-code check. Tolerance {:.0} % on F_M and the stiffness.",
            COUNTS.0,
            COUNTS.1,
            COUNTS.2,
            100.0 * TOL
        ),
        tests,
        tables: Vec::new(),
        figures: Vec::new(),
        notes: Vec::new(),
        data: json!({
            "bond": {"grainbond": g.traction, "lammps": l.traction},
            "column": {"grainbond": gc.traction, "lammps": lc.traction, "atoms": sample.atoms, "bonds": sample.bonds.len()},
        }),
    })
}
