//! Pins checkpoint and resume (issue: stages and outputs): a run resumed from the checkpoint
//! it wrote halfway through a load stage ends in bitwise the same state, with byte-identical
//! series.csv and broken_bonds.csv and the same traction result, as the uninterrupted run.

mod common;

use grainbond::{Checkpoint, resume, run_scene};

#[test]
fn resumed_run_equals_the_uninterrupted_run() {
    let scene = common::resumable_column(
        "(checkpoint_interval: Some(1.5e-3), final_checkpoint: false, vtk_interval: Some(5e-4), plot: false)",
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
