//! Pins checkpoint and resume (issue: stages and outputs): a run resumed from the checkpoint
//! it wrote halfway through a load stage ends in bitwise the same state, with byte-identical
//! series.csv and broken_bonds.csv and the same traction result, as the uninterrupted run.

mod common;

use grainbond::{Checkpoint, resume, run_scene};

#[test]
fn resumed_run_equals_the_uninterrupted_run() {
    let scene = common::scene(
        r#"Scene(
        name: "resumable column",
        materials: { "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.3), mu_r: 0.1, mu_o: 0.1),
            bond: Some((strength: Normal(mean: 0.42, std_dev: 0.2, floor: 0.05), strength_seed: 3)),
        ) },
        particles: [Lattice((origin: (0.002, 0.002, 0.002), spacing: 0.004, counts: (3, 3, 8), radius: 0.002, material: "glass"))],
        walls: {
            "bottom": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
            "top": (shape: Plane((point: (0.0, 0.0, 0.032), normal: (0.0, 0.0, -1.0))), material: "glass"),
        },
        time_step: Auto(0.3),
        record: (interval: 5e-5, probes: [GroupForce("top"), BondsBroken, KineticEnergy]),
        stages: [
            Bond((material: "glass", tolerance: 1e-9)),
            Assign((group: "bottom", select: TouchingWall(wall: "bottom", tolerance: 1e-9), motion: Some(Fixed))),
            Assign((group: "top", select: TouchingWall(wall: "top", tolerance: 1e-9), motion: Some(Driven((0.0, 0.001, 0.002))))),
            Remove((walls: ["bottom", "top"])),
            Load((group: "top", until: Displacement(6e-6))),
            Run((duration: 1e-3)),
        ],
        output: (checkpoint_interval: Some(1.5e-3), final_checkpoint: false, vtk_interval: Some(5e-4), plot: false),
    )"#,
    );
    let whole = tempfile::tempdir().unwrap();
    let a = run_scene(&scene, Some(whole.path())).unwrap();
    // Resume in a copy of the output folder, as `grainbond resume` does in place: the files
    // written after the checkpoint are written again.
    let resumed = tempfile::tempdir().unwrap();
    copy_dir(whole.path(), resumed.path());
    let checkpoint = Checkpoint::read(&resumed.path().join("checkpoint.ron")).unwrap();
    assert!(checkpoint.world.step > 0 && checkpoint.world.step < a.world.step, "the checkpoint lies inside the run");
    let b = resume(checkpoint, Some(resumed.path())).unwrap();

    assert_eq!(ron::to_string(&a.world).unwrap(), ron::to_string(&b.world).unwrap(), "final states differ");
    for file in ["series.csv", "broken_bonds.csv", "vtk/particles.pvd", "vtk/bonds_00005.vtu"] {
        let left = std::fs::read(whole.path().join(file)).unwrap();
        let right = std::fs::read(resumed.path().join(file)).unwrap();
        assert!(left == right, "{file} differs");
    }
    let json = |o: &grainbond::RunOutcome| serde_json::to_string(&(&o.summary.traction, &o.summary.bonds)).unwrap();
    assert_eq!(json(&a), json(&b));
    assert!(a.summary.bonds.as_ref().unwrap().broken.total() > 0, "the test must break bonds to mean anything");
}

fn copy_dir(from: &std::path::Path, to: &std::path::Path) {
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            std::fs::create_dir_all(&target).unwrap();
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}
