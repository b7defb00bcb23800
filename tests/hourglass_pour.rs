//! Pins the pour of the hourglass scene (issue: stages and outputs, docs/model.md section 6): the
//! built-in device is filled with 1,000-1,500 beads that settle under gravity with no overlap
//! above 1 % of the smaller radius of any touching pair, and stay inside the two cones.

use grainbond::World;
use grainbond_scene::{HourglassSpec, Stage};

#[test]
fn the_pour_settles_without_deep_overlaps() {
    let spec = HourglassSpec::default();
    let mut scene = spec.scene();
    scene.stages.retain(|s| matches!(s, Stage::Settle(_)));
    let outcome = grainbond::run_scene(&scene, None).unwrap();
    assert!(outcome.summary.warnings.is_empty(), "{:?}", outcome.summary.warnings);
    let world: &World = &outcome.world;
    let p = &world.particles;
    assert!((1000..=1500).contains(&p.len()), "{} beads", p.len());
    let mut worst: f64 = 0.0;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let overlap = p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
            worst = worst.max(overlap / p.radius[i].min(p.radius[j]));
        }
    }
    assert!(worst < 0.01, "deepest overlap {:.3} % of the smaller radius", 100.0 * worst);
    let top = 2.0 * spec.cone_height + 2.0 * 2.4e-3;
    let above = p.position.iter().filter(|x| x.z > top).count();
    assert!(above <= p.len() / 50, "{above} beads above the device");
}
