//! The accepted ranges of a scene's numbers, and the checks of one value against them: a number
//! in its range, a vector bounded, finite or of unit length, a driven motion, a region.

use super::{Checked, fault};
use crate::scene::{MotionSpec, Region};
use grainbond_geom::UNIT_TOLERANCE;
use grainbond_geom::math::{Real, Vector};

/// An interval of accepted values, with the unit the messages give it in.
#[derive(Clone, Copy)]
pub(super) struct Range {
    /// Lower end.
    pub(super) lo: Real,
    /// Upper end.
    pub(super) hi: Real,
    /// Whether the lower end itself is refused.
    pub(super) open_lo: bool,
    /// Whether the upper end itself is refused.
    pub(super) open_hi: bool,
    /// The unit, e.g. `m`; empty for a pure number.
    pub(super) unit: &'static str,
}

impl Range {
    /// `[lo, hi]`.
    pub(super) const fn closed(lo: Real, hi: Real, unit: &'static str) -> Range {
        Range { lo, hi, open_lo: false, open_hi: false, unit }
    }

    /// `(lo, hi]`.
    pub(super) const fn above(lo: Real, hi: Real, unit: &'static str) -> Range {
        Range { lo, hi, open_lo: true, open_hi: false, unit }
    }

    /// Whether `value` lies in the range (never for NaN).
    fn contains(&self, value: Real) -> bool {
        let above = if self.open_lo { value > self.lo } else { value >= self.lo };
        let below = if self.open_hi { value < self.hi } else { value <= self.hi };
        above && below
    }

    /// The range as the messages write it, e.g. `(0, 1e3] m`.
    fn describe(&self) -> String {
        let (open, close) = (if self.open_lo { '(' } else { '[' }, if self.open_hi { ')' } else { ']' });
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        format!("{open}{}, {}{close}{unit}", number(self.lo), number(self.hi))
    }
}

/// A bound of a range as the messages write it: plainly from 1e-3 to 1e4, with an exponent
/// beyond.
pub(super) fn number(x: Real) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) { format!("{x}") } else { format!("{x:e}") }
}

/// The largest coordinate (m) of a particle's centre, a lattice's last sphere or a packing
/// region's corner, base or profile height: 1000 km, where `f64` still resolves 1e-10 m.
pub(super) const MAX_COORDINATE: Real = 1e6;
/// Particle radii (m): a nanometre to a kilometre.
pub(super) const RADIUS: Range = Range::closed(1e-9, 1e3, "m");
/// Sphere diameters of a generated packing (m): twice [`RADIUS`].
pub(super) const DIAMETER: Range = Range::closed(2e-9, 2e3, "m");
/// Lengths (m): lattice spacings, packing regions' radii and heights, travels, diameters of a
/// failure section.
pub(super) const LENGTH: Range = Range::above(0.0, 2e6, "m");
/// Gaps (m) within which a particle counts as touching a wall.
pub(super) const GAP: Range = Range::closed(0.0, 2e6, "m");
/// The largest component of a velocity (m/s), a particle's, a driven group's or a wall's:
/// far beyond any granular flow (sound crosses glass at 5.6 km/s).
pub(super) const MAX_SPEED: Real = 1e6;
/// The largest component of an angular velocity (rad/s).
pub(super) const MAX_SPIN: Real = 1e9;
/// The largest component of gravity, or a driven group's acceleration (m/s^2); a centrifuge
/// reaches 1e5.
pub(super) const MAX_GRAVITY: Real = 1e6;
/// Densities (kg/m^3), scaled densities included.
pub(super) const DENSITY: Range = Range::closed(1e-6, 1e12, "kg/m^3");
/// A fixed time step (s).
pub(super) const TIME_STEP: Range = Range::closed(1e-15, 1.0, "s");
/// A time step as a fraction of the critical one, and the largest such fraction accepted.
pub(super) const STEP_FRACTION: Range = Range::closed(1e-6, 1e3, "");
/// Durations and intervals (s): up to about 30 years of simulated time.
pub(super) const DURATION: Range = Range::above(0.0, 1e9, "s");
/// Durations that may be zero (s).
pub(super) const DURATION_OR_ZERO: Range = Range::closed(0.0, 1e9, "s");
/// The Verlet skin, in diameters of the largest particle: a wider skin only lengthens the
/// pair list (to every pair of the packing, once it spans it).
pub(super) const MAX_SKIN_DIAMETERS: Real = 10.0;
/// A bond stage's gap tolerance, in diameters of the largest particle: a bond spans at most a
/// gap of one diameter (beyond, it would join second neighbours and the pair list would grow
/// towards every pair).
pub(super) const MAX_BOND_GAP_DIAMETERS: Real = 1.0;

