//! Packing generators: a simple-cubic lattice and random non-overlapping spheres placed by
//! sequential random insertion (each sphere tried at random positions until it overlaps
//! none already placed), reproducible from a seed. Random packings are returned in the Morton
//! (Z-curve) order of their centres, so particles close in space get close indices.
//!
//! The generators refuse what they cannot do rather than abort or run for hours, with a
//! [`PackingError`] saying why: parameters that are not finite and positive, more spheres than
//! memory can hold, a fill no random packing reaches (checked up front from the volumes), and
//! insertions that keep failing (each sphere gets [`ATTEMPTS_PER_SPHERE`] draws of a candidate
//! centre, the whole packing [`ATTEMPTS_PER_PACKING`] draws a sphere on average).

use crate::PackingError;
use crate::scene::{DiameterDraw, Diameters, LatticeSpec, RandomAxisymmetricSpec, RandomBoxSpec, RandomCylinderSpec};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::morton_order;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::PI;

/// Draws of a candidate centre a sphere gets before the generator gives up: the region is too
/// full, or the sphere fits nowhere in it.
const ATTEMPTS_PER_SPHERE: u32 = 10_000;

/// Attempts (draws of a candidate centre) a sphere on average over a whole packing before the
/// generator gives up: a fill that needs more is close to jamming, where the last spheres would
/// take [`ATTEMPTS_PER_SPHERE`] tries each and a large packing hours. The packings this crate's
/// scenes ask for take a few draws a sphere (the hourglass pour 6.9 on average, a box at a solid
/// fraction of 0.25 about 24), and a packing that jams usually fails on its own after about 100
/// a sphere (boxes of 3 mm spheres asked for a fill of 0.5): the cap bounds the work of the
/// others at a tenth of the per-sphere cap's.
pub(crate) const ATTEMPTS_PER_PACKING: u64 = 1_000;

/// The solid fraction above which a packing is refused before any sphere is placed: the
/// densest packing of equal spheres, `pi / sqrt(18)` (Kepler). Random insertion jams far
/// below it (near 0.38 for equal spheres), so a fill above it can never be reached.
const MAX_FILL: Real = 0.740_480_489_693_061;

/// Grid cells of the insertion grid a sphere at most (plus [`MIN_GRID_CELLS`]): the grid is
/// sized by the count, not the region's volume, so a few spheres in a large box stay cheap.
const GRID_CELLS_PER_SPHERE: Real = 2.0;

/// Grid cells the insertion grid may always have, however few the spheres.
const MIN_GRID_CELLS: Real = 64.0;

/// The spheres `(centre, radius)` of a simple-cubic lattice, x fastest, then y, then z.
///
/// It allocates them all: check the count first ([`crate::Scene::particle_count`]), as
/// [`crate::Scene::build_particles`] does.
pub fn lattice(spec: &LatticeSpec) -> Vec<(Vector, Real)> {
    lattice_spheres(spec).collect()
}

/// The spheres of [`lattice`], one at a time.
pub(crate) fn lattice_spheres(spec: &LatticeSpec) -> impl Iterator<Item = (Vector, Real)> + '_ {
    let (nx, ny, nz) = spec.counts;
    (0..nz).flat_map(move |k| {
        (0..ny).flat_map(move |j| {
            (0..nx).map(move |i| {
                let offset = Vector::new(i as Real, j as Real, k as Real) * spec.spacing;
                (spec.origin + offset, spec.radius)
            })
        })
    })
}

/// Random non-overlapping spheres entirely inside an axis-aligned box.
pub fn random_in_box(spec: &RandomBoxSpec) -> Result<Vec<(Vector, Real)>, PackingError> {
    let extent = spec.max - spec.min;
    let region = Region { lo: spec.min, hi: spec.max, volume: extent.product() };
    insert(spec.count, &spec.diameters, spec.seed, &region, |rng, radius| {
        let inner = extent - Vector::repeat(2.0 * radius);
        if inner.min() < 0.0 {
            return Proposal::Never;
        }
        Proposal::At(
            spec.min
                + Vector::repeat(radius)
                + inner.component_mul(&Vector::new(rng.random(), rng.random(), rng.random())),
        )
    })
}

