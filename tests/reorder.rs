//! Pins the Morton reordering of scattered particles (issue: performance): a random packing of
//! 5,000 bonded beads, listed in scrambled order, is stored along the Morton curve at its first
//! neighbour-list build. It then moves as the same packing kept in scene order does (positions
//! by id to a nanometre after 300 steps, the same bonds and contacts), selections by id take
//! the same beads, its bonds lie close in memory, and a checkpoint of it resumes bitwise.

mod common;

use grainbond::World;
use grainbond_geom::{ParticleId, Slot};

/// The beads of a random packing, listed in a scrambled order (`7919 k mod 5000`).
fn scrambled_beads() -> String {
    let packing = common::scene(
        r#"Scene(
        name: "packing",
        materials: { "glass": (density: 2600.0) },
        particles: [RandomBox((min: (0.0, 0.0, 0.0), max: (0.08, 0.08, 0.08), count: 5000,
            diameters: Uniform(3.6e-3, 4e-3), material: "glass", seed: 3))],
        time_step: Fixed(1e-6),
        stages: [Run((duration: 1e-6))],
    )"#,
    );
    let beads = packing.build_particles().unwrap();
    let beads: Vec<String> = (0..beads.len())
        .map(|k| &beads[k * 7919 % beads.len()])
        .map(|b| {
            format!(
                "(position: ({:?}, {:?}, {:?}), radius: {:?}, material: \"glass\")",
                b.position.x, b.position.y, b.position.z, b.radius
            )
        })
        .collect();
    beads.join(",\n")
}

fn scene(reorder: bool) -> grainbond_scene::Scene {
    common::scene(&format!(
        r#"Scene(
        name: "scattered",
        materials: {{ "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.5), mu_r: 0.1, mu_o: 0.1),
            bond: Some((thresholds: FromStrength(strength: 50.0, d_mean: 4e-3))),
        ) }},
        particles: [Explicit([{beads}])],
        walls: {{ "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") }},
        neighbor: (reorder: {reorder}),
        time_step: Auto(0.3),
        stages: [
            Bond((material: "glass", tolerance: 1.5e-3)),
            Assign((group: "held", select: Ids([0, 1, 4999]), motion: Some(Fixed))),
            Run((duration: 1e-3)),
        ],
        output: (final_checkpoint: false, plot: false),
    )"#,
        beads = scrambled_beads(),
    ))
}

fn run(reorder: bool) -> World {
    let outcome = grainbond::run_scene(&scene(reorder), None).unwrap();
    assert!(outcome.summary.steps >= 300, "only {} steps", outcome.summary.steps);
    outcome.world
}

/// The mean index distance of the bonded pairs over `N^(2/3)`.
fn scatter(world: &World) -> f64 {
    let store = &world.bonds.as_ref().unwrap().store;
    let spread: f64 = (0..store.len()).map(|k| store.pair(k)).map(|(i, j)| (j - i) as f64).sum();
    spread / store.len() as f64 / (world.particles.len() as f64).powf(2.0 / 3.0)
}

#[test]
fn reordered_packing_moves_as_the_one_in_scene_order() {
    let (kept, sorted) = (run(false), run(true));
    let n = kept.particles.len();
    let slots = || (0..n as u32).map(Slot);
    assert!(slots().all(|slot| kept.id(slot).0 == slot.0));
    assert!(slots().filter(|&slot| sorted.id(slot).0 != slot.0).count() > n / 2, "the packing was reordered");
    assert!(scatter(&kept) > 2.0 && scatter(&sorted) < 1.0, "bonds {} -> {}", scatter(&kept), scatter(&sorted));

    let (b_kept, b_sorted) = (kept.bonds.as_ref().unwrap(), sorted.bonds.as_ref().unwrap());
    assert!(b_kept.store.len() > n, "a bonded packing: {} bonds", b_kept.store.len());
    assert_eq!(b_sorted.store.len(), b_kept.store.len());
    assert_eq!(b_sorted.store.intact(), b_kept.store.intact());
    assert_eq!(sorted.contact_count(), kept.contact_count());
    let mut largest_motion: f64 = 0.0;
    let initial = grainbond_scene::Scene::build_particles(&scene(false)).unwrap();
    for id in (0..n as u32).map(ParticleId) {
        let (a, b) = (kept.particle(id).unwrap(), sorted.particle(id).unwrap());
        assert!((a.position - b.position).norm() < 1e-9, "bead {id}: {} vs {}", a.position, b.position);
        assert_eq!(a.radius, b.radius);
        largest_motion = largest_motion.max((a.position - initial[id.index()].position).norm());
    }
    assert!(largest_motion > 1e-7, "the packing moved: {largest_motion} m");
    let held = [ParticleId(0), ParticleId(1), ParticleId(4999)];
    assert_eq!(sorted.group("held").unwrap().members, held);
    for id in held {
        assert_eq!(sorted.particle(id).unwrap().velocity, grainbond_geom::math::Vector::zeros());
    }

    // A checkpoint of the reordered world resumes bitwise.
    let mut resumed: World = ron::from_str(&ron::to_string(&sorted).unwrap()).unwrap();
    resumed.restore();
    let mut stepped = sorted;
    for _ in 0..20 {
        stepped.step();
        resumed.step();
    }
    assert!(ron::to_string(&stepped).unwrap() == ron::to_string(&resumed).unwrap(), "resumed run differs");
}