/// A vector as the messages write it.
pub(super) fn vector(v: &Vector) -> String {
    format!("({:?}, {:?}, {:?})", v.x, v.y, v.z)
}

/// `value` in `range`.
pub(super) fn in_range(field: &str, value: Real, range: Range) -> Checked {
    match range.contains(value) {
        true => Ok(()),
        false => Err(fault(field, format!("must lie in {} (got {value:?})", range.describe()))),
    }
}

/// Every component of `v` finite and within `±max` (`unit`).
pub(super) fn bounded(field: &str, v: &Vector, max: Real, unit: &str) -> Checked {
    match v.iter().all(|c| c.abs() <= max) {
        true => Ok(()),
        false => Err(fault(
            field,
            format!("must be finite, every component within ±{} {unit} (got {})", number(max), vector(v)),
        )),
    }
}

/// A point of the scene: every coordinate within [`MAX_COORDINATE`].
pub(super) fn coordinates(field: &str, v: &Vector) -> Checked {
    bounded(field, v, MAX_COORDINATE, "m")
}

/// Every component of `v` finite.
fn finite(field: &str, v: &Vector) -> Checked {
    match v.iter().all(|c| c.is_finite()) {
        true => Ok(()),
        false => Err(fault(field, format!("must be finite (got {})", vector(v)))),
    }
}

/// `v` a unit vector (NaN fails: its length is compared with `<=`).
fn unit(field: &str, v: &Vector) -> Checked {
    let length = v.norm();
    match (length - 1.0).abs() <= UNIT_TOLERANCE {
        true => Ok(()),
        false => Err(fault(
            field,
            format!(
                "must be a unit vector, of length 1 within {} (got {}, of length {length:?})",
                number(UNIT_TOLERANCE),
                vector(v)
            ),
        )),
    }
}

/// A velocity a particle or group is driven at.
pub(super) fn motion(field: &str, motion: &MotionSpec) -> Checked {
    match motion {
        MotionSpec::Driven(v) => bounded(&format!("{field}.Driven"), v, MAX_SPEED, "m/s"),
        MotionSpec::Free | MotionSpec::Fixed => Ok(()),
    }
}

/// A region's own constraints, reported against `field`.
pub(super) fn check_region(region: &Region, field: &str) -> Checked {
    match region {
        Region::Ball { center, radius } => {
            finite(&format!("{field}.center"), center)?;
            match *radius > 0.0 && radius.is_finite() {
                true => Ok(()),
                false => Err(fault(format!("{field}.radius"), format!("must be positive and finite (got {radius:?})"))),
            }
        }
        Region::HalfSpace { point, normal } => {
            finite(&format!("{field}.point"), point)?;
            unit(&format!("{field}.normal"), normal)
        }
        Region::Box { min, max } => {
            finite(&format!("{field}.min"), min)?;
            finite(&format!("{field}.max"), max)?;
            match (0..3).all(|c| max[c] >= min[c]) {
                true => Ok(()),
                false => Err(fault(
                    field,
                    format!("the box needs max >= min along every axis (got min {}, max {})", vector(min), vector(max)),
                )),
            }
        }
    }
}
