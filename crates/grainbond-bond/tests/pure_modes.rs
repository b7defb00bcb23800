//! Pins the three pure non-normal modes of one bond (MODEL.md section 4), for each of the
//! three criteria: pure shear (sphere i orbits j at constant distance, no spin) breaks at
//! `|f_s| = C_s`, pure bending (the spheres counter-rotate about a tangent axis) at
//! `|M_r| = C_r`, pure torsion (they counter-spin about n) at `|M_o| = C_o`, each within
//! 0.5 %, with the load rising linearly with the paper's stiffness, the other loads zero, and
//! the torques resisting the motion. Also snapshots the three load-displacement curves (test 8).

mod common;

use common::Rig;
use grainbond_bond::{BondLoads, BondMaterial, BondOutcome, Criterion, FailureMode};
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::{Real, Vector};
use std::fmt::Write;

const A: Real = 2e-3;
const C: Real = 0.42;
const D_MEAN: Real = 4e-3;
const CREATION_OVERLAP: Real = 1e-6;
const DT: Real = 1e-7;
/// Steps to reach the expected break, half a step off an integer.
const STEPS_TO_BREAK: Real = 2000.5;

#[derive(Clone, Copy, Debug)]
enum Mode {
    Shear,
    Bending,
    Torsion,
}

/// A load-displacement curve up to the break.
struct Curve {
    /// `(displacement, load)` of each intact step: arc length (m) and `|f_s|` (N) for shear,
    /// relative rotation (rad) and moment (N m) for bending and torsion.
    points: Vec<(Real, Real)>,
    /// The load at the breaking step.
    break_load: Real,
    /// The displacement at which the load should reach its threshold.
    expected_break: Real,
}

/// The mode's elastic load among the four, and the largest of the other three relative to
/// their thresholds.
fn split(mode: Mode, e: &BondLoads) -> (Real, Real) {
    let (c_s, c_m) = (0.5 * C, 2.0 * D_MEAN * C);
    match mode {
        Mode::Shear => (e.shear, (e.normal.abs() / C).max(e.bending / c_m).max(e.torsion / c_m)),
        Mode::Bending => (e.bending, (e.normal.abs() / C).max(e.shear / c_s).max(e.torsion / c_m)),
        Mode::Torsion => (e.torsion, (e.normal.abs() / C).max(e.shear / c_s).max(e.bending / c_m)),
    }
}

