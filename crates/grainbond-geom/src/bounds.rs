//! Axis-aligned bounding box of a point set, and the frame a grid over it is laid in: what the
//! Morton order here and the linked cells of `grainbond-neighbor` both lay their cells over.

use nalgebra::Vector3;

/// Smallest box `(lo, hi)` containing every position whose coordinates are all finite, or
/// `None` when there is none.
///
/// A position with a NaN or infinite coordinate is left out where it would make the box (and a
/// grid over it) infinite or NaN; a grid over the box clamps such a position into one of its
/// cells. A NaN coordinate that leaves the first fold's box finite is not caught: nalgebra's
/// `sup` takes the NaN, which the next position's coordinate then replaces, so that box need
/// not hold every finite position (a grid over it still clamps each into a cell).
///
/// ```
/// use grainbond_geom::bounds::bounding_box;
/// use nalgebra::Vector3;
/// let points = [Vector3::new(1.0, -2.0, 0.0), Vector3::new(-1.0, 3.0, 0.5)];
/// assert_eq!(bounding_box(&points), Some((Vector3::new(-1.0, -2.0, 0.0), Vector3::new(1.0, 3.0, 0.5))));
/// let last_nan = [points[0], points[1], Vector3::new(f64::NAN, 0.0, 0.0)];
/// assert_eq!(bounding_box(&last_nan), bounding_box(&points));
/// assert_eq!(bounding_box(&[]), None);
/// ```
pub fn bounding_box(positions: &[Vector3<f64>]) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let first = *positions.first()?;
    let span = |(lo, hi): (Vector3<f64>, Vector3<f64>), p: &Vector3<f64>| (lo.inf(p), hi.sup(p));
    let (lo, hi) = positions.iter().fold((first, first), span);
    if lo.iter().chain(hi.iter()).all(|c| c.is_finite()) {
        return Some((lo, hi));
    }
    let mut finite = positions.iter().filter(|p| p.iter().all(|c| c.is_finite()));
    let first = *finite.next()?;
    Some(finite.fold((first, first), span))
}

/// The factor a grid over the box `(lo, hi)` scales coordinates by, so that differences of
/// scaled coordinates stay finite: 1 (coordinates as they are) for a box spanning less than
/// `f64::MAX` along every axis, 1/2 for one of finite corners spanning more. Halving is exact
/// (but for subnormal numbers), so the grid keeps its geometry.
///
/// ```
/// use grainbond_geom::bounds::frame_scale;
/// use nalgebra::Vector3;
/// assert_eq!(frame_scale(&Vector3::zeros(), &Vector3::repeat(1.0)), 1.0);
/// assert_eq!(frame_scale(&Vector3::repeat(-f64::MAX), &Vector3::repeat(f64::MAX)), 0.5);
/// ```
pub fn frame_scale(lo: &Vector3<f64>, hi: &Vector3<f64>) -> f64 {
    if (hi - lo).iter().all(|e| e.is_finite()) { 1.0 } else { 0.5 }
}
