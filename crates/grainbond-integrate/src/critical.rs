//! The critical time step of velocity Verlet for a spring network (MODEL.md section 5).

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
