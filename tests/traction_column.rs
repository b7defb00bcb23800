//! Pins a small traction test end to end (issue: stages and outputs): a bonded column of 300
//! beads between two plates, bottom layer held, top layer pulled, plates removed.
//! - pulled slowly enough to stay quasi-static, the column behaves as 25 chains of 11 bonds:
//!   its force rises with the slope 25 k^b / 11 and peaks at 25 C (docs/model.md section 4), each
//!   counted from the world and checked against the analytic number within 1 %;
//! - every bond that broke is in broken_bonds.csv, and the summary counts match the log;
//! - once the pull stops and the motion dies down, the pulling forces on the held and the
//!   pulled group balance the weight of the column (Newton's third law, docs/model.md section 6);
//! - the ParaView files are valid VTK XML: read back with an independent XML parser, the
//!   point and cell counts and every data array's length agree.

mod common;

use grainbond::{World, run_scene};
use grainbond_scene::Scene;

/// Bead radius (m).
const A: f64 = 0.002;
/// The bond's normal stiffness constant (N/m^2, the scaled reading the contact material defaults to).
const K_N: f64 = 5.1e7;
/// The strength of every bond (N): constant, so that a layer of bonds fails all at once.
const C: f64 = 0.42;
/// Normal damping of the bonds (N s/m).
const GAMMA_N: f64 = 0.2;
/// Pull velocity of the top layer (m/s).
const V: f64 = 0.002;

fn column(stages: &str, vtk: &str) -> Scene {
    common::scene(&format!(
        r#"Scene(
        name: "bonded column",
        materials: {{ "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.3)),
            bond: Some((k_n: {K_N:e}, gamma_n: {GAMMA_N:e}, gamma_s: {GAMMA_N:e}, thresholds: FromStrength(strength: {C:e}, d_mean: 0.004))),
        ) }},
        particles: [Lattice((origin: (0.002, 0.002, 0.002), spacing: 0.004, counts: (5, 5, 12), radius: 0.002, material: "glass"))],
        walls: {{
            "bottom": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
            "top": (shape: Plane((point: (0.0, 0.0, 0.048), normal: (0.0, 0.0, -1.0))), material: "glass"),
        }},
        time_step: Auto(0.3),
        record: (interval: 1e-4, probes: [GroupForce("top"), GroupForce("bottom"), BondsBroken]),
        stages: [
            Bond((material: "glass", tolerance: 1e-9)),
            Assign((group: "bottom", select: TouchingWall(wall: "bottom", tolerance: 1e-9), motion: Some(Fixed))),
            Assign((group: "top", select: TouchingWall(wall: "top", tolerance: 1e-9), motion: Some(Driven((0.0, 0.0, {V:e}))))),
            Remove((walls: ["bottom", "top"])),
            {stages}
        ],
        output: (vtk_interval: {vtk}, vtk_format: Ascii, plot: false, final_checkpoint: false),
    )"#
    ))
}

/// The column bonded and gripped: the stages before the pull, which step nothing.
fn gripped() -> World {
    run_scene(&column("", "None"), None).unwrap().world
}

/// The bonds of `world` with one bead in `group` and the other out of it.
fn bonds_leaving(world: &World, group: &str) -> usize {
    let members = &world.group(group).unwrap().members;
    let inside = |slot| members.contains(&world.id(slot));
    world.bond_forces().iter().filter(|([i, j], _)| inside(*i) != inside(*j)).count()
}

/// The mean height (m) and the weight (N) of a group's beads.
fn height_and_weight(world: &World, group: &str) -> (f64, f64) {
    let members = &world.group(group).unwrap().members;
    let z: f64 = members.iter().map(|&id| world.particle(id).unwrap().position.z).sum();
    let mass: f64 = members.iter().map(|&id| world.particles.mass[world.slot(id).unwrap().index()]).sum();
    (z / members.len() as f64, mass * 9.81)
}

