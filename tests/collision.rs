//! Pins the normal contact law and its time integration against the analytic solution of the
//! damped linear oscillator (Luding 2008): restitution and contact duration of head-on
//! collisions (issue: engine core, test 1), and energy conservation of elastic collisions
//! with its convergence in dt (test 2).

mod common;

use common::world;
use grainbond_suite::contact_cases::{self, A, bead_mass, oscillator};
use std::f64::consts::PI;

/// Two beads meeting head-on: (restitution, contact time), see `contact_cases::head_on`.
fn head_on(e: f64, law: &str, dt: f64) -> (f64, f64) {
    contact_cases::head_on(e, law, dt).unwrap_or_else(|err| panic!("{err}"))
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
        let (_, _, omega) = oscillator(e);
        let expected_e = contact_cases::repulsive_only_restitution(e);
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
    let e0 = w.kinetic_energy();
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
    (w.kinetic_energy() / e0 - 1.0).abs()
}

#[test]
fn elastic_bounces_conserve_energy_and_converge() {
    let coarse = bounce_energy_error(1.0 / 50.0);
    let fine = bounce_energy_error(1.0 / 100.0);
    assert!(coarse < 1e-3, "energy error {coarse} after 1000 collisions");
    assert!(fine <= 0.5 * coarse, "halving dt took the error from {coarse} to {fine}");
}
