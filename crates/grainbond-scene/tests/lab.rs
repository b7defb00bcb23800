//! Pins the laboratory test scenes of `data/scenes/` to their specs: the file a user reads and
//! edits is the scene its spec's defaults build, field for field.

use grainbond_scene::{Scene, UcsSpec};
use std::path::Path;

fn scene_file(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes").join(name);
    Scene::from_file(&path).unwrap_or_else(|e| panic!("{name} reads: {e}"))
}

#[test]
fn the_ucs_scene_is_the_ucs_spec() {
    assert_eq!(
        scene_file("ucs.ron"),
        UcsSpec::default().scene(),
        "data/scenes/ucs.ron differs from UcsSpec::default()"
    );
}
