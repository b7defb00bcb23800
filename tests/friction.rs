//! Pins the tangential, rolling and torsion laws against rigid-body mechanics of a sphere on
//! a plane (issue: engine core, tests 3-5):
//! - thrown sliding without spin, it rolls from `t = 2 v0/(7 mu g)` at `v = 5/7 v0`;
//! - rolling with rolling resistance `mu_r`, it decelerates at `5/7 mu_r g`;
//! - spinning about the normal with torsion resistance `mu_o`, its spin decays at
//!   `5 mu_o g/(2 a)`.

use grainbond_suite::contact_cases::{A, G, rolling_deceleration, sliding_to_rolling, torsion_decay};

/// The time step of every case, as a fraction of the critical step.
const FRACTION: f64 = 0.05;

#[test]
fn sliding_sphere_starts_rolling_at_five_sevenths() {
    let (v0, mu) = (0.1, 0.3);
    let (t_roll, v) = sliding_to_rolling(v0, mu, FRACTION).unwrap_or_else(|e| panic!("{e}"));
    let expected_t = 2.0 * v0 / (7.0 * mu * G);
    assert!((t_roll / expected_t - 1.0).abs() < 1e-2, "rolls at {t_roll} s, expected {expected_t} s");
    assert!((v / (5.0 / 7.0 * v0) - 1.0).abs() < 1e-2, "rolls at {v} m/s, expected {}", 5.0 / 7.0 * v0);
}

#[test]
fn rolling_resistance_decelerates_at_five_sevenths_mu_r_g() {
    let (v0, mu_r) = (0.1, 0.05);
    let deceleration = rolling_deceleration(v0, mu_r, FRACTION).unwrap_or_else(|e| panic!("{e}"));
    let expected = 5.0 / 7.0 * mu_r * G;
    assert!((deceleration / expected - 1.0).abs() < 1e-2, "decelerates at {deceleration}, expected {expected}");
}

#[test]
fn torsion_resistance_decays_spin_at_five_mu_o_g_over_two_a() {
    let (w0, mu_o) = (50.0, 0.05);
    let decay = torsion_decay(w0, mu_o, FRACTION).unwrap_or_else(|e| panic!("{e}"));
    let expected = 5.0 * mu_o * G / (2.0 * A);
    assert!((decay / expected - 1.0).abs() < 1e-2, "spin decays at {decay}, expected {expected}");
}
