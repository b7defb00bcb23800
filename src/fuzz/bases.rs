//! The base inputs mutants are made from: the example scenes of `data/scenes/` for `check`,
//! and checkpoints of short runs of two of them for `resume`, made by this build of the engine
//! (so a checkpoint case id reproduces with the engine that made its base).

use super::harness::{Base, Target};
use grainbond_scene::{RunStage, Scene, Stage};
use std::path::Path;

/// The example scenes, by file name.
pub const SCENES: [(&str, &str); 3] = [
    ("bouncing_bead.ron", include_str!("../../data/scenes/bouncing_bead.ron")),
    ("hourglass.ron", include_str!("../../data/scenes/hourglass.ron")),
    ("single_bond.ron", include_str!("../../data/scenes/single_bond.ron")),
];

/// The example scenes as bases of `check`.
pub fn scene_bases() -> Vec<Base> {
    SCENES
        .iter()
        .map(|(name, text)| Base { name: name.to_string(), target: Target::Check, text: text.to_string() })
        .collect()
}

/// A checkpoint base: its name and how to make the run that writes it.
struct CheckpointRecipe {
    name: &'static str,
    scene: &'static str,
    adjust: fn(&mut Scene),
}

/// The checkpoints of `resume`: short runs, so that resuming one takes milliseconds.
const CHECKPOINTS: [CheckpointRecipe; 3] = [
    // The bead in free fall, 6 ms of 10 (it has not reached the floor: resuming is 4 ms).
    CheckpointRecipe { name: "bouncing_bead.mid", scene: SCENES[0].1, adjust: bead_mid_fall },
    // The bond under load, before it breaks; resuming pulls it to failure.
    CheckpointRecipe { name: "single_bond.mid", scene: SCENES[2].1, adjust: bond_mid_pull },
    // The bond test at its end: resuming has nothing left to run but the summary.
    CheckpointRecipe { name: "single_bond.end", scene: SCENES[2].1, adjust: |_| {} },
];

/// The bead scene shortened to 10 ms, recording every millisecond, its last checkpoint at 6 ms.
fn bead_mid_fall(scene: &mut Scene) {
    scene.stages = vec![Stage::Run(RunStage { duration: 0.01 })];
    scene.record.interval = 1e-3;
    mid_run_checkpoint(scene, 0.006);
}

/// The bond scene with its last checkpoint 1 ms into the pull (the bond breaks after 2 um,
/// 2 ms at 1 mm/s).
fn bond_mid_pull(scene: &mut Scene) {
    mid_run_checkpoint(scene, 1e-3);
}

/// A checkpoint every `interval` and none at the end; no plots.
fn mid_run_checkpoint(scene: &mut Scene, interval: f64) {
    scene.output.checkpoint_interval = Some(interval);
    scene.output.final_checkpoint = false;
}

/// Runs the checkpoint recipes into `dir/<name>/` and returns the checkpoints as bases of
/// `resume`.
pub fn write_checkpoint_bases(dir: &Path) -> Result<Vec<Base>, String> {
    for recipe in &CHECKPOINTS {
        let mut scene = Scene::from_ron(recipe.scene, recipe.name).map_err(|e| e.to_string())?;
        (recipe.adjust)(&mut scene);
        scene.output.plot = false;
        let out = dir.join(recipe.name);
        grainbond::run_scene(&scene, Some(&out)).map_err(|e| format!("{}: {e}", recipe.name))?;
    }
    read_checkpoint_bases(dir)
}

/// The checkpoint bases [`write_checkpoint_bases`] wrote into `dir`.
pub fn read_checkpoint_bases(dir: &Path) -> Result<Vec<Base>, String> {
    CHECKPOINTS
        .iter()
        .map(|recipe| {
            let path = dir.join(recipe.name).join("checkpoint.ron");
            let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(Base { name: recipe.name.to_string(), target: Target::Resume, text })
        })
        .collect()
}
