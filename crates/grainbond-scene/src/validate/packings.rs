//! The checks of the particle sources a scene generates: lattices and random packings (their
//! regions and diameters).

use super::diameters::check_diameters;
use super::values::{LENGTH, MAX_COORDINATE, RADIUS, Range, coordinates, in_range, number, vector};
use super::{Checked, Fault, fault};
use crate::scene::{LatticeSpec, RandomAxisymmetricSpec, RandomBoxSpec, RandomCylinderSpec};
use grainbond_geom::math::{Real, Vector};

/// A lattice, its fields under `at`.
pub(super) fn check_lattice(l: &LatticeSpec, at: &str) -> Checked {
    coordinates(&format!("{at}.origin"), &l.origin)?;
    in_range(&format!("{at}.spacing"), l.spacing, LENGTH)?;
    in_range(&format!("{at}.radius"), l.radius, RADIUS)?;
    let (nx, ny, nz) = l.counts;
    let step = |n: u32| n.saturating_sub(1) as Real;
    let steps = Vector::new(step(nx), step(ny), step(nz));
    let last = l.origin + steps * l.spacing;
    match last.iter().all(|c| c.abs() <= MAX_COORDINATE) {
        true => Ok(()),
        false => Err(fault(
            format!("{at}.counts"),
            format!(
                "the last sphere's centre, origin + (counts - 1) spacing, must be finite, every component within \
                 ±{} m (got {} for counts ({nx}, {ny}, {nz}))",
                number(MAX_COORDINATE),
                vector(&last)
            ),
        )),
    }
}

/// A random box, its fields under `at`.
pub(super) fn check_box(b: &RandomBoxSpec, at: &str) -> Checked {
    check_diameters(&b.diameters, &format!("{at}.diameters"))?;
    coordinates(&format!("{at}.min"), &b.min)?;
    coordinates(&format!("{at}.max"), &b.max)?;
    match (0..3).all(|c| b.max[c] > b.min[c]) {
        true => Ok(()),
        false => Err(fault(
            format!("{at}.max"),
            format!("must exceed `min` along every axis (got min {}, max {})", vector(&b.min), vector(&b.max)),
        )),
    }
}

/// A random cylinder, its fields under `at`.
pub(super) fn check_cylinder(c: &RandomCylinderSpec, at: &str) -> Checked {
    check_diameters(&c.diameters, &format!("{at}.diameters"))?;
    coordinates(&format!("{at}.base"), &c.base)?;
    in_range(&format!("{at}.radius"), c.radius, LENGTH)?;
    in_range(&format!("{at}.height"), c.height, LENGTH)?;
    coordinates(&format!("{at}.height"), &(c.base + Vector::new(c.radius, c.radius, c.height)))
        .map_err(|f| Fault { reason: format!("the cylinder's top corner {}", f.reason), ..f })
}

/// A random solid of revolution, its fields under `at`.
pub(super) fn check_axisymmetric(a: &RandomAxisymmetricSpec, at: &str) -> Checked {
    check_diameters(&a.diameters, &format!("{at}.diameters"))?;
    coordinates(&format!("{at}.base"), &a.base)?;
    let field = format!("{at}.profile");
    if a.profile.len() < 2 {
        return Err(fault(field, format!("needs at least two (height, radius) points (got {})", a.profile.len())));
    }
    for (k, &(h, r)) in a.profile.iter().enumerate() {
        let height = Range::closed(-MAX_COORDINATE, MAX_COORDINATE, "m");
        in_range(&format!("{field}[{k}].height"), h, height)?;
        in_range(&format!("{field}[{k}].radius"), r, Range::above(0.0, MAX_COORDINATE, "m"))?;
        if k > 0 && h <= a.profile[k - 1].0 {
            return Err(fault(
                format!("{field}[{k}].height"),
                format!("heights must increase (got {:?} after {:?})", h, a.profile[k - 1].0),
            ));
        }
    }
    Ok(())
}
