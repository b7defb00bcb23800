//! `grainbond::sweep`: the grid and its paths, the refusals, resume, the parallel runs' bitwise
//! outputs, and a real sweep of the single bond whose force at break follows the bond strength.

use grainbond::sweep::{Axis, RunStatus, StudyOptions, Sweep, SweepError, SweepOptions};
use grainbond::{RunControl, run_scene_with};
use grainbond_scene::{ParticleSource, Scene, Stage};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;

fn single_bond() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/single_bond.ron");
    Scene::from_file(&path).unwrap()
}

/// Twenty beads dropped in a box: a random source for the seeds.
fn random_box() -> Scene {
    Scene::from_ron(
        r#"Scene(name: "box", materials: {"glass": (density: 2600.0, bond: Some(()))},
        particles: [RandomBox((min: (0.0, 0.0, 0.0), max: (0.02, 0.02, 0.02), count: 20,
            diameters: Constant(0.002), material: "glass", seed: 7))],
        time_step: Auto(0.1),
        stages: [Run((duration: 1e-4)), Bond((material: "glass", tolerance: 0.0)), Run((duration: 1e-4))])"#,
        "box.ron",
    )
    .unwrap()
}

fn axis(path: &str, values: &[&str]) -> Axis {
    Axis { path: path.into(), values: values.iter().map(|v| v.to_string()).collect(), linked: Vec::new() }
}

fn strength_sweep(values: &[&str]) -> Sweep {
    Sweep::new(&single_bond(), Path::new("."), &[axis("C", values)], None).unwrap()
}

fn quiet(jobs: usize) -> SweepOptions {
    SweepOptions { runs: StudyOptions { jobs: Some(jobs), ..StudyOptions::default() }, ..SweepOptions::default() }
}

#[test]
fn the_grid_is_the_product_of_the_axes_and_the_seeds() {
    let mut rate = axis("stages.2.duration", &["1e-4", "2e-4"]);
    rate.linked.push(("materials.glass.density".into(), vec!["2000.0".into(), "3000.0".into()]));
    let axes = [rate, axis("k_s", &["1e7", "2e7", "4e7"])];
    let sweep = Sweep::new(&random_box(), Path::new("."), &axes, Some(&[1, 2])).unwrap();
    let runs = sweep.runs();
    assert_eq!(runs.len(), 2 * 3 * 2);
    assert_eq!(runs[0].name, "duration=1e-4_k_s=1e7_seed=1");
    assert_eq!(runs[11].name, "duration=2e-4_k_s=4e7_seed=2");
    assert_eq!(
        runs[3].values,
        [("duration", "1e-4"), ("density", "2000.0"), ("k_s", "2e7"), ("seed", "2")]
            .map(|(a, b)| (a.to_string(), b.to_string()))
    );
    let last = &runs[11].scene;
    let ParticleSource::RandomBox(source) = &last.particles[0] else { panic!() };
    let Stage::Run(run) = &last.stages[2] else { panic!() };
    let glass = &last.materials["glass"];
    assert_eq!((source.seed, run.duration, glass.density, glass.bond.as_ref().unwrap().k_s), (2, 2e-4, 3000.0, 4e7));
    // Everything else is the scene's own.
    let mut back = last.clone();
    back.particles = random_box().particles;
    back.stages[2] = random_box().stages[2].clone();
    back.materials = random_box().materials;
    assert_eq!(back, random_box());
    assert_eq!(sweep.axis_labels(), ["duration", "k_s"]);
}

