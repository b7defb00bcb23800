//! The time step of a World against its stability limit: gathering every touching pair's,
//! bond's and wall contact's springs, and the masses and levers they join, for the block
//! Gershgorin bound of `grainbond_integrate` ([`StabilityRows`]) and the exact limit
//! (`stability_exact.rs`); the coordination numbers.

use super::{Bonds, ExactStability, World};
use crate::error::RunError;
use grainbond_contact::{ContactMaterial, pair_stiffness};
use grainbond_geom::math::Real;
use grainbond_geom::sphere_sphere;
use grainbond_integrate::{Interaction, Motion, Spheres, SpringConstants, StabilityRows};
use grainbond_scene::{Scene, TimeStep};

/// The critical time step estimate and what it was computed from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityEstimate {
    /// `dt_crit = 2/omega_max` (s), see [`World::stability`].
    pub critical: Real,
    /// Stiffest pair spring `k` (N/m).
    pub stiffness: Real,
    /// Lightest free particle `m` (kg).
    pub mass: Real,
    /// Largest coordination `z` (at least 1).
    pub coordination: usize,
}

impl World {
    /// The time step the scene asks for in the current configuration: `Fixed(dt)`, or
    /// `Auto(f)` = `f` times the critical step now.
    pub fn time_step_for(&self, scene: &Scene) -> Real {
        match scene.time_step {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Auto(fraction) => fraction * self.stability().critical,
        }
    }

    /// Refuses a time step above `dt_safety` times the critical step, unless the scene allows
    /// it: the Gershgorin bound where that admits the step (the exact limit lies above it),
    /// else the exact limit ([`World::guard_critical`]).
    pub fn check_time_step(&self, scene: &Scene) -> Result<(), RunError> {
        if scene.allow_unstable_dt {
            return Ok(());
        }
        let estimate = self.stability();
        let critical = self.guard_critical(scene, &estimate, || self.exact_stability());
        let limit = scene.dt_safety * critical;
        if self.dt > limit {
            return Err(RunError::UnstableTimeStep {
                file: scene.source().to_string(),
                dt: self.dt,
                limit,
                critical,
                safety: scene.dt_safety,
                stiffness: estimate.stiffness,
                mass: estimate.mass,
                coordination: estimate.coordination,
            });
        }
        Ok(())
    }

    /// The critical step the guard judges the present step by: the Gershgorin `estimate` where
    /// `dt_safety` times it admits the step, else the exact limit `exact` gives
    /// ([`World::exact_stability`]; the estimate where there is none). The step is so accepted
    /// exactly where the exact limit accepts it, and `exact` is only called where the bound
    /// refuses.
    pub fn guard_critical(
        &self,
        scene: &Scene,
        estimate: &StabilityEstimate,
        exact: impl FnOnce() -> Option<ExactStability>,
    ) -> Real {
        if self.dt <= scene.dt_safety * estimate.critical {
            estimate.critical
        } else {
            exact().map_or(estimate.critical, |e| e.critical.max(estimate.critical))
        }
    }

    /// The critical time step of the current configuration (docs/model.md section 5): the
    /// block Gershgorin bound of [`StabilityRows`] over every touching pair, intact bond and
    /// wall contact ([`World::interactions`]), with its floor of one contact of the stiffest
    /// springs between two lightest particles.
    pub fn stability(&self) -> StabilityEstimate {
        let p = &self.particles;
        let stiffness = self.stiffest_springs();
        let lightest = self.lightest_free();
        let mass = p.mass.get(lightest).copied().unwrap_or(1.0);
        let spheres = self.spheres();
        let mut rows = StabilityRows::new(p.len());
        for s in self.interactions() {
            rows.add(&spheres, s.i, s.j, &s.springs);
        }
        let critical = rows.critical_time_step(&spheres, lightest, &stiffness);
        let coordination = self.coordination().into_iter().max().unwrap_or(0).max(1);
        StabilityEstimate { critical, stiffness: stiffness.normal.max(stiffness.tangential), mass, coordination }
    }

