//! Pins `check`'s verdict to `run`'s (issue: every input gets an answer): a poured packing
//! whose fixed step is safe while it settles and unsafe once bonded is refused by both, after
//! the same Bond stage and with the same message, and accepted by both at a smaller step; the
//! built-in scene passes check on the 2,709 bonds the main job makes; and a time step that
//! rounds to zero, one that takes more than 1e12 steps, and a driven bead whose steps are
//! lost to rounding are refused by both with what to fix.

mod common;

use grainbond::{CheckOptions, RunError, check_scene, run_scene};
use grainbond_scene::Scene;

/// 300 beads poured into a box and settled, then bonded and run briefly, at `time_step`.
fn poured(time_step: &str) -> Scene {
    common::scene(&format!(
        r#"Scene(
        name: "poured box",
        materials: {{ "glass": (density: 2600.0, contact: (normal_damping: Restitution(0.2)),
            bond: Some((k_n: 2.04e8, k_s: 2.04e8, thresholds: FromStrength(strength: 0.42, d_mean: 4e-3)))) }},
        particles: [RandomBox((min: (0.0, 0.0, 0.0), max: (0.03, 0.03, 0.06), count: 300,
            diameters: Uniform(3.6e-3, 4.4e-3), material: "glass", seed: 5))],
        walls: {{
            "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
            "x0": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (1.0, 0.0, 0.0))), material: "glass"),
            "x1": (shape: Plane((point: (0.03, 0.0, 0.0), normal: (-1.0, 0.0, 0.0))), material: "glass"),
            "y0": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 1.0, 0.0))), material: "glass"),
            "y1": (shape: Plane((point: (0.0, 0.03, 0.0), normal: (0.0, -1.0, 0.0))), material: "glass"),
        }},
        time_step: {time_step},
        stages: [
            Settle((kinetic_energy_per_particle: 1e-9, min_time: 0.02, max_time: 0.2)),
            Bond((material: "glass", tolerance: 1e-5)),
            Run((duration: 1e-3)),
        ],
        output: (final_checkpoint: false, plot: false),
    )"#
    ))
}

#[test]
fn check_refuses_a_step_unsafe_after_bonding_as_run_does_and_accepts_a_safe_one() {
    // The bonds are four times as stiff as the contacts: 0.6 of the start's exact limit (one
    // pair) is safe while the packing settles (its limit, judged again as contacts form, stays
    // above 0.65 of the pair's) and unsafe once it is bonded.
    let start = check_scene(&poured("Auto(0.5)"), &CheckOptions::default()).unwrap();
    let critical = start.verdicts[0].exact.unwrap().critical;
    let bonded = &start.verdicts[1];
    assert!(bonded.bonds > 300 && !bonded.estimated, "{} bonds", bonded.bonds);
    assert!(bonded.exact.unwrap().critical < 0.45 * critical, "bonding stiffens the packing");
    let unsafe_after = poured(&format!("Fixed({:e})", 0.6 * critical));

    let checked = check_scene(&unsafe_after, &CheckOptions::default()).unwrap_err();
    let ran = run_scene(&unsafe_after, None).unwrap_err();
    assert!(matches!(checked, RunError::UnstableTimeStep { .. }), "{checked}");
    assert_eq!(checked.to_string(), ran.to_string());

    let safe = poured(&format!("Fixed({:e})", 0.9 * bonded.limit));
    let report = check_scene(&safe, &CheckOptions::default()).unwrap();
    assert!(report.verdicts.iter().all(|v| v.dt <= v.limit));
    let outcome = run_scene(&safe, None).unwrap();
    assert_eq!(outcome.summary.bonds.as_ref().unwrap().created, report.verdicts[1].bonds);
    // The dry run is the run's own start: the same steps up to the Bond stage.
    assert_eq!(report.dry_run.unwrap().0, outcome.summary.stages[1].steps + outcome.summary.stages[0].steps);
    assert!(
        report.steps >= outcome.summary.steps as f64,
        "{} steps at most, {} run",
        report.steps,
        outcome.summary.steps
    );
}

