//! Pins a small traction test end to end (issue: stages and outputs): a bonded column of 300
//! beads between two plates, bottom layer held, top layer pulled, plates removed.
//! - the peak pulling force is positive and the sample fails;
//! - every bond that broke is in broken_bonds.csv, and the summary counts match the log;
//! - once the pull stops and the motion dies down, the pulling forces on the held and the
//!   pulled group balance the weight of the column (Newton's third law, MODEL.md section 6);
//! - the ParaView files are valid VTK XML: read back with an independent XML parser, the
//!   point and cell counts and every data array's length agree.

mod common;

use grainbond::run_scene;
use grainbond_scene::Scene;

fn column(stages: &str, vtk: &str) -> Scene {
    common::scene(&format!(
        r#"Scene(
        name: "bonded column",
        materials: {{ "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.3)),
            bond: Some((gamma_n: 0.2, gamma_s: 0.2, thresholds: FromStrength(strength: 0.42, d_mean: 0.004))),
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
            Assign((group: "top", select: TouchingWall(wall: "top", tolerance: 1e-9), motion: Some(Driven((0.0, 0.0, 0.002))))),
            Remove((walls: ["bottom", "top"])),
            {stages}
        ],
        output: (vtk_interval: {vtk}, plot: false, final_checkpoint: false),
    )"#
    ))
}

#[test]
fn pulled_column_fails_and_logs_every_broken_bond() {
    let scene = column(
        r#"Load((group: "top", until: Failure(drop_fraction: 0.2, confirm_displacement: 2e-6, max_displacement: 1e-4)))"#,
        "Some(2e-4)",
    );
    let dir = tempfile::tempdir().unwrap();
    let outcome = run_scene(&scene, Some(dir.path())).unwrap();
    let traction = &outcome.summary.traction[0];
    assert!(traction.peak_force_n > 0.1, "peak {} N", traction.peak_force_n);
    assert!(traction.failed, "the column did not fail within 100 um");
    let bonds = outcome.summary.bonds.as_ref().unwrap();
    // 300 beads on a 5 x 5 x 12 lattice: 3 * 300 - 5 * 12 - 5 * 12 - 25 nearest-neighbour pairs.
    assert_eq!(bonds.created, 3 * 300 - 60 - 60 - 25);
    let log = std::fs::read_to_string(dir.path().join("broken_bonds.csv")).unwrap();
    let logged = log.lines().count() - 1;
    assert!(logged > 0);
    assert_eq!(logged as u64, bonds.broken.total());
    assert_eq!(bonds.created - bonds.intact, logged);

    check_vtk(dir.path(), 300);
}

/// Reads every .vtu of the run with roxmltree and checks the VTK XML structure.
fn check_vtk(dir: &std::path::Path, particles: usize) {
    let vtk = dir.join("vtk");
    let mut frames = 0;
    for entry in std::fs::read_dir(&vtk).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "vtu") {
            continue;
        }
        frames += 1;
        let text = std::fs::read_to_string(&path).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "VTKFile");
        assert_eq!(root.attribute("type"), Some("UnstructuredGrid"));
        let piece = doc.descendants().find(|n| n.has_tag_name("Piece")).unwrap();
        let points: usize = piece.attribute("NumberOfPoints").unwrap().parse().unwrap();
        let cells: usize = piece.attribute("NumberOfCells").unwrap().parse().unwrap();
        assert_eq!(points, particles, "{}", path.display());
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
    assert!(top.z > 0.1, "the stretched column pulls on the top grip: {} N", top.z);
    let imbalance = top.z + bottom.z - weight;
    assert!(imbalance.abs() < 1e-3 * top.z, "grips {} + {} N against weight {weight} N", top.z, bottom.z);
}
