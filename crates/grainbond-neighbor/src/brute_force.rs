//! The `O(N^2)` reference search.

use crate::criterion::within_cutoff;
use nalgebra::Vector3;

/// Every pair `[i, j]`, `i < j`, with `|x_i - x_j| < a_i + a_j + cutoff_gap`,
/// sorted lexicographically.
///
/// Tests all `N(N-1)/2` pairs, so it is only meant as a reference for the
/// fast searches and for very small systems.
///
/// # Panics
/// If `radii.len() != positions.len()` or there are more than `u32::MAX`
/// particles.
pub fn brute_force_pairs(positions: &[Vector3<f64>], radii: &[f64], cutoff_gap: f64) -> Vec<[u32; 2]> {
    assert_eq!(positions.len(), radii.len(), "one radius per position");
    assert!(u32::try_from(positions.len()).is_ok(), "particle indices must fit in u32");
    let mut pairs = Vec::new();
    for (i, (x_i, &a_i)) in positions.iter().zip(radii).enumerate() {
        for (j, (x_j, &a_j)) in positions.iter().zip(radii).enumerate().skip(i + 1) {
            if within_cutoff(x_i, x_j, a_i, a_j, cutoff_gap) {
                pairs.push([i as u32, j as u32]);
            }
        }
    }
    pairs
}
