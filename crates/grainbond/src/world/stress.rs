//! What a region of the sample measures: its mean stress (Love-Weber), porosity and
//! coordination (docs/model.md section 6, "Stress and strain").

use super::World;
use grainbond_contact::frictional_contact_over_step;
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{PairGeometry, touching_spheres};
use grainbond_scene::Region;
use nalgebra::Matrix3;
use std::f64::consts::PI;

/// A symmetric tensor's six components in Voigt order: xx, yy, zz, yz, xz, xy.
pub fn voigt(t: &Matrix3<Real>) -> [Real; 6] {
    [t[(0, 0)], t[(1, 1)], t[(2, 2)], t[(1, 2)], t[(0, 2)], t[(0, 1)]]
}

/// A region's volume (m^3); `None` for a half-space.
pub fn region_volume(region: &Region) -> Option<Real> {
    match region {
        Region::Box { min, max } => Some((max - min).iter().product()),
        Region::Ball { radius, .. } => Some(4.0 / 3.0 * PI * radius.powi(3)),
        Region::HalfSpace { .. } => None,
    }
}

/// The volume of a sphere's cap beyond a plane at signed distance `h` of its centre (inside
/// positive), for a sphere of radius `a`.
fn cap_beyond(a: Real, h: Real) -> Real {
    let t = (a - h).clamp(0.0, 2.0 * a);
    PI * t * t * (3.0 * a - t) / 3.0
}

/// The volume of the sphere `(x, a)` inside `region` (m^3): exact in a ball; in a box exact
/// but where a sphere is cut by two faces at once (at an edge or corner the caps beyond both
/// are subtracted, their common part twice: at most the volume of a sphere's corner there).
pub fn sphere_volume_in(region: &Region, x: &Vector, a: Real) -> Real {
    let whole = 4.0 / 3.0 * PI * a.powi(3);
    match region {
        Region::Box { min, max } => {
            let beyond: Real = (0..3).map(|c| cap_beyond(a, x[c] - min[c]) + cap_beyond(a, max[c] - x[c])).sum();
            (whole - beyond).max(0.0)
        }
        Region::Ball { center, radius } => lens(a, *radius, (x - center).norm()),
        Region::HalfSpace { point, normal } => whole - cap_beyond(a, (x - point).dot(normal)),
    }
}

/// The volume common to two spheres of radii `r` and `big_r` whose centres are `d` apart.
fn lens(r: Real, big_r: Real, d: Real) -> Real {
    if d >= r + big_r {
        return 0.0;
    }
    if d + r.min(big_r) <= r.max(big_r) {
        return 4.0 / 3.0 * PI * r.min(big_r).powi(3);
    }
    let gap = r + big_r - d;
    PI * gap * gap * (d * d + 2.0 * d * (r + big_r) - 3.0 * (r - big_r).powi(2)) / (12.0 * d)
}

/// The branch from a particle's centre to its contact point: `-n a'_i` (the normal points
/// from the partner to the particle).
fn branch(geometry: &PairGeometry) -> Vector {
    -geometry.normal * geometry.corrected_radius_i
}

