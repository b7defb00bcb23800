//! Pins the units of the hourglass checks of `cargo xtask validate` on a tiny instance: a
//! small hourglass (neck 8 mm) filled with a simple-cubic lattice of 2 mm beads instead of a
//! pour, so that it runs in seconds.
//! - the force-displacement curve of its pull (hourglass-rate, the paper's Figure 5) is
//!   snapshotted;
//! - the neighbour skin changes the cost, never the result (speed-accuracy): the curve is
//!   bitwise the same with three skins;
//! - the paper's grips put held and driven beads side by side at the neck plane, the grips kept
//!   clear of the neck (grips) leave every bead within the clearance out of both grips;
//! - the bonded coordination of the lattice is that of its nearest-neighbour pairs (rumpf).

use grainbond::{RunOutcome, run_scene};
use grainbond_bond::BondMaterial;
use grainbond_geom::math::Vector;
use grainbond_scene::{Diameters, HourglassSpec, LoadEnd, MotionSpec, ParticleSource, ParticleSpec, Scene, Stage};

const A: f64 = 1e-3;

fn spec() -> HourglassSpec {
    HourglassSpec {
        neck_diameter: 8e-3,
        base_diameter: 12e-3,
        cone_height: 8e-3,
        diameters: Diameters::Constant(2.0 * A),
        // A 1 mm bead's critical step is half a 2 mm bead's: below Table 1's 5.6e-6 s.
        time_step: 1e-6,
        // The lattice beads stand off the cone walls: 0.17 mm at the neck layer's corners, 0.62 mm
        // one layer away; 1.2 mm grips those, and not the layer above the neck into the lower
        // grip (1.32 mm off the lower cone's rim).
        grip_tolerance: 1.2e-3,
        pull_velocity: 1e-2,
        // Table 1's bonds are undamped: the few beads left hanging on a grip of so small a
        // sample ring at +-1 N after the failure, longer than the test should run.
        bond: BondMaterial { gamma_n: 0.2, gamma_s: 0.2, ..BondMaterial::default() },
        ..HourglassSpec::default()
    }
}

/// The lattice beads inside `spec`'s two cones, spacing one diameter, a layer at the neck plane.
fn lattice(spec: &HourglassSpec) -> Vec<ParticleSpec> {
    let (r, rb, h) = (0.5 * spec.neck_diameter, 0.5 * spec.base_diameter, spec.cone_height);
    let radius_at = |z: f64| if z <= h { rb + (r - rb) * z / h } else { r + (rb - r) * (z - h) / h };
    let n = (rb / (2.0 * A)).ceil() as i32;
    let layers = (h / (2.0 * A)).floor() as i32;
    let mut beads = Vec::new();
    for k in -layers..=layers {
        let z = h + 2.0 * A * k as f64;
        for i in -n..=n {
            for j in -n..=n {
                let (x, y) = (2.0 * A * i as f64, 2.0 * A * j as f64);
                // Inside the wall at the bead's lowest and highest points (the cones are convex
                // towards the neck, so those are the narrowest).
                let fits =
                    [z - A, z + A].iter().all(|&s| (0.0..=2.0 * h).contains(&s) && x.hypot(y) + A <= radius_at(s));
                if fits {
                    beads.push(ParticleSpec {
                        position: Vector::new(x, y, z),
                        radius: A,
                        material: "glass".into(),
                        velocity: Vector::zeros(),
                        spin: Vector::zeros(),
                        motion: MotionSpec::Free,
                    });
                }
            }
        }
    }
    beads
}

/// `spec`'s scene from the lattice instead of the pour, bonding pairs that touch to round-off.
fn scene(spec: &HourglassSpec) -> Scene {
    let mut scene = spec.scene();
    scene.stages.retain(|s| !matches!(s, Stage::Settle(_)));
    for stage in &mut scene.stages {
        match stage {
            Stage::Bond(bond) => bond.tolerance = 1e-9,
            Stage::Load(load) => {
                load.until = LoadEnd::Failure {
                    drop_fraction: 0.1,
                    confirm_displacement: 5e-6,
                    confirm_time: 0.0,
                    max_displacement: 1e-4,
                }
            }
            _ => {}
        }
    }
    scene.particles = vec![ParticleSource::Explicit(lattice(spec))];
    scene.output.final_checkpoint = false;
    scene.output.plot = false;
    scene
}