/// The bond's normal spring constant (N/m), docs/model.md section 4 in the scaled reading:
/// `k^b = 4 k_n a_i a_j / (a_i + a_j)` for two beads of radius `A`.
fn bond_stiffness() -> f64 {
    4.0 * K_N * A * A / (A + A)
}

/// The column's load path, counted from the world: the bonds that tie the pulled layer to the
/// rest carry the pull in parallel, and as many layers of them as the grips are bond lengths
/// apart carry it in series (a uniform stretch along a simple-cubic column neither stretches
/// nor shears its lateral bonds, so every vertical chain carries the same force).
fn load_path(world: &World) -> (f64, f64) {
    let parallel = bonds_leaving(world, "top");
    assert_eq!(parallel, 25, "a 5 x 5 layer");
    let series = ((height_and_weight(world, "top").0 - height_and_weight(world, "bottom").0) / (2.0 * A)).round();
    assert_eq!(series, 11.0, "12 layers");
    (parallel as f64, series)
}

#[test]
fn pulled_column_fails_and_logs_every_broken_bond() {
    let world = gripped();
    let (parallel, series) = load_path(&world);
    let scene = column(
        r#"Load((group: "top", until: Failure(drop_fraction: 0.2, confirm_displacement: 2e-6, max_displacement: 1e-4)))"#,
        "Some(2e-4)",
    );
    let dir = tempfile::tempdir().unwrap();
    let outcome = run_scene(&scene, Some(dir.path())).unwrap();
    let traction = &outcome.summary.traction[0];
    assert!(traction.failed, "the column did not fail within 100 um");

    // At V the stress wave the pull launches (sqrt(k^b m) V per chain, 2 % of C) crosses the
    // column about fifty times before the peak and the bonds' damping has worn it down: the
    // column is quasi-static, measured within 0.1 % of both numbers, so 1 % is the margin.
    let stiffness = parallel * bond_stiffness() / series;
    let slope = common::rising_slope(&outcome.curves[0]);
    assert!((slope / stiffness - 1.0).abs() < 0.01, "slope {slope} N/m, n k^b / {series} = {stiffness} N/m");
    // The top layer's bonds carry the most (the layers below hang part of their weight on the
    // bottom grip) and break first, at C each: the grip then pulls n C, plus its own weight
    // (0.2 % of it) and the bonds' damping at the quasi-static stretch rate V / series.
    let grip_weight = height_and_weight(&world, "top").1;
    let peak = parallel * (C + GAMMA_N * V / series) + grip_weight;
    assert!(
        (traction.peak_force_n / peak - 1.0).abs() < 0.01,
        "peak {} N, n C = {} N, with the grip's weight and damping {peak} N",
        traction.peak_force_n,
        parallel * C
    );
    let bonds = outcome.summary.bonds.as_ref().unwrap();
    // 300 beads on a 5 x 5 x 12 lattice: 3 * 300 - 5 * 12 - 5 * 12 - 25 nearest-neighbour pairs.
    assert_eq!(bonds.created, 3 * 300 - 60 - 60 - 25);
    let log = std::fs::read_to_string(dir.path().join("broken_bonds.csv")).unwrap();
    let logged = log.lines().count() - 1;
    assert!(logged > 0);
    assert_eq!(logged as u64, bonds.broken.total());
    assert_eq!(bonds.created - bonds.intact, logged);

    check_vtk(dir.path(), 300);
    // The last frame is the end of the run, whatever the interval; the legends name the group
    // numbers and the walls, drawn in the first frame only (removed before the first step).
    let vtk = dir.path().join("vtk");
    let read = |file: &str| std::fs::read_to_string(vtk.join(file)).unwrap();
    let frames = read("particles.pvd");
    let last = frames.lines().rfind(|l| l.contains("<DataSet")).unwrap();
    let time: f64 = last.split("timestep=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
    assert_eq!(time, outcome.summary.simulated_time_s);
    assert_eq!(read("groups.csv"), "group,name\n0,none\n1,bottom\n2,top\n");
    assert_eq!(read("walls.csv"), "wall,name,collection\n0,bottom,wall_0.pvd\n1,top,wall_1.pvd\n");
    assert_eq!(read("wall_1.pvd").matches("<DataSet").count(), 1);
}

/// Reads every .vtu of the run (text, `vtk_format: Ascii`) with roxmltree and checks the VTK
/// XML structure: the particle and bond frames over the particles, the walls' (two planes,
/// each a square of two triangles) while the walls are there.
fn check_vtk(dir: &std::path::Path, particles: usize) {
    let vtk = dir.join("vtk");
    let mut frames = 0;
    for entry in std::fs::read_dir(&vtk).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "vtu") {
            continue;
        }
        let wall = path.file_name().unwrap().to_str().unwrap().starts_with("wall_");
        frames += usize::from(!wall);
        let text = std::fs::read_to_string(&path).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "VTKFile");
        assert_eq!(root.attribute("type"), Some("UnstructuredGrid"));
        let piece = doc.descendants().find(|n| n.has_tag_name("Piece")).unwrap();
        let points: usize = piece.attribute("NumberOfPoints").unwrap().parse().unwrap();
        let cells: usize = piece.attribute("NumberOfCells").unwrap().parse().unwrap();
        let expected = if wall { (4, 2) } else { (particles, cells) };
        assert_eq!((points, cells), expected, "{}", path.display());
        for array in doc.descendants().filter(|n| n.has_tag_name("DataArray")) {
            let parent = array.parent_element().unwrap().tag_name().name();
            let components: usize = array.attribute("NumberOfComponents").map_or(1, |c| c.parse().unwrap());
            let values = array.text().unwrap_or("").split_whitespace().count();
            let name = array.attribute("Name").unwrap_or("?");
            let expected = match (parent, name) {
                ("PointData" | "Points", _) => points * components,
                ("CellData", _) => cells * components,
                ("Cells", "types" | "offsets") => cells,
                ("Cells", "connectivity") => values,
                other => panic!("unexpected array {other:?}"),
            };
            assert_eq!(values, expected, "{}: array {name}", path.display());
        }
    }
    assert!(frames >= 4, "{frames} snapshots");
    let pvd = std::fs::read_to_string(vtk.join("particles.pvd")).unwrap();
    roxmltree::Document::parse(&pvd).unwrap();
}