#[test]
fn bad_paths_and_values_are_refused_before_anything_runs() {
    let error =
        |axes: &[Axis], seeds: Option<&[u64]>| Sweep::new(&single_bond(), Path::new("."), axes, seeds).unwrap_err();
    let file = single_bond().source().to_string();
    let path = error(&[axis("materials.glass.bond.k_x", &["1"])], None);
    assert!(matches!(&path, SweepError::Path { path, .. } if path == "materials.glass.bond.k_x"), "{path}");
    assert!(
        path.to_string().starts_with(&format!("{file}: --set materials.glass.bond.k_x: Unexpected field named `k_x`")),
        "{path}"
    );
    let value = error(&[axis("C", &["0.42", "-1"])], None).to_string();
    assert_eq!(
        value,
        format!(
            "{file}: --set C=-1: `materials.glass.bond.thresholds.strength`: must be positive and finite (got -1.0)"
        )
    );
    let typed = error(&[axis("stages.0.tolerance", &["x1"])], None).to_string();
    assert!(typed.starts_with(&format!("{file}: --set stages.0.tolerance=x1: ")), "{typed}");
    let index = error(&[axis("stages.7.tolerance", &["1"])], None).to_string();
    assert!(index.ends_with("`stages` has 4 entries (indices 0 to 3): `7` is not one of them"), "{index}");
    assert!(error(&[axis("C", &["0.2", "0.2"])], None).to_string().ends_with("--set C=0.2: given twice"));
    assert!(error(&[axis("C", &["0.2"]), axis("strength", &["0.3"])], None).to_string().contains("both set"));
    assert!(error(&[], Some(&[1])).to_string().contains("no random particle source"));
    assert!(error(&[], None).to_string().contains("nothing to sweep"));
    let seeds = Sweep::new(&random_box(), Path::new("."), &[], Some(&[4, 5, 4])).unwrap_err().to_string();
    assert!(seeds.ends_with("--seeds: the seed 4 is given twice (at places 1 and 3)"), "{seeds}");
    let mut linked = axis("C", &["0.2", "0.3"]);
    linked.linked.push(("k_s".into(), vec!["1e7".into()]));
    assert!(error(&[linked], None).to_string().ends_with("--set k_s: 1 values for the 2 of the axis it moves with"));
    // A linked field may repeat a value: each goes with a distinct value of its axis.
    let mut repeats = axis("C", &["0.2", "0.3"]);
    repeats.linked.push(("k_s".into(), vec!["1e7".into(), "1e7".into()]));
    assert_eq!(Sweep::new(&single_bond(), Path::new("."), &[repeats], None).unwrap().runs().len(), 2);
    assert_eq!(Axis::parse("C=0.1,Fixed(1, 2)").unwrap(), ("C".into(), vec!["0.1".into(), "Fixed(1, 2)".into()]));
    assert!(Axis::parse("C").is_err());
}

#[test]
fn the_force_at_break_follows_the_bond_strength() {
    let out = tempfile::tempdir().unwrap();
    let report = strength_sweep(&["0.21", "0.42", "0.84"]).run(out.path(), &quiet(2)).unwrap();
    // One bond in pure tension breaks at C_n = C (docs/model.md 4): F_M = peak - residual.
    let forces: Vec<f64> = report.runs.iter().map(|r| r.number("traction.strength_force_n").unwrap()).collect();
    for (force, c) in forces.iter().zip([0.21, 0.42, 0.84]) {
        assert!((force / c - 1.0).abs() < 0.01, "F_M {force} N for C = {c} N");
    }
    assert!((forces[2] / forces[0] - 4.0).abs() < 0.01 * 4.0, "{forces:?}");
    // sweep.csv holds the same numbers, one row per run.
    let csv = std::fs::read_to_string(&report.table).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[..3], ["run", "C", "status"]);
    let column = header.iter().position(|h| *h == "traction.strength_force_n").unwrap();
    let read: Vec<f64> = lines.map(|l| l.split(',').nth(column).unwrap().parse().unwrap()).collect();
    assert_eq!(read, forces);
    // As the run's summary.json spells them, to the last digit.
    let summary = std::fs::read_to_string(out.path().join("runs/C=0.84/summary.json")).unwrap();
    let spelt = summary.split("\"strength_force_n\": ").nth(1).unwrap().split([',', '\n']).next().unwrap();
    let cell = csv.lines().last().unwrap().split(',').nth(column).unwrap();
    assert_eq!(cell, spelt);
    let stems: Vec<String> = report.plots.iter().map(|p| p.file_name().unwrap().to_string_lossy().into()).collect();
    assert!(
        stems.contains(&"traction_peak_force_n_vs_C".to_string())
            && stems.contains(&"bonds_broken_total_vs_C".to_string())
    );
    for stem in &report.plots {
        assert!(stem.with_extension("svg").is_file() && stem.with_extension("png").is_file(), "{}", stem.display());
    }
}

