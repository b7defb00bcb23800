//! [`DiameterDraw`]: the draws of a packing's diameters, each law's constants worked out once.

use super::{Diameters, normal, standard_scores};
use grainbond_geom::math::Real;
use libm::{cbrt, exp};
use rand::Rng;

/// A distribution of diameters ready to draw from (its parameters checked before).
pub(crate) enum DiameterDraw<'a> {
    /// One diameter: no random number drawn.
    Constant(Real),
    /// Uniform in `[min, max]`: one number drawn.
    Uniform(Real, Real),
    /// The truncated log-normal law: one number drawn, mapped through the quantile.
    LogNormal {
        /// Median of the untruncated law (m).
        median: Real,
        /// Standard deviation of `ln d`.
        sigma_ln: Real,
        /// The bounds (m).
        min: Real,
        /// The bounds (m).
        max: Real,
        /// The lower bound's standard score `a`, or minus the upper one's `-b` when the
        /// window lies above the median (its upper tail is then used, which keeps its digits).
        from: Real,
        /// Whether the window lies above the median.
        upper: bool,
        /// `P(a, b)`, the window's mass.
        mass: Real,
    },
    /// A sieve curve: two numbers drawn, the interval by its share of the spheres and the
    /// diameter within it from the density `d^-4`.
    Sieve {
        /// The curve's points.
        points: &'a [(Real, Real)],
        /// The fraction of the spheres below each interval's upper end, 1 at the last.
        below: Vec<Real>,
    },
}

impl<'a> DiameterDraw<'a> {
    /// The draws of `diameters`.
    pub(crate) fn new(diameters: &'a Diameters) -> Self {
        match diameters {
            Diameters::Constant(d) => DiameterDraw::Constant(*d),
            Diameters::Uniform(min, max) => DiameterDraw::Uniform(*min, *max),
            &Diameters::LogNormal { median, sigma_ln, min, max } => {
                let (a, b) = standard_scores(median, sigma_ln, min, max);
                let upper = a >= 0.0;
                let from = if upper { -b } else { a };
                DiameterDraw::LogNormal { median, sigma_ln, min, max, from, upper, mass: normal::mass(a, b) }
            }
            Diameters::Sieve(points) => {
                let shares: Vec<Real> = points
                    .windows(2)
                    .map(|w| {
                        let ((lo, p0), (hi, p1)) = (w[0], w[1]);
                        (p1 - p0) / libm::log(hi / lo) * (lo.powi(-3) - hi.powi(-3))
                    })
                    .collect();
                let total: Real = shares.iter().sum();
                let mut sum = 0.0;
                let mut below: Vec<Real> = shares
                    .iter()
                    .map(|s| {
                        sum += s;
                        sum / total
                    })
                    .collect();
                if let Some(last) = below.last_mut() {
                    *last = 1.0;
                }
                DiameterDraw::Sieve { points, below }
            }
        }
    }

    /// One diameter (m).
    pub(crate) fn draw(&self, rng: &mut impl Rng) -> Real {
        match *self {
            DiameterDraw::Constant(d) => d,
            DiameterDraw::Uniform(min, max) => min + (max - min) * rng.random::<Real>(),
            DiameterDraw::LogNormal { median, sigma_ln, min, max, from, upper, mass } => {
                // A uniform point of the window's probabilities, counted from its tail end.
                let p = normal::cdf(from) + rng.random::<Real>() * mass;
                let x = if upper { -normal::quantile(p) } else { normal::quantile(p) };
                (median * exp(sigma_ln * x)).clamp(min, max)
            }
            DiameterDraw::Sieve { points, ref below } => {
                let u: Real = rng.random();
                let k = below.partition_point(|&b| b <= u).min(below.len() - 1);
                let (lo, hi) = (points[k].0, points[k + 1].0);
                // The inverse of the interval's CDF of d^-4: (lo^-3 - d^-3) / (lo^-3 - hi^-3).
                let (first, last) = (lo.powi(-3), hi.powi(-3));
                let v: Real = rng.random();
                (1.0 / cbrt(first - v * (first - last))).clamp(lo, hi)
            }
        }
    }
}
