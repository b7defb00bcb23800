//! Pins `morton_order`: it is a permutation, deterministic with ties broken
//! by index, follows the documented bit convention (`x` lowest) on a 2×2×2
//! block, stays monotone along a line even when the cell must be enlarged,
//! and brings lattice neighbours close in the order: on a shuffled 32^3
//! lattice, most neighbour pairs end up fewer than 64 ranks apart, while in
//! the shuffled order almost none are.

mod common;

use common::{lattice, random_spheres, rng};
use grainbond_neighbor::morton_order;
use nalgebra::Vector3;
use rand::seq::SliceRandom;

fn is_permutation(order: &[u32]) -> bool {
    let mut sorted = order.to_vec();
    sorted.sort_unstable();
    sorted.iter().enumerate().all(|(k, &i)| k == i as usize)
}

#[test]
fn permutation_and_deterministic() {
    assert!(morton_order(&[], 1.0).is_empty());
    let (positions, _) = random_spheres(9, 3000, 1.0, 0.2, [3.0, 1.0, 1.0 / 3.0]);
    let order = morton_order(&positions, 2.0);
    assert!(is_permutation(&order));
    assert_eq!(order, morton_order(&positions, 2.0));
}

#[test]
fn ties_are_broken_by_index() {
    let mut positions = vec![Vector3::new(0.3, 0.2, 0.1); 5];
    positions.extend((0..5).map(|i| Vector3::new(0.1 * i as f64, 0.0, 0.0)));
    // One cell holds everything: the order is the identity.
    assert_eq!(morton_order(&positions, 10.0), (0..10).collect::<Vec<u32>>());
}

#[test]
fn z_order_of_a_2x2x2_block() {
    let corners = lattice(2, 1.0); // x fastest: already in Morton order
    let mut shuffled: Vec<usize> = (0..8).collect();
    shuffled.shuffle(&mut rng(1));
    let positions: Vec<_> = shuffled.iter().map(|&c| corners[c]).collect();
    let order = morton_order(&positions, 1.0);
    let visited: Vec<_> = order.iter().map(|&i| positions[i as usize]).collect();
    assert_eq!(visited, corners);
}

#[test]
fn huge_extent_enlarges_the_cell() {
    let mut xs: Vec<f64> = (0..100).map(|k| 1e12 * k as f64).collect();
    xs.shuffle(&mut rng(2));
    let positions: Vec<_> = xs.iter().map(|&x| Vector3::new(x, 0.0, 0.0)).collect();
    let order = morton_order(&positions, 1e-6);
    let visited: Vec<f64> = order.iter().map(|&i| xs[i as usize]).collect();
    assert!(visited.windows(2).all(|w| w[0] < w[1]), "not monotone along x");
}

#[test]
fn lattice_neighbours_end_up_close() {
    let n = 32;
    let mut cells: Vec<usize> = (0..n * n * n).collect();
    cells.shuffle(&mut rng(3));
    // Particle p sits on lattice cell cells[p]; particle_at inverts that.
    let sites = lattice(n, 1.0);
    let positions: Vec<_> = cells.iter().map(|&c| sites[c]).collect();
    let mut particle_at = vec![0; cells.len()];
    for (p, &c) in cells.iter().enumerate() {
        particle_at[c] = p;
    }
    let mut neighbour_pairs = Vec::new();
    for c in 0..cells.len() {
        let (x, y, z) = (c % n, c / n % n, c / (n * n));
        for (inside, stride) in [(x + 1 < n, 1), (y + 1 < n, n), (z + 1 < n, n * n)] {
            if inside {
                neighbour_pairs.push((particle_at[c], particle_at[c + stride]));
            }
        }
    }
    assert_eq!(neighbour_pairs.len(), 3 * n * n * (n - 1));

    let order = morton_order(&positions, 1.0);
    let mut rank = vec![0; order.len()];
    for (k, &p) in order.iter().enumerate() {
        rank[p as usize] = k;
    }
    // (mean |rank difference|, fraction of pairs under 64 ranks apart)
    let spread = |rank: &dyn Fn(usize) -> usize| {
        let gaps: Vec<usize> = neighbour_pairs.iter().map(|&(p, q)| rank(p).abs_diff(rank(q))).collect();
        let close = gaps.iter().filter(|&&g| g < 64).count();
        let len = gaps.len() as f64;
        (gaps.iter().sum::<usize>() as f64 / len, close as f64 / len)
    };
    let (morton_mean, morton_close) = spread(&|p| rank[p]);
    let (shuffled_mean, shuffled_close) = spread(&|p| p);
    assert!(morton_close > 0.6, "Morton: only {morton_close} of neighbours close");
    assert!(shuffled_close < 0.05, "shuffled: {shuffled_close} of neighbours close");
    assert!(morton_mean * 10.0 < shuffled_mean, "mean rank gap {morton_mean} vs {shuffled_mean}");
}
