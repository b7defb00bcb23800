//! Pins `Scene::validate` and the size checks: every refusal names the file once, the field
//! path once, the bad value and the accepted range; NaN and infinities are refused wherever a
//! number is read (wall and region normals included, where a NaN used to pass the unit-vector
//! test); counts are checked for overflow and memory before anything is allocated.

use grainbond_scene::Scene;
use std::time::{Duration, Instant};

/// A scene using most of the format: explicit particles with motions, a lattice, a random
/// cylinder, plane and cylinder walls, a half-space domain, assign, load and settle stages.
const FULL: &str = r#"Scene(
    name: "full",
    materials: { "glass": (density: 2600.0, bond: Some(())) },
    particles: [
        Explicit([
            (position: (0.0, 0.0, 0.01), radius: 0.002, material: "glass"),
            (position: (0.0, 0.0, 0.02), radius: 0.002, material: "glass", motion: Driven((0.0, 0.0, 0.1))),
        ]),
        Lattice((origin: (0.1, 0.0, 0.0), spacing: 0.004, counts: (3, 3, 3), radius: 0.002, material: "glass")),
        RandomCylinder((base: (0.3, 0.0, 0.0), radius: 0.02, height: 0.03, count: 20,
            diameters: Uniform(0.003, 0.004), material: "glass")),
    ],
    walls: {
        "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
        "tube": (shape: Cylinder((origin: (0.3, 0.0, 0.0), axis: (0.0, 0.0, 1.0), radius: 0.02, side: Inside)),
            material: "glass", velocity: (0.0, 0.0, 0.0)),
    },
    gravity: (0.0, 0.0, -9.81),
    time_step: Fixed(1e-6),
    domain: Some(HalfSpace(point: (0.0, 0.0, -1.0), normal: (0.0, 0.0, 1.0))),
    stages: [
        Settle((kinetic_energy_per_particle: 1e-9, max_time: 0.1)),
        Bond((material: "glass", tolerance: 1e-9)),
        Assign((group: "top", select: Region(HalfSpace(point: (0.0, 0.0, 0.015), normal: (0.0, 0.0, 1.0))),
            motion: Some(Driven((0.0, 0.0, 0.01))))),
        Load((group: "top", until: Displacement(1e-4))),
    ],
)"#;

/// The message refusing `FULL` with `from` replaced by `to` (once, where it first appears).
fn refusal(from: &str, to: &str) -> String {
    assert!(FULL.contains(from), "`{from}` is not in the scene");
    let text = FULL.replacen(from, to, 1);
    Scene::from_ron(&text, "mutant.ron").expect_err("the scene must be refused").to_string()
}

/// That `message` names the file and `field` once each, and contains every one of `also`.
fn assert_names(message: &str, field: &str, also: &[&str]) {
    assert!(message.starts_with("mutant.ron: "), "{message}");
    assert_eq!(message.matches("mutant.ron").count(), 1, "{message}");
    assert_eq!(message.matches(&format!("`{field}`")).count(), 1, "`{field}` once: {message}");
    for part in also {
        assert!(message.contains(part), "`{part}` missing: {message}");
    }
}

#[test]
fn the_full_scene_is_valid_and_builds() {
    let scene = Scene::from_ron(FULL, "full.ron").unwrap();
    assert_eq!(scene.source(), "full.ron");
    assert_eq!(scene.particle_count().unwrap(), 2 + 27 + 20);
    assert_eq!(scene.build_particles().unwrap().len(), 49);
}

#[test]
fn a_nan_wall_normal_is_refused() {
    let message = refusal("normal: (0.0, 0.0, 1.0))), material", "normal: (NaN, 0.0, 1.0))), material");
    assert_names(&message, "walls.floor.shape.normal", &["unit vector", "NaN"]);
}

