//! Linked-cell search: bin particles into cubic cells, test adjacent cells only.

use crate::criterion::within_cutoff;
use grainbond_geom::bounds::{bounding_box, frame_scale};
use nalgebra::Vector3;

/// Upper bound on the number of grid cells per particle.
///
/// The cell edge starts at the largest possible reach `2 a_max + cutoff_gap`.
/// When the particles are spread far apart (a dilute gas, or a few particles
/// separated by kilometres) that would give an astronomically large, almost
/// empty grid, so the edge is enlarged until the grid has at most this many
/// cells per particle (and at least 64 cells in total). Beyond about one cell
/// per particle, extra cells are mostly empty and only cost memory and
/// look-ups, so 2 keeps the search `O(N)` with some room to spare.
pub const MAX_CELLS_PER_PARTICLE: usize = 2;

/// Reusable linked-cell search.
///
/// Holds the scratch buffers of the grid, so repeated searches over systems
/// of similar size do not allocate. [`linked_cell_pairs`] is the one-shot
/// form.
///
/// The grid spans the bounding box of the particles. Particles are binned
/// with a counting sort on the cell index (`x` fastest, then `y`, then `z`),
/// keeping ascending particle order inside each cell, and their positions and
/// radii are copied in that order. The cells are then visited in order; each
/// particle of a cell is tested against the particles with a larger index in
/// the 3×3×3 block of cells around it (because `x` is fastest, each of the
/// nine rows of the block is one contiguous slice of the sorted copy). All
/// memory is thus read nearly sequentially, whatever the particle numbering.
/// The pairs found for each particle form a block; the blocks are finally
/// gathered in particle order and each sorted by partner (a handful of
/// entries in a packing), which yields the lexicographically sorted list.
#[derive(Debug, Clone)]
pub struct LinkedCells {
    /// Linear cell index of each particle.
    cell_of: Vec<u32>,
    /// `cell_start[c]..cell_start[c + 1]` are the slots of cell `c` in
    /// `sorted`; one entry more than there are cells.
    cell_start: Vec<u32>,
    /// Particle index in each slot: sorted by cell, ascending within a cell.
    sorted: Vec<u32>,
    /// Position and radius of the particle in each slot.
    sorted_spheres: Vec<(Vector3<f64>, f64)>,
    /// Slot of each particle (inverse of `sorted`).
    slot_of: Vec<u32>,
    /// Pairs in the order found: the block of slot `k` is
    /// `found[block_start[k]..block_start[k + 1]]`.
    found: Vec<[u32; 2]>,
    /// Start of each slot's block in `found`, plus the end.
    block_start: Vec<usize>,
    /// Cell edge of the last search, in the grid's frame (coordinates times `scale`).
    cell_size: f64,
    /// The factor coordinates are scaled by in the grid's frame of the last search: 1 but for
    /// positions spread over more than `f64::MAX` (see `frame_scale`).
    scale: f64,
    /// Cells along `x`, `y`, `z` of the last search.
    dims: [usize; 3],
}

impl Default for LinkedCells {
    fn default() -> Self {
        Self {
            cell_of: Vec::new(),
            cell_start: Vec::new(),
            sorted: Vec::new(),
            sorted_spheres: Vec::new(),
            slot_of: Vec::new(),
            found: Vec::new(),
            block_start: Vec::new(),
            cell_size: 0.0,
            scale: 1.0,
            dims: [0; 3],
        }
    }
}

impl LinkedCells {
    /// Empty search; buffers grow on first use.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of cells in the grid of the last search (0 before the first
    /// search or when it had fewer than two particles or no reach).
    pub fn cell_count(&self) -> usize {
        self.dims.iter().product()
    }

    /// Edge length of the cells of the last search: at least
    /// `2 a_max + cutoff_gap`, larger when capped by
    /// [`MAX_CELLS_PER_PARTICLE`].
    pub fn cell_size(&self) -> f64 {
        self.cell_size / self.scale
    }

