//! Pins the time-step guard and the watchdog (issue: engine core, test 8): a step of twice the
//! critical estimate (and above the exact limit) is refused before the run with both values in the
//! message; allowed with `allow_unstable_dt`, the run blows up and the watchdog stops it with
//! a clear error, leaving outputs without a NaN.

mod common;

use common::scene;
use grainbond::{RunError, World, run_scene};

/// A bead resting on a floor (its spring is twice as stiff as a bead pair's, against a mass
/// twice the pair's reduced mass: the same critical step), under gravity.
fn resting_bead(dt_factor: f64, allow: bool) -> grainbond_scene::Scene {
    scene(&format!(
        r#"Scene(
        name: "unstable bead",
        materials: {{ "glass": (density: 2600.0) }},
        particles: [Explicit([(position: (0.0, 0.0, 0.0019999), radius: 0.002, material: "glass")])],
        walls: {{ "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") }},
        time_step: Auto({dt_factor}),
        allow_unstable_dt: {allow},
        record: (interval: 0.0, probes: [KineticEnergy, ParticlePosition(0)]),
        stages: [Run((duration: 1.0))],
    )"#
    ))
}

#[test]
fn a_step_above_critical_is_refused_with_both_values() {
    let scene = resting_bead(2.0, false);
    let critical = World::build(&scene).unwrap().stability().critical;
    // The fastest mode of a bead on a wall couples sliding and rotation: omega^2 = k_t (1/m +
    // a^2/I) = 3.5 k_t/m with k_t = 4 k a. The estimate bounds it from above (block
    // Gershgorin, 2 (2.5 + sqrt(2.5)) k_pair/m with k_pair = 2 k a), so it is below 2/omega.
    let m = 2600.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.002f64.powi(3);
    let k_pair = 5.1e7 * 4e-3;
    let exact = 2.0 / (7.0 * k_pair / m).sqrt();
    let bound = 2.0 / (2.0 * (2.5 + 2.5f64.sqrt()) * k_pair / m).sqrt();
    assert!((critical / bound - 1.0).abs() < 1e-12, "critical step {critical}, expected {bound}");
    assert!(critical < exact && critical > 0.9 * exact, "{critical} against the exact {exact}");
    // Twice the bound is above the exact limit too, which the refusal names (to the overlap's
    // correction of the lever).
    match World::from_scene(&scene) {
        Err(RunError::UnstableTimeStep { dt, critical: c, .. }) => {
            assert!((dt / (2.0 * critical) - 1.0).abs() < 1e-12);
            assert!((c / exact - 1.0).abs() < 1e-4, "the refusal's critical step {c}, exact {exact}");
            let message = World::from_scene(&scene).unwrap_err().to_string();
            assert!(message.contains(&format!("{dt:e}")) && message.contains(&format!("{c:e}")), "{message}");
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    assert!(World::from_scene(&resting_bead(0.9, false)).is_ok());
}

/// A bonded pair of beads, one spinning: the spin excites the bond's fastest mode, shear
/// coupled with rotation (omega^2 = 7 k_s/m), which twice the critical step makes unstable.
fn spinning_bonded_pair(dt_factor: f64) -> grainbond_scene::Scene {
    scene(&format!(
        r#"Scene(
        name: "unstable bonded pair",
        materials: {{ "glass": (density: 2600.0, bond: Some(())) }},
        particles: [Explicit([
            (position: (0.0, 0.0, 0.0), radius: 0.002, material: "glass", spin: (0.0, 5.0, 0.0)),
            (position: (0.0, 0.0, 0.004), radius: 0.002, material: "glass"),
        ])],
        gravity: (0.0, 0.0, 0.0),
        time_step: Auto({dt_factor}),
        allow_unstable_dt: true,
        record: (interval: 0.0, probes: [KineticEnergy, ParticleSpin(0)]),
        stages: [Bond((material: "glass", tolerance: 1e-9)), Run((duration: 0.01))],
    )"#
    ))
}

#[test]
fn the_watchdog_stops_an_unstable_run_before_any_nan() {
    // At 0.9 of the critical step the same pair runs to the end.

    run_scene(&spinning_bonded_pair(0.9), None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let error = run_scene(&spinning_bonded_pair(2.0), Some(dir.path())).unwrap_err();
    assert!(matches!(error, RunError::Diverged { .. }), "{error}");
    assert!(error.to_string().contains("unstable"), "{error}");
    let series = std::fs::read_to_string(dir.path().join("series.csv")).unwrap();
    let summary = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    assert!(series.lines().count() >= 2, "the series up to the stop is written");
    for text in [&series, &summary] {
        let lower = text.to_lowercase();
        assert!(!lower.contains("nan") && !lower.contains("inf"), "non-finite value written");
    }
    assert!(summary.contains("unstable"));
}

/// Twenty-five beads resting on a floor, 1 mm apart, under a ceiling that comes down on them
/// at 5 cm/s (`ceiling: false`: none).
fn beads_under_a_ceiling(dt: f64, ceiling: bool) -> grainbond_scene::Scene {
    let beads: String = (0..25)
        .map(|k| {
            let (x, y) = ((k % 5) as f64 * 0.005, (k / 5) as f64 * 0.005);
            format!("(position: ({x:e}, {y:e}, 0.0019999), radius: 0.002, material: \"glass\"),")
        })
        .collect();
    let ceiling = if ceiling {
        r#""ceiling": (shape: Plane((point: (0.0, 0.0, 0.0041), normal: (0.0, 0.0, -1.0))), material: "glass",
            velocity: (0.0, 0.0, -0.05)),"#
    } else {
        ""
    };
    scene(&format!(
        r#"Scene(
        name: "beads under a ceiling",
        materials: {{ "glass": (density: 2600.0) }},
        particles: [Explicit([{beads}])],
        walls: {{
            "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
            {ceiling}
        }},
        time_step: Fixed({dt:e}),
        record: (interval: 1e-3, probes: [KineticEnergy]),
        stages: [Run((duration: 0.004))],
        output: (final_checkpoint: false, plot: false),
    )"#
    ))
}

