//! How far a pull is from the quasi-static limit: its inertial number (docs/model.md section 5,
//! Mass scaling).

use crate::world::World;
use grainbond_geom::math::{Real, Vector};
use std::f64::consts::PI;

/// The inertial number of a pull at `speed` along `direction` that peaked at `force`:
/// `I = (v / H) d sqrt(rho / sigma)`, with `H` the particles' extent along the pull, `d` their
/// mean diameter, `rho` their density (the scaled one under mass scaling) and `sigma` the force
/// over the section: the disc of `section_diameter` where the stage gives one, else the
/// bounding box's volume over `H`. The strain rate `v / H` is the sample's; `d sqrt(rho /
/// sigma)` is the time a grain takes to move its own size under that stress. None without
/// particles or a positive force.
pub fn inertial_number(
    world: &World,
    direction: &Vector,
    speed: Real,
    force: Real,
    section_diameter: Option<Real>,
) -> Option<Real> {
    let p = &world.particles;
    if p.is_empty() || force <= 0.0 {
        return None;
    }
    let (mut lo, mut hi) = (Vector::repeat(Real::INFINITY), Vector::repeat(Real::NEG_INFINITY));
    let (mut along_lo, mut along_hi) = (Real::INFINITY, Real::NEG_INFINITY);
    let (mut mass, mut volume, mut diameters) = (0.0, 0.0, 0.0);
    for (x, (&a, &m)) in p.position.iter().zip(p.radius.iter().zip(&p.mass)) {
        let along = x.dot(direction);
        (along_lo, along_hi) = (along_lo.min(along - a), along_hi.max(along + a));
        lo = lo.inf(&x.add_scalar(-a));
        hi = hi.sup(&x.add_scalar(a));
        mass += m;
        volume += 4.0 / 3.0 * PI * a.powi(3);
        diameters += 2.0 * a;
    }
    let height = along_hi - along_lo;
    let section = match section_diameter {
        Some(d) => PI / 4.0 * d * d,
        None => (hi - lo).product() / height,
    };
    let (density, diameter, stress) = (mass / volume, diameters / p.len() as Real, force / section);
    Some(speed / height * diameter * (density / stress).sqrt())
}
