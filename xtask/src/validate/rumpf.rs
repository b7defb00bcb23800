//! `rumpf`: the micro-macro cross-check. Rumpf's estimate of the tensile strength of an
//! agglomerate of equal spheres held by bonds of strength `C` (H. Rumpf, "Zur Theorie der
//! Zugfestigkeit von Agglomeraten bei Kraftübertragung an Kontaktpunkten", Chemie Ingenieur
//! Technik 42 (1970) 538-540, after Rumpf 1962, "The strength of granules and agglomerates"):
//! `sigma = phi z C / (pi d^2)`, with `phi` the solid fraction, `z` the mean number of bonds per
//! sphere and `d` the sphere diameter; against the quasi-static sigma_M of the hourglass, with
//! `phi` and `z` measured on the packing itself.

use super::Context;
use super::hourglass::{
    POUR_SEEDS, PULL_HEADER, QUASI_STATIC, bookkeeping_test, describe, packing, pull_row, pull_scene, shared_pull,
    sigma,
};
use super::math::mean_sd;
use super::result::{Findings, Table, Test};
use crate::Result;
use grainbond_scene::{HourglassSpec, ParticleSpec};
use serde_json::json;
use std::f64::consts::PI;

/// Rumpf's tensile strength `phi z C / (pi d^2)` (Pa).
pub fn rumpf_strength(phi: f64, z: f64, c: f64, d: f64) -> f64 {
    phi * z * c / (PI * d * d)
}

/// Volume of the part of a sphere (centre height `zc`, radius `a`) between the planes
/// `z = z0` and `z = z1 > z0`: the difference of two spherical caps.
pub fn sphere_volume_between(zc: f64, a: f64, z0: f64, z1: f64) -> f64 {
    // Volume below height z: a cap of height t = z - (zc - a), clamped to [0, 2a].
    let below = |z: f64| {
        let t = (z - (zc - a)).clamp(0.0, 2.0 * a);
        PI * t * t * (3.0 * a - t) / 3.0
    };
    below(z1) - below(z0)
}

/// Volume of the hourglass between heights `z0 < z1` (m^3): each cone a frustum whose radius
/// varies linearly from the end diameter to the neck's.
pub fn device_volume_between(spec: &HourglassSpec, z0: f64, z1: f64) -> f64 {
    let (r, rb, h) = (0.5 * spec.neck_diameter, 0.5 * spec.base_diameter, spec.cone_height);
    let radius = |z: f64| if z <= h { rb + (r - rb) * z / h } else { r + (rb - r) * (z - h) / h };
    let frustum = |a: f64, b: f64| {
        let (ra, rb) = (radius(a), radius(b));
        PI * (b - a) / 3.0 * (ra * ra + ra * rb + rb * rb)
    };
    let (z0, z1) = (z0.clamp(0.0, 2.0 * h), z1.clamp(0.0, 2.0 * h));
    if z1 <= h || z0 >= h { frustum(z0, z1) } else { frustum(z0, h) + frustum(h, z1) }
}

