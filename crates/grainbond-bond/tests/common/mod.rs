//! Prescribed kinematics for the bond tests: sphere `j` sits at the origin, the test moves
//! sphere `i` and sets both spins step by step, and the bond law sees the geometry and
//! kinematics of each new configuration (no integrator).

use grainbond_bond::{BondMaterial, BondOutcome, BondParameters, BondState, bond_interaction};
use grainbond_contact::StiffnessReading;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{PairGeometry, PairKinematics, sphere_sphere};

/// A bonded pair under prescribed motion.
pub struct Rig {
    /// Radius of `i` (m).
    pub a_i: Real,
    /// Radius of `j` (m).
    pub a_j: Real,
    /// Centre of `i` (m); `j` stays at the origin.
    pub x_i: Vector,
    /// The bond's constants.
    pub params: BondParameters,
    /// The bond's state.
    pub state: BondState,
}

impl Rig {
    /// A bond of `material` (mean thresholds) created at `overlap` (m), `i` above `j` on +z.
    pub fn new(material: &BondMaterial, reading: StiffnessReading, a_i: Real, a_j: Real, overlap: Real) -> Self {
        Self {
            a_i,
            a_j,
            x_i: Vector::new(0.0, 0.0, a_i + a_j - overlap),
            params: material.pair_parameters(reading, a_i, a_j),
            state: BondState::new(material.reference.delta_0(overlap), material.thresholds.thresholds()),
        }
    }

    /// Moves `i` to `x_i` in `dt` (at velocity `(x_i - old)/dt`) with spins `w_i`, `w_j`;
    /// returns the new geometry and kinematics.
    pub fn moved(&mut self, x_i: Vector, w_i: Vector, w_j: Vector, dt: Real) -> (PairGeometry, PairKinematics) {
        let v_i = (x_i - self.x_i) / dt;
        self.x_i = x_i;
        let geometry = sphere_sphere(x_i, self.a_i, Vector::zeros(), self.a_j).expect("distinct centres");
        let kinematics = geometry.kinematics(v_i, w_i, Vector::zeros(), w_j);
        (geometry, kinematics)
    }

    /// [`moved`](Self::moved), then one step of the bond law.
    pub fn step(&mut self, x_i: Vector, w_i: Vector, w_j: Vector, dt: Real) -> BondOutcome {
        let (geometry, kinematics) = self.moved(x_i, w_i, w_j, dt);
        bond_interaction(&geometry, &kinematics, &self.params, &mut self.state, dt)
    }
}
