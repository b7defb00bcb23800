//! The Damping stage through the engine (docs/model.md section 5, "Damping"): a bead released
//! at rest just touching a floor under gravity, on an undamped contact (restitution 1). The
//! linear spring `k = 4 (5.1e7 N/m^2) a = 2.04e5 N/m` holds its weight at the overlap
//! `m g / k`; undamped the bead swings between no overlap and twice that for ever, under local
//! damping it comes to rest at `m g / k` (the weight is part of the net force damped). A run
//! stopped after the Damping stage resumes damped, to the same bits.

use grainbond::{Checkpoint, RunControl, RunError, resume, run_scene, run_scene_with};
use grainbond_geom::math::Real;
use grainbond_scene::Scene;

/// Bead radius (m), its mass (kg) and the contact's stiffness (N/m).
const A: Real = 1e-3;
const K: Real = 4.0 * 5.1e7 * A;

fn mass() -> Real {
    2600.0 * 4.0 / 3.0 * std::f64::consts::PI * A.powi(3)
}

/// The bead on its floor for 4 ms, with `stages` before the run, its height recorded every step.
fn scene(stages: &str) -> Scene {
    let text = format!(
        r#"(
    name: "a bead on a floor",
    materials: {{ "glass": (density: 2600.0, contact: (stiffness: Scaled, normal_damping: Restitution(1.0))) }},
    particles: [Explicit([(position: (0.0, 0.0, {A:?}), radius: {A:?}, material: "glass")])],
    walls: {{ "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") }},
    time_step: Fixed(7.3e-7),
    record: (interval: 0.0, probes: [ParticlePosition(0)]),
    stages: [{stages} Run((duration: 4e-3))],
)"#
    );
    Scene::from_ron(&text, "damping.ron").expect("a valid scene")
}

/// The overlaps the bead's recorded heights give over the last tenth of the run.
fn last_overlaps(outcome: &grainbond::RunOutcome) -> Vec<Real> {
    let table = &outcome.recorder.table;
    let z = table.columns().iter().position(|c| c == "position_m:0_z").expect("the height column");
    let rows: Vec<&[Real]> = table.rows().collect();
    rows[rows.len() - rows.len() / 10..].iter().map(|r| A - r[z]).collect()
}

#[test]
fn local_damping_brings_the_bead_to_rest_where_the_spring_holds_its_weight() {
    let rest = mass() * 9.81 / K;
    let undamped = last_overlaps(&run_scene(&scene(""), None).expect("the undamped run"));
    let swing = undamped.iter().fold(0.0, |m: Real, o| m.max((o - rest).abs()));
    assert!(swing > 0.9 * rest, "undamped, the bead swings by {swing:e} m about {rest:e} m");
    let damped = last_overlaps(&run_scene(&scene("Damping((local: 0.7)),"), None).expect("the damped run"));
    for o in damped {
        assert!((o / rest - 1.0).abs() < 1e-3, "damped, an overlap of {o:e} m against {rest:e} m");
    }
}

#[test]
fn a_damped_run_resumes_damped_to_the_same_bits() {
    let scene = scene("Damping((local: 0.3, viscous: 100.0)),");
    let whole = run_scene(&scene, None).expect("the whole run");
    let dir = std::env::temp_dir().join(format!("grainbond-damping-resume-{}", std::process::id()));
    let control = RunControl { max_steps: Some(2000), ..RunControl::default() };
    match run_scene_with(&scene, Some(&dir), &control) {
        Err(RunError::Stopped { .. }) => {}
        other => panic!("the run should stop at the step limit: {other:?}"),
    }
    let checkpoint = Checkpoint::read(&dir.join("checkpoint.ron")).expect("the checkpoint reads");
    let resumed = resume(checkpoint, Some(&dir)).expect("the resumed run");
    let rows = |o: &grainbond::RunOutcome| o.recorder.table.rows().map(<[Real]>::to_vec).collect::<Vec<_>>();
    assert_eq!(rows(&resumed), rows(&whole));
    std::fs::remove_dir_all(&dir).ok();
}
