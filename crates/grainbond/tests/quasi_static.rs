//! The quasi-static methods of a Load stage (docs/model.md section 5: Quasi-static loading, Mass
//! scaling) on `ChainSpec`'s vertical chain of three 4 mm glass beads, two bonds of strength
//! C = 0.42 N (`k = 4 (5.1e7 N/m^2) a = 2.04e5 N/m`), under gravity: the bottom bead held, the middle one free, the top one the grip
//! pulled up. At every equilibrium the upper bond carries the lower one's tension plus the
//! middle bead's weight, so it reaches `C_n` first, when the grip pulls `C_n` plus its own
//! weight `m g`: the peak force. Afterwards the middle bead stays on the held one, and the grip
//! carries its own weight alone. Mass scaling reaches the same peak in fewer, longer steps.

use grainbond::{Checkpoint, RunControl, RunError, resume, run_scene, run_scene_with};
use grainbond_geom::math::Real;
use grainbond_scene::{ChainSpec, LoadMethod, Scene};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;
use std::time::Duration;

const A: Real = 2e-3;
const K: Real = 4.0 * 5.1e7 * A;
const C: Real = 0.42;

fn weight() -> Real {
    ChainSpec::default().grip_weight()
}

/// The chain pulled at 1 mm/s by `method` (RON).
fn chain(method: &str) -> Scene {
    let method: LoadMethod = ron::from_str(method).expect("a load method");
    ChainSpec { radius: A, strength: C, method, ..ChainSpec::default() }.scene()
}

#[test]
fn the_upper_bond_breaks_first_at_the_bond_strength_and_the_grip_keeps_its_weight() {
    let min_increment = 1e-10;
    let method = format!("QuasiStatic((max_increment: 1e-7, min_increment: {min_increment:?}))");
    let outcome = run_scene(&chain(&method), None).expect("the quasi-static pull");
    let traction = &outcome.summary.traction[0];
    // The break may come at most one smallest increment past the yield point.
    let peak_error = traction.peak_force_n - (C + weight());
    let expected = C + weight();
    assert!(
        (0.0..=K * min_increment * 1.01).contains(&peak_error),
        "peak {} N against {expected} N",
        traction.peak_force_n
    );
    assert!(traction.failed);
    let residual = traction.residual_force_n / weight() - 1.0;
    assert!(residual.abs() < 1e-6, "residual {} N against m g = {} N", traction.residual_force_n, weight());
    let bonds = outcome.world.bonds.as_ref().expect("bonds");
    assert_eq!(bonds.broken.len(), 1, "only the upper bond breaks");
    assert_eq!((bonds.broken[0].i.0, bonds.broken[0].j.0), (1, 2));
    // Parted: the bonds hang nothing on the grip but itself.
    let hanging = traction.hanging_weight_n.expect("the grip has parted from the held bead");
    assert!((hanging / weight() - 1.0).abs() < 1e-12, "hanging weight {hanging} N against m g = {} N", weight());
}

/// A pull that stops before any bond breaks leaves the grip joined to the held bead: no
/// hanging weight.
#[test]
fn an_unbroken_chain_has_not_parted() {
    let mut scene = chain("Explicit");
    for stage in &mut scene.stages {
        if let grainbond_scene::Stage::Load(load) = stage {
            load.until = grainbond_scene::LoadEnd::Displacement(1e-7);
        }
    }
    let outcome = run_scene(&scene, None).expect("a short pull");
    assert_eq!(outcome.summary.traction[0].hanging_weight_n, None);
}

