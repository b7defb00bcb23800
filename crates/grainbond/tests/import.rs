//! Packings made elsewhere (issue #29): particles read from CSV tables and LAMMPS data files
//! keep their ids, gaps and all, and every place that names a particle (selections, probes,
//! groups, bonds, checkpoints) names it by them; bonds come from a list; and an exported bonded
//! state reads back to the same positions to the bit and the same bonds.

use grainbond::export::{bonded_state, packing, script::write_lammps, write_csv};
use grainbond::{Checkpoint, RunOutcome, World, run_scene};
use grainbond_geom::ParticleId;
use grainbond_geom::math::Vector;
use grainbond_scene::{HourglassSpec, Material, Scene, Selection};
use std::path::Path;

/// Writes `files` into `dir` and reads the scene `text` from `dir/scene.ron`.
fn scene_in(dir: &Path, text: &str, files: &[(&str, &str)]) -> Result<Scene, String> {
    for (name, content) in files {
        std::fs::write(dir.join(name), content).unwrap();
    }
    std::fs::write(dir.join("scene.ron"), text).unwrap();
    Scene::from_file(&dir.join("scene.ron")).map_err(|e| e.to_string())
}

/// Four touching beads along x with ids 10, 3, 25, 7 (10 fixed in group `left`), and one
/// listed bead after them, which takes id 26.
const PACKING: &str = "# four beads in a row\nid,x,y,z,radius,group,motion\n10,0,0,0,0.002,left,fixed\n\
                       3,0.004,0,0,0.002,,\n25,0.008,0,0,0.002,,free\n7,0.012,0,0,0.002,,\n";

fn chain_scene(bonds: &str) -> String {
    format!(
        r#"Scene(
    name: "imported chain",
    materials: {{ "glass": (density: 2600.0, bond: Some(())) }},
    particles: [
        Csv((file: "packing.csv", material: "glass")),
        Explicit([(position: (0.0, 0.01, 0.0), radius: 0.002, material: "glass")]),
    ],
    gravity: (0.0, 0.0, 0.0),
    time_step: Fixed(1e-7),
    record: (interval: 0.0, probes: [ParticlePosition(25), GroupForce("left")]),
    stages: [
        Bond((material: "glass", tolerance: 1e-9, pairs: {bonds})),
        Assign((group: "picked", select: Ids([26, 25]))),
        Run((duration: 1e-6)),
    ],
)"#
    )
}

/// The intact bonds of `world` as pairs of ids.
fn bond_ids(world: &World) -> Vec<[ParticleId; 2]> {
    let bonds = world.bonds.as_ref().unwrap();
    let mut pairs: Vec<[ParticleId; 2]> = (0..bonds.store.len())
        .filter(|&k| !bonds.store.is_broken(k))
        .map(|k| {
            let (i, j) = bonds.store.pair(k);
            let (i, j) = (world.id(grainbond_geom::Slot(i)), world.id(grainbond_geom::Slot(j)));
            [i.min(j), i.max(j)]
        })
        .collect();
    pairs.sort_unstable();
    pairs
}

fn ids(list: &[u32]) -> Vec<ParticleId> {
    list.iter().map(|&i| ParticleId(i)).collect()
}

