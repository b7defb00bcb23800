//! A grainbond sample as a LAMMPS run (GRANULAR + BPM packages), for `grainbond export
//! --lammps` and the cross-code check: a data file (`atom_style bpm/sphere`) and the
//! `bond_coeff` lines of `bond_style bpm/rotational` (one bond type a bond, so every bond keeps
//! its own constants). The cross-code check's input script, `data/lammps/pull.in`, holds both
//! grips, then drives one at a constant velocity and writes the pulling force and the intact
//! bonds every step; `grainbond export` writes its own ([`super::script`]).
//!
//! Atom ids: a particle's id plus one where the world holds particle 0 (LAMMPS's ids start at
//! 1), its id itself otherwise (so a LAMMPS sample read into grainbond is written back with its
//! own ids).
//!
//! The mapping (docs/model.md sections 3 and 4 against `bond_bpm_rotational.cpp`, 22Jul2025):
//! - bonds: the shear arm at half the bond on both beads, grainbond's `ContactPoint::Midpoint`
//!   (refused otherwise); `Kr = k_n^b`, `Ks = k_s^b` (N/m, `normalize no`), bending
//!   `Kb = a_ij a'_ij k_r^b` with `a'_ij` of the midpoint contact, and torsion
//!   `Kt = a_ij^2 k_o^b` (N m/rad: grainbond's moment is `a_ij k xi` with
//!   `xi = a'_ij theta` or `a_ij psi`), `Fcr = C_n`, `Fcs = C_s`, `Tcb = C_r`, `Tct = C_o`; the
//!   break rule of bpm/rotational is grainbond's `LinearSum` (`Fr/Fcr + |Fs|/Fcs + |Tb|/Tcb +
//!   |Tt|/Tct >= 1`, `Fr` signed, tension positive), `smooth no`. Only undamped bonds referred to
//!   creation map: bpm/rotational takes the geometry of its first run as the stress-free state.
//! - contacts: `gran/hooke/history` has one `Kn`, `Kt` and `gamma_n` for all pairs, so they are
//!   grainbond's pair values at the mean pair factor and mean reduced mass of the bonded pairs;
//!   `limit_damping` makes it repulsive only; no tangential damping, one friction coefficient,
//!   no rolling or twisting resistance (grainbond's `mu_r = mu_o = 0` give none either).

use super::Result;
use crate::World;
use grainbond_bond::{BondReference, Criterion};
use grainbond_contact::{ContactMaterial, NormalDamping, NormalLaw, restitution_damping_factor};
use grainbond_geom::math::Vector;
use grainbond_geom::{ContactPoint, PairGeometry, Slot};
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;

/// A bond counts as loaded at export above this fraction of its tensile strength.
const STRESS_FREE: f64 = 1e-9;

/// `gran/hooke/history`'s constants for a grainbond contact material.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ContactMapping {
    /// Normal stiffness `Kn` (N/m).
    pub kn: f64,
    /// Tangential stiffness `Kt` (N/m).
    pub kt: f64,
    /// Normal damping `gamma_n` (1/s): LAMMPS's dashpot is `m_eff gamma_n v_n`.
    pub gamma_n: f64,
    /// Coulomb friction `xmu`.
    pub mu: f64,
    /// Mean pair factor of the bonded pairs (`4 a_i a_j/(a_i + a_j)`, m; 1 when absolute).
    pub pair_factor: f64,
    /// Mean reduced mass of the bonded pairs (kg).
    pub reduced_mass: f64,
    /// grainbond's smallest and largest pair `k_n` over the bonded pairs (N/m).
    pub kn_range: [f64; 2],
}

impl ContactMapping {
    /// The same contact with normal stiffness `kn` (N/m): `Kt` in the same ratio, `gamma_n` for
    /// the same restitution at the same mass (it goes as `sqrt(Kn)`).
    pub fn with_kn(&self, kn: f64) -> ContactMapping {
        let ratio = kn / self.kn;
        ContactMapping { kn, kt: self.kt * ratio, gamma_n: self.gamma_n * ratio.sqrt(), ..*self }
    }
}

