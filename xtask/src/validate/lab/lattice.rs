//! The elastic modulus, the servo and the Love-Weber stress on a bonded simple-cubic lattice
//! loaded along z between two platens, every face-neighbour pair bonded, no gravity.
//!
//! A chain of bonds of normal stiffness `k_n^b` at spacing `s` strains by `f/(k_n^b s)` under a
//! force `f` a chain; `n_x n_y` chains carry the platen's force over the area `n_x n_y s^2`, so
//! the lattice's modulus along a lattice axis is `E = k_n^b/s`: with the `Scaled` reading
//! (`k_n^b = 2 k_n a`, `s = 2 a`) the bond constant `k_n` itself. The lateral bonds carry
//! nothing (a central-force simple-cubic lattice has no Poisson effect), nor do the shear
//! springs. The strain is the best fit of the interior particles' displacements (`GroupStrain`,
//! the top and bottom layers left out), so the platen contacts' compliance is not in it; the
//! platens' own strain (their gap) takes it in series: each platen contact (`4 k_n a`, twice a
//! bond) is half a bond's compliance, so the `n_z` layers between the platens shorten as
//! `n_z` bonds would and the wall strain gives the same `E`. The top platen is servo-held at a
//! stress; at rest, its stress must be the target, and the Love-Weber stress over the box the
//! platens and the lattice's sides bound must be the platen's force over `n_x n_y s^2`
//! (equilibrium: the sum of branch vector times force over all contacts is the platens'
//! forces times their gap).

use super::Part;
use super::runner::{cached, lab_output};
use crate::Result;
use crate::validate::Context;
use crate::validate::result::{Table, Test, quantity};
use grainbond::RunOutcome;
use grainbond_geom::math::Vector;
use grainbond_scene::{Region, Scene, WallArea};
use serde::{Deserialize, Serialize};
use serde_json::json;

/// Beads along x, y and z.
const COUNTS: (u32, u32, u32) = (6, 6, 10);
/// Bead radius (m); the spacing is a diameter, so face neighbours touch.
const RADIUS: f64 = 1e-3;
/// The servo's target stress (Pa).
const TARGET: f64 = 1e4;
/// Tolerances: the modulus and the Love-Weber stress within 2 %, the servo within 1 %.
const MODULUS_TOLERANCE: f64 = 0.02;
const STRESS_TOLERANCE: f64 = 0.02;
const SERVO_TOLERANCE: f64 = 0.01;
/// Version of the stored record.
const RECORD: u32 = 1;

/// What the lattice run gave, at rest under the servo.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Lattice {
    /// The top platen's stress over `n_x n_y s^2` (Pa).
    wall_stress: f64,
    /// The interior particles' best-fit axial strain.
    group_strain: f64,
    /// The platens' strain: the relative shortening of their gap from touching the lattice.
    wall_strain: f64,
    /// The Love-Weber stress over the box between the platens and the lattice's sides (Pa):
    /// xx, yy, zz.
    love_weber: [f64; 3],
    /// Bonds made.
    bonds: usize,
}

/// The lattice scene: bonded, the top platen put on it and servo-held at [`TARGET`].
fn scene() -> Result<Scene> {
    let (nx, ny, nz) = COUNTS;
    let s = 2.0 * RADIUS;
    let area = f64::from(nx * ny) * s * s;
    let text = format!(
        r#"(
    name: "lab: bonded simple-cubic lattice under a servo platen",
    materials: {{
        "glass": (
            density: 2600.0,
            contact: (stiffness: Scaled, normal_damping: Restitution(0.3)),
            bond: Some((gamma_n: 0.5, thresholds: FromStrength(strength: 0.42, d_mean: {d}))),
        ),
    }},
    particles: [Lattice((origin: ({a}, {a}, {a}), spacing: {s}, counts: ({nx}, {ny}, {nz}), radius: {a}, material: "glass"))],
    walls: {{
        "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass"),
        "top": (shape: Plane((point: (0.0, 0.0, {high}), normal: (0.0, 0.0, -1.0))), material: "glass"),
    }},
    gravity: (0.0, 0.0, 0.0),
    time_step: Auto(0.5),
    record: (interval: 1e-3, probes: [WallStress("top", Fixed({area})), KineticEnergy]),
    stages: [
        Bond((material: "glass", tolerance: 1e-9)),
        Assign((group: "interior", select: Region(Box(min: (0.0, 0.0, {lo}), max: ({wx}, {wy}, {hi}))))),
        PlaceWall((wall: "top")),
        WallMotion((wall: "top", motion: Servo((target: Stress(stress: {TARGET:?}, area: Fixed({area})), max_speed: 0.01)))),
        Run((duration: 0.03)),
    ],
)"#,
        a = RADIUS,
        d = s,
        high = f64::from(nz) * s + s,
        lo = 1.5 * s,
        hi = (f64::from(nz) - 1.5) * s,
        wx = f64::from(nx) * s,
        wy = f64::from(ny) * s,
    );
    let mut scene = Scene::from_ron(&text, "validate lab lattice")?;
    scene.output = lab_output();
    Ok(scene)
}

