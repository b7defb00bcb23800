//! `lammps`: grainbond's LAMMPS export and import against LAMMPS itself. One bond, and two small
//! bonded packings that go through both directions of the file format: a bonded lattice and a
//! settled random packing, each written by `grainbond export --lammps`
//! (`grainbond::export::script::write_lammps`), read back by a scene's `LammpsData` source and
//! `pairs: LammpsData` Bond stage, then pulled apart in grainbond and, exported again, in LAMMPS.
//! The random packing brings what the lattice does not: unequal beads, bonds off the pull's axis,
//! contacts after the first break. The pulls, the export to LAMMPS and the reading of both force
//! curves are the cross-code check's ([`super::cross_code::pull_both`]).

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
/// The random packing: its bead count, the half-width and height of the box they are inserted
/// in (m).
const RANDOM_COUNT: u32 = 40;
const RANDOM_HALF_WIDTH: f64 = 5e-3;
const RANDOM_HEIGHT: f64 = 0.08;
/// The gap up to which beads are bonded (m): settled beads that nearly touch; the lattice's all
/// touch.
const GAP: f64 = 2e-5;
/// Grip travel (m) at which a pull that has not failed stops.
const MAX_TRAVEL: f64 = 2e-5;

/// The hourglass material under the LAMMPS mapping (linear-sum criterion, midpoint arm), as RON.
fn material() -> Result<String> {
    let mut spec = HourglassSpec::default();
    spec.bond.criterion = Criterion::LinearSum;
    spec.bond.contact_point = ContactPoint::Midpoint;
    let material =
        Material { density: spec.density, contact: spec.contact, bond: Some(spec.bond), bond_strength_file: None };
    Ok(ron::to_string(&material)?)
}

/// The bonded lattice, as its scene writes it: no settling, every touching pair bonded.
fn lattice(glass: &str) -> Result<Scene> {
    let (nx, ny, nz) = COUNTS;
    let text = format!(
        r#"Scene(
    name: "lammps check column",
    materials: {{ "glass": {glass} }},
    particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: {:e}, counts: ({nx}, {ny}, {nz}), radius: {A:e}, material: "glass"))],
    time_step: Fixed(1e-7),
    stages: [Bond((material: "glass", tolerance: {GAP:e}))],
)"#,
        2.0 * A
    );
    Ok(Scene::from_ron(&text, "lammps check column")?)
}

/// The random packing: `RANDOM_COUNT` beads of 3.2-4.8 mm inserted at random (seed 1) in a box
/// `2 RANDOM_HALF_WIDTH` wide and `RANDOM_HEIGHT` tall, poured onto its floor and settled (at a
/// 4 us step, under the 5.5 us stability limit of its bonds), then every pair within `GAP` of
/// touching bonded.
fn random_packing(glass: &str) -> Result<Scene> {
    let (h, top) = (RANDOM_HALF_WIDTH, RANDOM_HEIGHT);
    let plane = |x: f64, y: f64, z: f64, n: (f64, f64, f64)| {
        format!(
            r#"(shape: Plane((point: ({x:e}, {y:e}, {z:e}), normal: ({:e}, {:e}, {:e}))), material: "glass")"#,
            n.0, n.1, n.2
        )
    };
    let text = format!(
        r#"Scene(
    name: "lammps check random packing",
    materials: {{ "glass": {glass} }},
    particles: [RandomBox((min: ({:e}, {:e}, 0.0), max: ({h:e}, {h:e}, {top:e}), count: {RANDOM_COUNT}, diameters: Uniform(0.0032, 0.0048), material: "glass", seed: 1))],
    walls: {{ "floor": {}, "xmin": {}, "xmax": {}, "ymin": {}, "ymax": {} }},
    time_step: Fixed(4e-6),
    stages: [
        Settle((kinetic_energy_per_particle: 3.5e-10, min_time: 0.1, max_time: 1.5)),
        Bond((material: "glass", tolerance: {GAP:e})),
    ],
)"#,
        -h,
        -h,
        plane(0.0, 0.0, 0.0, (0.0, 0.0, 1.0)),
        plane(-h, 0.0, 0.0, (1.0, 0.0, 0.0)),
        plane(h, 0.0, 0.0, (-1.0, 0.0, 0.0)),
        plane(0.0, -h, 0.0, (0.0, 1.0, 0.0)),
        plane(0.0, h, 0.0, (0.0, -1.0, 0.0)),
    );
    Ok(Scene::from_ron(&text, "lammps check random packing")?)
}