/// Random non-overlapping spheres entirely inside an upright cylinder.
pub fn random_in_cylinder(spec: &RandomCylinderSpec) -> Result<Vec<(Vector, Real)>, PackingError> {
    let lo = spec.base - Vector::new(spec.radius, spec.radius, 0.0);
    let hi = spec.base + Vector::new(spec.radius, spec.radius, spec.height);
    let region = Region { lo, hi, volume: PI * spec.radius * spec.radius * spec.height };
    insert(spec.count, &spec.diameters, spec.seed, &region, |rng, radius| {
        let (ring, height) = (spec.radius - radius, spec.height - 2.0 * radius);
        if ring < 0.0 || height < 0.0 {
            return Proposal::Never;
        }
        // Uniform in the disc: radius from the square root of a uniform number.
        let r = ring * rng.random::<Real>().sqrt();
        let phi = std::f64::consts::TAU * rng.random::<Real>();
        Proposal::At(spec.base + Vector::new(r * phi.cos(), r * phi.sin(), radius + height * rng.random::<Real>()))
    })
}

/// Random non-overlapping spheres entirely inside an upright solid of revolution.
pub fn random_in_axisymmetric(spec: &RandomAxisymmetricSpec) -> Result<Vec<(Vector, Real)>, PackingError> {
    let (Some(first), Some(last)) = (spec.profile.first(), spec.profile.last()) else {
        return Err(PackingError::EmptyProfile);
    };
    let r_max = spec.profile.iter().map(|p| p.1).fold(0.0, Real::max);
    let (z_lo, z_hi) = (first.0, last.0);
    let lo = spec.base + Vector::new(-r_max, -r_max, z_lo);
    let hi = spec.base + Vector::new(r_max, r_max, z_hi);
    let region = Region { lo, hi, volume: profile_volume(&spec.profile) };
    insert(spec.count, &spec.diameters, spec.seed, &region, |rng, radius| {
        // Draw in the enclosing cylinder; a centre where the sphere does not fit the local
        // profile is a miss.
        let z = z_lo + radius + (z_hi - z_lo - 2.0 * radius) * rng.random::<Real>();
        let r = (r_max - radius).max(0.0) * rng.random::<Real>().sqrt();
        let phi = std::f64::consts::TAU * rng.random::<Real>();
        match spec.min_radius(z - radius, z + radius).is_some_and(|limit| r + radius <= limit) {
            true => Proposal::At(spec.base + Vector::new(r * phi.cos(), r * phi.sin(), z)),
            false => Proposal::Miss,
        }
    })
}

/// Volume of the solid of revolution of a piecewise-linear radius profile (m^3): a sum of
/// truncated cones.
fn profile_volume(profile: &[(Real, Real)]) -> Real {
    let cone =
        |w: &[(Real, Real)]| PI * (w[1].0 - w[0].0) / 3.0 * (w[0].1 * w[0].1 + w[0].1 * w[1].1 + w[1].1 * w[1].1);
    profile.windows(2).map(cone).sum()
}

/// Where a packing's spheres lie: the box `[lo, hi]` around the region, and the region's own
/// volume (m^3).
struct Region {
    /// Lower corner of the enclosing box (m).
    lo: Vector,
    /// Upper corner of the enclosing box (m).
    hi: Vector,
    /// The region's volume (m^3), at most the box's.
    volume: Real,
}

/// What one draw of a candidate centre gives.
enum Proposal {
    /// A centre where the sphere lies inside the region.
    At(Vector),
    /// A centre where it does not: draw again (it counts as an attempt).
    Miss,
    /// The sphere fits nowhere in the region.
    Never,
}

/// Sequential random insertion of `count` spheres, using `propose(rng, radius)` for
/// candidate centres inside `region` and an [`InsertionGrid`] for the overlap tests. Every
/// draw counts as an attempt, a miss as much as a candidate that overlaps.
fn insert(
    count: u32,
    diameters: &Diameters,
    seed: u64,
    region: &Region,
    propose: impl Fn(&mut Pcg64, Real) -> Proposal,
) -> Result<Vec<(Vector, Real)>, PackingError> {
    check_inputs(diameters, region)?;
    check_fill(count, diameters, region.volume)?;
    let mut rng = Pcg64::seed_from_u64(seed);
    let draw = DiameterDraw::new(diameters);
    let mut grid = InsertionGrid::new(region, diameters.max(), count)?;
    let mut placed: Vec<(Vector, Real)> = Vec::new();
    placed.try_reserve_exact(count as usize).map_err(|_| PackingError::Memory { count })?;
    let mut budget = u64::from(count) * ATTEMPTS_PER_PACKING;
    for n in 0..count {
        let radius = 0.5 * draw.draw(&mut rng);
        let (mut accepted, mut fitted) = (None, false);
        for _ in 0..ATTEMPTS_PER_SPHERE {
            if budget == 0 {
                return Err(PackingError::OverBudget { placed: n, count });
            }
            budget -= 1;
            match propose(&mut rng, radius) {
                Proposal::Never => return Err(does_not_fit(radius)),
                Proposal::Miss => {}
                Proposal::At(x) => {
                    fitted = true;
                    if grid.is_free(x, radius, &placed) {
                        accepted = Some(x);
                        break;
                    }
                }
            }
        }
        let Some(x) = accepted else {
            return Err(match fitted {
                true => PackingError::Jammed { placed: n, count },
                false => does_not_fit(radius),
            });
        };
        grid.add(x, n);
        placed.push((x, radius));
    }
    drop(grid);
    // Insertion order is random in space; Morton order of the centres keeps neighbours in
    // space near in memory, which the force loops of a large packing need. Its cell is the
    // largest diameter, whatever the insertion grid's.
    let centres: Vec<Vector> = placed.iter().map(|p| p.0).collect();
    Ok(morton_order(&centres, diameters.max()).into_iter().map(|k| placed[k as usize]).collect())
}

