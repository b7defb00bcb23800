//! The state a frictional contact carries from step to step.

use grainbond_geom::math::Vector;
use serde::{Deserialize, Serialize};

/// Elastic displacements of a contact's three springs (m). They live as long as the pair
/// overlaps and start at zero for a new contact (docs/model.md section 3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactHistory {
    /// Tangential (sliding) spring `xi_t`, in the tangent plane.
    pub tangential: Vector,
    /// Rolling spring `xi_r`, in the tangent plane.
    pub rolling: Vector,
    /// Torsion spring `xi_o`, along the normal.
    pub torsion: Vector,
}

impl ContactHistory {
    /// True while every spring is finite (a history read from a file is checked with it).
    pub fn is_finite(&self) -> bool {
        [self.tangential, self.rolling, self.torsion].iter().all(|v| v.iter().all(|c| c.is_finite()))
    }
}
