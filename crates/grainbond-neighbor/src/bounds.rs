//! Axis-aligned bounding box of a point set, and the frame a grid over it is laid in.

use nalgebra::Vector3;

/// Smallest box `(lo, hi)` containing every position whose coordinates are all finite, or
/// `None` when there is none.
///
/// A position with a NaN or infinite coordinate is left out: no pair criterion matches it
/// ([`within_cutoff`](crate::within_cutoff) compares with `<`), and the searches clamp what
/// lies outside the box into its grid, so such a particle may be binned anywhere.
pub(crate) fn bounding_box(positions: &[Vector3<f64>]) -> Option<(Vector3<f64>, Vector3<f64>)> {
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
pub(crate) fn frame_scale(lo: &Vector3<f64>, hi: &Vector3<f64>) -> f64 {
    if (hi - lo).iter().all(|e| e.is_finite()) { 1.0 } else { 0.5 }
}
