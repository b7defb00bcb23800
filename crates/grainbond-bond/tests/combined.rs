//! Pins the yield surfaces under combined loading: the elastic loads are driven along straight
//! rays in the (f_n, f_s) and (f_n, M_r) planes, nine directions each from pure tension to
//! strong compression, and the bond must break where the ray meets the chosen criterion's
//! surface, computed analytically, within 1 %: the paraboloid `x + y^2 = 1` and the linear sum
//! `x + y = 1`, with `x = f_n/C_n` and `y = |f_s|/C_s` or `|M_r|/C_r`.

mod common;

use common::Rig;
use grainbond_bond::{BondMaterial, BondOutcome, Criterion};
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::{Real, Vector};

const A: Real = 2e-3;
const C: Real = 0.42;
const D_MEAN: Real = 4e-3;
const CREATION_OVERLAP: Real = 1e-6;
const DT: Real = 1e-7;
/// Loading directions `phi` (degrees) from the tension axis: `(x, y) = s (cos phi, sin phi)`.
const DIRECTIONS: [Real; 9] = [0.0, 20.0, 40.0, 60.0, 80.0, 90.0, 100.0, 115.0, 130.0];

#[derive(Clone, Copy, Debug)]
enum Plane {
    /// Normal force and shear force.
    Shear,
    /// Normal force and bending moment.
    Bending,
}

/// The ray parameter `s` at which `s (cos phi, sin phi)` meets the criterion's surface.
fn analytic_break(criterion: Criterion, phi: Real) -> Real {
    let (c, s) = (phi.cos(), phi.sin());
    match criterion {
        // s c + s^2 s_phi^2 = 1, the positive root (pure tension: s = 1/c).
        Criterion::Paraboloid if s.abs() < 1e-12 => 1.0 / c,
        Criterion::Paraboloid => (-c + (c * c + 4.0 * s * s).sqrt()) / (2.0 * s * s),
        Criterion::LinearSum => 1.0 / (c + s),
        Criterion::Independent => unreachable!("not part of this test"),
    }
}

/// Loads the bond along `phi` and returns the break point `(x, y)` it reached.
fn break_point(criterion: Criterion, plane: Plane, phi: Real) -> (Real, Real) {
    let material = BondMaterial { criterion, ..BondMaterial::default() };
    let mut rig = Rig::new(&material, StiffnessReading::Scaled, A, A, CREATION_OVERLAP);
    let p = rig.params;
    let r0 = rig.x_i.z;
    let (c_s, c_r) = (0.5 * C, 2.0 * D_MEAN * C);
    let expected = analytic_break(criterion, phi);
    let ds = expected / 2000.5;
    let (mut radius, mut angle) = (r0, 0.0);
    for k in 1..=4001 {
        let s = ds * k as Real;
        // f_n = k_n (r - r0); the other load grows by sin(phi) ds of its threshold per step.
        let new_radius = r0 + s * phi.cos() * C / p.k_n;
        let outcome = match plane {
            Plane::Shear => {
                // Turn i about j so that the tangential part of its displacement, r_old
                // sin(d angle), adds exactly the wanted shear spring increment.
                let increment = ds * phi.sin() * c_s / p.k_s;
                angle += (increment / radius).asin();
                radius = new_radius;
                rig.step(radius * Vector::new(angle.sin(), 0.0, angle.cos()), Vector::zeros(), Vector::zeros(), DT)
            }
            Plane::Bending => {
                // Counter-rotate about x: xi_r grows by a'_ij (w_i - w_j) dt.
                let increment = ds * phi.sin() * c_r / (0.5 * A * p.k_r);
                let overlap = 2.0 * A - new_radius;
                let corrected_reduced = 0.5 * (A - 0.5 * overlap);
                let spin = increment / (corrected_reduced * DT);
                rig.step(new_radius * Vector::z(), 0.5 * spin * Vector::x(), -0.5 * spin * Vector::x(), DT)
            }
        };
        if let BondOutcome::Broken(breakage) = outcome {
            let y = match plane {
                Plane::Shear => breakage.loads.shear / c_s,
                Plane::Bending => breakage.loads.bending / c_r,
            };
            return (breakage.loads.normal / C, y);
        }
    }
    panic!("{criterion:?} {plane:?} phi = {phi}: never broke");
}

#[test]
fn break_points_lie_on_the_criterion_surface() {
    for criterion in [Criterion::Paraboloid, Criterion::LinearSum] {
        for plane in [Plane::Shear, Plane::Bending] {
            let mut worst: Real = 0.0;
            for degrees in DIRECTIONS {
                let phi = degrees.to_radians();
                let s = analytic_break(criterion, phi);
                let expected = (s * phi.cos(), s * phi.sin());
                let (x, y) = break_point(criterion, plane, phi);
                let error = (x - expected.0).hypot(y - expected.1) / expected.0.hypot(expected.1);
                worst = worst.max(error);
                assert!(
                    error < 1e-2,
                    "{criterion:?} {plane:?} at {degrees} deg: broke at ({x}, {y}), expected {expected:?}"
                );
            }
            eprintln!(
                "{criterion:?} in the {plane:?} plane: largest distance from the analytic break point {:.4} %",
                100.0 * worst
            );
        }
    }
}