/// `bond_style bpm/rotational` coefficients of one bond (SI units).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct BondCoefficients {
    /// Normal stiffness `Kr` (N/m).
    pub kr: f64,
    /// Shear stiffness `Ks` (N/m).
    pub ks: f64,
    /// Torsion stiffness `Kt` (N m/rad).
    pub kt: f64,
    /// Bending stiffness `Kb` (N m/rad).
    pub kb: f64,
    /// Tensile strength `Fcr` (N).
    pub fcr: f64,
    /// Shear strength `Fcs` (N).
    pub fcs: f64,
    /// Torsion strength `Tct` (N m).
    pub tct: f64,
    /// Bending strength `Tcb` (N m).
    pub tcb: f64,
}

/// A grainbond world written for LAMMPS.
#[derive(Clone, Debug, Serialize)]
pub struct Sample {
    /// Atoms.
    pub atoms: usize,
    /// Atoms of the held and of the driven grip.
    pub grips: [usize; 2],
    /// Intact bonds, each its own bond type.
    pub bonds: Vec<BondCoefficients>,
    /// The contact constants.
    pub contact: ContactMapping,
    /// Time step (s).
    pub dt: f64,
    /// Gravity's magnitude (m/s^2, along -z).
    pub gravity: f64,
    /// The data file's text.
    #[serde(skip)]
    data: String,
    /// The `bond_coeff` lines.
    #[serde(skip)]
    coeffs: String,
}

impl Sample {
    /// The same sample with other contact constants.
    pub fn with_contact(&self, contact: ContactMapping) -> Sample {
        Sample { contact, ..self.clone() }
    }
}

impl Sample {
    /// The data file's text.
    pub fn data(&self) -> &str {
        &self.data
    }

    /// The `bond_coeff` lines (an include file: bpm styles need the box before them).
    pub fn coeffs(&self) -> &str {
        &self.coeffs
    }
}

/// Writes `world` as a LAMMPS sample: the members of group `held` become atom type 2, of
/// `driven` type 3, the others type 1; the box leaves `margin` (m) around the particles.
/// Fails on what LAMMPS cannot be given the same way (see the module documentation).
pub fn export(world: &World, contact: &ContactMaterial, [held, driven]: [&str; 2], margin: f64) -> Result<Sample> {
    let n = world.particles.len();
    let mut kind = vec![1u8; n];
    let mut grips = [0usize; 2];
    for (k, (name, mark)) in [(held, 2u8), (driven, 3u8)].into_iter().enumerate() {
        let group = world.group(name).ok_or_else(|| format!("the world has no group `{name}`"))?;
        for &id in &group.members {
            let slot = world.slot(id).ok_or_else(|| format!("group `{name}` names a missing particle"))?.index();
            if kind[slot] != 1 {
                return Err(format!("particle {} is in both grips", id.index()).into());
            }
            kind[slot] = mark;
            grips[k] += 1;
        }
    }
    export_types(world, contact, kind, grips, margin)
}

/// Writes `world` as a LAMMPS sample of atom types by motion: 1 free, 2 fixed (`grips[0]` of
/// the sample counts them); a driven particle is refused. The box leaves `margin` (m) around
/// the particles.
pub fn export_by_motion(world: &World, contact: &ContactMaterial, margin: f64) -> Result<Sample> {
    let p = &world.particles;
    let mut kind = vec![1u8; p.len()];
    for (s, kind) in kind.iter_mut().enumerate() {
        match p.motion[s] {
            grainbond_integrate::Motion::Free => {}
            grainbond_integrate::Motion::Fixed => *kind = 2,
            grainbond_integrate::Motion::Driven(_) => {
                return Err(format!(
                    "particle {} is driven at its bonded state: the export writes free and fixed atoms",
                    world.id(Slot(s as u32))
                )
                .into());
            }
        }
    }
    let fixed = kind.iter().filter(|&&k| k == 2).count();
    export_types(world, contact, kind, [fixed, 0], margin)
}

