//! Sphere-sphere pair geometry.

use crate::math::{Real, Vector};
use crate::pair::PairGeometry;

/// Pair geometry of sphere `i` (centre `x_i`, radius `a_i`) and sphere `j`.
///
/// Returns `None` only when the centres coincide, where no normal is defined. The pair is
/// returned whether or not it overlaps: bonds act across gaps too; callers test `overlap`.
#[inline(always)]
pub fn sphere_sphere(x_i: Vector, a_i: Real, x_j: Vector, a_j: Real) -> Option<PairGeometry> {
    let d = x_i - x_j;
    let distance = d.norm();
    if distance <= 0.0 {
        return None;
    }
    Some(PairGeometry::between_spheres(d / distance, distance, a_i, a_j))
}

/// [`sphere_sphere`] of a pair that overlaps, `None` for any other. The overlap is tested on
/// squared lengths, `|d|^2 < (a_i + a_j)^2`, before the distance, the normal and the radii are
/// formed, which most candidate pairs of a neighbour list never need (docs/decisions.md).
#[inline(always)]
pub fn touching_spheres(x_i: Vector, a_i: Real, x_j: Vector, a_j: Real) -> Option<PairGeometry> {
    let d = x_i - x_j;
    let distance_squared = d.norm_squared();
    if overlaps(distance_squared, a_i + a_j) {
        let distance = distance_squared.sqrt();
        Some(PairGeometry::between_spheres(d / distance, distance, a_i, a_j))
    } else {
        None
    }
}

/// Whether two spheres overlap (the test of [`touching_spheres`], which nothing else needs to
/// have formed): `|x_i - x_j|^2 < (a_i + a_j)^2`, centres apart.
#[inline(always)]
pub fn spheres_touch(x_i: Vector, a_i: Real, x_j: Vector, a_j: Real) -> bool {
    overlaps((x_i - x_j).norm_squared(), a_i + a_j)
}

#[inline(always)]
fn overlaps(distance_squared: Real, reach: Real) -> bool {
    distance_squared < reach * reach && distance_squared > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn touching_spheres_is_sphere_sphere_for_overlapping_pairs_only() {
        let (a_i, a_j) = (2e-3, 1.5e-3);
        let x_j = Vector::new(0.1, -0.2, 0.3);
        let direction = Vector::new(1.0, 2.0, -2.0) / 3.0;
        for gap in [-1e-5, -1e-12, 0.0, 1e-12, 1e-5] {
            let x_i = x_j + direction * (a_i + a_j + gap);
            let general = sphere_sphere(x_i, a_i, x_j, a_j).unwrap();
            let touching = touching_spheres(x_i, a_i, x_j, a_j);
            assert_eq!(touching, (general.overlap > 0.0).then_some(general), "gap {gap}");
            assert_eq!(spheres_touch(x_i, a_i, x_j, a_j), touching.is_some(), "gap {gap}");
            assert!((general.normal - direction).norm() < 1e-12);
        }
        assert_eq!(touching_spheres(x_j, a_i, x_j, a_j), None, "coincident centres have no normal");
    }
}
