//! Pins the hourglass scene (docs/model.md section 6): `data/scenes/hourglass.ron`, the scene the
//! binary carries built in, is exactly what `HourglassSpec::default()` builds; it is written by
//! hand, commented, its numbers round except the few the spec computes; and the pour is sized
//! to the paper's "over a thousand" beads: 1,000-1,500 at a solid fraction of 0.6.

use grainbond_scene::{HourglassSpec, ParticleSource, Scene};
use std::path::Path;

fn data_file() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/hourglass.ron")
}

/// The lines of the two scenes written out by ron that differ: they name the fields.
fn differences(a: &Scene, b: &Scene) -> Vec<String> {
    let pretty = |s: &Scene| ron::ser::to_string_pretty(s, ron::ser::PrettyConfig::default()).unwrap();
    let (a, b) = (pretty(a), pretty(b));
    let mut out: Vec<String> = a
        .lines()
        .zip(b.lines())
        .filter(|(x, y)| x != y)
        .map(|(x, y)| format!("file `{}`, spec `{}`", x.trim(), y.trim()))
        .collect();
    if a.lines().count() != b.lines().count() {
        out.push(format!("{} lines written out against {}", a.lines().count(), b.lines().count()));
    }
    out
}

#[test]
fn the_data_file_is_the_default_spec() {
    let built = HourglassSpec::default().scene();
    let file = Scene::from_file(&data_file()).unwrap();
    assert!(
        file == built,
        "data/scenes/hourglass.ron differs from HourglassSpec::default().scene(); edit the file (it is commented) \
         where they differ:\n{}",
        differences(&file, &built).join("\n")
    );
}

/// The numbers of `text` outside comments and quotes.
fn numbers(text: &str) -> Vec<&str> {
    let code = text.lines().map(|line| line.split("//").next().unwrap_or(""));
    // The pieces between quotes are texts: every other piece of a line.
    let unquoted = code.flat_map(|line| line.split('"').step_by(2));
    let is_number = |c: char| c.is_ascii_digit() || ".eE+-".contains(c);
    unquoted
        .flat_map(|piece| piece.split(move |c: char| !is_number(c)))
        .filter(|token| token.starts_with(|c: char| c.is_ascii_digit() || c == '-') && token.parse::<f64>().is_ok())
        .collect()
}

/// The significant digits of a number as written (`0.0405` has three, `5.1e7` two).
fn significant_digits(number: &str) -> usize {
    let mantissa = number.split(['e', 'E']).next().unwrap_or("");
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    digits.trim_matches('0').len()
}

#[test]
fn the_data_file_is_commented_and_its_numbers_round() {
    let text = std::fs::read_to_string(data_file()).unwrap();
    let comments = text.lines().filter(|line| line.trim_start().starts_with("//")).count();
    assert!(comments >= 30, "{comments} comment lines");
    // What HourglassSpec computes from the pour's volume: the funnel's top, and the domain's
    // top above it; the file explains them.
    let computed = ["0.20590116666666664", "0.21790116666666665"];
    let long: Vec<&str> = numbers(&text).into_iter().filter(|n| significant_digits(n) > 4).collect();
    assert!(long.iter().all(|n| computed.contains(n)), "machine-printed numbers: {long:?}");
    assert_eq!(long.len(), 3, "the funnel's top twice, the domain's top: {long:?}");
    assert_eq!((significant_digits("0.0405"), significant_digits("5.1e7"), significant_digits("1351")), (3, 2, 4));
    assert_eq!(significant_digits("0.011999999999999999"), 17);
}

#[test]
fn the_settling_threshold_is_the_papers_rounded_down_to_three_digits() {
    let spec = HourglassSpec::default();
    // 1e-4 m g d_mean, m the mass of a bead of mean volume: 3.5556e-10 J.
    let exact = 1e-4 * spec.density * spec.mean_bead_volume() * 9.81 * 0.004;
    assert!((exact / 3.5556113370180145e-10 - 1.0).abs() < 1e-15, "{exact:e}");
    let settle = spec.scene().stages.iter().find_map(|s| match s {
        grainbond_scene::Stage::Settle(settle) => Some(settle.kinetic_energy_per_particle),
        _ => None,
    });
    assert_eq!(settle, Some(3.55e-10), "the float nearest 3.55e-10, not 3.5500000000000004e-10");
    // Beads ten times as large: a thousand times the mass, ten times the diameter.
    let large = HourglassSpec { diameters: grainbond_scene::Diameters::Uniform(0.032, 0.048), ..spec };
    let settle = large.scene().stages.iter().find_map(|s| match s {
        grainbond_scene::Stage::Settle(settle) => Some(settle.kinetic_energy_per_particle),
        _ => None,
    });
    assert_eq!(settle, Some(3.55e-6), "1e4 times as much, 3.5556e-6 J, rounded down");
}