/// 2,600 dimers (5,200 beads), each a bonded pair lying on a floor, listed in a scrambled order
/// and dropped with scattered velocities and spins; some bonds break as they land. Every bead
/// sums one bond (or, once it broke, one contact) and one wall, and the left bead of a dimer has
/// the lower id, so that it comes first in both storage orders (the Morton order is monotone in
/// x): a pair evaluated from its other side would differ in the last bits, a sum of several
/// interactions taken in another order too. Nothing else of where a bead is stored may change a
/// bit of what is recorded.
fn dimers(reorder: bool) -> grainbond_scene::Scene {
    const ROWS: usize = 52; // dimers along y; 50 along x
    let count = ROWS * 50;
    let mut beads = vec![String::new(); 2 * count];
    let mut seed: u64 = 12345;
    let mut uniform = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for d in 0..count {
        let (x, y) = (0.016 * (d % 50) as f64, 0.012 * (d / 50) as f64);
        let z = 0.0022 + 0.0002 * uniform();
        let velocity = (0.02 * (uniform() - 0.5), 0.02 * (uniform() - 0.5), -0.1 - 0.6 * uniform());
        let spin = (20.0 * (uniform() - 0.5), 20.0 * (uniform() - 0.5), 20.0 * (uniform() - 0.5));
        // The dimer's beads are listed at 7919 (2d + k) mod N, k = 0, 1, far apart in the list;
        // the left bead takes the lower place.
        let (a, b) = (2 * d * 7919 % (2 * count), (2 * d + 1) * 7919 % (2 * count));
        for (listed, dx) in [(a.min(b), 0.0), (a.max(b), 0.004)] {
            beads[listed] = format!(
                "(position: ({:?}, {y:?}, {z:?}), radius: 0.002, material: \"glass\", velocity: {velocity:?}, \
                 spin: {spin:?})",
                x + dx
            );
        }
    }
    common::scene(&format!(
        r#"Scene(
        name: "dimers",
        materials: {{ "glass": (
            density: 2600.0,
            contact: (normal_damping: Restitution(0.5)),
            bond: Some((strength: Normal(mean: 0.5, std_dev: 0.3, floor: 0.01), strength_seed: 4,
                thresholds: FromStrength(strength: 0.5, d_mean: 4e-3))),
        ) }},
        particles: [Explicit([{beads}])],
        walls: {{ "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") }},
        neighbor: (reorder: {reorder}),
        time_step: Auto(0.3),
        record: (interval: 1e-4, probes: [ParticlePosition(17), ParticleVelocity(4000), ParticleSpin(5199),
            GroupForce("held"), WallForce("floor"), KineticEnergy, Contacts, BondsIntact, BondsBroken]),
        stages: [
            Bond((material: "glass", tolerance: 1e-9)),
            Assign((group: "held", select: Ids([3, 2000, 5100]), motion: Some(Fixed))),
            Run((duration: 3e-3)),
        ],
        output: (final_checkpoint: false, plot: false),
    )"#,
        beads = beads.join(",\n")
    ))
}

/// The bond strengths of a world by pair of particle ids.
fn strengths_by_ids(world: &World) -> Vec<((ParticleId, ParticleId), f64)> {
    let store = &world.bonds.as_ref().unwrap().store;
    let mut strengths: Vec<_> = (0..store.len())
        .map(|k| {
            let (i, j) = store.pair(k);
            let (a, b) = (world.id(Slot(i)), world.id(Slot(j)));
            ((a.min(b), a.max(b)), store.state(k).thresholds.c_n)
        })
        .collect();
    strengths.sort_by_key(|(pair, _)| *pair);
    strengths
}

#[test]
fn probes_follow_particles_by_id_bitwise_whatever_the_storage_order() {
    let run = |reorder: bool| {
        let dir = tempfile::tempdir().unwrap();
        let outcome = grainbond::run_scene(&dimers(reorder), Some(dir.path())).unwrap();
        let read = |file: &str| std::fs::read_to_string(dir.path().join(file)).unwrap();
        (outcome, read("series.csv"), read("broken_bonds.csv"))
    };
    let ((kept, kept_series, kept_broken), (sorted, sorted_series, sorted_broken)) = (run(false), run(true));
    let n = kept.world.particles.len() as u32;
    let reordered = (0..n).filter(|&s| sorted.world.id(Slot(s)).0 != s).count();
    assert!(reordered > n as usize / 2, "the dimers were stored anew: {reordered} of {n} moved");
    let broken = kept.summary.bonds.as_ref().unwrap().broken.total();
    assert!(broken > 10 && broken < 2000, "{broken} bonds broke: the landing must break some, not all");
    assert!(kept_series == sorted_series, "series.csv differs between the storage orders");
    assert!(kept_broken == sorted_broken, "broken_bonds.csv differs between the storage orders");
    let rows = kept_series.lines().count();
    assert!(rows > 25, "{rows} rows");
    // The bonds broken and the bonds left drew the same strengths in both orders.
    let built = |reorder| {
        let scene = dimers(reorder);
        let mut world = World::build(&scene).unwrap();
        let material = &scene.materials["glass"];
        world.activate_bonds(material.bond.as_ref().unwrap(), material.contact.stiffness, 1e-9).unwrap();
        world
    };
    let (a, b) = (strengths_by_ids(&built(false)), strengths_by_ids(&built(true)));
    assert_eq!(a.len(), 2600);
    assert!(a == b, "the bond strengths depend on the storage order");
}
