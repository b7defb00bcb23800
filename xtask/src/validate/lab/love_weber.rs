//! The Love-Weber stress of a random bonded packing against the platens' force: the UCS sample
//! of `data/scenes/ucs.ron`, continued from the rate part's prepared sample (`ucs-prepared`)
//! and compressed at the slowest speed of that part to a short strain on the initial branch.
//!
//! The Love-Weber sum `S = sum_p sum_c b_pc (x) f_pc` (the branch from a particle's centre to
//! its contact point times the force on it, over every contact and bond) is taken over a box
//! that holds every particle: the floor's and the platen's planes and the square about the
//! sample's cylinder. Writing `b_pc = x_c - x_p`, an internal contact's two terms share the
//! contact point and carry opposite forces, so they cancel in `sum x_c (x) f`; what is left is
//! the walls' contacts and the particles' resultants, `sum_p f_pc = m_p (a_p - g)`:
//!
//! `S_zz = sum_walls z_c f_z - sum_p m_p z_p (a_z - g_z)`.
//!
//! With `z` measured from the floor, the floor's contacts add nothing (`z_c = 0`), the
//! platen's add `-F h` (its compressive force `F` at the gap `h`), and at rest (`a = 0`)
//! `sigma_zz V = -S_zz = F h - g_z sum_p m_p z_p`: the Love-Weber stress over the box's volume
//! `V` is the platen's force times the gap plus the weight's moment about the floor, whatever
//! the packing. Over the sample's own cylinder (the platen's area `A` times `h`) it reads
//! `sigma_zz V/(A h) = F/A - g_z sum_p m_p z_p/(A h)`: the platen's stress and the weight's
//! share. The sides are free: only the platens' friction (their contacts' `x_c f_x`) gives
//! `sigma_xx` and `sigma_yy`, which are reported.

use super::Part;
use super::rate::ucs_scene;
use super::runner::{cached, lab_output, prepared};
use crate::Result;
use crate::validate::Context;
use crate::validate::result::{Table, Test, quantity};
use grainbond::RunOutcome;
use grainbond_geom::math::Vector;
use grainbond_scene::{CompressEnd, Region, Scene, Stage, StressMeasure, WallArea, WallMotion};
use serde::{Deserialize, Serialize};
use serde_json::json;

/// The platen's speed (m/s): the slowest of the rate part.
const SPEED: f64 = 0.005;
/// The axial strain the compression stops at: on the initial, elastic branch (the stress first
/// drops near 8e-4 at this speed).
const STRAIN: f64 = 5e-4;
/// The Love-Weber stress against the platen's within 2 %.
const TOLERANCE: f64 = 0.02;
/// Version of the stored record.
const RECORD: u32 = 2;

/// What the compression left, at its last step.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Whole {
    /// The platen's and the floor's compressive normal forces (N).
    platen_force: f64,
    floor_force: f64,
    /// The platen's area (m^2) and the gap between the platens (m).
    area: f64,
    gap: f64,
    /// The box's volume (m^3).
    volume: f64,
    /// The sample's weight (N) and its moment about the floor, `-g_z sum m_p z_p` (N m).
    weight: f64,
    weight_moment: f64,
    /// The Love-Weber stress over the box (Pa): xx, yy, zz, yz, xz, xy.
    love_weber: [f64; 6],
    /// The axial strain reached, the bonds broken, the kinetic energy (J) and the particles in
    /// the box.
    strain: f64,
    bonds_broken: usize,
    kinetic_energy: f64,
    particles: usize,
}

/// `data/scenes/ucs.ron` up to its loading stage (the rate part's preparation), then the platen
/// at [`SPEED`] and its `Compress` stage to [`STRAIN`]; and the preparation.
fn scenes() -> Result<(Scene, Scene)> {
    let mut scene = ucs_scene()?;
    scene.output = lab_output();
    let k = scene.stages.iter().position(|s| matches!(s, Stage::Compress(_))).ok_or("no Compress stage")?;
    let Some(Stage::WallMotion(load)) = k.checked_sub(1).map(|j| &mut scene.stages[j]) else {
        return Err("no WallMotion just before the Compress stage".into());
    };
    let WallMotion::Velocity(v) = load.motion else { return Err("the loading wall moves by no Velocity".into()) };
    load.motion = WallMotion::Velocity(v / v.norm() * SPEED);
    let Stage::Compress(compress) = &mut scene.stages[k] else { unreachable!("found above") };
    compress.until = CompressEnd::Strain(STRAIN);
    scene.stages.truncate(k + 1);
    scene.validate()?;
    let mut prep = scene.clone();
    prep.stages.truncate(k - 1);
    Ok((scene, prep))
}