#[test]
fn held_column_balances_its_weight() {
    let scene = column(
        r#"Load((group: "top", until: Displacement(5e-7))),
            Assign((group: "top", select: Group("top"), motion: Some(Fixed))),
            Run((duration: 0.15))"#,
        "None",
    );
    let outcome = run_scene(&scene, None).unwrap();
    let world = &outcome.world;
    let top = world.group_force(world.group("top").unwrap());
    let bottom = world.group_force(world.group("bottom").unwrap());
    let weight: f64 = world.particles.mass.iter().sum::<f64>() * 9.81;
    // At rest the column is 25 chains of springs held at both ends: the top grip carries its
    // stretch, its own layer's weight and, of each free layer's weight, the fraction of the
    // way up the chain that layer stands (10 free layers at i / 11: 5 layers' weight).
    let (parallel, series) = load_path(world);
    let (top_height, layer_weight) = height_and_weight(world, "top");
    // The lattice's beads touch: every bond was created unstretched, one diameter long.
    let stretch = top_height - height_and_weight(world, "bottom").0 - series * 2.0 * A;
    let hanging: f64 = (1..series as usize).map(|i| i as f64 / series).sum::<f64>() * layer_weight;
    let expected = parallel * bond_stiffness() / series * stretch + layer_weight + hanging;
    // What ringing is left after 0.15 s is far below that (measured: 1e-6 of it).
    assert!((top.z / expected - 1.0).abs() < 1e-4, "top grip {} N, stretch and weight {expected} N", top.z);
    let imbalance = top.z + bottom.z - weight;
    assert!(imbalance.abs() < 1e-3 * top.z, "grips {} + {} N against weight {weight} N", top.z, bottom.z);
}
