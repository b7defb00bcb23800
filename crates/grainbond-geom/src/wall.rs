//! Walls: infinite planes, cylinders and truncated cones, each with a side that holds the
//! particles (docs/model.md section 3, "Walls").

use crate::InvalidParameter;
use crate::math::{Real, Vector};
use crate::pair::PairGeometry;
use crate::sphere_axisymmetric::{Reach, cone_contact, cylinder_contact};
use crate::sphere_plane;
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
            Wall::Cylinder(cylinder) => cylinder_contact(x, a, cylinder, Reach::Any),
            Wall::Cone(cone) => cone_contact(x, a, cone, Reach::Any),
        }
    }

    /// The contact of a sphere that overlaps this wall, bitwise that of
    /// [`sphere_contact`](Self::sphere_contact); `None` where they are apart (or it is
    /// undefined), which a curved wall tells without measuring the gap.
    pub fn sphere_touching(&self, x: Vector, a: Real) -> Option<WallContact> {
        let contact = match self {
            Wall::Plane(plane) => Some(sphere_plane(x, a, plane)),
            Wall::Cylinder(cylinder) => cylinder_contact(x, a, cylinder, Reach::Touching),
            Wall::Cone(cone) => cone_contact(x, a, cone, Reach::Touching),
        };
        contact.filter(|c| c.overlap > 0.0)
    }

    /// Moves the wall rigidly by `dx` (a wall driven at a prescribed velocity).
    pub fn translate(&mut self, dx: Vector) {
        match self {
            Wall::Plane(plane) => plane.point += dx,
            Wall::Cylinder(cylinder) => cylinder.origin += dx,
            Wall::Cone(cone) => cone.origin += dx,
        }
    }

    /// The point the wall moves by: a plane's `point`, a cylinder's or cone's `origin` (m).
    pub fn anchor(&self) -> Vector {
        match self {
            Wall::Plane(plane) => plane.point,
            Wall::Cylinder(cylinder) => cylinder.origin,
            Wall::Cone(cone) => cone.origin,
        }
    }

    /// Checks the shape's parameters, naming the first that is wrong, its value and the
    /// accepted range: points finite, axes and normals unit vectors (a NaN fails), radii
    /// positive and finite, extents ordered and finite.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        match self {
            Wall::Plane(p) => {
                finite(&p.point, "point")?;
                unit(&p.normal, "normal")
            }
            Wall::Cylinder(c) => {
                finite(&c.origin, "origin")?;
                unit(&c.axis, "axis")?;
                if !(c.radius > 0.0 && c.radius.is_finite()) {
                    return Err(InvalidParameter::new("radius", c.radius, "positive and finite"));
                }
                match c.extent {
                    Some((lo, hi)) if !(lo < hi && lo.is_finite() && hi.is_finite()) => {
                        Err(InvalidParameter::new("extent", (lo, hi), "(min, max), both finite, with min < max"))
                    }
                    _ => Ok(()),
                }
            }
            Wall::Cone(c) => {
                finite(&c.origin, "origin")?;
                unit(&c.axis, "axis")?;
                if !(c.s0 < c.s1 && c.s0.is_finite() && c.s1.is_finite()) {
                    return Err(InvalidParameter::new("s0, s1", (c.s0, c.s1), "finite with s0 < s1"));
                }
                let radius = |r: Real| r >= 0.0 && r.is_finite();
                if !(radius(c.r0) && radius(c.r1) && c.r0.max(c.r1) > 0.0) {
                    return Err(InvalidParameter::new(
                        "r0, r1",
                        (c.r0, c.r1),
                        "finite and non-negative, not both zero",
                    ));
                }
                Ok(())
            }
        }
    }
}

/// How far a unit vector given as input (a wall's axis or normal, a region's normal) may differ in
/// length from 1.
pub const UNIT_TOLERANCE: Real = 1e-9;

/// A vector as the messages write it.
fn written(v: &Vector) -> String {
    format!("({:?}, {:?}, {:?})", v.x, v.y, v.z)
}

/// That `v`, the field `name`, is a unit vector: the test is written so that NaN fails it.
fn unit(v: &Vector, name: &str) -> Result<(), InvalidParameter> {
    let length = v.norm();
    if (length - 1.0).abs() <= UNIT_TOLERANCE {
        Ok(())
    } else {
        Err(InvalidParameter {
            field: name.into(),
            value: format!("{}, of length {length:?}", written(v)),
            accepted: "a unit vector, of length 1 within 1e-9".into(),
        })
    }
}

