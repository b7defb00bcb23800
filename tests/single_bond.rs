//! Pins the single-bond tensile test of data/scenes/single_bond.ron end to end (issue: solid
//! bonds): the scene's pulling force rises with the slope k_n^b = 4 k_n a_i a_j/(a_i + a_j),
//! the bond breaks in tension, and the strength F_M (peak minus residual, as the experiment
//! measures it) equals C_n = 0.42 N within 0.5 %; afterwards only the bead's weight remains.

use grainbond::run_scene;
use grainbond_scene::Scene;
use grainbond_suite::contact_cases;

#[test]
fn single_bond_scene_breaks_at_its_strength() {
    let scene = Scene::from_file(std::path::Path::new("data/scenes/single_bond.ron")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let outcome = run_scene(&scene, Some(dir.path())).unwrap();
    let traction = &outcome.summary.traction[0];
    assert!((traction.strength_force_n / 0.42 - 1.0).abs() < 5e-3, "F_M = {} N", traction.strength_force_n);
    let weight = contact_cases::bead_mass(2e-3) * 9.81;
    assert!((traction.residual_force_n / weight - 1.0).abs() < 1e-9, "residual {} N", traction.residual_force_n);
    let bonds = outcome.summary.bonds.as_ref().unwrap();
    assert_eq!((bonds.created, bonds.intact, bonds.broken.tension, bonds.broken.total()), (1, 0, 1, 1));

    // Slope of the rising part against the analytic bond stiffness.
    let curve = &outcome.curves[0];
    let rising: Vec<(f64, f64)> = curve
        .displacement
        .iter()
        .zip(&curve.force)
        .filter(|(d, _)| **d > 0.2e-6 && **d < 0.8 * traction.displacement_at_peak_m)
        .map(|(d, f)| (*d, *f))
        .collect();
    let (x, y): (Vec<f64>, Vec<f64>) = rising.into_iter().unzip();
    let k_bond = 4.0 * 5.1e7 * 2e-3 * 2e-3 / 4e-3;
    let slope = contact_cases::slope(&x, &y);
    assert!((slope / k_bond - 1.0).abs() < 1e-6, "slope {slope} N/m, expected {k_bond}");

    let log = std::fs::read_to_string(dir.path().join("broken_bonds.csv")).unwrap();
    assert_eq!(log.lines().count(), 2, "{log}");
    assert!(log.lines().nth(1).unwrap().contains(",tension,"));
    for file in ["series.csv", "summary.json", "force.svg", "force.png"] {
        assert!(dir.path().join(file).is_file(), "{file} missing");
    }
}