#[test]
fn a_nan_region_normal_is_refused() {
    let message = refusal("normal: (0.0, 0.0, 1.0))),\n    stages", "normal: (0.0, NaN, 1.0))),\n    stages");
    assert_names(&message, "domain.normal", &["unit vector", "NaN"]);
    let message = refusal("0.015), normal: (0.0, 0.0, 1.0)", "0.015), normal: (0.0, 0.0, NaN)");
    assert_names(&message, "stages[2] (Assign).select.normal", &["unit vector", "NaN"]);
    let message = refusal("0.015), normal: (0.0, 0.0, 1.0)", "0.015), normal: (0.0, 0.0, 2.0)");
    assert_names(&message, "stages[2] (Assign).select.normal", &["length 2.0"]);
}

#[test]
fn nan_cylinder_bases_and_origins_are_refused() {
    let message = refusal("base: (0.3, 0.0, 0.0)", "base: (0.3, NaN, 0.0)");
    assert_names(&message, "particles[2].base", &["NaN", "finite", "1e6 m"]);
    let message = refusal("origin: (0.3, 0.0, 0.0)", "origin: (inf, 0.0, 0.0)");
    assert_names(&message, "walls.tube.shape.origin", &["inf"]);
}

#[test]
fn an_infinite_driven_velocity_is_refused() {
    let message = refusal("Driven((0.0, 0.0, 0.1))", "Driven((0.0, 0.0, inf))");
    assert_names(&message, "particles[0][1].motion.Driven", &["inf", "1e6 m/s"]);
    let message = refusal("Driven((0.0, 0.0, 0.01))", "Driven((-inf, 0.0, 0.01))");
    assert_names(&message, "stages[2] (Assign).motion.Driven", &["-inf", "1e6 m/s"]);
    let message = refusal("Driven((0.0, 0.0, 0.01))", "Driven((NaN, 0.0, 0.01))");
    assert_names(&message, "stages[2] (Assign).motion.Driven", &["NaN"]);
}

#[test]
fn numbers_out_of_their_range_are_refused_with_value_and_range() {
    let cases = [
        (
            "radius: 0.002, material: \"glass\"),\n",
            "radius: 5e-324, material: \"glass\"),\n",
            "particles[0][0].radius",
            "5e-324",
            "[1e-9, 1000] m",
        ),
        ("spacing: 0.004", "spacing: -0.0", "particles[1].spacing", "-0.0", "(0, 2e6] m"),
        ("counts: (3, 3, 3)", "counts: (3, 3, 4294967295)", "particles[1].counts", "last sphere", "1e6 m"),
        ("density: 2600.0", "density: 1e308", "materials.glass.density", "1e308", "[1e-6, 1e12] kg/m^3"),
        ("gravity: (0.0, 0.0, -9.81)", "gravity: (0.0, 0.0, -inf)", "gravity", "-inf", "1e6 m/s^2"),
        ("Fixed(1e-6)", "Fixed(5e-324)", "time_step.Fixed", "5e-324", "[1e-15, 1] s"),
        ("height: 0.03", "height: NaN", "particles[2].height", "NaN", "(0, 2e6] m"),
        ("Uniform(0.003, 0.004)", "Uniform(0.003, inf)", "particles[2].diameters.max", "inf", "[2e-9, 2000] m"),
        ("Uniform(0.003, 0.004)", "Uniform(0.004, 0.003)", "particles[2].diameters", "0.004", "min <= max"),
        ("max_time: 0.1", "max_time: 0.0", "stages[0] (Settle).max_time", "0.0", "(0, 1e9] s"),
        ("tolerance: 1e-9", "tolerance: 0.1", "stages[1] (Bond).tolerance", "0.1", "one diameter"),
        ("Displacement(1e-4)", "Displacement(inf)", "stages[3] (Load).until.Displacement", "inf", "(0, 2e6] m"),
        ("velocity: (0.0, 0.0, 0.0)", "velocity: (0.0, 1e300, 0.0)", "walls.tube.velocity", "1e300", "1e6 m/s"),
        (
            "kinetic_energy_per_particle: 1e-9",
            "kinetic_energy_per_particle: NaN",
            "stages[0] (Settle).kinetic_energy_per_particle",
            "NaN",
            "positive",
        ),
    ];
    for (from, to, field, value, range) in cases {
        let message = refusal(from, to);
        assert_names(&message, field, &[value, range]);
    }
}