/// The bonded state of `source` written by `grainbond export --lammps` into the folder
/// `{label}-export`, and the scene that reads it back with `glass`: the beads whose centres lie
/// within a radius `A` of the lowest held, those within `A` of the highest held then pulled up
/// until the sample parts. The walls of `source` are not exported: the sample hangs on its bonds.
fn imported(ctx: &Context, label: &str, glass: &str, source: &Scene) -> Result<Scene> {
    let dir = ctx.out.join("runs").join(ctx.check_name()).join(format!("{label}-export"));
    let world = bonded_state(source)?;
    write_lammps(&world, source, &dir)?;
    let heights = world.particles.position.iter().map(|x| x.z);
    let low = heights.clone().fold(f64::INFINITY, f64::min) + A;
    let high = heights.fold(f64::NEG_INFINITY, f64::max) - A;
    let text = format!(
        r#"Scene(
    name: "lammps check {label}, read from LAMMPS",
    materials: {{ "glass": {glass} }},
    particles: [LammpsData((file: "sample.data", material: "glass"))],
    time_step: Fixed(1e-7),
    record: (interval: 1.0, probes: []),
    stages: [
        Bond((material: "glass", tolerance: {GAP:e}, pairs: LammpsData)),
        Assign((group: "lower", select: Region(Box(min: (-1.0, -1.0, -1.0), max: (1.0, 1.0, {low:e}))), motion: Some(Fixed))),
        Assign((group: "upper", select: Region(Box(min: (-1.0, -1.0, {high:e}), max: (1.0, 1.0, 1.0))), motion: Some(Fixed))),
        Assign((group: "upper", select: Group("upper"), motion: Some(Driven((0.0, 0.0, {QUASI_STATIC:e}))))),
        Load((group: "upper", until: Failure(drop_fraction: 0.1, confirm_displacement: 2e-6, max_displacement: {MAX_TRAVEL:e}))),
    ],
    output: (final_checkpoint: false, plot: false),
)"#
    );
    Ok(Scene::from_ron_in(&text, &format!("lammps check {label}"), &dir)?)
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