/// The files of a run that must not depend on the number of jobs (the summary without its
/// wall times).
fn run_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    for run in std::fs::read_dir(dir.join("runs")).unwrap() {
        let run = run.unwrap().path();
        let name = |file: &str| format!("{}/{file}", run.file_name().unwrap().to_string_lossy());
        for file in ["series.csv", "broken_bonds.csv", "scene.ron", "complete.json"] {
            files.push((name(file), std::fs::read(run.join(file)).unwrap()));
        }
        let text = std::fs::read(run.join("summary.json")).unwrap();
        let mut summary: serde_json::Value = serde_json::from_slice(&text).unwrap();
        for timed in ["wall_time_s", "particle_steps_per_second"] {
            summary.as_object_mut().unwrap().remove(timed).unwrap();
        }
        files.push((name("summary.json"), summary.to_string().into_bytes()));
    }
    files.sort();
    files
}

#[test]
fn runs_are_bitwise_the_same_whatever_the_jobs() {
    let sweep = strength_sweep(&["0.3", "0.42", "0.6", "0.9"]);
    let (one, three) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    sweep.run(one.path(), &quiet(1)).unwrap();
    sweep.run(three.path(), &quiet(3)).unwrap();
    let (a, b) = (run_files(one.path()), run_files(three.path()));
    assert_eq!(a.len(), 4 * 5);
    assert!(a == b, "the outputs differ with 1 and 3 jobs");
}

#[test]
fn a_sweep_run_again_redoes_only_its_incomplete_runs() {
    let out = tempfile::tempdir().unwrap();
    let sweep = strength_sweep(&["0.3", "0.42"]);
    // Stopped before it began: no run started, the table says so.
    let mut stopped = quiet(2);
    stopped.runs.stop = Some(Arc::new(AtomicUsize::new(2)));
    let report = sweep.run(out.path(), &stopped).unwrap();
    assert_eq!(report.stopped, Some(2));
    assert!(report.runs.iter().all(|r| !r.ran && matches!(r.status, RunStatus::Incomplete(_))));
    assert!(std::fs::read_to_string(&report.table).unwrap().contains("incomplete: not started"));
    let report = sweep.run(out.path(), &quiet(2)).unwrap();
    assert!(report.runs.iter().all(|r| r.ran && r.status == RunStatus::Done));
    // One run loses its completion record, as if killed before its end: only it runs again.
    let dirs: Vec<PathBuf> = report.runs.iter().map(|r| out.path().join("runs").join(&r.name)).collect();
    let modified = |dir: &Path| std::fs::metadata(dir.join("summary.json")).unwrap().modified().unwrap();
    let kept = modified(&dirs[0]);
    std::fs::remove_file(dirs[1].join("complete.json")).unwrap();
    let again = sweep.run(out.path(), &quiet(2)).unwrap();
    assert_eq!(again.runs.iter().map(|r| r.ran).collect::<Vec<_>>(), [false, true]);
    assert_eq!(modified(&dirs[0]), kept);
    assert_eq!(again.runs[0].number("traction.peak_force_n"), report.runs[0].number("traction.peak_force_n"));
    // A run killed after 100 steps leaves a checkpoint: the sweep continues it from there, to
    // the uninterrupted run's results.
    std::fs::remove_file(dirs[1].join("complete.json")).unwrap();
    let killed = RunControl { max_steps: Some(100), ..RunControl::default() };
    assert!(run_scene_with(&sweep.runs()[1].scene, Some(&dirs[1]), &killed).is_err());
    let resumed = sweep.run(out.path(), &quiet(2)).unwrap();
    assert_eq!(resumed.runs[1].number("resumed_from_step"), Some(100.0));
    for quantity in ["traction.peak_force_n", "traction.strength_force_n", "steps"] {
        assert_eq!(resumed.runs[1].number(quantity), report.runs[1].number(quantity), "{quantity}");
    }
    // Another definition is refused, and taken with force, which removes the old runs.
    let other = strength_sweep(&["0.3", "0.5"]);
    let refused = other.run(out.path(), &quiet(2)).unwrap_err().to_string();
    assert!(refused.contains("holds a sweep of") && refused.contains("--force"), "{refused}");
    std::fs::write(out.path().join("notes.txt"), "mine").unwrap();
    let mut forced = quiet(2);
    forced.runs.force = true;
    other.run(out.path(), &forced).unwrap();
    assert!(!dirs[1].exists() && out.path().join("notes.txt").is_file());
    assert!(out.path().join("runs/C=0.5/summary.json").is_file());
}