#[test]
fn a_dry_run_cut_short_bonds_the_packing_it_reached_and_says_so() {
    let options = CheckOptions { dry_run_steps: Some(0), ..CheckOptions::default() };
    let report = check_scene(&poured("Auto(0.5)"), &options).unwrap();
    let bonded = &report.verdicts[1];
    // 300 beads scattered in the box before the pour: few touch.
    assert!(bonded.estimated && bonded.bonds < 100, "{} bonds", bonded.bonds);
}

#[test]
fn the_built_in_scene_passes_check_on_the_main_jobs_bonds() {
    let scene = Scene::from_ron(include_str!("../data/scenes/hourglass.ron"), "hourglass.ron").unwrap();
    let report = check_scene(&scene, &CheckOptions::default()).unwrap();
    let bonded = &report.verdicts[1];
    assert_eq!(bonded.bonds, 2709, "the main job creates 2,709 bonds");
    assert!(!bonded.estimated && bonded.dt <= bonded.limit);
    // At most: the pour's 1.5 s, the hang's 10 ms, the pull's 1 mm at 1 mm/s and the parting's
    // ramp to 0.1 m/s at one g and 5 mm: 4.59e5 steps of 5.6e-6 s.
    assert!(report.steps > 5e4 && report.steps < 4.6e5, "{} steps", report.steps);
    assert!(report.wall_time_s.is_finite() && report.wall_time_s > 0.0);
}

/// Both check and run refuse `scene`; the message names `field` and holds `words`.
fn refused_by_both(scene: &Scene, field: &str, words: &[&str]) {
    let checked = check_scene(scene, &CheckOptions::default()).unwrap_err().to_string();
    let ran = run_scene(scene, None).unwrap_err().to_string();
    assert_eq!(checked, ran);
    assert!(checked.contains(field) && words.iter().all(|w| checked.contains(w)), "{checked}");
}

const BEAD: &str = r#"Scene(
    name: "one bead",
    materials: { "glass": (density: 2600.0, contact: (k_n: KN)) },
    particles: [Explicit([(position: (0.0, 0.0, Z), radius: 0.002, material: "glass", motion: MOTION)])],
    gravity: (0.0, 0.0, 0.0),
    time_step: STEP,
    stages: [STAGE],
)"#;

fn bead(kn: &str, z: &str, motion: &str, step: &str, stage: &str) -> Scene {
    let text = BEAD.replace("KN", kn).replace("Z", z).replace("MOTION", motion).replace("STEP", step);
    common::scene(&text.replace("STAGE", stage))
}

#[test]
fn a_step_that_rounds_to_zero_is_refused() {
    // k_n = 1e308: omega^2 = k/m overflows, the critical step is 0 s.
    let scene = bead("1e308", "0.0", "Free", "Auto(0.1)", "Run((duration: 1e-3))");
    refused_by_both(&scene, "time_step", &["Auto(1e-1)", "is 0e0 s", "positive"]);
}

#[test]
fn a_run_of_more_than_1e12_steps_is_refused_naming_its_stage() {
    // k_n = 1e40 makes the critical step some 1e-22 s.
    let scene = bead("1e40", "0.0", "Free", "Auto(0.1)", "Run((duration: 1e-3))");
    refused_by_both(&scene, "stages[0] (Run)", &["steps", "at most 1e12"]);
}

#[test]
fn a_driven_bead_whose_steps_are_lost_to_rounding_is_refused() {
    // 900 km out, coordinates resolve 2e-10 m: a 1e-5 m/s pull moves 5.6e-11 m a step.
    let scene = bead("5.1e7", "9e5", "Driven((0.0, 0.0, 1e-5))", "Fixed(5.6e-6)", "Run((duration: 1e-3))");
    refused_by_both(&scene, "particles[0][0].motion", &["9e5 m", "lost to rounding"]);
    // Near the origin the same motion runs.
    let near = bead("5.1e7", "0.1", "Driven((0.0, 0.0, 1e-5))", "Fixed(5.6e-6)", "Run((duration: 1e-3))");
    assert!(run_scene(&near, None).is_ok());
}
