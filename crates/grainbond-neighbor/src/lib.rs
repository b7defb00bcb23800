//! Neighbour search for polydisperse spheres.
//!
//! A DEM step only needs forces between spheres that touch, but testing all
//! `N(N-1)/2` pairs is hopeless beyond a few thousand particles. This crate
//! finds *candidate pairs*: every pair `(i, j)` whose centres are closer than
//! the sum of the radii plus a gap,
//!
//! ```text
//! |x_i - x_j| < a_i + a_j + cutoff_gap        (strict)
//! ```
//!
//! (see [`within_cutoff`]). Three layers build on each other:
//!
//! * [`brute_force_pairs`] tests every pair. It is `O(N^2)` and exists as the
//!   reference the other searches are tested against.
//! * [`linked_cell_pairs`] (and its allocation-free form [`LinkedCells`])
//!   bins the particles into a grid of cubic cells whose edge is at least the
//!   largest possible reach `2 a_max + cutoff_gap`, so every partner of a
//!   particle lies in its own cell or one of the 26 adjacent ones. The cells
//!   are built by a counting sort of the particles by cell index, which makes
//!   the search `O(N)` for any reasonable packing. The grid spans the
//!   particles' bounding box, and its cells are enlarged when needed so there
//!   are at most [`MAX_CELLS_PER_PARTICLE`] cells per particle, which keeps
//!   memory bounded however far apart the particles are. The search is
//!   single-threaded; it handles a million particles in about a tenth of a
//!   second.
//! * [`VerletList`] keeps the linked-cell pairs within `a_i + a_j + skin` and
//!   reuses them while no particle has moved more than half the skin since
//!   the last build. Two particles that each moved at most `skin / 2` have
//!   approached by at most `skin`, so every pair that overlaps now was within
//!   the skin at the build and is still in the list.
//!
//! [`morton_order`] returns a permutation along a Z-order space-filling
//! curve; reordering particles with it keeps spatial neighbours close in
//! memory, which speeds up both the search and the force loop.
//!
//! # Conventions
//!
//! A pair is `[i, j]` with `i < j`, as `u32` particle indices. Every pair list
//! returned by this crate is sorted lexicographically and free of duplicates,
//! so per-pair history (tangential springs, bonds) can be carried from one
//! list to the next with a sorted merge. Results are deterministic: the same
//! input always gives a bitwise identical list, and the linked-cell search
//! returns exactly the same list as the brute force because both evaluate
//! the same [`within_cutoff`] expression.
//!
//! # Example
//!
//! ```
//! use grainbond_neighbor::{brute_force_pairs, linked_cell_pairs, VerletList};
//! use nalgebra::Vector3;
//!
//! // A row of four touching 1 mm spheres, with one small sphere wedged above.
//! let mut positions: Vec<Vector3<f64>> =
//!     (0..4).map(|i| Vector3::new(2e-3 * i as f64, 0.0, 0.0)).collect();
//! positions.push(Vector3::new(1e-3, 1.2e-3, 0.0));
//! let radii = [1e-3, 1e-3, 1e-3, 1e-3, 0.5e-3];
//!
//! // Pairs within 0.1 mm of contact.
//! let mut pairs = Vec::new();
//! linked_cell_pairs(&positions, &radii, 0.1e-3, &mut pairs);
//! assert_eq!(pairs, [[0, 1], [0, 4], [1, 2], [1, 4], [2, 3]]);
//! assert_eq!(pairs, brute_force_pairs(&positions, &radii, 0.1e-3));
//!
//! // A Verlet list with a 0.2 mm skin is reused while displacements are small.
//! let mut verlet = VerletList::new(0.2e-3);
//! assert!(verlet.update(&positions, &radii)); // first call builds
//! positions[4].y -= 0.05e-3;
//! assert!(!verlet.update(&positions, &radii)); // moved less than skin / 2
//! positions[4].y -= 0.1e-3;
//! assert!(verlet.update(&positions, &radii)); // now 0.15 mm > 0.1 mm: rebuild
//! assert_eq!(verlet.rebuild_count(), 2);
//! assert!(verlet.pairs().contains(&[0, 4]));
//! ```

// A panic is no answer to bad input: errors are returned, and the few invariants left
// carry their reason (`#[expect(clippy::expect_used, reason = ...)]`).
#![deny(clippy::unwrap_used, clippy::expect_used)]
// No unsafe code here: the SIMD and prefetch intrinsics live in grainbond-geom.
#![forbid(unsafe_code)]

mod brute_force;
mod criterion;
mod linked_cells;
mod verlet;

pub use brute_force::brute_force_pairs;
pub use criterion::within_cutoff;
pub use linked_cells::{LinkedCells, MAX_CELLS_PER_PARTICLE, linked_cell_pairs};
// The order is a pure function of the positions, so it lives in `grainbond-geom` (where the
// scene's generators take it from); re-exported where it always was.
pub use grainbond_geom::morton_order;
pub use verlet::VerletList;