/// With a parting, the residual is the weight the bonds hang on the grip once it parted: its
/// own, `m g`, so that `F_M` is the bond strength; the chain parts at the break, so the
/// parting ends where the failure was confirmed, by either method.
#[test]
fn a_parted_chain_leaves_the_grip_its_own_weight_as_the_residual() {
    for method in ["Explicit", "QuasiStatic((max_increment: 1e-7, min_increment: 1e-10))"] {
        let mut scene = chain(method);
        let mut travel = 0.0;
        for stage in &mut scene.stages {
            if let grainbond_scene::Stage::Load(load) = stage
                && let grainbond_scene::LoadEnd::Failure { parting, max_displacement, .. } = &mut load.until
            {
                *parting =
                    Some(grainbond_scene::Parting { speed: 1e-2, acceleration: 9.81, max_travel: *max_displacement });
                travel = *max_displacement;
            }
        }
        let outcome = run_scene(&scene, None).expect("the pull");
        let traction = &outcome.summary.traction[0];
        assert!(traction.failed && traction.displacement_m < 0.1 * travel, "{method}: {traction:?}");
        assert_eq!(traction.hanging_weight_n, Some(traction.residual_force_n), "{method}");
        assert!((traction.residual_force_n / weight() - 1.0).abs() < 1e-12, "{method}: {traction:?}");
        let strength = traction.strength_force_n / C - 1.0;
        assert!(strength.abs() < 0.01, "{method}: F_M {} N against C = {C} N", traction.strength_force_n);
        assert!(traction.method.contains("parted at 1e-2 m/s"), "{method}: {}", traction.method);
    }
}

/// The explicit pull at 1 mm/s meets the same peak: the quasi-static one is its limit.
#[test]
fn the_explicit_pull_meets_the_same_peak() {
    let quasi_static = run_scene(&chain("QuasiStatic((max_increment: 1e-7, min_increment: 1e-10))"), None)
        .expect("the quasi-static pull");
    let explicit = run_scene(&chain("Explicit"), None).expect("the explicit pull");
    let (q, e) = (quasi_static.summary.traction[0].peak_force_n, explicit.summary.traction[0].peak_force_n);
    assert!((e / q - 1.0).abs() < 0.01, "explicit {e} N against quasi-static {q} N");
}

/// A quasi-static stage refuses what it cannot do: bonds with a damage law (their time).
#[test]
fn a_damage_law_is_refused_by_name() {
    let method = "QuasiStatic((max_increment: 1e-7, min_increment: 1e-10))";
    let mut scene = chain(method);
    let bond = scene.materials.get_mut("glass").and_then(|m| m.bond.as_mut()).expect("a bond");
    bond.damage = grainbond_bond::Damage::Softening(grainbond_bond::Softening {
        fracture_energy: grainbond_bond::FractureEnergy::PerBond(1e-6),
        branch: grainbond_bond::SofteningBranch::Linear,
    });
    let error = run_scene(&scene, None).expect_err("refused").to_string();
    assert!(error.contains("damage law") && error.contains("Explicit"), "{error}");
}

