//! Pins the searches on extreme inputs: nothing panics or allocates more than a few cells a
//! particle, and the linked cells still agree with the brute force, for coordinates spread over
//! 1e15 m and beyond `f64::MAX`, a few particles 30 m apart, NaN and infinite positions, NaN,
//! zero and huge radii, non-finite gaps, and a Verlet skin whose square overflows.

mod common;

use common::random_spheres;
use grainbond_neighbor::{LinkedCells, MAX_CELLS_PER_PARTICLE, VerletList, brute_force_pairs, morton_order};
use nalgebra::Vector3;

/// The linked-cell pairs, checked against the brute force and the grid's size.
fn pairs(positions: &[Vector3<f64>], radii: &[f64], gap: f64) -> Vec<[u32; 2]> {
    let mut cells = LinkedCells::new();
    let mut out = Vec::new();
    cells.find_pairs(positions, radii, gap, &mut out);
    assert_eq!(out, brute_force_pairs(positions, radii, gap), "linked cells against brute force");
    let bound = (MAX_CELLS_PER_PARTICLE * positions.len()).max(64);
    assert!(cells.cell_count() <= bound, "{} cells for {} particles", cells.cell_count(), positions.len());
    out
}

#[test]
fn coordinates_spread_over_1e15_m_and_beyond_f64_max() {
    let radii = [1.0, 1.0, 1.0, 1.0];
    let spread = [
        Vector3::new(-5e14, 0.0, 0.0),
        Vector3::new(-5e14 + 1.5, 0.0, 0.0),
        Vector3::zeros(),
        Vector3::new(5e14, 1e14, -3e14),
    ];
    assert_eq!(pairs(&spread, &radii, 0.0), [[0, 1]]);
    // Finite corners whose difference overflows: the grid is laid in a halved frame.
    let huge = [Vector3::new(-1.7e308, 0.0, 0.0), Vector3::new(1.7e308, 0.0, 0.0), Vector3::new(1.7e308, 1.0, 0.0)];
    assert_eq!(pairs(&huge, &radii[..3], 0.0), [[1, 2]]);
    assert_eq!(morton_order(&huge, 1.0).len(), 3);
}

#[test]
fn a_few_particles_30_m_apart() {
    let positions: Vec<_> = (0..5).map(|k| Vector3::new(30.0 * k as f64, 0.0, 0.0)).collect();
    let radii = [2e-3; 5];
    assert!(pairs(&positions, &radii, 1e-4).is_empty());
    let mut verlet = VerletList::new(4e-4);
    assert!(verlet.update(&positions, &radii));
    assert!(verlet.pairs().is_empty());
}

#[test]
fn non_finite_positions_never_pair_and_do_not_disturb_the_others() {
    let (mut positions, radii) = random_spheres(3, 400, 1.0, 0.4, [1.0; 3]);
    positions[7] = Vector3::new(f64::NAN, 0.0, 0.0);
    positions[11] = Vector3::new(0.0, f64::INFINITY, 0.0);
    positions[19] = Vector3::repeat(f64::NEG_INFINITY);
    positions[23] = Vector3::repeat(f64::NAN);
    let found = pairs(&positions, &radii, 0.1);
    assert!(found.len() > 200, "{} pairs", found.len());
    assert!(found.iter().flatten().all(|i| ![7, 11, 19, 23].contains(i)));
    // Not one finite position.
    assert!(pairs(&[Vector3::repeat(f64::NAN), Vector3::repeat(f64::INFINITY)], &[1.0, 1.0], 0.0).is_empty());
    assert_eq!(morton_order(&[Vector3::repeat(f64::NAN), Vector3::zeros()], 1.0), [1, 0]);
}

#[test]
fn nan_zero_and_huge_radii_and_non_finite_gaps() {
    let positions = [Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0), Vector3::new(5.0, 0.0, 0.0)];
    assert!(pairs(&positions, &[f64::NAN; 3], 1.0).is_empty());
    assert_eq!(pairs(&positions, &[0.6, f64::NAN, 0.6], 0.0), Vec::<[u32; 2]>::new());
    assert!(pairs(&positions, &[0.0; 3], 0.0).is_empty());
    // One huge sphere reaches every other (whose reach squared overflows), the small ones not
    // each other.
    assert_eq!(pairs(&positions, &[1e300, 0.1, 0.1], 0.0), [[0, 1], [0, 2]]);
    assert_eq!(pairs(&positions, &[f64::INFINITY, 0.1, 0.1], 0.0), [[0, 1], [0, 2]]);
    assert!(pairs(&positions, &[0.6; 3], f64::NAN).is_empty());
    assert_eq!(pairs(&positions, &[0.6; 3], f64::INFINITY).len(), 3);
    assert!(pairs(&positions, &[0.6; 3], f64::NEG_INFINITY).is_empty());
}

#[test]
fn a_skin_whose_square_overflows_still_builds_once() {
    let positions = [Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)];
    let radii = [0.1, 0.1];
    let mut verlet = VerletList::new(1e300);
    assert!(verlet.update(&positions, &radii), "the first update builds");
    assert_eq!(verlet.pairs(), [[0, 1]]);
    assert!(!verlet.update(&[Vector3::zeros(), Vector3::new(1e10, 0.0, 0.0)], &radii));
    assert_eq!(verlet.rebuild_count(), 1);
}
