//! Packing generators: a simple-cubic lattice and random non-overlapping spheres placed by
//! sequential random insertion (each sphere tried at random positions until it overlaps
//! none already placed), reproducible from a seed. Random packings are returned in the Morton
//! (Z-curve) order of their centres, so particles close in space get close indices.

use crate::scene::{Diameters, LatticeSpec, RandomAxisymmetricSpec, RandomBoxSpec, RandomCylinderSpec};
use grainbond_geom::math::{Real, Vector};
use grainbond_neighbor::morton_order;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Attempts per sphere before the generator gives up (the region is too full).
const ATTEMPTS_PER_SPHERE: u32 = 10_000;

/// The spheres `(centre, radius)` of a simple-cubic lattice, x fastest, then y, then z.
pub fn lattice(spec: &LatticeSpec) -> Vec<(Vector, Real)> {
    let (nx, ny, nz) = spec.counts;
    let mut out = Vec::with_capacity((nx * ny * nz) as usize);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let offset = Vector::new(i as Real, j as Real, k as Real) * spec.spacing;
                out.push((spec.origin + offset, spec.radius));
            }
        }
    }
    out
}

/// Random non-overlapping spheres entirely inside an axis-aligned box.
pub fn random_in_box(spec: &RandomBoxSpec) -> Result<Vec<(Vector, Real)>, String> {
    let extent = spec.max - spec.min;
    insert(spec.count, spec.diameters, spec.seed, spec.min, spec.max, |rng, radius| {
        let inner = extent - Vector::repeat(2.0 * radius);
        if inner.min() < 0.0 {
            return None;
        }
        Some(
            spec.min
                + Vector::repeat(radius)
                + inner.component_mul(&Vector::new(rng.random(), rng.random(), rng.random())),
        )
    })
}

/// Random non-overlapping spheres entirely inside an upright cylinder.
pub fn random_in_cylinder(spec: &RandomCylinderSpec) -> Result<Vec<(Vector, Real)>, String> {
    let lo = spec.base - Vector::new(spec.radius, spec.radius, 0.0);
    let hi = spec.base + Vector::new(spec.radius, spec.radius, spec.height);
    insert(spec.count, spec.diameters, spec.seed, lo, hi, |rng, radius| {
        let (ring, height) = (spec.radius - radius, spec.height - 2.0 * radius);
        if ring < 0.0 || height < 0.0 {
            return None;
        }
        // Uniform in the disc: radius from the square root of a uniform number.
        let r = ring * rng.random::<Real>().sqrt();
        let phi = std::f64::consts::TAU * rng.random::<Real>();
        Some(spec.base + Vector::new(r * phi.cos(), r * phi.sin(), radius + height * rng.random::<Real>()))
    })
}

/// Random non-overlapping spheres entirely inside an upright solid of revolution.
pub fn random_in_axisymmetric(spec: &RandomAxisymmetricSpec) -> Result<Vec<(Vector, Real)>, String> {
    let r_max = spec.profile.iter().map(|p| p.1).fold(0.0, Real::max);
    let (z_lo, z_hi) = (spec.profile[0].0, spec.profile[spec.profile.len() - 1].0);
    let lo = spec.base + Vector::new(-r_max, -r_max, z_lo);
    let hi = spec.base + Vector::new(r_max, r_max, z_hi);
    insert(spec.count, spec.diameters, spec.seed, lo, hi, |rng, radius| {
        // Draw in the enclosing cylinder until the sphere fits the local profile.
        for _ in 0..ATTEMPTS_PER_SPHERE {
            let z = z_lo + radius + (z_hi - z_lo - 2.0 * radius) * rng.random::<Real>();
            let r = (r_max - radius).max(0.0) * rng.random::<Real>().sqrt();
            let phi = std::f64::consts::TAU * rng.random::<Real>();
            if spec.min_radius(z - radius, z + radius).is_some_and(|limit| r + radius <= limit) {
                return Some(spec.base + Vector::new(r * phi.cos(), r * phi.sin(), z));
            }
        }
        None
    })
}

/// Sequential random insertion of `count` spheres, using `propose(rng, radius)` for
/// candidate centres inside the box `[lo, hi]` and a uniform grid for overlap tests.
fn insert(
    count: u32,
    diameters: Diameters,
    seed: u64,
    lo: Vector,
    hi: Vector,
    propose: impl Fn(&mut Pcg64, Real) -> Option<Vector>,
) -> Result<Vec<(Vector, Real)>, String> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let cell = diameters.max();
    let dims = ((hi - lo) / cell).map(|d| (d.ceil() as usize).max(1));
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); dims.x * dims.y * dims.z];
    let cell_of = |x: &Vector| {
        let c = ((x - lo) / cell).map(|d| d.max(0.0) as usize);
        [c.x.min(dims.x - 1), c.y.min(dims.y - 1), c.z.min(dims.z - 1)]
    };
    let mut placed: Vec<(Vector, Real)> = Vec::with_capacity(count as usize);
    for n in 0..count {
        let radius = 0.5
            * match diameters {
                Diameters::Constant(d) => d,
                Diameters::Uniform(min, max) => min + (max - min) * rng.random::<Real>(),
            };
        let mut accepted = None;
        for _ in 0..ATTEMPTS_PER_SPHERE {
            let Some(x) = propose(&mut rng, radius) else {
                return Err(format!("a sphere of diameter {} does not fit in the region", 2.0 * radius));
            };
            let c = cell_of(&x);
            let free = (c[0].saturating_sub(1)..=(c[0] + 1).min(dims.x - 1)).all(|i| {
                (c[1].saturating_sub(1)..=(c[1] + 1).min(dims.y - 1)).all(|j| {
                    (c[2].saturating_sub(1)..=(c[2] + 1).min(dims.z - 1)).all(|k| {
                        grid[i + dims.x * (j + dims.y * k)].iter().all(|&other| {
                            let (y, b) = placed[other as usize];
                            (x - y).norm() >= radius + b
                        })
                    })
                })
            });
            if free {
                accepted = Some(x);
                break;
            }
        }
        let Some(x) = accepted else {
            return Err(format!("placed only {n} of {count} spheres: the region is too full for random insertion"));
        };
        let c = cell_of(&x);
        grid[c[0] + dims.x * (c[1] + dims.y * c[2])].push(n);
        placed.push((x, radius));
    }
    // Insertion order is random in space; Morton order of the centres keeps neighbours in
    // space near in memory, which the force loops of a large packing need.
    let centres: Vec<Vector> = placed.iter().map(|p| p.0).collect();
    Ok(morton_order(&centres, cell).into_iter().map(|k| placed[k as usize]).collect())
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
}
