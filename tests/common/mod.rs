//! Helpers shared by the workspace tests.
#![allow(dead_code)]

use grainbond::World;
use grainbond_scene::Scene;

/// Mass of a glass bead (2600 kg/m^3) of radius `a`.
pub fn bead_mass(a: f64) -> f64 {
    2600.0 * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3)
}

/// Parses a scene given as RON text, panicking with the parser's message.
pub fn scene(text: &str) -> Scene {
    Scene::from_ron(text, "test.ron").unwrap_or_else(|e| panic!("{e}"))
}

/// Builds the world of a RON scene.
pub fn world(text: &str) -> World {
    World::from_scene(&scene(text)).unwrap_or_else(|e| panic!("{e}"))
}

/// Least-squares slope of `y` against `x`.
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}
