//! Pins the torsion pitfall of docs/model.md section 4: the torsion spring lives along the normal
//! and accumulates. A twist held at a fixed angle keeps a constant torsion moment over 10,000
//! steps (a spring projected onto the tangent plane would lose it at once), and a twisted pair
//! turned rigidly through 90 degrees carries the same moment along its new normal.

mod common;

use common::Rig;
use grainbond_bond::{BondMaterial, BondOutcome};
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::{Real, Vector};
use std::f64::consts::FRAC_PI_2;

const A: Real = 2e-3;
const C: Real = 0.42;
const D_MEAN: Real = 4e-3;
const DT: Real = 5.6e-6;
const HOLD_STEPS: usize = 10_000;

/// A bonded pair twisted to half its torsion strength: the rig and the moment reached.
fn twisted() -> (Rig, Vector) {
    let mut rig = Rig::new(&BondMaterial::default(), StiffnessReading::Scaled, A, A, 1e-6);
    let c_o = 2.0 * D_MEAN * C;
    let a_ij = 0.5 * A;
    // |M_o| = a_ij^2 k_o theta: reach theta = C_o / (2 a_ij^2 k_o) in 1,000 steps.
    let angle = 0.5 * c_o / (a_ij * a_ij * rig.params.k_o);
    let spin = angle / (1000.0 * DT);
    let mut moment = Vector::zeros();
    for _ in 0..1000 {
        let x_i = rig.x_i;
        let outcome = rig.step(x_i, 0.5 * spin * Vector::z(), -0.5 * spin * Vector::z(), DT);
        moment = outcome.forces().expect("half the strength holds").torsion;
    }
    assert!((moment.norm() - 0.5 * c_o).abs() < 1e-9 * c_o, "twisted to {moment:?}");
    (rig, moment)
}

#[test]
fn a_held_twist_keeps_its_moment() {
    let (mut rig, twisted_moment) = twisted();
    let x_i = rig.x_i;
    let mut worst: Real = 0.0;
    for _ in 0..HOLD_STEPS {
        let BondOutcome::Intact(forces) = rig.step(x_i, Vector::zeros(), Vector::zeros(), DT) else {
            panic!("a held twist below the strength never breaks");
        };
        worst = worst.max((forces.torsion - twisted_moment).norm());
        assert_eq!(forces.torque_i, forces.torsion);
        assert_eq!(forces.torque_j, -forces.torsion);
    }
    eprintln!(
        "held twist: |M_o| = {:.6e} N m, largest change over {HOLD_STEPS} steps {worst:.3e} N m",
        twisted_moment.norm()
    );
    assert!(worst <= 1e-15 * twisted_moment.norm(), "the moment drifted by {worst}");
}

#[test]
fn a_twisted_pair_turned_rigidly_keeps_its_moment_along_the_normal() {
    let (mut rig, twisted_moment) = twisted();
    let distance = rig.x_i.norm();
    let rate = FRAC_PI_2 / (HOLD_STEPS as Real * DT);
    let omega = rate * Vector::x();
    for step in 1..=HOLD_STEPS {
        // Both spheres turn with the pair about x: no relative spin, only a rotating normal.
        let angle = rate * DT * step as Real;
        let x_i = distance * Vector::new(0.0, -angle.sin(), angle.cos());
        let BondOutcome::Intact(forces) = rig.step(x_i, omega, omega, DT) else {
            panic!("a rigid turn never breaks the bond");
        };
        let n = x_i / distance;
        let moment = forces.torsion;
        assert!((moment.norm() - twisted_moment.norm()).abs() <= 1e-12 * twisted_moment.norm());
        assert!(moment.cross(&n).norm() <= 1e-9 * moment.norm(), "M_o must stay along n");
        assert!(moment.dot(&n) * twisted_moment.z > 0.0, "M_o keeps its sense about n");
    }
    assert!(rig.x_i.y < -0.999 * distance, "the pair turned through 90 degrees");
}