fn read(dir: &Path, file: &str) -> Vec<u8> {
    std::fs::read(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// A quasi-static stage stopped between two increments resumes from its checkpoint to the
/// outputs of the uninterrupted run, and checkpoints at every increment change no bit.
#[test]
fn a_stopped_quasi_static_stage_resumes_to_the_same_bits() {
    let scene = chain("QuasiStatic((max_increment: 1e-7, min_increment: 1e-10))");
    let outputs = ["series.csv", "broken_bonds.csv", "summary.json"];
    let whole = tempfile::tempdir().unwrap();
    run_scene(&scene, Some(whole.path())).unwrap();

    let timed = tempfile::tempdir().unwrap();
    let control = RunControl { checkpoint_every: Some(Duration::ZERO), ..RunControl::default() };
    run_scene_with(&scene, Some(timed.path()), &control).unwrap();
    for file in ["series.csv", "broken_bonds.csv"] {
        assert!(read(whole.path(), file) == read(timed.path(), file), "{file} differs with checkpoints");
    }

    // A stop request standing from the start is met after the stage's first increment.
    let stopped = tempfile::tempdir().unwrap();
    let control = RunControl { stop: Some(Arc::new(AtomicUsize::new(15))), ..RunControl::default() };
    let error = run_scene_with(&scene, Some(stopped.path()), &control).unwrap_err();
    assert!(matches!(error, RunError::Stopped { .. }), "{error}");
    assert!(read(stopped.path(), "series.csv").len() < read(whole.path(), "series.csv").len());
    let checkpoint = Checkpoint::read(&stopped.path().join("checkpoint.ron")).unwrap();
    resume(checkpoint, Some(stopped.path())).unwrap();
    for file in &outputs[..2] {
        assert!(read(whole.path(), file) == read(stopped.path(), file), "{file} differs after the resume");
    }
    let traction = |dir: &Path| {
        let summary: serde_json::Value = serde_json::from_slice(&read(dir, outputs[2])).unwrap();
        summary["traction"].to_string()
    };
    assert_eq!(traction(whole.path()), traction(stopped.path()));
}

/// Mass scaling by 100 lets the explicit pull step ten times longer: the bond still breaks at
/// `C_n + m g` (gravity pulls with the true weights) within 1 %, in a tenth of the steps a
/// metre of travel, and the masses and the step are the true ones again after the stage.
#[test]
fn a_mass_scaled_pull_meets_the_same_peak_in_a_tenth_of_the_steps() {
    let explicit = run_scene(&chain("Explicit"), None).expect("the explicit pull");
    let scaled = run_scene(&chain("MassScaled((time_step: 5.6e-5))"), None).expect("the mass-scaled pull");
    let peak = scaled.summary.traction[0].peak_force_n;
    assert!((peak / (C + weight()) - 1.0).abs() < 0.01, "peak {peak} N against {} N", C + weight());
    let steps_per_metre = |o: &grainbond::RunOutcome| {
        o.summary.stages.last().expect("stages").steps as Real / o.summary.traction[0].displacement_m
    };
    let ratio = steps_per_metre(&explicit) / steps_per_metre(&scaled);
    assert!((ratio - 10.0).abs() < 0.01, "{ratio} times fewer steps a metre of travel");
    assert_eq!(scaled.world.mass_scale(), 1.0);
    assert_eq!(scaled.world.dt, 5.6e-6);
    let true_mass = weight() / 9.81;
    assert!((scaled.world.particles.mass[1] / true_mass - 1.0).abs() < 1e-12);
    let inertia = scaled.summary.traction[0].inertial_number.expect("an inertial number");
    let unscaled = explicit.summary.traction[0].inertial_number.expect("an inertial number");
    assert!((inertia / unscaled - 10.0).abs() < 0.1, "inertial number {inertia:e} against {unscaled:e} unscaled");
}

/// A chain still swinging when its masses are scaled keeps its velocities: the kinetic energy
/// the heavier beads carry is energy the run received, not a runaway.
#[test]
fn masses_scaled_in_motion_keep_their_velocities() {
    let mut scene = chain("MassScaled((time_step: 5.6e-5))");
    let grainbond_scene::ParticleSource::Explicit(beads) = &mut scene.particles[0] else { panic!("an explicit chain") };
    beads[1].velocity = grainbond_geom::math::Vector::new(3e-3, 0.0, 0.0);
    let outcome = run_scene(&scene, None).expect("the watchdog lets the heavier swinging beads run");
    let bonds = outcome.world.bonds.as_ref().expect("bonds");
    assert!(!bonds.broken.is_empty(), "the pull runs on until a bond breaks");
}

/// Mass scaling makes particles heavier, never lighter; an inertial number above the stage's
/// limit is a warning of the summary.
#[test]
fn mass_scaling_refuses_a_shorter_step_and_warns_of_inertia() {
    let error = run_scene(&chain("MassScaled((time_step: 1e-6))"), None).expect_err("refused").to_string();
    assert!(error.contains("MassScaled.time_step") && error.contains("never lighter"), "{error}");
    let warned = run_scene(&chain("MassScaled((time_step: 5.6e-5, max_inertial_number: 1e-9))"), None).unwrap();
    assert!(warned.summary.warnings.iter().any(|w| w.contains("inertial number")), "{:?}", warned.summary.warnings);
}
