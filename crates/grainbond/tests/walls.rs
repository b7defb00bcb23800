//! Walls moved by stages (docs/model.md section 6, "Servo walls" and "Stress and strain") on a
//! bonded simple-cubic column block of 3 x 3 x 5 equal beads between a floor and a platen,
//! without gravity, with absolute stiffnesses so that the block's stiffness is in closed form:
//! each of its 9 columns is 4 bonds of `K_BOND` and 2 wall contacts of `K_WALL` in series.
//! Pinned: a ramp ends exactly where it said; a placed platen stands at its gap; a servo holds
//! its force within 1 % and the block then compresses by the closed-form amount; the Love-Weber
//! stress over the block equals the platen's force over its section within 1 %; the Compress
//! stage's Young's modulus is the block's closed-form one within 2 %; a run stopped inside a
//! Compress stage resumes to the same bits.

use grainbond::{Checkpoint, RunControl, RunError, resume, run_scene, run_scene_with};
use grainbond_geom::math::Real;
use grainbond_scene::Scene;

/// Bead radius (m); the lattice spacing is one diameter, so neighbours touch.
const A: Real = 1e-3;
/// Bond and wall-contact normal stiffnesses (N/m).
const K_BOND: Real = 1e5;
const K_WALL: Real = 1e5;
/// Layers of the block along z, and columns across.
const LAYERS: Real = 5.0;
const COLUMNS: Real = 9.0;

/// The block's axial stiffness (N/m): 9 columns, each 4 bonds and 2 wall contacts in series.
fn block_stiffness() -> Real {
    COLUMNS / ((LAYERS - 1.0) / K_BOND + 2.0 / K_WALL)
}

/// The block's section (m^2): 3 x 3 cells of one diameter.
const SECTION: Real = 36e-6;

/// The block with the platen on top, then `stages` (RON), recording `probes`.
fn scene(stages: &str, probes: &str) -> Scene {
    let text = format!(
        r#"Scene(
    name: "bonded block",
    materials: {{ "glass": (
        density: 2600.0,
        contact: (stiffness: Absolute, k_n: {K_WALL}, k_t: {K_WALL}, k_r: 0.0, k_o: 0.0, normal_damping: Restitution(0.3)),
        bond: Some((k_n: {K_BOND}, k_s: {K_BOND}, k_r: 10.0, k_o: 10.0, gamma_n: 0.5, gamma_s: 0.5,
            thresholds: FromStrength(strength: 1000.0, d_mean: 0.002))),
    ) }},
    particles: [Lattice((origin: (-0.002, -0.002, 0.001), spacing: 0.002, counts: (3, 3, 5), radius: {A}, material: "glass"))],
    walls: {{
        "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
        "platen": (shape: Plane((point: (0.0, 0.0, 0.0105), normal: (0.0, 0.0, -1.0))), material: "glass"),
    }},
    gravity: (0.0, 0.0, 0.0),
    time_step: Auto(0.2),
    record: (interval: 1e-4, probes: [{probes}]),
    stages: [
        Bond((material: "glass", tolerance: 1e-9)),
        {stages}
    ],
)"#
    );
    Scene::from_ron(&text, "bonded block").expect("the scene reads")
}

/// The recorded column `name` of a run.
fn column(outcome: &grainbond::RunOutcome, name: &str) -> Vec<Real> {
    let table = &outcome.recorder.table;
    let k = table.columns().iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"));
    table.rows().map(|row| row[k]).collect()
}

