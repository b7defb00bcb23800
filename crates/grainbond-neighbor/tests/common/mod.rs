//! Configurations shared by the integration tests.

#![allow(dead_code)] // each test binary uses a different subset

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

pub fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

/// `n` spheres with radii uniform in `[r, 3r]` (size ratio 3) at uniformly
/// random positions in a box of edges `aspect * side`, where `side` is chosen
/// so the solid volume fraction is `phi` (above ~0.6 they must overlap).
pub fn random_spheres(seed: u64, n: usize, r: f64, phi: f64, aspect: [f64; 3]) -> (Vec<Vector3<f64>>, Vec<f64>) {
    let mut rng = rng(seed);
    let radii: Vec<f64> = (0..n).map(|_| rng.random_range(r..=3.0 * r)).collect();
    let solid: f64 = radii.iter().map(|a| 4.0 / 3.0 * std::f64::consts::PI * a.powi(3)).sum();
    let side = (solid / phi / aspect.iter().product::<f64>()).cbrt();
    let positions = (0..n).map(|_| Vector3::from_fn(|k, _| rng.random_range(0.0..aspect[k] * side))).collect();
    (positions, radii)
}

/// Simple-cubic lattice of `n^3` points with the given spacing, `x` fastest.
pub fn lattice(n: usize, spacing: f64) -> Vec<Vector3<f64>> {
    let mut points = Vec::with_capacity(n * n * n);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                points.push(Vector3::new(x as f64, y as f64, z as f64) * spacing);
            }
        }
    }
    points
}

/// Panics unless the list is strictly increasing with `i < j` in every pair.
pub fn assert_sorted_pairs(pairs: &[[u32; 2]]) {
    assert!(pairs.iter().all(|[i, j]| i < j), "every pair must have i < j");
    assert!(pairs.windows(2).all(|w| w[0] < w[1]), "pairs must be sorted and unique");
}
