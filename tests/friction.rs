//! Pins the tangential, rolling and torsion laws against rigid-body mechanics of a sphere on
//! a plane (issue: engine core, tests 3-5):
//! - thrown sliding without spin, it rolls from `t = 2 v0/(7 mu g)` at `v = 5/7 v0`;
//! - rolling with rolling resistance `mu_r`, it decelerates at `5/7 mu_r g`;
//! - spinning about the normal with torsion resistance `mu_o`, its spin decays at
//!   `5 mu_o g/(2 a)`.

mod common;

use common::{bead_mass, slope, world};

const A: f64 = 2e-3;
const G: f64 = 9.81;

/// A bead resting on a floor (at its static overlap) with the given initial motion.
fn bead_on_floor(contact: &str, velocity: (f64, f64, f64), spin: (f64, f64, f64)) -> grainbond::World {
    let k = 5.1e7 * 4.0 * A;
    let z = A - bead_mass(A) * G / k;
    world(&format!(
        r#"Scene(
        name: "bead on floor",
        materials: {{ "glass": (density: 2600.0, contact: ({contact})) }},
        particles: [Explicit([(position: (0.0, 0.0, {z}), radius: {A}, material: "glass",
            velocity: {velocity:?}, spin: {spin:?})])],
        walls: {{ "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") }},
        time_step: Auto(0.05),
        stages: [Run((duration: 1.0))],
    )"#
    ))
}

#[test]
fn sliding_sphere_starts_rolling_at_five_sevenths() {
    let (v0, mu) = (0.1, 0.3);
    let mut w = bead_on_floor(
        &format!("normal_damping: Restitution(0.3), mu_s: {mu}, mu_d: {mu}"),
        (v0, 0.0, 0.0),
        (0.0, 0.0, 0.0),
    );
    // Sliding ends when the contact point's velocity v - a w_y vanishes.
    let slip = |w: &grainbond::World| w.particles.velocity[0].x - A * w.particles.spin[0].y;
    let mut previous = slip(&w);
    while slip(&w) > 0.0 {
        previous = slip(&w);
        w.step();
        assert!(w.time < 0.1, "never started rolling");
    }
    let now = slip(&w);
    let t_roll = w.time - w.dt * now / (now - previous);
    let expected_t = 2.0 * v0 / (7.0 * mu * G);
    assert!((t_roll / expected_t - 1.0).abs() < 1e-2, "rolls at {t_roll} s, expected {expected_t} s");
    let v = w.particles.velocity[0].x;
    assert!((v / (5.0 / 7.0 * v0) - 1.0).abs() < 1e-2, "rolls at {v} m/s, expected {}", 5.0 / 7.0 * v0);
}

#[test]
fn rolling_resistance_decelerates_at_five_sevenths_mu_r_g() {
    let (v0, mu_r) = (0.1, 0.05);
    let mut w = bead_on_floor(
        &format!("normal_damping: Restitution(0.3), mu_s: 0.5, mu_d: 0.5, mu_r: {mu_r}"),
        (v0, 0.0, 0.0),
        (0.0, v0 / A, 0.0),
    );
    let (mut t, mut v) = (Vec::new(), Vec::new());
    while w.time < 0.1 {
        w.step();
        // Skip the first millisecond, while the rolling spring loads up.
        if w.time > 1e-3 && w.step.is_multiple_of(10) {
            t.push(w.time);
            v.push(w.particles.velocity[0].x);
        }
    }
    let deceleration = -slope(&t, &v);
    let expected = 5.0 / 7.0 * mu_r * G;
    assert!((deceleration / expected - 1.0).abs() < 1e-2, "decelerates at {deceleration}, expected {expected}");
}

#[test]
fn torsion_resistance_decays_spin_at_five_mu_o_g_over_two_a() {
    let (w0, mu_o) = (50.0, 0.05);
    let mut w = bead_on_floor(
        &format!("normal_damping: Restitution(0.3), mu_s: 0.5, mu_d: 0.5, mu_o: {mu_o}"),
        (0.0, 0.0, 0.0),
        (0.0, 0.0, w0),
    );
    let (mut t, mut spin) = (Vec::new(), Vec::new());
    while w.particles.spin[0].z > 0.2 * w0 {
        w.step();
        if w.time > 1e-3 && w.step.is_multiple_of(10) {
            t.push(w.time);
            spin.push(w.particles.spin[0].z);
        }
    }
    let decay = -slope(&t, &spin);
    let expected = 5.0 * mu_o * G / (2.0 * A);
    assert!((decay / expected - 1.0).abs() < 1e-2, "spin decays at {decay}, expected {expected}");
}