#[test]
fn the_command_line_sweeps_and_refuses_with_a_reason() {
    let grainbond = env!("CARGO_BIN_EXE_grainbond");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/single_bond.ron");
    let out = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        std::process::Command::new(grainbond)
            .arg("sweep")
            .arg(&scene)
            .args(args)
            .arg("--out")
            .arg(out.path())
            .output()
            .unwrap()
    };
    let bad = run(&["--set", "k_s=1e7,-2", "--quiet"]);
    let message = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success() && message.contains("--set k_s=-2: `materials.glass.bond.k_s`"), "{message}");
    let good = run(&["--set", "C=0.3,0.42", "--with", "k_s=4e7,5e7", "--jobs", "2", "--quiet"]);
    assert!(good.status.success(), "{}", String::from_utf8_lossy(&good.stderr));
    let csv = std::fs::read_to_string(out.path().join("sweep.csv")).unwrap();
    assert!(csv.starts_with("run,C,k_s,status,") && csv.contains("\nC=0.42,0.42,5e7,ok,"), "{csv}");
    assert!(out.path().join("sweep.ron").is_file() && out.path().join("runs/C=0.3/scene.ron").is_file());
}

/// A small bonded cylinder poured, settled and compressed to failure (its first two stages
/// are the pour that runs of one seed share).
fn poured_cylinder() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/shared_pour.ron");
    Scene::from_file(&path).unwrap()
}

#[test]
fn runs_of_one_seed_share_one_pour_to_the_same_bits_as_runs_alone() {
    let scene = poured_cylinder();
    let sweep = Sweep::new(&scene, Path::new("."), &[axis("C", &["0.3", "0.6"])], Some(&[1, 2])).unwrap();
    let out = tempfile::tempdir().unwrap();
    let report = sweep.run(out.path(), &quiet(2)).unwrap();
    assert!(report.runs.iter().all(|r| r.status == RunStatus::Done), "{:?}", report.runs);
    // One pour a seed, whatever the bond strength.
    assert_eq!(std::fs::read_dir(out.path().join("pours")).unwrap().count(), 2);
    // The pour alone: its stages of the scene, the seed's steps.
    let pour_steps = |seed: u64| {
        let mut pour = sweep.runs().iter().find(|r| r.seed == Some(seed)).unwrap().scene.clone();
        pour.stages.truncate(2);
        grainbond::run_scene(&pour, None).unwrap().summary.steps as f64
    };
    let steps = [pour_steps(1), pour_steps(2)];
    assert_ne!(steps[0], steps[1], "the seeds pour alike");
    let mut peaks = Vec::new();
    for (run, record) in sweep.runs().iter().zip(&report.runs) {
        let seed = run.seed.unwrap() as usize;
        assert_eq!(record.number("resumed_from_step"), Some(steps[seed - 1]), "{}", run.name);
        let alone = tempfile::tempdir().unwrap();
        grainbond::run_scene(&run.scene, Some(alone.path())).unwrap();
        let dir = out.path().join("runs").join(&run.name);
        for file in ["series.csv", "broken_bonds.csv", "stress_strain.csv"] {
            let (shared, own) =
                (std::fs::read(dir.join(file)).unwrap(), std::fs::read(alone.path().join(file)).unwrap());
            assert!(shared == own, "{}/{file} differs from the run alone", run.name);
        }
        peaks.push(record.number("compression.peak_stress_pa").unwrap());
    }
    // The later stages are each run's own: the stronger bonds hold a higher peak.
    assert!(peaks[0] < peaks[2] && peaks[1] < peaks[3], "peak stresses {peaks:?}");
    // Another study forced into the folder removes the old pours with the old runs.
    let other = Sweep::new(&scene, Path::new("."), &[axis("C", &["0.4"])], Some(&[2])).unwrap();
    let mut forced = quiet(2);
    forced.runs.force = true;
    other.run(out.path(), &forced).unwrap();
    assert_eq!(std::fs::read_dir(out.path().join("pours")).unwrap().count(), 1);
}
