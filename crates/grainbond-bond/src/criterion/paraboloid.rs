//! The paraboloid yield surface (Delenne et al. 2004, extended with torsion; docs/model.md section 4).
//!
//! `g = f_n/C_n + (|f_s|/C_s)^2 + (|M_r|/C_r)^2 + (|M_o|/C_o)^2 - 1`: pure tension breaks at
//! `f_n = C_n`, and compression (`f_n < 0`) raises the shear and moment capacity, e.g.
//! `|f_s| = C_s sqrt(1 - f_n/C_n)` at failure in combined compression and shear.

use super::{Evaluation, FailureCriterion, RatiosLanes, dominant, ratios};
use crate::law::BondLoads;
use crate::thresholds::Thresholds;
use grainbond_geom::isa::Isa;
use grainbond_geom::lanes::F;
use grainbond_geom::math::Real;

/// The paraboloid criterion (the default).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Paraboloid;

impl FailureCriterion for Paraboloid {
    #[inline]
    fn evaluate(&self, loads: &BondLoads, thresholds: &Thresholds) -> Evaluation {
        let [r_n, r_s, r_r, r_o] = ratios(loads, thresholds);
        let terms = [r_n, r_s * r_s, r_r * r_r, r_o * r_o];
        Evaluation { g: terms.iter().sum::<Real>() - 1.0, mode: dominant(terms) }
    }
}

impl Paraboloid {
    /// `g` of [`FailureCriterion::evaluate`] in every lane, bitwise.
    #[inline(always)]
    pub(crate) fn g_lanes<S: Isa>(&self, [r_n, r_s, r_r, r_o]: RatiosLanes<S>) -> F<S> {
        r_n + r_s * r_s + r_r * r_r + r_o * r_o - F::splat(r_n.isa(), 1.0)
    }
}
