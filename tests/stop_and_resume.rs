//! Pins stopping and resuming (issue: every input gets an answer): a run stopped after some
//! steps leaves a checkpoint and its partial outputs, and its resume ends in byte-identical
//! outputs, with the start's critical step and the resumed part's throughput in its summary;
//! checkpoints written on the wall clock change no bit; and a checkpoint that was corrupted,
//! or whose scene belongs to another run, is refused naming the field.

mod common;

use grainbond::{Checkpoint, RunControl, RunError, StopReason, resume, run_scene, run_scene_with};
use grainbond_geom::ParticleId;
use std::path::Path;
use std::time::Duration;

fn column() -> grainbond_scene::Scene {
    common::resumable_column("(plot: true)")
}

fn read(dir: &Path, file: &str) -> Vec<u8> {
    std::fs::read(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

const OUTPUTS: [&str; 4] = ["series.csv", "broken_bonds.csv", "force.svg", "force.png"];

#[test]
fn a_stopped_run_resumes_to_the_outputs_of_the_uninterrupted_run() {
    let scene = column();
    let whole = tempfile::tempdir().unwrap();
    let uninterrupted = run_scene(&scene, Some(whole.path())).unwrap();
    assert!(uninterrupted.summary.bonds.as_ref().unwrap().broken.total() > 0, "the pull breaks bonds");
    let steps = uninterrupted.summary.steps;

    let stopped = tempfile::tempdir().unwrap();
    let control = RunControl { max_steps: Some(steps / 2), ..RunControl::default() };
    let error = run_scene_with(&scene, Some(stopped.path()), &control).unwrap_err();
    assert!(matches!(error, RunError::Stopped { reason: StopReason::StepLimit(_), .. }), "{error}");
    let partial: serde_json::Value = serde_json::from_slice(&read(stopped.path(), "summary.json")).unwrap();
    assert!(partial["error"].as_str().unwrap().contains("stopped"), "{partial}");
    assert!(read(stopped.path(), "series.csv").len() < read(whole.path(), "series.csv").len());

    let checkpoint = Checkpoint::read(&stopped.path().join("checkpoint.ron")).unwrap();
    assert_eq!(checkpoint.world.step, steps / 2);
    let resumed = resume(checkpoint, Some(stopped.path())).unwrap();
    for file in OUTPUTS {
        assert!(read(whole.path(), file) == read(stopped.path(), file), "{file} differs");
    }
    let (a, b) = (&uninterrupted.summary, &resumed.summary);
    assert_eq!(a.critical_time_step_s, b.critical_time_step_s, "the start's critical step, after a resume too");
    assert_eq!((b.resumed_from_step, b.steps_timed, b.steps), (Some(steps / 2), steps - steps / 2, steps));
    assert_eq!((a.resumed_from_step, a.steps_timed), (None, steps));
}

#[test]
fn checkpoints_on_the_wall_clock_change_no_bit() {
    let scene = column();
    let (plain, timed) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    run_scene(&scene, Some(plain.path())).unwrap();
    // A checkpoint at every check of the watchdog.
    let control = RunControl { checkpoint_every: Some(Duration::ZERO), ..RunControl::default() };
    run_scene_with(&scene, Some(timed.path()), &control).unwrap();
    for file in OUTPUTS.into_iter().chain(["checkpoint.ron"]) {
        assert!(read(plain.path(), file) == read(timed.path(), file), "{file} differs");
    }
}

/// The checkpoint of the column halfway through its pull, as text.
fn halfway() -> String {
    let dir = tempfile::tempdir().unwrap();
    let control = RunControl { max_steps: Some(400), ..RunControl::default() };
    run_scene_with(&column(), Some(dir.path()), &control).unwrap_err();
    String::from_utf8(read(dir.path(), "checkpoint.ron")).unwrap()
}

/// The refusal of the checkpoint `text` changed by `corrupt`.
fn refusal(text: &str, corrupt: impl FnOnce(&mut Checkpoint)) -> String {
    let mut checkpoint = Checkpoint::from_ron(text, "halfway.ron").unwrap();
    corrupt(&mut checkpoint);
    let corrupted = ron::to_string(&checkpoint).unwrap();
    Checkpoint::from_ron(&corrupted, "corrupted.ron").unwrap_err().to_string()
}

#[test]
fn corrupted_checkpoints_are_refused_naming_the_field() {
    let text = halfway();
    type Corruption = Box<dyn FnOnce(&mut Checkpoint)>;
    let cases: [(&str, Corruption); 8] = [
        ("world.dt", Box::new(|c| c.world.dt = 0.0)),
        ("world.particles.position[5]", Box::new(|c| c.world.particles.position[5].x = f64::NAN)),
        ("world.particles.velocity", Box::new(|c| c.world.particles.velocity.pop().map(drop).unwrap())),
        ("world.particles.radius[7]", Box::new(|c| c.world.particles.radius[7] *= 1.5)),
        ("world.groups[1]", Box::new(|c| c.world.groups[1].members.push(ParticleId(72)))),
        ("world.lost[0]", Box::new(|c| c.world.lost.push(ParticleId(1000)))),
        ("world.time", Box::new(|c| c.world.time = f64::INFINITY)),
        ("world.bonds.material", Box::new(|c| c.world.bonds.as_mut().unwrap().material.k_n *= 2.0)),
    ];
    for (field, corrupt) in cases {
        let message = refusal(&text, corrupt);
        assert!(message.starts_with("corrupted.ron") && message.contains(field), "{field}: {message}");
    }
    // The velocities the last step predicted: one per particle, finite; a checkpoint without
    // them reads (the velocities stand in).
    for (field, from, to) in [
        ("world.predicted_velocity", "predicted_velocity:[", "predicted_velocity:[(0.0,0.0,0.0),"),
        ("world.predicted_spin[0]", "predicted_spin:[(0.0,", "predicted_spin:[(NaN,"),
    ] {
        let corrupted = text.replacen(from, to, 1);
        assert_ne!(corrupted, text, "the checkpoint writes `{from}`");
        let message = Checkpoint::from_ron(&corrupted, "corrupted.ron").unwrap_err().to_string();
        assert!(message.starts_with("corrupted.ron") && message.contains(field), "{field}: {message}");
    }
    let start = text.find("predicted_velocity:[").unwrap();
    let end = start + text[start..].find("]").unwrap();
    let without = format!("{}predicted_velocity:[{}", &text[..start], &text[end..]);
    assert!(Checkpoint::from_ron(&without, "without.ron").is_ok());
    // The stage in progress past the end of the scene.
    let past = text.replacen("runner:(stage:", "runner:(stage:9", 1);
    assert_ne!(past, text, "the runner's stage is written as `runner:(stage:`");
    let message = Checkpoint::from_ron(&past, "past.ron").unwrap_err().to_string();
    assert!(message.contains("runner.stage"), "{message}");
}

#[test]
fn a_checkpoint_whose_scene_belongs_to_another_run_is_refused() {
    let text = halfway();
    // Another column: wider beads, the same count.
    let other = refusal(&text, |c| {
        let grainbond_scene::ParticleSource::Lattice(lattice) = &mut c.scene.particles[0] else { panic!() };
        lattice.radius = 0.0021;
    });
    assert!(other.contains("radius"), "{other}");
    let denser = refusal(&text, |c| c.scene.materials.get_mut("glass").unwrap().density = 2500.0);
    assert!(denser.contains("world.contact") || denser.contains("mass"), "{denser}");
    let fewer = refusal(&text, |c| {
        let grainbond_scene::ParticleSource::Lattice(lattice) = &mut c.scene.particles[0] else { panic!() };
        lattice.counts.2 = 7;
    });
    assert!(fewer.contains("holds 72 particles, the scene 63"), "{fewer}");
}