    /// Writes into `out` every pair `[i, j]`, `i < j`, with
    /// `|x_i - x_j| < a_i + a_j + cutoff_gap`, sorted lexicographically.
    ///
    /// `out` is cleared first and its capacity reused. The result is
    /// identical to [`brute_force_pairs`](crate::brute_force_pairs), whatever
    /// the values: a NaN or infinite position or a NaN radius never pairs (the
    /// criterion compares with `<`), positions spread over more than
    /// `f64::MAX` are binned in a halved frame, and an infinite reach puts
    /// every particle in one cell. A negative `cutoff_gap` is allowed (pairs
    /// overlapping by more than `-cutoff_gap`).
    ///
    /// # Panics
    /// If `radii.len() != positions.len()` or there are more than `u32::MAX`
    /// particles.
    pub fn find_pairs(&mut self, positions: &[Vector3<f64>], radii: &[f64], cutoff_gap: f64, out: &mut Vec<[u32; 2]>) {
        assert_eq!(positions.len(), radii.len(), "one radius per position");
        assert!(u32::try_from(positions.len()).is_ok(), "particle indices must fit in u32");
        out.clear();
        self.dims = [0; 3];
        self.cell_size = 0.0;
        self.scale = 1.0;
        // NaN radii are skipped by `max`; they never pair.
        let a_max = radii.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let reach = 2.0 * a_max + cutoff_gap;
        if positions.len() < 2 || reach.is_nan() || reach <= 0.0 {
            return;
        }
        // A non-finite position is left out of the box; binned wherever the clamp puts it, it
        // pairs with nothing, as `within_cutoff` compares with `<`.
        let Some((lo, hi)) = bounding_box(positions) else {
            return;
        };
        let scale = frame_scale(&lo, &hi);
        let max_cells = MAX_CELLS_PER_PARTICLE.saturating_mul(positions.len()).max(64);
        let (cell_size, dims) = grid_shape(hi * scale - lo * scale, reach * scale, max_cells as f64);
        self.cell_size = cell_size;
        self.scale = scale;
        self.dims = dims;
        self.bin(positions, radii, lo * scale);
        self.find_blocks(cutoff_gap);
        self.gather_sorted(out);
    }

    /// Counting sort of the particles by cell; `lo` is the grid's corner in its frame.
    fn bin(&mut self, positions: &[Vector3<f64>], radii: &[f64], lo: Vector3<f64>) {
        let n_cells = self.cell_count();
        self.cell_of.clear();
        self.cell_start.clear();
        self.cell_start.resize(n_cells + 1, 0);
        let cell_index = self.cell_index(lo);
        for x in positions {
            let c = cell_index(x);
            self.cell_of.push(c as u32);
            self.cell_start[c] += 1;
        }
        // Inclusive prefix sum: cell_start[c] is the end of cell c ...
        let mut end = 0;
        for count in &mut self.cell_start[..n_cells] {
            end += *count;
            *count = end;
        }
        self.cell_start[n_cells] = end;
        // ... and filling each cell from its end, in descending particle
        // order, leaves cell_start[c] at its start with ascending indices.
        self.sorted.clear();
        self.sorted.resize(positions.len(), 0);
        self.slot_of.clear();
        self.slot_of.resize(positions.len(), 0);
        for (i, &c) in self.cell_of.iter().enumerate().rev() {
            let slot = &mut self.cell_start[c as usize];
            *slot -= 1;
            self.sorted[*slot as usize] = i as u32;
            self.slot_of[i] = *slot;
        }
        self.sorted_spheres.clear();
        self.sorted_spheres.extend(self.sorted.iter().map(|&j| (positions[j as usize], radii[j as usize])));
    }

