//! Bond-to-bond variation of strength (docs/model.md section 4; the experiment: mean 421 mN,
//! standard deviation 225 mN).
//!
//! A scene draws each bond's strength `C_b` (N) from a [`StrengthDistribution`] with a fixed
//! seed; the bond's four thresholds are those of the mean bond scaled by `C_b / C_mean`, with
//! `C_mean` the distribution's [nominal mean](StrengthDistribution::nominal_mean). A bond's draw
//! depends only on the seed and the ids of its two particles ([`StrengthDraw::strength`]): not
//! on the order bonds are made in, where the particles are stored, how many threads run, or how
//! a domain is split. Each bond seeds its own [`rand_pcg::Pcg64`] stream from a hash of the
//! seed and the pair, then draws as the law says (Box-Muller for the normal law, the inverse
//! CDF for Weibull), the same on every platform.

use grainbond_geom::math::Real;
use grainbond_geom::{InvalidParameter, ParticleId};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The distribution of bond strength `C_b` (N).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum StrengthDistribution {
    /// Every bond has the mean bond's thresholds (`C_b / C_mean = 1`).
    #[default]
    Constant,
    /// A normal law truncated below at `floor`: a draw under the floor is discarded and drawn
    /// again. The truncation shifts the mean and standard deviation of the draws slightly
    /// (upward and downward) from `mean` and `std_dev`; `C_mean` stays `mean`.
    Normal {
        /// Mean of the untruncated law (N).
        mean: Real,
        /// Standard deviation of the untruncated law (N).
        std_dev: Real,
        /// The smallest strength drawn (N), positive and below `mean`.
        floor: Real,
    },
    /// The Weibull law `P(C_b <= c) = 1 - exp(-(c/scale)^shape)`, of mean
    /// `scale Gamma(1 + 1/shape)`.
    Weibull {
        /// Scale `lambda` (N).
        scale: Real,
        /// Shape (Weibull modulus) `k`, dimensionless.
        shape: Real,
    },
    /// Measured strengths (N), drawn uniformly with replacement.
    Samples {
        /// The measured values, each positive and finite.
        values: Vec<Real>,
    },
}

impl StrengthDistribution {
    /// Checks the parameters, naming the first that is wrong.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        let positive = |name: &str, value: Real| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(InvalidParameter::new(name, value, "positive and finite"))
            }
        };
        match self {
            Self::Constant => Ok(()),
            Self::Normal { mean, std_dev, floor } => {
                positive("mean", *mean)?;
                if !(*std_dev >= 0.0 && std_dev.is_finite()) {
                    return Err(InvalidParameter::new("std_dev", std_dev, "non-negative and finite"));
                }
                positive("floor", *floor)?;
                if floor >= mean {
                    return Err(InvalidParameter::new("floor", floor, format!("below `mean` ({mean:?})")));
                }
                Ok(())
            }
            Self::Weibull { scale, shape } => {
                positive("scale", *scale)?;
                positive("shape", *shape)?;
                // A modulus far below any material's makes Gamma(1 + 1/k) overflow.
                let mean = scale * gamma(1.0 + 1.0 / shape);
                if mean.is_finite() {
                    Ok(())
                } else {
                    Err(InvalidParameter::new("shape", shape, "large enough that the mean does not overflow"))
                }
            }
            Self::Samples { values } => {
                if values.is_empty() {
                    return Err(InvalidParameter::new("values", values, "at least one strength"));
                }
                match values.iter().position(|v| !(*v > 0.0 && v.is_finite())) {
                    Some(k) => Err(InvalidParameter::new(format!("values[{k}]"), values[k], "positive and finite")),
                    None => Ok(()),
                }
            }
        }
    }

    /// The nominal mean strength `C_mean` (N) that the drawn strengths are divided by: `mean`
    /// for the (truncated) normal law, `scale Gamma(1 + 1/shape)` for Weibull, the arithmetic
    /// mean of the samples; `None` for [`Constant`](Self::Constant).
    pub fn nominal_mean(&self) -> Option<Real> {
        match self {
            Self::Constant => None,
            Self::Normal { mean, .. } => Some(*mean),
            Self::Weibull { scale, shape } => Some(scale * gamma(1.0 + 1.0 / shape)),
            Self::Samples { values } => Some(values.iter().sum::<Real>() / values.len() as Real),
        }
    }

    /// The draws of `seed`, after checking the parameters.
    pub fn draws(&self, seed: u64) -> Result<StrengthDraw<'_>, InvalidParameter> {
        self.validate()?;
        Ok(StrengthDraw { distribution: self, mean: self.nominal_mean(), seed })
    }
}

/// The strengths a seed gives every bond (see [`StrengthDistribution::draws`]).
#[derive(Clone, Debug)]
pub struct StrengthDraw<'a> {
    distribution: &'a StrengthDistribution,
    mean: Option<Real>,
    seed: u64,
}

/// The finaliser of SplitMix64: a bijection of `u64` whose every output bit depends on every
/// input bit.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl StrengthDraw<'_> {
    /// The random stream of the bond between particles `a` and `b` (either order).
    fn stream(&self, a: ParticleId, b: ParticleId) -> Pcg64 {
        let pair = (u64::from(a.0.min(b.0)) << 32) | u64::from(a.0.max(b.0));
        Pcg64::seed_from_u64(mix(self.seed ^ mix(pair)))
    }

    /// The strength `C_b` (N) of the bond between particles `a` and `b` (either order); `None`
    /// for a constant strength.
    pub fn strength(&self, a: ParticleId, b: ParticleId) -> Option<Real> {
        if matches!(self.distribution, StrengthDistribution::Constant) {
            return None;
        }
        let rng = &mut self.stream(a, b);
        match self.distribution {
            StrengthDistribution::Constant => None,
            StrengthDistribution::Normal { mean, std_dev, floor } => loop {
                let value = mean + std_dev * standard_normal(rng);
                if value >= *floor {
                    break Some(value);
                }
            },
            StrengthDistribution::Weibull { scale, shape } => {
                // Inverse CDF; 1 - u lies in (0, 1], so the logarithm is finite.
                let u: Real = rng.random();
                Some(scale * (-(1.0 - u).ln()).powf(1.0 / shape))
            }
            StrengthDistribution::Samples { values } => Some(values[rng.random_range(0..values.len())]),
        }
    }

    /// The threshold factor `C_b / C_mean` of the bond between `a` and `b` (exactly 1 for a
    /// constant strength).
    pub fn factor(&self, a: ParticleId, b: ParticleId) -> Real {
        match (self.strength(a, b), self.mean) {
            (Some(strength), Some(mean)) => strength / mean,
            _ => 1.0,
        }
    }
}

/// One standard normal deviate by the Box-Muller transform (the cosine branch only, so each
/// draw consumes exactly two uniforms).
fn standard_normal(rng: &mut Pcg64) -> Real {
    let u1: Real = 1.0 - rng.random::<Real>();
    let u2: Real = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// The Gamma function for `x >= 1` (Lanczos approximation, g = 7, nine terms; relative error
/// about 1e-15), enough for the Weibull mean `Gamma(1 + 1/k)`.
fn gamma(x: Real) -> Real {
    const G: Real = 7.0;
    const COEFFICIENTS: [Real; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    let z = x - 1.0;
    let series =
        COEFFICIENTS[1..].iter().enumerate().fold(COEFFICIENTS[0], |sum, (k, c)| sum + c / (z + (k + 1) as Real));
    let t = z + G + 0.5;
    (2.0 * PI).sqrt() * t.powf(z + 0.5) * (-t).exp() * series
}
