//! Pins energy conservation of the undamped bond: two bonded 4 mm glass beads oscillating
//! along their line of centres, through tension and compression with a 1 um stretch amplitude
//! (0.204 N, about half the breaking force), integrated with velocity Verlet (500 steps a
//! period). Kinetic plus bond spring energy stays within 1e-4 of its initial value over 100
//! periods.

use grainbond_bond::{BondMaterial, BondOutcome, BondState, bond_energy, bond_interaction};
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::sphere_sphere;
use std::f64::consts::PI;

const A: Real = 2e-3;
const DENSITY: Real = 2600.0;
const CREATION_OVERLAP: Real = 1e-6;
/// Amplitude of the stretch (m): 0.204 N at the paper's stiffness, below C_n = 0.42 N.
const AMPLITUDE: Real = 1e-6;
const PERIODS: usize = 100;
const STEPS_PER_PERIOD: usize = 500;

/// Position, velocity and spin of one sphere.
struct Body {
    x: Vector,
    v: Vector,
    w: Vector,
}

#[test]
fn undamped_bond_conserves_energy_over_100_periods() {
    let material = BondMaterial::default();
    let params = material.pair_parameters(StiffnessReading::Scaled, A, A);
    let mass = DENSITY * 4.0 / 3.0 * PI * A.powi(3);
    let inertia = 0.4 * mass * A * A;
    let reduced_mass = 0.5 * mass;
    let omega = (params.k_n / reduced_mass).sqrt();
    let dt = 2.0 * PI / omega / STEPS_PER_PERIOD as Real;
    // Start unstretched, the spheres flying apart at the relative speed of the amplitude.
    let speed = 0.5 * AMPLITUDE * omega;
    let mut i =
        Body { x: Vector::new(0.0, 0.0, 2.0 * A - CREATION_OVERLAP), v: speed * Vector::z(), w: Vector::zeros() };
    let mut j = Body { x: Vector::zeros(), v: -speed * Vector::z(), w: Vector::zeros() };
    let mut state = BondState::new(CREATION_OVERLAP, material.thresholds.thresholds());

    // Forces and torques at the present positions and velocities, plus the bond energy.
    let evaluate = |i: &Body, j: &Body, state: &mut BondState| {
        let geometry = sphere_sphere(i.x, A, j.x, A).unwrap();
        let kinematics = geometry.kinematics(i.v, i.w, j.v, j.w);
        let BondOutcome::Intact(forces) = bond_interaction(&geometry, &kinematics, &params, state, dt) else {
            panic!("the bond must hold at half its strength");
        };
        (forces, bond_energy(&geometry, &params, state))
    };
    let kinetic = |i: &Body, j: &Body| {
        0.5 * mass * (i.v.norm_squared() + j.v.norm_squared())
            + 0.5 * inertia * (i.w.norm_squared() + j.w.norm_squared())
    };

    let (mut forces, mut spring) = evaluate(&i, &j, &mut state);
    let initial = kinetic(&i, &j) + spring;
    let (mut worst, mut largest_tension, mut largest_compression): (Real, Real, Real) = (0.0, 0.0, 0.0);
    for _ in 0..PERIODS * STEPS_PER_PERIOD {
        for (body, force, torque) in
            [(&mut i, forces.force_i, forces.torque_i), (&mut j, -forces.force_i, forces.torque_j)]
        {
            body.v += 0.5 * dt * force / mass;
            body.w += 0.5 * dt * torque / inertia;
            body.x += dt * body.v;
        }
        (forces, spring) = evaluate(&i, &j, &mut state);
        for (body, force, torque) in
            [(&mut i, forces.force_i, forces.torque_i), (&mut j, -forces.force_i, forces.torque_j)]
        {
            body.v += 0.5 * dt * force / mass;
            body.w += 0.5 * dt * torque / inertia;
        }
        let energy = kinetic(&i, &j) + spring;
        worst = worst.max(((energy - initial) / initial).abs());
        largest_tension = largest_tension.max(forces.normal);
        largest_compression = largest_compression.min(forces.normal);
    }
    let drift = (kinetic(&i, &j) + spring - initial) / initial;
    eprintln!("energy over {PERIODS} periods: largest deviation {worst:.3e}, final drift {drift:.3e}");
    // The pair went through both tension and compression, at about k_n A.
    let peak = params.k_n * AMPLITUDE;
    assert!(largest_tension > 0.99 * peak && largest_compression < -0.99 * peak);
    assert!(worst < 1e-4, "energy deviated by {worst}");
}
