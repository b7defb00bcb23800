//! Axis-aligned bounding box of a point set.

use nalgebra::Vector3;

/// Smallest box `(lo, hi)` containing every position, or `None` when empty.
///
/// # Panics
/// If a coordinate is not finite or the extent overflows `f64`: no grid can
/// be laid over such a set.
pub(crate) fn bounding_box(positions: &[Vector3<f64>]) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let first = *positions.first()?;
    let (lo, hi) = positions.iter().fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    assert!((hi - lo).iter().all(|e| e.is_finite()), "positions must be finite and span less than f64::MAX");
    Some((lo, hi))
}
