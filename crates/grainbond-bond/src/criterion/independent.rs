//! Independent limits: each mode against its own threshold, no interaction between modes.
//!
//! The bond breaks when `f_n >= C_n` (tension), `|f_s| >= C_s`, `|M_r| >= C_r` or
//! `|M_o| >= C_o`; `g = max(max(f_n/C_n, 0), |f_s|/C_s, |M_r|/C_r, |M_o|/C_o) - 1`.
//! Compression neither helps nor hurts.

use super::{Evaluation, FailureCriterion, RatiosLanes, dominant, ratios};
use crate::law::BondLoads;
use crate::thresholds::Thresholds;
use grainbond_geom::isa::Isa;
use grainbond_geom::lanes::F;
use grainbond_geom::math::Real;

/// The independent-limits criterion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct IndependentLimits;

impl FailureCriterion for IndependentLimits {
    fn evaluate(&self, loads: &BondLoads, thresholds: &Thresholds) -> Evaluation {
        let [r_n, r_s, r_r, r_o] = ratios(loads, thresholds);
        let terms = [r_n.max(0.0), r_s, r_r, r_o];
        let largest = terms.iter().copied().fold(0.0, Real::max);
        Evaluation { g: largest - 1.0, mode: dominant(terms) }
    }
}

impl IndependentLimits {
    /// `g` of [`FailureCriterion::evaluate`] in every lane, bitwise.
    #[inline(always)]
    pub(crate) fn g_lanes<S: Isa>(&self, [r_n, r_s, r_r, r_o]: RatiosLanes<S>) -> F<S> {
        let zero = F::splat(r_n.isa(), 0.0);
        let largest = zero.max(r_n.max(zero)).max(r_s).max(r_r).max(r_o);
        largest - F::splat(r_n.isa(), 1.0)
    }
}
