//! Pins the normal contact law and its time integration against the analytic solution of the
//! damped linear oscillator (Luding 2008): restitution and contact duration of head-on
//! collisions (issue: engine core, test 1), and energy conservation of elastic collisions
//! with its convergence in dt (test 2).

mod common;

use common::{bead_mass, world};
use grainbond_contact::damping_for_restitution;
use std::f64::consts::PI;

const A: f64 = 2e-3;
const K_PAIR: f64 = 5.1e7 * 4.0 * A * A / (2.0 * A);

/// Two beads meeting head-on at relative speed `2 v`; returns (restitution, contact time).
fn head_on(e: f64, law: &str, dt: f64) -> (f64, f64) {
    let v = 0.05;
    let text = format!(
        r#"Scene(
        name: "head-on",
        materials: {{ "glass": (density: 2600.0, contact: (normal_damping: Restitution({e}), normal_law: {law}, mu_s: 0.0, mu_d: 0.0)) }},
        particles: [Explicit([
            (position: (0.0, 0.0, 0.0), radius: {A}, material: "glass", velocity: (0.0, 0.0, {v})),
            (position: (0.0, 0.0, 0.00401), radius: {A}, material: "glass", velocity: (0.0, 0.0, -{v})),
        ])],
        gravity: (0.0, 0.0, 0.0),
        time_step: Fixed({dt}),
        stages: [Run((duration: 1.0))],
    )"#
    );
    let mut w = world(&text);
    let overlap = |w: &grainbond::World| 2.0 * A - (w.particles.position[1] - w.particles.position[0]).norm();
    let (mut start, mut end) = (None, None);
    let mut previous = overlap(&w);
    while end.is_none() {
        w.step();
        let now = overlap(&w);
        // Crossing times by linear interpolation between steps.
        let crossing = w.time - w.dt * now / (now - previous);
        if previous <= 0.0 && now > 0.0 {
            start = Some(crossing);
        } else if previous > 0.0 && now <= 0.0 {
            end = Some(crossing);
        }
        previous = now;
        assert!(w.time < 0.1, "the beads never separated");
    }
    let relative = w.particles.velocity[1].z - w.particles.velocity[0].z;
    (relative / (2.0 * v), end.unwrap() - start.unwrap())
}

fn oscillator(e: f64) -> (f64, f64, f64) {
    let m = 0.5 * bead_mass(A);
    let gamma = damping_for_restitution(e, K_PAIR, m);
    let eta = gamma / (2.0 * m);
    let omega0 = (K_PAIR / m).sqrt();
    (eta, omega0, (omega0 * omega0 - eta * eta).sqrt())
}

#[test]
fn linear_law_gives_requested_restitution_and_duration() {
    for e in [0.1, 0.5, 0.9] {
        let (_, _, omega) = oscillator(e);
        let t_c = PI / omega;
        let (measured_e, duration) = head_on(e, "Linear", t_c / 50.0);
        assert!((measured_e / e - 1.0).abs() < 5e-3, "e = {e}: measured {measured_e}");
        assert!((duration / t_c - 1.0).abs() < 1e-2, "e = {e}: duration {duration} vs {t_c}");
    }
}

/// The repulsive-only law ends the contact when the force reaches zero, before the overlap
/// does. Solving the oscillator `delta = v0/omega exp(-eta t) sin(omega t)` for
/// `k delta + gamma delta' = 0` gives `tan(omega t*) = -2 eta omega / (omega0^2 - 2 eta^2)`;
/// the beads leave with `delta'(t*)`. The force has a kink at `t*`, which makes the error
/// first order in dt, so this check runs at `t_c/400`.
#[test]
fn repulsive_only_law_matches_the_force_free_release() {
    for e in [0.1, 0.5, 0.9] {
        let (eta, omega0, omega) = oscillator(e);
        let phase = PI - (2.0 * eta * omega).atan2(omega0 * omega0 - 2.0 * eta * eta);
        let t_star = phase / omega;
        let release = (-eta * t_star).exp() * ((omega * t_star).cos() - eta / omega * (omega * t_star).sin());
        let expected_e = -release;
        let t_c = PI / omega;
        let (measured_e, _) = head_on(e, "RepulsiveOnly", t_c / 400.0);
        assert!((measured_e / expected_e - 1.0).abs() < 5e-3, "e = {e}: measured {measured_e}, analytic {expected_e}");
        assert!(measured_e >= e * 0.999, "cutting the attraction can only raise the rebound");
    }
}

/// A bead bouncing between two walls without damping: relative energy error after 1000
/// collisions at `dt = t_c/50`, and at half that step.
fn bounce_energy_error(fraction: f64) -> f64 {
    let m = bead_mass(A);
    let k_wall = 5.1e7 * 4.0 * A;
    let t_c = PI * (m / k_wall).sqrt();
    let dt = t_c * fraction;
    let v = 0.1;
    let gap = 2e-5;
    let text = format!(
        r#"Scene(
        name: "bounce",
        materials: {{ "glass": (density: 2600.0, contact: (mu_s: 0.0, mu_d: 0.0)) }},
        particles: [Explicit([(position: (0.0, 0.0, 0.0), radius: {A}, material: "glass", velocity: (0.0, 0.0, {v}))])],
        walls: {{
            "bottom": (shape: Plane((point: (0.0, 0.0, -{lo}), normal: (0.0, 0.0, 1.0))), material: "glass"),
            "top": (shape: Plane((point: (0.0, 0.0, {lo}), normal: (0.0, 0.0, -1.0))), material: "glass"),
        }},
        gravity: (0.0, 0.0, 0.0),
        time_step: Fixed({dt}),
        stages: [Run((duration: 1.0))],
    )"#,
        lo = A + gap
    );
    let mut w = world(&text);
    let e0 = w.particles.kinetic_energy();
    let mut collisions = 0;
    let mut moving_up = true;
    while collisions < 1000 {
        w.step();
        let up = w.particles.velocity[0].z > 0.0;
        if up != moving_up {
            collisions += 1;
            moving_up = up;
        }
    }
    // Step on until out of contact, where all energy is kinetic.
    while w.contact_count() > 0 {
        w.step();
    }
    (w.particles.kinetic_energy() / e0 - 1.0).abs()
}

#[test]
fn elastic_bounces_conserve_energy_and_converge() {
    let coarse = bounce_energy_error(1.0 / 50.0);
    let fine = bounce_energy_error(1.0 / 100.0);
    assert!(coarse < 1e-3, "energy error {coarse} after 1000 collisions");
    assert!(fine <= 0.5 * coarse, "halving dt took the error from {coarse} to {fine}");
}
