//! Tangential (sliding) law: incremental spring with Coulomb limit (MODEL.md section 3).
//!
//! `f_t = -k_t xi_t - gamma_t v_t`, limited to `mu_s f_n`, sliding at `mu_d f_n`.
//! Torques: `-a'_i n x f_t` on `i`, `-a'_j n x f_t` on `j`.

use crate::material::PairParameters;
use crate::spring::{SpringAxis, SpringLaw};
use grainbond_geom::math::Real;

/// The tangential spring of a contact carrying normal force `f_n`.
pub fn tangential_spring(params: &PairParameters, f_n: Real) -> SpringLaw {
    SpringLaw {
        axis: SpringAxis::Tangent,
        stiffness: params.k_t,
        damping: params.gamma_t,
        limit: Some((params.mu_s * f_n, params.mu_d * f_n)),
    }
}
