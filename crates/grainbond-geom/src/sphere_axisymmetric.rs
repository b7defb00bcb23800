//! Sphere against an axisymmetric wall (cylinder or truncated cone).
//!
//! Both shapes are a straight segment in the meridian half-plane `(s, rho)` (axial
//! coordinate, distance from the axis), swept about the axis. The closest point of the
//! segment to the sphere centre gives the contact: along the segment's face the distance is
//! signed (a centre pushed through the wall is pushed back to the particles' side); beyond
//! its ends the sphere touches the rim circle. Asked only whether it touches (the contact
//! pass asks that of every particle and wall at every step), a sphere clear of the wall is told
//! apart by squared lengths, without the roots that would measure its gap.

use crate::math::{Real, Vector};
use crate::pair::PairGeometry;
use crate::wall::{Cone, Cylinder, Side};
use std::cmp::Ordering;

/// Pair geometry of a sphere (centre `x`, radius `a`) against a cylinder; `None` only for a
/// centre exactly on the axis beyond a finite cylinder's end.
pub fn sphere_cylinder(x: Vector, a: Real, cylinder: &Cylinder) -> Option<PairGeometry> {
    cylinder_contact(x, a, cylinder, Reach::Any)
}

pub(crate) fn cylinder_contact(x: Vector, a: Real, cylinder: &Cylinder, reach: Reach) -> Option<PairGeometry> {
    let (s0, s1) = cylinder.extent.unwrap_or((Real::NEG_INFINITY, Real::INFINITY));
    let segment = Meridian { s0, r0: cylinder.radius, s1, r1: cylinder.radius };
    segment.contact(x, a, cylinder.origin, cylinder.axis, cylinder.side, reach)
}

/// Pair geometry of a sphere (centre `x`, radius `a`) against a finite truncated cone;
/// `None` only for a centre exactly on the axis beyond the cone's ends.
pub fn sphere_cone(x: Vector, a: Real, cone: &Cone) -> Option<PairGeometry> {
    cone_contact(x, a, cone, Reach::Any)
}

pub(crate) fn cone_contact(x: Vector, a: Real, cone: &Cone, reach: Reach) -> Option<PairGeometry> {
    let segment = Meridian { s0: cone.s0, r0: cone.r0, s1: cone.s1, r1: cone.r1 };
    segment.contact(x, a, cone.origin, cone.axis, cone.side, reach)
}

/// Which contacts are asked for: any, a gap included, or only those that overlap.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Reach {
    Any,
    Touching,
}

/// The margin on squared lengths by which a sphere counts as clear of the wall without its
/// gap measured: far above the rounding of either side, so the answer is that of the gap.
const CLEAR: Real = 1.0 + 1e-9;

/// The wall's generating segment from `(s0, r0)` to `(s1, r1)` in the meridian half-plane.
struct Meridian {
    s0: Real,
    r0: Real,
    s1: Real,
    r1: Real,
}

impl Meridian {
    fn contact(
        &self,
        x: Vector,
        a: Real,
        origin: Vector,
        axis: Vector,
        side: Side,
        reach: Reach,
    ) -> Option<PairGeometry> {
        let p = x - origin;
        let s = p.dot(&axis);
        let radial = p - s * axis;
        if reach == Reach::Touching {
            let rho_squared = radial.norm_squared();
            if self.radially_clear(rho_squared, a, side) || self.axially_clear(s, rho_squared, a, side) {
                return None;
            }
        }
        let rho = radial.norm();
        let lift = |ds: Real, drho: Real| {
            let e_rho = if rho > 0.0 { radial / rho } else { any_perpendicular(axis) };
            ds * axis + drho * e_rho
        };
        let (ds, dr) = (self.s1 - self.s0, self.r1 - self.r0);
        let t = if ds.is_infinite() { 0.5 } else { ((s - self.s0) * ds + (rho - self.r0) * dr) / (ds * ds + dr * dr) };
        if (0.0..=1.0).contains(&t) {
            // Closest point on the face: signed distance along the face normal.
            let (q_s, q_r) = if ds.is_infinite() { (s, self.r0) } else { (self.s0 + t * ds, self.r0 + t * dr) };
            let toward = match side {
                Side::Outside => 1.0,
                Side::Inside => -1.0,
            };
            // The distance times the face's length, `(ds, dr)` turned a quarter.
            let scaled = toward * ((s - q_s) * -dr + (rho - q_r) * ds);
            if reach == Reach::Touching && scaled > 0.0 && scaled * scaled > CLEAR * a * a * (ds * ds + dr * dr) {
                return None;
            }
            // Unit normal of the face in the meridian plane, pointing to the particles' side.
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
            let distance = (s - q_s) * face_normal.0 + (rho - q_r) * face_normal.1;
            return Some(PairGeometry::against_wall(lift(face_normal.0, face_normal.1), distance, a));
        }
        // Beyond an end: the sphere meets the rim circle.
        let (q_s, q_r) = if t < 0.0 { (self.s0, self.r0) } else { (self.s1, self.r1) };
        let (gs, gr) = (s - q_s, rho - q_r);
        if reach == Reach::Touching && gs * gs + gr * gr > CLEAR * a * a {
            return None;
        }
        let distance = gs.hypot(gr);
        if distance == 0.0 || (rho == 0.0 && q_r > 0.0) {
            return None;
        }
        Some(PairGeometry::against_wall(lift(gs / distance, gr / distance), distance, a))
    }
}

impl Meridian {
    /// Whether a sphere at the squared distance `rho_squared` from the axis is farther than
    /// its radius `a` from every radius the wall has, on the particles' side: inside the
    /// narrowest, or outside the widest (where the face or rim nearest it lies at least that
    /// far away, whatever the axial coordinate).
    fn radially_clear(&self, rho_squared: Real, a: Real, side: Side) -> bool {
        match side {
            Side::Inside => {
                let reach = self.r0.min(self.r1) - a;
                reach > 0.0 && rho_squared * CLEAR < reach * reach
            }
            Side::Outside => {
                let reach = self.r0.max(self.r1) + a;
                rho_squared > CLEAR * reach * reach
            }
        }
    }

    /// Whether a sphere at the axial coordinate `s`, beyond an end of the wall by more than
    /// its radius `a`, lies on the particles' side of the line through the face: the rim, or
    /// the face behind which it is not, is then at least that far away.
    fn axially_clear(&self, s: Real, rho_squared: Real, a: Real, side: Side) -> bool {
        // Infinite ends, and NaN, are never beyond.
        if (s - self.s1).max(self.s0 - s).partial_cmp(&(CLEAR * a)) != Some(Ordering::Greater) {
            return false;
        }
        let (ds, dr) = (self.s1 - self.s0, self.r1 - self.r0);
        // The line's radius at `s`, times `ds`; against it, the sphere's distance from the axis.
        let line = (s - self.s0) * dr + self.r0 * ds;
        let rho_ds_squared = rho_squared * ds * ds;
        match side {
            Side::Inside => line > 0.0 && rho_ds_squared * CLEAR < line * line,
            Side::Outside => line <= 0.0 || rho_ds_squared > CLEAR * line * line,
        }
    }
}

/// A unit vector perpendicular to the unit vector `v`.
fn any_perpendicular(v: Vector) -> Vector {
    let helper = if v.x.abs() < 0.9 { Vector::x() } else { Vector::y() };
    v.cross(&helper).normalize()
}