    /// Finds, cell by cell, the partners `j > i` of every particle `i`.
    fn find_blocks(&mut self, cutoff_gap: f64) {
        let [nx, ny, nz] = self.dims;
        self.found.clear();
        self.block_start.clear();
        // Slot ranges of the (up to) nine rows of 3 cells around a cell.
        let mut rows = [(0, 0); 9];
        for cz in 0..nz {
            for cy in 0..ny {
                for cx in 0..nx {
                    let mut n_rows = 0;
                    for z in cz.saturating_sub(1)..=(cz + 1).min(nz - 1) {
                        for y in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                            let row = nx * (y + ny * z);
                            let start = self.cell_start[row + cx.saturating_sub(1)] as usize;
                            let end = self.cell_start[row + (cx + 1).min(nx - 1) + 1] as usize;
                            rows[n_rows] = (start, end);
                            n_rows += 1;
                        }
                    }
                    let c = self.linear([cx, cy, cz]);
                    for k in self.cell_start[c] as usize..self.cell_start[c + 1] as usize {
                        self.block_start.push(self.found.len());
                        let (i, (x_i, a_i)) = (self.sorted[k], &self.sorted_spheres[k]);
                        for &(start, end) in &rows[..n_rows] {
                            let partners = self.sorted[start..end].iter().zip(&self.sorted_spheres[start..end]);
                            for (&j, (x_j, a_j)) in partners {
                                if j > i && within_cutoff(x_i, x_j, *a_i, *a_j, cutoff_gap) {
                                    self.found.push([i, j]);
                                }
                            }
                        }
                    }
                }
            }
        }
        self.block_start.push(self.found.len());
    }

    /// Gathers the blocks in particle order into `out`, each sorted.
    fn gather_sorted(&self, out: &mut Vec<[u32; 2]>) {
        out.reserve(self.found.len());
        for &k in &self.slot_of {
            let k = k as usize;
            let first = out.len();
            out.extend_from_slice(&self.found[self.block_start[k]..self.block_start[k + 1]]);
            out[first..].sort_unstable();
        }
    }

    /// The linear cell index of a position, `lo` the grid's corner in its
    /// frame. Each coordinate is clamped so rounding at the upper face of the
    /// bounding box cannot leave the grid (and a non-finite position lands in
    /// some cell: the float to integer cast saturates, NaN giving 0). The
    /// grid's constants are copied out of `self`, so the binning loop keeps
    /// them in registers.
    fn cell_index(&self, lo: Vector3<f64>) -> impl Fn(&Vector3<f64>) -> usize + use<> {
        let (inv, scale, [nx, ny, nz]) = (1.0 / self.cell_size, self.scale, self.dims);
        move |x| {
            let c = |k: usize, n: usize| (((x[k] * scale - lo[k]) * inv) as usize).min(n - 1);
            c(0, nx) + nx * (c(1, ny) + ny * c(2, nz))
        }
    }

    #[inline]
    fn linear(&self, [x, y, z]: [usize; 3]) -> usize {
        x + self.dims[0] * (y + self.dims[1] * z)
    }
}

/// Cell edge and cells per axis for a box of size `extent` (finite): edge at
/// least `min_cell` (positive, possibly infinite), enlarged until there are at
/// most `max_cells` cells. The counts are computed in `f64`, so nothing
/// overflows.
fn grid_shape(extent: Vector3<f64>, min_cell: f64, max_cells: f64) -> (f64, [usize; 3]) {
    // The longest axis alone needs more than `extent / cell` cells, so
    // `extent.max() / max_cells` is a lower bound that also keeps the first
    // cell counts finite.
    let mut cell = min_cell.max(extent.max() / max_cells);
    loop {
        let dims = extent.map(|e| (e / cell).floor() + 1.0);
        let total = dims.product();
        if total <= max_cells {
            return (cell, [dims.x as usize, dims.y as usize, dims.z as usize]);
        }
        // Shrinking every axis by the cube root is exact for a cube-shaped
        // box; flat boxes and the `+ 1` need a few more rounds.
        cell *= (total / max_cells).cbrt().max(1.01);
    }
}

/// One-shot linked-cell search: every pair `[i, j]`, `i < j`, with
/// `|x_i - x_j| < a_i + a_j + cutoff_gap`, sorted lexicographically, written
/// into `out` (cleared first, capacity reused).
///
/// Equivalent to [`LinkedCells::find_pairs`] on a fresh [`LinkedCells`]; keep
/// a [`LinkedCells`] around instead to also reuse the grid buffers.
///
/// # Panics
/// As [`LinkedCells::find_pairs`].
pub fn linked_cell_pairs(positions: &[Vector3<f64>], radii: &[f64], cutoff_gap: f64, out: &mut Vec<[u32; 2]>) {
    LinkedCells::new().find_pairs(positions, radii, cutoff_gap, out);
}
