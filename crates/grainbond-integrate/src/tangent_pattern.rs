//! Where a tangent stiffness may be nonzero, and faer's symbolic Cholesky analysis of that
//! pattern (the fill-reducing ordering and the factor's structure), done once for every matrix
//! that fits it.
//!
//! A pattern is the lower triangle of whole 6x6 blocks: those on the diagonal and those of the
//! pairs of particles it couples. Fitted to more pairs than touch now (every pair within some
//! gap, the bonds), it holds the tangent of a network whose contacts close and open, as long
//! as no particle meets one it was not near: the symbolic analysis, about as costly as the
//! numeric factorisation, is then done once for a run of tangents rather than for each.
//! The entries of a matrix are summed into it in the order they were added, and the analysis
//! depends on the blocks alone, so equal patterns give bitwise equal factors.

use crate::NetworkStiffness;
use faer::Side;
use faer::sparse::linalg::solvers::SymbolicLlt;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use grainbond_geom::math::Real;
use std::sync::OnceLock;

/// Which blocks of a tangent may be nonzero (module docs).
///
/// ```
/// use grainbond_geom::sphere_sphere;
/// use grainbond_geom::math::Vector;
/// use grainbond_integrate::{Interaction, NetworkStiffness, SpringConstants, Tangent, TangentPattern};
///
/// // Three free beads in a row, the first on a spring to a wall: the pattern of the wall's
/// // spring and the pairs (0, 1) and (1, 2) holds the tangent of the wall and the pair (0, 1)
/// // alone, bead 2 held by a spring to its place, and solves it as that tangent's own does.
/// let (a, k) = (2e-3, 2e5);
/// let x = |i: usize| Vector::new(0.0, 0.0, 2.0 * a * i as f64);
/// let springs = SpringConstants { normal: k, tangential: k, rolling: k, torsion: k };
/// let link = |i: usize, j: Option<usize>| {
///     let partner = j.map_or(Vector::new(0.0, 0.0, -2.0 * a), x);
///     Interaction { i, j, springs, geometry: sphere_sphere(x(i), a, partner, a).unwrap() }
/// };
/// let mut stiffness = NetworkStiffness::tangent(&[true; 3]);
/// stiffness.add(&link(0, None));
/// stiffness.add(&link(1, Some(0)));
/// stiffness.add_to_diagonal(2, k, k);
/// let mut pattern = TangentPattern::new(&stiffness, &[(1, 2)]);
/// let unwidened = pattern.clone();
/// let r: Vec<f64> = (0..18).map(|d| d as f64).collect();
/// let fitted = Tangent::factorize_in(&stiffness, &mut pattern).unwrap().solve(&r);
/// let own = Tangent::factorize(&stiffness).unwrap().solve(&r);
/// assert!(fitted.iter().zip(&own).all(|(f, o)| (f - o).abs() <= 1e-12 * o.abs()));
/// assert!(pattern.has_blocks_of(&unwidened));
///
/// // A tangent that couples (0, 2) does not fit: the pattern is widened for it.
/// stiffness.add(&link(2, Some(0)));
/// Tangent::factorize_in(&stiffness, &mut pattern).unwrap();
/// assert!(!pattern.has_blocks_of(&unwidened));
/// ```
#[derive(Clone, Debug)]
pub struct TangentPattern {
    /// The blocks `(column, row)` in units of six degrees of freedom, `row >= column`, sorted:
    /// every diagonal one and those of the coupled pairs.
    blocks: Vec<(usize, usize)>,
    /// The lower triangle, column by column, rows increasing.
    structure: SymbolicSparseColMat<usize>,
    /// faer's symbolic analysis, made when a matrix is first factorised in the pattern.
    analysis: OnceLock<Option<SymbolicLlt<usize>>>,
}

impl TangentPattern {
    /// The pattern of the blocks `stiffness` fills and of those of the particle pairs `near`
    /// (a pair with a particle that has no degrees of freedom adds nothing).
    pub fn new(stiffness: &NetworkStiffness, near: &[(usize, usize)]) -> Self {
        let block = |dof: usize| dof / 6;
        let filled = stiffness.entries().iter().map(|e| (block(e.col), block(e.row)));
        let pairs =
            near.iter().filter_map(|&(i, j)| Some((block(stiffness.first_dof(i)?), block(stiffness.first_dof(j)?))));
        let diagonal = (0..stiffness.dimension() / 6).map(|b| (b, b));
        let blocks = filled.chain(pairs).chain(diagonal).map(|(c, r)| (c.min(r), c.max(r))).collect();
        Self::of_blocks(stiffness.dimension(), blocks)
    }

    /// This pattern and the blocks `stiffness` fills beyond it (those of `stiffness` alone
    /// where it has other degrees of freedom).
    pub(crate) fn widened(&self, stiffness: &NetworkStiffness) -> Self {
        if stiffness.dimension() != self.dimension() {
            return Self::new(stiffness, &[]);
        }
        let block = |dof: usize| dof / 6;
        let filled = stiffness.entries().iter().map(|e| (block(e.col.min(e.row)), block(e.col.max(e.row))));
        Self::of_blocks(stiffness.dimension(), self.blocks.iter().copied().chain(filled).collect())
    }