    /// What the stability limits read of the particles.
    pub(super) fn spheres(&self) -> Spheres<'_> {
        let p = &self.particles;
        Spheres { mass: &p.mass, inv_inertia: &p.inv_inertia, radius: &p.radius, motion: &p.motion }
    }

    /// The lightest free particle (0 without one).
    pub(super) fn lightest_free(&self) -> usize {
        let p = &self.particles;
        let free = (0..p.len()).filter(|&i| p.motion[i] == Motion::Free);
        free.min_by(|&a, &b| p.mass[a].total_cmp(&p.mass[b])).unwrap_or(0)
    }

    /// The stiffest springs of any contact or bond material between two particles of the
    /// largest radius: the floor's.
    pub(super) fn stiffest_springs(&self) -> SpringConstants {
        let a_max = self.particles.largest_radius();
        self.contact
            .iter()
            .map(|m| contact_springs(m.material(), a_max, Some(a_max)))
            .chain(self.bonds.iter().map(|b| bond_springs(b, a_max, a_max)))
            .fold(SpringConstants::default(), SpringConstants::max)
    }

    /// Every interaction that loads the particles now, with its springs and geometry: each
    /// touching unbonded pair, intact bond and overlapping wall contact. Both stability limits
    /// read these.
    pub fn interactions(&self) -> Vec<Interaction> {
        let p = &self.particles;
        let mut all = Vec::new();
        for &[i, j] in &self.pairs.pairs {
            let (a, b) = (i as usize, j as usize);
            let geometry = sphere_sphere(p.position[a], p.radius[a], p.position[b], p.radius[b]);
            if let Some(geometry) = geometry.filter(|g| g.overlap > 0.0) {
                let m = self.contact[p.material[a] * self.material_count + p.material[b]].material();
                let springs = contact_springs(m, p.radius[a], Some(p.radius[b]));
                all.push(Interaction { i: a, j: Some(b), springs, geometry });
            }
        }
        if let Some(bonds) = &self.bonds {
            for k in (0..bonds.store.len()).filter(|&k| !bonds.store.is_broken(k)) {
                let (i, j) = bonds.store.pair(k);
                let (a, b) = (i as usize, j as usize);
                let geometry = bonds.material.bond_geometry(p.position[a], p.radius[a], p.position[b], p.radius[b]);
                if let Some(geometry) = geometry {
                    let springs = bond_springs(bonds, p.radius[a], p.radius[b]);
                    all.push(Interaction { i: a, j: Some(b), springs, geometry });
                }
            }
        }
        for wall in &self.walls {
            for i in 0..p.len() {
                if let Some(geometry) = wall.shape.sphere_touching(p.position[i], p.radius[i]) {
                    let m = self.contact[p.material[i] * self.material_count + wall.material].material();
                    all.push(Interaction { i, j: None, springs: contact_springs(m, p.radius[i], None), geometry });
                }
            }
        }
        all
    }

    /// Interacting neighbours (touching particles, intact bonds and walls) of every particle.
    pub fn coordination(&self) -> Vec<usize> {
        let p = &self.particles;
        let mut z = vec![0; p.len()];
        for &[i, j] in &self.pairs.pairs {
            let touching =
                (p.position[i as usize] - p.position[j as usize]).norm() < p.radius[i as usize] + p.radius[j as usize];
            if touching {
                z[i as usize] += 1;
                z[j as usize] += 1;
            }
        }
        if let Some(bonds) = &self.bonds {
            for k in 0..bonds.store.len() {
                if !bonds.store.is_broken(k) {
                    let (i, j) = bonds.store.pair(k);
                    z[i as usize] += 1;
                    z[j as usize] += 1;
                }
            }
        }
        for wall in &self.walls {
            for (i, zi) in z.iter_mut().enumerate() {
                if wall.shape.sphere_touching(p.position[i], p.radius[i]).is_some() {
                    *zi += 1;
                }
            }
        }
        z
    }
}

/// The springs of a contact of material `m` between radii `a_i` and `a_j` (`None`: a wall); its
/// rolling and torsion springs only where their friction coefficient is positive.
fn contact_springs(m: &ContactMaterial, a_i: Real, a_j: Option<Real>) -> SpringConstants {
    let k = |c| pair_stiffness(c, m.stiffness, a_i, a_j);
    let moment = |c, mu: Real| if mu > 0.0 { k(c) } else { 0.0 };
    SpringConstants {
        normal: k(m.k_n),
        tangential: k(m.k_t),
        rolling: moment(m.k_r, m.mu_r),
        torsion: moment(m.k_o, m.mu_o),
    }
}

/// The springs of a bond between radii `a_i` and `a_j`.
fn bond_springs(b: &Bonds, a_i: Real, a_j: Real) -> SpringConstants {
    let k = |c| pair_stiffness(c, b.reading, a_i, Some(a_j));
    SpringConstants {
        normal: k(b.material.k_n),
        tangential: k(b.material.k_s),
        rolling: k(b.material.k_r),
        torsion: k(b.material.k_o),
    }
}