#[test]
fn imported_ids_with_gaps_name_the_particles_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    let files = [("packing.csv", PACKING), ("bonds.csv", "i,j\n10,3\n25,3\n")];
    let scene = scene_in(dir.path(), &chain_scene(r#"Csv((file: "bonds.csv"))"#), &files).unwrap();
    assert_eq!(scene.particle_ids().unwrap(), ids(&[10, 3, 25, 7, 26]));
    let out = dir.path().join("out");
    let RunOutcome { world, recorder, .. } = run_scene(&scene, Some(&out)).unwrap();
    // The listed pairs only: 25-7 touches too, but is not listed.
    assert_eq!(bond_ids(&world), [[ParticleId(3), ParticleId(10)], [ParticleId(3), ParticleId(25)]]);
    assert_eq!(world.group("left").unwrap().members, ids(&[10]));
    assert_eq!(world.group("picked").unwrap().members, ids(&[25, 26]));
    assert_eq!(world.particle(ParticleId(26)).unwrap().position, Vector::new(0.0, 0.01, 0.0));
    assert_eq!(world.particle(ParticleId(7)).unwrap().position, Vector::new(0.012, 0.0, 0.0));
    assert!(world.particle(ParticleId(4)).is_none());
    assert_eq!(world.particle_ids().collect::<Vec<_>>(), ids(&[3, 7, 10, 25, 26]));
    let refused = world.select(&Selection::Ids(ids(&[4]))).unwrap_err().to_string();
    assert_eq!(refused, "particle 4 does not exist (ids run from 3 to 26, with gaps)");
    // The probe of particle 25 reads its x, 0.008 m (nothing moves: no force but the bonds').
    let x = recorder.table.columns().iter().position(|c| c == "position_m:25_x").unwrap();
    assert_eq!(recorder.table.rows().last().unwrap()[x], 0.008);
    // The checkpoint carries what the files held and is accepted against its scene.
    let checkpoint = Checkpoint::read(&out.join("checkpoint.ron")).unwrap();
    assert_eq!(checkpoint.scene, scene);
    assert_eq!(checkpoint.world.particle_ids().collect::<Vec<_>>(), ids(&[3, 7, 10, 25, 26]));
}

#[test]
fn an_unknown_probe_id_is_refused_with_the_ids_there_are() {
    let dir = tempfile::tempdir().unwrap();
    let text = chain_scene("Touching").replace("ParticlePosition(25)", "ParticlePosition(5)");
    let scene = scene_in(dir.path(), &text, &[("packing.csv", PACKING)]).unwrap();
    let refused = run_scene(&scene, None).unwrap_err().to_string();
    assert!(refused.ends_with(
        "`record.probes[0]`: particle 5 does not exist (ids run from 3 to 26, with gaps) (the scene has 5 particles)"
    ), "{refused}");
}

#[test]
fn bad_imports_are_refused_naming_file_line_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let refusal = |scene: &str, files: &[(&str, &str)]| scene_in(dir.path(), scene, files).unwrap_err();
    let csv = dir.path().join("packing.csv").display().to_string();
    // The listed bead after the table takes id 26; a second table giving 26 again is refused.
    let twice = chain_scene("Touching").replace(
        "Explicit([(position: (0.0, 0.01, 0.0), radius: 0.002, material: \"glass\")]),",
        "Explicit([(position: (0.0, 0.01, 0.0), radius: 0.002, material: \"glass\")]),\n        \
         Csv((file: \"more.csv\", material: \"glass\")),",
    );
    let more = dir.path().join("more.csv").display().to_string();
    assert_eq!(
        refusal(&twice, &[("packing.csv", PACKING), ("more.csv", "id,x,y,z,radius\n30,1,1,1,0.002\n26,0,1,0,0.002\n")]),
        format!(
            "{}: `particles[2].file`: {more}:3: id 26 is given twice: an earlier source without ids numbers its \
             particles 26 to 26",
            dir.path().join("scene.ron").display()
        )
    );
    let bad_radius = PACKING.replace("7,0.012,0,0,0.002", "7,0.012,0,0,-0.002");
    let message = refusal(&chain_scene("Touching"), &[("packing.csv", &bad_radius)]);
    assert!(message.ends_with(&format!("{csv}:6: id 7: radius: must lie in [1e-9, 1000] m (got -0.002)")), "{message}");
    let sand = "id,x,y,z,radius,material\n1,0,0,0,0.002,glass\n2,0.004,0,0,0.002,sand\n";
    let message = refusal(&chain_scene("Touching"), &[("packing.csv", sand)]);
    assert!(
        message.ends_with(&format!("{csv}:3: id 2: material: unknown material `sand` (known: glass)")),
        "{message}"
    );
    let list = dir.path().join("bonds.csv").display().to_string();
    let listed = chain_scene(r#"Csv((file: "bonds.csv"))"#);
    assert_eq!(
        refusal(&listed, &[("packing.csv", PACKING), ("bonds.csv", "i,j\n10,3\n3,4\n")]),
        format!(
            "{}: `stages[0] (Bond).pairs.file`: {list}:3: column 2 (`j`): `4` is not the id of a particle of the scene",
            dir.path().join("scene.ron").display()
        )
    );
    // A listed pair apart by more than the tolerance is refused when the stage bonds.
    let scene = scene_in(dir.path(), &listed, &[("packing.csv", PACKING), ("bonds.csv", "i,j\n10,25\n")]).unwrap();
    let message = run_scene(&scene, None).unwrap_err().to_string();
    assert!(
        message.ends_with(
            "bonds.csv: the listed pair 10,25 lies 4e-3 m apart, beyond the Bond stage's tolerance of 1e-9 m \
             (accepted: an overlap above -tolerance, the gap the model bonds across, docs/model.md section 4)"
        ),
        "{message}"
    );
}

/// A bonded lattice that falls for a while before it bonds, so its positions are no round numbers.
const LATTICE: &str = r#"Scene(
    name: "falling lattice",
    materials: { "glass": (density: 2600.0, bond: Some(())) },
    particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: (3, 2, 2), radius: 0.002, material: "glass"))],
    time_step: Fixed(1e-6),
    stages: [
        Run((duration: 2e-4)),
        Assign((group: "bottom", select: Region(Box(min: (-1.0, -1.0, -1.0), max: (1.0, 1.0, 0.001))), motion: Some(Fixed))),
        Bond((material: "glass", tolerance: 1e-9)),
        Run((duration: 1e-3)),
    ],
)"#;

