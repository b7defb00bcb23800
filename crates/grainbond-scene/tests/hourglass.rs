//! Pins the hourglass scene (MODEL.md section 6): `data/scenes/hourglass.ron`, the scene the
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
        let header = "// The hourglass traction test of the seed paper (MODEL.md section 6, Table 1), built by\n\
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