#[test]
fn material_constants_are_refused_with_their_value() {
    let message = refusal("(density: 2600.0, bond", "(density: 2600.0, contact: (k_t: NaN), bond");
    assert_names(&message, "materials.glass.contact.k_t", &["NaN", "non-negative"]);
    // Dynamic friction above static (here the default mu_d = 0.3 against mu_s = 0.1).
    let message = refusal("(density: 2600.0, bond", "(density: 2600.0, contact: (mu_s: 0.1), bond");
    assert_names(&message, "materials.glass.contact.mu_d", &["0.3", "at most mu_s (0.1)"]);
    let message = refusal("bond: Some(())", "bond: Some((gamma_n: inf))");
    assert_names(&message, "materials.glass.bond.gamma_n", &["inf"]);
    let message =
        refusal("bond: Some(())", "bond: Some((thresholds: Explicit((c_n: NaN, c_s: 1.0, c_r: 1.0, c_o: 1.0))))");
    assert_names(&message, "materials.glass.bond.thresholds.c_n", &["NaN", "positive"]);
    let message =
        refusal("(density: 2600.0, bond", "(density: 2600.0, contact: (normal_damping: Restitution(NaN)), bond");
    assert_names(&message, "materials.glass.contact.normal_damping", &["restitution", "NaN", "(0, 1]"]);
}

#[test]
fn an_unknown_material_is_named_once() {
    let message = refusal("radius: 0.002, material: \"glass\"),\n", "radius: 0.002, material: \"steel\"),\n");
    assert_names(&message, "particles[0][0].material", &["unknown material `steel`", "known: glass"]);
    let scene = Scene::from_ron(FULL, "mutant.ron").unwrap();
    let message = scene.material_index("steel", "walls.floor.material").unwrap_err().to_string();
    assert_names(&message, "walls.floor.material", &["`steel`"]);
}

#[test]
fn a_name_given_twice_is_refused() {
    let message = refusal("\"tube\": (", "\"floor\": (");
    assert!(message.starts_with("mutant.ron:") && message.contains("`floor` is given twice"), "{message}");
}

#[test]
fn parse_errors_quote_the_text_they_stop_at() {
    let message = refusal("count: 20,", "count: 4294967296,");
    assert!(message.contains("Integer is out of bounds (at `") && message.contains("count: 4294967296"), "{message}");
    let line = FULL.lines().position(|l| l.contains("count: 20,")).unwrap() + 1;
    assert!(message.starts_with(&format!("mutant.ron:{line}:")), "{message}");
    let cut = &FULL[..FULL.len() / 2];
    let message = Scene::from_ron(cut, "cut.ron").unwrap_err().to_string();
    assert!(message.starts_with("cut.ron:") && message.contains("(at "), "{message}");
}

#[test]
fn a_lattice_whose_count_product_wraps_is_refused() {
    // 65536^2 wraps a u32 to 0; 65536^3 is 2^48.
    for counts in ["(65536, 65536, 1)", "(65536, 65536, 65536)", "(4294967295, 4294967295, 4294967295)"] {
        let text = FULL.replacen("spacing: 0.004, counts: (3, 3, 3)", &format!("spacing: 1e-12, counts: {counts}"), 1);
        let message = Scene::from_ron(&text, "mutant.ron").unwrap_err().to_string();
        assert_names(&message, "particles[1].counts", &["particle ids", "4294967295"]);
    }
}

