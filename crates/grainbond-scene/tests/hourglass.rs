//! Pins the hourglass scene (docs/model.md section 6): `data/scenes/hourglass.ron`, the scene the
//! binary carries built in, is exactly what `HourglassSpec::default()` builds (run with
//! `GRAINBOND_BLESS=1` to rewrite the file after a deliberate change), and the pour is sized
//! to the paper's "over a thousand" beads: 1,000-1,500 at a solid fraction of 0.6.

use grainbond_scene::{HourglassSpec, ParticleSource, Scene};
use std::path::Path;

fn data_file() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/hourglass.ron")
}

#[test]
fn the_data_file_is_the_default_spec() {
    let built = HourglassSpec::default().scene();
    if std::env::var_os("GRAINBOND_BLESS").is_some() {
        let header = "// The hourglass traction test of the seed paper (docs/model.md section 6, Table 1), built by\n\
                      // grainbond_scene::HourglassSpec::default(); the grainbond binary carries it built in.\n";
        let text = ron::ser::to_string_pretty(&built, ron::ser::PrettyConfig::default()).unwrap();
        std::fs::write(data_file(), format!("{header}{text}\n")).unwrap();
    }
    let file = Scene::from_file(&data_file()).unwrap();
    assert_eq!(file, built, "data/scenes/hourglass.ron differs from HourglassSpec::default().scene()");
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
