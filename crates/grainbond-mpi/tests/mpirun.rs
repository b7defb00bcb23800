//! `grainbond-mpi run` on 1 to 4 MPI ranks of a thread each, and on 2 of two threads each
//! (oversubscribed), against `grainbond run` of the same scene: byte for byte the same
//! series.csv and broken_bonds.csv, the same steps, intact bonds and final kinetic energy.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The scene of the tests.
fn scene_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pulled_lattice.ron")
}

/// `mpirun` with the flags a test host needs (more ranks than cores, and root in CI), each rank
/// on one thread.
fn mpirun(ranks: usize) -> Command {
    mpirun_threads(ranks, 1)
}

/// [`mpirun`] with `threads` threads a rank.
fn mpirun_threads(ranks: usize, threads: usize) -> Command {
    let mut command = Command::new("mpirun");
    command.args(["-n", &ranks.to_string(), "--oversubscribe"]);
    if std::env::var("USER").is_ok_and(|u| u == "root") || is_root() {
        command.arg("--allow-run-as-root");
    }
    command.env("RAYON_NUM_THREADS", threads.to_string());
    command
}

/// Whether this process runs as root (uid 0).
fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("Uid:")).map(|l| l.split_whitespace().nth(1) == Some("0")))
        .unwrap_or(false)
}

/// A field of a summary.json.
fn field(summary: &serde_json::Value, path: &[&str]) -> serde_json::Value {
    path.iter().fold(summary.clone(), |v, key| v[key].clone())
}

#[test]
fn a_distributed_run_writes_the_series_and_break_log_of_a_run_in_one_process_on_any_number_of_ranks() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("alone");
    let scene = grainbond_scene::Scene::from_file(&scene_file()).unwrap();
    let outcome = grainbond::run_scene(&scene, Some(&reference)).unwrap();
    let log = std::fs::read(reference.join("broken_bonds.csv")).unwrap();
    let series = std::fs::read(reference.join("series.csv")).unwrap();
    assert_eq!(series.iter().filter(|&&b| b == b'\n').count(), 1 + 1 + 15 + 1, "a header, t = 0, every 10 us, the end");
    let breaks = log.iter().filter(|&&b| b == b'\n').count() - 1;
    assert!(breaks >= 36, "the pull breaks at least a layer of bonds: {breaks}");
    let summary = &outcome.summary;
    for (ranks, threads) in [(1, 1), (2, 1), (3, 1), (4, 1), (2, 2)] {
        let out = dir.path().join(format!("ranks_{ranks}_threads_{threads}"));
        let status = mpirun_threads(ranks, threads)
            .arg(env!("CARGO_BIN_EXE_grainbond-mpi"))
            .args(["run", scene_file().to_str().unwrap(), "--out", out.to_str().unwrap()])
            .status()
            .unwrap();
        assert!(status.success(), "{ranks} ranks: grainbond-mpi run failed");
        assert!(std::fs::read(out.join("broken_bonds.csv")).unwrap() == log, "{ranks} ranks: the same break log");
        assert!(std::fs::read(out.join("series.csv")).unwrap() == series, "{ranks} ranks: the same series");
        let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
        let distributed: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(field(&distributed, &["steps"]), summary.steps, "{ranks} ranks");
        assert_eq!(field(&distributed, &["ranks"]), ranks);
        let intact = summary.bonds.as_ref().unwrap().intact;
        assert_eq!(field(&distributed, &["bonds_intact"]), intact, "{ranks} ranks");
        let energy = field(&distributed, &["final_kinetic_energy_j"]).as_f64().unwrap();
        assert_eq!(energy.to_bits(), summary.final_kinetic_energy_j.to_bits(), "{ranks} ranks: the same velocities");
        let owned: u64 = (0..ranks).map(|r| field(&distributed, &["pieces"])[r]["owned"].as_u64().unwrap()).sum();
        assert_eq!(owned, 360, "{ranks} ranks: every bead owned once");
        if ranks > 1 {
            assert!(field(&distributed, &["cuts"]).as_u64().unwrap() > 5, "{ranks} ranks: the beads migrated");
        }
    }
}

/// The error output of `grainbond-mpi run` on 2 ranks of the tests' scene with `from`
/// replaced by `to`, written as `name`; the run must fail.
fn refusal(name: &str, from: &str, to: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scene_file()).unwrap().replace(from, to);
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    let output = mpirun(2)
        .arg(env!("CARGO_BIN_EXE_grainbond-mpi"))
        .args(["run", path.to_str().unwrap(), "--out", dir.path().join("out").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!output.status.success());
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn a_scene_with_a_stage_not_run_in_pieces_is_refused_naming_it() {
    let settle = "Settle((kinetic_energy_per_particle: 1e-9, min_time: 0.0, max_time: 1e-4))";
    let stderr = refusal("settle.ron", "Run((duration: 1.5e-4))", settle);
    assert!(stderr.contains("settle.ron: stages[3] (Settle) is not run in pieces yet"), "{stderr}");
}

#[test]
fn a_probe_not_recorded_in_pieces_is_refused_naming_it() {
    let stderr = refusal("contacts.ron", "probes: [KineticEnergy,", "probes: [Contacts, KineticEnergy,");
    assert!(stderr.contains("contacts.ron: record.probes: Contacts is not recorded in pieces yet"), "{stderr}");
}
