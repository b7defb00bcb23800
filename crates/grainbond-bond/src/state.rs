//! What one bond carries from step to step.

use crate::thresholds::Thresholds;
use grainbond_geom::math::{Real, Vector};
use serde::{Deserialize, Serialize};

/// The state of one intact bond: its reference overlap, its three incremental springs and its
/// own thresholds. The springs start at zero when the bond is created.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondState {
    /// Reference overlap `delta_0` (m) at which the normal force vanishes: the overlap at
    /// creation, or zero for a bond referred to touching.
    pub delta_0: Real,
    /// Shear spring `xi_s` (m), in the tangent plane.
    pub xi_s: Vector,
    /// Bending spring `xi_r` (m), in the tangent plane.
    pub xi_r: Vector,
    /// Torsion spring `xi_o` (m), along the normal.
    pub xi_o: Vector,
    /// The bond's failure thresholds.
    pub thresholds: Thresholds,
}

impl BondState {
    /// A new bond with reference overlap `delta_0` (m), unstrained springs and `thresholds`.
    pub fn new(delta_0: Real, thresholds: Thresholds) -> Self {
        Self { delta_0, xi_s: Vector::zeros(), xi_r: Vector::zeros(), xi_o: Vector::zeros(), thresholds }
    }
}