/// The refusal of a sphere of `radius` the region cannot hold.
fn does_not_fit(radius: Real) -> PackingError {
    PackingError::DoesNotFit { diameter: 2.0 * radius }
}

/// Refuses diameters and regions the generators cannot work with (a scene's are checked
/// before, by the same check of the diameters; these functions are public and may be given
/// anything).
fn check_inputs(diameters: &Diameters, region: &Region) -> Result<(), PackingError> {
    let positive = |d: Real| d > 0.0 && d.is_finite();
    crate::validate::check_diameters(diameters, "diameters")
        .map_err(|f| PackingError::Diameters { field: f.field, reason: f.reason })?;
    let extent = region.hi - region.lo;
    let finite = region.lo.iter().chain(region.hi.iter()).all(|c| c.is_finite());
    if !(finite && extent.iter().all(|&e| e > 0.0 && e.is_finite()) && positive(region.volume)) {
        return Err(PackingError::Region { lo: region.lo, hi: region.hi });
    }
    Ok(())
}

/// Refuses up front a packing whose spheres, even all of the smallest diameter, would fill
/// more than [`MAX_FILL`] of the region.
fn check_fill(count: u32, diameters: &Diameters, volume: Real) -> Result<(), PackingError> {
    let d_min = diameters.min();
    let fraction = count as Real * PI / 6.0 * d_min.powi(3) / volume;
    if fraction > MAX_FILL {
        return Err(PackingError::Overfilled { count, d_min, fraction, volume });
    }
    Ok(())
}

/// A uniform grid of the spheres placed so far, for the overlap tests of insertion.
///
/// Its cells are at least the largest diameter wide, so every placed sphere a candidate can
/// overlap lies in the candidate's cell or one of the 26 around it; the accept test is thus
/// the same boolean whatever the cell, and the packing does not depend on it. The cell starts
/// at the spacing of the spheres, `cbrt(volume / count)`, when that is larger, and grows
/// until there are at most [`GRID_CELLS_PER_SPHERE`] cells a sphere (plus
/// [`MIN_GRID_CELLS`]): the grid's memory follows the count, not the region's volume.
struct InsertionGrid {
    /// Lower corner of the grid (m).
    lo: Vector,
    /// Cell edge (m).
    cell: Real,
    /// Cells along x, y, z.
    dims: [usize; 3],
    /// The indices of the spheres in each cell, x fastest.
    cells: Vec<Vec<u32>>,
}

impl InsertionGrid {
    /// An empty grid over `region` for `count` spheres of diameter at most `d_max`.
    fn new(region: &Region, d_max: Real, count: u32) -> Result<InsertionGrid, PackingError> {
        let extent = region.hi - region.lo;
        let max_cells = GRID_CELLS_PER_SPHERE * count as Real + MIN_GRID_CELLS;
        let spacing = (region.volume / (count as Real).max(1.0)).cbrt();
        let (cell, dims) = grid_shape(extent, d_max.max(spacing), max_cells);
        let total = dims[0]
            .checked_mul(dims[1])
            .and_then(|n| n.checked_mul(dims[2]))
            .ok_or(PackingError::GridOverflow { dims })?;
        let mut cells = Vec::new();
        cells.try_reserve_exact(total).map_err(|_| PackingError::GridMemory { cells: total })?;
        cells.resize_with(total, Vec::new);
        Ok(InsertionGrid { lo: region.lo, cell, dims, cells })
    }

    /// The cell of a point, clamped to the grid.
    fn cell_of(&self, x: &Vector) -> [usize; 3] {
        let c = ((x - self.lo) / self.cell).map(|d| d.max(0.0) as usize);
        [c.x.min(self.dims[0] - 1), c.y.min(self.dims[1] - 1), c.z.min(self.dims[2] - 1)]
    }