/// Writes `world` as a LAMMPS sample of the atom types `kind` (by slot).
fn export_types(
    world: &World,
    contact: &ContactMaterial,
    kind: Vec<u8>,
    grips: [usize; 2],
    margin: f64,
) -> Result<Sample> {
    let p = &world.particles;
    let n = p.len();
    if world.gravity.x != 0.0 || world.gravity.y != 0.0 || world.gravity.z > 0.0 {
        return Err(format!("the template takes gravity along -z, not {:?}", world.gravity).into());
    }
    let bonds = world.bonds.as_ref().ok_or("the world has no bonds to export")?;
    let material = &bonds.material;
    if material.criterion != Criterion::LinearSum {
        return Err(format!("bpm/rotational breaks on the linear sum; the bonds use {:?}", material.criterion).into());
    }
    if material.contact_point != ContactPoint::Midpoint {
        return Err(format!(
            "bpm/rotational's shear arm is half the bond on both beads: the bonds must use contact_point Midpoint, not \
             {:?}",
            material.contact_point
        )
        .into());
    }
    if material.reference != BondReference::Creation {
        return Err("bpm/rotational's bonds are stress-free at their first run: the reference must be Creation".into());
    }
    if [material.gamma_n, material.gamma_s, material.gamma_r, material.gamma_o].iter().any(|g| *g != 0.0) {
        return Err("the export maps undamped bonds only (bpm/rotational's dampers differ from grainbond's)".into());
    }
    let offset = usize::from(world.slot(grainbond_geom::ParticleId(0)).is_some());
    let id = |slot: u32| world.id(Slot(slot)).index() + offset;
    let (mut lines, mut coefficients) = (String::new(), Vec::new());
    let (mut factors, mut masses) = (0.0, 0.0);
    let mut factor_range = [f64::INFINITY, f64::NEG_INFINITY];
    for k in 0..bonds.store.len() {
        if bonds.store.is_broken(k) {
            continue;
        }
        let (i, j) = bonds.store.pair(k);
        let (a_i, a_j) = (p.radius[i as usize], p.radius[j as usize]);
        let state = bonds.store.state(k);
        let distance = (p.position[i as usize] - p.position[j as usize]).norm();
        let params = material.pair_parameters(bonds.reading, a_i, a_j);
        let t = state.thresholds;
        let stretch = params.k_n * (distance - (a_i + a_j - state.delta_0));
        let springs = state.xi_s.norm() + state.xi_r.norm() + state.xi_o.norm();
        if stretch.abs() > STRESS_FREE * t.c_n || springs != 0.0 {
            return Err(format!(
                "bond {}-{} is loaded (f_n = {stretch:e} N, springs {springs:e} m): bpm/rotational takes the first \
                 run's geometry as stress-free, so export the world where the bonds were made",
                id(i),
                id(j)
            )
            .into());
        }
        // The bond's geometry at creation, where bpm/rotational's angles start.
        let created = PairGeometry::between_spheres(Vector::z(), a_i + a_j - state.delta_0, a_i, a_j);
        let created = material.contact_point.place(created);
        let (a_ij, corrected) = (created.reduced_radius, created.reduced_corrected_radius);
        coefficients.push(BondCoefficients {
            kr: params.k_n,
            ks: params.k_s,
            kt: a_ij * a_ij * params.k_o,
            kb: a_ij * corrected * params.k_r,
            fcr: t.c_n,
            fcs: t.c_s,
            tct: t.c_o,
            tcb: t.c_r,
        });
        writeln!(lines, "{} {} {} {}", coefficients.len(), coefficients.len(), id(i), id(j))?;
        let factor = bonds.reading.pair_factor(a_i, Some(a_j));
        factors += factor;
        factor_range = [factor_range[0].min(factor), factor_range[1].max(factor)];
        masses += p.mass[i as usize] * p.mass[j as usize] / (p.mass[i as usize] + p.mass[j as usize]);
    }
    if coefficients.is_empty() {
        return Err("the world has no intact bond".into());
    }
    let bonded = coefficients.len() as f64;
    let contact = contact_mapping(contact, factors / bonded, masses / bonded, factor_range)?;
    let (lo, hi) = bounds(world, margin);
    let mut data = format!(
        "LAMMPS data file: grainbond sample at t = {:e} s (crates/grainbond/src/export/lammps.rs)\n\n{n} atoms\n3 atom types\n{} \
         bonds\n{} bond types\n\n{:e} {:e} xlo xhi\n{:e} {:e} ylo yhi\n{:e} {:e} zlo zhi\n\nAtoms # bpm/sphere\n\n",
        world.time,
        coefficients.len(),
        coefficients.len(),
        lo.x,
        hi.x,
        lo.y,
        hi.y,
        lo.z,
        hi.z
    );
    // One molecule: the sample. Columns: id molecule type diameter density x y z.
    for (s, kind) in kind.iter().enumerate() {
        let (a, x) = (p.radius[s], p.position[s]);
        let density = p.mass[s] / (4.0 / 3.0 * PI * a * a * a);
        writeln!(data, "{} 1 {kind} {:e} {:e} {:e} {:e} {:e}", id(s as u32), 2.0 * a, density, x.x, x.y, x.z)?;
    }
    data.push_str("\nVelocities\n\n");
    for s in 0..n {
        let (v, w) = (p.velocity[s], p.spin[s]);
        writeln!(data, "{} {:e} {:e} {:e} {:e} {:e} {:e}", id(s as u32), v.x, v.y, v.z, w.x, w.y, w.z)?;
    }
    data.push_str("\nBonds\n\n");
    data.push_str(&lines);
    let mut coeffs = String::new();
    for (k, c) in coefficients.iter().enumerate() {
        // Then the four dampers, all zero.
        writeln!(
            coeffs,
            "bond_coeff {} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} 0 0 0 0",
            k + 1,
            c.kr,
            c.ks,
            c.kt,
            c.kb,
            c.fcr,
            c.fcs,
            c.tct,
            c.tcb
        )?;
    }
    Ok(Sample { atoms: n, grips, bonds: coefficients, contact, dt: world.dt, gravity: -world.gravity.z, data, coeffs })
}

