//! `grainbond calibrate` on one bond in pure tension, whose sigma_M is C over the section: the
//! fitted strength against the analytic one, the folder and its tables, the run again that
//! takes the complete runs, a stopped calibration, and the refusals.

use grainbond::calibrate::{Calibration, CalibrationError, Target};
use grainbond::sweep::StudyOptions;
use grainbond_scene::Scene;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;

const GRAINBOND: &str = env!("CARGO_BIN_EXE_grainbond");

/// One bond between 4 mm beads, no gravity, sigma_M over a 4 mm section.
fn bond_scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/calibrate_bond.ron")
}

/// The section of `sigma_M` (m^2).
const SECTION: f64 = PI * 0.004 * 0.004 / 4.0;

fn calibrate(scene: &Path, out: &Path, args: &[&str]) -> Output {
    Command::new(GRAINBOND).arg("calibrate").arg(scene).arg("--out").arg(out).args(args).output().unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn the_strength_of_one_bond_is_found_to_the_tolerance() {
    let out = tempfile::tempdir().unwrap();
    let args = ["--target-kpa", "50", "--tolerance", "1e-3"];
    let done = calibrate(&bond_scene(), out.path(), &args);
    let (stdout, stderr) = (text(&done.stdout), text(&done.stderr));
    assert!(done.status.success(), "{stderr}");
    // The bond breaks at C_n = C, so sigma_M = C / section: 50 kPa needs C = 50e3 Pa * section.
    let analytic = 50e3 * SECTION;
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("calibration.json")).unwrap()).unwrap();
    let fitted = json["strength_n"].as_f64().unwrap();
    assert!((fitted / analytic - 1.0).abs() <= 1e-3, "C = {fitted} N against {analytic} N");
    assert!((json["sigma_m_kpa"].as_f64().unwrap() / 50.0 - 1.0).abs() <= 1e-3, "{json}");
    let evaluations = json["evaluations"].as_array().unwrap();
    // The scene's own C first: 0.42 N over the section.
    let first = &evaluations[0];
    assert_eq!(first["strength_n"].as_f64(), Some(0.42));
    let s0 = first["sigma_m_kpa"].as_f64().unwrap();
    assert!((s0 / (0.42 / SECTION / 1e3) - 1.0).abs() < 1e-3, "sigma_M {s0} kPa at 0.42 N");
    // sigma_M is proportional to C: the proportional first guess is the answer.
    assert_eq!(evaluations.len(), 2, "{json}");
    // One run an evaluation, the scene's own seed: its own C is the fitted one, no spread.
    let own = json["per_seed"][0]["strength_n"].as_f64().unwrap();
    assert!((own / analytic - 1.0).abs() < 1e-3 && json["per_seed_sd_n"].is_null(), "{json}");
    for evaluation in evaluations {
        let run = evaluation["runs"][0]["run"].as_str().unwrap();
        assert!(run.starts_with("C=") && out.path().join("runs").join(run).join("summary.json").is_file(), "{run}");
    }
    let csv = std::fs::read_to_string(out.path().join("calibration.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.starts_with("run,C,status,") && csv.contains("\nC=0.42,0.42,ok,"), "{csv}");
    assert!(stdout.contains("evaluation 1: C = 0.420000 N") && stdout.contains("evaluation 2: C = "), "{stdout}");
    assert!(stdout.contains(&format!("C = {fitted:.6} N gives sigma_M")), "{stdout}");

    // The same calibration again takes its complete runs and writes the same answer.
    let before = std::fs::read(out.path().join("calibration.json")).unwrap();
    let again = calibrate(&bond_scene(), out.path(), &args);
    assert!(again.status.success(), "{}", text(&again.stderr));
    assert!(!text(&again.stderr).contains("running"), "{}", text(&again.stderr));
    assert_eq!(std::fs::read(out.path().join("calibration.json")).unwrap(), before);

    // Another target is another calibration: refused, then taken with --force.
    let other = calibrate(&bond_scene(), out.path(), &["--target-kpa", "40", "--quiet"]);
    let message = text(&other.stderr);
    assert!(!other.status.success() && message.contains("holds a calibration of") && message.contains("--force"));
    let forced = calibrate(&bond_scene(), out.path(), &["--target-kpa", "40", "--quiet", "--force"]);
    assert!(forced.status.success(), "{}", text(&forced.stderr));
    let runs = std::fs::read_dir(out.path().join("runs")).unwrap().count();
    assert_eq!(runs, 2, "the 50 kPa calibration's runs are removed, the 40 kPa one makes its own two");
}

#[test]
fn bad_options_and_scenes_are_refused_with_a_reason() {
    let out = tempfile::tempdir().unwrap();
    let refused = |scene: &Path, args: &[&str]| {
        let output = calibrate(scene, out.path(), args);
        assert!(!output.status.success(), "{args:?} was accepted");
        text(&output.stderr)
    };
    let scene = bond_scene();
    for (args, expected) in [
        (&["--target-kpa", "-1"][..], "--target-kpa -1: not a strength in kPa"),
        (&["--target-kpa", "inf"], "--target-kpa inf: not a strength in kPa"),
        (&["--target-kpa", "30", "--tolerance", "1"], "--tolerance 1: not a relative tolerance"),
        (&["--target-kpa", "30", "--tolerance", "0"], "--tolerance 0: not a relative tolerance"),
        (&["--target-kpa", "30", "--max-evaluations", "1"], "--max-evaluations 1: too few"),
        (&["--target-kpa", "30", "--seeds", "1,2"], "no random particle source"),
        (&["--target-kpa", "30", "--jobs", "0"], "--jobs: 0 runs at once"),
    ] {
        let message = refused(&scene, args);
        assert!(message.contains(expected), "{args:?}: {message}");
    }
    // Thresholds given one by one do not follow one strength.
    let explicit = out.path().join("explicit.ron");
    let original = std::fs::read_to_string(&scene).unwrap();
    let edited = original.replace(
        "thresholds: FromStrength(strength: 0.42, d_mean: 0.004)",
        "thresholds: Explicit((c_n: 0.42, c_s: 0.21, c_r: 0.00336, c_o: 0.00336))",
    );
    assert_ne!(edited, original);
    std::fs::write(&explicit, edited).unwrap();
    let message = refused(&explicit, &["--target-kpa", "30"]);
    let expected = format!("{}: `materials.glass.bond.thresholds`: Explicit(", explicit.display());
    assert!(message.contains(&expected) && message.contains("FromStrength(strength: C"), "{message}");
    // No section: no sigma_M.
    let sectionless = out.path().join("sectionless.ron");
    std::fs::write(&sectionless, original.replace("section_diameter: Some(0.004),", "")).unwrap();
    let message = refused(&sectionless, &["--target-kpa", "30"]);
    assert!(message.contains("`stages.3.section_diameter`: not given"), "{message}");
    // Nothing was written for any of them.
    assert!(!out.path().join("runs").exists() && !out.path().join("calibration.ron").exists());
}

#[test]
fn a_stopped_calibration_writes_no_tables_and_goes_on_where_it_stopped() {
    let scene = Scene::from_file(&bond_scene()).unwrap();
    let target = Target { tolerance: 1e-3, ..Target::new(50.0) };
    let calibration = Calibration::new(&scene, bond_scene().parent().unwrap(), None, target).unwrap();
    assert_eq!(calibration.strength(), 0.42);
    let out = tempfile::tempdir().unwrap();
    // SIGTERM before the first run: nothing runs, no table is written.
    let stopped = StudyOptions { stop: Some(Arc::new(AtomicUsize::new(15))), ..StudyOptions::default() };
    let error = calibration.run(out.path(), &stopped, |_| panic!("no evaluation ends")).unwrap_err();
    assert!(matches!(error, CalibrationError::Stopped { signal: 15 }), "{error}");
    assert!(!out.path().join("calibration.json").exists() && !out.path().join("calibration.csv").exists());
    let mut seen = Vec::new();
    let report = calibration.run(out.path(), &StudyOptions::default(), |e| seen.push(e.strength_n)).unwrap();
    assert_eq!(seen, report.evaluations.iter().map(|e| e.strength_n).collect::<Vec<_>>());
    assert!((report.strength_n / (50e3 * SECTION) - 1.0).abs() <= 1e-3, "{report:?}");
}