    /// Whether a sphere at `x` of `radius` overlaps none of the `placed` spheres.
    fn is_free(&self, x: Vector, radius: Real, placed: &[(Vector, Real)]) -> bool {
        let [dx, dy, dz] = self.dims;
        let c = self.cell_of(&x);
        (c[0].saturating_sub(1)..=(c[0] + 1).min(dx - 1)).all(|i| {
            (c[1].saturating_sub(1)..=(c[1] + 1).min(dy - 1)).all(|j| {
                (c[2].saturating_sub(1)..=(c[2] + 1).min(dz - 1)).all(|k| {
                    self.cells[i + dx * (j + dy * k)].iter().all(|&other| {
                        let (y, b) = placed[other as usize];
                        (x - y).norm() >= radius + b
                    })
                })
            })
        })
    }

    /// Records sphere `n` at `x`.
    fn add(&mut self, x: Vector, n: u32) {
        let c = self.cell_of(&x);
        let [dx, dy, _] = self.dims;
        self.cells[c[0] + dx * (c[1] + dy * c[2])].push(n);
    }
}

/// Cell edge and cells per axis of a grid over `extent` (finite and positive): the edge at
/// least `min_cell`, enlarged until there are at most `max_cells` cells (at least one a
/// side). The counts are computed in `f64`, so nothing overflows.
fn grid_shape(extent: Vector, min_cell: Real, max_cells: Real) -> (Real, [usize; 3]) {
    // The longest axis alone needs `extent / cell` cells: a lower bound that keeps the first
    // counts finite.
    let mut cell = min_cell.max(extent.max() / max_cells);
    loop {
        let dims = extent.map(|e| (e / cell).ceil().max(1.0));
        let total = dims.product();
        if total <= max_cells {
            return (cell, [dims.x as usize, dims.y as usize, dims.z as usize]);
        }
        // Growing every side by the cube root is exact for a cube; flat boxes and the
        // rounding up need a few more rounds.
        cell *= (total / max_cells).cbrt().max(1.01);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_packings_keep_neighbours_close_in_index() {
        let spec = RandomBoxSpec {
            min: Vector::zeros(),
            max: Vector::repeat(0.08),
            count: 3000,
            diameters: Diameters::Uniform(0.0032, 0.0048),
            material: "glass".into(),
            seed: 7,
        };
        let spheres = random_in_box(&spec).unwrap();
        let (mut gaps, mut pairs) = (0usize, 0usize);
        for i in 0..spheres.len() {
            for j in i + 1..spheres.len() {
                if (spheres[i].0 - spheres[j].0).norm() < 0.006 {
                    gaps += j - i;
                    pairs += 1;
                }
            }
        }
        // In insertion (random) order the mean index gap of close pairs would be about N/3.
        let mean_gap = gaps as f64 / pairs as f64;
        assert!(pairs > 1000, "{pairs} close pairs");
        assert!(mean_gap < spheres.len() as f64 / 15.0, "mean index gap {mean_gap} of close pairs");
    }

    #[test]
    fn the_grid_follows_the_count_not_the_volume() {
        let region = Region { lo: Vector::zeros(), hi: Vector::repeat(30.0), volume: 27_000.0 };
        let grid = InsertionGrid::new(&region, 0.004, 100).unwrap();
        assert!(grid.cells.len() <= 264, "{} cells", grid.cells.len());
        // A flat box: the thin axis gets one cell, the others share the rest.
        let flat = Region { lo: Vector::zeros(), hi: Vector::new(1.0, 1.0, 1e-3), volume: 1e-3 };
        let grid = InsertionGrid::new(&flat, 5e-4, 100).unwrap();
        assert!(grid.cells.len() <= 264 && grid.dims[2] == 1, "{:?}", grid.dims);
        // A dense packing keeps cells of about one diameter.
        let dense = Region { lo: Vector::zeros(), hi: Vector::repeat(0.08), volume: 0.08f64.powi(3) };
        let grid = InsertionGrid::new(&dense, 0.0048, 3000).unwrap();
        assert!((grid.cell - 0.0048).abs() < 1e-3, "cell {}", grid.cell);
    }

    #[test]
    fn profile_volume_is_the_sum_of_truncated_cones() {
        let cylinder = profile_volume(&[(0.0, 1.0), (2.0, 1.0)]);
        assert!((cylinder - 2.0 * PI).abs() < 1e-12);
        let cone = profile_volume(&[(0.0, 0.0), (3.0, 1.0)]);
        assert!((cone - PI).abs() < 1e-12);
    }
}
