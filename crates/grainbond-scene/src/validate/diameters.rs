//! The check of a generated packing's diameters: each law's parameters in range and
//! consistent, a sieve curve's points ordered and its fractions a cumulative mass fraction.

use super::values::{DIAMETER, Range, in_range, number};
use super::{Checked, fault};
use crate::scene::{Diameters, normal, standard_scores};
use grainbond_geom::math::Real;

/// The standard deviation of `ln d` of a log-normal law: up to 10 (a factor of 22,000 in
/// diameter a standard deviation; the truncation bounds the draws whatever it is).
const SIGMA_LN: Range = Range::above(0.0, 10.0, "");

/// The least share of the untruncated log-normal law a truncation window may keep: below it,
/// the median or `sigma_ln` is far from the bounds, most likely a typo.
const MIN_WINDOW_MASS: Real = 1e-9;

/// The diameters of a generated packing, their fields under `field` (`particles[0].diameters`).
/// The generators run the same check (on `diameters`).
pub(crate) fn check_diameters(d: &Diameters, field: &str) -> Checked {
    match d {
        Diameters::Constant(d) => in_range(field, *d, DIAMETER),
        &Diameters::Uniform(min, max) => {
            in_range(&format!("{field}.min"), min, DIAMETER)?;
            in_range(&format!("{field}.max"), max, DIAMETER)?;
            match min <= max {
                true => Ok(()),
                false => Err(fault(field, format!("needs min <= max (got Uniform({min:?}, {max:?}))"))),
            }
        }
        &Diameters::LogNormal { median, sigma_ln, min, max } => {
            in_range(&format!("{field}.median"), median, DIAMETER)?;
            in_range(&format!("{field}.sigma_ln"), sigma_ln, SIGMA_LN)?;
            in_range(&format!("{field}.min"), min, DIAMETER)?;
            in_range(&format!("{field}.max"), max, DIAMETER)?;
            if min >= max {
                return Err(fault(format!("{field}.max"), format!("must exceed min (got min {min:?}, max {max:?})")));
            }
            let (a, b) = standard_scores(median, sigma_ln, min, max);
            let mass = normal::mass(a, b);
            match mass >= MIN_WINDOW_MASS {
                true => Ok(()),
                false => Err(fault(
                    field,
                    format!(
                        "the window [min, max] = [{min:?}, {max:?}] m keeps {mass:.3e} of the law of median {median:?} m \
                         and sigma_ln {sigma_ln:?}, less than {}: min and max lie {a:.1} and {b:.1} standard \
                         deviations from the median",
                        number(MIN_WINDOW_MASS)
                    ),
                )),
            }
        }
        Diameters::Sieve(points) => check_sieve(points, &format!("{field}.Sieve")),
    }
}

/// A sieve curve's `(diameter, fraction passing)` points, under `field` (`...diameters.Sieve`).
fn check_sieve(points: &[(Real, Real)], field: &str) -> Checked {
    if points.len() < 2 {
        return Err(fault(
            field,
            format!("needs at least two (diameter, fraction passing) points (got {})", points.len()),
        ));
    }
    for (k, &(d, p)) in points.iter().enumerate() {
        in_range(&format!("{field}[{k}].diameter"), d, DIAMETER)?;
        in_range(&format!("{field}[{k}].fraction"), p, Range::closed(0.0, 1.0, ""))?;
        let Some(&(d0, p0)) = k.checked_sub(1).map(|j| &points[j]) else { continue };
        if d <= d0 {
            return Err(fault(
                format!("{field}[{k}].diameter"),
                format!("diameters must increase (got {d:?} after {d0:?})"),
            ));
        }
        if p < p0 {
            return Err(fault(
                format!("{field}[{k}].fraction"),
                format!("the fraction passing cannot decrease with the diameter (got {p:?} after {p0:?})"),
            ));
        }
    }
    let (first, last) = (points[0].1, points[points.len() - 1].1);
    if first != 0.0 {
        return Err(fault(
            format!("{field}[0].fraction"),
            format!(
                "must be 0 (got {first:?}): the first point is the finest grain; add the smallest diameter of the \
                 material with fraction 0 before the finest sieve"
            ),
        ));
    }
    match last == 1.0 {
        true => Ok(()),
        false => Err(fault(
            format!("{field}[{}].fraction", points.len() - 1),
            format!("must be 1 (got {last:?}): the last point is the coarsest grain, which everything passes"),
        )),
    }
}