/// The loading wall, the opposite one and the platen's area of the `Compress` stage.
fn compression(scene: &Scene) -> Result<(String, String, WallArea)> {
    let Some(Stage::Compress(c)) = scene.stages.last() else { return Err("no Compress stage last".into()) };
    let StressMeasure::Area(area) = &c.stress else { return Err("the Compress stage's stress is no area".into()) };
    Ok((c.wall.clone(), c.opposite.clone(), area.clone()))
}

/// The record: the forces on the walls and the Love-Weber stress over the box bounded by the
/// floor's plane, the platen's and the square about the sample's cylinder (on the z axis, of the
/// platen's disc's diameter), which must hold every particle.
fn derive(outcome: &RunOutcome, scene: &Scene) -> Result<Whole> {
    let world = &outcome.world;
    let (platen, floor, area) = compression(scene)?;
    let WallArea::Disc(diameter) = area else { return Err("the platen's area is no disc".into()) };
    let a = world.wall_area(&area).ok_or("no platen area")?;
    let force = |wall: &str| world.wall_stress(wall, &area).map(|s| s * a).ok_or(format!("no wall {wall}"));
    let gap = world.wall_gap(&platen, &floor, false).ok_or("no platens")?;
    let base = world.wall(&floor).ok_or("no floor")?.shape.anchor().z;
    let r = diameter / 2.0;
    let region = Region::Box { min: Vector::new(-r, -r, base), max: Vector::new(r, r, base + gap) };
    let p = &world.particles;
    let particles = p.position.iter().filter(|x| region.contains(x)).count();
    if particles != p.len() {
        return Err(format!("the box holds {particles} of the {} particles", p.len()).into());
    }
    let sigma = world.love_weber_stress(&region).ok_or("no Love-Weber stress")?;
    let g = -world.gravity.z;
    let c = outcome.summary.compression.first().ok_or("no compression result")?;
    Ok(Whole {
        platen_force: force(&platen)?,
        floor_force: force(&floor)?,
        area: a,
        gap,
        volume: 4.0 * r * r * gap,
        weight: g * p.mass.iter().sum::<f64>(),
        weight_moment: g * p.mass.iter().zip(&p.position).map(|(m, x)| m * (x.z - base)).sum::<f64>(),
        love_weber: [sigma[(0, 0)], sigma[(1, 1)], sigma[(2, 2)], sigma[(1, 2)], sigma[(0, 2)], sigma[(0, 1)]],
        strain: c.final_strain,
        bonds_broken: outcome.summary.bonds.as_ref().map_or(0, |b| b.created - b.intact),
        kinetic_energy: world.kinetic_energy(),
        particles,
    })
}