/// Solid fraction of `particles` in the device between heights `z0` and `z1`.
pub fn solid_fraction(spec: &HourglassSpec, particles: &[ParticleSpec], z0: f64, z1: f64) -> f64 {
    let solid: f64 = particles.iter().map(|p| sphere_volume_between(p.position.z, p.radius, z0, z1)).sum();
    solid / device_volume_between(spec, z0, z1)
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let seeds = POUR_SEEDS;
    let base = HourglassSpec { pull_velocity: QUASI_STATIC, ..HourglassSpec::default() };
    let d = base.diameters.mean();
    let c = base.bond.thresholds.thresholds().c_n;
    let h = base.cone_height;
    let mut table = Table::new(
        format!(
            "Rumpf's estimate against sigma_M at {QUASI_STATIC:e} m/s; phi in the slab within one mean diameter of \
             the neck plane and in the lower three quarters of the device, z = 2 bonds / beads"
        ),
        &[
            "seed",
            "beads",
            "bonds",
            "z",
            "phi at the neck",
            "phi, device",
            "Rumpf sigma (kPa)",
            "sigma_M (kPa)",
            "sigma_M / Rumpf",
        ],
    );
    let mut runs = Table::new("The pulls", &PULL_HEADER);
    let mut ratios = Vec::new();
    let mut estimates = Vec::new();
    let mut measured = Vec::new();
    let mut data = Vec::new();
    let mut all = Vec::new();
    for &seed in &seeds {
        let spec = HourglassSpec { seed, ..base.clone() };
        let packing = packing(ctx, &spec)?;
        let label = format!("seed{seed}-v{QUASI_STATIC:e}");
        let p = shared_pull(ctx, &label, &pull_scene(&spec, &packing)?)?;
        let phi_neck = solid_fraction(&spec, &packing.particles, h - d, h + d);
        // The free surface of the pour lies near the top: the device's fraction is read below it.
        let phi_device = solid_fraction(&spec, &packing.particles, 0.0, 1.5 * h);
        let z = 2.0 * p.bonds_created as f64 / p.particles as f64;
        let estimate = rumpf_strength(phi_neck, z, c, d) / 1e3;
        let s = sigma(&p)?;
        table.row(vec![
            format!("{seed}"),
            format!("{}", p.particles),
            format!("{}", p.bonds_created),
            format!("{z:.3}"),
            format!("{phi_neck:.3}"),
            format!("{phi_device:.3}"),
            format!("{estimate:.2}"),
            format!("{s:.2}"),
            format!("{:.3}", s / estimate),
        ]);
        runs.row(pull_row(label.clone(), &p)?);
        data.push(json!({"seed": seed, "z": z, "phi_neck": phi_neck, "phi_device": phi_device,
            "rumpf_kpa": estimate, "sigma_m_kpa": s, "ratio": s / estimate}));
        ratios.push(s / estimate);
        estimates.push(estimate);
        measured.push(s);
        all.push((label, p));
    }
    let mut tests = bookkeeping_test(&all).into_iter().collect::<Vec<_>>();
    let (ratio, _) = mean_sd(&ratios);
    let largest = ratios.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    tests.push(Test::holds(
        "sigma_M below Rumpf's estimate, every seed",
        "Rumpf as an upper bound: every bond the section cuts carries its full strength C along the pull at once; \
         shear, bending, the neck's stress concentration and bonds failing one by one can only lower the strength",
        "0 < sigma_M / Rumpf <= 1",
        ratios.iter().map(|r| format!("{r:.3}")).collect::<Vec<_>>().join(", "),
        ratios.iter().all(|&r| r > 0.0) && largest <= 1.0,
    ));
    tests.push(Test::compare(
        format!("quasi-static sigma_M ({QUASI_STATIC:e} m/s), mean over seeds {seeds:?}"),
        "Rumpf: phi z C / (pi d^2), phi and z of the same packings, C = 0.42 N, d = 4 mm",
        mean_sd(&estimates).0,
        mean_sd(&measured).0,
        "kPa",
    ));
    Ok(Findings {
        title: "Micro-macro cross-check: Rumpf's estimate".into(),
        summary: format!("sigma_M / Rumpf estimate = {ratio:.3} (mean over seeds {seeds:?})"),
        method: format!(
            "Rumpf's theory of agglomerate strength (Rumpf 1962; H. Rumpf, Chem. Ing. Tech. 42 (1970) 538) takes a \
             plane section through a random packing of equal spheres of diameter d, solid fraction phi and \
             coordination z: the bonds it cuts per unit area, each carrying its strength C along the pull on \
             average, give sigma = phi z C/(pi d^2) (for a simple cubic lattice, phi = pi/6 and z = 6, exactly \
             C/d^2, one bond per d^2; a unit test checks it). Measured here on the settled packing: phi is the \
             volume of the beads (exact sphere-slab intersections) within one mean diameter of the neck plane \
             over the device's volume there, z = 2 N_bonds/N_beads of the bonding, d = {} mm the mean diameter, \
             C = {c} N. sigma_M is the hourglass at {QUASI_STATIC:e} m/s. {} Rumpf's estimate assumes every cut \
             bond fails at once in pure tension: an upper bound, judged on every seed; the ratio itself is \
             measured and says how far the hourglass is from that (bonds loaded in shear, the neck's stress \
             concentration, failure progressing bond by bond).",
            d * 1e3,
            describe(&base)
        ),
        tests,
        tables: vec![table, runs],
        figures: Vec::new(),
        notes: Vec::new(),
        data: json!(data),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rumpf_of_a_simple_cubic_lattice_is_one_bond_per_d_squared() {
        // Simple cubic: solid fraction pi/6, 6 bonds per sphere; a section normal to an axis cuts
        // one bond per d^2, each breaking at C in pure tension.
        let (c, d) = (0.42, 4e-3);
        let sigma = rumpf_strength(PI / 6.0, 6.0, c, d);
        assert!((sigma / (c / (d * d)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn sphere_slab_volumes_are_caps() {
        let a: f64 = 2e-3;
        let ball = 4.0 / 3.0 * PI * a.powi(3);
        assert!((sphere_volume_between(0.0, a, -1.0, 1.0) / ball - 1.0).abs() < 1e-12);
        assert!((sphere_volume_between(0.0, a, 0.0, 1.0) / ball - 0.5).abs() < 1e-12);
        assert_eq!(sphere_volume_between(0.0, a, 3e-3, 4e-3), 0.0);
        // A slab through the sphere against a midpoint sum of its discs.
        let (z0, z1) = (-0.5e-3, 1.2e-3);
        let n = 100_000;
        let dz = (z1 - z0) / n as f64;
        let sum: f64 = (0..n).map(|k| z0 + (k as f64 + 0.5) * dz).map(|z| PI * (a * a - z * z) * dz).sum();
        assert!((sphere_volume_between(0.0, a, z0, z1) / sum - 1.0).abs() < 1e-8);
    }

    #[test]
    fn device_volume_adds_up_to_the_two_cones() {
        let spec = HourglassSpec::default();
        let h = spec.cone_height;
        let whole = device_volume_between(&spec, 0.0, 2.0 * h);
        assert!((whole / spec.device_volume() - 1.0).abs() < 1e-12);
        let parts = device_volume_between(&spec, 0.0, 0.7 * h)
            + device_volume_between(&spec, 0.7 * h, 1.3 * h)
            + device_volume_between(&spec, 1.3 * h, 2.0 * h);
        assert!((parts / whole - 1.0).abs() < 1e-12);
        // A thin slab at the neck is a cylinder of the neck's diameter.
        let t = 1e-6;
        let slab = device_volume_between(&spec, h - t, h + t);
        assert!((slab / (PI * 0.25 * spec.neck_diameter.powi(2) * 2.0 * t) - 1.0).abs() < 1e-3);
    }
}
