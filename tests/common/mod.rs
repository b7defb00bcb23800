//! Helpers shared by the workspace tests.
#![allow(dead_code)]

use grainbond::World;
use grainbond_scene::Scene;

/// Parses a scene given as RON text, panicking with the parser's message.
pub fn scene(text: &str) -> Scene {
    Scene::from_ron(text, "test.ron").unwrap_or_else(|e| panic!("{e}"))
}

/// Builds the world of a RON scene.
pub fn world(text: &str) -> World {
    World::from_scene(&scene(text)).unwrap_or_else(|e| panic!("{e}"))
}

/// A bonded column of 3 x 3 x 8 beads, gripped at both ends and pulled until bonds break, then
/// left to ring for 1 ms; its `output` settings as given (RON).
pub fn resumable_column(output: &str) -> Scene {
    scene(&format!(
        r#"Scene(
        name: "resumable column",
        materials: {{ "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.3), mu_r: 0.1, mu_o: 0.1),
            bond: Some((strength: Normal(mean: 0.42, std_dev: 0.2, floor: 0.05), strength_seed: 3)),
        ) }},
        particles: [Lattice((origin: (0.002, 0.002, 0.002), spacing: 0.004, counts: (3, 3, 8), radius: 0.002, material: "glass"))],
        walls: {{
            "bottom": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
            "top": (shape: Plane((point: (0.0, 0.0, 0.032), normal: (0.0, 0.0, -1.0))), material: "glass"),
        }},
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
        output: {output},
    )"#
    ))
}

/// Least-squares slope (N/m) of a load curve's force against travel on its rise to the peak,
/// where the force has risen from its first value by 20 % to 80 % of the peak's rise: clear of
/// the start-up transient and of the bonds' failure.
pub fn rising_slope(curve: &grainbond::LoadCurve) -> f64 {
    let base = curve.force[0];
    let (peak, at_peak) = curve.peak;
    let (d, f): (Vec<f64>, Vec<f64>) = curve
        .displacement
        .iter()
        .zip(&curve.force)
        .filter(|&(&d, &f)| d <= at_peak && (0.2..=0.8).contains(&((f - base) / (peak - base))))
        .unzip();
    assert!(d.len() >= 3, "{} points on the rise", d.len());
    grainbond_suite::contact_cases::slope(&d, &f)
}
