//! Pins that the linked-cell search returns exactly the brute-force pair list
//! (same pairs, same order) on random polydisperse configurations: several
//! seeds, radii uniform in `[r, 3r]`, volume fractions from a dilute gas
//! (where the cell cap enlarges the cells) to heavily overlapping, cubic,
//! slab and rod shaped boxes, clustered particles far apart, and cutoff gaps
//! including zero and a negative one.

mod common;

use common::{assert_sorted_pairs, random_spheres, rng};
use grainbond_neighbor::{LinkedCells, brute_force_pairs, linked_cell_pairs};
use nalgebra::Vector3;
use rand::Rng;

const R: f64 = 1.0e-3;
const GAPS: [f64; 4] = [0.0, 0.3 * R, 2.0 * R, -0.5 * R];

#[test]
fn random_boxes_match_brute_force() {
    let mut total_pairs = 0;
    for seed in 1..=4 {
        for phi in [1e-5, 0.01, 0.1, 0.4, 1.5] {
            for aspect in [[1.0; 3], [4.0, 4.0, 0.0625], [20.0, 0.2, 0.25]] {
                let (positions, radii) = random_spheres(seed, 700, R, phi, aspect);
                for gap in GAPS {
                    let expected = brute_force_pairs(&positions, &radii, gap);
                    let mut pairs = Vec::new();
                    linked_cell_pairs(&positions, &radii, gap, &mut pairs);
                    assert_eq!(pairs, expected, "seed {seed}, phi {phi}, aspect {aspect:?}, gap {gap}");
                    assert_sorted_pairs(&pairs);
                    total_pairs += pairs.len();
                }
            }
        }
    }
    // Guard against a vacuous pass: the dense cases must produce many pairs.
    assert!(total_pairs > 100_000, "only {total_pairs} pairs in total");
}

#[test]
fn far_apart_clusters_match_brute_force() {
    // Four dense clusters 10 m apart: the cell cap forces cells far larger
    // than the reach, so each cluster falls into one or two cells.
    let mut rng = rng(7);
    let mut positions = Vec::new();
    let mut radii = Vec::new();
    for centre in [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, -10.0, 10.0], [10.0, 10.0, 10.0]] {
        for _ in 0..200 {
            let offset = Vector3::from_fn(|_, _| rng.random_range(-0.02..0.02));
            positions.push(Vector3::from(centre) + offset);
            radii.push(rng.random_range(R..=3.0 * R));
        }
    }
    let mut cells = LinkedCells::new();
    let mut pairs = Vec::new();
    for gap in GAPS {
        cells.find_pairs(&positions, &radii, gap, &mut pairs);
        assert_eq!(pairs, brute_force_pairs(&positions, &radii, gap), "gap {gap}");
        assert!(!pairs.is_empty());
        assert!(cells.cell_count() <= 2 * positions.len());
        assert!(cells.cell_size() > 50.0 * (6.0 * R + gap));
    }
}
