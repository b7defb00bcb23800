//! The servo wall on a damped contact (docs/model.md section 6, "Servo walls"): a platen
//! servo-held at a force on one bead that sits on a floor, without gravity, with a normal
//! restitution of 0.3 and a time step a tenth of the contact's `1/omega`, where the contact's
//! dashpot answers the wall's advance seven times more strongly than its spring
//! (`gamma_n/(k_n dt)` about 7): a servo that leaves the dashpot out of its gain chatters
//! between its speed limits there and never holds the force. With the floor moving, the servo
//! follows the bead (its contacts' velocity, `v_c`) instead of trailing it.

use grainbond::run_scene;
use grainbond_scene::Scene;

/// The bead (radius 1 mm, 2600 kg/m^3) between the floor, moving up at `floor_speed` (m/s),
/// and the platen, servo-held at `force` (N) for `duration` (s).
fn scene(force: f64, duration: f64, floor_speed: f64) -> Scene {
    // Wall contact: k_n = 4 (5.1e7 N/m^2) a = 2.04e5 N/m, m = 1.089e-5 kg: omega = 1.37e5 rad/s.
    let text = format!(
        r#"(
    name: "servo on a damped contact",
    materials: {{ "glass": (density: 2600.0, contact: (stiffness: Scaled, normal_damping: Restitution(0.3))) }},
    particles: [Explicit([(position: (0.0, 0.0, 0.001), radius: 0.001, material: "glass")])],
    walls: {{
        "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass", velocity: (0.0, 0.0, {floor_speed:?})),
        "platen": (shape: Plane((point: (0.0, 0.0, 0.00201), normal: (0.0, 0.0, -1.0))), material: "glass"),
    }},
    gravity: (0.0, 0.0, 0.0),
    time_step: Fixed(7.3e-7),
    record: (interval: 0.0, probes: [WallForce("platen")]),
    stages: [
        WallMotion((wall: "platen", motion: Servo((target: Force({force:?}), max_speed: 0.05)))),
        Run((duration: {duration:?})),
    ],
)"#
    );
    Scene::from_ron(&text, "servo_damping.ron").expect("a valid scene")
}

/// The platen holds its force within 0.1 % over the last tenth of the run, and the force of
/// every recorded step of that tenth lies within 1 % of it.
#[test]
fn a_servo_on_a_damped_contact_holds_its_force() {
    let force = 0.5;
    let outcome = run_scene(&scene(force, 2e-3, 0.0), None).expect("the run");
    let w = outcome.world.walls.iter().position(|w| w.name == "platen").expect("the platen");
    let held = outcome.world.wall_normal_force(w);
    assert!((held / force - 1.0).abs() < 1e-3, "held {held} N against {force} N");
    let table = &outcome.recorder.table;
    let column = table.columns().iter().position(|c| c == "wall_force_n:platen_z").expect("the column");
    let rows: Vec<&[f64]> = table.rows().collect();
    for row in &rows[rows.len() - rows.len() / 10..] {
        // The platen's normal is -z: the force on it along z is the compressive force.
        let f = row[column];
        assert!((f / force - 1.0).abs() < 1e-2, "a step's force {f} N against {force} N");
    }
}

/// The floor pushes the bead up at 1 cm/s: the platen must retreat as fast. A servo on the force
/// error alone would hold it `v (K dt + Gamma)/gain` short, here 1e-2 (2.04e5 x 7.3e-7 + about
/// 1.0) / 0.5 = 0.024 N, 4.8 % of the target; following its contact it holds the force within
/// 0.1 % over the second half of the run.
#[test]
fn a_servo_follows_a_moving_sample() {
    let force = 0.5;
    let outcome = run_scene(&scene(force, 2e-3, 0.01), None).expect("the run");
    let table = &outcome.recorder.table;
    let column = table.columns().iter().position(|c| c == "wall_force_n:platen_z").expect("the column");
    let rows: Vec<&[f64]> = table.rows().collect();
    for row in &rows[rows.len() / 2..] {
        let f = row[column];
        assert!((f / force - 1.0).abs() < 1e-3, "a step's force {f} N against {force} N");
    }
}
