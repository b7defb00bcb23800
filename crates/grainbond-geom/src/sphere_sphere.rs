//! Sphere-sphere pair geometry.

use crate::math::{Real, Vector};
use crate::pair::PairGeometry;

/// Pair geometry of sphere `i` (centre `x_i`, radius `a_i`) and sphere `j`.
///
/// Returns `None` only when the centres coincide, where no normal is defined. The pair is
/// returned whether or not it overlaps: bonds act across gaps too; callers test `overlap`.
#[inline]
pub fn sphere_sphere(x_i: Vector, a_i: Real, x_j: Vector, a_j: Real) -> Option<PairGeometry> {
    let d = x_i - x_j;
    let distance = d.norm();
    if distance <= 0.0 {
        return None;
    }
    Some(PairGeometry::between_spheres(d / distance, distance, a_i, a_j))
}
