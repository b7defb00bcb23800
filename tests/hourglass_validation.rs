//! Pins the units of the hourglass checks of `cargo xtask validate` on a tiny instance: a
//! small hourglass (neck 8 mm) filled with a simple-cubic lattice of 2 mm beads instead of a
//! pour, so that it runs in seconds.
//! - the force-displacement curve of its pull (hourglass-rate, the paper's Figure 5) is
//!   snapshotted, and its first peak checked against the grip bonds that fail there: the drop at
//!   the peak is n C and it comes at C/k^b of travel; pulled ten times slower, the slope drops
//!   there by n k^b (docs/model.md section 4);
//! - the neighbour skin changes the cost, never the result (speed-accuracy): the curve is
//!   bitwise the same with three skins;
//! - the paper's grips put held and driven beads side by side at the neck plane, the grips kept
//!   clear of the neck (grips) leave every bead within the clearance out of both grips;
//! - the bonded coordination of the lattice is that of its nearest-neighbour pairs (rumpf).

use grainbond::{Checkpoint, RunControl, RunOutcome, resume, run_scene, run_scene_with};
use grainbond_bond::{BondMaterial, Damage, FractureEnergy, Softening};
use grainbond_geom::math::Vector;
use grainbond_scene::{
    Diameters, HourglassSpec, LoadEnd, MotionSpec, ParticleSource, ParticleSpec, Parting, Scene, Stage,
};

/// Bead radius (m).
const A: f64 = 1e-3;
/// Table 1's bond stiffness constant (N/m^2, the scaled reading) and strength (N).
const K_N: f64 = 5.1e7;
const C: f64 = 0.42;
/// Normal damping of the bonds (N s/m).
const GAMMA_N: f64 = 0.2;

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
        bond: BondMaterial { gamma_n: GAMMA_N, gamma_s: GAMMA_N, ..BondMaterial::default() },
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
                    parting: None,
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

/// The bond's normal spring constant (N/m), docs/model.md section 4 in the scaled reading:
/// `k^b = 4 k_n a_i a_j / (a_i + a_j)` for two beads of radius `A`.
fn bond_stiffness() -> f64 {
    4.0 * K_N * A * A / (A + A)
}

/// The grip bonds, counted on the gripped world: those that tie the driven grip to the rest,
/// and of them those whose other bead is in the held grip.
fn grip_bonds(spec: &HourglassSpec) -> (usize, usize) {
    let outcome = gripped(spec);
    let w = &outcome.world;
    let (lower, upper) = (&w.group("lower").unwrap().members, &w.group("upper").unwrap().members);
    let leaving: Vec<_> = w
        .bond_forces()
        .iter()
        .map(|([i, j], _)| (w.id(*i), w.id(*j)))
        .filter(|(i, j)| upper.contains(i) != upper.contains(j))
        .collect();
    let held = leaving.iter().filter(|(i, j)| lower.contains(i) || lower.contains(j)).count();
    (leaving.len(), held)
}

/// The fall of the force at the first peak (N): the peak, less the first stored force after it.
fn drop_at_peak(outcome: &RunOutcome) -> f64 {
    let curve = &outcome.curves[0];
    let (peak, at) = curve.peak;
    let after = curve.displacement.iter().position(|&d| d > at).unwrap();
    peak - curve.force[after]
}

/// The first peak is where the weakest section fails. In this lattice the paper's grips hold the
/// neck layer's four corner beads and drive those of the layer above, bonded to them straight
/// across: those four bonds are stretched by the grip's whole travel, every other bond of the
/// sample by a part of it (through free beads), so with one strength for all they are the
/// weakest section and break first, at C/k^b of travel. The rest of the sample carries the rest
/// of the peak: the 24 other grip bonds lead into free beads, and their load goes on rising.
/// Both ends of those four bonds move as prescribed, so their failure moves no free bead: the
/// force drops by exactly what they carried, n (k^b d + gamma_n v) with d within one stored
/// point (10 nm, 0.25 % of C/k^b) of C/k^b, less the rest's rise over that point (0.2 %); the
/// damping adds 0.5 % at 1 cm/s, so 1 % holds the drop to n C.
#[test]
fn the_tiny_hourglass_pulls_apart_and_its_curve_is_pinned() {
    let spec = spec();
    let (leaving, held) = grip_bonds(&spec);
    assert_eq!((leaving, held), (28, 4), "grip bonds leaving the driven grip, and of them to the held one");
    let outcome = run_scene(&scene(&spec), None).unwrap();
    let t = &outcome.summary.traction[0];
    assert!(t.failed, "the tiny hourglass did not fail within 100 um: {t:?}");
    let stretch = C / bond_stiffness();
    assert!(
        (t.displacement_at_peak_m / stretch - 1.0).abs() < 0.01,
        "peak at {} m, C/k = {stretch} m",
        t.displacement_at_peak_m
    );
    let strength = held as f64 * C;
    let drop = drop_at_peak(&outcome);
    assert!(
        (drop / strength - 1.0).abs() < 0.01,
        "the peak {} N drops by {drop} N, n C = {strength} N",
        t.peak_force_n
    );
    insta::assert_snapshot!("tiny_hourglass_force_curve", curve_text(&outcome));
}

