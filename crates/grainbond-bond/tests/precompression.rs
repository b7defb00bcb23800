//! Pins the paraboloid's compression hardening (docs/model.md section 4, "compression raises the
//! shear and moment capacity"): a bond first compressed to `f_n = -p C_n` and then sheared at
//! constant distance breaks at `|f_s| = C_s sqrt(1 - f_n/C_n) = C_s sqrt(1 + p)` within 0.5 %,
//! its normal force unchanged by the shear.

mod common;

use common::Rig;
use grainbond_bond::{BondMaterial, BondOutcome, FailureMode};
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::{Real, Vector};

const A: Real = 2e-3;
const C: Real = 0.42;
const DT: Real = 1e-7;

/// Compresses to `f_n = -p C_n`, then shears; returns `(f_n, |f_s|)` at the break.
fn shear_after_compression(p: Real) -> (Real, Real) {
    let mut rig = Rig::new(&BondMaterial::default(), StiffnessReading::Scaled, A, A, 1e-6);
    let k_n = rig.params.k_n;
    let k_s = rig.params.k_s;
    let r0 = rig.x_i.z;
    let radius = r0 - p * C / k_n;
    for k in 1..=500 {
        let z = r0 + (radius - r0) * k as Real / 500.0;
        let outcome = rig.step(z * Vector::z(), Vector::zeros(), Vector::zeros(), DT);
        assert!(outcome.forces().is_some(), "compression alone never breaks");
    }
    let c_s = 0.5 * C;
    let capacity = c_s * (1.0 + p).sqrt();
    let arc_step = capacity / k_s / 2000.5;
    for k in 1..=4001 {
        let angle = arc_step * k as Real / radius;
        match rig.step(radius * Vector::new(angle.sin(), 0.0, angle.cos()), Vector::zeros(), Vector::zeros(), DT) {
            BondOutcome::Intact(forces) => {
                assert!((forces.elastic.normal + p * C).abs() <= 1e-6 * C, "f_n = {}", forces.elastic.normal);
            }
            BondOutcome::Broken(breakage) => {
                assert_eq!(breakage.mode, FailureMode::Shear);
                return (breakage.loads.normal, breakage.loads.shear);
            }
        }
    }
    panic!("p = {p}: never broke");
}

#[test]
fn pre_compression_raises_the_shear_capacity_as_the_paraboloid_predicts() {
    let mut previous = 0.0;
    for p in [0.0, 0.25, 0.5, 1.0, 2.0, 4.0] {
        let (f_n, f_s) = shear_after_compression(p);
        let expected = 0.5 * C * (1.0 + p).sqrt();
        let error = (f_s - expected) / expected;
        eprintln!(
            "f_n = {f_n:.4} N: |f_s| at break {f_s:.6} N, paraboloid {expected:.6} N (error {:.4} %)",
            100.0 * error
        );
        assert!((f_n + p * C).abs() < 1e-6 * C);
        assert!(error.abs() < 5e-3, "p = {p}: {f_s} against {expected}");
        assert!(f_s > previous, "more compression, more shear capacity");
        previous = f_s;
    }
}
