//! Pins the rejection of malformed scenes (issue: engine core, test 9): each error names the
//! file and the offending field, and nothing panics.

use grainbond_scene::Scene;

const GOOD: &str = r#"Scene(
    name: "two beads",
    materials: { "glass": (density: 2600.0) },
    particles: [Explicit([(position: (0.0, 0.0, 0.0), radius: 0.002, material: "glass")])],
    time_step: Fixed(1e-6),
    stages: [Run((duration: 0.01))],
)"#;

fn error_of(text: &str) -> String {
    Scene::from_ron(text, "bad.ron").expect_err("the scene must be refused").to_string()
}

#[test]
fn the_reference_scene_is_valid() {
    Scene::from_ron(GOOD, "good.ron").unwrap();
}

#[test]
fn unknown_field_is_named() {
    let message = error_of(&GOOD.replace("radius: 0.002,", "radius: 0.002, colour: 3,"));
    assert!(message.starts_with("bad.ron:") && message.contains("colour"), "{message}");
}

#[test]
fn negative_radius_is_named() {
    let message = error_of(&GOOD.replace("radius: 0.002", "radius: -0.002"));
    assert!(message.contains("particles[0][0].radius") && message.contains("positive"), "{message}");
}

#[test]
fn missing_material_is_named() {
    let message = error_of(&GOOD.replace("material: \"glass\"", "material: \"steel\""));
    assert!(message.contains("particles[0][0].material") && message.contains("steel"), "{message}");
    let message = error_of(&GOOD.replace("materials: { \"glass\": (density: 2600.0) },", ""));
    assert!(message.contains("materials"), "{message}");
}

#[test]
fn zero_time_step_is_named() {
    let message = error_of(&GOOD.replace("Fixed(1e-6)", "Fixed(0.0)"));
    assert!(message.contains("time_step") && message.contains("positive"), "{message}");
}

#[test]
fn bad_material_constant_is_named() {
    let message = error_of(&GOOD.replace("(density: 2600.0)", "(density: 2600.0, contact: (mu_s: -1.0))"));
    assert!(message.contains("materials.glass.contact") && message.contains("mu_s"), "{message}");
}

#[test]
fn inverted_domain_is_named() {
    let domain = "domain: Some(Box(min: (0.0, 0.0, 1.0), max: (1.0, 1.0, 0.0))),\n    time_step";
    let message = error_of(&GOOD.replace("time_step", domain));
    assert!(message.contains("domain") && message.contains("max >= min"), "{message}");
}

const STAGED: &str = r#"Scene(
    name: "staged",
    materials: { "glass": (density: 2600.0, bond: Some(())) },
    particles: [Explicit([(position: (0.0, 0.0, 0.002), radius: 0.002, material: "glass")])],
    walls: { "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") },
    time_step: Fixed(1e-6),
    stages: [STAGES],
)"#;

fn stage_error(stages: &str) -> String {
    error_of(&STAGED.replace("STAGES", stages))
}

#[test]
fn a_load_before_any_group_is_named() {
    let message = stage_error(r#"Load((group: "top", until: Displacement(1e-4)))"#);
    assert!(message.contains("stages[0] (Load).group") && message.contains("`top`"), "{message}");
}

#[test]
fn a_load_of_a_group_that_is_not_driven_is_named() {
    let message = stage_error(
        r#"Assign((group: "top", select: All, motion: Some(Fixed))), Load((group: "top", until: Time(1e-3)))"#,
    );
    assert!(message.contains("stages[1] (Load).group") && message.contains("Driven"), "{message}");
}

#[test]
fn an_unknown_wall_is_named() {
    let message = stage_error(r#"Remove((walls: ["roof"]))"#);
    assert!(message.contains("stages[0] (Remove).walls") && message.contains("`roof`"), "{message}");
    let message = stage_error(
        r#"Remove((walls: ["floor"])), Assign((group: "g", select: TouchingWall(wall: "floor"), motion: None))"#,
    );
    assert!(message.contains("stages[1] (Assign).select") && message.contains("removed"), "{message}");
}

#[test]
fn a_bond_stage_needs_bond_properties() {
    let text = STAGED.replace("bond: Some(())", "").replace("STAGES", r#"Bond((material: "glass"))"#);
    let message = error_of(&text);
    assert!(message.contains("stages[0] (Bond).material") && message.contains("no `bond`"), "{message}");
}