    fn of_blocks(dimension: usize, mut blocks: Vec<(usize, usize)>) -> Self {
        blocks.sort_unstable();
        blocks.dedup();
        let (mut column_start, mut rows) = (vec![0], Vec::new());
        let mut next = 0;
        for column_block in 0..dimension / 6 {
            let first = next;
            while next < blocks.len() && blocks[next].0 == column_block {
                next += 1;
            }
            for axis in 0..6 {
                let column = 6 * column_block + axis;
                for &(_, row_block) in &blocks[first..next] {
                    rows.extend((6 * row_block..6 * row_block + 6).filter(|&row| row >= column));
                }
                column_start.push(rows.len());
            }
        }
        let structure = SymbolicSparseColMat::new_checked(dimension, dimension, column_start, None, rows);
        Self { blocks, structure, analysis: OnceLock::new() }
    }

    /// The degrees of freedom.
    pub fn dimension(&self) -> usize {
        self.structure.ncols()
    }

    /// Whether this pattern has the same blocks as `other`.
    pub fn has_blocks_of(&self, other: &Self) -> bool {
        self.dimension() == other.dimension() && self.blocks == other.blocks
    }

    /// Where the entry `(row, column)` of the lower triangle is stored.
    fn position(&self, row: usize, column: usize) -> Option<usize> {
        let (start, end) = (self.structure.col_ptr()[column], self.structure.col_ptr()[column + 1]);
        self.structure.row_idx()[start..end].binary_search(&row).ok().map(|k| start + k)
    }

    /// The lower triangle of `stiffness` in the pattern's layout, its entries summed in the
    /// order they were added; `None` where one lies outside.
    pub(crate) fn values(&self, stiffness: &NetworkStiffness) -> Option<Vec<Real>> {
        if stiffness.dimension() != self.dimension() {
            return None;
        }
        let mut values = vec![0.0; self.structure.row_idx().len()];
        for e in stiffness.entries().iter().filter(|e| e.row >= e.col) {
            values[self.position(e.row, e.col)?] += e.val;
        }
        Some(values)
    }

    /// The matrix of `values` (from [`values`](Self::values)) in this pattern.
    pub(crate) fn matrix<'a>(&'a self, values: &'a [Real]) -> SparseColMatRef<'a, usize, Real> {
        SparseColMatRef::new(self.structure.as_ref(), values)
    }

    /// faer's symbolic Cholesky analysis of the pattern, made once; `None` where it failed.
    pub(crate) fn analysis(&self) -> Option<&SymbolicLlt<usize>> {
        self.analysis.get_or_init(|| SymbolicLlt::try_new(self.structure.as_ref(), Side::Lower).ok()).as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Interaction, SpringConstants, Tangent};
    use grainbond_geom::math::Vector;
    use grainbond_geom::sphere_sphere;

    /// A ring of beads about a held one, each joined to the centre and to its neighbours.
    fn ring(n: usize) -> NetworkStiffness {
        let (a, k) = (2e-3, 2e5);
        let springs = SpringConstants { normal: k, tangential: k, rolling: k / 10.0, torsion: k / 10.0 };
        let x = |i: usize| {
            let angle = std::f64::consts::TAU * i as f64 / n as f64;
            Vector::new(2.0 * a * angle.cos(), 2.0 * a * angle.sin(), 0.0)
        };
        let mut moving = vec![true; n + 1];
        moving[n] = false;
        let mut stiffness = NetworkStiffness::tangent(&moving);
        for i in 0..n {
            for (j, partner) in [(n, Vector::zeros()), ((i + 1) % n, x((i + 1) % n))] {
                let geometry = sphere_sphere(x(i), a, partner, a).unwrap();
                stiffness.add(&Interaction { i, j: Some(j), springs, geometry });
            }
        }
        stiffness
    }

    /// The factor depends on the pattern's blocks alone: a pattern kept from an earlier
    /// factorisation and one made afresh with the same blocks give the same bits, which a run
    /// resumed from a checkpoint (its patterns made afresh) relies on.
    #[test]
    fn equal_patterns_give_the_same_bits() {
        let stiffness = ring(8);
        let near: Vec<(usize, usize)> = (0..8).map(|i| (i, (i + 3) % 8)).collect();
        let mut kept = TangentPattern::new(&stiffness, &near);
        let r: Vec<f64> = (0..48).map(|d| (d as f64).sin()).collect();
        let first = Tangent::factorize_in(&stiffness, &mut kept).unwrap().solve(&r);
        let again = Tangent::factorize_in(&stiffness, &mut kept).unwrap().solve(&r);
        let mut fresh = TangentPattern::new(&stiffness, &near);
        assert!(fresh.has_blocks_of(&kept));
        let afresh = Tangent::factorize_in(&stiffness, &mut fresh).unwrap().solve(&r);
        assert!(first == again && first == afresh);
        let own = Tangent::factorize(&stiffness).unwrap().solve(&r);
        assert!(first.iter().zip(&own).all(|(f, o)| (f - o).abs() <= 1e-10 * o.abs().max(1e-12)));
    }

    /// A matrix with other degrees of freedom than the pattern's gets a pattern of its own.
    #[test]
    fn a_matrix_of_another_size_gets_its_own_pattern() {
        let mut pattern = TangentPattern::new(&ring(8), &[]);
        let smaller = ring(5);
        assert!(Tangent::factorize_in(&smaller, &mut pattern).is_some());
        assert_eq!(pattern.dimension(), smaller.dimension());
    }
}