/// That every component of `v`, the field `name`, is finite.
fn finite(v: &Vector, name: &str) -> Result<(), InvalidParameter> {
    match v.iter().all(|c| c.is_finite()) {
        true => Ok(()),
        false => Err(InvalidParameter { field: name.into(), value: written(v), accepted: "finite".into() }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane(normal: Vector) -> Wall {
        Wall::Plane(Plane { point: Vector::zeros(), normal })
    }

    fn cone(axis: Vector, r0: Real) -> Wall {
        Wall::Cone(Cone { origin: Vector::zeros(), axis, s0: 0.0, r0, s1: 1.0, r1: 0.5, side: Side::Inside })
    }

    #[test]
    fn a_nan_or_non_unit_normal_is_refused_with_its_value() {
        assert!(plane(Vector::z()).validate().is_ok());
        let error = plane(Vector::new(f64::NAN, 0.0, 1.0)).validate().unwrap_err();
        assert!(error.field == "normal" && error.value.contains("NaN") && error.accepted.contains("unit vector"));
        let error = plane(Vector::new(0.0, 0.0, 2.0)).validate().unwrap_err();
        assert!(error.value.contains("length 2.0"), "{error}");
        let error = plane(Vector::new(0.0, f64::INFINITY, 0.0)).validate().unwrap_err();
        assert!(error.value.contains("inf"), "{error}");
    }

    #[test]
    fn curved_walls_refuse_nan_axes_and_infinite_radii() {
        assert!(cone(Vector::z(), 1.0).validate().is_ok());
        let error = cone(Vector::repeat(f64::NAN), 1.0).validate().unwrap_err();
        assert!(error.field == "axis" && error.value.contains("NaN"), "{error}");
        let error = cone(Vector::z(), f64::INFINITY).validate().unwrap_err();
        assert!(error.field == "r0, r1" && error.value.contains("inf"), "{error}");
        let cylinder = |radius: Real, origin: Vector| {
            Wall::Cylinder(Cylinder { origin, axis: Vector::x(), radius, extent: None, side: Side::Outside })
        };
        assert!(cylinder(1.0, Vector::zeros()).validate().is_ok());
        let error = cylinder(f64::NAN, Vector::zeros()).validate().unwrap_err();
        assert!(error.field == "radius" && error.value.contains("NaN"), "{error}");
        let error = cylinder(1.0, Vector::new(0.0, f64::NAN, 0.0)).validate().unwrap_err();
        assert!(error.field == "origin" && error.value.contains("NaN"), "{error}");
    }

    /// Asked only whether it touches, every wall answers as its full contact does, for
    /// spheres on the faces, beyond the rims, through the wall, and at the touching distance
    /// to the ulp.
    #[test]
    fn a_touching_contact_is_the_full_one_and_a_clear_sphere_none() {
        let axis = Vector::new(0.3, -0.2, 0.9).normalize();
        let walls = [
            cone(axis, 1.0),
            Wall::Cone(Cone {
                origin: Vector::new(0.1, 0.2, 0.3),
                axis,
                s0: -0.5,
                r0: 0.2,
                s1: 0.5,
                r1: 0.8,
                side: Side::Outside,
            }),
            Wall::Cylinder(Cylinder {
                origin: Vector::zeros(),
                axis,
                radius: 0.6,
                extent: Some((0.0, 1.0)),
                side: Side::Inside,
            }),
            Wall::Cylinder(Cylinder { origin: Vector::zeros(), axis, radius: 0.6, extent: None, side: Side::Outside }),
            plane(axis),
        ];
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as Real / (1u64 << 53) as Real
        };
        let (mut touching, mut clear) = (0, 0);
        for wall in &walls {
            for _ in 0..4000 {
                let x = Vector::new(uniform(), uniform(), uniform()) * 3.0 - Vector::repeat(1.5);
                let Some(gap) = wall.sphere_contact(x, 0.0).map(|c| -c.overlap) else { continue };
                for a in [0.05, 0.3, 1.0, gap.abs(), gap.abs().next_up(), gap.abs().next_down(), 2.0 * gap.abs()] {
                    let full = wall.sphere_contact(x, a).filter(|c| c.overlap > 0.0);
                    assert_eq!(wall.sphere_touching(x, a), full, "{wall:?} at {x:?}, radius {a}");
                    if full.is_some() { touching += 1 } else { clear += 1 }
                }
            }
        }
        assert!(touching > 1000 && clear > 1000, "{touching} touching, {clear} clear");
    }
}
