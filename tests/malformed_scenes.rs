//! Pins the rejection of malformed scenes (issue: engine core, test 9; issue "Every input gets
//! an answer"): each error names the file, the offending field and its value, and nothing
//! panics or aborts, not even on a few hundred mutants of the example scenes.

use grainbond_scene::Scene;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::time::{Duration, Instant};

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
    assert!(message.contains("`particles[0][0].radius`") && message.contains("(got -0.002)"), "{message}");
    assert!(message.contains("[1e-9, 1000] m"), "{message}");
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
    assert!(message.contains("`time_step.Fixed`") && message.contains("(got 0.0)"), "{message}");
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

/// That `message` names the file `bad.ron` once, `field` once, and contains each of `also`.
fn assert_names(message: &str, field: &str, also: &[&str]) {
    assert!(message.starts_with("bad.ron: ") && message.matches("bad.ron").count() == 1, "{message}");
    assert_eq!(message.matches(&format!("`{field}`")).count(), 1, "`{field}` once: {message}");
    for part in also {
        assert!(message.contains(part), "`{part}` missing: {message}");
    }
}

#[test]
fn a_nan_wall_normal_is_refused() {
    // A NaN compares false: the wall used to pass the unit-vector test and stay inert.
    let text =
        STAGED.replace("normal: (0.0, 0.0, 1.0)", "normal: (0.0, 0.0, NaN)").replace("STAGES", "Run((duration: 1e-3))");
    assert_names(&error_of(&text), "walls.floor.shape.normal", &["unit vector", "NaN"]);
}

#[test]
fn a_nan_region_normal_is_refused() {
    let domain = "domain: Some(HalfSpace(point: (0.0, 0.0, 0.0), normal: (NaN, 0.0, 1.0))),\n    time_step";
    assert_names(&error_of(&GOOD.replace("time_step", domain)), "domain.normal", &["unit vector", "NaN"]);
    let message = stage_error(
        r#"Assign((group: "g", select: Region(HalfSpace(point: (0.0, 0.0, 0.0), normal: (0.0, NaN, 0.0)))))"#,
    );
    assert_names(&message, "stages[0] (Assign).select.normal", &["NaN"]);
}

#[test]
fn a_nan_cylinder_base_is_refused() {
    let source = r#"RandomCylinder((base: (NaN, 0.0, 0.0), radius: 0.01, height: 0.01, count: 5,
        diameters: Constant(0.002), material: "glass"))"#;
    let text = GOOD.replace(r#"Explicit([(position: (0.0, 0.0, 0.0), radius: 0.002, material: "glass")])"#, source);
    assert_names(&error_of(&text), "particles[0].base", &["NaN", "finite"]);
}

#[test]
fn an_infinite_driven_velocity_is_refused() {
    let text = GOOD.replace(r#"material: "glass")])"#, r#"material: "glass", motion: Driven((0.0, inf, 0.0)))])"#);
    assert_names(&error_of(&text), "particles[0][0].motion.Driven", &["inf", "1e6 m/s"]);
    let message = stage_error(r#"Assign((group: "g", select: All, motion: Some(Driven((0.0, 0.0, -inf)))))"#);
    assert_names(&message, "stages[0] (Assign).motion.Driven", &["-inf", "1e6 m/s"]);
}

/// `GOOD` with its particles from this source instead.
fn with_source(source: &str) -> String {
    GOOD.replace(r#"Explicit([(position: (0.0, 0.0, 0.0), radius: 0.002, material: "glass")])"#, source)
}

#[test]
fn a_lattice_count_product_that_wraps_u32_is_refused() {
    // 65536 x 65536 x 1 wraps a u32 to 0: it was an empty capacity and an index past the end.
    let lattice = r#"Lattice((origin: (0.0, 0.0, 0.0), spacing: 1e-9, counts: (65536, 65536, 1), radius: 0.002,
        material: "glass"))"#;
    assert_names(&error_of(&with_source(lattice)), "particles[0].counts", &["4294967296", "65536 x 65536 x 1", "u32"]);
}

#[test]
fn a_count_of_u32_max_is_refused_before_allocating() {
    let source = r#"RandomBox((min: (0.0, 0.0, 0.0), max: (1000.0, 1000.0, 1000.0), count: 4294967295,
        diameters: Constant(0.002), material: "glass"))"#;
    let scene = Scene::from_ron(&with_source(source), "bad.ron").unwrap();
    assert_eq!(scene.particle_count().unwrap(), 4_294_967_295);
    let message = scene.check_memory(24_000_000_000).unwrap_err().to_string();
    assert_names(&message, "particles", &["would need", "(4294967295 particles at about", "the machine has 24 GB"]);
    // One more is more than the particle ids hold.
    let two = format!("{source}, {source}");
    let message = error_of(&with_source(&two));
    assert_names(&message, "particles[1].count", &["4294967295", "u32"]);
    // In a small box it is refused at once when built, from the volumes.
    let small = source.replace("1000.0", "0.1");
    let start = Instant::now();
    let message = Scene::from_ron(&with_source(&small), "bad.ron").unwrap().build_particles().unwrap_err().to_string();
    assert_names(&message, "particles[0]", &["4294967295 spheres", "0.74"]);
    assert!(start.elapsed() < Duration::from_secs(1), "{:?}", start.elapsed());
}