/// `FULL` with its random cylinder holding `count` spheres in a cylinder of `radius`, read.
fn crowded(count: &str, radius: &str) -> Result<Scene, grainbond_scene::SceneError> {
    let text = FULL.replacen("count: 20", &format!("count: {count}"), 1).replacen(
        "radius: 0.02, height",
        &format!("radius: {radius}, height"),
        1,
    );
    Scene::from_ron(&text, "mutant.ron")
}

#[test]
fn a_count_of_u32_max_is_refused_by_the_memory_check() {
    // With the 29 particles before it, 4294967295 spheres exceed the particle ids.
    let message = crowded("4294967295", "1000.0").unwrap_err().to_string();
    assert_names(&message, "particles[2].count", &["4294967295 particle ids", "the sources before it hold 29"]);
    let scene = crowded("4294967000", "1000.0").unwrap();
    assert_eq!(scene.particle_count().unwrap(), 4_294_967_029);
    // 4294967029 x (436 + 120 + 375) B + 4294967000 x 156 B inserted.
    assert_eq!(scene.memory_estimate().unwrap(), 4_668_629_155_999);
    let start = Instant::now();
    let message = scene.check_memory(24_000_000_000).unwrap_err().to_string();
    assert_names(
        &message,
        "particles",
        &["this packing would need 4.7 TB (4294967029 particles at about 1.1 kB each)", "the machine has 24 GB"],
    );
    scene.check_memory(u64::MAX).unwrap();
    assert!(start.elapsed() < Duration::from_millis(100), "{:?}", start.elapsed());
}

#[test]
fn the_memory_estimate_follows_the_benchs_figures() {
    let unbonded =
        Scene::from_ron(&FULL.replacen("Bond((material: \"glass\", tolerance: 1e-9)),", "", 1), "a.ron").unwrap();
    let bonded = Scene::from_ron(FULL, "b.ron").unwrap();
    // 49 particles at 436 B running plus their initial states, the 20 inserted ones more.
    let (a, b) = (unbonded.memory_estimate().unwrap(), bonded.memory_estimate().unwrap());
    assert!((49 * 436 + 20 * 100..49 * 700 + 20 * 300).contains(&a), "{a}");
    assert_eq!(b - a, 49 * 375, "three bonds a particle at 125 B");
    bonded.check_memory(b).unwrap();
    assert!(bonded.check_memory(b - 1).unwrap_err().to_string().contains("would need"));
}

#[test]
fn a_crowded_region_is_refused_quickly_when_built() {
    let start = Instant::now();
    let message = crowded("100000000", "0.02").unwrap().build_particles().unwrap_err().to_string();
    assert_names(&message, "particles[2]", &["100000000 spheres", "0.74"]);
    assert!(start.elapsed() < Duration::from_secs(1), "{:?}", start.elapsed());
}

#[test]
fn errors_of_a_scene_built_in_code_name_it_by_its_name() {
    let mut scene = Scene::from_ron(FULL, "full.ron").unwrap();
    scene.set_source("");
    scene.gravity.x = f64::NAN;
    assert!(scene.validate().unwrap_err().to_string().starts_with("scene `full`: `gravity`:"));
    scene.set_source("resumed checkpoint.ron");
    assert!(scene.validate().unwrap_err().to_string().starts_with("resumed checkpoint.ron: `gravity`:"));
    // The source is no part of the scene: equality ignores it.
    let (a, b) = (Scene::from_ron(FULL, "a.ron").unwrap(), Scene::from_ron(FULL, "b.ron").unwrap());
    assert_eq!(a, b);
}

#[test]
fn materials_that_cannot_be_mixed_are_refused_with_their_readings() {
    let steel = r#""steel": (density: 7800.0, contact: (stiffness: Absolute)), "glass": (density"#;
    let message = refusal(r#""glass": (density"#, steel);
    assert_names(
        &message,
        "materials.steel.contact",
        &["got Absolute, Restitution", "`glass` has Scaled, Restitution"],
    );
}
