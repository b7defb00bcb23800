//! The pair criterion shared by every search.

use nalgebra::Vector3;

/// Whether spheres `i` and `j` are a candidate pair:
/// `|x_i - x_j| < a_i + a_j + cutoff_gap`, strictly.
///
/// The comparison is done on squared distances (no square root), and a
/// non-positive reach `a_i + a_j + cutoff_gap` never matches. Every search in
/// this crate calls this one function with the lower index first, so they
/// agree bit for bit even for pairs sitting exactly on the cutoff.
#[inline]
pub fn within_cutoff(x_i: &Vector3<f64>, x_j: &Vector3<f64>, a_i: f64, a_j: f64, cutoff_gap: f64) -> bool {
    let reach = a_i + a_j + cutoff_gap;
    reach > 0.0 && (x_i - x_j).norm_squared() < reach * reach
}
