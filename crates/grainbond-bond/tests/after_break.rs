//! Pins what happens after a bond breaks (docs/model.md section 4): the breaking step reports no
//! bond force, the break is logged at the contact point, and from then on the pair is an
//! ordinary frictional contact with fresh springs (`grainbond_contact::frictional_contact`).
//! Pulled apart, then pushed back together with some sliding and pulled apart again, it only
//! ever repels (force on i along +n while it overlaps, within the Coulomb limit), exerts
//! nothing once apart, and never pulls (the dashpot's pull at the end of a contact is clamped)
//! where the intact bond would have.

mod common;

use common::Rig;
use grainbond_bond::{BondMaterial, BondOutcome, BrokenBond, FailureMode};
use grainbond_contact::{
    ContactHistory, ContactMaterial, NormalDamping, PairParameters, StiffnessReading, frictional_contact,
};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{PairGeometry, PairKinematics, ParticleId};
use std::f64::consts::PI;

const A: Real = 2e-3;
const DENSITY: Real = 2600.0;
const CREATION_OVERLAP: Real = 1e-6;
const DT: Real = 1e-7;
/// Normal displacement per step (m).
const DU: Real = 1e-9;

/// The driver's rule for an unbonded pair: a frictional contact while it overlaps, nothing
/// (and a forgotten history) once apart. Returns the force on `i` and the contact's normal
/// and tangential force magnitudes.
fn unbonded(
    geometry: &PairGeometry,
    kinematics: &PairKinematics,
    params: &PairParameters,
    history: &mut ContactHistory,
) -> (Vector, Real, Real) {
    if geometry.overlap > 0.0 {
        let forces = frictional_contact(geometry, kinematics, params, history, DT);
        (forces.force_i, forces.normal, forces.tangential.norm())
    } else {
        *history = ContactHistory::default();
        (Vector::zeros(), 0.0, 0.0)
    }
}

#[test]
fn a_broken_bond_becomes_a_repulsive_frictional_contact() {
    let material = BondMaterial::default();
    let mut rig = Rig::new(&material, StiffnessReading::Scaled, A, A, CREATION_OVERLAP);
    let mass = DENSITY * 4.0 / 3.0 * PI * A.powi(3);
    let contact =
        ContactMaterial { normal_damping: NormalDamping::Restitution(0.5), gamma_t: 0.1, ..ContactMaterial::default() };
    let params = contact.pair_parameters(A, Some(A), 0.5 * mass);

    // Pull until it breaks.
    let mut z = rig.x_i.z;
    let mut step = 0_u64;
    let record = loop {
        step += 1;
        z += DU;
        let x_i = z * Vector::z();
        let outcome = rig.step(x_i, Vector::zeros(), Vector::zeros(), DT);
        if let BondOutcome::Broken(breakage) = outcome {
            let (geometry, _) = rig.moved(x_i, Vector::zeros(), Vector::zeros(), DT);
            break BrokenBond::new(step, step as Real * DT, (ParticleId(0), ParticleId(1)), &x_i, &geometry, &breakage);
        }
        assert!(step < 10_000, "the bond must break");
    };
    assert_eq!(record.mode, FailureMode::Tension);
    assert!(record.loads.normal >= 0.42 && record.g >= 0.0);
    // The contact point x_i - a'_i n lies midway between the equal spheres.
    assert!((record.position[2] - 0.5 * z).abs() < 1e-15 && record.position[0] == 0.0);

    // Fresh springs from the breaking step on; the pair first opens to a 1 um gap, then is
    // pushed back to 2 um of overlap while sliding in x, then pulled apart to 1 um of gap.
    let mut history = ContactHistory::default();
    let gap = |z: Real| z - 2.0 * A;
    let mut x = 0.0;
    let mut phases = [(1e-6, 0.0), (-2e-6, 0.5 * DU), (1e-6, 0.5 * DU)].into_iter();
    let (mut target, mut slide) = phases.next().unwrap();
    let (mut pushes, mut clamped, mut apart) = (0, 0, 0);
    loop {
        let direction = (target - gap(z)).signum();
        z += direction * DU;
        x += slide;
        let x_i = Vector::new(x, 0.0, z);
        let (geometry, kinematics) = rig.moved(x_i, Vector::zeros(), Vector::zeros(), DT);
        let (force, normal, tangential) = unbonded(&geometry, &kinematics, &params, &mut history);
        let along_n = force.dot(&geometry.normal);
        assert!(along_n >= 0.0, "no cohesion: the force on i along n is {along_n} at gap {}", gap(z));
        if geometry.overlap > 0.0 {
            assert!(tangential <= params.mu_s * normal * (1.0 + 1e-12), "Coulomb: {tangential} > mu {normal}");
            if normal > 0.0 {
                pushes += 1;
            } else {
                // The dashpot would pull at the end of the contact; the law clamps it.
                clamped += 1;
            }
        } else {
            assert_eq!(force, Vector::zeros());
            apart += 1;
        }
        if (gap(z) - target).abs() < 0.5 * DU {
            match phases.next() {
                Some(next) => (target, slide) = next,
                None => break,
            }
        }
    }
    eprintln!("after the break: {pushes} repulsive contact steps, {clamped} clamped at zero, {apart} apart");
    assert!(pushes > 1000 && clamped > 0 && apart > 1000);
}