/// The scene up to its grips: bonding and the two Assign stages, which step nothing.
fn gripped(spec: &HourglassSpec) -> RunOutcome {
    let mut scene = scene(spec);
    let last_assign = scene
        .stages
        .iter()
        .rposition(
            |s| matches!(s, Stage::Assign(a) if a.group == "upper" && matches!(a.motion, Some(MotionSpec::Fixed))),
        )
        .unwrap();
    scene.stages.truncate(last_assign + 1);
    run_scene(&scene, None).unwrap()
}

/// The force curve of the pull, one point per micron of travel, 4 significant digits.
fn curve_text(outcome: &RunOutcome) -> String {
    let curve = &outcome.curves[0];
    let mut text = String::new();
    let mut next = 0.0;
    for (d, f) in curve.displacement.iter().zip(&curve.force) {
        if *d >= next - 1e-12 {
            text += &format!("{:5.1} um {:+.4e} N\n", d * 1e6, f);
            next += 1e-6;
        }
    }
    text
}

#[test]
fn the_tiny_hourglass_pulls_apart_and_its_curve_is_pinned() {
    let spec = spec();
    let outcome = run_scene(&scene(&spec), None).unwrap();
    let t = &outcome.summary.traction[0];
    assert!(t.failed, "the tiny hourglass did not fail within 100 um: {t:?}");
    // The paper's grips hold the neck layer's corner beads and drive those of the layer above,
    // bonded to them straight across: those bonds are stretched by the grip's travel itself and
    // break first, at C/k^b of travel (MODEL.md 4: k^b = 4 k_n a a/(a + a) for two 1 mm beads).
    let k_bond = 4.0 * 5.1e7 * A * A / (2.0 * A);
    let stretch = 0.42 / k_bond;
    assert!(
        (t.displacement_at_peak_m / stretch - 1.0).abs() < 0.01,
        "peak at {} m, C/k = {stretch} m",
        t.displacement_at_peak_m
    );
    assert!(t.peak_force_n > 4.0 * 0.42, "peak {} N: the four corner bonds at least", t.peak_force_n);
    insta::assert_snapshot!("tiny_hourglass_force_curve", curve_text(&outcome));
}

#[test]
fn the_neighbour_skin_changes_nothing_but_the_cost() {
    let spec = spec();
    let curves: Vec<String> = [Some(0.02 * A), None, Some(0.8 * A)]
        .into_iter()
        .map(|skin| {
            let mut scene = scene(&spec);
            scene.neighbor.skin = skin;
            curve_text(&run_scene(&scene, None).unwrap())
        })
        .collect();
    assert_eq!(curves[0], curves[1]);
    assert_eq!(curves[2], curves[1]);
}

#[test]
fn grips_clear_of_the_neck_leave_the_neck_free() {
    let spec = spec();
    let h = spec.cone_height;
    let d = spec.diameters.mean();
    let near_neck = |outcome: &RunOutcome, group: &str| {
        let g = outcome.world.group(group).unwrap();
        assert!(!g.members.is_empty(), "empty grip {group}");
        g.members.iter().filter(|&&id| (outcome.world.particle(id).unwrap().position.z - h).abs() <= d).count()
    };
    // The paper's grips: beads next to the neck wall belong to both grips, side by side.
    let paper = gripped(&spec);
    assert!(near_neck(&paper, "lower") > 0 && near_neck(&paper, "upper") > 0);
    // Clear of the neck by one diameter: no grip bead within it, and so no bond between them.
    let clear = gripped(&HourglassSpec { grip_clearance: d * (1.0 + 1e-9), ..spec.clone() });
    assert_eq!(near_neck(&clear, "lower"), 0);
    assert_eq!(near_neck(&clear, "upper"), 0);
    let w = &clear.world;
    let (lower, upper) = (&w.group("lower").unwrap().members, &w.group("upper").unwrap().members);
    let bonds = w.bond_forces();
    let ids = |pair: &[grainbond_geom::Slot; 2]| (w.id(pair[0]), w.id(pair[1]));
    assert!(
        bonds
            .iter()
            .map(|(pair, _)| ids(pair))
            .all(|(i, j)| !(lower.contains(&i) && upper.contains(&j) || upper.contains(&i) && lower.contains(&j)))
    );
}

#[test]
fn the_bonded_coordination_is_the_lattices() {
    let spec = spec();
    let beads = lattice(&spec);
    // Nearest-neighbour pairs of the lattice, counted directly.
    let pairs = (0..beads.len())
        .flat_map(|i| (i + 1..beads.len()).map(move |j| (i, j)))
        .filter(|&(i, j)| ((beads[i].position - beads[j].position).norm() - 2.0 * A).abs() < 1e-9)
        .count();
    let outcome = gripped(&spec);
    assert_eq!(outcome.summary.bonds.as_ref().unwrap().created, pairs);
}
