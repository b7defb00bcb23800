//! The critical time step of velocity Verlet for a spring network (docs/model.md section 5): the
//! closed form for one stiffness, mass and coordination, and the block Gershgorin bound over
//! the translation and rotation of every free particle that the driver gathers pair by pair
//! (the exact limit of the same springs: [`crate::NetworkStiffness`]).

use crate::{Motion, Motions};
use grainbond_geom::math::Real;

/// `dt_crit = 2 / sqrt(2 k z / m)` for the stiffest pair spring `k` (N/m), the lightest
/// particle `m` (kg) and the largest coordination `z` (taken as at least 1).
///
/// Velocity Verlet is stable for a harmonic mode of angular frequency `omega` while
/// `omega dt < 2`. A pair of masses `m` on a spring `k` has `omega^2 = 2 k/m`; a particle
/// with `z` such springs has, by Gershgorin's bound on the network's stiffness matrix,
/// `omega^2 <= 2 k z/m`.
pub fn critical_time_step(k: Real, m: Real, z: usize) -> Real {
    let z = z.max(1) as Real;
    2.0 / (2.0 * k * z / m).sqrt()
}

/// The spring constants of a pair that set its highest frequencies (N/m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpringConstants {
    /// Normal spring.
    pub normal: Real,
    /// Tangential (shear) spring.
    pub tangential: Real,
    /// Rolling (bending) spring (zero when switched off).
    pub rolling: Real,
    /// Torsion spring (zero when switched off).
    pub torsion: Real,
}

impl SpringConstants {
    /// The stiffer of each of the two pairs' springs.
    pub fn max(self, other: SpringConstants) -> SpringConstants {
        SpringConstants {
            normal: self.normal.max(other.normal),
            tangential: self.tangential.max(other.tangential),
            rolling: self.rolling.max(other.rolling),
            torsion: self.torsion.max(other.torsion),
        }
    }
}

/// What the stability bound reads of the particles, by slot: masses (kg), inverse moments of
/// inertia, radii (m), and which are free (the others have no degrees of freedom).
#[derive(Clone, Copy, Debug)]
pub struct Spheres<'a> {
    /// Masses (kg).
    pub mass: &'a [Real],
    /// Inverse moments of inertia.
    pub inv_inertia: &'a [Real],
    /// Radii (m).
    pub radius: &'a [Real],
    /// Free, fixed or driven.
    pub motion: &'a Motions,
}

/// Block Gershgorin row sums of the mass-scaled stiffness matrix `M^-1/2 K M^-1/2`, per free
/// particle, for its translation and its rotation (`omega^2` is at most the largest); the
/// critical time step of a configuration whose `z` springs per particle differ in stiffness,
/// in lever and in the masses they join, where [`critical_time_step`] takes one of each.
///
/// A pair spring couples: translation to translation through `max(k_n, k_t)`; translation to
/// rotation through `k_t` with the lever `a` (the force acts at the contact point);
/// rotation to rotation through `k_t a_i a_j` and the rolling or torsion spring `k_r a_ij^2`.
/// Each coupling enters a row scaled by `1/sqrt(mass_row mass_column)`; held particles and
/// walls have no degrees of freedom, so their columns drop out.
///
/// The tangential spring, acting at the contact point, couples each sphere's rotation
/// (inertia `2/5 m a^2`) with a lever `a`, which makes the rotational mode the fastest (for one
/// pair of equal spheres, `omega^2 = 7 k_t/m` against `2 k_n/m` for the normal mode). For equal
/// spheres and normal springs only, the bound is docs/model.md's `2 k z/m`
/// ([`critical_time_step`]).
///
/// ```
/// use grainbond_integrate::{Motion, Motions, SpringConstants, Spheres, StabilityRows};
///
/// // Two equal free spheres on a normal spring only: omega^2 = 2 k/m.
/// let (m, a) = (1e-4, 2e-3);
/// let motion = Motions::from(vec![Motion::Free; 2]);
/// let inv_inertia = [1.0 / (0.4 * m * a * a); 2];
/// let spheres = Spheres { mass: &[m, m], inv_inertia: &inv_inertia, radius: &[a, a], motion: &motion };
/// let k = SpringConstants { normal: 1e5, ..SpringConstants::default() };
/// let mut rows = StabilityRows::new(2);
/// rows.add(&spheres, 0, Some(1), &k);
/// assert!((rows.critical_time_step(&spheres, 0, &k) - 2.0 / (2.0 * 1e5 / m).sqrt()).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityRows {
    translation: Vec<Real>,
    rotation: Vec<Real>,
}