/// The record of the lattice run.
fn derive(outcome: &RunOutcome) -> Result<Lattice> {
    let (nx, ny, nz) = COUNTS;
    let s = 2.0 * RADIUS;
    let world = &outcome.world;
    let area = f64::from(nx * ny) * s * s;
    let wall_stress = world.wall_stress("top", &WallArea::Fixed(area)).ok_or("no top platen")?;
    let group = world.group("interior").ok_or("no interior group")?;
    let group_strain = world.group_strain(group).ok_or("the interior spans no volume")?[(2, 2)];
    let gap = world.wall_gap("top", "floor", false).ok_or("no platens")?;
    let wall_strain = 1.0 - gap / (f64::from(nz) * s);
    let floor = world.wall("floor").ok_or("no floor")?.shape.anchor().z;
    let region = Region::Box {
        min: Vector::new(0.0, 0.0, floor),
        max: Vector::new(f64::from(nx) * s, f64::from(ny) * s, floor + gap),
    };
    let sigma = world.love_weber_stress(&region).ok_or("no Love-Weber stress")?;
    Ok(Lattice {
        wall_stress,
        group_strain,
        wall_strain,
        love_weber: [sigma[(0, 0)], sigma[(1, 1)], sigma[(2, 2)]],
        bonds: outcome.summary.bonds.as_ref().map_or(0, |b| b.created),
    })
}

/// `k_n^b` of two lattice beads: `4 k_n a a/(a + a)` from the scene's bond constant (`Scaled`).
fn bond_stiffness(scene: &Scene) -> Result<f64> {
    let bond = scene.materials.get("glass").and_then(|m| m.bond.as_ref()).ok_or("no bond material")?;
    Ok(4.0 * bond.k_n * RADIUS * RADIUS / (2.0 * RADIUS))
}

/// Runs the lattice and judges it.
pub fn run(ctx: &Context) -> Result<Part> {
    let scene = scene()?;
    let r = cached(ctx, "lattice", &scene, None, RECORD, derive)?;
    let bond_stiffness = bond_stiffness(&scene)?;
    let (nx, ny, nz) = COUNTS;
    let s = 2.0 * RADIUS;
    let expected = bond_stiffness / s;
    let from_group = r.wall_stress / r.group_strain;
    let from_walls = r.wall_stress / r.wall_strain;
    let tests = vec![
        Test::relative(
            "Young's modulus of the bonded lattice, interior best-fit strain (GroupStrain)",
            "a chain of bond springs: E = k_n^b/s",
            expected,
            from_group,
            "Pa",
            MODULUS_TOLERANCE,
        ),
        Test::relative(
            "Young's modulus of the bonded lattice, platens' strain (their gap)",
            "n_z - 1 bonds and two platen contacts (4 k_n a = 2 k_n^b each) in series: E = k_n^b/s",
            expected,
            from_walls,
            "Pa",
            MODULUS_TOLERANCE,
        ),
        Test::relative(
            "servo platen's stress at rest",
            "its target (WallMotion Servo, Stress over n_x n_y s^2)",
            TARGET,
            r.wall_stress,
            "Pa",
            SERVO_TOLERANCE,
        ),
        Test::relative(
            "Love-Weber sigma_zz over the box between the platens",
            "equilibrium: the platen's force over n_x n_y s^2",
            r.wall_stress,
            r.love_weber[2],
            "Pa",
            STRESS_TOLERANCE,
        ),
        Test::within(
            "Love-Weber sigma_xx and sigma_yy (largest)",
            "no lateral load: 0, within 2 % of the axial stress",
            (0.0, r.love_weber[0].abs().max(r.love_weber[1].abs())),
            "Pa",
            r.wall_stress,
            STRESS_TOLERANCE,
        ),
    ];
    let mut table = Table::new(
        format!("Bonded {nx} x {ny} x {nz} simple-cubic lattice, s = {s} m, at rest under the servo platen"),
        &["quantity", "value"],
    );
    for (name, value, unit) in [
        ("bonds made", r.bonds as f64, ""),
        ("k_n^b", bond_stiffness, "N/m"),
        ("platen stress", r.wall_stress, "Pa"),
        ("interior strain zz", r.group_strain, ""),
        ("platens' strain", r.wall_strain, ""),
        ("Love-Weber sigma_zz", r.love_weber[2], "Pa"),
    ] {
        table.row(vec![name.into(), quantity(value, unit)]);
    }
    Ok(Part {
        summary: format!(
            "lattice E {:.4e} Pa (interior), {:.4e} Pa (platens) against k_n^b/s = {expected:.4e} Pa",
            from_group, from_walls
        ),
        method: format!(
            "**Lattice.** A {nx} x {ny} x {nz} simple-cubic lattice of beads of radius {RADIUS} m, every touching \
             pair bonded (k_n^b = {:.4e} N/m, gamma_n^b = 0.5 N s/m so that it comes to rest), no gravity, on a \
             fixed floor; the top platen is put on it and servo-held at {TARGET} Pa over n_x n_y s^2 for 0.03 s. \
             At rest: E from the interior particles' best-fit strain (the top and bottom layers left out) and from \
             the platens' gap, against k_n^b/s (both within {} %); the platen's stress against its target (within \
             {} %); the Love-Weber stress over the box between the platens and the lattice's sides against the \
             platen's force over n_x n_y s^2 (within {} %).",
            bond_stiffness,
            100.0 * MODULUS_TOLERANCE,
            100.0 * SERVO_TOLERANCE,
            100.0 * STRESS_TOLERANCE
        ),
        tests,
        tables: vec![table],
        data: json!({
            "bond_stiffness_n_m": bond_stiffness, "wall_stress_pa": r.wall_stress,
            "group_strain": r.group_strain, "wall_strain": r.wall_strain, "love_weber_pa": r.love_weber,
            "modulus_interior_pa": from_group, "modulus_platens_pa": from_walls, "expected_pa": expected,
        }),
        ..Part::default()
    })
}