/// Runs the compression and judges the Love-Weber stress.
pub fn run(ctx: &Context) -> Result<Part> {
    let (scene, prep) = scenes()?;
    let from = prepared(ctx, "ucs-prepared", &prep)?;
    let r = cached(ctx, "love-weber", &scene, Some(&from), RECORD, |o| derive(o, &scene))?;
    // Everything over the sample's cylinder, A h: the box's sums scaled by V/(A h).
    let cylinder = r.area * r.gap;
    let scaled = |s: f64| s * r.volume / cylinder;
    let platen_stress = r.platen_force / r.area;
    let expected = platen_stress + r.weight_moment / cylinder;
    let measured = scaled(r.love_weber[2]);
    let lateral = scaled(r.love_weber[0].abs().max(r.love_weber[1].abs()));
    let imbalance = r.floor_force - r.platen_force - r.weight;
    let tests = vec![
        Test::relative(
            "Love-Weber sigma_zz of the whole UCS sample, over its cylinder (sigma_zz V/(A h))",
            "equilibrium: the platen's force over its area plus the weight's share, F/A - g_z sum m_p z_p/(A h)",
            expected,
            measured,
            "Pa",
            TOLERANCE,
        ),
        Test::info(
            "Love-Weber sigma_xx and sigma_yy (largest), over the cylinder",
            "free sides: 0 but for the platens' friction",
            "0 Pa",
            format!("{} ({:.2} % of sigma_zz)", quantity(lateral, "Pa"), 100.0 * lateral / measured),
        ),
        Test::info(
            "the sample's net force: the floor's less the platen's less the weight",
            "quasi-static: 0 against the platen's force",
            "0 N",
            format!("{} ({:+.2} % of F)", quantity(imbalance, "N"), 100.0 * imbalance / r.platen_force),
        ),
    ];
    let mut table = Table::new(
        format!("The UCS sample at {} axial strain, platen at {SPEED} m/s", quantity(r.strain, "")),
        &["quantity", "value"],
    );
    table.row(vec!["particles in the box".into(), r.particles.to_string()]);
    table.row(vec!["bonds broken".into(), r.bonds_broken.to_string()]);
    for (name, value, unit) in [
        ("gap between the platens h", r.gap, "m"),
        ("box volume V", r.volume, "m^3"),
        ("cylinder volume A h", cylinder, "m^3"),
        ("platen's force F", r.platen_force, "N"),
        ("floor's force", r.floor_force, "N"),
        ("weight", r.weight, "N"),
        ("platen's stress F/A", platen_stress, "Pa"),
        ("weight's share -g_z sum m_p z_p/(A h)", r.weight_moment / cylinder, "Pa"),
        ("Love-Weber sigma_zz over the box", r.love_weber[2], "Pa"),
        ("Love-Weber sigma_zz V/(A h)", measured, "Pa"),
        ("Love-Weber sigma_xx V/(A h)", scaled(r.love_weber[0]), "Pa"),
        ("Love-Weber sigma_yy V/(A h)", scaled(r.love_weber[1]), "Pa"),
        (
            "Love-Weber sigma_yz, xz, xy V/(A h) (largest)",
            scaled(r.love_weber[3..].iter().fold(0.0, |m, s| s.abs().max(m))),
            "Pa",
        ),
        ("kinetic energy", r.kinetic_energy, "J"),
    ] {
        table.row(vec![name.into(), quantity(value, unit)]);
    }
    Ok(Part {
        summary: format!(
            "Love-Weber on the UCS sample {:+.2} % against the platen's stress and the weight",
            100.0 * (measured / expected - 1.0)
        ),
        method: format!(
            "**Love-Weber on a random packing.** The prepared UCS sample of data/scenes/ucs.ron (poured, \
             compacted, bonded, seated: the rate part's) is compressed at {SPEED} m/s to {STRAIN} axial strain, on \
             its initial, elastic branch (the stress first drops near 8e-4). At the last step the Love-Weber stress \
             is taken over the box bounded by the floor's and the platen's planes and the square about the \
             sample's cylinder; the box holds every particle. For such a region equilibrium turns the Love-Weber \
             sum into the walls' moments: an internal contact's two terms share the contact point and carry \
             opposite forces, the floor's contacts lie at z = 0 (z from the floor), and each particle's contact \
             forces balance its weight, so at rest sigma_zz V = F h - g_z sum m_p z_p for the platen's force F at \
             the gap h, whatever the packing and the box's volume V. Compared: sigma_zz V/(A h) (the Love-Weber \
             sum over every contact, bond and wall contact of the packing, over the sample's cylinder of the \
             platen's area A) against F/A - g_z sum m_p z_p/(A h) (the platen's force over its area, and the \
             weight's share), within {} %. Reported: sigma_xx and sigma_yy (free sides: only the platens' \
             friction loads them) and the sample's net force, the floor's less the platen's less the weight (0 \
             when quasi-static).",
            100.0 * TOLERANCE
        ),
        tests,
        tables: vec![table],
        data: json!({
            "speed_m_s": SPEED, "strain": r.strain, "platen_force_n": r.platen_force, "floor_force_n": r.floor_force,
            "area_m2": r.area, "gap_m": r.gap, "box_volume_m3": r.volume, "weight_n": r.weight,
            "weight_moment_n_m": r.weight_moment, "love_weber_pa": r.love_weber, "expected_pa": expected,
            "measured_pa": measured, "kinetic_energy_j": r.kinetic_energy,
        }),
        ..Part::default()
    })
}