#[test]
fn a_ramp_ends_where_it_said_and_a_placed_platen_stands_at_its_gap() {
    let gap = 1e-5;
    let stages = format!(
        r#"PlaceWall((wall: "platen", gap: {gap})),
        WallMotion((wall: "platen", motion: Ramp(displacement: (0.0, 0.0, 3e-6), duration: 1e-3))),
        Run((duration: 2e-3)),"#
    );
    let outcome = run_scene(&scene(&stages, r#"WallPosition("platen")"#), None).expect("the run");
    let top = 0.009 + A;
    let placed = &outcome.summary.stages[1].note;
    assert!(placed.contains("moved"), "{placed}");
    let z = column(&outcome, "wall_position_m:platen_z");
    let end = *z.last().unwrap();
    assert!((end - (top + gap + 3e-6)).abs() < 1e-15, "the ramp ended at {end} m");
    let platen = outcome.world.wall("platen").unwrap();
    assert_eq!(platen.velocity.norm(), 0.0, "at rest after the ramp");
}

#[test]
fn a_servo_holds_its_force_and_the_stresses_agree() {
    let force = 0.9;
    // The block from the floor to the platen: Love-Weber divides by the region's volume.
    let region = "Box(min: (-0.003, -0.003, 0.0), max: (0.003, 0.003, 0.01))";
    let stages = format!(
        r#"PlaceWall((wall: "platen")),
        WallMotion((wall: "platen", motion: Servo((target: Force({force}), max_speed: 0.01)))),
        Run((duration: 0.03)),"#
    );
    let probes = format!(r#"WallStress("platen", Fixed({SECTION})), WallPosition("platen"), Stress({region})"#);
    let outcome = run_scene(&scene(&stages, &probes), None).expect("the run");
    let time = column(&outcome, "time_s");
    let stress = column(&outcome, "wall_stress_pa:platen");
    let held: Vec<usize> = (0..time.len()).filter(|&k| time[k] > 0.015).collect();
    assert!(held.len() > 100);
    let target = force / SECTION;
    for &k in &held {
        assert!((stress[k] / target - 1.0).abs() < 0.01, "at {} s the platen's stress is {} Pa", time[k], stress[k]);
    }
    // The block compressed by F / K from where the platen was placed (touching).
    let z = column(&outcome, "wall_position_m:platen_z");
    let shortening = (0.009 + A) - z.last().unwrap();
    let expected = force / block_stiffness();
    assert!((shortening / expected - 1.0).abs() < 0.01, "shortened {shortening} m, not {expected} m");
    // Love-Weber over the block: its zz the platen's stress, its xx nothing.
    let lw_zz = column(&outcome, "stress_pa:box_-0.003_-0.003_0_0.003_0.003_0.01_zz");
    let lw_xx = column(&outcome, "stress_pa:box_-0.003_-0.003_0_0.003_0.003_0.01_xx");
    let last = time.len() - 1;
    assert!(
        (lw_zz[last] / stress[last] - 1.0).abs() < 0.01,
        "Love-Weber {} Pa, platen {} Pa",
        lw_zz[last],
        stress[last]
    );
    assert!(lw_xx[last].abs() < 1e-3 * stress[last], "a lateral stress of {} Pa", lw_xx[last]);
}

/// The block compressed at a slow platen speed to 0.2 % of strain.
fn compression() -> Scene {
    let stages = r#"PlaceWall((wall: "platen")),
        WallMotion((wall: "platen", motion: Velocity((0.0, 0.0, -0.001)))),
        Compress((wall: "platen", opposite: "floor", stress: Area(Fixed(36e-6)), until: Strain(0.002))),"#;
    scene(stages, "BondsIntact")
}

#[test]
fn the_compress_stage_gives_the_block_its_closed_form_modulus() {
    let outcome = run_scene(&compression(), None).expect("the run");
    let result = &outcome.summary.compression[0];
    // The platen-to-floor gap is 5 diameters: E = K L / A.
    let expected = block_stiffness() * 0.01 / SECTION;
    let modulus = result.youngs_modulus_pa.expect("a modulus");
    assert!((modulus / expected - 1.0).abs() < 0.02, "E = {modulus} Pa, closed form {expected} Pa");
    assert!(!result.failed && (result.final_strain - 0.002).abs() < 1e-4);
}

#[test]
fn a_run_stopped_inside_a_compression_resumes_to_the_same_bits() {
    let scene = compression();
    let whole = run_scene(&scene, None).expect("the whole run");
    let dir = std::env::temp_dir().join(format!("grainbond-walls-resume-{}", std::process::id()));
    let control = RunControl { max_steps: Some(1500), ..RunControl::default() };
    match run_scene_with(&scene, Some(&dir), &control) {
        Err(RunError::Stopped { .. }) => {}
        other => panic!("the run should stop at the step limit: {other:?}"),
    }
    let checkpoint = Checkpoint::read(&dir.join("checkpoint.ron")).expect("the checkpoint reads");
    let resumed = resume(checkpoint, Some(&dir)).expect("the resumed run");
    assert_eq!(format!("{:?}", resumed.summary.compression), format!("{:?}", whole.summary.compression));
    let rows = |o: &grainbond::RunOutcome| o.recorder.table.rows().map(<[Real]>::to_vec).collect::<Vec<_>>();
    assert_eq!(rows(&resumed), rows(&whole));
    std::fs::remove_dir_all(&dir).ok();
}

/// A platen moving away, or servo-held (a servo may stand still on a sample that holds its force,
/// and the strain the stage waits for would never come): the run is refused before it starts.
#[test]
fn a_compression_whose_platen_moves_away_or_is_servo_held_is_refused() {
    for motion in ["Velocity((0.0, 0.0, 0.001))", "Servo((target: Force(0.1), max_speed: 0.01))"] {
        let stages = format!(
            r#"PlaceWall((wall: "platen")),
        WallMotion((wall: "platen", motion: {motion})),
        Compress((wall: "platen", opposite: "floor", stress: Area(Fixed(36e-6)), until: Strain(0.002))),"#
        );
        let error = run_scene(&scene(&stages, "BondsIntact"), None).expect_err("the run is refused").to_string();
        assert!(error.contains("stages[3] (Compress).wall") && error.contains("never compressed"), "{motion}: {error}");
    }
}
