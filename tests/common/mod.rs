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
