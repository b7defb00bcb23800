//! Pins bond strengths drawn from a data file (issue: solid bonds): the values of
//! `bond_strength_file` become the bonds' strength distribution, every bond's tensile
//! threshold is one of them (scaled so their mean is the material's C), and a bad line is
//! refused with the file, the line and the reason.

use grainbond::World;
use grainbond_scene::Scene;
use std::collections::BTreeSet;

const SCENE: &str = r#"Scene(
    name: "strengths from a file",
    materials: { "glass": (
        density: 2600.0,
        bond: Some((thresholds: FromStrength(strength: 0.42, d_mean: 0.004))),
        bond_strength_file: Some("strengths.txt"),
    ) },
    particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: (6, 6, 6), radius: 0.002, material: "glass"))],
    time_step: Auto(0.5),
    stages: [Bond((material: "glass", tolerance: 1e-9))],
)"#;

fn scene_with(strengths: &str) -> (tempfile::TempDir, Result<Scene, grainbond_scene::SceneError>) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.ron"), SCENE).unwrap();
    std::fs::write(dir.path().join("strengths.txt"), strengths).unwrap();
    let scene = Scene::from_file(&dir.path().join("scene.ron"));
    (dir, scene)
}

#[test]
fn bonds_draw_their_strength_from_the_file() {
    // Three test values (not measurements): mean 0.4 N.
    let (_dir, scene) = scene_with("# strength (N)\n0.2\n0.4 # a comment\n\n0.6\n");
    let outcome = grainbond::run_scene(&scene.unwrap(), None).unwrap();
    let world: &World = &outcome.world;
    let store = &world.bonds.as_ref().unwrap().store;
    assert_eq!(store.len(), 3 * 36 * 5);
    let drawn: BTreeSet<u64> = (0..store.len()).map(|k| (store.state(k).thresholds.c_n * 1e9).round() as u64).collect();
    let expected: BTreeSet<u64> = [0.2, 0.4, 0.6].iter().map(|v| (0.42 * v / 0.4 * 1e9_f64).round() as u64).collect();
    assert_eq!(drawn, expected, "every bond takes one of the file's values, and all of them occur");
}

#[test]
fn a_bad_line_names_the_file_and_the_line() {
    let (_dir, scene) = scene_with("0.2\nstrong\n");
    let message = scene.unwrap_err().to_string();
    assert!(
        message.contains("bond_strength_file") && message.contains("strengths.txt:2") && message.contains("strong")
    );
    let (_dir, scene) = scene_with("0.2\n-0.1\n");
    assert!(scene.unwrap_err().to_string().contains("positive"));
}
