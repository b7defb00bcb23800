//! Pins the linked-cell search on degenerate inputs: no or one particle, all
//! particles in a single cell, particles very far apart (the grid stays
//! small), negative coordinates, zero reach, buffer reuse without
//! reallocation, determinism, and the exact pair count of a lattice.

mod common;

use common::{assert_sorted_pairs, lattice, random_spheres};
use grainbond_neighbor::{LinkedCells, MAX_CELLS_PER_PARTICLE, brute_force_pairs, linked_cell_pairs};
use nalgebra::Vector3;

#[test]
fn no_and_one_particle_give_no_pairs_and_clear_out() {
    let mut out = vec![[7, 9]];
    linked_cell_pairs(&[], &[], 0.1, &mut out);
    assert!(out.is_empty());
    assert!(brute_force_pairs(&[], &[], 0.1).is_empty());

    out.push([7, 9]);
    linked_cell_pairs(&[Vector3::new(-1.0, 2.0, 3.0)], &[0.5], 0.1, &mut out);
    assert!(out.is_empty());
}

#[test]
fn all_particles_in_one_cell() {
    // 50 unit spheres inside a 0.5 cube: every pair overlaps.
    let (positions, _) = random_spheres(3, 50, 1.0, 1.0, [1.0; 3]);
    let side = positions.iter().map(|x| x.max()).fold(0.0, f64::max);
    let positions: Vec<_> = positions.iter().map(|x| x * (0.5 / side)).collect();
    let radii = vec![1.0; 50];
    let mut cells = LinkedCells::new();
    let mut pairs = Vec::new();
    cells.find_pairs(&positions, &radii, 0.0, &mut pairs);
    assert_eq!(cells.cell_count(), 1);
    assert_eq!(pairs.len(), 50 * 49 / 2);
    assert_eq!(pairs, brute_force_pairs(&positions, &radii, 0.0));
}

#[test]
fn particles_far_apart_keep_the_grid_small() {
    let radii = [1e-3, 1e-3, 1e-3];
    let positions = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.5e-3, 0.0, 0.0), Vector3::new(1e12, -1e12, 1e12)];
    let mut cells = LinkedCells::new();
    let mut pairs = Vec::new();
    cells.find_pairs(&positions, &radii, 0.0, &mut pairs);
    assert_eq!(pairs, [[0, 1]]);
    assert!(cells.cell_count() <= 64, "{} cells", cells.cell_count());

    cells.find_pairs(&positions[1..], &radii[1..], 0.0, &mut pairs);
    assert!(pairs.is_empty());
    assert!(cells.cell_count() <= 64, "{} cells", cells.cell_count());
}

#[test]
fn cell_count_is_capped_per_particle() {
    let (positions, radii) = random_spheres(5, 5000, 1e-3, 1e-6, [1.0; 3]);
    let mut cells = LinkedCells::new();
    let mut pairs = Vec::new();
    cells.find_pairs(&positions, &radii, 0.0, &mut pairs);
    assert!(cells.cell_count() <= MAX_CELLS_PER_PARTICLE * positions.len());
    // The cap should not make the grid much coarser than it has to be.
    assert!(cells.cell_count() > positions.len() / 2, "{} cells", cells.cell_count());
}

#[test]
fn negative_coordinates() {
    let (positions, radii) = random_spheres(11, 600, 1.0, 0.3, [1.0; 3]);
    let shift = Vector3::new(-1e3, -5e2, -2e3);
    let shifted: Vec<_> = positions.iter().map(|x| x + shift).collect();
    assert!(shifted.iter().all(|x| x.max() < 0.0));
    let mut pairs = Vec::new();
    linked_cell_pairs(&shifted, &radii, 0.2, &mut pairs);
    assert!(pairs.len() > 300, "{} pairs", pairs.len());
    assert_eq!(pairs, brute_force_pairs(&shifted, &radii, 0.2));
}

#[test]
fn zero_reach_gives_no_pairs_even_for_coincident_points() {
    let positions = vec![Vector3::zeros(); 4];
    let mut pairs = vec![[0, 1]];
    linked_cell_pairs(&positions, &[0.0; 4], 0.0, &mut pairs);
    assert!(pairs.is_empty());
    assert!(brute_force_pairs(&positions, &[0.0; 4], 0.0).is_empty());
    // The same points with a positive gap all pair up.
    linked_cell_pairs(&positions, &[0.0; 4], 1e-9, &mut pairs);
    assert_eq!(pairs, [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]);
}

#[test]
fn reuses_buffers_and_is_deterministic() {
    let (big, big_radii) = random_spheres(1, 2000, 1.0, 0.5, [1.0; 3]);
    let (small, small_radii) = random_spheres(2, 300, 1.0, 0.5, [2.0, 1.0, 0.5]);
    let mut cells = LinkedCells::new();
    let mut first = Vec::new();
    cells.find_pairs(&big, &big_radii, 0.1, &mut first);
    assert_sorted_pairs(&first);

    let mut out = Vec::new();
    cells.find_pairs(&big, &big_radii, 0.1, &mut out);
    let buffer = out.as_ptr();
    // Smaller system in between: stale buffer contents must not leak.
    cells.find_pairs(&small, &small_radii, 0.1, &mut out);
    assert_eq!(out, brute_force_pairs(&small, &small_radii, 0.1));
    cells.find_pairs(&big, &big_radii, 0.1, &mut out);
    assert_eq!(out.as_ptr(), buffer, "warmed-up output must not reallocate");
    assert_eq!(out, first);

    let mut one_shot = Vec::new();
    linked_cell_pairs(&big, &big_radii, 0.1, &mut one_shot);
    assert_eq!(one_shot, first);
}

#[test]
fn lattice_pair_count() {
    // Touching 4 mm spheres on a 30^3 simple-cubic lattice, 0.4 mm gap: only
    // the 6 face neighbours are within reach (the diagonal is 5.66 mm).
    let n = 30;
    let positions = lattice(n, 4e-3);
    let radii = vec![2e-3; positions.len()];
    let mut pairs = Vec::new();
    linked_cell_pairs(&positions, &radii, 0.4e-3, &mut pairs);
    assert_eq!(pairs.len(), 3 * n * n * (n - 1));
    assert_sorted_pairs(&pairs);
    assert!(pairs.iter().all(|&[i, j]| [1, n, n * n].contains(&((j - i) as usize))));
}

#[test]
#[should_panic(expected = "one radius per position")]
fn mismatched_radii_panic() {
    linked_cell_pairs(&[Vector3::zeros(); 3], &[1.0; 2], 0.0, &mut Vec::new());
}