#[test]
fn the_pour_fills_the_device_with_over_a_thousand_beads() {
    let spec = HourglassSpec::default();
    // Two truncated cones, 40.5 mm high, 40 mm at the ends and 30 mm at the neck.
    let volume = 2.0 * std::f64::consts::PI * 0.0405 / 3.0 * (0.02f64.powi(2) + 0.02 * 0.015 + 0.015f64.powi(2));
    assert!((spec.device_volume() / volume - 1.0).abs() < 1e-12);
    let count = spec.bead_count();
    assert!((1000..=1500).contains(&count), "{count} beads");
    let scene = spec.scene();
    let particles = scene.build_particles().unwrap();
    assert_eq!(particles.len(), count as usize);
    let ParticleSource::RandomAxisymmetric(source) = &scene.particles[0] else { panic!("unexpected source") };
    for p in &particles {
        let (z, rho) = (p.position.z, p.position.xy().norm());
        let limit = source.min_radius(z - p.radius, z + p.radius).expect("inside the profile's heights");
        assert!(rho + p.radius <= limit + 1e-12, "bead at z = {z} sticks out of the wall");
        assert!((1.6e-3..=2.4e-3).contains(&p.radius));
    }
}

#[test]
fn grips_clear_of_the_neck_set_the_neck_beads_aside() {
    use grainbond_scene::{Selection, Stage};
    // The default (the paper's grips) has no such stage: the built-in scene is unchanged.
    let paper = HourglassSpec::default().scene();
    assert!(!paper.stages.iter().any(|s| matches!(s, Stage::Assign(a) if a.group == "neck")));
    let spec = HourglassSpec { grip_clearance: 4e-3, ..HourglassSpec::default() };
    spec.validate().unwrap();
    let scene = spec.scene();
    let assigns: Vec<_> =
        scene.stages.iter().filter_map(|s| if let Stage::Assign(a) = s { Some(a) } else { None }).collect();
    let neck = assigns.iter().position(|a| a.group == "neck").expect("a neck group");
    let lower = assigns.iter().position(|a| a.group == "lower").unwrap();
    assert!(neck < lower, "the neck beads are set aside before the grips are made");
    assert!(assigns[neck].motion.is_none());
    let Selection::Region(grainbond_scene::Region::Box { min, max }) = &assigns[neck].select else { panic!("a box") };
    assert!((min.z - (0.0405 - 4e-3)).abs() < 1e-15 && (max.z - (0.0405 + 4e-3)).abs() < 1e-15);
    assert!(min.x < -0.02 && max.x > 0.02, "the box spans the device");
    for grip in ["lower", "upper"] {
        assert!(assigns.iter().any(|a| a.group == grip && a.exclude.contains(&"neck".to_string())), "{grip}");
    }
}

#[test]
fn bad_hourglass_parameters_are_refused_with_their_name() {
    let bad = [
        (HourglassSpec { grip_clearance: -1e-3, ..HourglassSpec::default() }, "grip_clearance"),
        (HourglassSpec { grip_clearance: f64::NAN, ..HourglassSpec::default() }, "grip_clearance"),
        (HourglassSpec { grip_clearance: 0.05, ..HourglassSpec::default() }, "grip_clearance"),
        (HourglassSpec { grip_tolerance: -1.0, ..HourglassSpec::default() }, "grip_tolerance"),
        (HourglassSpec { neck_diameter: 0.0, ..HourglassSpec::default() }, "neck_diameter"),
        (HourglassSpec { pull_velocity: f64::INFINITY, ..HourglassSpec::default() }, "pull_velocity"),
    ];
    for (spec, field) in bad {
        let error = spec.validate().unwrap_err();
        assert_eq!(error.field, format!("hourglass.{field}"), "{error}");
    }
    HourglassSpec::default().validate().unwrap();
}
