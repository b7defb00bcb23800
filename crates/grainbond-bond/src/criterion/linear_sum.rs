//! The linear-sum criterion (the style of LAMMPS `bpm/rotational`).
//!
//! `g = f_n/C_n + |f_s|/C_s + |M_r|/C_r + |M_o|/C_o - 1`: the four ratios add up linearly, so
//! the surface is a pyramid face in load space; compression still raises the other capacities.

use super::{Evaluation, FailureCriterion, dominant, ratios};
use crate::law::BondLoads;
use crate::thresholds::Thresholds;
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