/// The time step is judged again as contacts form: a bead on a floor slides and rolls at
/// `omega^2 = 3.5 k_t/m` (`k_t = 4 k a`); pressed between floor and ceiling, its sliding and
/// rolling part, and it rolls at `2 k_t a^2/I = 5 k_t/m`. A step of 0.9 times the first limit
/// is accepted at the start and runs on the floor alone; once the ceiling has reached the beads
/// (50 touching pairs, 25 at the start) it is 1.08 times the limit, and the run is refused,
/// naming the stage, the time, the contacts and the limit.
#[test]
fn a_step_is_judged_again_as_contacts_form() {
    let m = 2600.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.002f64.powi(3);
    let k_t = 4.0 * 5.1e7 * 0.002;
    let on_the_floor = 2.0 / (3.5 * k_t / m).sqrt();
    let dt = 0.9 * on_the_floor;
    assert!(run_scene(&beads_under_a_ceiling(dt, false), None).is_ok());
    match run_scene(&beads_under_a_ceiling(dt, true), None) {
        Err(RunError::Stage { stage, reason, .. }) => {
            assert_eq!(stage, "stages[0] (Run)");
            assert!(reason.contains("50 touching pairs") && reason.contains("judged again"), "{reason}");
            let critical = 2.0 / (5.0 * k_t / m).sqrt();
            assert!(reason.contains(&format!("{dt:e}")), "{reason}");
            let limit: f64 =
                reason.split("stability limit ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
            assert!((limit / critical - 1.0).abs() < 1e-3, "limit {limit}, expected {critical}");
        }
        other => panic!("expected a refusal once the ceiling touches, got {other:?}"),
    }
}
