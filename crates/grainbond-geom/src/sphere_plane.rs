//! Sphere-plane pair geometry.

use crate::math::{Real, Vector};
use crate::pair::PairGeometry;
use crate::wall::Plane;

/// Pair geometry of a sphere (centre `x`, radius `a`) against an infinite plane. The overlap
/// is `a` minus the signed distance of the centre from the plane, so a sphere pushed through
/// the plane is still pushed back to its own side.
pub fn sphere_plane(x: Vector, a: Real, plane: &Plane) -> PairGeometry {
    let distance = (x - plane.point).dot(&plane.normal);
    PairGeometry::against_wall(plane.normal, distance, a)
}
