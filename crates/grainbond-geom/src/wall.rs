//! Walls: infinite planes, cylinders and truncated cones, each with a side that holds the
//! particles (MODEL.md section 3, "Walls").

use crate::math::{Real, Vector};
use crate::pair::PairGeometry;
use crate::{sphere_cone, sphere_cylinder, sphere_plane};
use serde::{Deserialize, Serialize};

/// An infinite plane through `point`; particles live on the side `normal` points to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plane {
    /// Any point of the plane (m).
    pub point: Vector,
    /// Unit normal, pointing into the particles' side.
    pub normal: Vector,
}

/// Which side of a curved wall holds the particles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    /// Particles inside (a container, the hourglass cell).
    Inside,
    /// Particles outside (a pillar, an obstacle).
    Outside,
}

/// A circular cylinder about the axis through `origin` along the unit `axis`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cylinder {
    /// A point on the axis (m); axial coordinates are measured from it.
    pub origin: Vector,
    /// Unit axis direction.
    pub axis: Vector,
    /// Radius (m).
    pub radius: Real,
    /// Axial extent `(s_min, s_max)` from `origin` (m); `None` for an infinite cylinder.
    #[serde(default)]
    pub extent: Option<(Real, Real)>,
    /// The side holding the particles.
    pub side: Side,
}

/// A finite truncated cone about the axis through `origin` along the unit `axis`: radius
/// `r0` at axial coordinate `s0`, `r1` at `s1` (`s0 < s1`), linear in between.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cone {
    /// A point on the axis (m); axial coordinates are measured from it.
    pub origin: Vector,
    /// Unit axis direction.
    pub axis: Vector,
    /// Axial coordinate of the first end (m).
    pub s0: Real,
    /// Radius at `s0` (m).
    pub r0: Real,
    /// Axial coordinate of the second end (m), above `s0`.
    pub s1: Real,
    /// Radius at `s1` (m).
    pub r1: Real,
    /// The side holding the particles.
    pub side: Side,
}

/// Any wall shape.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Wall {
    /// An infinite plane.
    Plane(Plane),
    /// A finite or infinite cylinder.
    Cylinder(Cylinder),
    /// A finite truncated cone.
    Cone(Cone),
}

/// A contact of a sphere with a wall: the pair geometry (with `j` the wall).
pub type WallContact = PairGeometry;

impl Wall {
    /// Pair geometry of a sphere (centre `x`, radius `a`) against this wall, or `None`
    /// where it is undefined (a centre exactly on a curved wall's axis at a rim).
    /// The overlap may be negative (a gap); callers test it.
    pub fn sphere_contact(&self, x: Vector, a: Real) -> Option<WallContact> {
        match self {
            Wall::Plane(plane) => Some(sphere_plane(x, a, plane)),
            Wall::Cylinder(cylinder) => sphere_cylinder(x, a, cylinder),
            Wall::Cone(cone) => sphere_cone(x, a, cone),
        }
    }

    /// Moves the wall rigidly by `dx` (a wall driven at a prescribed velocity).
    pub fn translate(&mut self, dx: Vector) {
        match self {
            Wall::Plane(plane) => plane.point += dx,
            Wall::Cylinder(cylinder) => cylinder.origin += dx,
            Wall::Cone(cone) => cone.origin += dx,
        }
    }

    /// Checks the shape's parameters, naming the first that is wrong.
    pub fn validate(&self) -> Result<(), String> {
        let unit = |v: &Vector, name: &str| {
            if (v.norm() - 1.0).abs() > 1e-9 {
                Err(format!("`{name}` must be a unit vector (its length is {})", v.norm()))
            } else {
                Ok(())
            }
        };
        let finite = |v: &Vector, name: &str| {
            if v.iter().all(|c| c.is_finite()) { Ok(()) } else { Err(format!("`{name}` must be finite")) }
        };
        match self {
            Wall::Plane(p) => {
                finite(&p.point, "point")?;
                unit(&p.normal, "normal")
            }
            Wall::Cylinder(c) => {
                finite(&c.origin, "origin")?;
                unit(&c.axis, "axis")?;
                if !(c.radius > 0.0 && c.radius.is_finite()) {
                    return Err(format!("`radius` must be positive (got {})", c.radius));
                }
                match c.extent {
                    Some((lo, hi)) if !(lo < hi && lo.is_finite() && hi.is_finite()) => {
                        Err(format!("`extent` must be (min, max) with min < max (got ({lo}, {hi}))"))
                    }
                    _ => Ok(()),
                }
            }
            Wall::Cone(c) => {
                finite(&c.origin, "origin")?;
                unit(&c.axis, "axis")?;
                if !(c.s0 < c.s1 && c.s0.is_finite() && c.s1.is_finite()) {
                    return Err(format!("`s0` must be below `s1` (got {} and {})", c.s0, c.s1));
                }
                if !(c.r0 >= 0.0 && c.r1 >= 0.0 && c.r0.max(c.r1) > 0.0) {
                    return Err(format!("`r0`, `r1` must be non-negative, not both zero (got {} and {})", c.r0, c.r1));
                }
                Ok(())
            }
        }
    }
}