#[test]
fn an_exported_packing_reads_back_to_the_same_bits_and_bonds() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_in(dir.path(), LATTICE, &[]).unwrap();
    let world = bonded_state(&scene).unwrap();
    assert_eq!(world.step, 200);
    write_csv(&world, &scene, &dir.path().join("export")).unwrap();
    let imported = r#"Scene(
    name: "imported lattice",
    materials: { "glass": (density: 2600.0, bond: Some(())) },
    particles: [Csv((file: "export/particles.csv", material: "glass"))],
    time_step: Fixed(1e-6),
    stages: [Bond((material: "glass", tolerance: 1e-9, pairs: Csv((file: "export/bonds.csv"))))],
)"#;
    let again = scene_in(dir.path(), imported, &[]).unwrap();
    let read = bonded_state(&again).unwrap();
    let (before, bonds_before) = packing(&world, &scene).unwrap();
    let (after, bonds_after) = packing(&read, &again).unwrap();
    assert_eq!(bonds_before.len(), 20, "the 3 x 2 x 2 lattice's neighbour pairs");
    assert_eq!(bonds_after, bonds_before);
    assert_eq!(after, before);
    for (a, b) in after.iter().zip(&before) {
        assert_eq!(a.position.map(f64::to_bits), b.position.map(f64::to_bits));
    }
    let bottom = &world.group("bottom").unwrap().members;
    assert_eq!((bottom.len(), &read.group("bottom").unwrap().members), (6, bottom));
}

/// The hourglass material under the LAMMPS mapping's bond (linear sum, midpoint contact).
fn lammps_material() -> String {
    let mut spec = HourglassSpec::default();
    spec.bond.criterion = grainbond_bond::Criterion::LinearSum;
    spec.bond.contact_point = grainbond_geom::ContactPoint::Midpoint;
    let material =
        Material { density: spec.density, contact: spec.contact, bond: Some(spec.bond), bond_strength_file: None };
    ron::to_string(&material).unwrap()
}

#[test]
fn a_lammps_export_reads_back_with_its_ids_positions_and_bonds() {
    let dir = tempfile::tempdir().unwrap();
    let scene =
        scene_in(dir.path(), &LATTICE.replace("(density: 2600.0, bond: Some(()))", &lammps_material()), &[]).unwrap();
    let world = bonded_state(&scene).unwrap();
    write_lammps(&world, &scene, &dir.path().join("lammps")).unwrap();
    let script = std::fs::read_to_string(dir.path().join("lammps/in.sample")).unwrap();
    assert!(script.contains("read_data       sample.data") && script.contains("Where the codes differ"), "{script}");
    let imported = format!(
        r#"Scene(
    name: "from LAMMPS",
    materials: {{ "glass": {} }},
    particles: [LammpsData((file: "lammps/sample.data", material: "glass"))],
    time_step: Fixed(1e-6),
    stages: [Bond((material: "glass", tolerance: 1e-9, pairs: LammpsData))],
)"#,
        lammps_material()
    );
    let again = scene_in(dir.path(), &imported, &[]).unwrap();
    // LAMMPS ids start at 1: particle k is atom k + 1.
    assert_eq!(again.particle_ids().unwrap(), (1..=12).map(ParticleId).collect::<Vec<_>>());
    let read = bonded_state(&again).unwrap();
    let shifted: Vec<[ParticleId; 2]> =
        bond_ids(&world).iter().map(|[i, j]| [ParticleId(i.0 + 1), ParticleId(j.0 + 1)]).collect();
    assert_eq!(bond_ids(&read), shifted);
    for id in world.particle_ids() {
        let (a, b) = (world.particle(id).unwrap(), read.particle(ParticleId(id.0 + 1)).unwrap());
        assert_eq!(a.position.map(f64::to_bits), b.position.map(f64::to_bits), "particle {id}");
        assert_eq!(a.velocity.map(f64::to_bits), b.velocity.map(f64::to_bits), "particle {id}");
    }
    // Written again, the LAMMPS sample keeps its own ids and positions (the atom types, which
    // tell fixed atoms, are not read back: every imported atom is free).
    write_lammps(&read, &again, &dir.path().join("twice")).unwrap();
    let atoms = |d: &str| {
        let text = std::fs::read_to_string(dir.path().join(d).join("sample.data")).unwrap();
        let section = text.split("Atoms # bpm/sphere").nth(1).unwrap().split("Velocities").next().unwrap().to_string();
        let rows: Vec<Vec<String>> = section
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split_whitespace().enumerate().filter(|(c, _)| *c != 2).map(|(_, f)| f.to_string()).collect())
            .collect();
        rows
    };
    assert_eq!(atoms("twice"), atoms("lammps"));
    assert_eq!(atoms("lammps").len(), 12);
}