/// The stiffness and the first bond break of `g` (grainbond) against `l` (LAMMPS): what must
/// agree in a random packing, where the fragments after a break may part ways (chaos); the
/// breaks up to the end of the shorter pull reported beside them, in a note.
fn compare_breaks(name: &str, reference: &str, g: &Side, l: &Side) -> Result<(Vec<Test>, String)> {
    let ((dg, fg), (dl, fl)) = match (g.first_break(), l.first_break()) {
        (Some(g), Some(l)) => (g, l),
        _ => return Err(format!("{name}: a pull without a bond break").into()),
    };
    let (kg, kl) = g.slope.zip(l.slope).ok_or_else(|| format!("{name}: no stiffness"))?;
    let end = g.traction.displacement_m.min(l.traction.displacement_m);
    let within = |s: &Side| s.breaks().into_iter().take_while(|d| *d <= end).collect::<Vec<f64>>();
    let (bg, bl) = (within(g), within(l));
    let tests = vec![
        Test::relative(format!("{name}: stiffness (slope of the rise)"), reference, kl, kg, "N/m", TOL),
        Test::relative(format!("{name}: force at the first bond break"), reference, fl, fg, "N", TOL),
        Test::relative(format!("{name}: travel at the first bond break"), reference, dl, dg, "m", TOL),
        Test::compare(
            format!("{name}: bonds broken over {:.1} um of travel", end * 1e6),
            reference,
            bl.len() as f64,
            bg.len() as f64,
            "",
        ),
    ];
    let um = |d: &[f64]| d.iter().map(|d| format!("{:.3}", d * 1e6)).collect::<Vec<_>>().join(", ");
    let note = format!(
        "{name}: every pair within {GAP:e} m of touching is bonded, so no unbonded pair touches when the pull \
         starts; contacts (LAMMPS's one Kn at the mean bonded pair, grainbond's pair by pair) enter with the breaks, \
         after which the two runs may part ways. Bond breaks up to {:.1} um of travel, in um: grainbond {}; LAMMPS {}.",
        end * 1e6,
        um(&bg),
        um(&bl)
    );
    Ok((tests, note))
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
    let glass = material()?;
    let column = imported(ctx, "column", &glass, &lattice(&glass)?)?;
    let (gc, lc, sample) = pull_both(ctx, &lammps, "column", &column, Vector::z())?;
    tests.extend(compare("bonded column read from a LAMMPS data file, in tension", &reference, &gc, &lc));
    let random = imported(ctx, "random", &glass, &random_packing(&glass)?)?;
    let (gr, lr, packing) = pull_both(ctx, &lammps, "random", &random, Vector::z())?;
    let (random_tests, note) = compare_breaks(
        &format!("random packing, {} beads, {} bonds", packing.atoms, packing.bonds.len()),
        &reference,
        &gr,
        &lr,
    )?;
    tests.extend(random_tests);
    let failed = tests.iter().filter(|t| t.verdict == Verdict::Fail).count();
    let judged = tests.iter().filter(|t| t.tolerance.is_some()).count();
    Ok(Findings {
        title: "LAMMPS export and import against LAMMPS".into(),
        summary: format!("{} of {} quantities within {:.0} % of LAMMPS", judged - failed, judged, 100.0 * TOL),
        method: format!(
            "Two bonded 4 mm beads pulled apart; a {}x{}x{} bonded lattice of them; and a random packing, \
             {RANDOM_COUNT} beads of 3.2-4.8 mm inserted at random (seed 1) in a box {} mm wide, poured onto its \
             floor, settled and bonded where within {GAP:e} m of touching (unequal beads, bonds at every angle). \
             The lattice and the packing are written by `grainbond export --lammps`, read back by a `LammpsData` \
             source (their bonds by `pairs: LammpsData`), the beads within a radius ({A:e} m) of the lowest centre \
             held and those within one of the highest pulled at {QUASI_STATIC:e} m/s until the sample parts or \
             the grip has moved {MAX_TRAVEL:e} m, without the walls; each pull in grainbond and, exported again \
             (grainbond::export::lammps), in LAMMPS (data/lammps/pull.in), both force curves read by grainbond's \
             LoadCurve as in the cross-code check. Tolerance {:.0} % on the stiffness, on F_M for the bond and the \
             lattice, on the force and travel at the first bond break for the packing (after it the codes' \
             fragments may part ways: the later breaks are reported, not judged).",
            COUNTS.0,
            COUNTS.1,
            COUNTS.2,
            2e3 * RANDOM_HALF_WIDTH,
            100.0 * TOL
        ),
        tests,
        tables: Vec::new(),
        figures: Vec::new(),
        notes: vec![note],
        data: json!({
            "bond": {"grainbond": g.traction, "lammps": l.traction},
            "column": {"grainbond": gc.traction, "lammps": lc.traction, "atoms": sample.atoms, "bonds": sample.bonds.len()},
            "random": {"grainbond": gr.traction, "lammps": lr.traction, "atoms": packing.atoms,
            "bonds": packing.bonds.len(), "breaks_m": {"grainbond": gr.breaks(), "lammps": lr.breaks()},
            "slope_n_m": {"grainbond": gr.slope, "lammps": lr.slope}},
        }),
    })
}
