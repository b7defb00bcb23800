//! Contact properties of a pair of two materials.

use grainbond_contact::{ContactMaterial, NormalDamping};

/// The contact material acting between materials `a` and `b`: the arithmetic mean of every
/// constant (the materials' stiffness reading and damping kind must agree; the scene check
/// enforces it). A material against itself is itself.
pub fn mix(a: &ContactMaterial, b: &ContactMaterial) -> ContactMaterial {
    if a == b {
        return a.clone();
    }
    let mean = |x: f64, y: f64| 0.5 * (x + y);
    let normal_damping = match (a.normal_damping, b.normal_damping) {
        (NormalDamping::Restitution(x), NormalDamping::Restitution(y)) => NormalDamping::Restitution(mean(x, y)),
        (NormalDamping::Coefficient(x), NormalDamping::Coefficient(y)) => NormalDamping::Coefficient(mean(x, y)),
        (first, _) => first,
    };
    ContactMaterial {
        stiffness: a.stiffness,
        k_n: mean(a.k_n, b.k_n),
        k_t: mean(a.k_t, b.k_t),
        k_r: mean(a.k_r, b.k_r),
        k_o: mean(a.k_o, b.k_o),
        normal_damping,
        normal_law: a.normal_law,
        gamma_t: mean(a.gamma_t, b.gamma_t),
        gamma_r: mean(a.gamma_r, b.gamma_r),
        gamma_o: mean(a.gamma_o, b.gamma_o),
        mu_s: mean(a.mu_s, b.mu_s),
        mu_d: mean(a.mu_d, b.mu_d),
        mu_r: mean(a.mu_r, b.mu_r),
        mu_o: mean(a.mu_o, b.mu_o),
    }
}
