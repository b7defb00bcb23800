//! The stiffness reading of a material (docs/model.md section 4, "Stiffness").

use grainbond_geom::isa::Isa;
use grainbond_geom::lanes::F;
use grainbond_geom::math::Real;
use serde::{Deserialize, Serialize};

/// How a material's stiffness constants turn into the spring constant of one pair.
///
/// The seed paper writes `k_n^b = 4 k_n r_i r_j/(r_i + r_j)` with `k_n = 5.1e7` "N/m"; read
/// literally that is not a stiffness. docs/model.md takes `k_n` as a modulus-like constant in
/// N/m^2 (`Scaled`, the default for the paper's scenes) and keeps the literal spring
/// constant (`Absolute`) selectable.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum StiffnessReading {
    /// `k^pair = 4 k a_i a_j/(a_i + a_j)`, `k` in N/m^2; against a wall `4 k a_i`.
    #[default]
    Scaled,
    /// `k^pair = k`, `k` in N/m.
    Absolute,
}

/// The spring constant (N/m) of a pair of radii `a_i` and `a_j` (`None` for a wall) from the
/// material constant `k` under `reading`.
#[inline]
pub fn pair_stiffness(k: Real, reading: StiffnessReading, a_i: Real, a_j: Option<Real>) -> Real {
    k * reading.pair_factor(a_i, a_j)
}

impl StiffnessReading {
    /// What a material constant is multiplied by to give the spring constant of a pair of
    /// radii `a_i` and `a_j` (`None` for a wall): `4 a_i a_j/(a_i + a_j)` (or `4 a_i`) when
    /// scaled, 1 when absolute. One factor serves all four springs of a pair.
    #[inline]
    pub fn pair_factor(self, a_i: Real, a_j: Option<Real>) -> Real {
        match self {
            StiffnessReading::Absolute => 1.0,
            StiffnessReading::Scaled => match a_j {
                Some(a_j) => 4.0 * a_i * a_j / (a_i + a_j),
                None => 4.0 * a_i,
            },
        }
    }

    /// [`pair_factor`](Self::pair_factor) of four sphere pairs, one a lane (bitwise the
    /// scalar factor).
    #[inline(always)]
    pub fn pair_factor_lanes<S: Isa>(self, a_i: F<S>, a_j: F<S>) -> F<S> {
        match self {
            StiffnessReading::Absolute => F::splat(a_i.isa(), 1.0),
            StiffnessReading::Scaled => F::splat(a_i.isa(), 4.0) * a_i * a_j / (a_i + a_j),
        }
    }
}
