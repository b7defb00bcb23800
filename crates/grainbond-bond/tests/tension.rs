//! Pins a single bond pulled slowly apart in pure tension (docs/model.md section 4): the normal
//! force rises with slope `k_n^b` (scaled and absolute readings, equal and unequal spheres),
//! points back along `-n` on `i`, the bond breaks at the first step with `f_n >= C_n` (within
//! 0.5 %), and afterwards the pair is a frictional contact that exerts nothing once separated.
//! Also snapshots the force-displacement curve of the paper's pair (test 8).

mod common;

use common::Rig;
use grainbond_bond::{BondMaterial, BondOutcome, FailureMode};
use grainbond_contact::{ContactHistory, ContactMaterial, StiffnessReading, frictional_contact};
use grainbond_geom::math::{Real, Vector};
use std::f64::consts::PI;
use std::fmt::Write;

const K_N: Real = 5.1e7;
const C: Real = 0.42;
const DENSITY: Real = 2600.0;
/// Overlap at bond creation (m).
const CREATION_OVERLAP: Real = 1e-6;
const DT: Real = 1e-7;
/// Steps to reach the expected break stretch: half a step off an integer, so that no step
/// lands exactly on `C_n`.
const STEPS_TO_BREAK: Real = 2000.5;

/// A pull until the bond breaks, then on as a contact until well apart.
struct Pull {
    /// `(stretch (m), f_n (N))` of every intact step.
    curve: Vec<(Real, Real)>,
    /// `f_n` at the breaking step.
    break_force: Real,
    /// Overlap at the breaking step (m).
    break_overlap: Real,
}

fn mass(a: Real) -> Real {
    DENSITY * 4.0 / 3.0 * PI * a.powi(3)
}

fn pull(reading: StiffnessReading, a_i: Real, a_j: Real, expected_k: Real) -> Pull {
    let material = BondMaterial::default();
    let mut rig = Rig::new(&material, reading, a_i, a_j, CREATION_OVERLAP);
    assert!((rig.params.k_n - expected_k).abs() <= 1e-12 * expected_k, "k_n^b = {}", rig.params.k_n);
    let du = C / expected_k / STEPS_TO_BREAK;
    let start = rig.x_i;
    let mut curve = Vec::new();
    let mut broke = None;
    for step in 1..=2 * STEPS_TO_BREAK as usize {
        let stretch = du * step as Real;
        match rig.step(start + Vector::z() * stretch, Vector::zeros(), Vector::zeros(), DT) {
            BondOutcome::Intact(forces) => {
                // Tension pulls i back towards j: force on i along -n.
                assert!(forces.force_i.z < 0.0 && forces.force_i.x == 0.0 && forces.force_i.y == 0.0);
                assert_eq!(forces.force_i.z, -forces.normal);
                assert!(forces.torque_i.norm() == 0.0 && forces.torque_j.norm() == 0.0);
                curve.push((stretch, forces.normal));
            }
            BondOutcome::Broken(breakage) => {
                assert_eq!(breakage.mode, FailureMode::Tension);
                broke = Some((step, breakage.loads.normal));
                break;
            }
        }
    }
    let (break_step, break_force) = broke.expect("the bond breaks");
    let break_overlap = a_i + a_j - rig.x_i.z;

    // From now on the pair is a frictional contact with fresh springs: keep pulling to 2 um
    // of gap. It may only push while it still overlaps, and exerts nothing once apart.
    let contact = ContactMaterial { stiffness: reading, ..ContactMaterial::default() };
    let params = contact.pair_parameters(a_i, Some(a_j), mass(a_i) * mass(a_j) / (mass(a_i) + mass(a_j)));
    let mut history = ContactHistory::default();
    let mut separated_steps = 0;
    let far = CREATION_OVERLAP + 2e-6;
    let steps_apart = (far / du).ceil() as usize;
    for step in break_step + 1..=steps_apart {
        let (geometry, kinematics) =
            rig.moved(start + Vector::z() * (du * step as Real), Vector::zeros(), Vector::zeros(), DT);
        if geometry.overlap > 0.0 {
            let forces = frictional_contact(&geometry, &kinematics, &params, &mut history, DT);
            assert!(forces.force_i.dot(&geometry.normal) >= 0.0, "a broken bond never pulls");
        } else {
            history = ContactHistory::default();
            separated_steps += 1;
        }
    }
    assert!(separated_steps > 0, "the pull ends with the pair apart");
    Pull { curve, break_force, break_overlap }
}

/// Least-squares slope of `f_n` against the stretch through the origin.
fn slope(curve: &[(Real, Real)]) -> Real {
    let (sxy, sxx) = curve.iter().fold((0.0, 0.0), |(sxy, sxx), (x, y)| (sxy + x * y, sxx + x * x));
    sxy / sxx
}

fn check(name: &str, reading: StiffnessReading, a_i: Real, a_j: Real, expected_k: Real) -> Pull {
    let result = pull(reading, a_i, a_j, expected_k);
    let k = slope(&result.curve);
    let slope_error = (k - expected_k) / expected_k;
    let break_error = (result.break_force - C) / C;
    eprintln!(
        "{name}: k_n^b = {k:.6e} N/m (error {slope_error:.2e}), f_n at break = {:.6} N (error vs C_n {:.4} %)",
        result.break_force,
        100.0 * break_error
    );
    assert!(slope_error.abs() < 1e-6, "{name}: slope {k} against {expected_k}");
    // The last intact step was below C_n, the breaking step at or just above it.
    let last = result.curve.last().unwrap().1;
    assert!(last < C && result.break_force >= C, "{name}: {last} then {}", result.break_force);
    assert!(break_error < 5e-3, "{name}: broke at {} N", result.break_force);
    result
}

#[test]
fn scaled_equal_spheres_follow_the_paper_stiffness_and_break_at_c_n() {
    // k_n^b = 4 k_n a a/(2a) = 5.1e7 * 4e-3 = 2.04e5 N/m: 2.06 um of stretch at 0.42 N.
    let result = check("scaled 2.0/2.0 mm", StiffnessReading::Scaled, 2e-3, 2e-3, K_N * 4e-3);
    // The bond held past the touching point: the pair is apart when it breaks.
    assert!(result.break_overlap < 0.0);
}

#[test]
fn absolute_reading_uses_k_n_itself() {
    let result = check("absolute 2.0/2.0 mm", StiffnessReading::Absolute, 2e-3, 2e-3, K_N);
    // 8 nm of stretch: still overlapping when it breaks, so the contact takes over.
    assert!(result.break_overlap > 0.0);
}

#[test]
fn polydisperse_pair_uses_the_reduced_radius() {
    let (a_i, a_j) = (1.6e-3, 2.4e-3);
    check("scaled 1.6/2.4 mm", StiffnessReading::Scaled, a_i, a_j, 4.0 * K_N * a_i * a_j / (a_i + a_j));
    check("absolute 1.6/2.4 mm", StiffnessReading::Absolute, a_i, a_j, K_N);
}

#[test]
fn tension_curve_snapshot() {
    let result = pull(StiffnessReading::Scaled, 2e-3, 2e-3, K_N * 4e-3);
    let mut table = String::from("stretch_m force_N\n");
    let points = result.curve.iter().step_by(80).chain(result.curve.last());
    for (stretch, force) in points {
        writeln!(table, "{stretch:.5e} {force:.5e}").unwrap();
    }
    writeln!(table, "break {:.5e}", result.break_force).unwrap();
    insta::assert_snapshot!("tension_curve", table);
}