impl StabilityRows {
    /// The rows of `n` particles, no springs added yet.
    pub fn new(n: usize) -> Self {
        Self { translation: vec![0.0; n], rotation: vec![0.0; n] }
    }

    fn max(&self) -> Real {
        self.translation.iter().chain(&self.rotation).cloned().fold(0.0, Real::max)
    }

    /// Adds a pair of particles `i` and `j` (or `i` against a wall) with springs `k`.
    pub fn add(&mut self, p: &Spheres, i: usize, j: Option<usize>, k: &SpringConstants) {
        let free = |i: usize| p.motion[i] == Motion::Free;
        let mut row = |a: usize, b: Option<usize>| {
            let (m, inertia, r) = (p.mass[a], 1.0 / p.inv_inertia[a], p.radius[a]);
            let reduced = b.map_or(r, |b| r * p.radius[b] / (r + p.radius[b]));
            let moment = k.rolling.max(k.torsion) * reduced * reduced;
            let mut translation = k.normal.max(k.tangential) / m + k.tangential * r / (m * inertia).sqrt();
            let mut rotation = (k.tangential * r * r + moment) / inertia + k.tangential * r / (inertia * m).sqrt();
            if let Some(b) = b.filter(|&b| free(b)) {
                let (m_b, inertia_b, r_b) = (p.mass[b], 1.0 / p.inv_inertia[b], p.radius[b]);
                translation +=
                    k.normal.max(k.tangential) / (m * m_b).sqrt() + k.tangential * r_b / (m * inertia_b).sqrt();
                rotation += (k.tangential * r * r_b + moment) / (inertia * inertia_b).sqrt()
                    + k.tangential * r / (inertia * m_b).sqrt();
            }
            self.translation[a] += translation;
            self.rotation[a] += rotation;
        };
        if free(i) {
            row(i, j);
        }
        if let Some(j) = j.filter(|&j| free(j)) {
            row(j, Some(i));
        }
    }

    /// `dt_crit = 2/omega_max` (s) of the pairs added, with a floor for a configuration with
    /// fewer contacts than it will have (a pour): one pair of the springs `stiffest` between
    /// two free copies of particle `lightest`. Infinite without particles or springs.
    pub fn critical_time_step(&self, p: &Spheres, lightest: usize, stiffest: &SpringConstants) -> Real {
        let omega_squared = if p.mass.is_empty() {
            0.0
        } else {
            let mut floor = StabilityRows::new(p.mass.len());
            floor.add_floor(p, lightest, stiffest);
            self.max().max(floor.max())
        };
        if omega_squared > 0.0 { 2.0 / omega_squared.sqrt() } else { Real::INFINITY }
    }

    /// Adds one pair between two copies of particle `i`, both free: the floor estimate.
    fn add_floor(&mut self, p: &Spheres, i: usize, k: &SpringConstants) {
        let (m, inertia, r) = (p.mass[i], 1.0 / p.inv_inertia[i], p.radius[i]);
        let moment = k.rolling.max(k.torsion) * 0.25 * r * r;
        self.translation[i] += 2.0 * k.normal.max(k.tangential) / m + 2.0 * k.tangential * r / (m * inertia).sqrt();
        self.rotation[i] +=
            2.0 * (k.tangential * r * r + moment) / inertia + 2.0 * k.tangential * r / (inertia * m).sqrt();
    }
}