impl World {
    /// The mean stress of the particles whose centre lies in `region` (Pa, compression
    /// positive), Love-Weber: `sigma = -(1/V) sum_p sum_c sym(b_pc (x) f_pc)` over their
    /// contacts with particles and walls and their intact bonds, `b_pc` the branch from the
    /// centre to the contact point, `f_pc` the force on the particle, at the present state (the
    /// springs as the last step left them). `None` for a half-space.
    pub fn love_weber_stress(&self, region: &Region) -> Option<Matrix3<Real>> {
        let volume = region_volume(region)?;
        let p = &self.particles;
        let inside: Vec<bool> = p.position.iter().map(|x| region.contains(x)).collect();
        let mut sum = Matrix3::zeros();
        let mut add = |i: usize, b: Vector, f: Vector| {
            if inside[i] {
                sum += b * f.transpose();
            }
        };
        for (k, &[i, j]) in self.pairs.pairs.iter().enumerate() {
            let (i, j) = (i as usize, j as usize);
            if !(inside[i] || inside[j]) {
                continue;
            }
            let Some(geometry) = touching_spheres(p.position[i], p.radius[i], p.position[j], p.radius[j]) else {
                continue;
            };
            let kinematics = geometry.kinematics(p.velocity[i], p.spin[i], p.velocity[j], p.spin[j]);
            let reduced_mass = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
            let material = &self.contact[p.material[i] * self.material_count + p.material[j]];
            let params = material.pair_parameters(p.radius[i], Some(p.radius[j]), reduced_mass);
            let mut history = self.pairs.springs.history(k);
            let f = frictional_contact_over_step(&geometry, &kinematics, &kinematics, &params, &mut history, 0.0);
            let contact = p.position[i] + branch(&geometry);
            add(i, contact - p.position[i], f.force_i);
            add(j, contact - p.position[j], -f.force_i);
        }
        for ([i, j], forces) in self.bond_forces() {
            let (i, j) = (i.index(), j.index());
            let d = p.position[i] - p.position[j];
            let overlap = p.radius[i] + p.radius[j] - d.norm();
            let contact = p.position[i] - d.normalize() * (p.radius[i] - 0.5 * overlap);
            add(i, contact - p.position[i], forces.force_i);
            add(j, contact - p.position[j], -forces.force_i);
        }
        for (w, wall) in self.walls.iter().enumerate() {
            for i in (0..p.len()).filter(|&i| inside[i]) {
                let Some(geometry) = wall.shape.sphere_touching(p.position[i], p.radius[i]) else {
                    continue;
                };
                let kinematics = geometry.kinematics(p.velocity[i], p.spin[i], wall.velocity, Vector::zeros());
                let material = &self.contact[p.material[i] * self.material_count + wall.material];
                let params = material.pair_parameters(p.radius[i], None, p.mass[i]);
                let mut history = self.wall_histories[i * self.walls.len() + w];
                let f = frictional_contact_over_step(&geometry, &kinematics, &kinematics, &params, &mut history, 0.0);
                add(i, branch(&geometry), f.force_i);
            }
        }
        // `0 - x` rather than `-x`: a region without contacts reads 0, not -0.
        Some((sum + sum.transpose()).map(|x| 0.0 - x) / (2.0 * volume))
    }

    /// The porosity of `region`: one less the particles' volume inside it over its volume;
    /// `None` for a half-space.
    pub fn porosity(&self, region: &Region) -> Option<Real> {
        let volume = region_volume(region)?;
        let p = &self.particles;
        let solid: Real = (0..p.len()).map(|i| sphere_volume_in(region, &p.position[i], p.radius[i])).sum();
        Some(1.0 - solid / volume)
    }

    /// The mean number of touching particles and intact bonds (walls left out) of the
    /// particles whose centre lies in `region`; 0 where none does.
    pub fn region_coordination(&self, region: &Region) -> Real {
        let z = self.coordination();
        let p = &self.particles;
        let inside: Vec<usize> = (0..p.len()).filter(|&i| region.contains(&p.position[i])).collect();
        let total: usize = inside.iter().map(|&i| z[i]).sum();
        if inside.is_empty() { 0.0 } else { total as Real / inside.len() as Real }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sphere cut by one face of a box keeps its analytic part; the lens of two spheres gives
    /// its closed form and its limits.
    #[test]
    fn volumes_inside_regions_match_their_closed_forms() {
        let a = 1.0;
        let whole = 4.0 / 3.0 * PI;
        let cube = Region::Box { min: Vector::new(0.0, -10.0, -10.0), max: Vector::new(10.0, 10.0, 10.0) };
        // Centre on the face: half inside.
        assert!((sphere_volume_in(&cube, &Vector::zeros(), a) - whole / 2.0).abs() < 1e-12);
        // Centre 0.5 inside: a cap of height 0.5 is outside.
        let cap = PI * 0.25 * (3.0 - 0.5) / 3.0;
        assert!((sphere_volume_in(&cube, &Vector::new(0.5, 0.0, 0.0), a) - (whole - cap)).abs() < 1e-12);
        // A ball region of the same radius, centres one radius apart: 5 pi / 12.
        let ball = Region::Ball { center: Vector::new(1.0, 0.0, 0.0), radius: 1.0 };
        assert!((sphere_volume_in(&ball, &Vector::zeros(), a) - 5.0 * PI / 12.0).abs() < 1e-12);
        // Touching from outside, and swallowed whole.
        assert_eq!(lens(1.0, 1.0, 2.0), 0.0);
        assert!((lens(1.0, 3.0, 1.5) - whole).abs() < 1e-12);
    }
}
