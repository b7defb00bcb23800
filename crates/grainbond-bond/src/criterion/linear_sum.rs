//! The linear-sum criterion (the style of LAMMPS `bpm/rotational`).
//!
//! `g = f_n/C_n + |f_s|/C_s + |M_r|/C_r + |M_o|/C_o - 1`: the four ratios add up linearly, so
//! the surface is a pyramid face in load space; compression still raises the other capacities.

use super::{Evaluation, FailureCriterion, RatiosLanes, dominant, ratios};
use crate::law::BondLoads;
use crate::thresholds::Thresholds;
use grainbond_geom::isa::Isa;
use grainbond_geom::lanes::F;
use grainbond_geom::math::Real;

/// The linear-sum criterion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinearSum;

impl FailureCriterion for LinearSum {
    fn evaluate(&self, loads: &BondLoads, thresholds: &Thresholds) -> Evaluation {
        let terms = ratios(loads, thresholds);
        Evaluation { g: terms.iter().sum::<Real>() - 1.0, mode: dominant(terms) }
    }
}

impl LinearSum {
    /// `g` of [`FailureCriterion::evaluate`] in every lane, bitwise.
    #[inline(always)]
    pub(crate) fn g_lanes<S: Isa>(&self, [r_n, r_s, r_r, r_o]: RatiosLanes<S>) -> F<S> {
        r_n + r_s + r_r + r_o - F::splat(r_n.isa(), 1.0)
    }
}