/// The contact constants at the mean bonded pair (`factor`, m; `reduced_mass`, kg), the pair
/// factors ranging over `range`.
fn contact_mapping(c: &ContactMaterial, factor: f64, reduced_mass: f64, range: [f64; 2]) -> Result<ContactMapping> {
    if c.mu_s != c.mu_d || c.mu_r != 0.0 || c.mu_o != 0.0 || c.gamma_t != 0.0 {
        return Err("gran/hooke/history has one friction coefficient, no rolling or twisting resistance and the \
                    export no tangential damping: the material needs mu_s = mu_d, mu_r = mu_o = 0, gamma_t = 0"
            .into());
    }
    if c.normal_law != NormalLaw::RepulsiveOnly {
        return Err("the template's contact is repulsive only (limit_damping)".into());
    }
    let kn = c.k_n * factor;
    let gamma = match c.normal_damping {
        NormalDamping::Restitution(e) => restitution_damping_factor(e) * (reduced_mass * kn).sqrt(),
        NormalDamping::Coefficient(g) => g,
    };
    Ok(ContactMapping {
        kn,
        kt: c.k_t * factor,
        gamma_n: gamma / reduced_mass,
        mu: c.mu_s,
        pair_factor: factor,
        reduced_mass,
        kn_range: range.map(|f| c.k_n * f),
    })
}

/// The box: the particles' extent with `margin` beyond the largest radius.
fn bounds(world: &World, margin: f64) -> (Vector, Vector) {
    let p = &world.particles;
    let pad = Vector::repeat(p.largest_radius() + margin);
    let (mut lo, mut hi) = (Vector::repeat(f64::INFINITY), Vector::repeat(f64::NEG_INFINITY));
    for x in &p.position {
        lo = lo.inf(x);
        hi = hi.sup(x);
    }
    (lo - pad, hi + pad)
}
