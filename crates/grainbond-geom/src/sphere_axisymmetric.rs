//! Sphere against an axisymmetric wall (cylinder or truncated cone).
//!
//! Both shapes are a straight segment in the meridian half-plane `(s, rho)` (axial
//! coordinate, distance from the axis), swept about the axis. The closest point of the
//! segment to the sphere centre gives the contact: along the segment's face the distance is
//! signed (a centre pushed through the wall is pushed back to the particles' side); beyond
//! its ends the sphere touches the rim circle.

use crate::math::{Real, Vector};
use crate::pair::PairGeometry;
use crate::wall::{Cone, Cylinder, Side};

/// Pair geometry of a sphere (centre `x`, radius `a`) against a cylinder; `None` only for a
/// centre exactly on the axis beyond a finite cylinder's end.
pub fn sphere_cylinder(x: Vector, a: Real, cylinder: &Cylinder) -> Option<PairGeometry> {
    let (s0, s1) = cylinder.extent.unwrap_or((Real::NEG_INFINITY, Real::INFINITY));
    let segment = Meridian { s0, r0: cylinder.radius, s1, r1: cylinder.radius };
    segment.contact(x, a, cylinder.origin, cylinder.axis, cylinder.side)
}

/// Pair geometry of a sphere (centre `x`, radius `a`) against a finite truncated cone;
/// `None` only for a centre exactly on the axis beyond the cone's ends.
pub fn sphere_cone(x: Vector, a: Real, cone: &Cone) -> Option<PairGeometry> {
    let segment = Meridian { s0: cone.s0, r0: cone.r0, s1: cone.s1, r1: cone.r1 };
    segment.contact(x, a, cone.origin, cone.axis, cone.side)
}

/// The wall's generating segment from `(s0, r0)` to `(s1, r1)` in the meridian half-plane.
struct Meridian {
    s0: Real,
    r0: Real,
    s1: Real,
    r1: Real,
}

impl Meridian {
    fn contact(&self, x: Vector, a: Real, origin: Vector, axis: Vector, side: Side) -> Option<PairGeometry> {
        let p = x - origin;
        let s = p.dot(&axis);
        let radial = p - s * axis;
        let rho = radial.norm();
        let e_rho = if rho > 0.0 { radial / rho } else { any_perpendicular(axis) };
        let lift = |ds: Real, drho: Real| ds * axis + drho * e_rho;

        // Unit normal of the face in the meridian plane, pointing to the particles' side.
        let (ds, dr) = (self.s1 - self.s0, self.r1 - self.r0);
        let face_normal = if ds.is_infinite() {
            (0.0, 1.0)
        } else {
            let len = ds.hypot(dr);
            (-dr / len, ds / len)
        };
        let face_normal = match side {
            Side::Outside => face_normal,
            Side::Inside => (-face_normal.0, -face_normal.1),
        };

        let t = if ds.is_infinite() { 0.5 } else { ((s - self.s0) * ds + (rho - self.r0) * dr) / (ds * ds + dr * dr) };
        if (0.0..=1.0).contains(&t) {
            // Closest point on the face: signed distance along the face normal.
            let (q_s, q_r) = if ds.is_infinite() { (s, self.r0) } else { (self.s0 + t * ds, self.r0 + t * dr) };
            let distance = (s - q_s) * face_normal.0 + (rho - q_r) * face_normal.1;
            return Some(PairGeometry::against_wall(lift(face_normal.0, face_normal.1), distance, a));
        }
        // Beyond an end: the sphere meets the rim circle.
        let (q_s, q_r) = if t < 0.0 { (self.s0, self.r0) } else { (self.s1, self.r1) };
        let (gs, gr) = (s - q_s, rho - q_r);
        let distance = gs.hypot(gr);
        if distance == 0.0 || (rho == 0.0 && q_r > 0.0) {
            return None;
        }
        Some(PairGeometry::against_wall(lift(gs / distance, gr / distance), distance, a))
    }
}

/// A unit vector perpendicular to the unit vector `v`.
fn any_perpendicular(v: Vector) -> Vector {
    let helper = if v.x.abs() < 0.9 { Vector::x() } else { Vector::y() };
    v.cross(&helper).normalize()
}
