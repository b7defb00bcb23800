//! The sphere diameters of a generated packing: one diameter, a uniform range, a truncated
//! log-normal law or a lab's sieve curve; their moments, and their draws from a seed.

mod draw;
pub(crate) mod normal;

pub(crate) use draw::DiameterDraw;

use grainbond_geom::math::Real;
use libm::{exp, log};
use serde::{Deserialize, Serialize};

/// Sphere diameters of a generated packing (m). Each sphere's diameter is one draw from a
/// fixed seed (the packing's), so the same seed gives the same packing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Diameters {
    /// All the same (m), in `[2e-9, 2e3]`.
    Constant(Real),
    /// Uniform in `[min, max]` (m), each in `[2e-9, 2e3]`, `min <= max`.
    Uniform(Real, Real),
    /// A log-normal law truncated to `[min, max]`: `ln d` normal of mean `ln median` and
    /// standard deviation `sigma_ln`, conditioned on `min <= d <= max`. Each draw takes the
    /// untruncated law's quantile at a uniform point of `[Phi(a), Phi(b)]` (`a`, `b` the bounds'
    /// standard scores), so no draw is discarded, and the result is clamped to `[min, max]`
    /// against rounding: every diameter lies within the bounds exactly. The window must hold
    /// at least `1e-9` of the untruncated law. RON: `LogNormal(median: 0.004, sigma_ln: 0.1,
    /// min: 0.003, max: 0.005)`.
    LogNormal {
        /// Median of the untruncated law (m), in `[2e-9, 2e3]`; it may lie outside `[min, max]`.
        median: Real,
        /// Standard deviation of `ln d` (dimensionless), in `(0, 10]`.
        sigma_ln: Real,
        /// Smallest diameter (m), in `[2e-9, 2e3]`.
        min: Real,
        /// Largest diameter (m), in `[2e-9, 2e3]`, above `min`.
        max: Real,
    },
    /// A sieve curve as a lab's sieve analysis gives it: `(diameter (m), mass fraction passing)`
    /// points, the diameters increasing (each in `[2e-9, 2e3]`), the fractions in `[0, 1]`,
    /// non-decreasing, from 0 at the first point (the finest grain: the pan's contents need a
    /// smallest diameter) to 1 at the last (the coarsest). Between two sieves the fraction
    /// passing is linear in `ln d`: a mass density `dP/d(ln d)` constant over the interval.
    /// The curve is by mass; a packing draws spheres by number, of density the mass density
    /// over `d^3` (`n(d) ~ (dP/dd) / d^3 ~ d^-4` within an interval), so the spheres' volumes,
    /// not their count, follow the curve. RON: `Sieve([(0.002, 0.0), (0.004, 0.6), (0.005, 1.0)])`.
    Sieve(Vec<(Real, Real)>),
}

impl Diameters {
    /// The largest diameter (m).
    pub fn max(&self) -> Real {
        match self {
            Diameters::Constant(d) => *d,
            Diameters::Uniform(_, max) | Diameters::LogNormal { max, .. } => *max,
            Diameters::Sieve(points) => points.last().map_or(0.0, |p| p.0),
        }
    }

    /// The smallest diameter (m).
    pub fn min(&self) -> Real {
        match self {
            Diameters::Constant(d) => *d,
            Diameters::Uniform(min, _) | Diameters::LogNormal { min, .. } => *min,
            Diameters::Sieve(points) => points.first().map_or(0.0, |p| p.0),
        }
    }

    /// The mean diameter by number, `<d>` (m): the mean of the draws.
    pub fn mean(&self) -> Real {
        match self {
            Diameters::Constant(d) => *d,
            Diameters::Uniform(min, max) => 0.5 * (min + max),
            Diameters::LogNormal { median, sigma_ln, min, max } => log_normal_moment(1, *median, *sigma_ln, *min, *max),
            Diameters::Sieve(points) => sieve_moment(1, points),
        }
    }

    /// The mean cube of the diameter by number, `<d^3>` (m^3): a sphere's mean volume is
    /// `pi/6 <d^3>`.
    pub fn mean_cube(&self) -> Real {
        match self {
            Diameters::Constant(d) => d.powi(3),
            &Diameters::Uniform(lo, hi) if hi > lo => (hi.powi(4) - lo.powi(4)) / (4.0 * (hi - lo)),
            Diameters::Uniform(lo, _) => lo.powi(3),
            Diameters::LogNormal { median, sigma_ln, min, max } => log_normal_moment(3, *median, *sigma_ln, *min, *max),
            Diameters::Sieve(points) => sieve_moment(3, points),
        }
    }
}

/// `<d^k>` by number (m^k) of the log-normal law truncated to `[min, max]`:
/// `median^k exp(k^2 sigma^2 / 2) P(a - k sigma, b - k sigma) / P(a, b)`, `a` and `b` the
/// bounds' standard scores.
fn log_normal_moment(k: i32, median: Real, sigma_ln: Real, min: Real, max: Real) -> Real {
    let (a, b) = standard_scores(median, sigma_ln, min, max);
    let s = Real::from(k) * sigma_ln;
    median.powi(k) * exp(0.5 * s * s) * normal::mass(a - s, b - s) / normal::mass(a, b)
}

/// `<d^k>` by number (m^k, `k` below 3 or 3) of a sieve curve: over its intervals, the number
/// density `m d^-4` (`m` the interval's `dP/d(ln d)`) times `d^k`, over the density alone.
fn sieve_moment(k: i32, points: &[(Real, Real)]) -> Real {
    let (mut number, mut moment) = (0.0, 0.0);
    for w in points.windows(2) {
        let ((lo, p0), (hi, p1)) = (w[0], w[1]);
        let density = (p1 - p0) / log(hi / lo);
        number += density * (lo.powi(-3) - hi.powi(-3)) / 3.0;
        moment += density
            * match k {
                3 => log(hi / lo),
                _ => (lo.powi(k - 3) - hi.powi(k - 3)) / Real::from(3 - k),
            };
    }
    moment / number
}

/// The standard scores `(ln min - ln median) / sigma` and `(ln max - ln median) / sigma` of a
/// log-normal law's bounds.
pub(crate) fn standard_scores(median: Real, sigma_ln: Real, min: Real, max: Real) -> (Real, Real) {
    ((log(min) - log(median)) / sigma_ln, (log(max) - log(median)) / sigma_ln)
}
