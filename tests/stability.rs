//! Pins the time-step guard and the watchdog (issue: engine core, test 8): a step of twice the
//! critical estimate `2/sqrt(2 k z/m)` is refused before the run with both values in the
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
    let m = 2600.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.002f64.powi(3);
    let expected = 2.0 / (2.0 * 5.1e7 * 4e-3 / m).sqrt();
    assert!((critical / expected - 1.0).abs() < 1e-12, "critical step {critical}, expected {expected}");
    match World::from_scene(&scene) {
        Err(RunError::UnstableTimeStep { dt, critical: c, .. }) => {
            assert!((dt / (2.0 * c) - 1.0).abs() < 1e-12);
            let message = World::from_scene(&scene).unwrap_err().to_string();
            assert!(message.contains(&format!("{dt:e}")) && message.contains(&format!("{c:e}")), "{message}");
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    assert!(World::from_scene(&resting_bead(0.9, false)).is_ok());
}

#[test]
fn the_watchdog_stops_an_unstable_run_before_any_nan() {
    let dir = tempfile::tempdir().unwrap();
    let error = run_scene(&resting_bead(2.0, true), Some(dir.path())).unwrap_err();
    assert!(matches!(error, RunError::Diverged { .. }), "{error}");
    assert!(error.to_string().contains("unstable"), "{error}");
    let series = std::fs::read_to_string(dir.path().join("series.csv")).unwrap();
    let summary = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    assert!(series.lines().count() > 2, "the series up to the stop is written");
    for text in [&series, &summary] {
        let lower = text.to_lowercase();
        assert!(!lower.contains("nan") && !lower.contains("inf"), "non-finite value written");
    }
    assert!(summary.contains("unstable"));
}