fn load(mode: Mode, criterion: Criterion) -> Curve {
    let material = BondMaterial { criterion, ..BondMaterial::default() };
    let mut rig = Rig::new(&material, StiffnessReading::Scaled, A, A, CREATION_OVERLAP);
    let distance = rig.x_i.z;
    let p = rig.params;
    let a_ij = 0.5 * A;
    let corrected_reduced = 0.5 * (A - 0.5 * CREATION_OVERLAP);
    // Threshold over the slope of load against displacement.
    let expected_break = match mode {
        Mode::Shear => 0.5 * C / p.k_s,
        Mode::Bending => 2.0 * D_MEAN * C / (a_ij * p.k_r * corrected_reduced),
        Mode::Torsion => 2.0 * D_MEAN * C / (a_ij * p.k_o * a_ij),
    };
    let step = expected_break / STEPS_TO_BREAK;
    let mut points = Vec::new();
    for k in 1..=2 * STEPS_TO_BREAK as usize {
        let displacement = step * k as Real;
        let spin = step / DT;
        let (x_i, w_i, w_j) = match mode {
            // On a circle of constant radius about j: the arc is the shear displacement.
            Mode::Shear => {
                let angle = displacement / distance;
                (distance * Vector::new(angle.sin(), 0.0, angle.cos()), Vector::zeros(), Vector::zeros())
            }
            Mode::Bending => (rig.x_i, 0.5 * spin * Vector::x(), -0.5 * spin * Vector::x()),
            Mode::Torsion => (rig.x_i, 0.5 * spin * Vector::z(), -0.5 * spin * Vector::z()),
        };
        match rig.step(x_i, w_i, w_j, DT) {
            BondOutcome::Intact(forces) => {
                let (value, others) = split(mode, &forces.elastic);
                assert!(others < 1e-9, "{mode:?}: other loads at {others} of their thresholds");
                // The bond resists: shear against the motion, moments against the relative spin.
                let resisting = match mode {
                    Mode::Shear => forces.shear.dot(&(x_i - distance * Vector::z())),
                    Mode::Bending => forces.bending.dot(&(w_i - w_j)),
                    Mode::Torsion => forces.torsion.dot(&(w_i - w_j)),
                };
                assert!(resisting < 0.0, "{mode:?}: the load must resist the motion");
                // Angular momentum balance: torques plus the moment of the force vanish.
                let balance = forces.torque_i + forces.torque_j + x_i.cross(&forces.force_i);
                assert!(balance.norm() < 1e-12 * C * distance, "{mode:?}: unbalanced by {balance:?}");
                points.push((displacement, value));
            }
            BondOutcome::Broken(breakage) => {
                let expected = match mode {
                    Mode::Shear => FailureMode::Shear,
                    Mode::Bending => FailureMode::Bending,
                    Mode::Torsion => FailureMode::Torsion,
                };
                assert_eq!(breakage.mode, expected);
                let (value, others) = split(mode, &breakage.loads);
                assert!(others < 1e-9, "{mode:?}: other loads at {others} of their thresholds");
                return Curve { points, break_load: value, expected_break };
            }
        }
    }
    panic!("{mode:?}: the bond never broke");
}

fn check(mode: Mode, criterion: Criterion, threshold: Real) -> Curve {
    let curve = load(mode, criterion);
    let error = (curve.break_load - threshold) / threshold;
    eprintln!(
        "{mode:?} ({criterion:?}): broke at {:.6e} against {threshold:.6e} (error {:.4} %)",
        curve.break_load,
        100.0 * error
    );
    assert!((0.0..5e-3).contains(&error), "{mode:?}: broke at {}", curve.break_load);
    assert!(curve.points.last().unwrap().1 < threshold);
    // Linear up to the break: load = threshold * displacement / expected break displacement.
    for &(x, y) in &curve.points {
        let linear = threshold * x / curve.expected_break;
        assert!((y - linear).abs() <= 1e-6 * threshold, "{mode:?}: {y} at {x}, linear {linear}");
    }
    curve
}

#[test]
fn pure_shear_breaks_at_c_s() {
    for criterion in [Criterion::Paraboloid, Criterion::LinearSum, Criterion::Independent] {
        check(Mode::Shear, criterion, 0.5 * C);
    }
}

#[test]
fn pure_bending_breaks_at_c_r() {
    for criterion in [Criterion::Paraboloid, Criterion::LinearSum, Criterion::Independent] {
        check(Mode::Bending, criterion, 2.0 * D_MEAN * C);
    }
}

#[test]
fn pure_torsion_breaks_at_c_o() {
    for criterion in [Criterion::Paraboloid, Criterion::LinearSum, Criterion::Independent] {
        check(Mode::Torsion, criterion, 2.0 * D_MEAN * C);
    }
}

#[test]
fn pure_mode_curve_snapshots() {
    for (mode, header) in
        [(Mode::Shear, "arc_m shear_N"), (Mode::Bending, "angle_rad moment_Nm"), (Mode::Torsion, "angle_rad moment_Nm")]
    {
        let curve = load(mode, Criterion::Paraboloid);
        let mut table = format!("{header}\n");
        for (x, y) in curve.points.iter().step_by(80).chain(curve.points.last()) {
            writeln!(table, "{x:.5e} {y:.5e}").unwrap();
        }
        writeln!(table, "break {:.5e}", curve.break_load).unwrap();
        insta::assert_snapshot!(format!("{mode:?}_curve").to_lowercase(), table);
    }
}