/// Pulled at 1 mm/s the sample's elastic wave crosses it in a tenth of a micron of travel: the
/// free beads follow quasi-statically, the rest of the sample is a linear spring whose slope the
/// break of the four bonds between the grips leaves alone, and the slope drops there by their
/// stiffness n k^b: within 1 %, as the rest stays linear to its strain (4 um over 2 mm bonds, 0.2 %).
#[test]
fn at_a_quasi_static_pull_the_grip_bonds_stiffness_leaves_the_slope_at_the_peak() {
    let spec = HourglassSpec { pull_velocity: 1e-3, ..spec() };
    let (_, held) = grip_bonds(&spec);
    let outcome = run_scene(&scene(&spec), None).unwrap();
    let curve = &outcome.curves[0];
    let at = curve.peak.1;
    let slope = |from: f64, to: f64| {
        let (d, f): (Vec<f64>, Vec<f64>) =
            curve.displacement.iter().zip(&curve.force).filter(|&(&d, _)| (from..=to).contains(&d)).unzip();
        grainbond_suite::contact_cases::slope(&d, &f)
    };
    // Half a micron on each side of the peak, the second failure (near 6 um) well beyond.
    let (before, after) = (slope(at - 5e-7, at), slope(at + 1e-8, at + 5e-7));
    let stiffness = held as f64 * bond_stiffness();
    assert!(
        ((before - after) / stiffness - 1.0).abs() < 0.01,
        "slope {before} N/m before the peak, {after} N/m after: n k^b = {stiffness} N/m"
    );
    // And the force still drops by n C, the damping now a twentieth of a percent of it.
    let strength = held as f64 * C;
    let drop = drop_at_peak(&outcome);
    assert!((drop / strength - 1.0).abs() < 0.01, "drop {drop} N, n C = {strength} N");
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

/// The tiny hourglass pulled until separation: the residual is the weight its bonds hang on
/// the upper grip once parted, between the grip's own weight and all the beads'; and a run
/// stopped while it parts resumes to the same bits.
#[test]
fn the_tiny_hourglass_parts_and_a_run_stopped_while_parting_resumes_to_the_same_bits() {
    // Softening bonds keep the halves joined past the failure's confirmation, so that the
    // sample parts over many steps.
    let damage =
        Damage::Softening(Softening { fracture_energy: FractureEnergy::PerBond(1e-4), branch: Default::default() });
    let spec = HourglassSpec { bond: BondMaterial { damage, ..spec().bond }, ..spec() };
    let pulled_until = |parting| {
        let mut scene = scene(&spec);
        for stage in &mut scene.stages {
            if let Stage::Load(load) = stage {
                load.until = LoadEnd::Failure {
                    drop_fraction: 0.5,
                    confirm_displacement: 5e-6,
                    confirm_time: 0.0,
                    max_displacement: 5e-3,
                    parting,
                };
            }
        }
        scene
    };
    let (window, parting) =
        (pulled_until(None), pulled_until(Some(Parting { speed: 0.1, acceleration: 100.0, max_travel: 5e-3 })));
    let load_steps = |o: &RunOutcome| o.summary.stages.last().unwrap().steps;
    let to_failure = run_scene(&window, None).unwrap();
    let whole = tempfile::tempdir().unwrap();
    let parted = run_scene(&parting, Some(whole.path())).unwrap();
    let t = &parted.summary.traction[0];
    assert!(t.failed, "{t:?}");
    assert_eq!(t.hanging_weight_n, Some(t.residual_force_n), "parted: {t:?}");
    let g = 9.81;
    let weight_of = |members: &[grainbond_geom::ParticleId]| {
        let w = &parted.world;
        members.iter().map(|&id| w.particles.mass[w.slot(id).unwrap().index()]).sum::<f64>() * g
    };
    let grip = weight_of(&parted.world.group("upper").unwrap().members);
    let all = parted.world.particles.mass.iter().sum::<f64>() * g;
    assert!(grip <= t.residual_force_n && t.residual_force_n < all, "{grip} <= {} < {all} N", t.residual_force_n);
    assert!((t.strength_force_n - (t.peak_force_n - t.residual_force_n)).abs() < 1e-12);
    // The parting's steps: those of the parted pull's Load stage past the pull to the failure.
    let (failure, total) = (load_steps(&to_failure), load_steps(&parted));
    let w = &to_failure.summary.traction[0];
    assert_eq!(
        (w.peak_force_n, w.displacement_at_peak_m),
        (t.peak_force_n, t.displacement_at_peak_m),
        "the same pull to its failure"
    );
    assert!(total > failure + 100, "the parting took {} steps", total - failure);
    let stop_at = parted.summary.steps - total + failure + (total - failure) / 2;

    let stopped = tempfile::tempdir().unwrap();
    let control = RunControl { max_steps: Some(stop_at), ..RunControl::default() };
    run_scene_with(&parting, Some(stopped.path()), &control).unwrap_err();
    let checkpoint = Checkpoint::read(&stopped.path().join("checkpoint.ron")).unwrap();
    let resumed = resume(checkpoint, Some(stopped.path())).unwrap();
    for file in ["series.csv", "broken_bonds.csv"] {
        let read = |dir: &std::path::Path| std::fs::read(dir.join(file)).unwrap();
        assert!(read(whole.path()) == read(stopped.path()), "{file} differs");
    }
    let r = &resumed.summary.traction[0];
    assert_eq!((r.residual_force_n, r.peak_force_n, &r.method), (t.residual_force_n, t.peak_force_n, &t.method));
    assert_eq!(r.inertial_number, t.inertial_number);
}
