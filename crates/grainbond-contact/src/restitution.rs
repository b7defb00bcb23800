//! Normal damping from a coefficient of restitution (docs/model.md section 3, "Restitution").

use grainbond_geom::math::Real;
use std::f64::consts::PI;

/// `gamma_n = -2 ln(e) sqrt(m_ij k_n / (pi^2 + ln(e)^2))`: the damping that gives the linear
/// spring-dashpot of stiffness `k_n` between bodies of reduced mass `m_ij` the restitution `e`
/// (in `(0, 1]`).
pub fn damping_for_restitution(e: Real, k_n: Real, reduced_mass: Real) -> Real {
    restitution_damping_factor(e) * (reduced_mass * k_n).sqrt()
}

/// The part of [`damping_for_restitution`] that depends on `e` alone,
/// `-2 ln(e) / sqrt(pi^2 + ln(e)^2)`: `gamma_n` is this times `sqrt(m_ij k_n)`.
pub fn restitution_damping_factor(e: Real) -> Real {
    let ln_e = e.ln();
    -2.0 * ln_e / (PI * PI + ln_e * ln_e).sqrt()
}

/// The inverse of [`damping_for_restitution`]: the restitution of the linear law,
/// `e = exp(-pi eta / omega)` with `eta = gamma/(2 m_ij)`, `omega = sqrt(k/m_ij - eta^2)`.
pub fn restitution_for_damping(gamma_n: Real, k_n: Real, reduced_mass: Real) -> Real {
    let eta = gamma_n / (2.0 * reduced_mass);
    let omega = (k_n / reduced_mass - eta * eta).sqrt();
    (-PI * eta / omega).exp()
}