#[test]
fn an_oversized_packing_is_refused_by_the_memory_check() {
    let lattice = r#"Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: (2000, 2000, 2000), radius: 0.002,
        material: "glass"))"#;
    // 8e9 particles are more than the ids hold; 1000^3 fit, at about 436 + 120 B each.
    assert_names(&error_of(&with_source(lattice)), "particles[0].counts", &["8000000000", "u32"]);
    let scene = Scene::from_ron(&with_source(&lattice.replace("2000", "1000")), "bad.ron").unwrap();
    let message = scene.check_memory(16_000_000_000).unwrap_err().to_string();
    assert_names(&message, "particles", &["this packing would need 556 GB (1000000000 particles at about 556 B each)"]);
    assert!(message.ends_with("the machine has 16 GB"), "{message}");
}

#[test]
fn a_30_m_box_of_100_spheres_is_built_at_once() {
    // The insertion grid used to follow the box's volume: 7,500^3 cells of 4 mm, terabytes.
    let source = r#"RandomBox((min: (0.0, 0.0, 0.0), max: (30.0, 30.0, 30.0), count: 100,
        diameters: Constant(0.004), material: "glass", seed: 2))"#;
    let scene = Scene::from_ron(&with_source(source), "sparse.ron").unwrap();
    scene.check_memory(1 << 30).unwrap();
    let start = Instant::now();
    assert_eq!(scene.build_particles().unwrap().len(), 100);
    assert!(start.elapsed() < Duration::from_secs(1), "{:?}", start.elapsed());
}

/// A small deterministic generator (SplitMix64) for the mutants.
struct Draws(u64);

impl Draws {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The byte ranges of the numbers of `text` (a digit not preceded by a letter, `_` or digit,
/// with its sign, digits, point and exponent).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut k = 0;
    while k < bytes.len() {
        let starts =
            bytes[k].is_ascii_digit() && (k == 0 || !(bytes[k - 1].is_ascii_alphanumeric() || bytes[k - 1] == b'_'));
        if !starts {
            k += 1;
            continue;
        }
        let start = if k > 0 && bytes[k - 1] == b'-' { k - 1 } else { k };
        let mut end = k;
        while end < bytes.len() && (bytes[end].is_ascii_alphanumeric() || b".+-".contains(&bytes[end])) {
            end += 1;
        }
        spans.push((start, end));
        k = end;
    }
    spans
}

/// Replacement numbers: zeros, extremes, non-finite values, counts at and past `u32::MAX`.
const EXTREMES: [&str; 14] = [
    "0",
    "-0.0",
    "1e308",
    "-1e308",
    "5e-324",
    "NaN",
    "inf",
    "-inf",
    "4294967295",
    "4294967296",
    "-1",
    "1e-300",
    "65536",
    "18446744073709551615",
];

/// One mutant of `text`: a number replaced by an extreme, a line deleted or duplicated, the
/// text truncated, or a value retyped.
fn mutant(text: &str, draws: &mut Draws) -> String {
    let spans = numbers(text);
    let lines: Vec<&str> = text.lines().collect();
    match draws.below(6) {
        0 | 1 => {
            let (start, end) = spans[draws.below(spans.len())];
            format!("{}{}{}", &text[..start], EXTREMES[draws.below(EXTREMES.len())], &text[end..])
        }
        2 => {
            let k = draws.below(lines.len());
            lines.iter().enumerate().filter(|&(j, _)| j != k).map(|(_, l)| *l).collect::<Vec<_>>().join("\n")
        }
        3 => {
            let k = draws.below(lines.len());
            let mut out: Vec<&str> = lines.clone();
            out.insert(k, lines[k]);
            out.join("\n")
        }
        4 => {
            let mut cut = draws.below(text.len());
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
        _ => {
            let (start, end) = spans[draws.below(spans.len())];
            let retyped = ["\"x\"", "[]", "()", "Some(1.0)", "(1.0, 2.0)", "true"][draws.below(6)];
            format!("{}{retyped}{}", &text[..start], &text[end..])
        }
    }
}

#[test]
fn mutants_of_the_example_scenes_get_an_answer_without_panicking() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes");
    let bases: Vec<(String, String)> = ["hourglass.ron", "single_bond.ron", "bouncing_bead.ron"]
        .iter()
        .map(|name| (name.to_string(), std::fs::read_to_string(dir.join(name)).unwrap()))
        .collect();
    let start = Instant::now();
    let mut draws = Draws(2024);
    let (mut refused, mut built) = (0, 0);
    for case in 0..300 {
        let (name, text) = &bases[case % bases.len()];
        let text = mutant(text, &mut draws);
        let answer = catch_unwind(AssertUnwindSafe(|| {
            let scene = Scene::from_ron_in(&text, name, &dir)?;
            scene.check_memory(8_000_000_000)?;
            scene.build_particles().map(|p| p.len())
        }));
        match answer {
            Ok(Ok(_)) => built += 1,
            Ok(Err(e)) => {
                let message = e.to_string();
                assert!(message.starts_with(name.as_str()) && message.len() > name.len() + 2, "{message}");
                refused += 1;
            }
            Err(_) => panic!("mutant {case} of {name} panicked:\n{text}"),
        }
    }
    assert!(refused > 50 && built > 50, "{refused} refused, {built} built");
    assert!(start.elapsed() < Duration::from_secs(10), "{:?}", start.elapsed());
}
