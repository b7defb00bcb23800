//! Rolling resistance: a quasi-force from the rolling velocity (MODEL.md section 3).
//!
//! `f_r = -k_r xi_r - gamma_r v_r`, limited to `mu_r f_n`. Torques: `a_ij n x f_r` on `i`,
//! `-a_ij n x f_r` on `j`.

use crate::material::PairParameters;
use crate::spring::{SpringAxis, SpringLaw};
use grainbond_geom::math::Real;

/// The rolling spring of a contact carrying normal force `f_n`.
pub fn rolling_spring(params: &PairParameters, f_n: Real) -> SpringLaw {
    SpringLaw {
        axis: SpringAxis::Tangent,
        stiffness: params.k_r,
        damping: params.gamma_r,
        limit: Some((params.mu_r * f_n, params.mu_r * f_n)),
    }
}
